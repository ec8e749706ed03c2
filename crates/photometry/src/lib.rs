//! Photometry: reading IES LM-63 files into one model of luminous intensity over the sphere.
//!
//! - [`ies`]: the parser, bytes in, [`IesFile`] (the file as written, plus warnings) out;
//! - [`distribution`]: [`Distribution`], the intensity I(θ, φ) over the full sphere in the
//!   luminaire frame shared by every gonio crate, with the zonal flux;
//! - [`summary`]: [`Summary`], the numbers a lighting designer checks.
//!
//! ```
//! let bytes = b"IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 2 1 1 2 0 0 0\n1 1 0\n0 180\n0\n1000 1000\n";
//! let file = gonio_photometry::parse(bytes).unwrap();
//! let dist = gonio_photometry::Distribution::from_ies(&file);
//! // A uniform 1000 cd sphere emits 4π · 1000 lm.
//! assert!((dist.flux() - 4.0 * std::f64::consts::PI * 1000.0).abs() < 1e-6);
//! ```

pub mod distribution;
mod error;
pub mod ies;
pub mod summary;

pub use distribution::Distribution;
pub use error::Error;
pub use ies::{
    IesFile, Keyword, PhotometricType, Tilt, TiltData, Units, Version, Warning, parse, parse_tilt,
};
pub use summary::{PlanePair, Summary};
