//! Outward-rounded interval arithmetic: the only module that uses `inari`.
//!
//! [`Interval`] is a thin newtype over [`inari::Interval`]. Every operation returns an
//! interval that contains every exact result obtainable from points of the operands
//! (inari rounds each bound outward). Nothing here ever returns a value that is only an
//! estimate, except the explicitly named [`Interval::mid`].

use std::fmt;
use std::ops::{Add, Div, Mul, Neg, Sub};

use inari::Interval as Ia;

/// A closed interval of real numbers `[inf, sup]`, possibly empty, with outward rounding.
#[derive(Clone, Copy, PartialEq, Eq)]
pub struct Interval(Ia);

impl Interval {
    /// The empty set.
    pub const EMPTY: Interval = Interval(Ia::EMPTY);
    /// The whole real line.
    pub const ENTIRE: Interval = Interval(Ia::ENTIRE);
    /// An enclosure of π.
    pub const PI: Interval = Interval(Ia::PI);
    /// `[0, 0]`.
    pub const ZERO: Interval = Interval(inari::const_interval!(0.0, 0.0));
    /// `[1, 1]`.
    pub const ONE: Interval = Interval(inari::const_interval!(1.0, 1.0));
    /// `[-1, 1]`.
    pub const UNIT: Interval = Interval(inari::const_interval!(-1.0, 1.0));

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

    /// The tightest enclosure of a decimal number written as text (`"0.35"`, `"2e-4"`),
    /// or `None` if the text is not a finite decimal number.
    pub fn from_decimal(text: &str) -> Option<Interval> {
        let t = text.trim();
        if t.is_empty()
            || !t
                .chars()
                .all(|c| c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '+' | '-'))
            || !t.chars().any(|c| c.is_ascii_digit())
        {
            return None;
        }
        let x: Ia = format!("[{t}]").parse().ok()?;
        if x.is_empty() || !x.inf().is_finite() || !x.sup().is_finite() {
            return None;
        }
        Some(Interval(x))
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
    /// Enclosure of `sin x` (MPFR: about a microsecond; keep out of hot loops).
    pub fn sin(self) -> Interval {
        Interval(self.0.sin())
    }
    /// Enclosure of `cos x` (MPFR).
    pub fn cos(self) -> Interval {
        Interval(self.0.cos())
    }
    /// Enclosure of `atan x` (MPFR).
    pub fn atan(self) -> Interval {
        Interval(self.0.atan())
    }
    /// Enclosure of `asin x` (MPFR).
    pub fn asin(self) -> Interval {
        Interval(self.0.asin())
    }
    /// Enclosure of `atan2(self, x)` (MPFR), the angle of the point `(x, self)`.
    pub fn atan2(self, x: Interval) -> Interval {
        Interval(self.0.atan2(x.0))
    }
    /// Enclosures of `(sin x, cos x)` without MPFR for narrow arguments (width ≤ 1e-6,
    /// |x| ≤ 1e5): reduction by the nearest multiple `k` of π/2 with an interval π, then
    /// Taylor polynomials of degree 19/18 on `r = x − k·π/2` (|r| ≤ 0.8) with Lagrange
    /// remainders `|r|²¹/21!` and `r²⁰/20!` (below 5e-21). Wider or larger arguments use MPFR.
    pub fn sin_cos(self) -> (Interval, Interval) {
        if self.is_empty() || !(self.wid() <= 1e-6) || !(self.mag() <= 1e5) {
            return (self.sin(), self.cos());
        }
        // Cody–Waite: π/2 = P1 + P2 + P3 with P1, P2 of 33 significant bits (so k·P1 and k·P2
        // are exact for |k| < 2²⁰) and P3 enclosed from its exact decimal expansion.
        const P1: f64 = 1.570_796_326_734_125_6;
        const P2: f64 = 6.077_100_506_303_966e-11;
        // P3 = 2.02226624879595073239968462009475771647620240390820…e-21, bracketed.
        let p3 = Interval::new(2.022_266_248_795_950_3e-21, 2.022_266_248_795_951e-21)
            .unwrap_or(Interval::ENTIRE);
        let k = (self.mid() / std::f64::consts::FRAC_PI_2).round();
        let kk = Interval::point(k);
        let r = self - kk * Interval::point(P1) - kk * Interval::point(P2) - kk * p3;
        if !(r.mag() <= 0.8) {
            return (self.sin(), self.cos());
        }
        let tab = &*SIN_COS_TABLE;
        let r2 = r.sqr();
        // Horner: sin r = r(1 − r²/(2·3)(1 − r²/(4·5)(1 − …))), cos r = 1 − r²/(1·2)(1 − …),
        // with the enclosed reciprocals of the table.
        let mut s = Interval::ONE;
        let mut c = Interval::ONE;
        for n in (0..SIN_COS_TERMS).rev() {
            s = Interval::ONE - r2 * s * tab.sin[n];
            c = Interval::ONE - r2 * c * tab.cos[n];
        }
        let m2 = Interval::point(r.mag()).sqr();
        let m4 = m2.sqr();
        let m20 = m4.sqr().sqr() * m4;
        let rem_c = (m20 * tab.inv_fact20).sup();
        let rem_s = (m20 * Interval::point(r.mag()) * tab.inv_fact21).sup();
        let sin_r = r * s + Interval::new(-rem_s, rem_s).unwrap_or(Interval::ENTIRE);
        let cos_r = c + Interval::new(-rem_c, rem_c).unwrap_or(Interval::ENTIRE);
        let (sn, cs) = match (k as i64).rem_euclid(4) {
            0 => (sin_r, cos_r),
            1 => (cos_r, -sin_r),
            2 => (-sin_r, -cos_r),
            _ => (-cos_r, sin_r),
        };
        (sn.intersect(Interval::UNIT), cs.intersect(Interval::UNIT))
    }

