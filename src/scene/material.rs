//! A material as the scene model holds it (f64, scene-format.md §1): its kinds, and `Material`
//! with its defaults, its keys and its reader, all made from the table of parameters
//! (src/material_params.rs).

use super::error::SceneError;
use super::json::{Node, Reader};
use crate::layout::{code, AsUint};
use glam::DVec3;

/// The checker tile size of a material that names none: the scene's `vkray.checkerSize`, which
/// defaults to this.
pub const DEFAULT_CHECKER_SIZE: f64 = 8.0;

/// An enum a material holds: each value with its kernel code and every spelling a scene file may
/// use for it (the 2018 and the 2023 assignment's).
macro_rules! coded_enum {
    ($(#[$meta:meta])* pub enum $name:ident { $($variant:ident = $code:expr, [$($text:literal),+],)* }) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum $name {
            $($variant,)*
        }

        impl $name {
            /// Each spelling with its value, for the scene reader.
            pub const NAMES: &'static [(&'static str, $name)] = &[$($(($text, $name::$variant)),+),*];
        }

        impl AsUint for $name {
            fn as_uint(self) -> u32 {
                match self {
                    $($name::$variant => $code,)*
                }
            }
        }
    };
}

coded_enum! {
    pub enum MaterialKind {
        Basic = code::KIND_BASIC, ["BASIC_MATERIAL", "BASICMATERIAL"],
        Lambert = code::KIND_LAMBERT, ["LAMBERT_MATERIAL", "LAMBERTMATERIAL"],
        Phong = code::KIND_PHONG, ["PHONG_MATERIAL", "PHONGMATERIAL"],
    }
}

coded_enum! {
    pub enum ReflectType {
        None = code::REFLECT_NONE, ["NONE_REFLECT", "NONEREFLECT"],
        Mirror = code::REFLECT_MIRROR, ["MIRROR_REFLECT", "MIRRORREFLECT"],
        Glass = code::REFLECT_GLASS, ["GLASS_REFLECT", "GLASSREFLECT"],
    }
}

coded_enum! {
    pub enum Special {
        None = code::SPECIAL_NONE, ["NONE"],
        Checkerboard = code::SPECIAL_CHECKERBOARD, ["CHECKERBOARD"],
        Perlin = code::SPECIAL_PERLIN, ["MY_SPECIAL", "MYSPECIAL"],
    }
}

/// A parameter's type in the model: every number f64, a vector DVec3, a `uint` its own type.
macro_rules! model_type {
    (real) => {
        f64
    };
    (float) => {
        f64
    };
    (vec3r) => {
        DVec3
    };
    (uint $t:ident) => {
        $t
    };
}

macro_rules! model_material {
    ($($(#[$meta:meta])* $field:ident : $ft:ident $($model:ident)? = $key:literal $read:ident $(($($arg:expr),*))? or $default:expr;)*) => {
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub struct Material {
            $($(#[$meta])* pub $field: model_type!($ft $($model)?),)*
        }

        impl Default for Material {
            /// The defaults of scene-format.md §1, over which a scene's material is read.
            fn default() -> Self {
                Material { $($field: $default),* }
            }
        }

        impl Material {
            /// Each parameter's key in a scene file's material.
            pub const KEYS: &'static [&'static str] = &[$($key),*];

            /// A scene file's material `n` over `self`: each key present replaces its parameter,
            /// checked by its reader.
            pub(super) fn read(mut self, r: &mut Reader, n: &Node) -> Result<Material, SceneError> {
                let m = r.object(n, Self::KEYS)?;
                $(
                    if let Some(v) = r.field(n, m, $key) {
                        self.$field = r.$read(&v $($(, $arg)*)?)?;
                    }
                )*
                Ok(self)
            }
        }
    };
}

material_params!(model_material);
