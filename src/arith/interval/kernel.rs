//! The portable interval kernel: outward rounding in plain round-to-nearest arithmetic.
//!
//! Nothing here changes the floating-point environment (MXCSR, FPCR): every operation is an
//! ordinary round-to-nearest IEEE 754 operation that the compiler understands (a changed
//! rounding mode is undefined behaviour for LLVM, rust-lang/rust#72252). An interval
//! `[a, b]` is stored as inari stores it, `[−a; b]` (fields `n = −a`, `p = b`), so that both
//! fields are *upper* bounds and every bound is rounded in the same direction, up; the empty
//! set is `[NaN; NaN]`. For a non-empty interval `n, p ∈ (−∞, +∞]` (`−∞` never occurs).
//!
//! # Rounding up
//! Each bound is first computed rounded to nearest, `s = RN(x)`; an *error term* then says on
//! which side of `s` the exact value `x` lies, and `s` moves one ulp up (`next_up`, done on
//! the bits without a branch) only where `x > s`. Exact results (`[0, 0]`, `2·3`, `1/4`)
//! therefore stay exact, and a rounded bound is the correctly rounded upward value, as
//! with a directed rounding mode; the result equals inari's bit for bit wherever the
//! error term is exact, which the property tests (`kernel_tests.rs`) check against inari.
//!
//! - **Sum** `a + b` (also `−`, `wid`, `rad`): Fast2Sum with the operands ordered by
//!   magnitude, `e = small − (s − big)`, exact for all finite operands whenever `s` does not
//!   overflow (also in the subnormal range: sums are exact there), and no intermediate
//!   overflows (unlike TwoSum, where `3.563e307 + (−MAX)` overflows inside). Outside: `s = +∞`
//!   is the correct upward result (and `e` is `−∞` or NaN, so it stays); `s = −∞` from finite
//!   operands means `x < −MAX`, and `e = +∞` moves it to `−MAX`. Infinite operands are `+∞`
//!   only, so `s = +∞` is exact.
//! - **Product** `a·b`: with FMA (`cfg(target_feature = "fma")`, `f64::mul_add`) the
//!   residual `fma(a, b, −p)`. The exact residual `ab − p` is a multiple of
//!   `2^(e_a + e_b)` (integer-significand exponents); for `|p| ≥ 2⁻⁹⁶⁸` this is `≥ 2⁻¹⁰⁷⁴`,
//!   so the residual is exact (representable) and in particular has the right sign. For
//!   `|p| < 2⁻⁹⁶⁸` (including a product that underflowed to zero) the residual may itself
//!   round to zero: there the operands and `p` are scaled by powers of two (exact, no
//!   overflow by the choice of the split, see [`prod_minus_tiny`]) so that the scaled
//!   residual `2¹⁰⁷⁴(ab − p)` has its correct sign. Overflow: `p = +∞` stays (correct),
//!   `p = −∞` from finite operands has residual `+∞` and becomes `−MAX`. An infinite operand
//!   gives a NaN residual (`∞ − ∞`): the product is then exact in the extended reals (the
//!   interval tables never multiply `∞` by zero) and stays.
//!   The interval product's fast path ([`Mul`] for `Kv`) uses the unscaled residual only when
//!   every non-zero bound of both operands is at least `2⁻⁴⁸⁴` in magnitude, so that every
//!   product of two bounds it rounds is zero or at least `2⁻⁹⁶⁸`; other operands go through
//!   [`mul_up`] above (`Kv::mul_general`).
//!   Without FMA: Dekker's TwoProduct (Veltkamp split), exact when both operands are normal,
//!   `|a|, |b| ≤ 2⁹⁹⁵` (no overflow in the split) and `2⁻⁹⁶⁶ ≤ |p| ≤ 2¹⁰²⁰`
//!   (`e_a + e_b ≥ e_min + p − 1`, no overflow of the partial products). Outside that
//!   range (zeros and infinities excepted, which are exact as above) the bound is simply
//!   widened by one ulp: `next_up(RN(ab)) ≥ ab` always, so it is never tighter than proved.
//! - **Quotient** `a/b`: `q = RN(a/b)` and the sign of `a/b − q` is the sign of
//!   `(a − qb)·sign(b)`, with `qb − a` computed as the product residual above
//!   (`fma(q, b, −a)`, exact in sign whenever `|a| ≥ 2⁻⁹⁶⁸`, scaled below; Dekker without
//!   FMA, where `qb − a = (h − a) + l` with `h − a` exact by Sterbenz). `q = ±∞` from finite
//!   operands is an overflow (residual `±∞`, handled as for the product); `x/∞` and `∞/x`
//!   are exact in the extended reals (NaN residual, kept).
//! - **Square root** `√x`: `s = RN(√x)` and the sign of `s² − x` (product residual with
//!   `a = b = s`, `c = x`; `s ≥ 2⁻⁵³⁷` is always normal, so the scaling of tiny `x` is exact).
//! - **Signed zeros** are arbitrary in the representation (as in inari); [`Kv::inf`] returns
//!   `−0.0` and [`Kv::sup`] `+0.0` for a zero bound. `next_up` of either zero is the
//!   smallest subnormal.
//! - **Empty operands** propagate as NaN through every rounded operation (a NaN error term
//!   never moves a bound, and moving a NaN leaves a NaN); the interval operations test for
//!   emptiness first wherever a NaN would not do.
//!
//! The interval operations (`×`, `÷`, `recip`, `sqr`, `sqrt`, `abs`, `min`, `max`, hull,
//! intersection, `mid`, `wid`, `rad`, `mag`, `mig`, the comparisons) follow inari 2.0's case
//! tables exactly, so the set semantics (division by an interval containing zero gives the
//! whole line or a half-line, `x·∅ = ∅`, `[0, 0]·[−∞, ∞] = [0, 0]`) are inari's.
//!
//! The rounding helpers are generic over `const F: bool` (FMA residuals or Dekker) so that
//! the tests check both in one build; [`Iv`] uses FMA exactly when the target has it.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// `2^k` for `−1022 ≤ k ≤ 1023`.
const fn pow2(k: i32) -> f64 {
    f64::from_bits(((1023 + k) as u64) << 52)
}

