//! The table of primitive kinds: one row per kind, the source that every per-kind place is
//! derived from or checked against. Adding a kind starts here: the compiler then names every
//! exhaustive `match` on it (codes, counts, dispatch, the hit's magnitude), and
//! `tests/shape_table.rs` names each GLSL and host place that still lacks it
//! (docs/architecture.md has the checklist).

use crate::layout::{binding, code};

/// Which kind of primitive a hit or BVH reference is (the kernel's SHAPE_* codes).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ShapeKind {
    Plane,
    Sphere,
    Triangle,
    Cuboid,
    Cylinder,
    Cone,
}

impl ShapeKind {
    /// Every kind, in SHAPE_* code order.
    pub const ALL: [ShapeKind; code::SHAPE_KINDS as usize] =
        [Self::Plane, Self::Sphere, Self::Triangle, Self::Cuboid, Self::Cylinder, Self::Cone];
    /// The kinds with a bounding box (in the BVH), in the order the linear loops visit them.
    pub const BOUNDED: [ShapeKind; 5] = [Self::Sphere, Self::Triangle, Self::Cuboid, Self::Cylinder, Self::Cone];

    pub const fn code(self) -> u32 {
        match self {
            Self::Plane => code::SHAPE_PLANE,
            Self::Sphere => code::SHAPE_SPHERE,
            Self::Triangle => code::SHAPE_TRIANGLE,
            Self::Cuboid => code::SHAPE_CUBOID,
            Self::Cylinder => code::SHAPE_CYLINDER,
            Self::Cone => code::SHAPE_CONE,
        }
    }

    /// The scene set's binding that holds this kind's primitives.
    pub const fn binding(self) -> u32 {
        binding::SHAPES + self.code()
    }

    pub fn from_code(c: u32) -> Option<ShapeKind> {
        Self::ALL.into_iter().find(|k| k.code() == c)
    }

    /// The kind's name in the kernel and the host: `hit_NAME`, `SHAPE_NAME`, the buffer `NAMEs`,
    /// `HAS_NAMEs`.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Plane => "plane",
            Self::Sphere => "sphere",
            Self::Triangle => "triangle",
            Self::Cuboid => "cuboid",
            Self::Cylinder => "cylinder",
            Self::Cone => "cone",
        }
    }

    /// The scene file's `"type"` for it (scene-format.md; a mesh's triangles are `"mesh"`).
    pub const fn json_type(self) -> &'static str {
        match self {
            Self::Cuboid => "box",
            other => other.name(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_the_table_order_and_round_trip() {
        for (i, k) in ShapeKind::ALL.into_iter().enumerate() {
            assert_eq!(k.code(), i as u32, "{k:?}");
            assert_eq!(ShapeKind::from_code(k.code()), Some(k));
        }
        assert_eq!(ShapeKind::from_code(ShapeKind::ALL.len() as u32), None);
        let bounded: Vec<_> = ShapeKind::ALL.into_iter().filter(|k| *k != ShapeKind::Plane).collect();
        assert_eq!(bounded, ShapeKind::BOUNDED, "every kind but the plane is bounded");
    }
}
