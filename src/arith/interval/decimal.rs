//! Decimal text to the tightest interval enclosing its exact value.
//!
//! The nearest double comes from Rust's correctly rounded `str::parse::<f64>`; an exact
//! big-integer comparison of the decimal `d·10^e` with that double `m·2^q` then says whether
//! the decimal is that double (a point interval) or lies above or below it (the interval to
//! the neighbouring double, `next_up` / `next_down`).

use std::cmp::Ordering;

use num_bigint::BigUint;

use super::Interval;

/// A parsed decimal `±digits·10^exp` (digits without leading or trailing zeros; empty for
/// zero).
struct Decimal<'a> {
    negative: bool,
    digits: Vec<&'a [u8]>,
    exp: i64,
}

/// Largest exponent magnitude kept: anything beyond is zero or infinity for doubles, and
/// the exact comparison is only made for values within the double range.
const EXP_CLAMP: i64 = 1_000_000_000_000;

impl<'a> Decimal<'a> {
    /// `[+-]? (digits [. digits?] | . digits) ([eE] [+-]? digits)?`, ASCII only.
    fn parse(t: &'a str) -> Option<Decimal<'a>> {
        let b = t.as_bytes();
        let (negative, b) = match b.first() {
            Some(b'-') => (true, &b[1..]),
            Some(b'+') => (false, &b[1..]),
            _ => (false, b),
        };
        let (mant, exp) = match b.iter().position(|&c| c == b'e' || c == b'E') {
            Some(i) => (&b[..i], Some(&b[i + 1..])),
            None => (b, None),
        };
        let (int, frac) = match mant.iter().position(|&c| c == b'.') {
            Some(i) => (&mant[..i], &mant[i + 1..]),
            None => (mant, &mant[mant.len()..]),
        };
        let all_digits = |s: &[u8]| s.iter().all(u8::is_ascii_digit);
        if int.is_empty() && frac.is_empty() || !all_digits(int) || !all_digits(frac) {
            return None;
        }
        let mut e10: i64 = 0;
        if let Some(exp) = exp {
            let (neg, ds) = match exp.first() {
                Some(b'-') => (true, &exp[1..]),
                Some(b'+') => (false, &exp[1..]),
                _ => (false, exp),
            };
            if ds.is_empty() || !all_digits(ds) {
                return None;
            }
            for &c in ds {
                e10 = (e10 * 10 + i64::from(c - b'0')).min(EXP_CLAMP);
            }
            if neg {
                e10 = -e10;
            }
        }
        // value = (int ‖ frac)·10^(e10 − len(frac)); strip leading and trailing zeros.
        let mut e10 = e10 - frac.len() as i64;
        let mut parts: Vec<&[u8]> = vec![int, frac];
        // Leading zeros.
        for p in parts.iter_mut() {
            let z = p.iter().take_while(|&&c| c == b'0').count();
            *p = &p[z..];
            if !p.is_empty() {
                break;
            }
        }
        // Trailing zeros (each one removed raises the exponent).
        for p in parts.iter_mut().rev() {
            let z = p.iter().rev().take_while(|&&c| c == b'0').count();
            *p = &p[..p.len() - z];
            e10 += z as i64;
            if !p.is_empty() {
                break;
            }
        }
        parts.retain(|p| !p.is_empty());
        Some(Decimal {
            negative,
            digits: parts,
            exp: e10,
        })
    }

    /// The significand as an integer.
    fn significand(&self) -> BigUint {
        let s: Vec<u8> = self.digits.iter().flat_map(|p| p.iter().copied()).collect();
        BigUint::parse_bytes(&s, 10).unwrap_or_default()
    }

    /// Exact comparison of `|self|` with the finite double `a > 0`.
    fn cmp_abs(&self, a: f64) -> Ordering {
        let (m, q) = super::decompose(a);
        let mut lhs = self.significand();
        let mut rhs = BigUint::from(m);
        // The caller guarantees |self| is within the double range, so |exp| ≤ ~1100 + digits.
        let ten = BigUint::from(10u8);
        if self.exp >= 0 {
            lhs *= ten.pow(self.exp as u32);
        } else {
            rhs *= ten.pow((-self.exp) as u32);
        }
        if q >= 0 {
            rhs <<= q as u64;
        } else {
            lhs <<= (-q) as u64;
        }
        lhs.cmp(&rhs)
    }
}

/// See [`Interval::from_decimal`].
pub(super) fn enclose(text: &str) -> Option<Interval> {
    let t = text.trim();
    let dec = Decimal::parse(t)?;
    let nearest: f64 = t.parse().ok()?;
    if !nearest.is_finite() {
        return None;
    }
    if dec.digits.is_empty() {
        return Some(Interval::ZERO);
    }
    let a = nearest.abs();
    let (lo, hi) = if a == 0.0 {
        // Underflow: 0 < |decimal| < 2⁻¹⁰⁷⁵.
        (0.0, a.next_up())
    } else {
        // |decimal| lies within a rounding of a ∈ [2⁻¹⁰⁷⁴, 2¹⁰²⁴): its exponent is bounded.
        match dec.cmp_abs(a) {
            Ordering::Equal => (a, a),
            Ordering::Greater => (a, a.next_up()),
            Ordering::Less => (a.next_down(), a),
        }
    };
    if !hi.is_finite() {
        return None;
    }
    if dec.negative {
        Interval::new(-hi, -lo)
    } else {
        Interval::new(lo, hi)
    }
}

#[cfg(test)]
mod tests {
    //! Checked with exact rationals (num-rational): the enclosure contains the exact decimal,
    //! its ends are doubles with nothing between them (width 0 or one ulp), and it is a
    //! point exactly when the decimal is a double.