/// Below this magnitude of `c`, the residual `ab − c` may not be exact: scaled.
const TINY: f64 = pow2(-968);
/// The scale factor of the tiny paths, `2⁵³⁷` (applied once or twice: `2¹⁰⁷⁴`).
const S537: f64 = pow2(537);
/// `2⁴⁸⁶`: operands up to this magnitude can both be scaled by `2⁵³⁷` without overflow.
const SPLIT_BIG: f64 = pow2(486);
const SIGN: u64 = 1 << 63;

/// `x`, or `next_up(x)` when `up` (on the bits, without a branch). `x` is never `+∞` when
/// `up` holds (see the module doc); `next_up(−∞) = −MAX`, `next_up(±0) = 2⁻¹⁰⁷⁴`, a NaN
/// stays a NaN.
#[inline(always)]
fn up_if(x: f64, up: bool) -> f64 {
    // `x + 0.0` turns −0 into +0 (round to nearest) and leaves every other value unchanged.
    let b = (x + 0.0).to_bits() as i64;
    // +1 for x ≥ +0 (toward +∞), −1 for x < 0 (smaller magnitude).
    let step = (b >> 63) | 1;
    f64::from_bits(b.wrapping_add(step & -(up as i64)) as u64)
}

/// `max(a, b)` for operands that are not NaN (one instruction, unlike `f64::max`).
#[inline(always)]
fn fmax(a: f64, b: f64) -> f64 {
    if a > b {
        a
    } else {
        b
    }
}

/// `RU(a + b)` for `a, b ∈ (−∞, +∞]` or NaN.
#[inline(always)]
pub(crate) fn add_up(a: f64, b: f64) -> f64 {
    let s = a + b;
    // Fast2Sum: exact error for |big| ≥ |small| whenever `s` is finite.
    let (big, small) = if a.abs() >= b.abs() { (a, b) } else { (b, a) };
    let e = small - (s - big);
    up_if(s, e > 0.0)
}

