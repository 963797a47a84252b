//! Exact dimensionless numbers of design files: a decimal (`"0.5"`, `"-2e-3"`), or an
//! expression of decimals with `+ − * /`, parentheses and `sqrt(…)` (`"-1/sqrt(3)"`,
//! `"sqrt(2/3)"`), enclosed in outward-rounded intervals, for the irrational components of
//! the spherical families' axes.

use crate::arith::scalar::Real;

/// Evaluates a number expression; `None` if it is malformed or not a finite number.
pub(crate) fn eval(text: &str) -> Option<Real> {
    let mut p = P {
        s: text.as_bytes(),
        i: 0,
        depth: 0,
    };
    let r = p.expr()?;
    p.ws();
    (p.i == p.s.len() && r.f.is_finite() && r.iv.is_bounded_nonempty()).then_some(r)
}

struct P<'a> {
    s: &'a [u8],
    i: usize,
    depth: usize,
}

fn op(a: Real, b: Real, k: u8) -> Real {
    match k {
        b'+' => Real {
            iv: a.iv + b.iv,
            f: a.f + b.f,
        },
        b'-' => Real {
            iv: a.iv - b.iv,
            f: a.f - b.f,
        },
        b'*' => Real {
            iv: a.iv * b.iv,
            f: a.f * b.f,
        },
        _ => Real {
            iv: a.iv / b.iv,
            f: a.f / b.f,
        },
    }
}

impl P<'_> {
    fn ws(&mut self) {
        while self.i < self.s.len() && self.s[self.i] == b' ' {
            self.i += 1;
        }
    }
    fn peek(&mut self) -> Option<u8> {
        self.ws();
        self.s.get(self.i).copied()
    }
    fn expr(&mut self) -> Option<Real> {
        self.depth += 1;
        if self.depth > 32 {
            return None;
        }
        let mut a = self.term()?;
        while let Some(k @ (b'+' | b'-')) = self.peek() {
            self.i += 1;
            a = op(a, self.term()?, k);
        }
        self.depth -= 1;
        Some(a)
    }
    fn term(&mut self) -> Option<Real> {
        let mut a = self.unary()?;
        while let Some(k @ (b'*' | b'/')) = self.peek() {
            self.i += 1;
            let b = self.unary()?;
            if k == b'/' && b.iv.contains(0.0) {
                return None;
            }
            a = op(a, b, k);
        }
        Some(a)
    }
    fn unary(&mut self) -> Option<Real> {
        match self.peek()? {
            b'-' => {
                self.i += 1;
                self.depth += 1;
                if self.depth > 32 {
                    return None;
                }
                let r = self.unary()?;
                self.depth -= 1;
                Some(Real { iv: -r.iv, f: -r.f })
            }
            b'+' => {
                self.i += 1;
                self.unary()
            }
            _ => self.primary(),
        }
    }
    fn primary(&mut self) -> Option<Real> {
        match self.peek()? {
            b'(' => {
                self.i += 1;
                let r = self.expr()?;
                (self.peek()? == b')').then(|| self.i += 1)?;
                Some(r)
            }
            b's' => {
                let rest = &self.s[self.i..];
                if !rest.starts_with(b"sqrt") {
                    return None;
                }
                self.i += 4;
                (self.peek()? == b'(').then(|| self.i += 1)?;
                let r = self.expr()?;
                (self.peek()? == b')').then(|| self.i += 1)?;
                if r.iv.inf() < 0.0 {
                    return None;
                }
                Some(Real {
                    iv: r.iv.sqrt(),
                    f: r.f.sqrt(),
                })
            }
            _ => {
                let start = self.i;
                while self.i < self.s.len() {
                    let c = self.s[self.i];
                    let exp_sign = matches!(c, b'+' | b'-')
                        && self.i > start
                        && matches!(self.s[self.i - 1], b'e' | b'E');
                    if c.is_ascii_digit() || matches!(c, b'.' | b'e' | b'E') || exp_sign {
                        self.i += 1;
                    } else {
                        break;
                    }
                }
                let lit = std::str::from_utf8(&self.s[start..self.i]).ok()?;
                if lit.is_empty() {
                    return None;
                }
                Real::decimal(lit)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::eval;

    #[test]
    fn expressions_enclose_their_values() {
        let cases = [
            ("0.5", 0.5),
            ("-1/sqrt(3)", -1.0 / 3f64.sqrt()),
            ("-sqrt(2/3)", -(2.0f64 / 3.0).sqrt()),
            ("1/sqrt(2)", 0.5f64.sqrt()),
            ("2*(1+0.5)", 3.0),
            ("1e-3 - 2", 1e-3 - 2.0),
        ];
        for (s, v) in cases {
            let r = eval(s).unwrap_or_else(|| panic!("{s}"));
            assert!((r.f - v).abs() <= 1e-15, "{s}: {} vs {v}", r.f);
            assert!(
                r.iv.inf() <= v.next_up() && r.iv.sup() >= v.next_down(),
                "{s}"
            );
            assert!(r.iv.wid() < 1e-15, "{s}");
        }
        // 0.1 is enclosed exactly (not rounded): 0.1 lies strictly inside the enclosure's
        // rational span, so the enclosure has two distinct ends.
        let r = eval("0.1").unwrap();
        assert!(r.iv.inf() < r.iv.sup());
        for bad in [
            "", "sqrt(-1)", "1/0", "1/(1-1)", "abc", "1+", "((1)", "1 2", "--",
        ] {
            assert!(eval(bad).is_none(), "{bad}");
        }
        assert!(eval(&"(".repeat(100)).is_none());
        assert!(eval(&"-".repeat(100)).is_none());
    }
}
