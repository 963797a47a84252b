//! The number types the models are written over.
//!
//! Every robot model is written once, generic over [`Scalar`], and evaluated with
//! - `f64`: fast float path (corner values, Newton centres, witnesses' search);
//! - [`Interval`]: certificates (every bound comes from here);
//! - [`crate::arith::ad::Dual`] and [`crate::arith::ad::Jet2`] over either: derivatives by forward-mode
//!   automatic differentiation, so Jacobians and second derivatives are enclosed too.

use std::fmt::Debug;
use std::ops::{Add, Div, Mul, Neg, Sub};

use crate::arith::interval::Interval;

/// An exact real number, known through an enclosure and a nearby double.
///
/// `iv` always contains the exact value; `f` is the best double estimate (used only by
/// float computations). Geometry constants, nominal poses and ε are carried as `Real`s so
/// that certificates are true for the exact decimal values the user wrote.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Real {
    /// An enclosure of the exact value.
    pub iv: Interval,
    /// A double near the exact value (an estimate).
    pub f: f64,
}

impl Real {
    /// The exact double `x`.
    pub fn from_f64(x: f64) -> Real {
        Real {
            iv: Interval::point(x),
            f: x,
        }
    }
    /// A real known through an enclosure; the estimate is its midpoint.
    pub fn from_interval(iv: Interval) -> Real {
        Real { iv, f: iv.mid() }
    }
    /// The exact value of a decimal literal such as `"0.35"`.
    pub fn decimal(text: &str) -> Option<Real> {
        let iv = Interval::from_decimal(text)?;
        let f: f64 = text.trim().parse().ok()?;
        Some(Real { iv, f })
    }
    /// Exact product by an enclosed constant (for unit conversions).
    pub fn scaled(self, factor: Real) -> Real {
        Real {
            iv: self.iv * factor.iv,
            f: self.f * factor.f,
        }
    }
    /// π/180, for degrees.
    pub fn deg() -> Real {
        Real {
            iv: Interval::PI / Interval::point(180.0),
            f: std::f64::consts::PI / 180.0,
        }
    }
    /// The angle `deg` degrees, exactly (in radians).
    pub fn degrees(deg: f64) -> Real {
        Real::from_f64(deg).scaled(Real::deg())
    }
}

/// Arithmetic every model needs. Implemented by `f64`, [`Interval`], and the
/// automatic-differentiation types over them.
pub trait Scalar:
    Copy
    + Debug
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// The plain number type underneath (`f64` or [`Interval`]).
    type Base: Base;
    /// A constant of the base type, with zero derivatives.
    fn lift(b: Self::Base) -> Self;
    /// The exact double `x` as a constant.
    fn cst(x: f64) -> Self {
        Self::lift(Self::Base::from_real(Real::from_f64(x)))
    }
    /// An exact real constant.
    fn real(r: Real) -> Self {
        Self::lift(Self::Base::from_real(r))
    }
    /// `x²`.
    fn sqr(self) -> Self;
    /// `√x`.
    fn sqrt(self) -> Self;
    /// `1/x`.
    fn recip(self) -> Self {
        Self::cst(1.0) / self
    }
    /// `(sin x, cos x − 1)` for a small offset angle `x` (|x| well below 1): enclosures use
    /// Taylor polynomials with a rigorous remainder, no transcendental call.
    fn sin_vers_small(self) -> (Self, Self);
    /// The value part (drops derivatives).
    fn value(self) -> Self::Base;
}

/// Enclosures of `1/n!` for `n = 0..=9` (computed once, outward rounded).
static TAYLOR: std::sync::LazyLock<[Interval; 10]> = std::sync::LazyLock::new(|| {
    let mut out = [Interval::ONE; 10];
    let mut f = Interval::ONE;
    for (n, o) in out.iter_mut().enumerate().skip(1) {
        f = f * Interval::point(n as f64);
        *o = Interval::ONE / f;
    }
    out
});

/// An upper bound of `a·b` for non-negative finite `a`, `b`: the product rounded to nearest,
/// then one step up (the rounding error is at most half the gap to the next float). Exact
/// zero stays zero, and the bound is never subnormal (at least the smallest normal float):
/// subnormal operands make later interval operations take the processor's slow path.
#[inline]
fn mul_up(a: f64, b: f64) -> f64 {
    if a == 0.0 || b == 0.0 {
        return 0.0;
    }
    (a * b).next_up().max(f64::MIN_POSITIVE)
}

/// `[−r, r]` (`r ≥ 0`).
#[inline]
fn sym(r: f64) -> Interval {
    Interval::new(-r, r).unwrap_or(Interval::ENTIRE)
}