/// A double with the sign of `ab − c` (zero iff `ab = c`), or NaN where `ab − c` is exact
/// in the extended reals because a factor is infinite (then `c` is kept as it is). `c` must
/// be `RN(ab)` or (quotients, square roots) a double with `ab` within a relative `2⁻⁵²` of
/// it or `ab` overflowing. `out` is returned where the sign is not known (Dekker outside its
/// range): the caller picks the value that moves its bound outward.
#[inline(always)]
fn prod_minus<const F: bool>(a: f64, b: f64, c: f64, out: f64) -> f64 {
    if F {
        // A zero factor makes the residual −c, exact; non-short-circuit `|`: no branch.
        if (c.abs() >= TINY) | (a == 0.0) | (b == 0.0) {
            a.mul_add(b, -c)
        } else {
            prod_minus_tiny(a, b, c)
        }
    } else {
        prod_minus_dekker(a, b, c, out)
    }
}

/// The FMA residual for `|c| < 2⁻⁹⁶⁸` (or NaN `c`): `2¹⁰⁷⁴·(ab − c)` computed as
/// `fma(a', b', −c')` with `a'b' = 2¹⁰⁷⁴·ab` and `c' = 2¹⁰⁷⁴·c`, all exact: `|c'| < 2¹⁰⁶`;
/// `|ab| ≈ |c| < 2⁻⁹⁶⁷`, so either both factors are `≤ 2⁴⁸⁶` and each is scaled by `2⁵³⁷`
/// (`≤ 2¹⁰²³`), or the larger is `> 2⁴⁸⁶`, the smaller `< 2⁻¹⁴⁵³` and it alone takes `2¹⁰⁷⁴`.
/// The exact scaled residual is a multiple of `2^(e_a + e_b + 1074) ≥ 2⁻¹⁰⁷⁴` (and of
/// `2^(e_c + 1074)`), so when it is not zero its rounded value is not zero and has its sign.
#[cold]
#[inline(never)]
fn prod_minus_tiny(a: f64, b: f64, c: f64) -> f64 {
    let (big, small) = if a.abs() >= b.abs() { (a, b) } else { (b, a) };
    let (x, y) = if big.abs() <= SPLIT_BIG {
        (big * S537, small * S537)
    } else {
        (big, small * S537 * S537)
    };
    x.mul_add(y, -(c * S537 * S537))
}

/// Veltkamp's split `a = hi + lo` (exact for `|a| ≤ 2⁹⁹⁵`).
#[inline(always)]
fn split(a: f64) -> (f64, f64) {
    let t = 134_217_729.0 * a; // 2^27 + 1
    let hi = t - (t - a);
    (hi, a - hi)
}

/// [`prod_minus`] without FMA: Dekker's TwoProduct `ab = h + l`, then `ab − c = (h − c) + l`
/// with `h − c` exact (Sterbenz: `c/2 ≤ h ≤ 2c`) and the final sum rounded with its sign
/// (a sum of doubles rounds to zero only when it is zero).
#[inline(always)]
fn prod_minus_dekker(a: f64, b: f64, c: f64, out: f64) -> f64 {
    if c.is_nan() {
        return c;
    }
    if a.is_infinite() || b.is_infinite() {
        // Exact in the extended reals (`∞·y = c`, `∞/y`, `x/∞`), or `q = ±∞` a quotient's
        // overflow from finite `c`: then `qb − c` has the sign of `qb`.
        return if c.is_infinite() { f64::NAN } else { a * b };
    }
    if a == 0.0 || b == 0.0 || c.is_infinite() {
        // ab = 0 exactly; or c = RN(ab) overflowed from finite factors.
        return -c;
    }
    let (ma, mb, mc) = (a.abs(), b.abs(), c.abs());
    if !(ma >= f64::MIN_POSITIVE
        && mb >= f64::MIN_POSITIVE
        && ma <= pow2(995)
        && mb <= pow2(995)
        && mc >= pow2(-966)
        && mc <= pow2(1020))
    {
        return out;
    }
    let h = a * b;
    let (ah, al) = split(a);
    let (bh, bl) = split(b);
    let l = ((ah * bh - h) + ah * bl + al * bh) + al * bl;
    (h - c) + l
}

