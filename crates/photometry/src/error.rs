//! The one error type of the crate: every way an IES or EULUMDAT file can be unreadable, and
//! every way a conversion between them can be impossible.
//!
//! Each variant carries the 1-based line and column of the offending token (where there is one)
//! and the data needed for a sentence a lighting person understands; `Display` writes that
//! sentence, starting with `line L, column C:` so a caller only has to put the file name in front.

use thiserror::Error;

/// Why an IES or EULUMDAT file could not be read or written.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum Error {
    /// The file is empty or holds only white space.
    #[error("the file is empty: expected an IES LM-63 or EULUMDAT file")]
    Empty,

    /// No line starting with `TILT=` was found, so the photometric data cannot be located.
    #[error(
        "no line starting with TILT= was found (read {lines} lines): every IES file needs TILT=NONE, TILT=INCLUDE or TILT=<file> before its photometric data"
    )]
    MissingTilt {
        /// Number of lines read while looking for it.
        lines: usize,
    },

    /// A token that should be a number is not one.
    #[error("line {line}, column {column}: expected a number ({what}) but found `{found}`")]
    ExpectedNumber {
        /// 1-based line.
        line: usize,
        /// 1-based column (bytes).
        column: usize,
        /// What the number means, e.g. "the number of vertical angles".
        what: String,
        /// The offending text (shortened).
        found: String,
    },

    /// A number too large to be represented (e.g. `1e999`).
    #[error("line {line}, column {column}: `{found}` ({what}) is too large to be a real value")]
    NotFinite {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What the number means.
        what: String,
        /// The text as written.
        found: String,
    },

    /// The file ends before all the numbers its header announces.
    #[error(
        "line {line}, column {column}: the file ends after {found} of the {expected} numbers that follow the ballast line, in {detail}; it looks truncated"
    )]
    Truncated {
        /// Line of the end of the file.
        line: usize,
        /// Column of the end of the file.
        column: usize,
        /// How many numbers the header promises after the ballast line.
        expected: u64,
        /// How many were there.
        found: u64,
        /// What was being read when the file ended.
        detail: String,
    },

    /// The file ends inside the header numbers (photometric, ballast or tilt lines).
    #[error("line {line}, column {column}: the file ends where {what} was expected")]
    UnexpectedEnd {
        /// Line of the end of the file.
        line: usize,
        /// Column of the end of the file.
        column: usize,
        /// What was expected.
        what: String,
    },

    /// A count (of lamps, angles, tilt pairs) written with a fractional part.
    #[error("line {line}, column {column}: {what} must be a whole number, not {value}")]
    NotWholeNumber {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What the count counts.
        what: String,
        /// The value as read.
        value: f64,
    },

    /// An angle count of zero or less.
    #[error("line {line}, column {column}: {what} must be at least 1, not {value}")]
    CountNotPositive {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What the count counts.
        what: String,
        /// The value as read.
        value: f64,
    },

    /// A count larger than the numbers that can possibly be left in the file.
    #[error(
        "line {line}, column {column}: the file announces {what} ({needed} numbers to follow) but only {bytes_left} bytes are left, room for at most {room} numbers"
    )]
    CountTooLarge {
        /// 1-based line of the count.
        line: usize,
        /// 1-based column of the count.
        column: usize,
        /// The counts as announced, in words.
        what: String,
        /// Numbers the counts require.
        needed: u64,
        /// Bytes left in the file after the count.
        bytes_left: usize,
        /// The most numbers that many bytes can hold.
        room: u64,
    },

    /// Photometric type other than 1 (C), 2 (B) or 3 (A).
    #[error(
        "line {line}, column {column}: unknown photometric type {value}: expected 1 (type C), 2 (type B) or 3 (type A)"
    )]
    UnknownPhotometricType {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The value as read.
        value: f64,
    },

    /// Units type other than 1 (feet) or 2 (metres).
    #[error(
        "line {line}, column {column}: unknown units type {value}: expected 1 (feet) or 2 (metres)"
    )]
    UnknownUnitsType {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The value as read.
        value: f64,
    },

    /// A negative candela multiplier, ballast factor or number of lamps.
    #[error("line {line}, column {column}: the {what} is {value}; it must not be negative")]
    NegativeFactor {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// "candela multiplier", "ballast factor" or "number of lamps".
        what: String,
        /// The value as read.
        value: f64,
    },

    /// The vertical angle list stops ascending where a horizontal sweep plausibly starts:
    /// the header's vertical count is larger than the angles written.
    #[error(
        "line {line}, column {column}: expected {expected} vertical angles but the horizontal angles seem to begin after {found} (the value {value}° does not continue the ascending vertical angles)"
    )]
    VerticalCountMismatch {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// Vertical angles announced.
        expected: usize,
        /// Ascending vertical angles actually written.
        found: usize,
        /// The value that breaks the order.
        value: f64,
    },

    /// Angles not in strictly ascending order.
    #[error(
        "line {line}, column {column}: {what} must ascend, but angle {index} is {value}° after {previous}°"
    )]
    NotAscending {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// "vertical angles" or "horizontal angles".
        what: String,
        /// 1-based index of the offending angle.
        index: usize,
        /// Its value in degrees.
        value: f64,
        /// The value before it.
        previous: f64,
    },

    /// An angle outside the range its photometric type allows.
    #[error(
        "line {line}, column {column}: {what} {value}° is outside {min}°..{max}°, the range for type {kind} photometry"
    )]
    AngleOutOfRange {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// "vertical angle" or "horizontal angle".
        what: String,
        /// Its value in degrees.
        value: f64,
        /// Smallest allowed.
        min: f64,
        /// Largest allowed.
        max: f64,
        /// "C", "B" or "A".
        kind: char,
    },

    /// A horizontal sweep the standard does not define (e.g. type B lateral angles from 1°).
    #[error(
        "line {line}, column {column}: horizontal angles run {first}°..{last}°, but {expected}"
    )]
    UnsupportedSweep {
        /// 1-based line of the first horizontal angle.
        line: usize,
        /// 1-based column of the first horizontal angle.
        column: usize,
        /// First horizontal angle.
        first: f64,
        /// Last horizontal angle.
        last: f64,
        /// What the standard allows, in words.
        expected: String,
    },

    /// A candela value that is negative.
    #[error(
        "line {line}, column {column}: candela value {value} at horizontal angle {horizontal}°, vertical angle {vertical}° is negative; intensities must be 0 or more"
    )]
    NegativeCandela {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The value as read.
        value: f64,
        /// Its horizontal angle in degrees.
        horizontal: f64,
        /// Its vertical angle in degrees.
        vertical: f64,
    },

    /// An intensity times the file's factors is too large for the candela values and their
    /// flux to be real numbers (each number alone was finite).
    #[error(
        "line {line}, column {column}: intensity {value} × {factor} ({what}) is too large: the candela values and their flux would overflow"
    )]
    IntensityTooLarge {
        /// 1-based line of the largest intensity.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The largest intensity as written.
        value: f64,
        /// The product of the factors it is multiplied by.
        factor: f64,
        /// What those factors are, e.g. "the candela multiplier × the ballast factors".
        what: String,
    },

    /// `TILT=INCLUDE` (or a tilt file) with a lamp-to-luminaire geometry other than 1, 2 or 3.
    #[error(
        "line {line}, column {column}: unknown lamp-to-luminaire geometry {value} in the tilt data: expected 1, 2 or 3"
    )]
    UnknownTiltGeometry {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The value as read.
        value: f64,
    },

    /// Bytes that are a known non-photometric format (an image, e.g. a Light Distribution
    /// Texture), recognised by their first bytes.
    #[error("this is {what}, not an IES LM-63 or EULUMDAT photometric file")]
    NotPhotometry {
        /// What the bytes are, e.g. "a PNG image".
        what: String,
    },

    /// Text that is neither IES (no LM-63 header, no TILT= line) nor EULUMDAT.
    #[error(
        "line {line}, column {column}: neither an IES LM-63 file (no IESNA/IES:LM-63 first line and no TILT= line) nor an EULUMDAT file (line 2 should be the type indicator 0–3, line 3 the symmetry indicator 0–4){detail}"
    )]
    UnknownFormat {
        /// 1-based line that decided it.
        line: usize,
        /// 1-based column.
        column: usize,
        /// More about what was found (may be empty).
        detail: String,
    },

    /// An EULUMDAT indicator (Ityp, Isym) outside its defined values.
    #[error("line {line}, column {column}: unknown {what} {value}: expected {expected}")]
    UnknownIndicator {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// "type indicator Ityp" or "symmetry indicator Isym".
        what: String,
        /// The value as read.
        value: i64,
        /// The values allowed, in words.
        expected: String,
    },

    /// A count above the largest the format allows (EULUMDAT: Mc ≤ 721, Ng ≤ 361).
    #[error("line {line}, column {column}: {what} is {value}; the format allows at most {max}")]
    LimitExceeded {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What the count counts.
        what: String,
        /// The value as read.
        value: i64,
        /// The largest allowed.
        max: usize,
    },

    /// EULUMDAT counts or angles that do not fit the symmetry indicator.
    #[error("line {line}, column {column}: the counts do not match the symmetry: {detail}")]
    SymmetryMismatch {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What does not fit, in words.
        detail: String,
    },

    /// More EULUMDAT lamp sets than the file has lines for.
    #[error(
        "line {line}, column {column}: the file announces {sets} lamp sets (6 lines each, then 10 direct ratios) but only {lines_left} lines follow"
    )]
    LampSetsExceedLines {
        /// 1-based line of the count.
        line: usize,
        /// 1-based column.
        column: usize,
        /// Lamp sets announced.
        sets: i64,
        /// Lines left after the count.
        lines_left: usize,
    },

    /// A negative EULUMDAT intensity.
    #[error(
        "line {line}, column {column}: intensity {value} cd/klm in plane C{c}° at γ {gamma}° is negative; intensities must be 0 or more"
    )]
    NegativeIntensity {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The value as read.
        value: f64,
        /// Its C-plane angle in degrees.
        c: f64,
        /// Its γ angle in degrees.
        gamma: f64,
    },

    /// The EULUMDAT table (angles and intensities) ends early.
    #[error(
        "line {line}, column {column}: the file ends after {found} of the {expected} angles and intensities its header announces, in {detail}; it looks truncated"
    )]
    TableTruncated {
        /// Line of the end of the file.
        line: usize,
        /// Column of the end of the file.
        column: usize,
        /// Numbers the header announces (C angles + γ angles + intensities).
        expected: u64,
        /// Numbers read.
        found: u64,
        /// What was being read.
        detail: String,
    },

    /// Numbers after the last EULUMDAT intensity: Mc, Ng or Isym do not describe the table.
    #[error(
        "line {line}, column {column}: {extra} more values follow the intensities, but {detail}: Mc, Ng or Isym do not match the table"
    )]
    ExtraValues {
        /// 1-based line of the first extra value.
        line: usize,
        /// 1-based column.
        column: usize,
        /// How many extra tokens follow.
        extra: usize,
        /// What the header describes, in words.
        detail: String,
    },

    /// A lamp set asked for that the file does not have.
    #[error("lamp set {requested} was asked for, but the file has {available} (numbered from 1)")]
    LampSetOutOfRange {
        /// The 1-based set asked for.
        requested: usize,
        /// How many sets there are.
        available: usize,
    },

    /// A distribution the target format cannot hold.
    #[error("cannot write {format}: {reason}")]
    NotRepresentable {
        /// "EULUMDAT" or "IES LM-63-2019".
        format: String,
        /// Why, in words.
        reason: String,
    },
}
