//! The interactive gonio viewer: `gonio view` (edit a scene's luminaires and see the result at
//! once) and `gonio preview` (paint an LDT, watch it light the test room as you save).
//!
//! Unlike the other library crates this one is a front end: it opens windows, reads the files a
//! user points it at and watches them, and writes the scene back on Ctrl+S. Everything that can be
//! is plain data, tested without a window:
//!
//! - [`state`]: the lights as edited, validated edits, solo and master switch, GPU layer plans.
//! - [`writeback`]: the edited lights written into the scene's TOML keeping comments and order.
//!   [`writeback_arrays`]: the edited arrays into their `[[array]]` tables, and Ctrl+S's whole writer.
//! - [`watch`]: a file watched with notify, debounced, keeping the last good value on a bad save.
//! - [`polar`]: the luminaire's polar diagram (C0–C180, C90–C270) for the panel.
//! - [`camera`]: orbit and fly navigation producing the renderer's camera model.
//! - [`grids`]: the scene's calculation grids, computed by gonio-calc on a worker thread;
//!   [`grid_view`]: their figures in the panel and their false colour over the 3D view.
//! - [`lumens`]: a light's flux in lumens beside its dimmer, typed lumens moving the dimmer.
//! - [`catalogue`]: `--catalogue`: the five catalogue luminaires nearest a light, searched on a
//!   worker thread, and a picked one swapped in (turned to match) and saved as `photometry`.
//! - [`preview_figures`]: the painted distribution's figures after each save, and the pointer's
//!   θ, φ and candela over the LDT image.
//! - [`edit`]: adding a luminaire by clicking a surface, aim at, copy, delete, rename,
//!   several lights selected at once, and undo and redo of every edit.
//! - [`session`]: loading a scene, or the built-in test room for a previewed file.
//! - [`ui`]: the egui panel; [`app`]: the window, the frame loop and gonio-render's pipeline.

pub mod app;
pub mod camera;
pub mod catalogue;
pub mod edit;
pub mod error;
pub mod fill;
pub mod grid_view;
pub mod grids;
pub mod lumens;
pub mod polar;
pub mod preview_figures;
pub mod session;
pub mod state;
pub mod ui;
pub mod watch;
pub mod worker;
pub mod writeback;
pub mod writeback_arrays;

pub use app::{Launch, Logger, Options, Report, run};
pub use error::Error;
