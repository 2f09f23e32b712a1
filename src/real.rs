//! The working precision of the reference renderer: one source generic over f32 and f64.
//! glam's `Vec3` and `DVec3` share method names but no trait, so this small trait pair names the
//! operations the reference uses, each implemented the way the GLSL evaluates it.

use glam::{DVec3, Vec3A};
use std::fmt::Debug;
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub};
use std::sync::atomic::{AtomicBool, Ordering};

/// Test hook: while PERTURB_TRANSCENDENTALS is set, every transcendental the reference evaluates
/// (pow, sin, cos: the only operations whose results the Vulkan spec lets a device round its own
/// way) comes out scaled by 1 ± 2⁻¹² (the sign from PERTURB_DOWN), so a test can find the pixels
/// that depend on one: everywhere else the GPU f32 kernel must be the reference's bitwise twin.
/// Off in every render; one relaxed load per call.
#[doc(hidden)]
pub static PERTURB_TRANSCENDENTALS: AtomicBool = AtomicBool::new(false);
#[doc(hidden)]
pub static PERTURB_DOWN: AtomicBool = AtomicBool::new(false);

fn transcendental(x: f32) -> f32 {
    if PERTURB_TRANSCENDENTALS.load(Ordering::Relaxed) {
        let scale = 1.0 / 4096.0;
        x * if PERTURB_DOWN.load(Ordering::Relaxed) { 1.0 - scale } else { 1.0 + scale }
    } else {
        x
    }
}

pub trait Real:
    Copy
    + Send
    + Sync
    + Debug
    + PartialOrd
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + MulAssign
    + 'static
{
    type V: Vector<Self>;
    const ZERO: Self;
    const ONE: Self;
    const TWO: Self;
    const HALF: Self;
    /// The kernel's INF (types.glsl): large but finite, so it survives arithmetic.
    const INF: Self;
    const NAME: &'static str;
    fn from_f64(x: f64) -> Self;
    fn from_u32(x: u32) -> Self;
    fn to_f64(self) -> f64;
    fn sqrt(self) -> Self;
    fn max(self, other: Self) -> Self;
    fn min(self, other: Self) -> Self;
    fn abs(self) -> Self;
    fn floor(self) -> Self;
    /// The unit roundoff (half an ulp of 1): the kernel's UNIT_ROUNDOFF in this precision.
    const UNIT_ROUNDOFF: Self;
    /// GLSL roundEven.
    fn round_ties_even(self) -> Self;
    /// One axis of a four-wide slab test (src/flat/wide_bvh.rs): per lane, the t at which a ray
    /// (origin o, reciprocal direction inv) crosses `lo` and `hi`, folded into `near` (the larger)
    /// and `far` (the smaller); a NaN (0·∞: a face through the origin along a zero direction)
    /// leaves them as they are. f32 overrides it with the same operations four at a time.
    #[inline(always)]
    fn slab4(lo: &[f32; 4], hi: &[f32; 4], o: Self, inv: Self, near: &mut [Self; 4], far: &mut [Self; 4]) {
        slab4_plain(lo, hi, o, inv, near, far)
    }
    /// The lanes (bit l for lane l) of four triangles (`corners[vertex][axis][lane]`,
    /// src/flat/leaf_block.rs) that the algebraic test (`intersect_triangle_algebraic`) may accept
    /// for the ray (origin, dir): its reject steps, the same operations in the same order, four
    /// lanes at once. Every lane by default (each then runs the scalar test, which decides);
    /// f32 overrides it on x86-64, where the SSE operations are those IEEE operations lane by lane.
    #[inline(always)]
    fn algebraic_candidates(_corners: &[[[Self; 4]; 3]; 3], _origin: [Self; 3], _dir: [Self; 3]) -> u32 {
        0b1111
    }
    /// These values as f32s where this precision is f32 (the packets' eight-lane node and plane
    /// tests, src/flat/packet_reach.rs and src/reference/packet_planes.rs, take f32 only); None for
    /// every other precision.
    #[inline(always)]
    fn as_f32s(_values: &[Self]) -> Option<&[f32]> {
        None
    }
    /// GLSL has no double sin/cos, so every kernel evaluates trigonometry in f32; so does this.
    fn sin_f32(self) -> Self {
        Self::from_f64(transcendental((self.to_f64() as f32).sin()) as f64)
    }
    fn cos_f32(self) -> Self {
        Self::from_f64(transcendental((self.to_f64() as f32).cos()) as f64)
    }
    /// GLSL `pow` has no double overload, so both precisions evaluate it in f32 as the kernel does.
    fn pow_f32(self, exponent: f32) -> Self {
        Self::from_f64(transcendental((self.to_f64() as f32).powf(exponent)) as f64)
    }
}