    /// The interval widened by `r ≥ 0` on both sides (outward rounded).
    pub fn inflate(self, r: f64) -> Interval {
        self + Interval::new(-r, r).unwrap_or(Interval::ENTIRE)
    }
}

/// Number of Horner steps of [`Interval::sin_cos`] (degrees 19 and 18).
const SIN_COS_TERMS: usize = 9;

/// Enclosed constants of [`Interval::sin_cos`].
struct SinCosTable {
    /// `1/((2n)(2n+1))`, `n = 1..=9`.
    sin: [Interval; SIN_COS_TERMS],
    /// `1/((2n−1)(2n))`, `n = 1..=9`.
    cos: [Interval; SIN_COS_TERMS],
    /// `1/20!` and `1/21!`.
    inv_fact20: Interval,
    inv_fact21: Interval,
}

static SIN_COS_TABLE: std::sync::LazyLock<SinCosTable> = std::sync::LazyLock::new(|| {
    let recip = |x: f64| Interval::ONE / Interval::point(x);
    let mut fact = Interval::ONE;
    for i in 2..=20 {
        fact = fact * Interval::point(f64::from(i));
    }
    SinCosTable {
        sin: std::array::from_fn(|i| {
            let n = 2.0 * (i + 1) as f64;
            recip(n * (n + 1.0))
        }),
        cos: std::array::from_fn(|i| {
            let n = 2.0 * (i + 1) as f64;
            recip((n - 1.0) * n)
        }),
        inv_fact20: Interval::ONE / fact,
        inv_fact21: Interval::ONE / (fact * Interval::point(21.0)),
    }
});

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

    #[test]
    fn fast_sin_cos_agrees_with_mpfr() {
        let mut x = -12.0;
        while x < 12.0 {
            for iv in [Interval::point(x), Interval::new(x, x + 1e-9).unwrap()] {
                let (s, c) = iv.sin_cos();
                let (ms, mc) = (iv.sin(), iv.cos());
                assert!(
                    ms.subset(s.inflate(0.0)) || (s.inf() <= ms.inf() && ms.sup() <= s.sup()),
                    "sin {x}: {s} vs {ms}"
                );
                assert!(mc.subset(c), "cos {x}: {c} vs {mc}");
                let slack = 1e-15 + iv.wid();
                assert!(
                    s.wid() <= ms.wid() + slack && c.wid() <= mc.wid() + slack,
                    "{x}: {s} {c}"
                );
            }
            x += 0.0137;
        }
        let (s, c) = Interval::point(std::f64::consts::FRAC_PI_2).sin_cos();
        assert!(s.contains(1.0) && c.inf() > 0.0 && c.sup() < 1e-15);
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