/// `RU(a·b)` (operands as the interval tables pass them: never `0·∞`).
#[inline(always)]
pub(crate) fn mul_up<const F: bool>(a: f64, b: f64) -> f64 {
    let p = a * b;
    let d = prod_minus::<F>(a, b, p, 1.0);
    up_if(p, d > 0.0)
}

/// `RU(a/b)` (`b ≠ 0`).
#[inline(always)]
pub(crate) fn div_up<const F: bool>(a: f64, b: f64) -> f64 {
    let q = a / b;
    // a/b > q ⟺ (a − qb)·sign(b) > 0 ⟺ (qb − a)·sign(b) < 0.
    let d = prod_minus::<F>(q, b, a, -b);
    let ds = f64::from_bits(d.to_bits() ^ (b.to_bits() & SIGN));
    up_if(q, ds < 0.0)
}

/// `RU(√x)` (`x ≥ 0`).
#[inline(always)]
pub(crate) fn sqrt_up<const F: bool>(x: f64) -> f64 {
    let s = x.sqrt();
    // √x > s ⟺ s² − x < 0.
    let d = prod_minus::<F>(s, s, x, -1.0);
    up_if(s, d < 0.0)
}

/// `RU(−√x) = −RD(√x)` (`x > 0`).
#[inline(always)]
pub(crate) fn neg_sqrt_up<const F: bool>(x: f64) -> f64 {
    let s = x.sqrt();
    // √x < s ⟺ s² − x > 0: then −s moves up.
    let d = prod_minus::<F>(s, s, x, 1.0);
    up_if(-s, d > 0.0)
}

/// An interval `[−n; p]` of the portable kernel; `F`: FMA residuals (else Dekker).
#[derive(Clone, Copy)]
pub(crate) struct Kv<const F: bool> {
    /// `−inf` (rounded up).
    n: f64,
    /// `sup` (rounded up).
    p: f64,
}

/// The kernel of this build: FMA residuals exactly when the target has FMA.
pub(crate) type Iv = Kv<{ cfg!(target_feature = "fma") }>;

/// inari's interval classes.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Class {
    /// Empty.
    E,
    /// `a < 0 < b`.
    M,
    /// `a < 0 ∧ b = 0`.
    N0,
    /// `b < 0`.
    N1,
    /// `a = 0 ∧ b > 0`.
    P0,
    /// `a > 0`.
    P1,
    /// `a = b = 0`.
    Z,
}

impl<const F: bool> Kv<F> {
    pub(crate) const EMPTY: Self = Kv {
        n: f64::NAN,
        p: f64::NAN,
    };
    pub(crate) const ENTIRE: Self = Kv {
        n: f64::INFINITY,
        p: f64::INFINITY,
    };
    /// The two doubles around π (inari's `PI`).
    pub(crate) const PI: Self = Kv {
        n: -std::f64::consts::PI,
        // The double above π (π's nearest double lies below it).
        p: f64::from_bits(std::f64::consts::PI.to_bits() + 1),
    };
    const ZERO: Self = Kv { n: 0.0, p: 0.0 };

    /// `[lo, hi]` for constants (`lo ≤ hi` finite or outward infinite; not checked).
    pub(crate) const fn cst(lo: f64, hi: f64) -> Self {
        Kv { n: -lo, p: hi }
    }

    /// `[lo, hi]`, or `None` when `lo > hi`, either is NaN, `lo = +∞` or `hi = −∞`.
    pub(crate) fn with_bounds(lo: f64, hi: f64) -> Option<Self> {
        if lo <= hi && lo != f64::INFINITY && hi != f64::NEG_INFINITY {
            Some(Kv { n: -lo, p: hi })
        } else {
            None
        }
    }

