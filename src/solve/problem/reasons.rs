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
    /// The errors the linearised branch reaches over the box, per measure, as text
    /// (`position about 1.2 mm, orientation about 3.4 deg`): `J·T` at the nominal pose with
    /// the float Jacobian (an estimate, for messages only).
    fn linearised_errors(&self) -> String {
        let x: IBox<N> = std::array::from_fn(|i| {
            let r: f64 = (0..N).map(|k| self.jf[i][k].abs() * self.eps[k].f).sum();
            Interval::point(0.0).inflate(r)
        });
        let v: Vec<String> = self
            .model
            .measures()
            .iter()
            .map(|m| {
                let s = m.merit(&x);
                let val = m.value_f64(s.sup());
                let shown = match m.unit() {
                    crate::model::measure::Unit::Length if val >= 1e-3 => {
                        format!("{} mm", sig3(val * 1e3))
                    }
                    crate::model::measure::Unit::Length => format!("{} µm", sig3(val * 1e6)),
                    crate::model::measure::Unit::Angle => format!("{} deg", sig3(val.to_degrees())),
                };
                format!("{} about {shown}", m.key())
            })
            .collect();
        v.join(", ")
    }

    /// The one-line reason of a failed branch proof, in the designer's terms.
    pub(super) fn designer_reason(&self, f: &BranchFailure) -> String {
        let errors = self.linearised_errors();
        match f {
            BranchFailure::Branch(_) => format!(
                "the error box is too large for the assembly branch to be isolated \
                 (linearised, the errors reach {errors}): a Type 2 singularity or another \
                 assembly mode may be within reach; try a smaller eps"
            ),
            BranchFailure::Condition { name, .. } => format!(
                "the robot may leave its working mode or reach a singularity within the error \
                 box (linearised, the errors reach {errors}): could not prove that {name}; \
                 try a smaller eps"
            ),
        }
    }
}
