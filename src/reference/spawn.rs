//! Where secondary rays start, mirroring glsl/spawn.glsl (Wächter & Binder, Ray Tracing Gems
//! ch. 6): the recomputed hit point moved off the surface by a fixed number of ulps.

use crate::real::{Real, Vector};

pub const SPAWN_ORIGIN: f64 = 1.0 / 32.0;
pub const SPAWN_FLOAT_SCALE: f64 = 1.0 / 65536.0;
pub const SPAWN_INT_SCALE: f64 = 256.0;

/// One coordinate moved towards the side n points to.
pub fn offset_coord<R: Real>(p: R, n: R) -> R {
    let of = (R::from_f64(SPAWN_INT_SCALE) * n).to_f64() as i32;
    let moved = p.add_ulps(if p < R::ZERO { -of } else { of });
    if p.abs() < R::from_f64(SPAWN_ORIGIN) {
        p + R::from_f64(SPAWN_FLOAT_SCALE) * n
    } else {
        moved
    }
}

/// The origin of a ray leaving the surface at p on the side that n (unit) points to.
pub fn spawn_origin<R: Real>(p: R::V, n: R::V, offset: bool) -> R::V {
    if !offset {
        return p;
    }
    R::V::new(offset_coord(p.get(0), n.get(0)), offset_coord(p.get(1), n.get(1)), offset_coord(p.get(2), n.get(2)))
}

/// The t_min of a ray that spawn_origin started.
pub fn spawn_t_min<R: Real>(eps: R, offset: bool) -> R {
    if offset {
        R::ZERO
    } else {
        eps
    }
}
