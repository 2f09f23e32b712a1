//! What a render writes and reads back: image files (atomic, by extension: `image_out`,
//! `image_format`), the AOVs (`aov`: EXR), and image comparison (`compare`).

pub mod aov;
pub mod compare;
pub mod image_format;
pub mod image_out;
