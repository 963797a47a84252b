//! Rigorous enclosures of `sin`, `cos`, `atan`, `asin` and `atan2`, in pure Rust on inari's
//! outward-rounded `+ − × ÷ √`.
//!
//! - **Sine and cosine.** A double `x` is reduced to `r = x − k·π/2` (`|r| ≤ π/4` up to
//!   rounding): for `|x| ≤ 10⁵` by Cody–Waite (π/2 split into two 33-bit doubles and an
//!   enclosed remainder, so `k·P₁`, `k·P₂` are exact), beyond by an exact integer product
//!   with 1280 bits of 2/π (Payne–Hanek: the fraction of `x·2/π` is known to better than
//!   2⁻³⁰⁰, while no double lies closer than about 2⁻⁶¹ to a multiple of π/2). Then Taylor
//!   polynomials of degree 19/18 with Lagrange remainders on `r`. An interval's range is
//!   the hull of the values at its ends and of `±1` at every critical point `j·π/2` that
//!   may lie inside (decided from the enclosures of the reduced ends), so wide intervals
//!   are enclosed correctly too.
//! - **Arctangent.** `atan x = atan c + atan t` with `c = i/8` the nearest eighth and
//!   `t = (x − c)/(1 + x·c)` (`|t| ≤ 1/16`; `c = 0` below 0.09); for `x > 1`, `atan x = π/2 − atan(1/x)`. The
//!   alternating series of `atan t` to degree 15, with remainder below its first omitted
//!   term `|t|¹⁷/17`. The constants `atan(i/8)` and `π/2 − atan(i/8)` are double-double
//!   pairs `hi + lo` with `lo` enclosed by its two neighbouring doubles (checked against
//!   high-precision values in the tests), so the result is rounded essentially once.
//! - **Arcsine** from the arctangent: `asin x = atan(x/√((1−x)(1+x)))` for `|x| ≤ ¾`,
//!   `π/2 − 2·atan(√((1−x)/(1+x)))` above (no cancellation near 1).
//! - **atan2** by half-planes (`atan(y/x)`, `±π/2 − atan(x/y)`, `π + atan(y/x)`); boxes across
//!   the branch cut on the negative x-axis or containing the origin get the hull of all angles
//!   they may have.

use std::sync::LazyLock;

use num_bigint::{BigInt, BigUint};

use super::Interval;

/// A constant `hi + lo` with `hi` a double and the exact residual within a double of `lo`.
#[derive(Clone, Copy)]
struct Dd {
    hi: f64,
    lo: f64,
}

impl Dd {
    /// An enclosure of the residual `value − hi`: `lo` is its nearest double, so the exact
    /// residual lies between `lo`'s neighbours.
    fn small(self) -> Interval {
        Interval::new(self.lo.next_down(), self.lo.next_up()).unwrap_or(Interval::ENTIRE)
    }
    /// An enclosure of the constant.
    fn enclosure(self) -> Interval {
        Interval::point(self.hi) + self.small()
    }
    /// An enclosure of `constant + s`, adding the small parts first (one final rounding).
    fn plus(self, s: Interval) -> Interval {
        Interval::point(self.hi) + (self.small() + s)
    }
}

/// π.
const PI: Dd = Dd {
    hi: std::f64::consts::PI,
    lo: 1.224_646_799_147_353_2e-16,
};
/// π/2.
const FRAC_PI_2: Dd = Dd {
    hi: std::f64::consts::FRAC_PI_2,
    lo: 6.123_233_995_736_766e-17,
};

/// `atan(i/8)`, `i = 0..=8`.
const ATAN_EIGHTHS: [Dd; 9] = [
    Dd { hi: 0.0, lo: 0.0 },
    Dd {
        hi: 0.124_354_994_546_761_44,
        lo: -3.125_324_142_453_938_3e-18,
    },
    Dd {
        hi: 0.244_978_663_126_864_14,
        lo: 1.069_875_561_873_445_1e-17,
    },
    Dd {
        hi: 0.358_770_670_270_572_25,
        lo: -2.462_381_558_263_863_5e-17,
    },
    Dd {
        hi: 0.463_647_609_000_806_1,
        lo: 2.269_877_745_296_168_7e-17,
    },
    Dd {
        hi: 0.558_599_315_343_562_4,
        lo: -5.455_630_548_591_626_4e-18,
    },
    Dd {
        hi: 0.643_501_108_793_284_4,
        lo: 1.583_478_505_144_428_6e-17,
    },
    Dd {
        hi: 0.718_829_999_621_624_5,
        lo: -2.147_838_844_445_698_3e-17,
    },
    Dd {
        hi: std::f64::consts::FRAC_PI_4,
        lo: 3.061_616_997_868_383e-17,
    },
];

/// `π/2 − atan(i/8)` (= `atan(8/i)`), `i = 0..=8`.
const ACOT_EIGHTHS: [Dd; 9] = [
    FRAC_PI_2,
    Dd {
        hi: 1.446_441_332_248_135,
        lo: 9.211_323_971_545_052e-17,
    },
    Dd {
        hi: 1.325_817_663_668_032_6,
        lo: -8.824_429_373_951_136e-17,
    },
    Dd {
        hi: 1.212_025_656_524_324_4,
        lo: 3.034_500_430_874_847e-17,
    },
    Dd {
        hi: 1.107_148_717_794_090_4,
        lo: 9.404_471_373_566_38e-17,
    },
    Dd {
        hi: 1.012_197_011_451_334_1,
        lo: 6.668_797_050_595_929e-17,
    },
    Dd {
        hi: 0.927_295_218_001_612_2,
        lo: 4.539_755_490_592_337_4e-17,
    },
    Dd {
        hi: 0.851_966_327_173_272_1,
        lo: -2.831_157_406_069_101e-17,
    },
    Dd {
        hi: std::f64::consts::FRAC_PI_4,
        lo: 3.061_616_997_868_383e-17,
    },
];

/// Bits of 2/π after the binary point kept for the reduction of huge angles.
const TWO_OVER_PI_BITS: u64 = 1280;

