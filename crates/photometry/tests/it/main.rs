//! The photometry crate's integration tests, one binary with a module per subject.

mod common;
mod corpus;
mod eulumdat;
mod fixtures;
mod model;
mod robustness;
mod roundtrip;
