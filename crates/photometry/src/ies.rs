//! The IES LM-63 parser: bytes in, the file as written (plus warnings) out.
//!
//! The grammar, one nom rule per line of it (the rules are the small functions below):
//!
//! ```text
//! file        = [bom] header_line? (keyword_line | text_line | blank)* tilt_line numbers trailer
//! header_line = "IESNA91" | "IESNA:LM-63-1995" | "IESNA:LM-63-2002" | "IES:LM-63-2019" | …
//! keyword     = "[" key "]" value          (value may follow "]" directly; [MORE] continues)
//! tilt_line   = "TILT=" ("NONE" | "INCLUDE" | file-name)       (only at the start of a line)
//! numbers     = [tilt_data] photometric(10) ballast(3) vertical(nV) horizontal(nH) candela(nV·nH)
//! tilt_data   = geometry count angles(count) factors(count)
//! number      = [+-] (digits ["." digits] | "." digits) [("e"|"E") [+-] digits]
//! separator   = (" " | "\t" | "," | "\r" | "\n" | "\x0b" | "\x0c")+
//! trailer     = separator* ["END"] separator*     (anything else: a warning)
//! ```
//!
//! Header text is UTF-8 where it is valid and Latin-1 otherwise, line by line; a file saved as
//! UTF-16 (recognised by its byte order mark) is transcoded first, with a warning.
//!
//! After the TILT line the file is a stream of numbers: line breaks carry no meaning there, so
//! files wrapped at any width, one number per line, with commas or CRLF all read the same.
//! Positions are byte offsets into the input; they become line:column only when an error or a
//! warning is reported, so the hot path (reading candela values) never counts lines.
//!
//! The parser checks what it can check cheaply and before allocating: counts are compared with
//! the bytes left (each number needs at least two bytes with its separator), so a file that
//! claims two billion angles fails at once instead of reserving gigabytes.

use nom::{
    IResult, Parser,
    branch::alt,
    bytes::complete::{tag, take_till, take_while, take_while1},
    character::complete::{char, digit0, digit1, line_ending, one_of},
    combinator::{opt, recognize},
};

use crate::Error;

/// Which edition of LM-63 the file says it follows (from its first line).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Version {
    /// LM-63-1986: no header line, free text before TILT.
    Lm63_1986,
    /// LM-63-1991: first line `IESNA91`.
    Lm63_1991,
    /// LM-63-1995: first line `IESNA:LM-63-1995`.
    Lm63_1995,
    /// LM-63-2002: first line `IESNA:LM-63-2002`.
    Lm63_2002,
    /// LM-63-2019: first line `IES:LM-63-2019`.
    Lm63_2019,
}

impl Version {
    /// The edition as people write it, e.g. `"LM-63-2002"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Version::Lm63_1986 => "LM-63-1986",
            Version::Lm63_1991 => "LM-63-1991",
            Version::Lm63_1995 => "LM-63-1995",
            Version::Lm63_2002 => "LM-63-2002",
            Version::Lm63_2019 => "LM-63-2019",
        }
    }
}

/// Photometric type: which angle system the candela table uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PhotometricType {
    /// Type C (1): vertical angle from nadir, horizontal angle around the vertical axis.
    C,
    /// Type B (2): floodlights; see [`crate::distribution`] for the axes.
    B,
    /// Type A (3): automotive; see [`crate::distribution`] for the axes.
    A,
}

impl PhotometricType {
    /// `'C'`, `'B'` or `'A'`.
    pub fn letter(self) -> char {
        match self {
            PhotometricType::C => 'C',
            PhotometricType::B => 'B',
            PhotometricType::A => 'A',
        }
    }
}

/// Units of the luminous opening dimensions as written in the file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Units {
    /// Units type 1.
    Feet,
    /// Units type 2.
    Metres,
}

/// One `[KEY] value` entry; `[MORE]` lines are already joined into `value` with `\n`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Keyword {
    /// The key without brackets, as written (e.g. `MANUFAC`, `_LAMPPOSITION`).
    pub key: String,
    /// The value, trimmed.
    pub value: String,
}

/// Lamp-output-versus-tilt data (`TILT=INCLUDE` or a tilt file).
#[derive(Debug, Clone, PartialEq)]
pub struct TiltData {
    /// Lamp-to-luminaire geometry: 1 vertical base-up/down, 2 horizontal, 3 horizontal rotating.
    pub geometry: u8,
    /// Tilt angles in degrees.
    pub angles: Vec<f64>,
    /// Lamp output multiplier at each angle.
    pub factors: Vec<f64>,
}

/// The `TILT=` line.
#[derive(Debug, Clone, PartialEq)]
pub enum Tilt {
    /// `TILT=NONE`: lamp output does not depend on tilt.
    None,
    /// `TILT=INCLUDE`: the tilt data is in the file.
    Include(TiltData),
    /// `TILT=<file name>`: the tilt data is in another file next to this one; the caller reads
    /// it (see [`parse_tilt`]) because this library never touches the file system.
    File(String),
}

/// Something odd but harmless about a file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Warning {
    /// 1-based line it refers to, if any.
    pub line: Option<usize>,
    /// What was odd and what was done about it.
    pub message: String,
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.line {
            Some(line) => write!(f, "line {line}: {}", self.message),
            None => f.write_str(&self.message),
        }
    }
}