pub trait Vector<R>:
    Copy
    + Send
    + Sync
    + Debug
    + PartialEq
    + Add<Output = Self>
    + AddAssign
    + Sub<Output = Self>
    + Neg<Output = Self>
    + Mul<R, Output = Self>
    + Mul<Self, Output = Self>
    + Div<R, Output = Self>
{
    fn new(x: R, y: R, z: R) -> Self;
    fn splat(x: R) -> Self;
    fn get(self, axis: usize) -> R;
    fn set(&mut self, axis: usize, value: R);
    fn dot(self, other: Self) -> R;
    fn cross(self, other: Self) -> Self;
    /// GLSL `length`: sqrt(dot(v, v)).
    fn length(self) -> R;
    /// glsl/types.glsl `unit`: v / sqrt(dot(v, v)), GLSL's normalize written out.
    fn unit(self) -> Self;
    fn from_dvec3(v: DVec3) -> Self;
    fn to_dvec3(self) -> DVec3;
}

macro_rules! impl_real {
    ($r:ty, $v:ty, $name:literal $(, $extra:item)*) => {
        impl Real for $r {
            $($extra)*
            type V = $v;
            const ZERO: Self = 0.0;
            const ONE: Self = 1.0;
            const TWO: Self = 2.0;
            const HALF: Self = 0.5;
            const INF: Self = crate::layout::real_constant("INF") as $r;
            const NAME: &'static str = $name;
            const UNIT_ROUNDOFF: Self = <$r>::EPSILON / 2.0;
            fn from_f64(x: f64) -> Self {
                x as $r
            }
            fn from_u32(x: u32) -> Self {
                x as $r
            }
            fn to_f64(self) -> f64 {
                self as f64
            }
            fn sqrt(self) -> Self {
                <$r>::sqrt(self)
            }
            fn max(self, other: Self) -> Self {
                <$r>::max(self, other)
            }
            fn min(self, other: Self) -> Self {
                <$r>::min(self, other)
            }
            fn abs(self) -> Self {
                <$r>::abs(self)
            }
            fn floor(self) -> Self {
                // `floor` is a libm call on x86-64's baseline (roundps is SSE4.1). Below 2^(mantissa
                // bits) a float truncates to an integer exactly, and one step down where that
                // rounded up is floor's own value, its sign of zero kept (floor(-0.0) = -0.0);
                // from there up, and for ±∞ and NaN, a float is its own floor. A unit test holds
                // it to `floor` (floor_is_libms_to_the_bit).
                const INTEGRAL: $r = (1u64 << (<$r>::MANTISSA_DIGITS - 1)) as $r;
                if <$r>::abs(self) < INTEGRAL {
                    let t = self as i64 as $r;
                    (if t > self { t - 1.0 } else { t }).copysign(self)
                } else {
                    self
                }
            }
            fn round_ties_even(self) -> Self {
                <$r>::round_ties_even(self)
            }
        }

        impl Vector<$r> for $v {
            fn new(x: $r, y: $r, z: $r) -> Self {
                <$v>::new(x, y, z)
            }
            fn splat(x: $r) -> Self {
                <$v>::splat(x)
            }
            fn get(self, axis: usize) -> $r {
                self[axis]
            }
            fn set(&mut self, axis: usize, value: $r) {
                self[axis] = value;
            }
            fn dot(self, o: Self) -> $r {
                self.x * o.x + self.y * o.y + self.z * o.z
            }
            fn cross(self, o: Self) -> Self {
                <$v>::new(self.y * o.z - self.z * o.y, self.z * o.x - self.x * o.z, self.x * o.y - self.y * o.x)
            }
            fn length(self) -> $r {
                Vector::dot(self, self).sqrt()
            }
            fn unit(self) -> Self {
                self / Vector::dot(self, self).sqrt()
            }
            fn from_dvec3(v: DVec3) -> Self {
                <$v>::new(v.x as $r, v.y as $r, v.z as $r)
            }
            fn to_dvec3(self) -> DVec3 {
                DVec3::new(self.x as f64, self.y as f64, self.z as f64)
            }
        }
    };
}

