//! Property tests of the portable kernel (`kernel.rs`).
//!
//! Where inari builds (x86-64 with AVX and FMA, AArch64), every operation of both variants of
//! the kernel (FMA residuals and Dekker's product) is compared with inari's correctly rounded
//! result on random operands from a fixed seed, with the hard cases drawn often: signed
//! zeros, subnormals, `±MIN_POSITIVE`, `±denorm_min`, `±MAX`, `3.563e307`, magnitudes whose
//! products and quotients fall near `2⁻⁹⁶⁹`, infinities, empty and unbounded operands and
//! small integers (exact results). The kernel's interval must contain inari's and be at most
//! one ulp wider at each bound; with FMA it must equal it (every error term is exact there),
//! and without FMA too wherever Dekker's product is exact. In every build (also baseline
//! x86-64, without inari) the Dekker variant is checked against the FMA variant, whose
//! `f64::mul_add` is then the correctly rounded software `fma`.
//!
//! `cargo test --lib kernel_tests -- --ignored` runs the long version (millions of operands).

use super::kernel::{add_up, div_up, mul_up, sqrt_up, Kv};

type Fma = Kv<true>;
type Dek = Kv<false>;

/// A 64-bit LCG (Knuth's MMIX constants), output mixed; fixed seeds.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let x = self.0;
        (x ^ (x >> 29)).wrapping_mul(0xbf58476d1ce4e5b9) ^ (x >> 32)
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    /// A double, drawn from the hard cases half of the time.
    fn value(&mut self) -> f64 {
        const SPECIAL: [f64; 16] = [
            0.0,
            -0.0,
            f64::MIN_POSITIVE,
            5e-324,
            f64::MAX,
            3.563e307,
            1.0,
            2.0,
            3.0,
            0.5,
            0.1,
            10.0,
            f64::INFINITY,
            1.0000000000000002,
            0.9999999999999999,
            f64::from_bits((1 << 52) - 1), // largest subnormal
        ];
        let sign = if self.next() & 1 == 0 { 1.0 } else { -1.0 };
        match self.below(10) {
            0 | 1 => sign * SPECIAL[self.below(16) as usize],
            // Small integers and halves: exact sums, products, quotients.
            2 => sign * (self.below(64) as f64) * if self.next() & 1 == 0 { 1.0 } else { 0.5 },
            // Uniform in [−10, 10].
            3 | 4 => sign * (self.next() >> 11) as f64 / (1u64 << 53) as f64 * 10.0,
            // Any finite bit pattern.
            5 => {
                let x = f64::from_bits(self.next());
                if x.is_finite() {
                    x
                } else {
                    sign
                }
            }
            // Magnitudes around 2^±485 and 2^-969…2^-1074: products and quotients near the
            // tiny thresholds, subnormal results.
            6 => {
                let e = 1023 - 540 + self.below(120);
                sign * f64::from_bits((e << 52) | (self.next() >> 12))
            }
            7 => {
                let e = 1023 + 420 + self.below(120);
                sign * f64::from_bits((e << 52) | (self.next() >> 12))
            }
            8 => {
                let e = self.below(60); // subnormal (0) and the lowest binades
                sign * f64::from_bits((e << 52) | (self.next() >> 12))
            }
            // Around the overflow threshold.
            _ => {
                let e = 2046 - self.below(4);
                sign * f64::from_bits((e << 52) | (self.next() >> 12))
            }
        }
    }
    /// Interval bounds `(lo, hi)`; `None` for the empty set.
    fn bounds(&mut self) -> Option<(f64, f64)> {
        match self.below(40) {
            0 => None,
            1 => Some((f64::NEG_INFINITY, f64::INFINITY)),
            2 => Some((0.0, 0.0)),
            _ => {
                let x = self.value();
                // Often a point or a narrow interval (the certificates' case).
                let y = match self.below(4) {
                    0 => x,
                    1 => x.next_up(),
                    _ => self.value(),
                };
                let (mut lo, mut hi) = if x <= y { (x, y) } else { (y, x) };
                if lo == f64::INFINITY {
                    lo = f64::MAX;
                }
                if hi == f64::NEG_INFINITY {
                    hi = f64::MIN;
                }
                if self.below(8) == 0 {
                    lo = f64::NEG_INFINITY;
                }
                if self.below(8) == 0 {
                    hi = f64::INFINITY;
                }
                Some((lo, hi))
            }
        }
    }
}

