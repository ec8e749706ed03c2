//! `ies2ldt`: convert IES files to Light Distribution Textures.
fn main() {}
