//! Optional strokes `[min, max]` of one joint quantity per leg (a leg length, a slider
//! position, a joint angle), shared by the families that have them: the check at the nominal
//! pose, the validity conditions after a model's first ones, and their names.
//!
//! The stroke conditions of a model are, for every leg that has a stroke, in leg order, the
//! lower limit `q_i − min` then the upper limit `max − q_i`: [`push_conditions`] writes them
//! and [`Words::condition_name`] names them in the same order.

use crate::arith::scalar::{Base, Real, Scalar};
use crate::model::PoseError;

/// How a family words its stroke-limited quantity in messages.
pub(crate) struct Words {
    /// The thing numbered in messages: `"leg"`, `"slider"`, `"joint"`.
    pub joint: &'static str,
    /// What follows the number in condition names: `""` or `" length"`.
    pub quantity: &'static str,
    /// What the nominal value would be, in a refusal: `"would be at q ="`.
    pub nominal: &'static str,
    /// Unit of the value and of its limits (`"m"`, `"rad"`).
    pub unit: &'static str,
    /// Whether a refusal shows the limits' estimates in the number type of the check (the
    /// midpoints of their enclosures in intervals) instead of the written values' doubles.
    pub limits_as_checked: bool,
}

/// The words of the actuated leg lengths (`3rpr-prismatic`, `gough-stewart`).
pub(crate) const LEG_LENGTH: Words = Words {
    joint: "leg",
    quantity: "",
    nominal: "would have length q =",
    unit: "m",
    limits_as_checked: false,
};

impl Words {
    /// The base-type limits of leg `i`'s optional stroke, once its nominal value `q` is certainly
    /// inside it; `PoseError::Unreachable` otherwise.
    pub(crate) fn check_nominal<B: Base>(
        &self,
        i: usize,
        q: B,
        stroke: Option<[Real; 2]>,
    ) -> Result<Option<[B; 2]>, PoseError> {
        let Some([lo, hi]) = stroke else {
            return Ok(None);
        };
        let (lo_b, hi_b) = (B::real(lo), B::real(hi));
        if !(q - lo_b).certainly_positive() || !(hi_b - q).certainly_positive() {
            let (lo_s, hi_s) = if self.limits_as_checked {
                (lo_b.estimate(), hi_b.estimate())
            } else {
                (lo.f, hi.f)
            };
            let (q_s, range) = if self.unit == "m" {
                let q = super::mm(q.estimate());
                (q, format!("[{}, {}]", super::mm(lo_s), super::mm(hi_s)))
            } else {
                let q = format!("{:.6} {}", q.estimate(), self.unit);
                (q, format!("[{lo_s}, {hi_s}] {}", self.unit))
            };
            return Err(PoseError::Unreachable(format!(
                "{} {} {} {q_s}, outside its stroke {range}",
                self.joint,
                i + 1,
                self.nominal,
            )));
        }
        Ok(Some([lo_b, hi_b]))
    }

    /// Name of condition `k` of a model whose first `first` conditions are not strokes, `k ≥
    /// first`; `has_stroke` tells which legs have a stroke.
    pub(crate) fn condition_name(
        &self,
        has_stroke: impl IntoIterator<Item = bool>,
        first: usize,
        k: usize,
    ) -> String {
        let which = has_stroke
            .into_iter()
            .enumerate()
            .filter(|&(_, has)| has)
            .flat_map(|(i, _)| [(i, false), (i, true)])
            .nth(k - first);
        let (joint, quantity) = (self.joint, self.quantity);
        match which {
            Some((i, false)) => format!(
                "{joint} {}{quantity} stays above its lower stroke limit",
                i + 1
            ),
            Some((i, true)) => format!(
                "{joint} {}{quantity} stays below its upper stroke limit",
                i + 1
            ),
            None => format!("condition {k}"),
        }
    }
}

/// Appends the stroke conditions of the legs that have a stroke (`stroke`, from the nominal
/// data) to `out`: `q(i) − min` then `max − q(i)`.
#[inline]
pub(crate) fn push_conditions<S: Scalar, const N: usize>(
    out: &mut Vec<S>,
    stroke: &[Option<[S::Base; 2]>; N],
    q: impl Fn(usize) -> S,
) {
    for (i, s) in stroke.iter().enumerate() {
        if let Some([lo, hi]) = *s {
            let qi = q(i);
            out.push(qi - S::lift(lo));
            out.push(S::lift(hi) - qi);
        }
    }
}

/// The conditions of actuated leg lengths `q_i = q_i0 + t_i` (on the branch the leg length
/// equals the actuated value): every `q_i > 0`, then the strokes.
#[inline]
pub(crate) fn leg_length_conditions<S: Scalar, const N: usize>(
    q0: &[S::Base; N],
    stroke: &[Option<[S::Base; 2]>; N],
    t: &[S; N],
) -> Vec<S> {
    let q: [S; N] = std::array::from_fn(|i| S::lift(q0[i]) + t[i]);
    let mut out = q.to_vec();
    push_conditions(&mut out, stroke, |i| q[i]);
    out
}

/// Name of condition `k` of [`leg_length_conditions`] over `N` legs.
pub(crate) fn leg_length_condition_name<const N: usize>(
    stroke: &[Option<[Real; 2]>; N],
    k: usize,
) -> String {
    if k < N {
        return format!("leg {} length stays positive (A{0} = B{0} excluded)", k + 1);
    }
    LEG_LENGTH.condition_name(stroke.iter().map(Option::is_some), N, k)
}