fn kv<const F: bool>(b: Option<(f64, f64)>) -> Kv<F> {
    b.and_then(|(lo, hi)| Kv::with_bounds(lo, hi))
        .unwrap_or(Kv::EMPTY)
}

/// `(inf, sup)` of an interval (`(+∞, −∞)` for the empty set), zero signs normalised.
type Bounds = (f64, f64);

fn kb<const F: bool>(x: Kv<F>) -> Bounds {
    (x.inf(), x.sup())
}

/// The operands of a failed check, formatted only then.
struct Args(Option<(f64, f64)>, Option<(f64, f64)>, bool);

impl std::fmt::Display for Args {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:?}, {:?} (fma {})", self.0, self.1, self.2)
    }
}

/// `got` encloses `want` and is at most one ulp wider at each bound; equal if `exact`.
fn check(op: &str, args: &Args, got: Bounds, want: Bounds, exact: bool) {
    let empty = |b: Bounds| b.0 == f64::INFINITY && b.1 == f64::NEG_INFINITY;
    if empty(want) || empty(got) {
        assert!(
            empty(want) && empty(got),
            "{op}({args}): got {got:?}, want {want:?}"
        );
        return;
    }
    let encloses = got.0 <= want.0 && want.1 <= got.1;
    let tight = want.0.next_down() <= got.0 && got.1 <= want.1.next_up();
    assert!(
        encloses && tight,
        "{op}({args}): got {got:?}, want {want:?} (encloses {encloses}, within an ulp {tight})"
    );
    if exact {
        assert!(
            got == want,
            "{op}({args}): got {got:?}, want {want:?} exactly"
        );
    }
}

/// Whether every finite nonzero bound lies where Dekker's product is exact for the
/// operations (magnitudes `2⁻⁴⁵⁰…2⁴⁵⁰`): there the Dekker variant must equal the reference.
fn moderate(bs: &[Option<(f64, f64)>]) -> bool {
    bs.iter().all(|b| match b {
        None => true,
        Some((lo, hi)) => [*lo, *hi].iter().all(|x| {
            *x == 0.0
                || x.is_infinite()
                || (x.abs() >= 2f64.powi(-450) && x.abs() <= 2f64.powi(450))
        }),
    })
}

/// Every operation of the Dekker variant against the FMA variant (in every build).
fn dekker_vs_fma(n: usize, seed: u64) {
    let mut rng = Lcg(seed);
    for _ in 0..n {
        let (bx, by) = (rng.bounds(), rng.bounds());
        let (fx, fy): (Fma, Fma) = (kv(bx), kv(by));
        let (dx, dy): (Dek, Dek) = (kv(bx), kv(by));
        let args = &Args(bx, by, false);
        let ex = moderate(&[bx, by]);
        check("add", args, kb(dx + dy), kb(fx + fy), true);
        check("sub", args, kb(dx - dy), kb(fx - fy), true);
        check("mul", args, kb(dx * dy), kb(fx * fy), ex);
        check("div", args, kb(dx / dy), kb(fx / fy), ex);
        check("sqr", args, kb(dx.sqr()), kb(fx.sqr()), ex);
        check("sqrt", args, kb(dx.sqrt()), kb(fx.sqrt()), ex);
        check("recip", args, kb(dx.recip()), kb(fx.recip()), ex);
    }
}

