//! Forward-mode automatic differentiation over any [`Scalar`].
//!
//! - [`Dual<S, K>`]: a value and its `K` first partial derivatives.
//! - [`Jet2<S>`]: a univariate Taylor polynomial of degree 2, `v + d1·h + d2·h²`
//!   (`d2` is half the second derivative).
//!
//! Over [`crate::Interval`] each coefficient is an enclosure of the corresponding derivative
//! over the whole argument box, because every coefficient is computed by interval
//! evaluation of a closed-form expression of the base values.

use std::ops::{Add, Div, Mul, Neg, Sub};

use crate::arith::interval::Interval;
use crate::arith::scalar::{Base, Real, Scalar};

/// A value with `K` first partial derivatives (`K ≤ 32`).
///
/// Sparse: `nz` marks the derivatives that may be non-zero; the others are exactly zero
/// (stored as zeros) and skipped by the arithmetic. Lifted constants, and expressions of the
/// joint offsets when differentiating with respect to the pose (or the reverse), then cost
/// no derivative work: over intervals the saving is large, every skipped product being an
/// interval multiplication.
#[derive(Clone, Copy, Debug)]
pub struct Dual<S, const K: usize> {
    /// Value.
    pub v: S,
    /// Partial derivatives.
    pub d: [S; K],
    /// Bit `i` set: `d[i]` may be non-zero; clear: `d[i]` is exactly zero.
    nz: u32,
}

impl<S: Scalar, const K: usize> Dual<S, K> {
    /// A constant (zero derivatives).
    pub fn constant(v: S) -> Self {
        Dual {
            v,
            d: [S::cst(0.0); K],
            nz: 0,
        }
    }
    /// The `i`-th independent variable with value `v`.
    pub fn var(v: S, i: usize) -> Self {
        assert!(K <= 32 && i < K, "Dual supports at most 32 variables");
        let mut d = [S::cst(0.0); K];
        d[i] = S::cst(1.0);
        Dual { v, d, nz: 1 << i }
    }
    /// Sparsity pays over intervals (each skipped product is an interval multiplication);
    /// float derivatives are cheaper computed densely.
    const SPARSE: bool = <S::Base as Base>::RIGOROUS;
    const ALL: u32 = if K >= 32 { u32::MAX } else { (1u32 << K) - 1 };

    /// `d[i] ← f(d[i])` over the possibly non-zero slots.
    #[inline]
    fn map_nz(mut self, v: S, f: impl Fn(S) -> S) -> Self {
        if !Self::SPARSE {
            for x in self.d.iter_mut() {
                *x = f(*x);
            }
            self.v = v;
            return self;
        }
        let mut m = self.nz;
        while m != 0 {
            let i = m.trailing_zeros() as usize;
            self.d[i] = f(self.d[i]);
            m &= m - 1;
        }
        self.v = v;
        self
    }
    #[inline]
    fn chain(self, v: S, dv: S) -> Self {
        self.map_nz(v, |x| x * dv)
    }
    /// Combines the derivatives of `self` and `o` slot by slot: `both(a, b)` where both may be
    /// non-zero, `left(a)` / `right(b)` where only one may be.
    #[inline]
    fn zip_nz(
        self,
        o: Self,
        v: S,
        both: impl Fn(S, S) -> S,
        left: impl Fn(S) -> S,
        right: impl Fn(S) -> S,
    ) -> Self {
        if !Self::SPARSE {
            let mut d = self.d;
            for (x, y) in d.iter_mut().zip(o.d) {
                *x = both(*x, y);
            }
            return Dual {
                v,
                d,
                nz: Self::ALL,
            };
        }
        let mut d = [S::cst(0.0); K];
        let mut m = self.nz | o.nz;
        while m != 0 {
            let i = m.trailing_zeros() as usize;
            let bit = 1u32 << i;
            d[i] = match (self.nz & bit != 0, o.nz & bit != 0) {
                (true, true) => both(self.d[i], o.d[i]),
                (true, false) => left(self.d[i]),
                _ => right(o.d[i]),
            };
            m &= m - 1;
        }
        Dual {
            v,
            d,
            nz: self.nz | o.nz,
        }
    }
}

impl<S: Scalar, const K: usize> Add for Dual<S, K> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        self.zip_nz(o, self.v + o.v, |a, b| a + b, |a| a, |b| b)
    }
}
impl<S: Scalar, const K: usize> Sub for Dual<S, K> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        self.zip_nz(o, self.v - o.v, |a, b| a - b, |a| a, |b| -b)
    }
}
// The product and quotient rules use the other operations.
#[allow(clippy::suspicious_arithmetic_impl)]
impl<S: Scalar, const K: usize> Mul for Dual<S, K> {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        let (x, y) = (self.v, o.v);
        self.zip_nz(o, x * y, |a, b| a * y + x * b, |a| a * y, |b| x * b)
    }
}
#[allow(clippy::suspicious_arithmetic_impl)]
impl<S: Scalar, const K: usize> Div for Dual<S, K> {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        let r = o.v.recip();
        let q = self.v * r;
        self.zip_nz(o, q, |a, b| (a - q * b) * r, |a| a * r, |b| -(q * b) * r)
    }
}
impl<S: Scalar, const K: usize> Neg for Dual<S, K> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        let v = -self.v;
        self.map_nz(v, |x| -x)
    }
}

