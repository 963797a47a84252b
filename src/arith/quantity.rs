//! Parsing of physical quantities written with units (`"10deg"`, `"50mm"`, `"2e-4"`) into
//! exact reals.
//!
//! The numeric part is enclosed exactly as the decimal the user wrote
//! ([`Interval::from_decimal`]: `"0.05"` is not rounded to the nearest double). Units that
//! are powers of ten of the SI unit shift the decimal exponent before enclosing (`50mm` is
//! the decimal `50e-3`, enclosed exactly like `0.05`); degrees and seconds of arc multiply by
//! the enclosure of π/180 or π/648000 ([`Real::scaled`]). Bare numbers are SI (metres or
//! radians). Accepted units:
//!
//! | kind | units | factor to SI |
//! |---|---|---|
//! | length | `m`, `cm`, `mm`, `um` (also `µm`) | 1, 10⁻², 10⁻³, 10⁻⁶ (decimal exponent shift) |
//! | angle | `rad`, `mrad`, `urad` (also `µrad`) | 1, 10⁻³, 10⁻⁶ (decimal exponent shift) |
//! | angle | `deg` (also `°`), `arcmin`, `arcsec` | π/180, π/10800, π/648000 |
//!
//! [`parse_quantity_any`] reads a quantity whose kind is not fixed in advance (a tolerance that
//! applies to length and angle measures alike): the unit decides the kind, a bare number has
//! none.

use std::fmt;

use thiserror::Error;

use crate::arith::interval::Interval;
use crate::arith::scalar::Real;

/// Whether a quantity is a length or an angle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A length; SI unit metre.
    Length,
    /// An angle; SI unit radian.
    Angle,
}

impl Kind {
    /// `Kind::Angle` when `is_angle`, else `Kind::Length`.
    pub fn of(is_angle: bool) -> Kind {
        if is_angle {
            Kind::Angle
        } else {
            Kind::Length
        }
    }

    /// `"a length"` / `"an angle"`.
    pub fn noun(self) -> &'static str {
        match self {
            Kind::Length => "a length",
            Kind::Angle => "an angle",
        }
    }

    /// The unit suffixes of this kind, for messages.
    pub fn units(self) -> &'static str {
        match self {
            Kind::Length => "m, cm, mm, um",
            Kind::Angle => "rad, mrad, urad, deg, arcmin, arcsec",
        }
    }
}

impl fmt::Display for Kind {
    /// `"a length (m, cm, mm, um)"` / `"an angle (rad, mrad, urad, deg, arcmin, arcsec)"`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} ({})", self.noun(), self.units())
    }
}

/// A unit suffix.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unit {
    /// metre
    M,
    /// centimetre
    Cm,
    /// millimetre
    Mm,
    /// micrometre
    Um,
    /// radian
    Rad,
    /// milliradian
    Mrad,
    /// microradian
    Urad,
    /// degree
    Deg,
    /// minute of arc
    Arcmin,
    /// second of arc
    Arcsec,
}

impl Unit {
    /// The unit of a suffix (`"mm"`, `"µm"`, `"°"`, …), or `None`.
    pub fn parse(suffix: &str) -> Option<Unit> {
        Some(match suffix {
            "m" => Unit::M,
            "cm" => Unit::Cm,
            "mm" => Unit::Mm,
            "um" | "µm" | "μm" => Unit::Um,
            "rad" => Unit::Rad,
            "mrad" => Unit::Mrad,
            "urad" | "µrad" | "μrad" => Unit::Urad,
            "deg" | "°" => Unit::Deg,
            "arcmin" => Unit::Arcmin,
            "arcsec" => Unit::Arcsec,
            _ => return None,
        })
    }

    /// Length or angle.
    pub fn kind(self) -> Kind {
        match self {
            Unit::M | Unit::Cm | Unit::Mm | Unit::Um => Kind::Length,
            Unit::Rad | Unit::Mrad | Unit::Urad | Unit::Deg | Unit::Arcmin | Unit::Arcsec => {
                Kind::Angle
            }
        }
    }