/// `⌊2¹²⁸⁰·2/π⌋`, most significant word first.
const TWO_OVER_PI_WORDS: [u64; 20] = [
    0xa2f9836e4e441529,
    0xfc2757d1f534ddc0,
    0xdb6295993c439041,
    0xfe5163abdebbc561,
    0xb7246e3a424dd2e0,
    0x06492eea09d1921c,
    0xfe1deb1cb129a73e,
    0xe88235f52ebb4484,
    0xe99c7026b45f7e41,
    0x3991d639835339f4,
    0x9c845f8bbdf9283b,
    0x1ff897ffde05980f,
    0xef2f118b5a0a6d1f,
    0x6d367ecf27cb09b7,
    0x4f463f669e5fea2d,
    0x7527bac7ebe5f17b,
    0x3d0739f78a5292ea,
    0x6bfb5fb11f8d5d08,
    0x56033046fc7b6bab,
    0xf0cfbc209af4361d,
];

static TWO_OVER_PI: LazyLock<BigUint> = LazyLock::new(|| {
    let bytes: Vec<u8> = TWO_OVER_PI_WORDS
        .iter()
        .flat_map(|w| w.to_be_bytes())
        .collect();
    BigUint::from_bytes_be(&bytes)
});

/// `2⁻²⁷`: below it, `sin` and `cos` are within an ulp of `x` and 1.
const TINY: f64 = 7.450_580_596_923_828e-9;

/// Number of Horner steps of the sine/cosine polynomials (degrees 19 and 18).
const SIN_COS_TERMS: usize = 9;

/// Enclosed constants of the sine/cosine polynomials.
struct SinCosTable {
    /// `1/((2n)(2n+1))`, `n = 1..=9`.
    sin: [Interval; SIN_COS_TERMS],
    /// `1/((2n−1)(2n))`, `n = 1..=9`.
    cos: [Interval; SIN_COS_TERMS],
    /// `1/20!` and `1/21!`.
    inv_fact20: Interval,
    inv_fact21: Interval,
}

