//! Golden-image tests, written once for every crate that has them: an RGB8 picture is compared
//! with a committed reference PNG by the mean of NVIDIA's FLIP error (a perceptual difference in
//! [0, 1]; identical images give 0).
//!
//! A missing reference is a failure, as a mismatch is: references are written only when asked,
//! with `UPDATE_GOLDEN=1` in the environment (as rust-analyzer's `UPDATE_EXPECT=1`), and then the
//! call says that it wrote one ([`Outcome::Written`]) so the test can report it. On a mismatch the
//! picture and the FLIP error map are written as `NAME-actual.png` and `NAME-difference.png`
//! (NAME being the reference's file stem) beside the reference or into a folder of the caller's,
//! and the error names both files. Every file is written atomically with gonio-files.
//!
//! ```no_run
//! let picture = image::RgbImage::new(64, 64);
//! match gonio_golden::Golden::new("fixtures/golden/room/reference.png").check(&picture) {
//!     Ok(gonio_golden::Outcome::Matched { .. }) => {}
//!     Ok(gonio_golden::Outcome::Written { reference }) => {
//!         eprintln!("wrote {}", reference.display())
//!     }
//!     Err(e) => panic!("{e}"),
//! }
//! ```

use std::ffi::OsStr;
use std::path::{Path, PathBuf};

use image::RgbImage;

/// The mean FLIP error accepted by default: well above the scatter of one adapter's runs, far
/// below any visible change (a shifted gradient scores above 0.1).
pub const DEFAULT_TOLERANCE: f32 = 0.02;

/// The environment variable that asks for references to be written.
pub const UPDATE_VAR: &str = "UPDATE_GOLDEN";

/// What a passing check did.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// The picture matches the reference.
    Matched {
        /// The mean FLIP error, below the tolerance.
        mean: f32,
    },
    /// Asked to by `UPDATE_GOLDEN`, the check wrote the reference (it was missing or differed).
    Written {
        /// The reference written.
        reference: PathBuf,
    },
}

/// Why a check failed.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// There is no reference to compare with.
    #[error(
        "{}: no reference image; run with {UPDATE_VAR}=1 to write this picture as the reference",
        reference.display()
    )]
    Missing {
        /// The reference looked for.
        reference: PathBuf,
    },
    /// The picture differs from the reference by more than the tolerance.
    #[error(
        "{name}: mean FLIP error {mean:.4} ≥ {tolerance}; see {} and {}",
        actual.display(), difference.display()
    )]
    Mismatch {
        /// What was compared (the reference's file stem, or the caller's name).
        name: String,
        /// The mean FLIP error.
        mean: f32,
        /// The largest mean accepted.
        tolerance: f32,
        /// The picture, written for inspection.
        actual: PathBuf,
        /// The FLIP error map (magma colours), written for inspection.
        difference: PathBuf,
    },
    /// The picture and the reference are not the same size.
    #[error(
        "{name}: the picture is {}×{}, the reference {}×{}; see {}",
        got.0, got.1, want.0, want.1, actual.display()
    )]
    Size {
        /// What was compared.
        name: String,
        /// The picture's width and height.
        got: (u32, u32),
        /// The reference's width and height.
        want: (u32, u32),
        /// The picture, written for inspection.
        actual: PathBuf,
    },
    /// The reference exists but cannot be decoded.
    #[error("{}: cannot read the reference image: {source}", path.display())]
    Read {
        /// The reference.
        path: PathBuf,
        /// The decoder's error.
        #[source]
        source: image::ImageError,
    },
    /// A reference or a diagnostic picture could not be written.
    #[error(transparent)]
    Write(#[from] gonio_files::Error),
}

/// Whether a value of `UPDATE_GOLDEN` asks for references to be written: any value but empty or
/// `0`.
pub fn update_requested(value: Option<&OsStr>) -> bool {
    value.is_some_and(|v| !v.is_empty() && v != "0")
}

/// The mean FLIP error between two pictures of the same size (`None` if the sizes differ).
pub fn flip_mean(a: &RgbImage, b: &RgbImage) -> Option<f32> {
    flip(a, b).map(|(mean, _)| mean)
}

/// A check of pictures against one reference PNG.
#[derive(Debug, Clone)]
pub struct Golden {
    reference: PathBuf,
    tolerance: f32,
    diagnostics: Option<PathBuf>,
    update: bool,
}

impl Golden {
    /// A check against `reference`, with [`DEFAULT_TOLERANCE`], diagnostics beside the reference,
    /// and updating as `UPDATE_GOLDEN` says.
    pub fn new(reference: impl Into<PathBuf>) -> Golden {
        Golden {
            reference: reference.into(),
            tolerance: DEFAULT_TOLERANCE,
            diagnostics: None,
            update: update_requested(std::env::var_os(UPDATE_VAR).as_deref()),
        }
    }

