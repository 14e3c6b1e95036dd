//! Numbers of the closed-form inverse kinematics, one sample at a time ([`f64`]) or
//! [`LANES`] samples at once ([`Lanes`]), so that one generic formula serves both.
//!
//! Along a path the closed form of each sample does not depend on the previous one; only
//! the unwrapping of the angles does. Its chain of square roots and divisions is latency
//! bound one sample at a time, and solving four samples lane by lane lets the processor
//! overlap four chains (the compiler turns the lane loops into vector instructions).
//!
//! Hand-written rather than `wide`'s `f64x4`: every operation here is the `f64` operation
//! lane by lane (`f64::max`, `f64::clamp`), so a lane computes exactly the bits of the
//! one-sample path, which the walk's tests assert; `wide`'s min and max follow the vector
//! instructions' NaN rules instead.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// Samples solved at once.
pub const LANES: usize = 4;

/// What the closed form needs of a number: arithmetic, square roots, clamps, and a
/// lane-by-lane choice.
pub trait Num:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// A truth value a lane.
    type Mask: Copy;
    fn splat(x: f64) -> Self;
    fn sqrt(self) -> Self;
    /// `f64::max` lane by lane.
    fn max(self, o: Self) -> Self;
    /// `f64::clamp(self, lo, hi)` lane by lane.
    fn clamp(self, lo: f64, hi: f64) -> Self;
    /// Whether `lo <= self <= hi` (false for NaN).
    fn within(self, lo: f64, hi: f64) -> Self::Mask;
    /// Whether both are exactly zero.
    fn both_zero(x: Self, y: Self) -> Self::Mask;
    fn and(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    /// `if m { a } else { b }` lane by lane.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
}

impl Num for f64 {
    type Mask = bool;
    #[inline]
    fn splat(x: f64) -> Self {
        x
    }
    #[inline]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline]
    fn max(self, o: Self) -> Self {
        f64::max(self, o)
    }
    #[inline]
    fn clamp(self, lo: f64, hi: f64) -> Self {
        f64::clamp(self, lo, hi)
    }
    #[inline]
    fn within(self, lo: f64, hi: f64) -> bool {
        (lo..=hi).contains(&self)
    }
    #[inline]
    fn both_zero(x: Self, y: Self) -> bool {
        x == 0.0 && y == 0.0
    }
    #[inline]
    fn and(a: bool, b: bool) -> bool {
        a & b
    }
    #[inline]
    fn select(m: bool, a: Self, b: Self) -> Self {
        if m { a } else { b }
    }
}

/// One `f64` a sample, [`LANES`] samples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lanes(pub [f64; LANES]);

impl Lanes {
    #[inline]
    fn map(self, f: impl Fn(f64) -> f64) -> Self {
        Self(self.0.map(f))
    }
    #[inline]
    fn zip(self, o: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        Self(std::array::from_fn(|l| f(self.0[l], o.0[l])))
    }
    #[inline]
    fn test(self, f: impl Fn(f64) -> bool) -> [bool; LANES] {
        self.0.map(f)
    }
    /// `first`, then every lane but the last, one lane on.
    #[inline]
    pub fn after(self, first: f64) -> Self {
        Self(std::array::from_fn(|l| {
            if l == 0 { first } else { self.0[l - 1] }
        }))
    }
    /// Lane `l`'s value of each sample's `f`.
    #[inline]
    pub fn gather<T>(items: &[T; LANES], f: impl Fn(&T) -> f64) -> Self {
        Self(std::array::from_fn(|l| f(&items[l])))
    }
}

macro_rules! lane_op {
    ($trait:ident, $method:ident, $op:tt) => {
        impl $trait for Lanes {
            type Output = Self;
            #[inline]
            fn $method(self, o: Self) -> Self {
                self.zip(o, |a, b| a $op b)
            }
        }
    };
}
lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl Neg for Lanes {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        self.map(|a| -a)
    }
}

impl Num for Lanes {
    type Mask = [bool; LANES];
    #[inline]
    fn splat(x: f64) -> Self {
        Self([x; LANES])
    }
    #[inline]
    fn sqrt(self) -> Self {
        self.map(f64::sqrt)
    }
    #[inline]
    fn max(self, o: Self) -> Self {
        self.zip(o, f64::max)
    }
    #[inline]
    fn clamp(self, lo: f64, hi: f64) -> Self {
        self.map(|a| a.clamp(lo, hi))
    }
    #[inline]
    fn within(self, lo: f64, hi: f64) -> Self::Mask {
        self.test(|a| (lo..=hi).contains(&a))
    }
    #[inline]
    fn both_zero(x: Self, y: Self) -> Self::Mask {
        std::array::from_fn(|l| x.0[l] == 0.0 && y.0[l] == 0.0)
    }
    #[inline]
    fn and(a: Self::Mask, b: Self::Mask) -> Self::Mask {
        std::array::from_fn(|l| a[l] & b[l])
    }
    #[inline]
    fn select(m: Self::Mask, a: Self, b: Self) -> Self {
        Self(std::array::from_fn(|l| if m[l] { a.0[l] } else { b.0[l] }))
    }
}