static SIN_COS_TABLE: LazyLock<SinCosTable> = LazyLock::new(|| {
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

/// `1/(2k+1)`, `k = 1..=7`, enclosed.
static ATAN_TABLE: LazyLock<[Interval; 7]> =
    LazyLock::new(|| std::array::from_fn(|k| Interval::ONE / Interval::point((2 * k + 3) as f64)));

/// `[−r, r]` (`r ≥ 0`).
fn sym(r: f64) -> Interval {
    Interval::new(-r, r).unwrap_or(Interval::ENTIRE)
}

/// Cody–Waite: π/2 = P1 + P2 + P3 with P1, P2 of 33 significant bits (so `k·P1` and `k·P2`
/// are exact for `|k| < 2²⁰`) and P3 enclosed from its exact decimal expansion.
const P1: f64 = 1.570_796_326_734_125_6;
const P2: f64 = 6.077_100_506_303_966e-11;

/// P3 = 2.02226624879595073239968462009475771647620240390820…e-21, bracketed.
fn p3() -> Interval {
    Interval::new(2.022_266_248_795_950_3e-21, 2.022_266_248_795_951e-21)
        .unwrap_or(Interval::ENTIRE)
}

/// An enclosure of `x − k·π/2` for every `x` of the interval, for an integer `|k| < 2²⁰`.
fn reduce_cody_waite(x: Interval, k: f64) -> Interval {
    let kk = Interval::point(k);
    x - kk * Interval::point(P1) - kk * Interval::point(P2) - kk * p3()
}

/// An enclosure of `s/2^f` for an integer `s`.
fn ratio_enclosure(s: &BigInt, f: u64) -> Interval {
    let mag = s.magnitude();
    let bits = mag.bits();
    if bits == 0 {
        return Interval::ZERO;
    }
    let shift = bits.saturating_sub(53);
    let top = mag >> shift;
    let top = top.iter_u64_digits().next().unwrap_or(0);
    let exact = mag.trailing_zeros().unwrap_or(0) >= shift;
    // |s|/2^f ∈ [top, top + 1]·2^e2 (exactly top·2^e2 when nothing was shifted out).
    let e2 = shift as i64 - f as i64;
    let out = if (-1022..=900).contains(&e2) {
        let p = f64::from_bits(((e2 + 1023) as u64) << 52);
        let lo = top as f64 * p;
        let hi = if exact { lo } else { (top + 1) as f64 * p };
        Interval::new(lo, hi).unwrap_or(Interval::ENTIRE)
    } else if e2 < -1022 {
        // |s|/2^f < 2⁵³·2^e2 < 2⁻⁹⁶⁹: below the smallest normal double.
        Interval::new(0.0, f64::MIN_POSITIVE).unwrap_or(Interval::ENTIRE)
    } else {
        Interval::new(0.0, f64::INFINITY).unwrap_or(Interval::ENTIRE)
    };
    if s.sign() == num_bigint::Sign::Minus {
        -out
    } else {
        out
    }
}

/// Payne–Hanek: `(k mod 8, r)` with `r ⊇ {x − k·π/2}` for an integer `k` nearest to
/// `x/(π/2)` (up to the enclosure), for any finite double `x`.
///
/// With `x = m·2^e` and `C = ⌊2^P·2/π⌋`, `x·2/π ∈ [m·C, m·C + m)·2^(e−P)` exactly; its
/// fraction, with `F = P − e ≥ 309` bits, is known to within `m·2^−F < 2^(53−309)`.
fn reduce_payne_hanek(x: f64) -> (u8, Interval) {
    let (m, e) = super::decompose(x.abs());
    let f = (TWO_OVER_PI_BITS as i64 - i64::from(e)) as u64;
    let n = BigUint::from(m) * &*TWO_OVER_PI;
    let int_part = &n >> f;
    let k_floor = (int_part.iter_u64_digits().next().unwrap_or(0) & 7) as u8;
    let frac = BigInt::from(n - (int_part << f));
    let half = BigInt::from(1u8) << (f - 1);
    // The fraction of x·2/π lies in [lo, lo + m]/2^F, shifted into [−½, ½) by k = nearest.
    let (k, lo) = if frac >= half {
        ((k_floor + 1) & 7, frac - (BigInt::from(1u8) << f))
    } else {
        (k_floor, frac)
    };
    let hi = &lo + BigInt::from(m);
    let phi = ratio_enclosure(&lo, f).hull(ratio_enclosure(&hi, f));
    let r = phi * FRAC_PI_2.enclosure();
    if x < 0.0 {
        ((8 - k) & 7, -r)
    } else {
        (k, r)
    }
}

/// `(k mod 8, r)` with `r ⊇ {x − k·π/2}`, `|r| ≤ π/4` up to rounding, for a finite double.
fn reduce_point(x: f64) -> (u8, Interval) {
    if x.abs() <= 1e5 {
        let k = (x / std::f64::consts::FRAC_PI_2).round();
        (
            (k as i64).rem_euclid(8) as u8,
            reduce_cody_waite(Interval::point(x), k),
        )
    } else {
        reduce_payne_hanek(x)
    }
}

/// Enclosures of `(sin r, cos r)` over an interval `r` with `|r| ≤ 0.8`: Taylor polynomials
/// of degree 19/18 evaluated by Horner in interval arithmetic, plus Lagrange remainders
/// `|r|²¹/21!` and `r²⁰/20!` (below 5e-21). `(UNIT, UNIT)` for larger `|r|`.
///
/// For `|r| ≤ 2⁻²⁷` the remainders lie below one ulp: `sin` between each end and its
/// neighbouring double towards zero (`|sin r − r| ≤ |r|³/6 < ulp(r)`, `sin r` between `r` and
/// 0), `cos r ∈ [1 − r²/2, 1] ⊆ [1⁻, 1]`: tight also for tiny and subnormal arguments.
fn sin_cos_reduced(r: Interval) -> (Interval, Interval) {
    if !(r.mag() <= 0.8) {
        return (Interval::UNIT, Interval::UNIT);
    }
    if r.mag() <= TINY {
        let (a, b) = (r.inf(), r.sup());
        let lo = if a > 0.0 { a.next_down() } else { a };
        let hi = if b < 0.0 { b.next_up() } else { b };
        let c = if r.mag() == 0.0 {
            1.0
        } else {
            1f64.next_down()
        };
        return (
            Interval::new(lo, hi).unwrap_or(Interval::UNIT),
            Interval::new(c, 1.0).unwrap_or(Interval::UNIT),
        );
    }
    let tab = &*SIN_COS_TABLE;
    let r2 = r.sqr();
    // Horner: sin r = r(1 − r²/(2·3)(1 − r²/(4·5)(1 − …))), cos r = 1 − r²/(1·2)(1 − …),
    // with the enclosed reciprocals of the table.
    // The last step is kept apart: sin r = r + r·(s − 1), cos r = 1 + (c − 1), so that the
    // small corrections are rounded at their own scale and the sum is rounded once.
    let mut s = Interval::ONE;
    let mut c = Interval::ONE;
    for n in (1..SIN_COS_TERMS).rev() {
        s = Interval::ONE - r2 * s * tab.sin[n];
        c = Interval::ONE - r2 * c * tab.cos[n];
    }
    let s_minus_1 = -(r2 * s * tab.sin[0]);
    let c_minus_1 = -(r2 * c * tab.cos[0]);
    let m2 = Interval::point(r.mag()).sqr();
    let m4 = m2.sqr();
    let m20 = m4.sqr().sqr() * m4;
    let rem_c = (m20 * tab.inv_fact20).sup();
    let rem_s = (m20 * Interval::point(r.mag()) * tab.inv_fact21).sup();
    (
        r + (r * s_minus_1 + sym(rem_s)),
        Interval::ONE + (c_minus_1 + sym(rem_c)),
    )
}

/// `(sin x, cos x)` from `(sin r, cos r)` for `x = r + k·π/2`.
fn rotate(k: u8, (s, c): (Interval, Interval)) -> (Interval, Interval) {
    match k & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

impl Interval {
    /// Enclosures of `(sin x, cos x)` over the interval, any width and any argument. Fast for
    /// narrow arguments (width ≤ 1e-6, `|x| ≤ 1e5`: one Cody–Waite reduction by the multiple
    /// `k` of π/2 nearest the midpoint, then the Taylor polynomials on the reduced interval);
    /// otherwise as [`Interval::sin`] and [`Interval::cos`].
    pub fn sin_cos(self) -> (Interval, Interval) {
        if self.is_empty() || !(self.wid() <= 1e-6) || !(self.mag() <= 1e5) {
            return self.sin_cos_wide();
        }
        let k = (self.mid() / std::f64::consts::FRAC_PI_2).round();
        let r = reduce_cody_waite(self, k);
        if !(r.mag() <= 0.8) {
            return self.sin_cos_wide();
        }
        let (sn, cs) = rotate((k as i64).rem_euclid(4) as u8, sin_cos_reduced(r));
        (sn.intersect(Interval::UNIT), cs.intersect(Interval::UNIT))
    }

    /// An enclosure of `{sin x : x in the interval}` (empty for the empty set, `[−1, 1]` for
    /// unbounded intervals). About 0.1 µs for `|x| ≤ 1e5`, a few µs beyond.
    pub fn sin(self) -> Interval {
        self.sin_cos_wide().0
    }

    /// An enclosure of `{cos x : x in the interval}` (as [`Interval::sin`]).
    pub fn cos(self) -> Interval {
        self.sin_cos_wide().1
    }

    /// Enclosures of the ranges of `sin` and `cos`: values at both ends, hulled with `±1` at
    /// each critical point `j·π/2` the interval may contain.
    fn sin_cos_wide(self) -> (Interval, Interval) {
        if self.is_empty() {
            return (Interval::EMPTY, Interval::EMPTY);
        }
        // `wid` is rounded up: below 6.25 < 2π the interval misses some critical point.
        if !self.is_bounded_nonempty() || !(self.wid() <= 6.25) {
            return (Interval::UNIT, Interval::UNIT);
        }
        let (a, b) = (self.inf(), self.sup());
        let (ka, ra) = reduce_point(a);
        let (kb, rb) = if a == b { (ka, ra) } else { reduce_point(b) };
        // The critical-point logic below needs |r| < π/2 (always so: |r| ≤ π/4 + rounding).
        if !(ra.mag() <= 0.8 && rb.mag() <= 0.8) {
            return (Interval::UNIT, Interval::UNIT);
        }
        let (sa, ca) = rotate(ka, sin_cos_reduced(ra));
        let (sb, cb) = rotate(kb, sin_cos_reduced(rb));
        let (mut s, mut c) = (sa.hull(sb), ca.hull(cb));
        // kb − ka ≤ 5 for width < 2π, so its value mod 8 is the value itself; anything else
        // (inconsistent reductions) claims nothing.
        let d = kb.wrapping_sub(ka) & 7;
        if d > 5 {
            return (Interval::UNIT, Interval::UNIT);
        }
        // j·π/2 ≥ a for j ≥ ka + 1 (|ra| < π/2), and for j = ka iff ra ≤ 0; j·π/2 ≤ b for
        // j ≤ kb − 1, and for j = kb iff rb ≥ 0. Uncertain signs include the point.
        let first = if ra.inf() <= 0.0 { 0 } else { 1 };
        let last = i32::from(d) - if rb.sup() >= 0.0 { 0 } else { 1 };
        for t in first..=last {
            match (i32::from(ka) + t).rem_euclid(4) {
                0 => c = c.hull(Interval::ONE),
                1 => s = s.hull(Interval::ONE),
                2 => c = c.hull(-Interval::ONE),
                _ => s = s.hull(-Interval::ONE),
            }
        }
        (s.intersect(Interval::UNIT), c.intersect(Interval::UNIT))
    }

    /// An enclosure of `{atan x : x in the interval}` (values in `[−π/2, π/2]`; the limits
    /// `±π/2` for unbounded ends).
    pub fn atan(self) -> Interval {
        if self.is_empty() {
            return Interval::EMPTY;
        }
        let (a, b) = (self.inf(), self.sup());
        let half_pi = FRAC_PI_2.enclosure();
        let lo = if a.is_finite() {
            atan_point(a).inf()
        } else {
            -half_pi.sup()
        };
        let hi = if b.is_finite() {
            atan_point(b).sup()
        } else {
            half_pi.sup()
        };
        Interval::new(lo, hi).unwrap_or(Interval::ENTIRE)
    }

    /// An enclosure of `{asin x : x in the interval ∩ [−1, 1]}` (empty if that is empty).
    pub fn asin(self) -> Interval {
        let x = self.intersect(Interval::UNIT);
        if x.is_empty() {
            return Interval::EMPTY;
        }
        let lo = asin_point(x.inf()).inf();
        let hi = asin_point(x.sup()).sup();
        Interval::new(lo, hi).unwrap_or(Interval::ENTIRE)
    }

    /// An enclosure of `{atan2(y, x)}` for `y` in `self`, `x` in the argument and
    /// `(x, y) ≠ (0, 0)`: the angle of the point `(x, y)` in `(−π, π]` (`π` on the negative
    /// x-axis). Boxes that reach across the negative x-axis from below, or contain the
    /// origin with `x < 0` and `y < 0` parts, give the hull `[−π, π]`. Empty for the box
    /// `{(0, 0)}` and for empty operands.
    pub fn atan2(self, x: Interval) -> Interval {
        let y = self;
        if y.is_empty() || x.is_empty() {
            return Interval::EMPTY;
        }
        let (xl, xu, yl, yu) = (x.inf(), x.sup(), y.inf(), y.sup());
        let half_pi = FRAC_PI_2.enclosure();
        let pi = PI.enclosure();
        let between = |lo: Interval, hi: Interval| {
            Interval::new(lo.inf(), hi.sup()).unwrap_or(Interval::ENTIRE)
        };
        if xl > 0.0 {
            // Right half-plane: atan2 = atan(y/x), continuous and y/x ranges over y/x.
            (y / x).atan()
        } else if yl > 0.0 {
            // Upper half-plane: π/2 − atan(x/y).
            half_pi - (x / y).atan()
        } else if yu < 0.0 {
            // Lower half-plane: −π/2 − atan(x/y).
            -half_pi - (x / y).atan()
        } else if xu < 0.0 {
            // Left half-plane, touching or crossing the negative x-axis.
            if yl < 0.0 {
                between(-pi, pi)
            } else {
                // y ≥ 0: π + atan(y/x) with y/x ≤ 0.
                pi + (y / x).atan()
            }
        } else {
            // The box contains the origin.
            if xl == 0.0 && xu == 0.0 && yl == 0.0 && yu == 0.0 {
                return Interval::EMPTY;
            }
            let zero = Interval::ZERO;
            if xl >= 0.0 {
                let lo = if yl < 0.0 { -half_pi } else { zero };
                let hi = if yu > 0.0 { half_pi } else { zero };
                between(lo, hi)
            } else if yl >= 0.0 {
                let lo = if xu > 0.0 {
                    zero
                } else if yu > 0.0 {
                    half_pi
                } else {
                    pi
                };
                between(lo, pi)
            } else {
                between(-pi, pi)
            }
        }
    }
}

/// `atan t` for `|t| ≤ 0.1`: `t − t³/3 + … − t¹⁵/15 ± m¹⁷/17` (`m = max |t|`; the series
/// alternates with decreasing terms for `|t| ≤ 1`, so its remainder is below the first
/// omitted term).
fn atan_series(t: Interval) -> Interval {
    let tab = &*ATAN_TABLE;
    let t2 = t.sqr();
    let mut p = tab[6];
    for k in (0..6).rev() {
        p = tab[k] - t2 * p;
    }
    let m = Interval::point(t.mag());
    let m16 = m.sqr().sqr().sqr().sqr();
    let rem = (m16 * m / Interval::point(17.0)).sup();
    t - t * t2 * p + sym(rem)
}

/// An enclosure of `atan v` over an interval `v ⊆ [0, ∞]` that is narrow enough for one
/// table point (`None` otherwise): `atan(i/8) + atan t` or, above 1, `π/2 − atan(i/8) −
/// atan t` for `1/v`, with `t = (w − c)/(1 + w·c)`, `c = i/8` nearest to `w`.
fn atan_nonneg_narrow(v: Interval) -> Option<Interval> {
    let (w, table, sign) = if v.sup() <= 1.0 {
        (v, &ATAN_EIGHTHS, Interval::ONE)
    } else if v.inf() >= 1.0 {
        (Interval::ONE / v, &ACOT_EIGHTHS, -Interval::ONE)
    } else {
        return None;
    };
    if !(w.inf() >= 0.0) || !w.is_bounded_nonempty() {
        return None;
    }
    // Below 0.09 no table point (t = w): with c = 1/8 the sum would cancel.
    let i = if w.mid() < 0.09 {
        0
    } else {
        (w.mid() * 8.0).round().clamp(1.0, 8.0) as usize
    };
    let t = if i == 0 {
        w
    } else {
        let c = Interval::point(i as f64 / 8.0);
        (w - c) / (Interval::ONE + w * c)
    };
    if !(t.mag() <= 0.1) {
        return None;
    }
    let s = sign * atan_series(t);
    Some(if table[i].hi == 0.0 {
        s
    } else {
        table[i].plus(s)
    })
}

/// An enclosure of `atan x` for a finite double. For `|x| ≤ 2⁻²⁷`, `x − x³/3 ≤ atan x ≤ x`
/// (`x > 0`) and `x³/3` is below the gap to the next double towards zero.
fn atan_point(x: f64) -> Interval {
    if x.abs() <= TINY {
        let (lo, hi) = if x > 0.0 {
            (x.next_down(), x)
        } else if x < 0.0 {
            (x, x.next_up())
        } else {
            (0.0, 0.0)
        };
        return Interval::new(lo, hi).unwrap_or(Interval::ENTIRE);
    }
    let half_pi = FRAC_PI_2.enclosure();
    let r = atan_nonneg_narrow(Interval::point(x.abs()))
        .unwrap_or(Interval::new(0.0, half_pi.sup()).unwrap_or(Interval::ENTIRE));
    if x < 0.0 {
        -r
    } else {
        r
    }
}

/// An enclosure of `atan v` for `v ⊆ [0, ∞)` of any width (ends separately when too wide).
fn atan_nonneg(v: Interval) -> Interval {
    atan_nonneg_narrow(v).unwrap_or_else(|| {
        let hi = if v.sup().is_finite() {
            atan_point(v.sup()).sup()
        } else {
            FRAC_PI_2.enclosure().sup()
        };
        Interval::new(atan_point(v.inf()).inf(), hi).unwrap_or(Interval::ENTIRE)
    })
}

/// An enclosure of `asin x` for a double `|x| ≤ 1`. For `|x| ≤ 2⁻²⁷`,
/// `x ≤ asin x ≤ x + x³/5` (`x > 0`) and `x³/5` is below the gap to the next double.
fn asin_point(x: f64) -> Interval {
    if x.abs() <= TINY {
        let (lo, hi) = if x > 0.0 {
            (x, x.next_up())
        } else if x < 0.0 {
            (x.next_down(), x)
        } else {
            (0.0, 0.0)
        };
        return Interval::new(lo, hi).unwrap_or(Interval::ENTIRE);
    }
    let a = Interval::point(x.abs());
    let one = Interval::ONE;
    let r = if x.abs() <= 0.75 {
        // (1 − a is exact above ½.)
        atan_nonneg(a / ((one - a) * (one + a)).sqrt())
    } else {
        // asin a = π/2 − 2·asin(√((1−a)/2)) = π/2 − 2·atan(√((1−a)/(1+a))); 1 − a is exact.
        let w = ((one - a) / (one + a)).sqrt();
        FRAC_PI_2.plus(-(Interval::point(2.0) * atan_nonneg(w)))
    };
    if x < 0.0 {
        -r
    } else {
        r
    }
}

#[cfg(test)]
mod tests {
    //! Against astro-float references at 320 bits (correctly rounded `sin`, `cos`, `atan`,
    //! `asin`, `sqrt`, `π`): containment of the exact value at points, interval ends and
    //! interior points; widths within a few ulps of the optimal enclosure for points.

    use super::*;
    use astro_float::{BigFloat, Consts, RoundingMode};

    const PREC: usize = 320;
    /// Width claims for points, in ulps of the value (the optimum is 1; 0 for exact values).
    const SIN_COS_ULPS: f64 = 8.0;
    const SIN_COS_HUGE_ULPS: f64 = 12.0;
    const ATAN_ULPS: f64 = 4.0;
    const ASIN_ULPS: f64 = 8.0;
    const ATAN2_ULPS: f64 = 5.0;
    const RM: RoundingMode = RoundingMode::ToEven;

    /// High-precision reference values.
    struct Ref {
        cc: Consts,
    }

    impl Ref {
        fn new() -> Ref {
            Ref {
                cc: Consts::new().expect("astro-float constants"),
            }
        }
        fn big(x: f64) -> BigFloat {
            BigFloat::from_f64(x, PREC)
        }
        fn pi(&mut self) -> BigFloat {
            self.cc.pi(PREC, RM)
        }
        fn sin(&mut self, x: f64) -> BigFloat {
            // Huge arguments need the working precision above their exponent.
            let p = PREC + x.abs().log2().max(0.0) as usize;
            Self::big(x).sin(p, RM, &mut self.cc)
        }
        fn cos(&mut self, x: f64) -> BigFloat {
            let p = PREC + x.abs().log2().max(0.0) as usize;
            Self::big(x).cos(p, RM, &mut self.cc)
        }
        fn atan(&mut self, x: f64) -> BigFloat {
            Self::big(x).atan(PREC, RM, &mut self.cc)
        }
        fn asin(&mut self, x: f64) -> BigFloat {
            Self::big(x).asin(PREC, RM, &mut self.cc)
        }
        /// atan2 from the quadrant formulas at high precision.
        fn atan2(&mut self, y: f64, x: f64) -> BigFloat {
            let half_pi = self.pi().div(&Self::big(2.0), PREC, RM);
            if x == 0.0 {
                assert!(y != 0.0);
                return if y > 0.0 { half_pi } else { half_pi.neg() };
            }
            let a = Self::big(y)
                .div(&Self::big(x), PREC, RM)
                .atan(PREC, RM, &mut self.cc);
            if x > 0.0 {
                a
            } else if y >= 0.0 {
                a.add(&self.pi(), PREC, RM)
            } else {
                a.sub(&self.pi(), PREC, RM)
            }
        }
    }

    fn ge(a: &BigFloat, b: &BigFloat) -> bool {
        a.cmp(b).is_some_and(|c| c >= 0)
    }

    fn contains(iv: Interval, v: &BigFloat) -> bool {
        !iv.is_empty() && ge(v, &Ref::big(iv.inf())) && ge(&Ref::big(iv.sup()), v)
    }

    /// Width of an enclosure in ulps of its end nearest zero (where it contains a value
    /// `v`, that is at most the ulp of `v`): 0 for a point, 1 for two neighbouring doubles.
    fn ulps(iv: Interval) -> f64 {
        let m = iv.mig();
        iv.wid() / (m.next_up() - m)
    }

    /// Pseudo-random numbers (a fixed LCG: reproducible).
    struct Lcg(u64);
    impl Lcg {
        fn unit(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
        /// ±10^[lo, hi), log-uniform.
        fn magnitude(&mut self, lo: f64, hi: f64) -> f64 {
            let m = 10f64.powf(lo + (hi - lo) * self.unit());
            if self.unit() < 0.5 {
                -m
            } else {
                m
            }
        }
    }

    #[test]
    fn constants_enclose_their_exact_values() {
        let mut r = Ref::new();
        let pi = r.pi();
        let half_pi = pi.div(&Ref::big(2.0), PREC, RM);
        assert!(contains(PI.enclosure(), &pi));
        assert!(contains(FRAC_PI_2.enclosure(), &half_pi));
        // The residuals are the nearest doubles: the enclosures are a few ulps of the
        // residual wide, far below an ulp of the constant.
        assert!(PI.enclosure().wid() <= 2.0 * std::f64::consts::PI * f64::EPSILON);
        for i in 0..=8 {
            let c = i as f64 / 8.0;
            let a = r.atan(c);
            assert!(contains(ATAN_EIGHTHS[i].enclosure(), &a), "atan({i}/8)");
            let b = half_pi.sub(&a, PREC, RM);
            assert!(contains(ACOT_EIGHTHS[i].enclosure(), &b), "acot({i}/8)");
            assert!(ACOT_EIGHTHS[i].small().wid() < 1e-31, "{i}");
        }
        // Cody–Waite: π/2 − P1 − P2 lies in the bracket of P3.
        let p3_exact = half_pi
            .sub(&Ref::big(P1), PREC, RM)
            .sub(&Ref::big(P2), PREC, RM);
        assert!(contains(p3(), &p3_exact));
        // 2/π: C ≤ 2¹²⁸⁰·2/π < C + 1, at 1600 bits.
        let p = 1600;
        let mut cc = Consts::new().unwrap();
        let two_over_pi = BigFloat::from_f64(2.0, p).div(&cc.pi(p, RM), p, RM);
        let scaled = two_over_pi.mul(
            &BigFloat::from_f64(2.0, p).powi(TWO_OVER_PI_BITS as usize, p, RM),
            p,
            RM,
        );
        let c = BigFloat::parse(
            &TWO_OVER_PI.to_string(),
            astro_float::Radix::Dec,
            p,
            RM,
            &mut cc,
        );
        let frac = scaled.sub(&c, p, RM);
        assert!(ge(&frac, &BigFloat::from_f64(1e-6, p)), "C too large");
        assert!(ge(&BigFloat::from_f64(1.0 - 1e-6, p), &frac), "C too small");
    }

    /// Arguments for the point tests of sine and cosine: a grid, the doubles nearest
    /// multiples of π/2 and their neighbours, tiny and huge magnitudes, and random ones.
    fn trig_points() -> Vec<f64> {
        let hp = std::f64::consts::FRAC_PI_2;
        let mut xs = vec![
            0.0,
            5e-324,
            1e-300,
            1e-200,
            1e-20,
            1e-8,
            0.785,
            std::f64::consts::FRAC_PI_4,
            1e5,
            1e5f64.next_up(),
            1e5f64.next_down(),
            123456.789,
            1e15,
            1e16,
            1e22,
            1e100,
            1e300,
            f64::MAX,
            // The double closest to a multiple of π/2 below 2¹⁰²⁴ (Muller's worst case).
            6381956970095103.0 * 2f64.powi(797),
            2f64.powi(1023),
            9007199254740991.0,
        ];
        for k in (-200i32..=200).chain([1000, 4321, 12345, 63661, 63662, 1 << 20, 1 << 30]) {
            let x = f64::from(k) * hp;
            xs.extend([x, x.next_up(), x.next_down()]);
        }
        let mut x = -12.0;
        while x < 12.0 {
            xs.push(x);
            x += 0.0137;
        }
        let mut rng = Lcg(0x2545_f491_4f6c_dd1d);
        for _ in 0..1500 {
            xs.push(rng.magnitude(-20.0, 7.0));
        }
        for _ in 0..150 {
            xs.push(rng.magnitude(5.0, 308.0));
        }
        let neg: Vec<f64> = xs.iter().map(|x| -x).collect();
        xs.extend(neg);
        xs
    }

    /// Points: the exact values are enclosed, within 8 ulps (the optimum is 1, or 0 where the
    /// value is a double); the fast narrow-argument path agrees.
    #[test]
    fn sin_cos_at_points_enclose_the_exact_values_tightly() {
        let mut r = Ref::new();
        let mut worst = 0.0f64;
        for x in trig_points() {
            let iv = Interval::point(x);
            let (es, ec) = (r.sin(x), r.cos(x));
            for (name, s, c) in [
                ("sin/cos", iv.sin(), iv.cos()),
                ("sin_cos", iv.sin_cos().0, iv.sin_cos().1),
            ] {
                assert!(contains(s, &es), "{name} sin {x:e}: {s} misses {es:?}");
                assert!(contains(c, &ec), "{name} cos {x:e}: {c} misses {ec:?}");
                let bound = if x.abs() <= 1e5 {
                    SIN_COS_ULPS
                } else {
                    SIN_COS_HUGE_ULPS
                };
                worst = worst.max(ulps(s)).max(ulps(c));
                assert!(ulps(s) <= bound, "{name} sin {x:e}: {s} ({} ulps)", ulps(s));
                assert!(ulps(c) <= bound, "{name} cos {x:e}: {c} ({} ulps)", ulps(c));
            }
        }
        assert!(worst >= 1.0, "the widths are measured: {worst}");
        assert!(Interval::EMPTY.sin().is_empty() && Interval::EMPTY.cos().is_empty());
    }

    /// Intervals: the exact values at both ends and at interior points are enclosed; where
    /// a critical point `j·π/2` lies inside (with a margin), the enclosure reaches `±1`; and
    /// the enclosure exceeds the exact range (the hull of the end values and of `±1` at the
    /// critical points inside) by at most 8 ulps on each side.
    #[test]
    fn sin_cos_of_intervals_enclose_the_range_tightly() {
        let mut r = Ref::new();
        let hp = std::f64::consts::FRAC_PI_2;
        let mut rng = Lcg(0x9e37_79b9_7f4a_7c15);
        let mut cases: Vec<(f64, f64)> = vec![
            (-0.1, 0.1),
            (1.0, 2.0),
            (1.5, 1.6),
            (0.0, 7.0),
            (-7.0, 0.0),
            (3.0, 3.3),
            (-1e-300, 1e-300),
            (hp, hp),
            (hp.next_down(), hp.next_up()),
            (1e15, 1e15 + 0.5),
            (1e15, 1e15 + 4.0),
        ];
        for _ in 0..1500 {
            let c = rng.magnitude(-3.0, 6.0);
            let w = 10f64.powf(-12.0 + 12.85 * rng.unit());
            cases.push((c, c + w));
        }
        for _ in 0..100 {
            let c = rng.magnitude(6.0, 17.0);
            cases.push((c, c + 10f64.powf(-1.0 + 1.8 * rng.unit())));
        }
        let big = Ref::big;
        let one = big(1.0);
        let minus_one = big(-1.0);
        let slack = |x: f64| 8.0 * (x.abs().next_up() - x.abs()).max(1e-300);
        for (a, b) in cases {
            let iv = Interval::new(a, b).unwrap();
            let (s, c) = iv.sin_cos();
            let (s2, c2) = (iv.sin(), iv.cos());
            let mut pts = vec![a, b];
            for _ in 0..5 {
                pts.push(a + (b - a) * rng.unit());
            }
            for &x in &pts {
                let x = x.clamp(a, b);
                let (es, ec) = (r.sin(x), r.cos(x));
                for (name, ss, cc) in [("sin_cos", s, c), ("sin/cos", s2, c2)] {
                    assert!(
                        contains(ss, &es),
                        "{name} sin [{a:e}, {b:e}] at {x:e}: {ss}"
                    );
                    assert!(
                        contains(cc, &ec),
                        "{name} cos [{a:e}, {b:e}] at {x:e}: {cc}"
                    );
                }
            }
            // The exact range: end values, and ±1 at critical points inside.
            let (sa, sb, ca, cb) = (r.sin(a), r.sin(b), r.cos(a), r.cos(b));
            let maxb = |u: &BigFloat, v: &BigFloat| if ge(u, v) { u.clone() } else { v.clone() };
            let minb = |u: &BigFloat, v: &BigFloat| if ge(u, v) { v.clone() } else { u.clone() };
            let (mut s_lo, mut s_hi) = (minb(&sa, &sb), maxb(&sa, &sb));
            let (mut c_lo, mut c_hi) = (minb(&ca, &cb), maxb(&ca, &cb));
            // Critical points at a margin of 1e-9 relative: unambiguous in f64.
            let margin = 1e-9 * a.abs().max(1.0);
            let (j0, j1) = (((a + margin) / hp).ceil(), ((b - margin) / hp).floor());
            let mut j = j0;
            while j <= j1 && b - a < 20.0 {
                match (j as i64).rem_euclid(4) {
                    0 => c_hi = one.clone(),
                    1 => s_hi = one.clone(),
                    2 => c_lo = minus_one.clone(),
                    _ => s_lo = minus_one.clone(),
                }
                j += 1.0;
            }
            if j0 <= j1 {
                // (Where the interval holds a critical point, its value is reached exactly.)
                let hits_s = (j0 as i64..=j1 as i64).any(|j| j.rem_euclid(2) == 1);
                assert!(
                    !hits_s || s.sup() == 1.0 || s.inf() == -1.0,
                    "[{a}, {b}]: {s}"
                );
            }
            // No critical point near an end: the range is known, so check the tightness.
            let near = |x: f64| ((x / hp).round() * hp - x).abs() < 2.0 * margin;
            if near(a) || near(b) || b - a > 6.0 || a.abs() > 1e5 {
                continue;
            }
            // The narrow fast path evaluates the polynomials over the reduced interval: it may
            // exceed the range by about r²·(b − a) ≤ b − a more.
            for (name, ss, cc, extra) in [("sin_cos", s, c, b - a), ("sin/cos", s2, c2, 0.0)] {
                let lo_ok =
                    |iv: Interval, lo: &BigFloat| ge(&big(iv.inf() + slack(iv.inf()) + extra), lo);
                let hi_ok =
                    |iv: Interval, hi: &BigFloat| ge(hi, &big(iv.sup() - slack(iv.sup()) - extra));
                assert!(
                    lo_ok(ss, &s_lo) && hi_ok(ss, &s_hi),
                    "{name} sin [{a:e}, {b:e}]: {ss}"
                );
                assert!(
                    lo_ok(cc, &c_lo) && hi_ok(cc, &c_hi),
                    "{name} cos [{a:e}, {b:e}]: {cc}"
                );
            }
        }
        // Width 2π or more, and unbounded intervals: [−1, 1].
        for (a, b) in [(0.0, 6.3), (-1e300, 1e300)] {
            let iv = Interval::new(a, b).unwrap();
            assert_eq!((iv.sin().inf(), iv.sin().sup()), (-1.0, 1.0));
            assert_eq!((iv.cos().inf(), iv.cos().sup()), (-1.0, 1.0));
        }
        assert_eq!(Interval::ENTIRE.sin().inf(), -1.0);
    }

    /// Points for the inverse functions: a grid, the table points ±1/16 (the reduction's
    /// boundaries), tiny and huge magnitudes, random ones.
    fn inverse_points() -> Vec<f64> {
        let mut xs = vec![
            0.0,
            5e-324,
            1e-300,
            1e-20,
            1e-8,
            0.5,
            1.0,
            2.0,
            1e8,
            1e20,
            1e300,
            f64::MAX,
        ];
        for i in 0..=8 {
            let c = i as f64 / 8.0;
            for x in [c, c + 1.0 / 16.0, c - 1.0 / 16.0] {
                xs.extend([x, x.next_up(), x.next_down(), 1.0 / x]);
            }
        }
        let mut x = 0.0;
        while x < 20.0 {
            xs.push(x);
            x += 0.0173;
        }
        let mut rng = Lcg(0xd1b5_4a32_d192_ed03);
        for _ in 0..1500 {
            xs.push(rng.magnitude(-20.0, 20.0).abs());
        }
        xs.retain(|x| x.is_finite() && *x >= 0.0);
        let neg: Vec<f64> = xs.iter().map(|x| -x).collect();
        xs.extend(neg);
        xs
    }

    #[test]
    fn atan_encloses_the_exact_values_tightly() {
        let mut r = Ref::new();
        let mut worst = (0.0, 0.0);
        for x in inverse_points() {
            let a = Interval::point(x).atan();
            let e = r.atan(x);
            assert!(contains(a, &e), "atan {x:e}: {a} misses {e:?}");
            if ulps(a) > worst.0 {
                worst = (ulps(a), x);
            }
        }
        assert!(worst.0 <= ATAN_ULPS, "atan {:e}: {} ulps", worst.1, worst.0);
        // Intervals: ends and interior points; unbounded ends give ±π/2.
        let mut rng = Lcg(7);
        for _ in 0..500 {
            let a = rng.magnitude(-6.0, 6.0);
            let b = a + rng.unit() * a.abs() * 3.0;
            let iv = Interval::new(a, b).unwrap().atan();
            for x in [a, b, a + (b - a) * rng.unit()] {
                assert!(contains(iv, &r.atan(x)), "atan [{a}, {b}] at {x}: {iv}");
            }
            assert!(
                iv.wid() <= (b.atan() - a.atan()) + 2e-15,
                "[{a}, {b}]: {iv}"
            );
        }
        let half_pi = r.pi().div(&Ref::big(2.0), PREC, RM);
        let e = Interval::ENTIRE.atan();
        assert!(contains(e, &half_pi) && contains(e, &half_pi.neg()) && e.wid() < 3.15);
        assert!(Interval::EMPTY.atan().is_empty());
    }

    #[test]
    fn asin_encloses_the_exact_values_tightly_up_to_one() {
        let mut r = Ref::new();
        let mut xs: Vec<f64> = inverse_points()
            .into_iter()
            .filter(|x| x.abs() <= 1.0)
            .collect();
        for x in [1.0f64, 0.5, 0.999_999, 1e-3] {
            xs.extend([x.next_down(), -x.next_down(), x.next_up().min(1.0)]);
        }
        let mut d = 1.0f64;
        for _ in 0..60 {
            d *= 0.5;
            xs.extend([1.0 - d, d - 1.0]);
        }
        let mut worst = (0.0, 0.0);
        for x in xs {
            let a = Interval::point(x).asin();
            let e = r.asin(x);
            assert!(contains(a, &e), "asin {x:e}: {a} misses {e:?}");
            if ulps(a) > worst.0 {
                worst = (ulps(a), x);
            }
        }
        assert!(worst.0 <= ASIN_ULPS, "asin {:e}: {} ulps", worst.1, worst.0);
        let half_pi = r.pi().div(&Ref::big(2.0), PREC, RM);
        // The domain is clipped to [−1, 1].
        let a = Interval::new(0.5, 2.0).unwrap().asin();
        assert!(
            contains(a, &half_pi)
                && contains(a, &r.asin(0.5))
                && a.sup() < std::f64::consts::FRAC_PI_2 + 1e-15
        );
        assert!(Interval::new(1.5, 2.0).unwrap().asin().is_empty());
        let w = Interval::new(-1.0, 1.0).unwrap().asin();
        assert!(
            contains(w, &half_pi)
                && contains(w, &half_pi.neg())
                && w.wid() < std::f64::consts::PI + 1e-15
        );
    }

    #[test]
    fn atan2_on_axes_quadrants_and_across_the_cut() {
        let mut r = Ref::new();
        // Points: the axes, all quadrants, random directions and magnitudes.
        let mut pts: Vec<(f64, f64)> = vec![
            (0.0, 1.0),
            (1.0, 0.0),
            (0.0, -1.0),
            (-1.0, 0.0),
            (1.0, 1.0),
            (1.0, -1.0),
            (-1.0, 1.0),
            (-1.0, -1.0),
            (1e-300, -1.0),
            (-1e-300, -1.0),
            (1e300, 1e-300),
            (3.0, -4.0),
        ];
        let mut rng = Lcg(11);
        for _ in 0..2000 {
            pts.push((rng.magnitude(-8.0, 8.0), rng.magnitude(-8.0, 8.0)));
        }
        let mut worst = (0.0, 0.0, 0.0);
        for &(y, x) in &pts {
            let a = Interval::point(y).atan2(Interval::point(x));
            let e = r.atan2(y, x);
            assert!(contains(a, &e), "atan2({y:e}, {x:e}): {a} misses {e:?}");
            if ulps(a) > worst.0 {
                worst = (ulps(a), y, x);
            }
        }
        assert!(worst.0 <= ATAN2_ULPS, "atan2 {worst:?}");
        // (−1, 0) is on the negative x-axis: π, not −π.
        let pi = Interval::ZERO.atan2(Interval::point(-1.0));
        assert!(contains(pi, &r.pi()) && pi.inf() > 3.0);
        // Boxes: every corner and interior point is enclosed.
        let boxes = [
            ((-1.0, 1.0), (1.0, 2.0)),   // straddles the positive x-axis
            ((1.0, 2.0), (-1.0, 1.0)),   // straddles the positive y-axis
            ((-2.0, -1.0), (-1.0, 1.0)), // straddles the negative y-axis
            ((-1.0, 1.0), (-2.0, -1.0)), // across the cut: the hull [−π, π]
            ((0.0, 1.0), (-2.0, -1.0)),  // touches the cut from above
            ((-1.0, 0.0), (-2.0, -1.0)), // touches the cut from below
            ((-1.0, 1.0), (-1.0, 1.0)),  // contains the origin
            ((0.0, 1.0), (0.0, 1.0)),    // corner at the origin
            ((0.5, 0.6), (0.1, 0.2)),
            ((-0.6, -0.5), (-0.2, -0.1)),
        ];
        for ((yl, yu), (xl, xu)) in boxes {
            let a = Interval::new(yl, yu)
                .unwrap()
                .atan2(Interval::new(xl, xu).unwrap());
            for _ in 0..50 {
                let y = yl + (yu - yl) * rng.unit();
                let x = xl + (xu - xl) * rng.unit();
                for (y, x) in [(y, x), (yl, xl), (yl, xu), (yu, xl), (yu, xu)] {
                    if x == 0.0 && y == 0.0 {
                        continue;
                    }
                    let e = r.atan2(y, x);
                    assert!(
                        contains(a, &e),
                        "box y[{yl}, {yu}] x[{xl}, {xu}] at ({x}, {y}): {a}"
                    );
                }
            }
        }
        // Tight where the box is away from the axes.
        let a = Interval::new(0.5, 0.6)
            .unwrap()
            .atan2(Interval::new(0.1, 0.2).unwrap());
        assert!(
            a.wid() <= (0.6f64.atan2(0.1) - 0.5f64.atan2(0.2)) + 1e-15,
            "{a}"
        );
        assert!(Interval::ZERO.atan2(Interval::ZERO).is_empty());
        assert!(Interval::EMPTY.atan2(Interval::ONE).is_empty());
    }
}