/// An IES file as written: header, keywords, the numbers, and warnings about oddities.
///
/// Angles are in degrees and candela values unscaled, exactly as in the file; the
/// [`crate::Distribution`] applies the factors and expands the sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct IesFile {
    /// The edition, from the first line.
    pub version: Version,
    /// Keywords in file order (`[MORE]` joined to the previous one).
    pub keywords: Vec<Keyword>,
    /// Lines before TILT that are no keyword (the free text of 1986 files).
    pub text: Vec<String>,
    /// The tilt specification.
    pub tilt: Tilt,
    /// Number of lamps.
    pub lamp_count: u32,
    /// Rated lumens per lamp; −1 means absolute photometry.
    pub lumens_per_lamp: f64,
    /// Candela multiplier.
    pub candela_multiplier: f64,
    /// Photometric type.
    pub photometric_type: PhotometricType,
    /// Units the dimensions were written in.
    pub units: Units,
    /// Luminous opening width in metres (converted from feet when needed).
    pub width_m: f64,
    /// Luminous opening length in metres.
    pub length_m: f64,
    /// Luminous opening height in metres.
    pub height_m: f64,
    /// Ballast factor (first number of the ballast line).
    pub ballast_factor: f64,
    /// The middle number of the ballast line as written: ballast-lamp photometric factor in
    /// 1986/1991, "future use" in 1995/2002, file generation type in 2019.
    pub ballast_line_middle: f64,
    /// Input watts (third number of the ballast line).
    pub input_watts: f64,
    /// Vertical angles in degrees, ascending.
    pub vertical_angles: Vec<f64>,
    /// Horizontal angles in degrees, ascending.
    pub horizontal_angles: Vec<f64>,
    /// Candela values, one row of `vertical_angles.len()` per horizontal angle, unscaled.
    pub candela: Vec<f64>,
    /// Non-fatal oddities, in file order.
    pub warnings: Vec<Warning>,
}

impl IesFile {
    /// The first value of a keyword (keys compare case-insensitively).
    pub fn keyword(&self, key: &str) -> Option<&str> {
        self.keywords
            .iter()
            .find(|k| k.key.eq_ignore_ascii_case(key))
            .map(|k| k.value.as_str())
    }

    /// Candela value as written at horizontal index `h`, vertical index `v` (0 if out of range).
    pub fn candela_at(&self, h: usize, v: usize) -> f64 {
        let nv = self.vertical_angles.len();
        if v >= nv {
            return 0.0;
        }
        self.candela.get(h * nv + v).copied().unwrap_or(0.0)
    }

    /// True when lumens per lamp is −1: candela values are absolute, there is no lamp flux.
    pub fn is_absolute(&self) -> bool {
        self.lumens_per_lamp < 0.0
    }

    /// The ballast-lamp photometric factor, which only 1986 and 1991 files define.
    pub fn ballast_lamp_factor(&self) -> Option<f64> {
        match self.version {
            Version::Lm63_1986 | Version::Lm63_1991 => Some(self.ballast_line_middle),
            _ => None,
        }
    }

    /// The file generation type of an LM-63-2019 file (never a photometric factor).
    pub fn file_generation_type(&self) -> Option<f64> {
        (self.version == Version::Lm63_2019).then_some(self.ballast_line_middle)
    }

    /// The factor every candela value is multiplied by: candela multiplier × ballast factor
    /// (× ballast-lamp photometric factor in 1986/1991 files).
    pub fn intensity_factor(&self) -> f64 {
        self.candela_multiplier * self.ballast_factor * self.ballast_lamp_factor().unwrap_or(1.0)
    }

    /// Total rated lamp lumens (lamps × lumens per lamp); `None` for absolute photometry.
    pub fn lamp_lumens(&self) -> Option<f64> {
        (!self.is_absolute()).then(|| f64::from(self.lamp_count) * self.lumens_per_lamp)
    }
}

/// Parse an IES LM-63 file (any edition from 1986 to 2019).
///
/// Never panics, whatever the bytes; on failure the error names line and column.
pub fn parse(bytes: &[u8]) -> Result<IesFile, Error> {
    match utf16(bytes) {
        Some(text) => {
            let mut file = Parser_::new(text.as_bytes()).file()?;
            file.warnings.insert(
                0,
                Warning {
                    line: None,
                    message: "the file is UTF-16 text; it was read as such".into(),
                },
            );
            Ok(file)
        }
        None => Parser_::new(bytes).file(),
    }
}

/// Text saved as UTF-16 (some Windows editors' "Unicode"), recognised by its byte order mark,
/// as UTF-8. Unpaired surrogates become U+FFFD rather than failing the file.
pub(crate) fn utf16(bytes: &[u8]) -> Option<String> {
    let little = match bytes {
        [0xFF, 0xFE, ..] => true,
        [0xFE, 0xFF, ..] => false,
        _ => return None,
    };
    let units = bytes[2..].chunks_exact(2).map(|c| {
        if little {
            u16::from_le_bytes([c[0], c[1]])
        } else {
            u16::from_be_bytes([c[0], c[1]])
        }
    });
    Some(
        char::decode_utf16(units)
            .map(|c| c.unwrap_or(char::REPLACEMENT_CHARACTER))
            .collect(),
    )
}

/// Whether `value × factor` and a flux of up to 4π sr of it (× 2 for the rounding of partial
/// sums) are finite: what a [`crate::Distribution`] computes from a file's largest intensity.
pub(crate) fn scaled_fits(value: f64, factor: f64) -> bool {
    factor.is_finite() && (value * factor * 8.0 * std::f64::consts::PI).is_finite()
}

/// Parse the contents of a separate tilt file (what `TILT=<file>` names): geometry, count,
/// angles and factors.
pub fn parse_tilt(bytes: &[u8]) -> Result<TiltData, Error> {
    let start = bom(bytes).map(|(r, _)| r).unwrap_or(bytes);
    let mut nums = Numbers::new(bytes, bytes.len() - start.len());
    tilt_data(&mut nums)
}