    /// For units that are a power of ten of the SI unit, that power (`mm`: −3). Such values
    /// are converted by shifting the decimal exponent of the text, so `50mm` is enclosed
    /// exactly like `0.05` (the tightest enclosure of the same decimal).
    pub(crate) fn decimal_exponent(self) -> Option<i64> {
        match self {
            Unit::M | Unit::Rad => Some(0),
            Unit::Cm => Some(-2),
            Unit::Mm | Unit::Mrad => Some(-3),
            Unit::Um | Unit::Urad => Some(-6),
            Unit::Deg | Unit::Arcmin | Unit::Arcsec => None,
        }
    }

    /// The factor to the SI unit, as an enclosure of its exact value, for the units that are
    /// not a power of ten of it (`deg`: π/180, `arcmin`: π/10800, `arcsec`: π/648000); `None`
    /// for the others
    /// (see `Unit::decimal_exponent`).
    pub fn factor(self) -> Option<Real> {
        match self {
            Unit::M | Unit::Cm | Unit::Rad | Unit::Mm | Unit::Mrad | Unit::Um | Unit::Urad => None,
            Unit::Deg => Some(Real::deg()),
            Unit::Arcmin => Some(Real {
                iv: Interval::PI / Interval::point(10_800.0),
                f: std::f64::consts::PI / 10_800.0,
            }),
            Unit::Arcsec => Some(Real {
                iv: Interval::PI / Interval::point(648_000.0),
                f: std::f64::consts::PI / 648_000.0,
            }),
        }
    }
}

/// Why a quantity could not be parsed.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum QuantityError {
    /// Nothing was written.
    #[error("empty value")]
    Empty,
    /// NaN or an infinity.
    #[error("not a finite number: {0:?}")]
    NotFinite(String),
    /// A decimal too large for a double (`1e999`).
    #[error("number out of range: {0:?}")]
    OutOfRange(String),
    /// Not a number at all.
    #[error("not a number: {0:?}")]
    NotANumber(String),
    /// A number followed by something that is not a unit (of the expected kind, if any).
    #[error("unknown unit {unit:?} in {text:?} (expected {})", expected_text(*.expected))]
    UnknownUnit {
        /// The whole text.
        text: String,
        /// The suffix after the number.
        unit: String,
        /// The expected kind (`None`: either).
        expected: Option<Kind>,
    },
    /// A unit of the other kind (`"10mm"` where an angle is expected).
    #[error("expected {expected}, got {} {text:?}", .found.noun())]
    WrongKind {
        /// The whole text.
        text: String,
        /// The expected kind.
        expected: Kind,
        /// The kind of the unit written.
        found: Kind,
    },
}

fn expected_text(kind: Option<Kind>) -> String {
    match kind {
        Some(k) => k.to_string(),
        None => format!("{} or {}", Kind::Length, Kind::Angle),
    }
}

/// Why a comma-separated list of quantities could not be parsed.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum ListError {
    /// Nothing was written.
    #[error("empty value")]
    Empty,
    /// Not the expected number of values.
    #[error("expected {expected} comma-separated values, got {found}")]
    Count {
        /// Number of values expected.
        expected: usize,
        /// Number of values written.
        found: usize,
    },
    /// One value is invalid.
    #[error("value {position}: {source}")]
    Item {
        /// 1-based position in the list.
        position: usize,
        /// What is wrong with it.
        source: QuantityError,
    },
}

/// Characters that may appear in the numeric part. No unit starts with one of them.
fn is_numeric_char(c: char) -> bool {
    c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '+' | '-')
}

/// `num·10^k` as decimal text, by adding `k` to the exponent of `num` (`None` if `num` has a
/// malformed exponent).
fn shift_exponent(num: &str, k: i64) -> Option<String> {
    if k == 0 {
        return Some(num.to_string());
    }
    match num.find(['e', 'E']) {
        Some(i) => {
            let e: i64 = num[i + 1..].parse().ok()?;
            Some(format!("{}e{}", &num[..i], e.checked_add(k)?))
        }
        None => Some(format!("{num}e{k}")),
    }
}