impl<S: Scalar, const K: usize> Scalar for Dual<S, K> {
    type Base = S::Base;
    fn lift(b: S::Base) -> Self {
        Dual::constant(S::lift(b))
    }
    fn cst(x: f64) -> Self {
        Dual::constant(S::cst(x))
    }
    fn sqr(self) -> Self {
        if self.nz == 0 {
            return Dual::constant(self.v.sqr());
        }
        // `v + v` is `2·v` exactly (also over intervals): a sum instead of a product.
        let two_v = self.v + self.v;
        self.chain(self.v.sqr(), two_v)
    }
    fn sqrt(self) -> Self {
        let r = self.v.sqrt();
        if self.nz == 0 {
            return Dual::constant(r);
        }
        let dv = (r + r).recip();
        self.chain(r, dv)
    }
    fn sin_vers_small(self) -> (Self, Self) {
        let (s, v) = self.v.sin_vers_small();
        if self.nz == 0 {
            return (Dual::constant(s), Dual::constant(v));
        }
        let c = v + S::cst(1.0);
        (self.chain(s, c), self.chain(v, -s))
    }
    fn value(self) -> S::Base {
        self.v.value()
    }
}

/// A number of a model's *nominal data* with its `K` derivatives with respect to the nominal
/// pose: a [`Dual`] over intervals that is itself a [`Base`], so that the models' nominal
/// set-up (written over `B: Base`) carries the pose derivatives through, and their residual
/// over it gives `∂G/∂p` at fixed increment and joint offsets. The pose coordinates enter as
/// variables through [`Base::pose_coordinate`]; every other real constant has zero
/// derivatives. Over an interval pose (a cell of poses) each derivative is enclosed over the
/// whole cell, as the value is.
#[derive(Clone, Copy, Debug)]
pub struct PoseDual<const K: usize>(pub Dual<Interval, K>);

impl<const K: usize> Add for PoseDual<K> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        PoseDual(self.0 + o.0)
    }
}
impl<const K: usize> Sub for PoseDual<K> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        PoseDual(self.0 - o.0)
    }
}
impl<const K: usize> Mul for PoseDual<K> {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        PoseDual(self.0 * o.0)
    }
}
impl<const K: usize> Div for PoseDual<K> {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        PoseDual(self.0 / o.0)
    }
}
impl<const K: usize> Neg for PoseDual<K> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        PoseDual(-self.0)
    }
}

impl<const K: usize> Scalar for PoseDual<K> {
    type Base = Self;
    fn lift(b: Self) -> Self {
        b
    }
    fn sqr(self) -> Self {
        PoseDual(self.0.sqr())
    }
    fn sqrt(self) -> Self {
        PoseDual(self.0.sqrt())
    }
    fn sin_vers_small(self) -> (Self, Self) {
        let (s, v) = self.0.sin_vers_small();
        (PoseDual(s), PoseDual(v))
    }
    fn value(self) -> Self {
        self
    }
}

impl<const K: usize> Base for PoseDual<K> {
    const RIGOROUS: bool = true;
    fn from_real(r: Real) -> Self {
        PoseDual(Dual::constant(r.iv))
    }
    fn pose_coordinate(r: Real, k: usize) -> Self {
        if k < K {
            PoseDual(Dual::var(r.iv, k))
        } else {
            Self::from_real(r)
        }
    }
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.0.v.sin_cos();
        if self.0.nz == 0 {
            return (PoseDual(Dual::constant(s)), PoseDual(Dual::constant(c)));
        }
        (PoseDual(self.0.chain(s, c)), PoseDual(self.0.chain(c, -s)))
    }
    fn atan2(self, x: Self) -> Self {
        // d atan2(y, x) = (x·dy − y·dx) / (x² + y²).
        let (y, x) = (self.0, x.0);
        let v = y.v.atan2(x.v);
        let r = (x.v.sqr() + y.v.sqr()).recip();
        let (xr, yr) = (x.v * r, y.v * r);
        PoseDual(y.zip_nz(
            x,
            v,
            |dy, dx| xr * dy - yr * dx,
            |dy| xr * dy,
            |dx| -(yr * dx),
        ))
    }
    fn certainly_positive(self) -> bool {
        self.0.v.certainly_positive()
    }
    fn maybe_zero(self, tiny: f64) -> bool {
        self.0.v.maybe_zero(tiny)
    }
    fn estimate(self) -> f64 {
        self.0.v.estimate()
    }
}