    fn class(self) -> Class {
        // Bits: b ≤ 0, −a ≤ 0, b ≥ 0, −a ≥ 0 (as inari's codes).
        let code = (((self.p <= 0.0) as u8) << 3)
            | (((self.n <= 0.0) as u8) << 2)
            | (((self.p >= 0.0) as u8) << 1)
            | ((self.n >= 0.0) as u8);
        match code {
            0b0011 => Class::M,
            0b1011 => Class::N0,
            0b1001 => Class::N1,
            0b0111 => Class::P0,
            0b0110 => Class::P1,
            0b1111 => Class::Z,
            _ => Class::E,
        }
    }

    pub(crate) fn is_empty(self) -> bool {
        self.n.is_nan()
    }

    pub(crate) fn inf(self) -> f64 {
        let x = -self.n;
        if x.is_nan() {
            f64::INFINITY
        } else if x == 0.0 {
            -0.0
        } else {
            x
        }
    }

    pub(crate) fn sup(self) -> f64 {
        let x = self.p;
        if x.is_nan() {
            f64::NEG_INFINITY
        } else if x == 0.0 {
            0.0
        } else {
            x
        }
    }

    /// inari's `mid` (Table VII of doi:10.1145/2493882).
    pub(crate) fn mid(self) -> f64 {
        let a = -self.n;
        let b = self.p;
        match (a == f64::NEG_INFINITY, b == f64::INFINITY) {
            (false, false) => {
                let mid = 0.5 * (a + b);
                if mid.is_infinite() {
                    0.5 * a + 0.5 * b
                } else if mid == 0.0 {
                    0.0
                } else {
                    mid
                }
            }
            (false, true) => f64::MAX,
            (true, false) => f64::MIN,
            (true, true) => 0.0,
        }
    }

    pub(crate) fn wid(self) -> f64 {
        let w = add_up(self.p, self.n);
        if w == 0.0 {
            0.0
        } else {
            w
        }
    }

    pub(crate) fn rad(self) -> f64 {
        let m = self.mid();
        f64::max(add_up(m, self.n), add_up(self.p, -m))
    }

    pub(crate) fn mag(self) -> f64 {
        if self.is_empty() {
            return f64::NAN;
        }
        f64::max(self.n.abs(), self.p.abs())
    }

    pub(crate) fn mig(self) -> f64 {
        if self.is_empty() {
            return f64::NAN;
        }
        if self.n >= 0.0 && self.p >= 0.0 {
            return 0.0;
        }
        f64::min(self.n.abs(), self.p.abs())
    }

    pub(crate) fn contains(self, x: f64) -> bool {
        x.is_finite() && -x <= self.n && x <= self.p
    }

    pub(crate) fn subset(self, o: Self) -> bool {
        self.is_empty() || (self.n <= o.n && self.p <= o.p)
    }

    pub(crate) fn interior(self, o: Self) -> bool {
        let inf = f64::INFINITY;
        let l = self.is_empty() || self.p < o.p || (self.p == inf && o.p == inf);
        let r = self.is_empty() || self.n < o.n || (self.n == inf && o.n == inf);
        l && r
    }

    pub(crate) fn convex_hull(self, o: Self) -> Self {
        if self.is_empty() {
            return o;
        }
        if o.is_empty() {
            return self;
        }
        Kv {
            n: self.n.max(o.n),
            p: self.p.max(o.p),
        }
    }

    pub(crate) fn intersection(self, o: Self) -> Self {
        if self.is_empty() || o.is_empty() {
            return Self::EMPTY;
        }
        let i = Kv {
            n: self.n.min(o.n),
            p: self.p.min(o.p),
        };
        if -i.n > i.p {
            Self::EMPTY
        } else {
            i
        }
    }

    pub(crate) fn abs(self) -> Self {
        match self.class() {
            Class::E | Class::P0 | Class::P1 | Class::Z => self,
            Class::M => Kv {
                n: 0.0,
                p: self.n.max(self.p),
            },
            Class::N0 | Class::N1 => -self,
        }
    }

    pub(crate) fn max(self, o: Self) -> Self {
        if self.is_empty() || o.is_empty() {
            return Self::EMPTY;
        }
        Kv {
            n: self.n.min(o.n),
            p: self.p.max(o.p),
        }
    }