#[test]
fn dekker_variant_encloses_the_fma_variant() {
    dekker_vs_fma(100_000, 7);
}

#[test]
#[ignore = "long: millions of operands"]
fn dekker_variant_encloses_the_fma_variant_long() {
    dekker_vs_fma(5_000_000, 8);
}

/// The hard cases of kv's `test-nohwround.cc` and of the module doc, exactly.
#[test]
fn rounding_helpers_hard_cases() {
    let max = f64::MAX;
    let tiny = 5e-324;
    // Fast2Sum without intermediate overflow (TwoSum overflows inside here).
    let s = add_up(3.563e307, -max);
    assert!(
        s >= 3.563e307 - max && s <= (3.563e307 - max).next_up(),
        "{s:e}"
    );
    assert_eq!(add_up(max, max), f64::INFINITY);
    assert_eq!(add_up(-max, -max), -max);
    assert_eq!(add_up(1.0, 2f64.powi(-60)), 1.0f64.next_up());
    assert_eq!(add_up(1.0, -(2f64.powi(-60))), 1.0);
    assert_eq!(add_up(0.0, -0.0), 0.0);
    assert_eq!(add_up(-tiny, tiny), 0.0);
    for f in [mul_up::<true>, mul_up::<false>] {
        assert_eq!(f(0.0, 5.0), 0.0);
        assert_eq!(f(3.0, 7.0), 21.0);
        assert_eq!(f(max, 2.0), f64::INFINITY);
        assert_eq!(f(max, -2.0), -max);
        assert_eq!(f(f64::INFINITY, 2.0), f64::INFINITY);
        // 0.1·3 > RN(0.1·3)? RN(0.1)·3 = 0.30000000000000004 (rounded up already).
        assert!(f(0.1, 3.0) >= 0.1 * 3.0);
        // Products underflowing: 2^-540 · 2^-540 = 2^-1080 rounds to 0, is > 0.
        assert_eq!(f(2f64.powi(-540), 2f64.powi(-540)), tiny);
    }
    // Below 2^-966 Dekker's variant widens by one ulp; the FMA variant is exact.
    assert_eq!(mul_up::<true>(-(2f64.powi(-540)), 2f64.powi(-540)), -0.0);
    assert_eq!(mul_up::<false>(-(2f64.powi(-540)), 2f64.powi(-540)), tiny);
    // The FMA variant is exact below 2^-969 too.
    assert_eq!(
        mul_up::<true>(2f64.powi(-500), 2f64.powi(-500)),
        2f64.powi(-1000)
    );
    assert_eq!(
        mul_up::<true>(3.0 * 2f64.powi(-540), 2f64.powi(-500)),
        3.0 * 2f64.powi(-1040)
    );
    assert_eq!(mul_up::<true>(tiny, 0.5), tiny);
    assert_eq!(mul_up::<true>(tiny, -0.5), -0.0);
    for f in [div_up::<true>, div_up::<false>] {
        assert_eq!(f(1.0, 4.0), 0.25);
        assert_eq!(f(1.0, 3.0), (1.0f64 / 3.0).next_up());
        assert_eq!(f(-1.0, 3.0), -1.0 / 3.0);
        assert_eq!(f(max, 0.5), f64::INFINITY);
        assert_eq!(f(max, -0.5), -max);
        assert_eq!(f(1.0, f64::INFINITY), 0.0);
        assert_eq!(f(tiny, 4.0), tiny);
        // A quotient that underflows to zero (exact sign: the residual is the dividend).
        assert_eq!(f(-tiny, 4.0), -0.0);
    }
    // Below 2^-966 Dekker's variant widens by one ulp.
    assert_eq!(div_up::<true>(-5.0 * tiny, 4.0), -tiny);
    assert_eq!(div_up::<false>(-5.0 * tiny, 4.0), -0.0);
    assert_eq!(div_up::<true>(2f64.powi(-1000), 2.0), 2f64.powi(-1001));
    assert_eq!(
        div_up::<true>(2f64.powi(-1000), 3.0),
        (2f64.powi(-1000) / 3.0).next_up()
    );
    for f in [sqrt_up::<true>, sqrt_up::<false>] {
        assert_eq!(f(4.0), 2.0);
        assert_eq!(f(0.0), 0.0);
        assert_eq!(f(f64::INFINITY), f64::INFINITY);
        // RN(√2) lies above √2: it is also the upward rounding.
        assert_eq!(f(2.0), std::f64::consts::SQRT_2);
        assert_eq!(f(3.0), 3f64.sqrt().next_up());
    }
    assert_eq!(sqrt_up::<true>(2f64.powi(-1070)), 2f64.powi(-535));
}