// ---------------------------------------------------------------------------------------------
// Lexical rules (nom)
// ---------------------------------------------------------------------------------------------

pub(crate) type In<'a> = &'a [u8];

/// `bom = EF BB BF`
pub(crate) fn bom(i: In) -> IResult<In, In> {
    tag(&b"\xEF\xBB\xBF"[..]).parse(i)
}

fn is_separator(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b',' | b'\r' | b'\n' | 0x0b | 0x0c)
}

/// `separator = (" " | "\t" | "," | CR | LF | VT | FF)*`
fn separators(i: In) -> IResult<In, In> {
    take_while(is_separator).parse(i)
}

/// `number = [+-] (digits ["." digits] | "." digits) [("e"|"E") [+-] digits]`
pub(crate) fn number(i: In) -> IResult<In, In> {
    recognize((
        opt(one_of("+-")),
        alt((
            recognize((digit1, opt((char('.'), digit0)))),
            recognize((char('.'), digit1)),
        )),
        opt((one_of("eE"), opt(one_of("+-")), digit1)),
    ))
    .parse(i)
}

/// A maximal run of non-separator bytes (what a number token must be all of).
fn token(i: In) -> IResult<In, In> {
    take_while1(|b| !is_separator(b)).parse(i)
}

/// `line = (not CR/LF)* [CRLF | LF | CR]`: one line, without its ending.
pub(crate) fn line(i: In) -> IResult<In, In> {
    let (rest, content) = take_till(|b| b == b'\n' || b == b'\r').parse(i)?;
    let (rest, _) = opt(alt((line_ending, tag(&b"\r"[..])))).parse(rest)?;
    Ok((rest, content))
}

/// `header_line`: the edition named by a first line, tolerant of spaces and case.
pub(crate) fn header_version(line: &str) -> Option<Version> {
    let squeezed: String = line
        .chars()
        .filter(|c| !c.is_whitespace())
        .collect::<String>()
        .to_ascii_uppercase();
    match squeezed.as_str() {
        "IESNA91" | "IESNA:LM-63-1991" => Some(Version::Lm63_1991),
        "IESNA:LM-63-1986" => Some(Version::Lm63_1986),
        "IESNA:LM-63-1995" => Some(Version::Lm63_1995),
        "IESNA:LM-63-2002" => Some(Version::Lm63_2002),
        "IES:LM-63-2019" | "IESNA:LM-63-2019" => Some(Version::Lm63_2019),
        _ => None,
    }
}

/// `keyword = "[" key "]" value`: key and value, trimmed; `None` if the line is no keyword.
fn keyword(line: &str) -> Option<(&str, &str)> {
    let rest = line.trim_start().strip_prefix('[')?;
    let close = rest.find(']')?;
    let key = rest[..close].trim();
    if key.is_empty() {
        return None;
    }
    Some((key, rest[close + 1..].trim()))
}

/// `tilt_line = "TILT" [ws] "=" value`: the value after `=`, trimmed, if the line is one.
/// Only the start of a line counts, so keyword text that mentions TILT= is not mistaken for it.
pub(crate) fn tilt_line(line: &str) -> Option<&str> {
    let t = line.trim_start();
    let head = t.get(..4)?;
    if !head.eq_ignore_ascii_case("TILT") {
        return None;
    }
    let rest = t[4..].trim_start().strip_prefix('=')?;
    Some(rest.trim())
}

/// Header text as a string: UTF-8 when it is, otherwise Latin-1 (every byte is a character),
/// because manufacturers' files are often Latin-1 and that must not fail the file.
pub(crate) fn text(bytes: &[u8]) -> String {
    match std::str::from_utf8(bytes) {
        Ok(s) => s.to_owned(),
        Err(_) => bytes.iter().map(|&b| char::from(b)).collect(),
    }
}

/// 1-based line and column of byte `offset` in `src` (CRLF, LF and CR each end one line).
pub(crate) fn line_col(src: &[u8], offset: usize) -> (usize, usize) {
    let offset = offset.min(src.len());
    let mut line = 1;
    let mut line_start = 0;
    let mut i = 0;
    while i < offset {
        match src[i] {
            b'\n' => {
                line += 1;
                line_start = i + 1;
            }
            b'\r' if src.get(i + 1) != Some(&b'\n') => {
                line += 1;
                line_start = i + 1;
            }
            _ => {}
        }
        i += 1;
    }
    (line, offset - line_start + 1)
}

pub(crate) fn shorten(bytes: &[u8]) -> String {
    let t = text(&bytes[..bytes.len().min(24)]);
    if bytes.len() > 24 {
        format!("{t}…")
    } else {
        t
    }
}

// ---------------------------------------------------------------------------------------------
// The number stream
// ---------------------------------------------------------------------------------------------

/// A cursor over the numbers after the TILT line.
struct Numbers<'a> {
    src: &'a [u8],
    pos: usize,
}

/// One number and where it starts.
#[derive(Clone, Copy)]
struct Num {
    value: f64,
    at: usize,
}

impl<'a> Numbers<'a> {
    fn new(src: &'a [u8], pos: usize) -> Self {
        Numbers { src, pos }
    }

    fn lc(&self, at: usize) -> (usize, usize) {
        line_col(self.src, at)
    }

    fn skip_separators(&mut self) {
        let rest = &self.src[self.pos..];
        // `separators` cannot fail: it accepts the empty run.
        let len = separators(rest)
            .map(|(r, _)| rest.len() - r.len())
            .unwrap_or(0);
        self.pos += len;
    }

    /// Bytes left after the separators at the cursor.
    fn bytes_left(&mut self) -> usize {
        self.skip_separators();
        self.src.len() - self.pos
    }

