//! Outward-rounded interval arithmetic.
//!
//! [`Interval`] is a thin newtype over an interval kernel. Every operation returns an
//! interval that contains every exact result obtainable from points of the operands (each
//! bound is rounded outward). Nothing here ever returns a value that is only an estimate,
//! except the explicitly named [`Interval::mid`].
//!
//! **Kernel.** By default the crate's own portable kernel (`kernel.rs`): inari's
//! representation `[−inf; sup]`, rounding outward in plain round-to-nearest arithmetic with
//! error-free transformations (Fast2Sum; FMA residuals where the target has FMA, Dekker's
//! product otherwise), never switching the rounding mode, so it builds on any target
//! without `RUSTFLAGS` and is as fast on CPUs without AVX-512 as with. With the cargo
//! feature `inari-kernel` the newtype wraps [`inari`](https://docs.rs/inari) instead (needs
//! FMA and AVX2 on x86-64; it switches the MXCSR rounding mode around every operation
//! unless the target has AVX-512): the same benches then time either kernel. inari is also
//! the reference of the kernel's property tests (`kernel_tests.rs`).
//!
//! The decimal input (`decimal.rs`) and the elementary functions `sin`, `cos`, `atan`,
//! `asin`, `atan2` (`elementary.rs`) are enclosures of this crate's own, built on the
//! kernel's outward-rounded `+ − × ÷ √` and, for exact comparisons and the reduction of huge
//! angles, integer arithmetic.

use std::fmt;
use std::ops::{Add, Div, Mul, Neg, Sub};

#[cfg(feature = "inari-kernel")]
use inari::Interval as Ia;
#[cfg(not(feature = "inari-kernel"))]
use kernel::Iv as Ia;

mod decimal;
mod elementary;
#[cfg_attr(feature = "inari-kernel", allow(dead_code))]
mod kernel;
#[cfg(test)]
mod kernel_tests;

/// `[lo, hi]` as a constant of the backend.
#[cfg(feature = "inari-kernel")]
macro_rules! cst {
    ($a:expr, $b:expr) => {
        inari::const_interval!($a, $b)
    };
}
#[cfg(not(feature = "inari-kernel"))]
macro_rules! cst {
    ($a:expr, $b:expr) => {
        Ia::cst($a, $b)
    };
}

/// A closed interval of real numbers `[inf, sup]`, possibly empty, with outward rounding.
#[derive(Clone, Copy, PartialEq, Eq)]
pub struct Interval(Ia);

impl Interval {
    /// The empty set.
    pub const EMPTY: Interval = Interval(Ia::EMPTY);
    /// The whole real line.
    pub const ENTIRE: Interval = Interval(Ia::ENTIRE);
    /// An enclosure of π (the two doubles around it).
    pub const PI: Interval = Interval(Ia::PI);
    /// `[0, 0]`.
    pub const ZERO: Interval = Interval(cst!(0.0, 0.0));
    /// `[1, 1]`.
    pub const ONE: Interval = Interval(cst!(1.0, 1.0));
    /// `[-1, 1]`.
    pub const UNIT: Interval = Interval(cst!(-1.0, 1.0));

    /// The degenerate interval `[x, x]` holding exactly the double `x`.
    /// Returns the empty set for NaN and infinities (they are not real numbers).
    pub fn point(x: f64) -> Interval {
        if x.is_finite() {
            Interval(Ia::try_from((x, x)).unwrap_or(Ia::EMPTY))
        } else {
            Interval::EMPTY
        }
    }

    /// `[lo, hi]`, or `None` when `lo > hi` or either bound is NaN.
    pub fn new(lo: f64, hi: f64) -> Option<Interval> {
        Ia::try_from((lo, hi)).ok().map(Interval)
    }

    /// The tightest enclosure of the exact value of a decimal number written as text
    /// (`"0.35"`, `"-2e-4"`, `".5"`, `"1.E+3"`): `[x, x]` when the decimal is exactly the double
    /// `x`, else `[down, up]` with `down` and `up` the two neighbouring doubles around it.
    /// Syntax: optional sign, digits with an optional point (at least one digit), optional
    /// exponent `e`/`E` with optional sign. `None` for anything else (`nan`, `inf`, hex) and
    /// for values beyond the largest double (`1e400`).
    pub fn from_decimal(text: &str) -> Option<Interval> {
        decimal::enclose(text)
    }

