//! The luminaire catalogue behind `gonio catalogue`: find the real luminaire closest to a
//! distribution a designer painted (or any IES, EULUMDAT or LDT image).
//!
//! - [`entry`]: bytes of any distribution in (told apart by content), [`Entry`] rows out: the
//!   data-sheet figures (lumens, peak candela, beam and field angles, downward share, watts,
//!   efficacy, CCT, symmetry) and the shape;
//! - [`descriptor`]: the [`Shape`] descriptor (unit-flux intensity over equal-area bands of the
//!   sphere, as Fourier series in azimuth) and the distance between two, minimised over
//!   rotation about the main axis and, when asked, a reflection, with the best scale;
//! - [`index`]: the SQLite index ([`IndexWriter`] writes a new one, [`Catalogue`] opens one
//!   read-only), one row per luminaire, readable with `sqlite3`;
//! - `fence`: how a catalogue someone else made is opened (read-only, immutable, defensive,
//!   untrusted schema, bounded values) and its schema checked before a row is read;
//! - [`search`]: [`Catalogue::search`], SQL `WHERE` filters then ranking of the streamed rows.
//!
//! It takes bytes and database paths; walking folders, printing and renaming files into place
//! belong to the front end (`gonio catalogue` in gonio-cli).

pub mod descriptor;
pub mod entry;
mod error;
mod fence;
pub mod index;
pub mod search;

pub use descriptor::{Match, Shape};
pub use entry::{Entry, Source, describe, query_shape, read_source};
pub use error::Error;
pub use fence::MAX_VALUE_BYTES;
pub use index::{Catalogue, IndexWriter, KnownFile, content_hash};
pub use search::{Filters, Hit, Range, SearchOptions, SearchStats};