    pub(crate) fn min(self, o: Self) -> Self {
        if self.is_empty() || o.is_empty() {
            return Self::EMPTY;
        }
        Kv {
            n: self.n.max(o.n),
            p: self.p.min(o.p),
        }
    }

    /// `[RD(mig²), RU(mag²)]`: inari's table in one formula (its three non-empty cases are
    /// `[b², a²]`, `[a², b²]` and `[0, max(a², b²)]`), without a branch.
    #[inline]
    pub(crate) fn sqr(self) -> Self {
        let (an, ap) = (self.n.abs(), self.p.abs());
        let mag = an.max(ap);
        // 0 when the interval holds 0 (n ≥ 0 and p ≥ 0); NaN for the empty set.
        let mig = if self.n >= 0.0 && self.p >= 0.0 {
            0.0
        } else {
            an.min(ap)
        };
        Kv {
            n: mul_up::<F>(mig, -mig),
            p: mul_up::<F>(mag, mag),
        }
    }

    pub(crate) fn sqrt(self) -> Self {
        if self.is_empty() {
            return Self::EMPTY;
        }
        let a = -self.n;
        let b = self.p;
        if b < 0.0 {
            Self::EMPTY
        } else if a <= 0.0 {
            Kv {
                n: 0.0,
                p: sqrt_up::<F>(b),
            }
        } else {
            Kv {
                n: neg_sqrt_up::<F>(a),
                p: sqrt_up::<F>(b),
            }
        }
    }

    pub(crate) fn recip(self) -> Self {
        let (n, p) = (self.n, self.p);
        match self.class() {
            Class::E | Class::Z => Self::EMPTY,
            Class::M => Self::ENTIRE,
            // [−∞, 1/a]
            Class::N0 => Kv {
                n: f64::INFINITY,
                p: div_up::<F>(-1.0, n),
            },
            // [1/b, 1/a]
            Class::N1 | Class::P1 => Kv {
                n: div_up::<F>(-1.0, p),
                p: div_up::<F>(-1.0, n),
            },
            // [1/b, +∞]
            Class::P0 => Kv {
                n: div_up::<F>(-1.0, p),
                p: f64::INFINITY,
            },
        }
    }
}

impl<const F: bool> PartialEq for Kv<F> {
    fn eq(&self, o: &Self) -> bool {
        (self.is_empty() && o.is_empty()) || (self.n == o.n && self.p == o.p)
    }
}

impl<const F: bool> Eq for Kv<F> {}

impl<const F: bool> TryFrom<(f64, f64)> for Kv<F> {
    type Error = ();
    fn try_from((lo, hi): (f64, f64)) -> Result<Self, ()> {
        Self::with_bounds(lo, hi).ok_or(())
    }
}

impl<const F: bool> Neg for Kv<F> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Kv {
            n: self.p,
            p: self.n,
        }
    }
}

impl<const F: bool> Add for Kv<F> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Kv {
            n: add_up(self.n, o.n),
            p: add_up(self.p, o.p),
        }
    }
}

impl<const F: bool> Sub for Kv<F> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Kv {
            n: add_up(self.n, o.p),
            p: add_up(self.p, o.n),
        }
    }
}

