//! gonio's end-to-end tests: the whole chain on the libraries' public APIs, from a real
//! luminaire's IES bytes to the illuminance the renderer reads back, checked against the
//! photometry itself. Each crate tests its own part; these check that the parts agree with each
//! other (frames, units, orientation, the LDT's candela scale) when joined as a user joins them,
//! and the renderer's shadowed lux against gonio-calc's exact point-by-point calculation, each
//! an independent method for the other.
//!
//! `layering` checks the crate graph itself: the CPU crates build without the GPU stack.
//!
//! The tests sit in this library (there is nothing else in it), so the crate builds one test
//! binary.

#[cfg(test)]
mod area_picture;
#[cfg(test)]
mod harness;
#[cfg(test)]
mod ies_floor;
#[cfg(test)]
mod ies_to_floor;
#[cfg(test)]
mod layering;
#[cfg(test)]
mod renderer_vs_calc;