impl_real!(
    f32,
    Vec3A,
    "f32",
    #[inline(always)]
    fn as_f32s(values: &[f32]) -> Option<&[f32]> {
        Some(values)
    },
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    fn slab4(lo: &[f32; 4], hi: &[f32; 4], o: f32, inv: f32, near: &mut [f32; 4], far: &mut [f32; 4]) {
        use std::arch::x86_64::*;
        // SAFETY: SSE is part of x86-64's baseline; every load and store is unaligned and within
        // its array. maxps(a, b) and minps(a, b) are a > b ? a : b and a < b ? a : b, the
        // default's selects, so the result is the same to the bit.
        unsafe {
            let (o4, inv4) = (_mm_set1_ps(o), _mm_set1_ps(inv));
            let t0 = _mm_mul_ps(_mm_sub_ps(_mm_loadu_ps(lo.as_ptr()), o4), inv4);
            let t1 = _mm_mul_ps(_mm_sub_ps(_mm_loadu_ps(hi.as_ptr()), o4), inv4);
            _mm_storeu_ps(near.as_mut_ptr(), _mm_max_ps(t0, _mm_loadu_ps(near.as_ptr())));
            _mm_storeu_ps(far.as_mut_ptr(), _mm_min_ps(t1, _mm_loadu_ps(far.as_ptr())));
        }
    },
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    fn algebraic_candidates(corners: &[[[f32; 4]; 3]; 3], origin: [f32; 3], dir: [f32; 3]) -> u32 {
        use std::arch::x86_64::*;
        // SAFETY: SSE is part of x86-64's baseline; every load is unaligned and within its array.
        // Each line is the scalar test's (src/reference/shapes/triangle.rs) with glam's order:
        // a cross product's terms as Vec3A::cross forms them, a dot product ((x + y) + z). A NaN
        // compares false here as there, so a lane is rejected exactly when the scalar test
        // rejects it at these steps.
        unsafe {
            let lane = |a: &[f32; 4]| _mm_loadu_ps(a.as_ptr());
            let v0 = [lane(&corners[0][0]), lane(&corners[0][1]), lane(&corners[0][2])];
            let e1 = [0, 1, 2].map(|a| _mm_sub_ps(lane(&corners[1][a]), v0[a]));
            let e2 = [0, 1, 2].map(|a| _mm_sub_ps(lane(&corners[2][a]), v0[a]));
            let d = dir.map(|x| _mm_set1_ps(x));
            let cross = |a: [__m128; 3], b: [__m128; 3]| {
                [
                    _mm_sub_ps(_mm_mul_ps(a[1], b[2]), _mm_mul_ps(a[2], b[1])),
                    _mm_sub_ps(_mm_mul_ps(a[2], b[0]), _mm_mul_ps(a[0], b[2])),
                    _mm_sub_ps(_mm_mul_ps(a[0], b[1]), _mm_mul_ps(a[1], b[0])),
                ]
            };
            let dot = |a: [__m128; 3], b: [__m128; 3]| {
                _mm_add_ps(_mm_add_ps(_mm_mul_ps(a[0], b[0]), _mm_mul_ps(a[1], b[1])), _mm_mul_ps(a[2], b[2]))
            };
            let p = cross(d, e2);
            let det = dot(e1, p);
            let inv_det = _mm_div_ps(_mm_set1_ps(1.0), det);
            let s = [0, 1, 2].map(|a| _mm_sub_ps(_mm_set1_ps(origin[a]), v0[a]));
            let u = _mm_mul_ps(dot(s, p), inv_det);
            let q = cross(s, e1);
            let v = _mm_mul_ps(dot(d, q), inv_det);
            let (zero, one) = (_mm_setzero_ps(), _mm_set1_ps(1.0));
            let reject = _mm_or_ps(
                _mm_or_ps(_mm_cmpeq_ps(det, zero), _mm_or_ps(_mm_cmplt_ps(u, zero), _mm_cmpgt_ps(u, one))),
                _mm_or_ps(_mm_cmplt_ps(v, zero), _mm_cmpgt_ps(_mm_add_ps(u, v), one)),
            );
            !(_mm_movemask_ps(reject) as u32) & 0b1111
        }
    }
);
impl_real!(f64, DVec3, "f64");

/// `Real::slab4` one lane at a time: the default, and what the SIMD override is held to.
#[inline(always)]
pub fn slab4_plain<R: Real>(lo: &[f32; 4], hi: &[f32; 4], o: R, inv: R, near: &mut [R; 4], far: &mut [R; 4]) {
    for c in 0..4 {
        let t0 = (R::from_f64(lo[c] as f64) - o) * inv;
        let t1 = (R::from_f64(hi[c] as f64) - o) * inv;
        near[c] = if t0 > near[c] { t0 } else { near[c] };
        far[c] = if t1 < far[c] { t1 } else { far[c] };
    }
}