impl<const F: bool> Mul for Kv<F> {
    type Output = Self;
    /// Bounded operands whose non-zero bounds all have magnitudes `≥ 2⁻⁴⁸⁴` (the
    /// certificates' case), with FMA: for `x = [a, b]`, `y = [c, d]`, the exact product is
    /// `[min(a·y_a, b·y_b), max(a·z_a, b·z_b)]` with `z_v = d` and `y_v = c` where `v ≥ 0`
    /// (else `z_v = c`, `y_v = d`): for a fixed factor `v`, `v·y` is linear in `y`, so its
    /// extremes over `[c, d]` are at the end chosen by the sign of `v`. Four products, each
    /// rounded one way only (`max RU(·) = RU(max ·)`: rounding up is monotone), so this equals
    /// inari's table without its branches on the operands' signs (the selections are
    /// branch-free). Every non-zero product of two such bounds is `≥ 2⁻⁹⁶⁸` in magnitude, so
    /// its FMA residual is exact (see the module doc); a zero bound gives an exact zero
    /// product, whatever end the selection picks. Other operands: [`Kv::mul_general`].
    #[inline]
    // Non-short-circuit `&`/`|` (no branch per operand), not `Range::contains`.
    #[allow(clippy::manual_range_contains)]
    fn mul(self, o: Self) -> Self {
        let (n1, p1, n2, p2) = (self.n, self.p, o.n, o.p);
        // Zero, or finite with magnitude ≥ 2⁻⁴⁸⁴ (false for NaN, i.e. the empty set, and ∞).
        let ok = |x: f64| {
            let a = x.abs();
            (a == 0.0) | ((a >= OPERAND_TINY) & (a < f64::INFINITY))
        };
        if F && ok(n1) & ok(p1) & ok(n2) & ok(p2) {
            // a = −n1, b = p1, c = −n2, d = p2.
            // sup = max(RU(a·z_a), RU(b·z_b)): a ≥ 0 ⟺ n1 ≤ 0.
            //   a·z_a = n1·(−p2) (a ≥ 0) or n1·n2 (a < 0); b·z_b = p1·p2 or p1·(−n2).
            // −inf = max(RU(−a·y_a), RU(−b·y_b)):
            //   −a·y_a = n1·(−n2) (a ≥ 0) or n1·p2; −b·y_b = p1·n2 (b ≥ 0) or p1·(−p2).
            let (a_nonneg, b_nonneg) = (n1 <= 0.0, p1 >= 0.0);
            let x = [n1, p1, n1, p1];
            let y = [
                if a_nonneg { -p2 } else { n2 },
                if b_nonneg { p2 } else { -n2 },
                if a_nonneg { -n2 } else { p2 },
                if b_nonneg { n2 } else { -p2 },
            ];
            let pr: [f64; 4] = std::array::from_fn(|i| x[i] * y[i]);
            let up: [f64; 4] =
                std::array::from_fn(|i| up_if(pr[i], x[i].mul_add(y[i], -pr[i]) > 0.0));
            Kv {
                n: fmax(up[2], up[3]),
                p: fmax(up[0], up[1]),
            }
        } else {
            self.mul_general(o)
        }
    }
}

/// `2⁻⁴⁸⁴`: products of two non-zero doubles at least this large in magnitude are at least
/// `2⁻⁹⁶⁸` (the product fast path's condition for exact FMA residuals).
const OPERAND_TINY: f64 = pow2(-484);

impl<const F: bool> Kv<F> {
    /// The product outside the fast path of [`Mul`]: without FMA, with a bound of magnitude
    /// below `2⁻⁴⁸⁴`, or with unbounded or empty operands. Bounded operands: the four products
    /// of the bounds, each rounded up both ways ([`mul_up`], scaled where tiny), and their
    /// extremes; otherwise [`Kv::mul_table`].
    #[inline(never)]
    fn mul_general(self, o: Self) -> Self {
        let (n1, p1, n2, p2) = (self.n, self.p, o.n, o.p);
        let m = f64::INFINITY;
        if n1 < m && p1 < m && n2 < m && p2 < m {
            // a = −n1, b = p1, c = −n2, d = p2; −ac, −ad, −bc, −bd and ac, ad, bc, bd.
            let lo = [
                mul_up::<F>(n1, -n2),
                mul_up::<F>(n1, p2),
                mul_up::<F>(p1, n2),
                mul_up::<F>(p1, -p2),
            ];
            let hi = [
                mul_up::<F>(n1, n2),
                mul_up::<F>(-n1, p2),
                mul_up::<F>(p1, -n2),
                mul_up::<F>(p1, p2),
            ];
            Kv {
                n: fmax(fmax(lo[0], lo[1]), fmax(lo[2], lo[3])),
                p: fmax(fmax(hi[0], hi[1]), fmax(hi[2], hi[3])),
            }
        } else {
            self.mul_table(o)
        }
    }
}

