//! The working precision of the reference renderer: one source generic over f32 and f64.
//! glam's `Vec3` and `DVec3` share method names but no trait, so this small trait pair names the
//! operations the reference uses, each implemented the way the GLSL evaluates it.

use glam::{DVec3, Vec3};
use std::fmt::Debug;
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub};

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
    /// This value moved by `of` units in the last place (see glsl/spawn.glsl `add_ulps`).
    fn add_ulps(self, of: i32) -> Self;
    /// GLSL roundEven.
    fn round_ties_even(self) -> Self;
    /// GLSL has no double sin/cos, so every kernel evaluates trigonometry in f32; so does this.
    fn sin_f32(self) -> Self {
        Self::from_f64((self.to_f64() as f32).sin() as f64)
    }
    fn cos_f32(self) -> Self {
        Self::from_f64((self.to_f64() as f32).cos() as f64)
    }
    /// GLSL `pow` has no double overload, so both precisions evaluate it in f32 as the kernel does.
    fn pow_f32(self, exponent: f32) -> Self {
        Self::from_f64((self.to_f64() as f32).powf(exponent) as f64)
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
    /// GLSL `normalize`: v * inversesqrt(dot(v, v)) (inversesqrt is 1/sqrt on lavapipe, exactly).
    fn normalize(self) -> Self;
    fn from_dvec3(v: DVec3) -> Self;
    fn to_dvec3(self) -> DVec3;
}

macro_rules! impl_real {
    ($r:ty, $v:ty, $name:literal, $add_ulps:ident) => {
        impl Real for $r {
            type V = $v;
            const ZERO: Self = 0.0;
            const ONE: Self = 1.0;
            const TWO: Self = 2.0;
            const HALF: Self = 0.5;
            const INF: Self = 1.0e30;
            const NAME: &'static str = $name;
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
                <$r>::floor(self)
            }
            fn add_ulps(self, of: i32) -> Self {
                $add_ulps(self, of)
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
            fn normalize(self) -> Self {
                self * (1.0 / Vector::dot(self, self).sqrt())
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

impl_real!(f32, Vec3, "f32", add_ulps_f32);
impl_real!(f64, DVec3, "f64", add_ulps_f64);

/// f32: the float whose bit pattern is this one's plus `of` (GLSL intBitsToFloat(floatBitsToInt)).
fn add_ulps_f32(x: f32, of: i32) -> f32 {
    f32::from_bits((x.to_bits() as i32).wrapping_add(of) as u32)
}

/// f64: the magnitude moved by of·|x|·2^-52, as the double kernel does (naga cannot read its
/// bit casts).
fn add_ulps_f64(x: f64, of: i32) -> f64 {
    x + of as f64 * x * f64::EPSILON
}

#[cfg(test)]
mod tests {
    use super::Real;

    #[test]
    fn add_ulps_moves_the_magnitude() {
        for x in [1.0f64, -1.0, 40.0, -40.0, 1e5, -3e-3] {
            // Positive counts move away from zero in both precisions, by ~that many ulps.
            let (a, b) = (x.add_ulps(256), (x as f32).add_ulps(256));
            assert!(a.abs() > x.abs() && b.abs() > (x as f32).abs(), "{x}");
            // 256·|x|·2^-52 is 128 to 256 ulps of x; rounding the sum adds at most half an ulp.
            let ulps64 = (a - x).abs() / (x.abs() * f64::EPSILON);
            assert!((128.0..=256.5).contains(&ulps64), "{x}: {ulps64}");
            assert_eq!((b.to_bits() as i64 - (x as f32).to_bits() as i64).abs(), 256);
            assert!(x.add_ulps(-256).abs() < x.abs());
        }
    }
}
