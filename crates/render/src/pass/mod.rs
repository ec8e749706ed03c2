//! The render passes, one file each: the forward (lit) pass and the display pass. A shadow-depth
//! pass per light will join them here, recorded before the forward pass into the same encoder.

pub(crate) mod display;
pub(crate) mod forward;