/// glsl/types.glsl `select_max`: a if a > b, else b (so max(NaN, b) = b, max(a, NaN) = NaN, the
/// same in the kernel, where GLSL's max is undefined for NaN).
pub fn select_max<R: Real>(a: R, b: R) -> R {
    if a > b {
        a
    } else {
        b
    }
}

/// glsl/types.glsl `select_min`: a if a < b, else b.
pub fn select_min<R: Real>(a: R, b: R) -> R {
    if a < b {
        a
    } else {
        b
    }
}

/// GLSL abs() of a vector: per component.
pub fn abs3<R: Real>(v: R::V) -> R::V {
    R::V::new(v.get(0).abs(), v.get(1).abs(), v.get(2).abs())
}

/// glsl/types.glsl `max_abs3`: per component, the largest magnitude of a, b and c.
pub fn max_abs3<R: Real>(a: R::V, b: R::V, c: R::V) -> R::V {
    let (x, y, z) = (abs3::<R>(a), abs3::<R>(b), abs3::<R>(c));
    let pick = |i: usize| select_max(select_max(x.get(i), y.get(i)), z.get(i));
    R::V::new(pick(0), pick(1), pick(2))
}

#[cfg(test)]
mod tests {
    use super::{max_abs3, select_max, select_min, slab4_plain, Real};
    use glam::Vec3A as Vec3;

    #[test]
    fn selects_treat_nan_as_the_kernel_does() {
        // a > b and a < b are false for NaN, so a NaN first operand yields the second, a NaN
        // second operand is kept: unlike f32::max, which drops NaN either way.
        assert_eq!(select_max(f32::NAN, 0.0), 0.0);
        assert!(select_max(0.0, f32::NAN).is_nan());
        assert!(f32::max(0.0, f32::NAN) == 0.0);
        assert_eq!(select_min(f64::NAN, 1.0), 1.0);
        assert!(select_min(1.0, f64::NAN).is_nan());
        let m = max_abs3::<f32>(Vec3::new(-3.0, 2.0, 1.0), Vec3::new(1.0, -4.0, 0.0), Vec3::new(0.0, 0.0, f32::NAN));
        assert_eq!((m.x, m.y), (3.0, 4.0));
        assert!(m.z.is_nan(), "a NaN coordinate must survive into the bound, not vanish");
    }

