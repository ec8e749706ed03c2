//! Editing the list of lights in the viewer: adding a luminaire by clicking a surface, aiming at
//! a clicked point, copying, deleting and renaming, several lights selected at once, and undo.
//!
//! Plain data, tested without a window: [`history`] (undo and redo over the list's states),
//! [`selection`] (which lights an edit goes to, and how one edit fans out to all of them),
//! [`picking`] (the camera's ray through a pixel against the scene's triangles, and the pose of a
//! luminaire mounted where it hits). The egui side (the panel's "Edit" section and the clicks and
//! rectangle drags in the 3D view) is part of the panel, `ui/edit.rs`.

pub mod history;
pub mod picking;
pub mod selection;
