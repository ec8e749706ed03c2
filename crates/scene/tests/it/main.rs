//! The scene model's integration tests: the scene-file fixtures, loaded without a GPU.

mod scene_files;