/// Parses a quantity of the given kind into SI units (metres or radians), exactly.
///
/// The result's `iv` encloses the exact value of the written decimal times the unit's exact
/// factor; its `f` is a nearby double (an estimate).
pub fn parse_quantity(text: &str, kind: Kind) -> Result<Real, QuantityError> {
    parse_with(text, Some(kind)).map(|(r, _)| r)
}

/// Parses a quantity of either kind into SI units, exactly: the unit decides the kind
/// (`1um` is a length, `2arcsec` an angle), and a bare number has none (`None`: SI in
/// whichever kind it is applied to).
pub fn parse_quantity_any(text: &str) -> Result<(Real, Option<Kind>), QuantityError> {
    parse_with(text, None)
}

fn parse_with(text: &str, kind: Option<Kind>) -> Result<(Real, Option<Kind>), QuantityError> {
    let t = text.trim();
    if t.is_empty() {
        return Err(QuantityError::Empty);
    }
    let unsigned = t.trim_start_matches(['+', '-']).to_ascii_lowercase();
    if matches!(unsigned.as_str(), "nan" | "inf" | "infinity") {
        return Err(QuantityError::NotFinite(t.to_string()));
    }
    let split = t.find(|c: char| !is_numeric_char(c)).unwrap_or(t.len());
    let (num, suffix) = (&t[..split], t[split..].trim());
    if num.is_empty() {
        return Err(QuantityError::NotANumber(t.to_string()));
    }
    let unit = if suffix.is_empty() {
        None
    } else {
        let unit = Unit::parse(suffix).ok_or_else(|| QuantityError::UnknownUnit {
            text: t.to_string(),
            unit: suffix.to_string(),
            expected: kind,
        })?;
        if let Some(kind) = kind.filter(|k| *k != unit.kind()) {
            return Err(QuantityError::WrongKind {
                text: t.to_string(),
                expected: kind,
                found: unit.kind(),
            });
        }
        Some(unit)
    };
    let shift = unit.map_or(Some(0), Unit::decimal_exponent).unwrap_or(0);
    let decimal = shift_exponent(num, shift);
    let value = match decimal.as_deref().and_then(Real::decimal) {
        Some(v) if v.f.is_finite() => v,
        _ => {
            return Err(match decimal.map(|d| d.parse::<f64>()) {
                Some(Ok(x)) if x.is_infinite() => QuantityError::OutOfRange(t.to_string()),
                _ => QuantityError::NotANumber(t.to_string()),
            })
        }
    };
    let scaled = match unit.and_then(Unit::factor) {
        Some(f) => value.scaled(f),
        None => value,
    };
    if !scaled.iv.is_bounded_nonempty() || !scaled.f.is_finite() {
        return Err(QuantityError::OutOfRange(t.to_string()));
    }
    Ok((scaled, unit.map(Unit::kind)))
}