/// The plain number types: `f64` (estimates) and [`Interval`] (enclosures).
pub trait Base: Scalar<Base = Self> {
    /// `true` for enclosures; `false` for floats.
    const RIGOROUS: bool;
    /// The double estimate for `f64`, the enclosure for [`Interval`].
    fn from_real(r: Real) -> Self;
    /// `(sin x, cos x)` for any `x` (for intervals: fast below width 1e-6 and `|x| ≤ 1e5`,
    /// see [`Interval::sin_cos`]; wider or larger arguments cost more: setup only).
    fn sin_cos(self) -> (Self, Self);
    /// `atan2(self, x)`.
    fn atan2(self, x: Self) -> Self;
    /// Whether the number is certainly positive (`inf > 0`; for floats, `> 0`).
    fn certainly_positive(self) -> bool;
    /// Whether zero is possibly inside (for floats: `|x| <= tiny`).
    fn maybe_zero(self, tiny: f64) -> bool;
    /// A double estimate (the midpoint for intervals).
    fn estimate(self) -> f64;
    /// Pose coordinate `k` of a nominal pose, as the models' nominal set-up reads it: the
    /// constant [`Base::from_real`] for plain numbers; the `k`-th variable for
    /// [`crate::arith::ad::PoseDual`] (derivatives with respect to the nominal pose).
    fn pose_coordinate(r: Real, _k: usize) -> Self {
        Self::from_real(r)
    }
}

impl Scalar for f64 {
    type Base = f64;
    #[inline]
    fn lift(b: f64) -> f64 {
        b
    }
    #[inline]
    fn cst(x: f64) -> f64 {
        x
    }
    #[inline]
    fn sqr(self) -> f64 {
        self * self
    }
    #[inline]
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    #[inline]
    fn sin_vers_small(self) -> (f64, f64) {
        if self.abs() <= 1e-2 {
            // Taylor polynomials (truncation below 2e-16 relative at |x| = 0.01): estimates
            // without two libm calls.
            let x2 = self * self;
            let sin = self * (1.0 - x2 * (1.0 / 6.0) * (1.0 - x2 * (1.0 / 20.0)));
            let vers = -0.5 * x2 * (1.0 - x2 * (1.0 / 12.0) * (1.0 - x2 * (1.0 / 30.0)));
            return (sin, vers);
        }
        let h = (0.5 * self).sin();
        (self.sin(), -2.0 * h * h)
    }
    #[inline]
    fn value(self) -> f64 {
        self
    }
}

impl Base for f64 {
    const RIGOROUS: bool = false;
    #[inline]
    fn from_real(r: Real) -> f64 {
        r.f
    }
    fn sin_cos(self) -> (f64, f64) {
        f64::sin_cos(self)
    }
    fn atan2(self, x: f64) -> f64 {
        f64::atan2(self, x)
    }
    fn certainly_positive(self) -> bool {
        self > 0.0
    }
    fn maybe_zero(self, tiny: f64) -> bool {
        self.abs() <= tiny || self.is_nan()
    }
    fn estimate(self) -> f64 {
        self
    }
}

