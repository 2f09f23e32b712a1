//! Intersector unit tests, each run in f32 and f64. Tolerances: the scenes here have coordinates
//! of order 10, so f32 results are good to a few ulps of 10 (~1e-5); 1e-4 leaves margin for the
//! square root and the division of the quadratic roots. f64 is held to 1e-9.

use super::SurfaceHit;
use super::{intersect_cuboid as box_hit, intersect_plane as plane_hit, Ray};
use crate::real::{Real, Vector};

// The tests below speak in (t, normal); every variant of a shape must agree on them, so the
// wrappers run each and compare (same tolerance as the checks).
fn tn<R: Real>(h: Option<SurfaceHit<R>>) -> Option<(R, R::V)> {
    h.map(|h| (h.t, h.normal))
}

fn agree<R: Real>(a: Option<SurfaceHit<R>>, b: Option<SurfaceHit<R>>, what: &str) -> Option<(R, R::V)> {
    // A cone's apex is a double root, where the unshifted solve is only good to ~sqrt(ulp)
    // (see the apex check below): the variants are compared at that scale there.
    let tol = if what == "cone" { tol::<R>().max(4.0 * sqrt_ulp::<R>()) } else { tol::<R>() };
    match (a, b) {
        (Some(x), Some(y)) => {
            assert!((x.t.to_f64() - y.t.to_f64()).abs() <= tol * x.t.to_f64().abs().max(1.0), "{what}: {x:?} vs {y:?}");
            assert!((x.point - y.point).to_dvec3().length() <= tol * 10.0, "{what}: {x:?} vs {y:?}");
        }
        (None, None) => {}
        (x, y) => panic!("{what}: variants disagree: {x:?} vs {y:?}"),
    }
    tn(a)
}

fn intersect_plane<R: Real>(ray: &Ray<R>, n: R::V, d: R, t_min: R) -> Option<(R, R::V)> {
    tn(plane_hit(ray, n, d, t_min))
}

fn intersect_cuboid<R: Real>(ray: &Ray<R>, lo: R::V, hi: R::V, t_min: R) -> Option<(R, R::V)> {
    tn(box_hit(ray, lo, hi, t_min))
}

fn intersect_sphere<R: Real>(ray: &Ray<R>, c: R::V, r: R, t_min: R) -> Option<(R, R::V)> {
    agree(super::intersect_sphere_stable(ray, c, r, t_min), super::intersect_sphere_naive(ray, c, r, t_min), "sphere")
}

fn intersect_cylinder<R: Real>(ray: &Ray<R>, b: R::V, t: R::V, r: R, t_min: R) -> Option<(R, R::V)> {
    agree(
        super::intersect_cylinder_shifted(ray, b, t, r, t_min),
        super::intersect_cylinder(ray, b, t, r, t_min),
        "cylinder",
    )
}

fn intersect_cone<R: Real>(ray: &Ray<R>, b: R::V, t: R::V, r: R, t_min: R) -> Option<(R, R::V)> {
    agree(super::intersect_cone_shifted(ray, b, t, r, t_min), super::intersect_cone(ray, b, t, r, t_min), "cone")
}

fn intersect_disc<R: Real>(ray: &Ray<R>, c: R::V, n: R::V, r: R, t_min: R) -> Option<R> {
    super::intersect_disc(ray, c, n, r, t_min).map(|h| h.t)
}

type TriangleTest<R> = fn(&Ray<R>, <R as Real>::V, <R as Real>::V, <R as Real>::V, R) -> Option<SurfaceHit<R>>;

fn triangle_tests<R: Real>() -> [TriangleTest<R>; 3] {
    [
        super::intersect_triangle_algebraic::<R>,
        super::intersect_triangle_geometric::<R>,
        super::intersect_triangle_watertight::<R>,
    ]
}

fn v<R: Real>(x: f64, y: f64, z: f64) -> R::V {
    R::V::new(R::from_f64(x), R::from_f64(y), R::from_f64(z))
}

