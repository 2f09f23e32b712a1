//! Scene description: the model, its loader and the camera.

pub mod camera;
pub mod camera_motion;
pub mod error;
pub(crate) mod json;
pub mod load;
pub mod material;
pub mod model;
mod obj;
pub mod obj_parse;
mod suggest;

pub use camera::{CameraBasis, CameraSpec};
pub use camera_motion::CameraMotion;
pub use error::SceneError;
pub use load::{load_scene, load_scene_warning, parse_scene};
pub use model::*;
