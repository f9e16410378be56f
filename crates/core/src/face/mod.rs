//! Face analysis: the face's frame and mid-sagittal plane, automatic anthropometric landmarks
//! (Farkas names), measurements between them and a left/right Symmetry Index.
//!
//! - [`plane`]: [`Plane`], mirror reflection.
//! - [`landmark`]: [`Landmark`], [`LandmarkSet`] and its JSON file format, [`Units`].

pub mod landmark;
pub mod plane;

pub use landmark::{Landmark, LandmarkSet, Units};
pub use plane::Plane;