fn ray<R: Real>(o: [f64; 3], d: [f64; 3]) -> Ray<R> {
    Ray { origin: v::<R>(o[0], o[1], o[2]), dir: v::<R>(d[0], d[1], d[2]).unit() }
}

fn tol<R: Real>() -> f64 {
    if R::NAME == "f32" {
        1e-4
    } else {
        1e-9
    }
}

fn close<R: Real>(a: R, b: f64) {
    assert!((a.to_f64() - b).abs() <= tol::<R>() * b.abs().max(1.0), "{} got {a:?}, want {b}", R::NAME);
}

fn close_v<R: Real>(a: R::V, b: [f64; 3]) {
    let d = a.to_dvec3() - glam::DVec3::from_array(b);
    assert!(d.length() <= tol::<R>(), "{} got {a:?}, want {b:?}", R::NAME);
}

fn sqrt_ulp<R: Real>() -> f64 {
    if R::NAME == "f32" {
        2.0f64.powi(-12)
    } else {
        2.0f64.powi(-26)
    }
}

fn eps<R: Real>() -> R {
    R::from_f64(1e-3)
}

macro_rules! both {
    ($($name:ident),*) => {
        mod f32_ { $(#[test] fn $name() { super::$name::<f32>() })* }
        mod f64_ { $(#[test] fn $name() { super::$name::<f64>() })* }
    };
}

both!(
    plane_hits_and_misses,
    sphere_roots,
    sphere_spawned_ray_is_not_rehit,
    triangle_tests_agree,
    triangle_degenerate,
    box_faces,
    cylinder_side_caps_inside,
    cone_side_apex_cap_nappe,
    disc_rim
);

fn plane_hits_and_misses<R: Real>() {
    let n = v::<R>(0.0, 1.0, 0.0);
    let (t, normal) =
        intersect_plane(&ray::<R>([0.0, 5.0, 0.0], [0.0, -1.0, 0.0]), n, R::from_f64(-2.0), eps()).unwrap();
    close(t, 7.0);
    close_v::<R>(normal, [0.0, 1.0, 0.0]);
    // Parallel: denominator exactly zero.
    assert!(intersect_plane(&ray::<R>([0.0, 5.0, 0.0], [1.0, 0.0, 0.0]), n, R::from_f64(-2.0), eps()).is_none());
    // Behind the origin.
    assert!(intersect_plane(&ray::<R>([0.0, 5.0, 0.0], [0.0, 1.0, 0.0]), n, R::from_f64(-2.0), eps()).is_none());
    // Grazing but not parallel: far, finite hit.
    let (t, _) = intersect_plane(&ray::<R>([0.0, 1.0, 0.0], [1.0, -1e-3, 0.0]), n, R::ZERO, eps()).unwrap();
    close(t, (1.0f64 + 1e6).sqrt() * 1.0);
}

fn sphere_roots<R: Real>() {
    let c = v::<R>(0.0, 0.0, 10.0);
    let r = R::from_f64(2.0);
    let (t, n) = intersect_sphere(&ray::<R>([0.0, 0.0, 0.0], [0.0, 0.0, 1.0]), c, r, eps()).unwrap();
    close(t, 8.0);
    close_v::<R>(n, [0.0, 0.0, -1.0]);
    // From the centre (inside): the far root, outward normal.
    let (t, n) = intersect_sphere(&ray::<R>([0.0, 0.0, 10.0], [0.0, 1.0, 0.0]), c, r, eps()).unwrap();
    close(t, 2.0);
    close_v::<R>(n, [0.0, 1.0, 0.0]);
    // Miss, and sphere behind.
    assert!(intersect_sphere(&ray::<R>([0.0, 3.0, 0.0], [0.0, 0.0, 1.0]), c, r, eps()).is_none());
    assert!(intersect_sphere(&ray::<R>([0.0, 0.0, 0.0], [0.0, 0.0, -1.0]), c, r, eps()).is_none());
    // Tangent: the ray at distance exactly r touches the sphere at one point (disc = 0).
    let (t, n) = intersect_sphere(&ray::<R>([0.0, 2.0, 0.0], [0.0, 0.0, 1.0]), c, r, eps()).unwrap();
    close(t, 10.0);
    close_v::<R>(n, [0.0, 1.0, 0.0]);
}

fn sphere_spawned_ray_is_not_rehit<R: Real>() {
    // A ray reflected off the sphere leaves from its own hit point and must not see the sphere.
    let c = v::<R>(1.0, -2.0, 6.0);
    let r = R::from_f64(3.0);
    // Aim at points spread over the visible cap: the centre plus offsets of up to 0.9 r.
    for (i, off) in [[0.0, 0.0], [2.5, 0.0], [-1.0, 2.0], [1.5, -2.2], [0.3, 2.6]].iter().enumerate() {
        let d = [1.0 + off[0], -2.0 + off[1], 11.0];
        let first = ray::<R>([0.0, 0.0, -5.0], d);
        let (t, n) = intersect_sphere(&first, c, r, eps()).unwrap_or_else(|| panic!("ray {i} must hit"));
        let p = first.origin + first.dir * t;
        let out = Ray { origin: p, dir: crate::reference::optics::reflect_dir::<R>(first.dir, n) };
        assert!(intersect_sphere(&out, c, r, eps()).is_none(), "ray {i} re-hit its own sphere");
    }
}

fn triangle_tests_agree<R: Real>() {
    let (a, b, c) = (v::<R>(-1.0, -1.0, 5.0), v::<R>(1.0, -1.0, 5.0), v::<R>(0.0, 1.0, 5.0));
    for test in triangle_tests::<R>() {
        let test = |r: &Ray<R>, a, b, c, t| tn(test(r, a, b, c, t));
        let (t, n) = test(&ray::<R>([0.0, 0.0, 0.0], [0.0, 0.0, 1.0]), a, b, c, eps()).unwrap();
        close(t, 5.0);
        close_v::<R>(n, [0.0, 0.0, 1.0]);
        // Two-sided: hit from behind too, same outward normal.
        let (t, n) = test(&ray::<R>([0.0, 0.0, 9.0], [0.0, 0.0, -1.0]), a, b, c, eps()).unwrap();
        close(t, 4.0);
        close_v::<R>(n, [0.0, 0.0, 1.0]);
        // Outside each edge.
        for o in [[0.0, -1.5, 0.0], [0.9, 0.5, 0.0], [-0.9, 0.5, 0.0]] {
            assert!(test(&ray::<R>(o, [0.0, 0.0, 1.0]), a, b, c, eps()).is_none(), "{o:?} is outside");
        }
        // In the triangle's plane: no hit.
        assert!(test(&ray::<R>([-5.0, 0.0, 5.0], [1.0, 0.0, 0.0]), a, b, c, eps()).is_none());
    }
}

fn triangle_degenerate<R: Real>() {
    // Collinear vertices: zero area, never hit, never NaN.
    let (a, b, c) = (v::<R>(-1.0, 0.0, 5.0), v::<R>(0.0, 0.0, 5.0), v::<R>(1.0, 0.0, 5.0));
    for test in triangle_tests::<R>() {
        let test = |r: &Ray<R>, a, b, c, t| tn(test(r, a, b, c, t));
        assert!(test(&ray::<R>([0.0, 0.0, 0.0], [0.0, 0.0, 1.0]), a, b, c, eps()).is_none());
        assert!(test(&ray::<R>([0.5, 0.0, 0.0], [0.0, 0.0, 1.0]), a, a, a, eps()).is_none());
    }
}

fn box_faces<R: Real>() {
    let (lo, hi) = (v::<R>(-1.0, -2.0, 3.0), v::<R>(1.0, 2.0, 5.0));
    // (origin, direction, t, normal)
    type Case = ([f64; 3], [f64; 3], f64, [f64; 3]);
    let cases: [Case; 5] = [
        ([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], 3.0, [0.0, 0.0, -1.0]),
        ([5.0, 0.0, 4.0], [-1.0, 0.0, 0.0], 4.0, [1.0, 0.0, 0.0]),
        ([0.0, -7.0, 4.0], [0.0, 1.0, 0.0], 5.0, [0.0, -1.0, 0.0]),
        // From inside: the far face, outward normal.
        ([0.0, 0.0, 4.0], [0.0, 1.0, 0.0], 2.0, [0.0, 1.0, 0.0]),
        ([0.0, 0.0, 4.0], [0.0, 0.0, -1.0], 1.0, [0.0, 0.0, -1.0]),
    ];
    for (o, d, t_want, n_want) in cases {
        let (t, n) = intersect_cuboid(&ray::<R>(o, d), lo, hi, eps()).unwrap_or_else(|| panic!("{o:?} {d:?} must hit"));
        close(t, t_want);
        close_v::<R>(n, n_want);
    }
    // Parallel to a slab and outside it.
    assert!(intersect_cuboid(&ray::<R>([0.0, 3.0, 0.0], [0.0, 0.0, 1.0]), lo, hi, eps()).is_none());
    // Diagonal miss past a corner.
    assert!(intersect_cuboid(&ray::<R>([3.0, 0.0, 0.0], [0.0, 0.0, 1.0]), lo, hi, eps()).is_none());
}

fn cylinder_side_caps_inside<R: Real>() {
    let (bottom, top, r) = (v::<R>(0.0, 0.0, 10.0), v::<R>(0.0, 4.0, 10.0), R::from_f64(1.0));
    // Side.
    let (t, n) = intersect_cylinder(&ray::<R>([0.0, 2.0, 0.0], [0.0, 0.0, 1.0]), bottom, top, r, eps()).unwrap();
    close(t, 9.0);
    close_v::<R>(n, [0.0, 0.0, -1.0]);
    // Top cap, straight down the axis (side quadratic degenerate: a = 0).
    let (t, n) = intersect_cylinder(&ray::<R>([0.0, 10.0, 10.0], [0.0, -1.0, 0.0]), bottom, top, r, eps()).unwrap();
    close(t, 6.0);
    close_v::<R>(n, [0.0, 1.0, 0.0]);
    // Bottom cap from below, off axis.
    let (t, n) = intersect_cylinder(&ray::<R>([0.5, -3.0, 10.0], [0.0, 1.0, 0.0]), bottom, top, r, eps()).unwrap();
    close(t, 3.0);
    close_v::<R>(n, [0.0, -1.0, 0.0]);
    // Inside: the far side.
    let (t, n) = intersect_cylinder(&ray::<R>([0.0, 2.0, 10.0], [1.0, 0.0, 0.0]), bottom, top, r, eps()).unwrap();
    close(t, 1.0);
    close_v::<R>(n, [1.0, 0.0, 0.0]);
    // Above the top, beside the cap; and parallel to the axis outside the radius.
    assert!(intersect_cylinder(&ray::<R>([0.0, 5.0, 0.0], [0.0, 0.0, 1.0]), bottom, top, r, eps()).is_none());
    assert!(intersect_cylinder(&ray::<R>([2.0, 10.0, 10.0], [0.0, -1.0, 0.0]), bottom, top, r, eps()).is_none());
    // A tilted cylinder along x+z: through the middle of its side.
    let (b2, t2) = (v::<R>(0.0, 0.0, 0.0), v::<R>(4.0, 0.0, 4.0));
    let (t, n) = intersect_cylinder(&ray::<R>([2.0, 5.0, 2.0], [0.0, -1.0, 0.0]), b2, t2, r, eps()).unwrap();
    close(t, 4.0);
    close_v::<R>(n, [0.0, 1.0, 0.0]);
}

fn cone_side_apex_cap_nappe<R: Real>() {
    // Base radius 2 at y = 0, apex at y = 4: half-angle with tan = 1/2.
    let (base, apex, r) = (v::<R>(0.0, 0.0, 10.0), v::<R>(0.0, 4.0, 10.0), R::from_f64(2.0));
    // Side at height 2 (radius 1).
    let (t, n) = intersect_cone(&ray::<R>([0.0, 2.0, 0.0], [0.0, 0.0, 1.0]), base, apex, r, eps()).unwrap();
    close(t, 9.0);
    let s = 1.0 / 5.0f64.sqrt();
    close_v::<R>(n, [0.0, s, -2.0 * s]);
    // Down the axis onto the apex.
    // The apex is a double root: the discriminant's rounding (~ulp·b²) becomes ~sqrt(ulp)·|b/a|
    // in t, so this hit is only good to about 4·sqrt(ulp)·t (f32: 2e-3, f64: 1e-7 at t = 5).
    let (t, n) = intersect_cone(&ray::<R>([0.0, 9.0, 10.0], [0.0, -1.0, 0.0]), base, apex, r, eps()).unwrap();
    let sqrt_ulp = if R::NAME == "f32" { 2.0f64.powi(-12) } else { 2.0f64.powi(-26) };
    assert!((t.to_f64() - 5.0).abs() <= 4.0 * sqrt_ulp * 5.0, "{} apex t = {t:?}", R::NAME);
    assert!(n.to_dvec3().is_finite());
    // Base cap from below.
    let (t, n) = intersect_cone(&ray::<R>([1.0, -3.0, 10.0], [0.0, 1.0, 0.0]), base, apex, r, eps()).unwrap();
    close(t, 3.0);
    close_v::<R>(n, [0.0, -1.0, 0.0]);
    // Inside, towards the side: at height 1 the radius is 1.5.
    let (t, n) = intersect_cone(&ray::<R>([0.0, 1.0, 10.0], [1.0, 0.0, 0.0]), base, apex, r, eps()).unwrap();
    close(t, 1.5);
    close_v::<R>(n, [2.0 * s, s, 0.0]);
    // The mirrored nappe above the apex is not part of the cone.
    assert!(intersect_cone(&ray::<R>([-5.0, 6.0, 10.0], [1.0, 0.0, 0.0]), base, apex, r, eps()).is_none());
    // Parallel to a generator (a = 0 up to rounding): from (-2, 4) along (1, -2) the ray meets the
    // side once, at (-1, 2), t = sqrt(5). With a ~ 0 the textbook roots cancel, so only 1e-3
    // relative is asked here; the numerics issue replaces them with the stable form.
    let (t, _) = intersect_cone(&ray::<R>([-2.0, 4.0, 10.0], [1.0, -2.0, 0.0]), base, apex, r, eps()).unwrap();
    assert!((t.to_f64() - 5.0f64.sqrt()).abs() < 1e-3 * 5.0f64.sqrt());
}

fn disc_rim<R: Real>() {
    let (c, n, r) = (v::<R>(0.0, 0.0, 5.0), v::<R>(0.0, 0.0, 1.0), R::from_f64(1.0));
    close(intersect_disc(&ray::<R>([0.5, 0.0, 0.0], [0.0, 0.0, 1.0]), c, n, r, eps()).unwrap(), 5.0);
    // Exactly on the rim counts (<=), just outside does not.
    assert!(intersect_disc(&ray::<R>([1.0, 0.0, 0.0], [0.0, 0.0, 1.0]), c, n, r, eps()).is_some());
    assert!(intersect_disc(&ray::<R>([1.001, 0.0, 0.0], [0.0, 0.0, 1.0]), c, n, r, eps()).is_none());
}