/// A degree-2 Taylor polynomial in one variable `h`: `v + d1·h + d2·h²`.
#[derive(Clone, Copy, Debug)]
pub struct Jet2<S> {
    /// Value.
    pub v: S,
    /// First derivative.
    pub d1: S,
    /// Half the second derivative.
    pub d2: S,
}

impl<S: Scalar> Jet2<S> {
    /// The jet `v + d1·h + d2·h²`.
    pub fn new(v: S, d1: S, d2: S) -> Self {
        Jet2 { v, d1, d2 }
    }
    /// A constant.
    pub fn constant(v: S) -> Self {
        Jet2 {
            v,
            d1: S::cst(0.0),
            d2: S::cst(0.0),
        }
    }
}

impl<S: Scalar> Add for Jet2<S> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Jet2::new(self.v + o.v, self.d1 + o.d1, self.d2 + o.d2)
    }
}
impl<S: Scalar> Sub for Jet2<S> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Jet2::new(self.v - o.v, self.d1 - o.d1, self.d2 - o.d2)
    }
}
impl<S: Scalar> Mul for Jet2<S> {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        Jet2::new(
            self.v * o.v,
            self.v * o.d1 + self.d1 * o.v,
            self.v * o.d2 + self.d1 * o.d1 + self.d2 * o.v,
        )
    }
}
#[allow(clippy::suspicious_arithmetic_impl)]
impl<S: Scalar> Div for Jet2<S> {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        self * o.recip()
    }
}
impl<S: Scalar> Neg for Jet2<S> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Jet2::new(-self.v, -self.d1, -self.d2)
    }
}

impl<S: Scalar> Scalar for Jet2<S> {
    type Base = S::Base;
    fn lift(b: S::Base) -> Self {
        Jet2::constant(S::lift(b))
    }
    fn cst(x: f64) -> Self {
        Jet2::constant(S::cst(x))
    }
    fn sqr(self) -> Self {
        Jet2::new(
            self.v.sqr(),
            // `v + v` is `2·v` exactly (also over intervals).
            (self.v + self.v) * self.d1,
            (self.v + self.v) * self.d2 + self.d1.sqr(),
        )
    }
    fn sqrt(self) -> Self {
        let s = self.v.sqrt();
        let inv2s = (s + s).recip();
        let s1 = self.d1 * inv2s;
        let s2 = (self.d2 - s1.sqr()) * inv2s;
        Jet2::new(s, s1, s2)
    }
    fn recip(self) -> Self {
        let r = self.v.recip();
        let r2 = r.sqr();
        Jet2::new(r, -self.d1 * r2, self.d1.sqr() * r2 * r - self.d2 * r2)
    }
    fn sin_vers_small(self) -> (Self, Self) {
        let (s, v) = self.v.sin_vers_small();
        let c = v + S::cst(1.0);
        let half = S::cst(0.5);
        let d1sq = self.d1.sqr();
        (
            Jet2::new(s, c * self.d1, c * self.d2 - half * s * d1sq),
            Jet2::new(v, -s * self.d1, -s * self.d2 - half * c * d1sq),
        )
    }
    fn value(self) -> S::Base {
        self.v.value()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arith::interval::Interval;

    fn f<S: Scalar>(x: S, y: S) -> S {
        let (s, v) = x.sin_vers_small();
        (x * y + s.sqr()) / (S::cst(1.0) + y.sqr()).sqrt() + v * y
    }

    #[test]
    fn dual_matches_finite_differences() {
        let (x, y) = (0.3, -0.7);
        let d = f(Dual::<f64, 2>::var(x, 0), Dual::<f64, 2>::var(y, 1));
        let h = 1e-6;
        let fx = (f(x + h, y) - f(x - h, y)) / (2.0 * h);
        let fy = (f(x, y + h) - f(x, y - h)) / (2.0 * h);
        assert!((d.d[0] - fx).abs() < 1e-8 && (d.d[1] - fy).abs() < 1e-8);
    }

    #[test]
    fn jet_matches_finite_differences_and_encloses() {
        // Along the line (x, y) = (0.3 + h, -0.7 + 2h).
        let g = |h: f64| f(0.3 + h, -0.7 + 2.0 * h);
        let j = f(Jet2::new(0.3, 1.0, 0.0), Jet2::new(-0.7, 2.0, 0.0));
        let h = 1e-4;
        let d2 = (g(h) - 2.0 * g(0.0) + g(-h)) / (h * h);
        assert!((2.0 * j.d2 - d2).abs() < 1e-5, "{} vs {}", 2.0 * j.d2, d2);
        let ji = f(
            Jet2::new(Interval::point(0.3), Interval::ONE, Interval::ZERO),
            Jet2::new(Interval::point(-0.7), Interval::point(2.0), Interval::ZERO),
        );
        assert!(ji.d2.inflate(1e-12).contains(j.d2) && ji.d1.inflate(1e-12).contains(j.d1));
    }
}