    use super::*;
    use num_bigint::{BigInt, BigUint};
    use num_rational::BigRational;
    use proptest::prelude::*;

    /// The exact value of a decimal `±digits·10^exp` (digits as text).
    fn exact(negative: bool, digits: &str, exp: i32) -> BigRational {
        let m = BigInt::parse_bytes(digits.as_bytes(), 10).unwrap();
        let m = if negative { -m } else { m };
        let ten = BigInt::from(10);
        if exp >= 0 {
            BigRational::from_integer(m * ten.pow(exp as u32))
        } else {
            BigRational::new(m, ten.pow((-exp) as u32))
        }
    }

    fn rat(x: f64) -> BigRational {
        BigRational::from_float(x).unwrap()
    }

    /// The exact decimal expansion of a double (every double is a finite decimal).
    fn expansion(x: f64) -> String {
        let r = rat(x.abs());
        // x = n/2^k = n·5^k/10^k.
        let k = r.denom().bits() - 1;
        let n = r.numer() * BigInt::from(5).pow(k as u32);
        format!("{}{}e-{k}", if x < 0.0 { "-" } else { "" }, n)
    }

    /// The claims for one decimal: contains it, tightest, point iff exact.
    fn check(text: &str, value: &BigRational) {
        let iv = Interval::from_decimal(text).unwrap_or_else(|| panic!("{text} rejected"));
        let (lo, hi) = (iv.inf(), iv.sup());
        assert!(
            rat(lo) <= *value && *value <= rat(hi),
            "{text}: {iv} misses it"
        );
        if rat(lo) == *value {
            assert_eq!(lo, hi, "{text} is a double: a point");
        } else {
            assert!(rat(lo) < *value && *value < rat(hi), "{text}: {iv}");
            assert_eq!(lo.next_up(), hi, "{text}: {iv} is not one ulp");
        }
    }

    #[test]
    fn exact_doubles_are_points_and_others_one_ulp() {
        for (text, neg, digits, exp) in [
            ("0.25", false, "25", -2),
            ("-2", true, "2", 0),
            ("0.1", false, "1", -1),
            ("1e-300", false, "1", -300),
            ("9007199254740992", false, "9007199254740992", 0),
            ("9007199254740993", false, "9007199254740993", 0),
            ("1.7976931348623157e308", false, "17976931348623157", 292),
            ("2.2250738585072014e-308", false, "22250738585072014", -324),
            ("4.9406564584124654e-324", false, "49406564584124654", -340),
            ("+.5E1", false, "5", 0),
            ("5.", false, "5", 0),
            ("1e+5", false, "1", 5),
            ("0003.1400e-0002", false, "314", -4),
            ("-0.000000000000000000000000000001234", true, "1234", -33),
        ] {
            check(text, &exact(neg, digits, exp));
        }
        let x = Interval::from_decimal("0.1").unwrap();
        assert!(x.inf() == 0.1 || x.sup() == 0.1);
        // Below half the smallest subnormal: [0, 5e-324]; zero in any form is a point.
        let t = Interval::from_decimal("1e-99999999999999999999").unwrap();
        assert_eq!((t.inf(), t.sup()), (0.0, 5e-324));
        let t = Interval::from_decimal("-3e-330").unwrap();
        assert_eq!((t.inf(), t.sup()), (-5e-324, 0.0));
        for z in ["0", "-0", "0.000", "0e999999999999999999999", ".0e-5"] {
            let t = Interval::from_decimal(z).unwrap();
            assert!(t.inf() == 0.0 && t.sup() == 0.0, "{z}");
        }
    }