    /// The largest mean FLIP error accepted.
    pub fn tolerance(mut self, tolerance: f32) -> Golden {
        self.tolerance = tolerance;
        self
    }

    /// Writes `NAME-actual.png` and `NAME-difference.png` into `folder` instead of beside the
    /// reference (the folder is created).
    pub fn diagnostics_in(mut self, folder: impl Into<PathBuf>) -> Golden {
        self.diagnostics = Some(folder.into());
        self
    }

    /// Whether a missing or differing reference is (re)written instead of failing; by default
    /// what `UPDATE_GOLDEN` says.
    pub fn update(mut self, update: bool) -> Golden {
        self.update = update;
        self
    }

    /// Compares `actual` with the reference.
    pub fn check(&self, actual: &RgbImage) -> Result<Outcome, Error> {
        let name = self
            .reference
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "golden".into());
        let folder = match &self.diagnostics {
            Some(d) => d.clone(),
            None => gonio_files::folder_of(&self.reference).to_path_buf(),
        };
        let failure = if self.reference.exists() {
            let want = image::open(&self.reference)
                .map_err(|source| Error::Read {
                    path: self.reference.clone(),
                    source,
                })?
                .into_rgb8();
            match compare(&name, actual, &want, self.tolerance, &folder, self.update) {
                Ok(mean) => return Ok(Outcome::Matched { mean }),
                Err(e) => e,
            }
        } else {
            Error::Missing {
                reference: self.reference.clone(),
            }
        };
        if !self.update {
            return Err(failure);
        }
        write_png(&self.reference, actual)?;
        Ok(Outcome::Written {
            reference: self.reference.clone(),
        })
    }
}

/// Compares two pictures made in the test (no reference file): `Ok(mean)` below `tolerance`, else
/// `NAME-actual.png`, `NAME-expected.png` and `NAME-difference.png` are written into `folder` (it
/// is created) and the error names them.
pub fn compare_images(
    name: &str,
    actual: &RgbImage,
    expected: &RgbImage,
    tolerance: f32,
    folder: &Path,
) -> Result<f32, Error> {
    let result = compare(name, actual, expected, tolerance, folder, false);
    if result.is_err() {
        write_png(&folder.join(format!("{name}-expected.png")), expected)?;
    }
    result
}

/// The comparison behind both entry points. With `dry` set nothing is written: the caller is
/// about to replace the reference.
fn compare(
    name: &str,
    actual: &RgbImage,
    want: &RgbImage,
    tolerance: f32,
    folder: &Path,
    dry: bool,
) -> Result<f32, Error> {
    let actual_path = folder.join(format!("{name}-actual.png"));
    let Some((mean, error)) = flip(want, actual) else {
        if !dry {
            write_png(&actual_path, actual)?;
        }
        return Err(Error::Size {
            name: name.into(),
            got: actual.dimensions(),
            want: want.dimensions(),
            actual: actual_path,
        });
    };
    if mean < tolerance {
        return Ok(mean);
    }
    let difference = folder.join(format!("{name}-difference.png"));
    if !dry {
        let (w, h) = actual.dimensions();
        let map = RgbImage::from_raw(w, h, error.apply_color_lut(&nv_flip::magma_lut()).to_vec())
            .expect("FLIP returns one colour per pixel");
        write_png(&actual_path, actual)?;
        write_png(&difference, &map)?;
    }
    Err(Error::Mismatch {
        name: name.into(),
        mean,
        tolerance,
        actual: actual_path,
        difference,
    })
}

/// FLIP of `test` against `reference`: the mean and the error map, or `None` for different sizes.
fn flip(reference: &RgbImage, test: &RgbImage) -> Option<(f32, nv_flip::FlipImageFloat)> {
    if reference.dimensions() != test.dimensions() {
        return None;
    }
    let (w, h) = reference.dimensions();
    let error = nv_flip::flip(
        nv_flip::FlipImageRgb8::with_data(w, h, reference.as_raw()),
        nv_flip::FlipImageRgb8::with_data(w, h, test.as_raw()),
        nv_flip::DEFAULT_PIXELS_PER_DEGREE,
    );
    Some((nv_flip::FlipPool::from_image(&error).mean(), error))
}

/// Writes `img` as a PNG, atomically, creating its folder.
fn write_png(path: &Path, img: &RgbImage) -> Result<(), Error> {
    let folder = gonio_files::folder_of(path);
    std::fs::create_dir_all(folder).map_err(|source| gonio_files::Error::Io {
        path: path.to_path_buf(),
        what: "cannot create its folder",
        source,
    })?;
    gonio_files::write_with(path, gonio_files::Overwrite::Replace, |w| {
        use image::ImageEncoder;
        image::codecs::png::PngEncoder::new(w)
            .write_image(
                img.as_raw(),
                img.width(),
                img.height(),
                image::ExtendedColorType::Rgb8,
            )
            .map_err(std::io::Error::other)
    })?;
    Ok(())
}

#[cfg(test)]
mod tests;