    /// The next number, or `None` at the end of the input.
    fn try_next(&mut self, what: &dyn Fn() -> String) -> Result<Option<Num>, Error> {
        self.skip_separators();
        let rest = &self.src[self.pos..];
        if rest.is_empty() {
            return Ok(None);
        }
        let at = self.pos;
        let expected = |this: &Self| {
            let (line, column) = this.lc(at);
            let found = token(rest).map(|(_, t)| t).unwrap_or(rest);
            Error::ExpectedNumber {
                line,
                column,
                what: what(),
                found: shorten(found),
            }
        };
        let Ok((after, digits)) = number(rest) else {
            return Err(expected(self));
        };
        // The number must fill the whole token: `12abc` or `1.2.3` are not numbers.
        if after.first().is_some_and(|&b| !is_separator(b)) {
            return Err(expected(self));
        }
        // `number` only accepts ASCII digits, signs, '.', 'e', so this is valid UTF-8 and a
        // valid Rust float literal; parsing can still overflow to infinity.
        let s = std::str::from_utf8(digits).map_err(|_| expected(self))?;
        let value: f64 = s.parse().map_err(|_| expected(self))?;
        if !value.is_finite() {
            let (line, column) = self.lc(at);
            return Err(Error::NotFinite {
                line,
                column,
                what: what(),
                found: s.to_owned(),
            });
        }
        self.pos = at + digits.len();
        Ok(Some(Num { value, at }))
    }

    /// The next number of the header part (tilt, photometric and ballast lines).
    fn next(&mut self, what: &str) -> Result<Num, Error> {
        match self.try_next(&|| what.to_owned())? {
            Some(n) => Ok(n),
            None => {
                let (line, column) = self.lc(self.src.len());
                Err(Error::UnexpectedEnd {
                    line,
                    column,
                    what: what.to_owned(),
                })
            }
        }
    }

    fn whole(&self, n: Num, what: &str) -> Result<i64, Error> {
        if n.value.fract() != 0.0 || n.value.abs() > 1e15 {
            let (line, column) = self.lc(n.at);
            return Err(Error::NotWholeNumber {
                line,
                column,
                what: what.to_owned(),
                value: n.value,
            });
        }
        // Exact: the value is an integer of magnitude below 2^53.
        Ok(n.value as i64)
    }

    /// A number that codes one of `table`'s choices; any other is the error `unknown` builds from
    /// its line, column and value.
    fn code<T: Copy>(
        &mut self,
        what: &str,
        table: &[(f64, T)],
        unknown: fn(usize, usize, f64) -> Error,
    ) -> Result<T, Error> {
        let n = self.next(what)?;
        match table.iter().find(|(code, _)| *code == n.value) {
            Some(&(_, choice)) => Ok(choice),
            None => {
                let (line, column) = self.lc(n.at);
                Err(unknown(line, column, n.value))
            }
        }
    }

    /// A count that must be at least 1 (angle counts, tilt pairs).
    fn count(&mut self, what: &str) -> Result<(u64, Num), Error> {
        let n = self.next(what)?;
        let v = self.whole(n, what)?;
        if v < 1 {
            let (line, column) = self.lc(n.at);
            return Err(Error::CountNotPositive {
                line,
                column,
                what: what.to_owned(),
                value: n.value,
            });
        }
        Ok((v as u64, n))
    }