    #[test]
    fn exact_expansions_halfway_cases_and_long_digit_strings() {
        let mut seed = 0x0123_4567_89ab_cdefu64;
        let mut xs = vec![
            0.1,
            1.0 / 3.0,
            5e-324,
            f64::MIN_POSITIVE,
            f64::MAX,
            1e22,
            1e23,
        ];
        for _ in 0..300 {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let x = f64::from_bits(seed >> 1);
            if x.is_finite() && x != 0.0 {
                xs.push(x);
            }
        }
        for x in xs {
            // The exact expansion (up to ~770 digits) is the double itself.
            let e = expansion(x);
            let t = Interval::from_decimal(&e).unwrap();
            assert!(t.inf() == x && t.sup() == x, "{e}: {t}");
            check(&e, &rat(x));
            // Halfway to the next double: strictly between, so the ulp around it.
            let up = x.abs().next_up();
            if up.is_finite() {
                let mid = (rat(x.abs()) + rat(up)) / BigRational::from_integer(BigInt::from(2));
                let k = mid.denom().bits() - 1;
                let n = mid.numer() * BigInt::from(5).pow(k as u32);
                let text = format!("{n}e-{k}");
                check(&text, &mid);
                let t = Interval::from_decimal(&text).unwrap();
                assert!(t.inf() == x.abs() && t.sup() == up, "{text}: {t}");
                // A digit appended just above / the expansion with its last digit lowered.
                check(
                    &format!("{n}1e-{}", k + 1),
                    &exact(false, &format!("{n}1"), -(k as i32) - 1),
                );
            }
        }
        // 800 digits.
        let long = "31415926535897932384".repeat(40);
        check(&format!("0.{long}"), &exact(false, &long, -800));
        check(&format!("{long}e-790"), &exact(false, &long, -790));
    }

    #[test]
    fn rejects_what_is_not_a_finite_decimal() {
        for t in [
            "",
            " ",
            "abc",
            "nan",
            "NaN",
            "inf",
            "-inf",
            "infinity",
            "1e",
            "e5",
            ".",
            "+",
            "-",
            "1.2.3",
            "0x10",
            "1e5.5",
            "--1",
            "1_0",
            "1,5",
            "1e400",
            "-1e400",
            "1 2",
            "1.7976931348623159e308",
            "[1]",
            "1/2",
        ] {
            assert!(Interval::from_decimal(t).is_none(), "{t:?} accepted");
        }
        // Just above the largest double, yet rounding to it: the upper end would be ∞.
        assert!(Interval::from_decimal("1.7976931348623158e308").is_none());
        // Whitespace around is ignored.
        assert!(Interval::from_decimal("  0.5\n").is_some_and(|x| x.inf() == 0.5 && x.sup() == 0.5));
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2000))]
        /// Random significands (1–40 digits, a point anywhere), exponents across the double
        /// range and beyond, both signs, both exponent letters.
        #[test]
        fn decimal_enclosure_is_exact_and_tightest(
            digits in "[0-9]{1,40}",
            point in 0usize..41,
            exp in -360i32..330,
            neg in any::<bool>(),
            upper_e in any::<bool>(),
        ) {
            let point = point.min(digits.len());
            let (int, frac) = digits.split_at(point);
            let text = format!(
                "{}{int}.{frac}{}{exp}",
                if neg { "-" } else { "" },
                if upper_e { "E" } else { "e" },
            );
            let value = exact(neg, &digits, exp - frac.len() as i32);
            let max = rat(f64::MAX);
            let abs = if neg { -value.clone() } else { value.clone() };
            if abs > max {
                prop_assert!(Interval::from_decimal(&text).is_none(), "{}", text);
            } else {
                check(&text, &value);
            }
        }
    }

    #[test]
    fn parse_strips_leading_and_trailing_zeros() {
        let d = Decimal::parse("00012.34000e3").unwrap();
        assert_eq!(d.significand(), BigUint::from(1234u32));
        assert_eq!(d.exp, 1);
    }
}
