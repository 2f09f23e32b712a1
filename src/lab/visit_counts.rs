//! Where a CPU frame's rays go in the wide tree (docs/cpu-speed.md): per camera ray through a
//! pixel's centre and per hard shadow ray from its hit to each light's centre, the wide nodes
//! tested, the leaves opened and the primitives tested.

use crate::flat::SceneData;
use crate::layout::code;
use crate::reference::scene_hit::{hit_kind, no_hit, with_spawn_error, Hit, ShapeKind, NO_OBJECT};
use crate::reference::shadows::{shadow_origin, shadow_query};
use crate::reference::shapes::Ray;
use crate::reference::spawn::spawn_t_min;
use crate::reference::trace::{camera_ray, surface_facing, Camera};

/// Sums over `rays` rays.
#[derive(Debug, Default, Clone, Copy)]
pub struct Visits {
    pub rays: u64,
    pub nodes: u64,
    pub leaves: u64,
    pub primitives: u64,
}

impl Visits {
    /// Per ray: (nodes, leaves, primitives).
    pub fn per_ray(&self) -> (f64, f64, f64) {
        let n = self.rays.max(1) as f64;
        (self.nodes as f64 / n, self.leaves as f64 / n, self.primitives as f64 / n)
    }
}

/// One query through the wide tree (the scene's own unbounded list, planes, is not counted).
fn counted(scene: &SceneData<f32>, ray: &Ray<f32>, t_min: f32, t_max: f32, any: bool, v: &mut Visits) -> Hit<f32> {
    let mut best = no_hit(t_max);
    let Some(wide) = &scene.wide else { return best };
    v.rays += 1;
    v.nodes += u64::from(wide.traverse(ray.origin, ray.dir, t_min, best.t, |block, count| {
        v.leaves += 1;
        for &r in &block.refs[..count] {
            v.primitives += 1;
            let kind = ShapeKind::from_code(r >> code::BVH_KIND_SHIFT).expect("a SHAPE_* code");
            hit_kind(scene, kind, ray, t_min, (r & code::BVH_INDEX_MASK) as usize, &mut best);
            if any && best.object != NO_OBJECT {
                return None;
            }
        }
        Some(best.t)
    }));
    best
}

/// (camera rays, shadow rays) of `scene`'s frame (its wide tree built here if it has none).
pub fn visit_counts(scene: &SceneData<f32>) -> (Visits, Visits) {
    let scene = &scene.clone().with_wide_tree();
    let (mut camera, mut shadow) = (Visits::default(), Visits::default());
    let cam = Camera { eye: scene.eye, forward: scene.forward, right: scene.right, up: scene.up };
    let t_spawn = spawn_t_min(scene.eps, scene.numerics.spawn_offset);
    for y in 0..scene.height {
        for x in 0..scene.width {
            let ray = camera_ray(&cam, [x, y], [scene.width, scene.height], 0.5, 0.5);
            let hit = counted(scene, &ray, scene.eps, f32::INFINITY, false, &mut camera);
            if hit.object == NO_OBJECT {
                continue;
            }
            let s = surface_facing(scene, &ray, &with_spawn_error(scene, hit));
            for light in &scene.lights {
                let origin = shadow_origin(scene, &s, light.pos);
                if let Some(q) = shadow_query(origin, light.pos, t_spawn) {
                    counted(scene, &q.ray, q.t_min, q.t_max, true, &mut shadow);
                }
            }
        }
    }
    (camera, shadow)
}