impl<const F: bool> Kv<F> {
    /// inari's table: `x = [a, b] = [−n1; p1]`, `y = [c, d] = [−n2; p2]`.
    #[inline(never)]
    fn mul_table(self, o: Self) -> Self {
        use Class::*;
        let (n1, p1, n2, p2) = (self.n, self.p, o.n, o.p);
        let m = mul_up::<F>;
        match (self.class(), o.class()) {
            (E, _) | (_, E) => Self::EMPTY,
            (Z, _) | (_, Z) => Self::ZERO,
            // [min(ad, bc), max(ac, bd)]
            (M, M) => Kv {
                n: m(n1, p2).max(m(p1, n2)),
                p: m(n1, n2).max(m(p1, p2)),
            },
            // [bc, ac]
            (M, N0 | N1) => Kv {
                n: m(p1, n2),
                p: m(n1, n2),
            },
            // [ad, bd]
            (M, P0 | P1) => Kv {
                n: m(n1, p2),
                p: m(p1, p2),
            },
            // [ad, ac]
            (N0 | N1, M) => Kv {
                n: m(n1, p2),
                p: m(n1, n2),
            },
            // [bd, ac]
            (N0 | N1, N0 | N1) => Kv {
                n: m(-p1, p2),
                p: m(n1, n2),
            },
            // [ad, bc]
            (N0 | N1, P0 | P1) => Kv {
                n: m(n1, p2),
                p: m(p1, -n2),
            },
            // [bc, bd]
            (P0 | P1, M) => Kv {
                n: m(p1, n2),
                p: m(p1, p2),
            },
            // [bc, ad]
            (P0 | P1, N0 | N1) => Kv {
                n: m(p1, n2),
                p: m(-n1, p2),
            },
            // [ac, bd]
            (P0 | P1, P0 | P1) => Kv {
                n: m(n1, -n2),
                p: m(p1, p2),
            },
        }
    }
}

impl<const F: bool> Div for Kv<F> {
    type Output = Self;
    /// inari's table: `x = [a, b] = [−n1; p1]`, `y = [c, d] = [−n2; p2]`.
    #[inline]
    fn div(self, o: Self) -> Self {
        use Class::*;
        let (n1, p1, n2, p2) = (self.n, self.p, o.n, o.p);
        let d = div_up::<F>;
        let inf = f64::INFINITY;
        match (self.class(), o.class()) {
            (E, _) | (_, E) | (_, Z) => Self::EMPTY,
            (Z, _) => Self::ZERO,
            (M, M | N0 | P0) | (N0 | N1 | P0 | P1, M) => Self::ENTIRE,
            // [b/d, a/d]
            (M, N1) => Kv {
                n: d(p1, -p2),
                p: d(n1, -p2),
            },
            // [a/c, b/c]
            (M, P1) => Kv {
                n: d(n1, -n2),
                p: d(p1, -n2),
            },
            // [b/c, +∞]
            (N0 | N1, N0) => Kv {
                n: d(p1, n2),
                p: inf,
            },
            // [b/c, a/d]
            (N0 | N1, N1) => Kv {
                n: d(p1, n2),
                p: d(-n1, p2),
            },
            // [−∞, b/d]
            (N0 | N1, P0) => Kv {
                n: inf,
                p: d(p1, p2),
            },
            // [a/c, b/d]
            (N0 | N1, P1) => Kv {
                n: d(n1, -n2),
                p: d(p1, p2),
            },
            // [−∞, a/c]
            (P0 | P1, N0) => Kv {
                n: inf,
                p: d(n1, n2),
            },
            // [b/d, a/c]
            (P0 | P1, N1) => Kv {
                n: d(-p1, p2),
                p: d(n1, n2),
            },
            // [a/d, +∞]
            (P0 | P1, P0) => Kv {
                n: d(n1, p2),
                p: inf,
            },
            // [a/d, b/c]
            (P0 | P1, P1) => Kv {
                n: d(n1, p2),
                p: d(p1, -n2),
            },
        }
    }
}
