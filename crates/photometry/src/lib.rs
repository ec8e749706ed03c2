//! Photometry: reading IES LM-63 files into one model of luminous intensity over the sphere.
