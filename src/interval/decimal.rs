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