/// Parses exactly `kinds.len()` comma-separated quantities, the `i`-th of kind `kinds[i]`.
pub fn parse_list(text: &str, kinds: &[Kind]) -> Result<Vec<Real>, ListError> {
    if text.trim().is_empty() {
        return Err(ListError::Empty);
    }
    let items: Vec<&str> = text.split(',').collect();
    if items.len() != kinds.len() {
        return Err(ListError::Count {
            expected: kinds.len(),
            found: items.len(),
        });
    }
    items
        .iter()
        .zip(kinds)
        .enumerate()
        .map(|(i, (s, k))| {
            parse_quantity(s, *k).map_err(|source| ListError::Item {
                position: i + 1,
                source,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn q(s: &str, k: Kind) -> Real {
        parse_quantity(s, k).unwrap_or_else(|e| panic!("{s:?}: {e}"))
    }

    #[test]
    fn bare_numbers_are_exact_decimals() {
        let r = q("2e-4", Kind::Angle);
        assert!(r.iv.contains(2e-4));
        // 0.0002 is not a double: the enclosure has width, it is not the double only.
        assert!(r.iv.inf() < r.iv.sup(), "{}", r.iv);
        assert_eq!(r.f, 2e-4);
        let x = q("0.05", Kind::Length);
        assert!(x.iv.contains(0.05) && x.iv.wid() > 0.0, "{}", x.iv);
        assert_eq!(q("-0.03", Kind::Length).f, -0.03);
        assert_eq!(q("+1.5", Kind::Length).f, 1.5);
        assert_eq!(q(" 0.25 ", Kind::Length).iv.wid(), 0.0);
    }

    #[test]
    fn units_scale_exactly() {
        let d = q("10deg", Kind::Angle);
        // An independent enclosure of 10π/180: both contain the exact value, so they meet,
        // and the parsed one is a few ulps wide.
        let exact = Interval::point(10.0) * Interval::PI / Interval::point(180.0);
        assert!(!d.iv.intersect(exact).is_empty(), "{} vs {}", d.iv, exact);
        assert!(d.iv.wid() < 1e-16, "{}", d.iv);
        assert!((d.f - 10.0 * PI / 180.0).abs() < 1e-16);
        assert_eq!(q("10°", Kind::Angle).iv, d.iv);
        assert_eq!(q("10 deg", Kind::Angle).iv, d.iv);

        let u = q("10um", Kind::Length);
        assert!(u.iv.contains(1e-5), "{}", u.iv);
        assert!((u.f - 1e-5).abs() < 1e-20);
        assert_eq!(q("10µm", Kind::Length).iv, u.iv);
        // Powers of ten shift the decimal: exactly the enclosure of the SI decimal.
        assert_eq!(q("50mm", Kind::Length), q("0.05", Kind::Length));
        assert_eq!(q("5e1mm", Kind::Length), q("0.05", Kind::Length));
        assert_eq!(q("20000um", Kind::Length), q("0.02", Kind::Length));
        assert_eq!(q("0.2mrad", Kind::Angle), q("2e-4", Kind::Angle));
        assert_eq!(q("1e310mm", Kind::Length).f, 1e307);
        assert!(q("2mrad", Kind::Angle).iv.contains(0.002));
        assert_eq!(q("3rad", Kind::Angle).f, 3.0);
        assert_eq!(q("3m", Kind::Length).f, 3.0);

        let a = q("3arcsec", Kind::Angle);
        let want = 3.0 * PI / 648_000.0;
        assert!((a.f - want).abs() < 1e-20, "{} vs {want}", a.f);
        let exact = Interval::point(3.0) * Interval::PI / Interval::point(648_000.0);
        assert!(!a.iv.intersect(exact).is_empty(), "{} vs {}", a.iv, exact);
        assert!(a.iv.wid() < 1e-20);
    }

    #[test]
    fn centimetres_microradians_and_arcminutes() {
        // Powers of ten: the same enclosure as the SI decimal written out.
        assert_eq!(q("5cm", Kind::Length), q("0.05", Kind::Length));
        assert_eq!(q("3urad", Kind::Angle), q("3e-6", Kind::Angle));
        assert_eq!(q("3µrad", Kind::Angle), q("3e-6", Kind::Angle));
        // 60 arcmin = 1 deg, 1 arcmin = 60 arcsec: independent enclosures meet.
        let a = q("60arcmin", Kind::Angle);
        assert!(
            !a.iv.intersect(q("1deg", Kind::Angle).iv).is_empty(),
            "{}",
            a.iv
        );
        let b = q("1arcmin", Kind::Angle);
        assert!(
            !b.iv.intersect(q("60arcsec", Kind::Angle).iv).is_empty(),
            "{}",
            b.iv
        );
        assert!((b.f - PI / 10_800.0).abs() < 1e-20 && b.iv.wid() < 1e-18);
        assert!(matches!(
            parse_quantity("1cm", Kind::Angle).unwrap_err(),
            QuantityError::WrongKind { .. }
        ));
    }

    #[test]
    fn either_kind_by_unit() {
        let (r, k) = parse_quantity_any("1um").unwrap();
        assert_eq!((r, k), (q("1e-6", Kind::Length), Some(Kind::Length)));
        let (r, k) = parse_quantity_any("2arcsec").unwrap();
        assert_eq!((r, k), (q("2arcsec", Kind::Angle), Some(Kind::Angle)));
        let (r, k) = parse_quantity_any("1e-9").unwrap();
        assert_eq!((r, k), (q("1e-9", Kind::Length), None));
        let e = parse_quantity_any("3parsec").unwrap_err();
        assert!(
            e.to_string().ends_with("(expected a length (m, cm, mm, um) or an angle (rad, mrad, urad, deg, arcmin, arcsec))"),
            "{e}"
        );
    }

    #[test]
    fn kinds_are_checked() {
        let e = parse_quantity("10mm", Kind::Angle).unwrap_err();
        assert!(matches!(
            e,
            QuantityError::WrongKind {
                found: Kind::Length,
                ..
            }
        ));
        assert_eq!(
            e.to_string(),
            "expected an angle (rad, mrad, urad, deg, arcmin, arcsec), got a length \"10mm\""
        );
        let e = parse_quantity("10deg", Kind::Length).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("expected a length (m, cm, mm, um)"),
            "{e}"
        );
        let e = parse_quantity("10mmm", Kind::Length).unwrap_err();
        assert!(matches!(e, QuantityError::UnknownUnit { .. }), "{e}");
        assert!(e.to_string().contains("\"mmm\""), "{e}");
    }

    #[test]
    fn invalid_numbers_are_rejected() {
        use QuantityError::*;
        let err = |s: &str| parse_quantity(s, Kind::Length).unwrap_err();
        assert_eq!(err(""), Empty);
        assert_eq!(err("   "), Empty);
        assert!(matches!(err("NaN"), NotFinite(_)));
        assert!(matches!(err("inf"), NotFinite(_)));
        assert!(matches!(err("-Infinity"), NotFinite(_)));
        assert!(matches!(err("1e999"), OutOfRange(_)));
        assert!(matches!(err("1e999mm"), OutOfRange(_)));
        assert!(matches!(err("1e5e3mm"), NotANumber(_)));
        assert!(matches!(err("1emm"), NotANumber(_)));
        assert!(matches!(err("abc"), NotANumber(_)));
        assert!(matches!(err("1.2.3"), NotANumber(_)));
        assert!(matches!(err("--1"), NotANumber(_)));
        assert!(matches!(err("e5"), NotANumber(_)));
        assert!(matches!(err("0x10"), UnknownUnit { .. }));
        assert!(matches!(err("1,2"), UnknownUnit { .. }));
        assert!(matches!(err("5 mm junk"), UnknownUnit { .. }));
        assert_eq!(err("nan").to_string(), "not a finite number: \"nan\"");
        assert_eq!(err("abc").to_string(), "not a number: \"abc\"");
    }

    #[test]
    fn lists_have_exact_counts_and_name_positions() {
        use Kind::*;
        let v = parse_list("0.05,-0.03,10deg", &[Length, Length, Angle]).unwrap();
        assert_eq!(v.len(), 3);
        assert_eq!(v[1].f, -0.03);
        assert!((v[2].f - 10f64.to_radians()).abs() < 1e-16);
        let k = [Length, Length, Angle];
        assert_eq!(parse_list("", &k).unwrap_err(), ListError::Empty);
        assert_eq!(
            parse_list("1,2", &k).unwrap_err(),
            ListError::Count {
                expected: 3,
                found: 2
            }
        );
        assert!(matches!(
            parse_list("0.05,-0.03,10deg,4", &k).unwrap_err(),
            ListError::Count { found: 4, .. }
        ));
        let e = parse_list("0.05,-0.03,10mm", &k).unwrap_err();
        assert!(matches!(e, ListError::Item { position: 3, .. }), "{e}");
        assert!(
            e.to_string().starts_with("value 3: expected an angle"),
            "{e}"
        );
        assert!(matches!(
            parse_list("0.05,,0", &k).unwrap_err(),
            ListError::Item {
                position: 2,
                source: QuantityError::Empty
            }
        ));
    }
}
