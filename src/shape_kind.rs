//! The kind of a primitive: `ShapeKind`, generated in src/layout.rs from the kind table
//! (src/shape_table.rs), where a new kind starts.

pub use crate::layout::ShapeKind;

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
