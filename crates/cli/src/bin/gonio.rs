//! `gonio`: inspect, render and view goniometric lighting.
fn main() {}