    /// Fail unless `needed` numbers can possibly fit in what is left: every number takes at
    /// least one byte and is followed by a separator (except the last), so k bytes hold at most
    /// (k + 1) / 2 numbers. This is checked before anything is allocated.
    fn ensure_room(
        &mut self,
        needed: u64,
        count: Num,
        what: impl Fn() -> String,
    ) -> Result<(), Error> {
        let bytes_left = self.bytes_left();
        let room = (bytes_left as u64).div_ceil(2);
        if needed > room {
            let (line, column) = self.lc(count.at);
            return Err(Error::CountTooLarge {
                line,
                column,
                what: what(),
                needed,
                bytes_left,
                room,
            });
        }
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------------
// Numeric grammar rules
// ---------------------------------------------------------------------------------------------

/// `tilt_data = geometry count angles(count) factors(count)`
fn tilt_data(nums: &mut Numbers) -> Result<TiltData, Error> {
    let g = nums.next("the lamp-to-luminaire geometry of the tilt data")?;
    let geometry = nums.whole(g, "the lamp-to-luminaire geometry")?;
    if !(1..=3).contains(&geometry) {
        let (line, column) = nums.lc(g.at);
        return Err(Error::UnknownTiltGeometry {
            line,
            column,
            value: g.value,
        });
    }
    let (n, count) = nums.count("the number of tilt angles")?;
    nums.ensure_room(2 * n, count, || format!("{n} tilt angles and factors"))?;
    let mut angles = Vec::with_capacity(n as usize);
    for _ in 0..n {
        angles.push(nums.next("a tilt angle")?.value);
    }
    let mut factors = Vec::with_capacity(n as usize);
    for _ in 0..n {
        factors.push(nums.next("a tilt multiplying factor")?.value);
    }
    Ok(TiltData {
        geometry: geometry as u8,
        angles,
        factors,
    })
}

/// The ten numbers of the photometric line.
struct PhotometricLine {
    lamp_count: u32,
    lumens_per_lamp: f64,
    multiplier: f64,
    nv: u64,
    nh: u64,
    nv_at: Num,
    kind: PhotometricType,
    units: Units,
    width: f64,
    length: f64,
    height: f64,
}

/// `photometric = lamps lumens multiplier nV nH type units width length height`
fn photometric_line(nums: &mut Numbers) -> Result<PhotometricLine, Error> {
    let lamps = nums.next("the number of lamps")?;
    let lamp_count = nums.whole(lamps, "the number of lamps")?;
    let lamp_count =
        u32::try_from(lamp_count).map_err(|_| negative(nums, &lamps, "number of lamps"))?;
    let lumens_per_lamp = nums.next("the lumens per lamp")?.value;
    let m = nums.next("the candela multiplier")?;
    if m.value < 0.0 {
        return Err(negative(nums, &m, "candela multiplier"));
    }
    let (nv, nv_at) = nums.count("the number of vertical angles")?;
    let (nh, _) = nums.count("the number of horizontal angles")?;
    use PhotometricType::{A, B, C};
    let types = [(1.0, C), (2.0, B), (3.0, A)];
    let kind = nums.code("the photometric type", &types, |line, column, value| {
        Error::UnknownPhotometricType {
            line,
            column,
            value,
        }
    })?;
    let units = [(1.0, Units::Feet), (2.0, Units::Metres)];
    let units = nums.code("the units type", &units, |line, column, value| {
        Error::UnknownUnitsType {
            line,
            column,
            value,
        }
    })?;
    let to_m = if units == Units::Feet { 0.3048 } else { 1.0 };
    let width = nums.next("the luminous opening width")?.value * to_m;
    let length = nums.next("the luminous opening length")?.value * to_m;
    let height = nums.next("the luminous opening height")?.value * to_m;
    Ok(PhotometricLine {
        lamp_count,
        lumens_per_lamp,
        multiplier: m.value,
        nv,
        nh,
        nv_at,
        kind,
        units,
        width,
        length,
        height,
    })
}

/// The error for a factor `n` (named `what`) that must not be negative.
fn negative(nums: &Numbers, n: &Num, what: &str) -> Error {
    let (line, column) = nums.lc(n.at);
    Error::NegativeFactor {
        line,
        column,
        what: what.into(),
        value: n.value,
    }
}

/// `ballast = ballast_factor middle input_watts`
fn ballast_line(nums: &mut Numbers) -> Result<(f64, f64, f64), Error> {
    let b = nums.next("the ballast factor")?;
    if b.value < 0.0 {
        return Err(negative(nums, &b, "ballast factor"));
    }
    let middle = nums.next("the ballast-lamp photometric factor (or file generation type)")?;
    let watts = nums.next("the input watts")?;
    Ok((b.value, middle.value, watts.value))
}

/// Reads the `n` numbers of one block of the table, turning the end of the file into a
/// [`Error::Truncated`] that says how far the table got.
struct Table {
    expected: u64,
    read: u64,
}

impl Table {
    fn next(&mut self, nums: &mut Numbers, what: &dyn Fn() -> String) -> Result<Num, Error> {
        match nums.try_next(what)? {
            Some(n) => {
                self.read += 1;
                Ok(n)
            }
            None => {
                let (line, column) = nums.lc(nums.src.len());
                Err(Error::Truncated {
                    line,
                    column,
                    expected: self.expected,
                    found: self.read,
                    detail: what(),
                })
            }
        }
    }
}

/// `angles(n)`: `n` angles, in degrees, with their positions.
fn angles(nums: &mut Numbers, table: &mut Table, n: u64, what: &str) -> Result<Vec<Num>, Error> {
    let mut out = Vec::with_capacity(n as usize);
    for k in 0..n {
        out.push(table.next(nums, &|| format!("{what} {} of {n}", k + 1))?);
    }
    Ok(out)
}

/// Angles ascending and within `min..=max` of the type; `what` names one ("vertical angle").
/// `explain_drop(k)` may turn angle `k` not ascending into a more telling error.
fn check_angles(
    nums: &Numbers,
    kind: PhotometricType,
    list: &[Num],
    what: &str,
    (min, max): (f64, f64),
    explain_drop: impl Fn(usize) -> Option<Error>,
) -> Result<(), Error> {
    for (k, a) in list.iter().enumerate() {
        let (line, column) = nums.lc(a.at);
        if k > 0 && a.value <= list[k - 1].value {
            return Err(explain_drop(k).unwrap_or(Error::NotAscending {
                line,
                column,
                what: format!("{what}s"),
                index: k + 1,
                value: a.value,
                previous: list[k - 1].value,
            }));
        }
        if !(min..=max).contains(&a.value) {
            return Err(Error::AngleOutOfRange {
                line,
                column,
                what: what.into(),
                value: a.value,
                min,
                max,
                kind: kind.letter(),
            });
        }
    }
    Ok(())
}

/// Vertical angles: ascending and within the type's range.
fn check_vertical(nums: &Numbers, kind: PhotometricType, v: &[Num]) -> Result<(), Error> {
    let range = if kind == PhotometricType::C {
        (0.0, 180.0)
    } else {
        (-90.0, 90.0)
    };
    check_angles(nums, kind, v, "vertical angle", range, |k| {
        // A drop back to where horizontal sweeps start means the header promised more
        // vertical angles than were written: say so, it is the likely mistake.
        let a = &v[k];
        let sweep_start = [0.0, 90.0, -90.0].contains(&a.value);
        let ascending_before = v[..k].windows(2).all(|w| w[0].value < w[1].value);
        (sweep_start && ascending_before && k >= 2).then(|| {
            let (line, column) = nums.lc(a.at);
            Error::VerticalCountMismatch {
                line,
                column,
                expected: v.len(),
                found: k,
                value: a.value,
            }
        })
    })
}

/// How the horizontal angles cover the circle; decided by [`classify_sweep`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sweep {
    /// One plane: rotationally symmetric (type C).
    Symmetric,
    /// 0–90°: symmetric about the C0–C180 and C90–C270 planes (type C).
    Quadrant,
    /// 0–180°: symmetric about the C0–C180 plane (type C).
    BilateralC0,
    /// 90–270°: symmetric about the C90–C270 plane (type C).
    BilateralC90,
    /// 0–360°: the full circle (type C).
    Full,
    /// 0 to less than 360° without the closing plane: repaired by wrapping (type C).
    FullOpen,
    /// Types A/B, lateral angles 0–90°: symmetric about the plane H = 0.
    LateralSymmetric,
    /// Types A/B, lateral angles −90–90°.
    LateralFull,
}

const EPS: f64 = 1e-6;

/// Classify a horizontal sweep, or say in words what the standard allows.
pub fn classify_sweep(kind: PhotometricType, h: &[f64]) -> Result<Sweep, String> {
    let (Some(&first), Some(&last)) = (h.first(), h.last()) else {
        return Err("there are no horizontal angles".into());
    };
    let is = |a: f64, b: f64| (a - b).abs() < EPS;
    match kind {
        PhotometricType::C => {
            if h.len() == 1 {
                Ok(Sweep::Symmetric)
            } else if is(first, 0.0) && is(last, 90.0) {
                Ok(Sweep::Quadrant)
            } else if is(first, 0.0) && is(last, 180.0) {
                Ok(Sweep::BilateralC0)
            } else if is(first, 90.0) && is(last, 270.0) {
                Ok(Sweep::BilateralC90)
            } else if is(first, 0.0) && is(last, 360.0) {
                Ok(Sweep::Full)
            } else if is(first, 0.0) && last > 180.0 && last < 360.0 {
                Ok(Sweep::FullOpen)
            } else {
                Err("type C horizontal angles must run 0–90° (quadrant symmetric), 0–180° or 90–270° (bilateral), or 0–360° (a single angle means rotational symmetry)".into())
            }
        }
        PhotometricType::B | PhotometricType::A => {
            if is(first, 0.0) && is(last, 90.0) && h.len() >= 2 {
                Ok(Sweep::LateralSymmetric)
            } else if is(first, -90.0) && is(last, 90.0) {
                Ok(Sweep::LateralFull)
            } else {
                Err(format!(
                    "type {} horizontal (lateral) angles must start at 0° (laterally symmetric) or −90° and end at 90°",
                    kind.letter()
                ))
            }
        }
    }
}

/// Horizontal angles: ascending, within range, and a sweep the standard defines.
fn check_horizontal(nums: &Numbers, kind: PhotometricType, h: &[Num]) -> Result<Sweep, Error> {
    let range = if kind == PhotometricType::C {
        (0.0, 360.0)
    } else {
        (-90.0, 90.0)
    };
    check_angles(nums, kind, h, "horizontal angle", range, |_| None)?;
    let values: Vec<f64> = h.iter().map(|n| n.value).collect();
    classify_sweep(kind, &values).map_err(|expected| {
        let (line, column) = nums.lc(h[0].at);
        Error::UnsupportedSweep {
            line,
            column,
            first: values[0],
            last: values[values.len() - 1],
            expected,
        }
    })
}

// ---------------------------------------------------------------------------------------------
// The file
// ---------------------------------------------------------------------------------------------

struct Parser_<'a> {
    src: &'a [u8],
    warnings: Vec<Warning>,
}

