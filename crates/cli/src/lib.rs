//! Shared plumbing for the `gonio` and `ies2ldt` binaries: file access, exit codes, output.

pub mod convert;
pub mod diagram;