impl Scalar for Interval {
    type Base = Interval;
    #[inline]
    fn lift(b: Interval) -> Interval {
        b
    }
    #[inline]
    fn cst(x: f64) -> Interval {
        Interval::point(x)
    }
    #[inline]
    fn sqr(self) -> Interval {
        Interval::sqr(self)
    }
    #[inline]
    fn sqrt(self) -> Interval {
        Interval::sqrt(self)
    }
    #[inline]
    fn recip(self) -> Interval {
        Interval::recip(self)
    }
    /// Taylor polynomials with Lagrange remainders. For `|x| ≤ m`, `sin x` is its Taylor
    /// polynomial of degree `2j` plus `cos ξ·x^(2j+1)/(2j+1)!` and `cos x − 1` its polynomial
    /// of degree `2j−1` plus `cos ξ·x^(2j)/(2j)!` (`|ξ| ≤ m`). Three tiers of `m`
    /// (`|x| ≤ 10⁻⁵`: `sin x ∈ x − x³/3! ± m⁵/5!` and `cos x − 1 ∈ −x²/2! + [0, x⁴/4!]`, as
    /// `cos ξ > 0`; `10⁻³`: two more terms; `10⁻²`: two more), each with both remainders
    /// below the rounding error of `x` itself (`2⁻⁵³·|x|`), so no transcendental call and no
    /// wider residuals; larger arguments use [`Interval::sin`] and [`Interval::cos`]. The remainder bounds are products of
    /// non-negative floats rounded up (`mul_up`), the tier's bound on `m` folded into a
    /// constant rounded up: `xⁿ/n! ≤ m·m_tierⁿ⁻¹/n!` (sine), `≤ x²·m_tierⁿ⁻²/n!` (versine).
    fn sin_vers_small(self) -> (Interval, Interval) {
        let m = self.mag();
        if !(m <= 0.01) {
            return (self.sin(), self.cos() - Interval::ONE);
        }
        let k = &*TAYLOR;
        let x2 = self.sqr();
        // `x² ≤ s2` for every `x` of the interval.
        let s2 = x2.sup();
        if m <= 1e-5 {
            // m⁵/5! ≤ m·(10⁻⁵)⁴/120 = m·8.33…e-23;  x⁴/4! ≤ x²·(10⁻⁵)²/24 = x²·4.166…e-12.
            let r5 = mul_up(m, 8.34e-23);
            let r4 = mul_up(s2, 4.17e-12);
            let sin = self * (Interval::ONE - x2 * k[3]) + sym(r5);
            let vers = -(x2 * k[2]) + Interval::new(0.0, r4).unwrap_or(Interval::ENTIRE);
            return (sin, vers);
        }
        let x4 = x2.sqr();
        if m <= 1e-3 {
            // m⁷/7! ≤ m·(10⁻³)⁶/5040 = m·1.98…e-22;  x⁶/6! ≤ x²·(10⁻³)⁴/720 = x²·1.38…e-15.
            let r7 = mul_up(m, 1.99e-22);
            let r6 = mul_up(s2, 1.39e-15);
            let sin = self * (Interval::ONE - x2 * k[3] + x4 * k[5]) + sym(r7);
            let vers = x2 * (x2 * k[4] - k[2]) + sym(r6);
            return (sin, vers);
        }
        // m⁹/9! ≤ m·(10⁻²)⁸/362880 = m·2.75…e-22;  x⁸/8! ≤ x²·(10⁻²)⁶/40320 = x²·2.48…e-17.
        let x6 = x4 * x2;
        let r9 = mul_up(m, 2.76e-22);
        let r8 = mul_up(s2, 2.49e-17);
        let sin = self * (Interval::ONE - x2 * k[3] + x4 * k[5] - x6 * k[7]) + sym(r9);
        let vers = -(x2 * k[2]) + x4 * k[4] - x6 * k[6] + sym(r8);
        (sin, vers)
    }
    #[inline]
    fn value(self) -> Interval {
        self
    }
}

