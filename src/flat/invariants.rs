//! What a flattened scene promises the kernel, checked: every number finite (after rounding to
//! the working precision), unit plane normals, well-formed shapes, every material and object
//! index in range, and a BVH whose nodes and references are in bounds and cover each bounded
//! primitive exactly once. The loader's validation exists so that this always holds; the fuzz
//! targets (fuzz/) and tests assert it on whatever loads.

use crate::flat::SceneData;
use crate::layout::code;
use crate::real::{Real, Vector};
use crate::shape_kind::ShapeKind;

impl<R: Real> SceneData<R> {
    /// The first few broken promises, or Ok.
    pub fn check_invariants(&self) -> Result<(), String> {
        let mut bad = vec![];
        let mut fail = |what: String| {
            if bad.len() < 8 {
                bad.push(what)
            }
        };
        let num = |x: R| x.to_f64().is_finite();
        let vec = |v: R::V| v.to_dvec3().is_finite();
        for (name, v) in [("eye", self.eye), ("forward", self.forward), ("right", self.right), ("up", self.up)] {
            if !vec(v) {
                fail(format!("camera {name} {:?} is not finite", v.to_dvec3()));
            }
        }
        if !(num(self.eps) && self.eps > R::ZERO) {
            fail(format!("eps {} is not a positive number", self.eps.to_f64()));
        }
        if !(self.spp >= 1 && self.spp_columns * self.spp_columns >= self.spp) {
            fail(format!("spp {} in {} columns", self.spp, self.spp_columns));
        }
        if self.shadow_samples > 0 && !(num(self.shadow_radius) && self.shadow_radius >= R::ZERO) {
            fail(format!("soft-shadow radius {}", self.shadow_radius.to_f64()));
        }
        let materials = self.materials.len() as u32;
        for (i, m) in self.materials.iter().enumerate() {
            if !m.is_finite() {
                fail(format!("material {i} has a number that is not finite"));
            }
        }
        for (i, l) in self.lights.iter().enumerate() {
            if !(vec(l.pos) && vec(l.color) && num(l.intensity) && num(l.attenuate) && l.attenuate > R::ZERO) {
                fail(format!("light {i}: position, colour, intensity or attenuate is not finite (or attenuate <= 0)"));
            }
        }
        // One material per object, in file order: an object index is a material index. Each
        // shape checks its own numbers (FlatShape::problem).
        for kind in ShapeKind::ALL {
            let list = self.shapes(kind);
            let name = kind.json_type();
            for i in 0..list.len() {
                let (object, material) = list.object_material(i);
                if object >= materials || material >= materials || object == code::NO_OBJECT {
                    fail(format!("{name} {i}: object {object} / material {material} of {materials}"));
                }
                if let Some(problem) = list.shape(i).problem() {
                    fail(format!("{name} {i}: {problem}"));
                }
            }
        }
        if self.use_bvh {
            self.check_bvh(&mut fail);
        }
        if bad.is_empty() {
            Ok(())
        } else {
            Err(bad.join("; "))
        }
    }

    fn check_bvh(&self, fail: &mut dyn FnMut(String)) {
        let nodes = &self.bvh.nodes;
        let refs = &self.bvh.refs;
        if nodes.is_empty() {
            return fail("the BVH is used but has no nodes".into());
        }
        let lens = ShapeKind::BOUNDED.map(|k| (k.code(), self.count(k)));
        let mut seen = std::collections::HashMap::new();
        for (i, n) in nodes.iter().enumerate() {
            let (lo, hi) = (glam::Vec3::from(n.min_corner), glam::Vec3::from(n.max_corner));
            if !(lo.is_finite() && hi.is_finite() && lo.cmple(hi).all()) {
                fail(format!("BVH node {i}: box {lo:?} {hi:?} not finite or not ordered"));
            }
            if n.count == 0 {
                if n.first == 0 || n.first as usize + 1 >= nodes.len() {
                    fail(format!("BVH node {i}: children {} and {} of {} nodes", n.first, n.first + 1, nodes.len()));
                }
                continue;
            }
            let Some(leaf) = refs.get(n.first as usize..n.first as usize + n.count as usize) else {
                fail(format!("BVH node {i}: refs {}..+{} of {}", n.first, n.count, refs.len()));
                continue;
            };
            for &r in leaf {
                let (kind, index) = (r >> code::BVH_KIND_SHIFT, r & code::BVH_INDEX_MASK);
                match lens.iter().find(|(k, _)| *k == kind) {
                    Some((_, len)) if (index as usize) < *len => *seen.entry(r).or_insert(0) += 1,
                    _ => fail(format!("BVH node {i}: reference {r:#x} (kind {kind}, index {index}) out of range")),
                }
            }
        }
        // A tree: every node reached from the root exactly once (no cycle, no shared child), so
        // the kernel's traversal ends and visits each primitive's leaf once.
        let mut reached = vec![0u8; nodes.len()];
        let mut stack = vec![0usize];
        while let Some(i) = stack.pop() {
            reached[i] = reached[i].saturating_add(1);
            if reached[i] > 1 {
                fail(format!("BVH node {i} is reached twice"));
                break;
            }
            let n = &nodes[i];
            if n.count == 0 && n.first != 0 && (n.first as usize + 1) < nodes.len() {
                stack.extend([n.first as usize, n.first as usize + 1]);
            }
        }
        if let Some(i) = reached.iter().position(|&r| r == 0) {
            fail(format!("BVH node {i} is not reached from the root"));
        }
        let bounded: usize = lens.iter().map(|(_, n)| n).sum();
        if seen.len() != bounded || seen.values().any(|&n| n != 1) {
            fail(format!("the BVH references {} distinct primitives (some more than once?) of {bounded}", seen.len()));
        }
    }
}