#[cfg(any(
    target_arch = "aarch64",
    all(target_arch = "x86_64", target_feature = "avx", target_feature = "fma")
))]
mod against_inari {
    use super::*;
    use inari::Interval as Ia;

    /// The same for a double result (`mid`, `mag`, …): equal, or both NaN.
    fn check_f(op: &str, args: &Args, got: f64, want: f64) {
        assert!(
            got == want || (got.is_nan() && want.is_nan()),
            "{op}({args}): got {got:e}, want {want:e}"
        );
    }

    fn ia(b: Option<(f64, f64)>) -> Ia {
        b.and_then(|(lo, hi)| Ia::try_from((lo, hi)).ok())
            .unwrap_or(Ia::EMPTY)
    }

    fn ib(x: Ia) -> Bounds {
        (x.inf(), x.sup())
    }

    /// One operand triple: every operation of both kernel variants against inari.
    fn one<const F: bool>(bx: Option<(f64, f64)>, by: Option<(f64, f64)>, t: f64) {
        let (x, y): (Kv<F>, Kv<F>) = (kv(bx), kv(by));
        let (ix, iy) = (ia(bx), ia(by));
        let args = &Args(bx, by, F);
        // With FMA every error term is exact: equal to inari. Without, where Dekker's is.
        let ex = F || moderate(&[bx, by]);
        assert_eq!(x.is_empty(), ix.is_empty(), "{args}");
        assert_eq!(kb(x), ib(ix), "{args}");
        check("neg", args, kb(-x), ib(-ix), true);
        check("add", args, kb(x + y), ib(ix + iy), true);
        check("sub", args, kb(x - y), ib(ix - iy), true);
        check("mul", args, kb(x * y), ib(ix * iy), ex);
        check("div", args, kb(x / y), ib(ix / iy), ex);
        check("sqr", args, kb(x.sqr()), ib(ix.sqr()), ex);
        check("sqrt", args, kb(x.sqrt()), ib(ix.sqrt()), ex);
        check("recip", args, kb(x.recip()), ib(ix.recip()), ex);
        check("abs", args, kb(x.abs()), ib(ix.abs()), true);
        check("max", args, kb(x.max(y)), ib(ix.max(iy)), true);
        check("min", args, kb(x.min(y)), ib(ix.min(iy)), true);
        check(
            "hull",
            args,
            kb(x.convex_hull(y)),
            ib(ix.convex_hull(iy)),
            true,
        );
        check(
            "intersection",
            args,
            kb(x.intersection(y)),
            ib(ix.intersection(iy)),
            true,
        );
        check_f("mid", args, x.mid(), ix.mid());
        check_f("wid", args, x.wid(), ix.wid());
        check_f("rad", args, x.rad(), ix.rad());
        check_f("mag", args, x.mag(), ix.mag());
        check_f("mig", args, x.mig(), ix.mig());
        assert_eq!(x.subset(y), ix.subset(iy), "subset({args})");
        assert_eq!(x.interior(y), ix.interior(iy), "interior({args})");
        assert_eq!(x == y, ix == iy, "eq({args})");
        assert_eq!(x.contains(t), ix.contains(t), "contains({args}, {t:e})");
        // A chain as the models use it: (x·y + x)/y − √|x|.
        let k = (x * y + x) / y - x.abs().sqrt();
        let i = (ix * iy + ix) / iy - ix.abs().sqrt();
        if F {
            check("chain", args, kb(k), ib(i), true);
        } else if !ib(i).0.is_nan() {
            // Containment only: one-ulp differences compound through a chain.
            let (g, w) = (kb(k), ib(i));
            assert!(
                (g.0 <= w.0 && w.1 <= g.1) || (g.0 == f64::INFINITY && w.0 == f64::INFINITY),
                "chain({args}): {g:?} ⊉ {w:?}"
            );
        }
    }