impl<'a> Parser_<'a> {
    fn new(src: &'a [u8]) -> Self {
        Parser_ {
            src,
            warnings: Vec::new(),
        }
    }

    fn warn(&mut self, line: Option<usize>, message: impl Into<String>) {
        self.warnings.push(Warning {
            line,
            message: message.into(),
        });
    }

    /// `file = [bom] header_line? (keyword_line | text_line)* tilt_line numbers trailer`
    fn file(mut self) -> Result<IesFile, Error> {
        let src = self.src;
        let mut rest = bom(src).map(|(r, _)| r).unwrap_or(src);
        if rest.iter().all(|b| b.is_ascii_whitespace()) {
            return Err(Error::Empty);
        }
        let mut version = None;
        let mut keywords: Vec<Keyword> = Vec::new();
        let mut free_text = Vec::new();
        let mut line_no = 0;
        let tilt_value = loop {
            if rest.is_empty() {
                return Err(Error::MissingTilt { lines: line_no });
            }
            let Ok((after, raw)) = line(rest) else {
                return Err(Error::MissingTilt { lines: line_no });
            };
            rest = after;
            line_no += 1;
            let l = text(raw);
            if let Some(value) = tilt_line(&l) {
                break value.to_owned();
            }
            if line_no == 1 {
                if let Some(v) = header_version(&l) {
                    version = Some(v);
                    continue;
                }
                self.warn(
                    Some(1),
                    format!(
                        "the first line `{}` is no LM-63 header (IESNA91, IESNA:LM-63-1995, IESNA:LM-63-2002, IES:LM-63-2019); reading the file as LM-63-1986",
                        shorten(raw)
                    ),
                );
            }
            if l.trim().is_empty() {
                continue;
            }
            match keyword(&l) {
                Some((key, value)) if key.eq_ignore_ascii_case("MORE") => match keywords.last_mut()
                {
                    Some(prev) => {
                        prev.value.push('\n');
                        prev.value.push_str(value);
                    }
                    None => {
                        self.warn(
                            Some(line_no),
                            "[MORE] with no keyword before it; kept as text",
                        );
                        free_text.push(l.trim().to_owned());
                    }
                },
                Some((key, value)) => keywords.push(Keyword {
                    key: key.to_owned(),
                    value: value.to_owned(),
                }),
                None => {
                    if version.is_some_and(|v| v != Version::Lm63_1986) {
                        self.warn(
                            Some(line_no),
                            "a line before TILT= is neither a [KEYWORD] nor blank; kept as text",
                        );
                    }
                    free_text.push(l.trim().to_owned());
                }
            }
        };
        let version = version.unwrap_or(Version::Lm63_1986);
        let mut nums = Numbers::new(src, src.len() - rest.len());

        let tilt = if tilt_value.eq_ignore_ascii_case("NONE") {
            Tilt::None
        } else if tilt_value.eq_ignore_ascii_case("INCLUDE") {
            Tilt::Include(tilt_data(&mut nums)?)
        } else {
            Tilt::File(tilt_value)
        };

        let p = photometric_line(&mut nums)?;
        let (ballast_factor, ballast_line_middle, input_watts) = ballast_line(&mut nums)?;

        let (nv, nh) = (p.nv, p.nh);
        let needed = nv
            .checked_mul(nh)
            .and_then(|c| c.checked_add(nv))
            .and_then(|c| c.checked_add(nh))
            .unwrap_or(u64::MAX);
        nums.ensure_room(needed, p.nv_at, || {
            format!("{nv} vertical × {nh} horizontal angles")
        })?;

        let mut table = Table {
            expected: needed,
            read: 0,
        };
        let v = angles(&mut nums, &mut table, nv, "vertical angle")?;
        check_vertical(&nums, p.kind, &v)?;
        let h = angles(&mut nums, &mut table, nh, "horizontal angle")?;
        let sweep = check_horizontal(&nums, p.kind, &h)?;
        if sweep == Sweep::FullOpen {
            let (line, _) = nums.lc(h[h.len() - 1].at);
            self.warn(
                Some(line),
                format!(
                    "horizontal angles stop at {}° without the closing 360° plane; the 0° plane is used again at 360°",
                    h[h.len() - 1].value
                ),
            );
        }

        let vertical_angles: Vec<f64> = v.iter().map(|n| n.value).collect();
        let horizontal_angles: Vec<f64> = h.iter().map(|n| n.value).collect();
        let mut candela = Vec::with_capacity((nv * nh) as usize);
        let mut largest: Option<Num> = None;
        for (hi, &ha) in horizontal_angles.iter().enumerate() {
            for (vi, &va) in vertical_angles.iter().enumerate() {
                let what = || {
                    format!(
                        "candela value {} of {nv} for horizontal angle {ha}° (plane {} of {nh})",
                        vi + 1,
                        hi + 1
                    )
                };
                let c = table.next(&mut nums, &what)?;
                if c.value < 0.0 {
                    let (line, column) = nums.lc(c.at);
                    return Err(Error::NegativeCandela {
                        line,
                        column,
                        value: c.value,
                        horizontal: ha,
                        vertical: va,
                    });
                }
                if largest.is_none_or(|l| c.value > l.value) {
                    largest = Some(c);
                }
                candela.push(c.value);
            }
        }

        self.trailer(&mut nums);

        let file = IesFile {
            version,
            keywords,
            text: free_text,
            tilt,
            lamp_count: p.lamp_count,
            lumens_per_lamp: p.lumens_per_lamp,
            candela_multiplier: p.multiplier,
            photometric_type: p.kind,
            units: p.units,
            width_m: p.width,
            length_m: p.length,
            height_m: p.height,
            ballast_factor,
            ballast_line_middle,
            input_watts,
            vertical_angles,
            horizontal_angles,
            candela,
            warnings: self.warnings,
        };
        // Every number was finite, but their products need not be.
        let factor = file.intensity_factor();
        if let Some(c) = largest
            && !scaled_fits(c.value, factor)
        {
            let (line, column) = nums.lc(c.at);
            return Err(Error::IntensityTooLarge {
                line,
                column,
                value: c.value,
                factor,
                what: "the candela multiplier × the ballast factors".into(),
            });
        }
        Ok(file)
    }

