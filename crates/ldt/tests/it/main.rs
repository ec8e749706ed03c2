//! gonio-ldt's integration tests, one test binary with a module per concern (each separate
//! binary is linked again): [`corpus`] bakes every IES fixture and checks it against the
//! photometry, [`fixtures`] walks `fixtures/ldt/`, [`imagemagick`] checks another program reads
//! our files, [`robustness`] feeds the decoders garbage.

mod corpus;
mod fixtures;
mod imagemagick;
mod robustness;