    /// Real::floor (no libm call) against f32::floor and f64::floor: special values, every
    /// integer's neighbours from 2^-30 to past 2^(mantissa bits), and random bit patterns.
    #[test]
    fn floor_is_libms_to_the_bit() {
        fn check<R: Real + Copy + std::fmt::Debug>(x: R, libm: impl Fn(R) -> R, bits: impl Fn(R) -> u64) {
            let (ours, theirs) = (Real::floor(x), libm(x));
            assert!(
                bits(ours) == bits(theirs) || (ours != ours && theirs != theirs),
                "floor({x:?}): {ours:?} against {theirs:?}"
            );
        }
        let f32s = |x: f32| check(x, f32::floor, |v| v.to_bits() as u64);
        let f64s = |x: f64| check(x, f64::floor, f64::to_bits);
        for x in [
            0.0,
            -0.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
            5e-324,
            -5e-324,
        ] {
            f32s(x as f32);
            f64s(x);
        }
        for e in -30..60 {
            let m = 2f64.powi(e);
            for k in [-3.0, -2.0, -1.0, 1.0, 2.0, 3.0] {
                let (a, b) = ((k * m) as f32, k * m);
                for (x, y) in [(a, b), (a.next_up(), b.next_up()), (a.next_down(), b.next_down())] {
                    f32s(x);
                    f32s(x + 0.5);
                    f64s(y);
                    f64s(y - 0.5);
                }
            }
        }
        let mut state = 0x9e3779b97f4a7c15u64;
        for _ in 0..200_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            f32s(f32::from_bits(state as u32));
            f64s(f64::from_bits(state));
        }
    }

    #[test]
    fn the_simd_slab_test_is_the_plain_one_to_the_bit() {
        // Every pairing of the values a slab test meets, NaN (0 * inf), infinities, signed zeros
        // and subnormals included, in every lane position: a lane that differs fails.
        let values = [
            0.0f32,
            -0.0,
            1.0,
            -1.0,
            0.5,
            -3.25,
            1e-40,
            -1e-40,
            1e30,
            -1e30,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
            f32::MIN_POSITIVE,
            7.0e-3,
            123.456,
        ];
        let same = |a: f32, b: f32| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
        let n = values.len();
        for (i, &o) in values.iter().enumerate() {
            for (j, &inv) in values.iter().enumerate() {
                let lo = std::array::from_fn(|c| values[(i + j + c) % n]);
                let hi = std::array::from_fn(|c| values[(i * 3 + j + 5 * c + 1) % n]);
                let near0: [f32; 4] = std::array::from_fn(|c| values[(j * 7 + c * 3 + 2) % n]);
                let far0: [f32; 4] = std::array::from_fn(|c| values[(i * 5 + c + 3) % n]);
                let (mut near_a, mut far_a, mut near_b, mut far_b) = (near0, far0, near0, far0);
                <f32 as Real>::slab4(&lo, &hi, o, inv, &mut near_a, &mut far_a);
                slab4_plain::<f32>(&lo, &hi, o, inv, &mut near_b, &mut far_b);
                for c in 0..4 {
                    assert!(same(near_a[c], near_b[c]) && same(far_a[c], far_b[c]), "o {o} inv {inv} lane {c}");
                }
            }
        }
    }
    #[test]
    fn the_four_lane_triangle_rejects_are_the_scalar_tests_steps() {
        // Random triangles and rays, with lanes of special values mixed in (NaN corners as a
        // non-triangle lane has, a degenerate triangle, a ray in the triangle's plane, infinite
        // and huge corners): each lane is a candidate exactly when glam's scalar arithmetic
        // passes the algebraic test's reject steps, and whenever the full scalar test hits.
        use crate::reference::shapes::{intersect_triangle_algebraic, Ray};
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 40) as f32 / (1u64 << 24) as f32 * 2.0 - 1.0
        };
        let special = [f32::NAN, f32::INFINITY, -0.0, 0.0, 1e30, 1e-40];
        let (mut candidates, mut hits, mut lanes) = (0, 0, 0);
        for round in 0..20_000 {
            let origin = Vec3::new(next() * 2.0, next() * 2.0, next() * 2.0 - 3.0);
            let dir = Vec3::new(next() * 0.5, next() * 0.5, 1.0).normalize();
            let mut tri: [[Vec3; 3]; 4] =
                std::array::from_fn(|_| std::array::from_fn(|_| Vec3::new(next(), next(), next())));
            match round % 7 {
                0 => tri[round % 4] = [Vec3::splat(f32::NAN); 3],
                1 => tri[round % 4][2] = tri[round % 4][0] + (tri[round % 4][1] - tri[round % 4][0]) * 0.5,
                2 => tri[round % 4] = [origin, origin + dir, origin + dir.cross(Vec3::X)],
                3 => tri[round % 4][round % 3][round % 3] = special[(round / 7) % special.len()],
                _ => {}
            }
            let mut corners = [[[0.0f32; 4]; 3]; 3];
            for (lane, t) in tri.iter().enumerate() {
                for vertex in 0..3 {
                    for axis in 0..3 {
                        corners[vertex][axis][lane] = t[vertex][axis];
                    }
                }
            }
            let got = <f32 as Real>::algebraic_candidates(&corners, origin.to_array(), dir.to_array());
            for (lane, t) in tri.iter().enumerate() {
                let (e1, e2) = (t[1] - t[0], t[2] - t[0]);
                let p = dir.cross(e2);
                let det = e1.dot(p);
                let inv_det = 1.0 / det;
                let s = origin - t[0];
                let u = s.dot(p) * inv_det;
                let v = dir.dot(s.cross(e1)) * inv_det;
                // The scalar test's comparisons as it writes them (a NaN fails each alike).
                #[allow(clippy::neg_cmp_op_on_partial_ord, clippy::manual_range_contains)]
                let passes = !(det == 0.0 || u < 0.0 || u > 1.0 || v < 0.0 || u + v > 1.0);
                let candidate = got >> lane & 1 == 1;
                assert_eq!(candidate, passes, "lane {lane} of {tri:?}, ray {origin} {dir}");
                let ray = Ray::<f32> { origin, dir };
                if intersect_triangle_algebraic(&ray, t[0], t[1], t[2], 0.0).is_some() {
                    assert!(candidate, "a hit rejected: lane {lane} of {tri:?}");
                    hits += 1;
                }
                candidates += usize::from(candidate);
                lanes += 1;
            }
        }
        // The rejects must do their work (most random lanes miss) and the hits must be many.
        assert!(hits > 1_000 && candidates < lanes / 2, "{hits} hits, {candidates} candidates of {lanes} lanes");
    }
}