    /// `trailer = separator* ["END"] separator*`; anything else is a warning, not an error.
    fn trailer(&mut self, nums: &mut Numbers) {
        nums.skip_separators();
        let at = nums.pos;
        let rest = &nums.src[at..];
        // DOS end-of-file marks (^Z) and NULs pad some old files; they are harmless.
        let meaningful = |b: &u8| !is_separator(*b) && *b != 0x1a && *b != 0;
        let body: Vec<u8> = rest.iter().copied().filter(meaningful).collect();
        if body.is_empty() || body.eq_ignore_ascii_case(b"END") {
            return;
        }
        let (line, column) = line_col(self.src, at);
        let first = token(rest).map(|(_, t)| t).unwrap_or(rest);
        self.warn(
            Some(line),
            format!(
                "column {column}: text after the last candela value (`{}`) was ignored",
                shorten(first)
            ),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn number_rule_accepts_the_forms_files_use() {
        for (s, v) in [
            ("8.1E+03", 8100.0),
            (".5", 0.5),
            ("+3", 3.0),
            ("3.0", 3.0),
            ("-0", 0.0),
            ("1e-1", 0.1),
            ("5.", 5.0),
        ] {
            let (rest, t) = number(s.as_bytes()).unwrap();
            assert!(rest.is_empty(), "{s}");
            assert_eq!(
                std::str::from_utf8(t).unwrap().parse::<f64>().unwrap(),
                v,
                "{s}"
            );
        }
        assert!(number(b"abc").is_err());
        assert!(number(b".").is_err());
        assert!(number(b"-").is_err());
    }

    #[test]
    fn separators_rule_takes_every_mix() {
        let (rest, sep) = separators(b" \t,\r\n\r,, 7").unwrap();
        assert_eq!(rest, b"7");
        assert_eq!(sep.len(), 9);
    }

    #[test]
    fn line_rule_ends_at_lf_crlf_or_cr() {
        assert_eq!(line(b"ab\r\ncd").unwrap(), (&b"cd"[..], &b"ab"[..]));
        assert_eq!(line(b"ab\ncd").unwrap(), (&b"cd"[..], &b"ab"[..]));
        assert_eq!(line(b"ab\rcd").unwrap(), (&b"cd"[..], &b"ab"[..]));
        assert_eq!(line(b"ab").unwrap(), (&b""[..], &b"ab"[..]));
    }

    #[test]
    fn header_rule_knows_every_edition_and_tolerates_spaces() {
        assert_eq!(header_version("IESNA91"), Some(Version::Lm63_1991));
        assert_eq!(header_version("IESNA:LM-63-1995"), Some(Version::Lm63_1995));
        assert_eq!(header_version("IESNA:LM-63-2002"), Some(Version::Lm63_2002));
        assert_eq!(
            header_version("IESNA: LM-63-2002 "),
            Some(Version::Lm63_2002)
        );
        assert_eq!(header_version("IES:LM-63-2019"), Some(Version::Lm63_2019));
        assert_eq!(header_version("Some string"), None);
    }

    #[test]
    fn keyword_rule_with_and_without_space() {
        assert_eq!(keyword("[TEST] ABC"), Some(("TEST", "ABC")));
        assert_eq!(keyword("[MANUFAC]COOPER  "), Some(("MANUFAC", "COOPER")));
        assert_eq!(keyword("[_X] a [b] c"), Some(("_X", "a [b] c")));
        assert_eq!(keyword("no keyword"), None);
        assert_eq!(keyword("[] empty"), None);
    }

    #[test]
    fn tilt_rule_only_at_line_start() {
        assert_eq!(tilt_line("TILT=NONE"), Some("NONE"));
        assert_eq!(tilt_line("TILT = INCLUDE "), Some("INCLUDE"));
        assert_eq!(tilt_line("TILT=lamp.tlt"), Some("lamp.tlt"));
        assert_eq!(tilt_line("[OTHER] TILT=NONE is fine"), None);
        assert_eq!(tilt_line("TILTED"), None);
    }

    #[test]
    fn text_falls_back_to_latin1() {
        assert_eq!(text(b"caf\xe9"), "café");
        assert_eq!(text("café".as_bytes()), "café");
    }

    #[test]
    fn line_col_counts_every_line_ending() {
        let s = b"a\r\nb\nc\rd";
        assert_eq!(line_col(s, 0), (1, 1));
        assert_eq!(line_col(s, 3), (2, 1));
        assert_eq!(line_col(s, 5), (3, 1));
        assert_eq!(line_col(s, 7), (4, 1));
    }

    #[test]
    fn tilt_data_rule() {
        let t = parse_tilt(b"1\n3\n0 45 90\n1 .9 .8\n").unwrap();
        assert_eq!(t.geometry, 1);
        assert_eq!(t.angles, vec![0.0, 45.0, 90.0]);
        assert_eq!(t.factors, vec![1.0, 0.9, 0.8]);
        assert!(matches!(
            parse_tilt(b"4 1 0 1"),
            Err(Error::UnknownTiltGeometry { .. })
        ));
    }

    #[test]
    fn sweep_classification() {
        use PhotometricType::*;
        assert_eq!(classify_sweep(C, &[0.0]), Ok(Sweep::Symmetric));
        assert_eq!(classify_sweep(C, &[0.0, 45.0, 90.0]), Ok(Sweep::Quadrant));
        assert_eq!(
            classify_sweep(C, &[0.0, 90.0, 180.0]),
            Ok(Sweep::BilateralC0)
        );
        assert_eq!(
            classify_sweep(C, &[90.0, 180.0, 270.0]),
            Ok(Sweep::BilateralC90)
        );
        assert_eq!(classify_sweep(C, &[0.0, 180.0, 360.0]), Ok(Sweep::Full));
        assert_eq!(classify_sweep(C, &[0.0, 120.0, 240.0]), Ok(Sweep::FullOpen));
        assert!(classify_sweep(C, &[0.0, 45.0]).is_err());
        assert_eq!(classify_sweep(B, &[0.0, 90.0]), Ok(Sweep::LateralSymmetric));
        assert_eq!(
            classify_sweep(B, &[-90.0, 0.0, 90.0]),
            Ok(Sweep::LateralFull)
        );
        assert!(classify_sweep(B, &[1.0, 90.0]).is_err());
    }

    const MINIMAL: &str = "IESNA:LM-63-2002\n[TEST] T1\nTILT=NONE\n1 1000 1 3 1 1 2 0 0 0\n1 1 10\n0 45 90\n0\n100 50 0\n";

    #[test]
    fn minimal_file() {
        let f = parse(MINIMAL.as_bytes()).unwrap();
        assert_eq!(f.version, Version::Lm63_2002);
        assert_eq!(f.keyword("test"), Some("T1"));
        assert_eq!(f.vertical_angles, vec![0.0, 45.0, 90.0]);
        assert_eq!(f.candela, vec![100.0, 50.0, 0.0]);
        assert!(f.warnings.is_empty(), "{:?}", f.warnings);
    }

    #[test]
    fn errors_name_line_and_column() {
        let bad = MINIMAL.replace("100 50 0", "100 -5 0");
        match parse(bad.as_bytes()) {
            Err(Error::NegativeCandela { line, column, .. }) => assert_eq!((line, column), (8, 5)),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn huge_count_fails_before_allocating() {
        let bad = MINIMAL.replace("1 1000 1 3 1", "1 1000 1 2000000000 1");
        assert!(matches!(
            parse(bad.as_bytes()),
            Err(Error::CountTooLarge {
                line: 4,
                column: 10,
                ..
            })
        ));
    }
}
