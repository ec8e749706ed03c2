//! The render passes, one file each: the shadow-depth pass (faces of the lights' cube maps,
//! recorded first), the forward (lit) pass and the display pass, all into one encoder.

pub(crate) mod display;
pub mod forward;
pub(crate) mod shadow;