impl Base for Interval {
    const RIGOROUS: bool = true;
    #[inline]
    fn from_real(r: Real) -> Interval {
        r.iv
    }
    fn sin_cos(self) -> (Interval, Interval) {
        Interval::sin_cos(self)
    }
    fn atan2(self, x: Interval) -> Interval {
        Interval::atan2(self, x)
    }
    fn certainly_positive(self) -> bool {
        Interval::certainly_positive(self)
    }
    fn maybe_zero(self, _tiny: f64) -> bool {
        self.is_empty() || self.contains(0.0) || !self.is_bounded_nonempty()
    }
    fn estimate(self) -> f64 {
        self.mid()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_angle_enclosures_contain_libm_values() {
        for &x in &[0.0, 1e-9, -3e-4, 2e-4, 0.0099, -0.3, 0.49] {
            let (s, v) = Interval::point(x).sin_vers_small();
            // libm is accurate to ~1 ulp; the enclosures are at most a few ulps wide.
            let (sf, vf) = x.sin_vers_small();
            assert!(s.inf() - 4.0 * f64::EPSILON * x.abs() <= sf, "{x}: {s}");
            assert!(s.sup() + 4.0 * f64::EPSILON * x.abs() >= sf, "{x}: {s}");
            assert!(v.inf() - 4.0 * f64::EPSILON * vf.abs() <= vf, "{x}: {v}");
            assert!(v.sup() + 4.0 * f64::EPSILON * vf.abs() >= vf, "{x}: {v}");
            assert!(s.wid() <= 2e-15 * x.abs() + 1e-300, "{x}: {s}");
        }
        // Over a whole interval the enclosure contains the values at both ends.
        let x = Interval::new(-2e-4, 3e-4).unwrap();
        let (s, v) = x.sin_vers_small();
        assert!(s.contains((-2e-4f64).sin()) && s.contains((3e-4f64).sin()));
        assert!(v.contains(0.0) && v.inf() <= (3e-4f64).cos() - 1.0);
    }

    /// Against 256-bit reference values (astro-float; the versine as `−2·sin²(x/2)`, exact to
    /// 256 bits even where `cos x − 1` cancels): every tier, both sides of every tier
    /// boundary, points and intervals, and the width claim (remainders below the rounding
    /// of `x`). The versine remainders are visible here (a bound 10× too small fails); the
    /// sine remainders lie below the rounding of the polynomial, so no value test can see
    /// them.
    #[test]
    fn small_angle_enclosures_contain_the_exact_values() {
        use astro_float::{BigFloat, Consts, Radix, RoundingMode};
        const P: usize = 256;
        const RM: RoundingMode = RoundingMode::ToEven;
        let mut cc = Consts::new().expect("astro-float constants");
        let mut exact = |x: f64| {
            let f = BigFloat::from_f64(x, P);
            let h = f
                .div(&BigFloat::from_f64(2.0, P), P, RM)
                .sin(P, RM, &mut cc);
            let vers = h.mul(&h, P, RM).mul(&BigFloat::from_f64(-2.0, P), P, RM);
            (f.sin(P, RM, &mut cc), vers)
        };
        let big = |x: f64| BigFloat::from_f64(x, P);
        let ge = |a: &BigFloat, b: &BigFloat| a.cmp(b).is_some_and(|c| c >= 0);
        let contains = |iv: Interval, v: &BigFloat| ge(v, &big(iv.inf())) && ge(&big(iv.sup()), v);
        // A double near a reference value (for a tolerance only), through its decimal text.
        let to_f64 = |v: &BigFloat| -> f64 {
            let mut cc = Consts::new().expect("astro-float constants");
            let s = v.format(Radix::Dec, RM, &mut cc).expect("format");
            s.parse().unwrap_or_else(|_| panic!("{s}"))
        };
        assert_eq!(to_f64(&big(-3.25e-7)), -3.25e-7);
        assert_eq!(to_f64(&big(0.1)), 0.1);
        let mut xs: Vec<f64> = vec![0.0, 1e-300, 1e-12, 3.3e-9];
        for b in [1e-5f64, 1e-3, 1e-2] {
            for f in [0.3, 0.7, 0.999_999] {
                xs.push(b * f);
            }
            xs.extend([b, b.next_up(), b.next_down()]);
        }
        // Pseudo-random magnitudes 10^[-12, -2) (a fixed LCG: reproducible).
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        for _ in 0..400 {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let u = (seed >> 11) as f64 / (1u64 << 53) as f64;
            xs.push(10f64.powf(-12.0 + 10.0 * u));
        }
        // No subnormal bound from the remainders at a zero or tiny argument (a slow path for
        // later operations; below 1e-154, `x²` itself underflows in any interval arithmetic).
        for x in [0.0, 1e-150, 3e-120, 1e-80] {
            let (s, v) = Interval::point(x).sin_vers_small();
            for b in [s.inf(), s.sup(), v.inf(), v.sup()] {
                assert!(b == 0.0 || b.abs() >= f64::MIN_POSITIVE, "{x:e}: {b:e}");
            }
        }
        let (s, v) = Interval::ZERO.sin_vers_small();
        assert!(s.inf() == 0.0 && s.sup() == 0.0 && v.inf() == 0.0 && v.sup() == 0.0);
        for &a in &xs {
            for x in [a, -a] {
                let (s, v) = Interval::point(x).sin_vers_small();
                let (es, ev) = exact(x);
                assert!(contains(s, &es), "sin {x:e}: {s:?} misses {es:?}");
                assert!(contains(v, &ev), "vers {x:e}: {v:?} misses {ev:?}");
                let ulp = f64::EPSILON / 2.0 * x.abs();
                assert!(
                    s.wid() <= 20.0 * ulp + 1e-300,
                    "sin {x:e}: width {:e}",
                    s.wid()
                );
                let vf = to_f64(&ev).abs();
                // (Above 10⁻², the enclosures come from `cos x − 1`: only absolutely tight.)
                assert!(
                    x.abs() > 1e-2 || v.wid() <= ulp + 5.0 * f64::EPSILON * vf + 1e-300,
                    "vers {x:e}: width {:e}",
                    v.wid()
                );
            }
            // An interval from a fraction of `a` to `a`, and one straddling zero.
            for iv in [Interval::new(0.3 * a, a), Interval::new(-0.5 * a, a)] {
                let iv = iv.unwrap();
                let (s, v) = iv.sin_vers_small();
                for x in [iv.inf(), iv.mid(), iv.sup()] {
                    let (es, ev) = exact(x);
                    assert!(contains(s, &es) && contains(v, &ev), "{iv:?} at {x:e}");
                }
            }
        }
    }

    #[test]
    fn real_decimal_and_degrees() {
        let r = Real::decimal("0.1").unwrap();
        assert!(r.iv.contains(0.1) && r.iv.wid() > 0.0);
        let d = Real::degrees(180.0);
        assert!(d.iv.subset(Interval::PI.inflate(1e-15)));
    }
}