    /// Lower bound (rounded down). `+∞` for the empty set.
    pub fn inf(self) -> f64 {
        self.0.inf()
    }
    /// Upper bound (rounded up). `-∞` for the empty set.
    pub fn sup(self) -> f64 {
        self.0.sup()
    }
    /// A double inside the interval near its midpoint: an estimate, not a bound.
    pub fn mid(self) -> f64 {
        self.0.mid()
    }
    /// An upper bound of the width `sup − inf`.
    pub fn wid(self) -> f64 {
        self.0.wid()
    }
    /// An upper bound of the radius (half-width).
    pub fn rad(self) -> f64 {
        self.0.rad()
    }
    /// `max |x|` over the interval (exact: it is one of the bounds).
    pub fn mag(self) -> f64 {
        self.0.mag()
    }
    /// `min |x|` over the interval (exact).
    pub fn mig(self) -> f64 {
        self.0.mig()
    }
    /// Whether the interval is empty.
    pub fn is_empty(self) -> bool {
        self.0.is_empty()
    }
    /// Whether both bounds are finite and the interval is non-empty.
    pub fn is_bounded_nonempty(self) -> bool {
        !self.is_empty() && self.inf().is_finite() && self.sup().is_finite()
    }
    /// Whether every point of the interval is `> 0`. False for an empty or unbounded
    /// interval: the one-sided tests that prove something go through these `certainly_*`
    /// helpers, so that an operand that encloses nothing (an empty result of an operation
    /// whose preconditions failed, a NaN) never passes vacuously (`inf()` of the empty set is
    /// `+∞`, `sup()` is `−∞`).
    pub fn certainly_positive(self) -> bool {
        self.is_bounded_nonempty() && self.inf() > 0.0
    }
    /// Whether every point is `≥ 0` (false for an empty or unbounded interval).
    pub fn certainly_nonnegative(self) -> bool {
        self.is_bounded_nonempty() && self.inf() >= 0.0
    }
    /// Whether every point is `< 0` (false for an empty or unbounded interval).
    pub fn certainly_negative(self) -> bool {
        self.is_bounded_nonempty() && self.sup() < 0.0
    }
    /// Whether every point is `≤ 0` (false for an empty or unbounded interval).
    pub fn certainly_nonpositive(self) -> bool {
        self.is_bounded_nonempty() && self.sup() <= 0.0
    }
    /// Whether every point is `< b` (false for an empty or unbounded interval).
    pub fn certainly_below(self, b: f64) -> bool {
        self.is_bounded_nonempty() && self.sup() < b
    }
    /// Whether every point is `> b` (false for an empty or unbounded interval).
    pub fn certainly_above(self, b: f64) -> bool {
        self.is_bounded_nonempty() && self.inf() > b
    }
    /// Whether `x` lies in the interval.
    pub fn contains(self, x: f64) -> bool {
        self.0.contains(x)
    }
    /// Whether `self ⊆ other`.
    pub fn subset(self, other: Interval) -> bool {
        self.0.subset(other.0)
    }
    /// Whether `self` lies in the interior of `other`.
    pub fn interior(self, other: Interval) -> bool {
        self.0.interior(other.0)
    }
    /// Smallest interval containing both.
    pub fn hull(self, other: Interval) -> Interval {
        Interval(self.0.convex_hull(other.0))
    }
    /// Intersection (possibly empty).
    pub fn intersect(self, other: Interval) -> Interval {
        Interval(self.0.intersection(other.0))
    }
    /// Enclosure of `x²` (tighter than `x * x` when the interval contains 0).
    pub fn sqr(self) -> Interval {
        Interval(self.0.sqr())
    }
    /// Enclosure of `√x` over the non-negative part.
    pub fn sqrt(self) -> Interval {
        Interval(self.0.sqrt())
    }
    /// Enclosure of `1/x`.
    pub fn recip(self) -> Interval {
        Interval(self.0.recip())
    }
    /// Enclosure of `|x|`.
    pub fn abs(self) -> Interval {
        Interval(self.0.abs())
    }
    /// Enclosure of `max(x, y)`.
    pub fn max(self, other: Interval) -> Interval {
        Interval(self.0.max(other.0))
    }
    /// Enclosure of `min(x, y)`.
    pub fn min(self, other: Interval) -> Interval {
        Interval(self.0.min(other.0))
    }
    /// The interval widened by `r ≥ 0` on both sides (outward rounded).
    pub fn inflate(self, r: f64) -> Interval {
        self + Interval::new(-r, r).unwrap_or(Interval::ENTIRE)
    }
}