    fn run(n: usize, seed: u64) {
        let mut rng = Lcg(seed);
        for _ in 0..n {
            let (bx, by, t) = (rng.bounds(), rng.bounds(), rng.value());
            one::<true>(bx, by, t);
            one::<false>(bx, by, t);
        }
    }

    #[test]
    fn kernel_equals_inari_on_random_operands() {
        run(200_000, 1);
    }

    #[test]
    #[ignore = "long: millions of operands"]
    fn kernel_equals_inari_on_random_operands_long() {
        run(10_000_000, 2);
    }

    /// Every pair of a list of hard bounds, both kernel variants.
    #[test]
    fn kernel_equals_inari_on_hard_cases() {
        let mut v: Vec<f64> = vec![
            0.0,
            5e-324,
            1e-323,
            f64::MIN_POSITIVE,
            f64::MIN_POSITIVE.next_down(),
            2f64.powi(-969),
            2f64.powi(-969).next_up(),
            2f64.powi(-968),
            2f64.powi(-485),
            2f64.powi(-484),
            3.0 * 2f64.powi(-500),
            2f64.powi(-537),
            1.0 / 3.0,
            0.1,
            1.0,
            3.0,
            2f64.powi(486),
            2f64.powi(487),
            2f64.powi(995),
            2f64.powi(1020),
            3.563e307,
            f64::MAX / 2.0,
            f64::MAX,
            f64::INFINITY,
        ];
        let neg: Vec<f64> = v.iter().map(|x| -x).collect();
        v.extend(neg);
        v.push(-0.0);
        let mut bounds: Vec<Option<(f64, f64)>> = vec![None];
        for &a in &v {
            for &b in &v {
                if a <= b && a != f64::INFINITY && b != f64::NEG_INFINITY {
                    bounds.push(Some((a, b)));
                }
            }
        }
        // Every bound pair as the first operand, a third of them as the second (test time).
        for (i, &bx) in bounds.iter().enumerate() {
            for (j, &by) in bounds.iter().enumerate() {
                if (i + j) % 3 == 0 {
                    one::<true>(bx, by, 0.5);
                    one::<false>(bx, by, 0.5);
                }
            }
        }
    }

    /// The point operations on all hard operands, against inari's point intervals.
    #[test]
    fn point_operations_equal_inari() {
        let mut rng = Lcg(3);
        for _ in 0..200_000 {
            let (a, b) = (rng.value(), rng.value());
            if !a.is_finite() || !b.is_finite() {
                continue;
            }
            let (pa, pb) = (Ia::try_from((a, a)).unwrap(), Ia::try_from((b, b)).unwrap());
            let s = format!("{a:e}, {b:e}");
            assert_eq!(add_up(a, b), (pa + pb).sup(), "add {s}");
            assert_eq!(mul_up::<true>(a, b), (pa * pb).sup(), "mul {s}");
            if b != 0.0 {
                assert_eq!(div_up::<true>(a, b), (pa / pb).sup(), "div {s}");
            }
            if a >= 0.0 {
                assert_eq!(sqrt_up::<true>(a), pa.sqrt().sup(), "sqrt {s}");
            }
        }
    }
}
