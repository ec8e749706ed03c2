//! Light Distribution Textures.