/// `(m, e)` with `x = m·2^e` exactly, for a finite double `x ≥ 0` (`m < 2⁵³`).
fn decompose(x: f64) -> (u64, i32) {
    let bits = x.to_bits();
    let exp = ((bits >> 52) & 0x7ff) as i32;
    let frac = bits & ((1u64 << 52) - 1);
    if exp == 0 {
        (frac, -1074)
    } else {
        (frac | (1u64 << 52), exp - 1075)
    }
}

impl Default for Interval {
    fn default() -> Self {
        Interval::ZERO
    }
}

macro_rules! binop {
    ($tr:ident, $m:ident) => {
        impl $tr for Interval {
            type Output = Interval;
            #[inline]
            fn $m(self, rhs: Interval) -> Interval {
                Interval(self.0.$m(rhs.0))
            }
        }
    };
}
binop!(Add, add);
binop!(Sub, sub);
binop!(Mul, mul);
binop!(Div, div);

impl Neg for Interval {
    type Output = Interval;
    #[inline]
    fn neg(self) -> Interval {
        Interval(-self.0)
    }
}

impl fmt::Display for Interval {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_empty() {
            write!(f, "[empty]")
        } else {
            write!(f, "[{:e}, {:e}]", self.inf(), self.sup())
        }
    }
}

impl fmt::Debug for Interval {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimal_enclosure_contains_the_decimal() {
        let x = Interval::from_decimal("0.35").unwrap();
        assert!(
            x.inf() < x.sup(),
            "0.35 is not a double, so the enclosure has width"
        );
        assert!(x.contains(0.35));
        assert!(Interval::from_decimal("0.25").unwrap().wid() == 0.0);
        assert!(Interval::from_decimal("abc").is_none());
        assert!(Interval::from_decimal("nan").is_none());
        assert!(Interval::from_decimal("1e400").is_none());
        assert!(Interval::from_decimal("").is_none());
    }

    /// The proving tests never pass on an operand that encloses nothing: before these
    /// helpers, `inf() > 0` held for the empty set (`inf` = +∞) and `sup() < b` too (−∞).
    #[test]
    fn certainly_tests_refuse_empty_and_unbounded_operands() {
        for x in [
            Interval::EMPTY,
            Interval::ENTIRE,
            Interval::point(f64::NAN),
            Interval::new(1.0, f64::INFINITY).unwrap(),
            Interval::new(f64::NEG_INFINITY, -1.0).unwrap(),
        ] {
            assert!(!x.certainly_positive() && !x.certainly_nonnegative(), "{x}");
            assert!(!x.certainly_negative() && !x.certainly_nonpositive(), "{x}");
            assert!(!x.certainly_below(0.0) && !x.certainly_above(0.0), "{x}");
        }
        let p = Interval::new(1e-300, 2.0).unwrap();
        assert!(p.certainly_positive() && p.certainly_nonnegative() && p.certainly_below(2.5));
        assert!(!p.certainly_below(2.0) && p.certainly_above(0.0) && !p.certainly_above(1e-300));
        let z = Interval::new(-1.0, 0.0).unwrap();
        assert!(z.certainly_nonpositive() && !z.certainly_negative() && !z.certainly_positive());
    }

    #[test]
    fn arithmetic_encloses() {
        let a = Interval::new(1.0, 2.0).unwrap();
        let b = Interval::new(-1.0, 3.0).unwrap();
        let p = a * b;
        assert_eq!((p.inf(), p.sup()), (-2.0, 6.0));
        assert_eq!(b.sqr().inf(), 0.0);
        let third = Interval::ONE / Interval::point(3.0);
        assert!(third.inf() <= 1.0 / 3.0 && third.sup() >= 1.0 / 3.0);
        assert!(third.inf() < third.sup());
        assert!(Interval::point(f64::NAN).is_empty());
    }
}
