//! Why the branch proof failed: the one-line reason in the designer's terms, and the
//! technical detail.

use crate::arith::interval::Interval;
use crate::model::Model;

use super::{IBox, Problem};

/// Why the branch proof failed (technical; see [`Problem::branch_detail`]).
#[derive(Clone, Debug)]
pub(super) enum BranchFailure {
    /// Krawczyk failed on every piece grid tried: `(m, why)` per grid of `m^N` pieces.
    Branch(Vec<(usize, String)>),
    /// The branch is proved but a validity condition is not positive on a piece.
    Condition {
        name: String,
        index: usize,
        lower: f64,
        upper: f64,
        piece: usize,
        grid: usize,
    },
}

impl BranchFailure {
    pub(super) fn detail(&self) -> String {
        match self {
            BranchFailure::Branch(tried) => {
                let v: Vec<String> = tried
                    .iter()
                    .map(|(m, why)| match m {
                        0 => why.clone(),
                        m => format!("grid {m}: {why}"),
                    })
                    .collect();
                format!(
                    "parametric Krawczyk test failed on every piece grid tried: {}",
                    v.join("; ")
                )
            }
            BranchFailure::Condition {
                name,
                index,
                lower,
                upper,
                piece,
                grid,
            } => format!(
                "validity condition {} ({name}) not proved positive: its enclosure over piece \
                 {piece} of the {grid}-grid is [{lower:.6e}, {upper:.6e}]",
                index + 1
            ),
        }
    }
}

/// A linearised position error above this (m) is not a figure but a singularity.
const ABSURD_LENGTH: f64 = 1.0;
/// A linearised angular error of at least this (deg) is not a figure but a singularity (the
/// linearised angle `2 atan r` saturates at 180°).
const ABSURD_ANGLE_DEG: f64 = 179.5;

/// `x` to 3 significant digits, plain (for messages).
fn sig3(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    let digits = if x == 0.0 {
        0
    } else {
        (2 - x.abs().log10().floor() as i32).max(0) as usize
    };
    format!("{x:.digits$}")
}

impl<'m, M: Model<N>, const N: usize> Problem<'m, M, N> {
    /// The errors the linearised branch reaches over the box, per measure, as text: `reach
    /// position about 1.2 mm, orientation about 3.4 deg`, from `J·T` at the nominal pose with
    /// the float Jacobian (an estimate, for messages only). A figure no designer could use (a
    /// position error above [`ABSURD_LENGTH`] m, an angle of about half a turn, where the
    /// linearised angle saturates) is not printed: the errors are then `unbounded (…)`, the
    /// pose being at or next to a singularity.
    fn linearised_errors(&self) -> Linearised {
        use crate::model::measure::SiUnit;
        let x: IBox<N> = std::array::from_fn(|i| {
            let r: f64 = (0..N).map(|k| self.jf[i][k].abs() * self.eps[k].f).sum();
            Interval::point(0.0).inflate(r)
        });
        let measures = self.model.measures();
        let shown: Vec<(&str, Option<String>)> = measures
            .iter()
            .map(|m| {
                let s = m.merit(&x);
                let val = m.value_f64(s.sup());
                let shown = match m.unit() {
                    _ if !val.is_finite() => None,
                    SiUnit::Length if val > ABSURD_LENGTH => None,
                    SiUnit::Length if val >= 1e-3 => Some(format!("{} mm", sig3(val * 1e3))),
                    SiUnit::Length => Some(format!("{} µm", sig3(val * 1e6))),
                    SiUnit::Angle if val.to_degrees() >= ABSURD_ANGLE_DEG => None,
                    SiUnit::Angle => Some(format!("{} deg", sig3(val.to_degrees()))),
                };
                (m.key(), shown)
            })
            .collect();
        if shown.iter().all(|(_, v)| v.is_some()) {
            let v: Vec<String> = shown
                .iter()
                .map(|(k, v)| format!("{k} about {}", v.as_deref().unwrap_or("")))
                .collect();
            return Linearised::Figures(format!("reach {}", v.join(", ")));
        }
        let unbounded: Vec<&str> = shown
            .iter()
            .filter(|(_, v)| v.is_none())
            .map(|(k, _)| *k)
            .collect();
        Linearised::Unbounded(format!("are unbounded: {}", unbounded.join(", ")))
    }

    /// The one-line reason of a failed branch proof, in the designer's terms.
    pub(super) fn designer_reason(&self, f: &BranchFailure) -> String {
        match (f, self.linearised_errors()) {
            (BranchFailure::Branch(_), Linearised::Figures(errors)) => format!(
                "the error box is too large for the assembly branch to be isolated \
                 (linearised, the errors {errors}): a Type 2 singularity or another \
                 assembly mode may be within reach; try a smaller eps"
            ),
            (BranchFailure::Branch(_), Linearised::Unbounded(errors)) => format!(
                "the error box is too large for the assembly branch to be isolated \
                 (linearised, the errors {errors}): the pose is at or next to a Type 2 \
                 singularity"
            ),
            (BranchFailure::Condition { name, .. }, Linearised::Figures(errors)) => format!(
                "the robot may leave its working mode or reach a singularity within the error \
                 box (linearised, the errors {errors}): could not prove that {name}; \
                 try a smaller eps"
            ),
            (BranchFailure::Condition { name, .. }, Linearised::Unbounded(errors)) => format!(
                "the robot may leave its working mode or reach a singularity within the error \
                 box (linearised, the errors {errors}): the pose is at or next to a \
                 singularity; could not prove that {name}"
            ),
        }
    }
}

/// The linearised errors of a message: figures (`reach position about 1.2 mm, …`), or the
/// measures whose figure would be absurd (`are unbounded: position, orientation`).
enum Linearised {
    Figures(String),
    Unbounded(String),
}
