//! Float estimates: solutions of the constraints by chord and Newton iterations, and the
//! linearisation of the branch. They centre and precondition the interval enclosures, whose
//! validity does not depend on them; they bound nothing.

use crate::arith::ad::Dual;
use crate::arith::linalg::{inverse, mat_vec, Mat};
use crate::model::Model;

use super::Problem;

impl<'m, M: Model<N>, const N: usize> Problem<'m, M, N> {
    /// A float centre for an enclosure of `δ(t)`: chord iterations until the step is below
    /// `1e-12` of the solution (an estimate). The enclosure `δ̃ − C·G(δ̃, t) + E·[−ρ, ρ]`
    /// (see [`Problem::enclose_in`]) corrects the centre's error to first order: its width is
    /// about `‖E‖` times that error, far below the widths the solver needs.
    pub fn centre_f(&self, t: &[f64; N]) -> Option<[f64; N]> {
        chord_f(
            self.model,
            &self.nom_f,
            &self.c,
            mat_vec(&self.jf, t),
            t,
            1e-12,
        )
        .or_else(|| self.solve_f(t))
    }

    /// Float solution `δ(t)` by chord iterations from the linear prediction (an estimate).
    pub fn solve_f(&self, t: &[f64; N]) -> Option<[f64; N]> {
        chord_f(
            self.model,
            &self.nom_f,
            &self.c,
            mat_vec(&self.jf, t),
            t,
            1e-15,
        )
        .or_else(|| newton_f(self.model, &self.nom_f, t, mat_vec(&self.jf, t)))
        .or_else(|| {
            // Near singularities the linear prediction is poor: continue from the nominal
            // pose along the segment 0 → t.
            let mut d = [0.0; N];
            let steps = 16;
            for i in 1..=steps {
                let ti: [f64; N] = std::array::from_fn(|k| t[k] * i as f64 / steps as f64);
                d = newton_f(self.model, &self.nom_f, &ti, d)?;
            }
            Some(d)
        })
    }
}

/// Float linearisation of the branch at `(d, t)`: the preconditioner `C = (∂G/∂δ)⁻¹` and the
/// Jacobian `dδ/dt = −C·∂G/∂t` (estimates); `None` where `∂G/∂δ` is singular.
pub fn linearise_f<M: Model<N>, const N: usize>(
    model: &M,
    nom: &M::Nominal<f64>,
    d: &[f64; N],
    t: &[f64; N],
) -> Option<(Mat<f64, N>, Mat<f64, N>)> {
    let gt = jac_f(model, nom, d, t, false);
    let c = inverse(&jac_f(model, nom, d, t, true))?;
    let j = std::array::from_fn(|i| {
        std::array::from_fn(|k| -(0..N).map(|l| c[i][l] * gt[l][k]).sum::<f64>())
    });
    Some((c, j))
}

/// Float Jacobian of the residual with respect to `δ` (`wrt_delta`) or `t`.
pub fn jac_f<M: Model<N>, const N: usize>(
    model: &M,
    nom: &M::Nominal<f64>,
    d: &[f64; N],
    t: &[f64; N],
    wrt_delta: bool,
) -> Mat<f64, N> {
    let (dd, tt): ([Dual<f64, N>; N], [Dual<f64, N>; N]) = if wrt_delta {
        (
            std::array::from_fn(|i| Dual::var(d[i], i)),
            t.map(Dual::constant),
        )
    } else {
        (
            d.map(Dual::constant),
            std::array::from_fn(|i| Dual::var(t[i], i)),
        )
    };
    let r = model.residual(nom, &dd, &tt);
    std::array::from_fn(|i| r[i].d)
}

/// Float chord iterations `δ ← δ − C·G(δ, t)` with a fixed preconditioner `C` (an estimate;
/// converges fast when `C` is the inverse Jacobian near the solution). Stops when the step is
/// below `rel_step` times the solution or no longer decreases; `None` if it diverges.
pub fn chord_f<M: Model<N>, const N: usize>(
    model: &M,
    nom: &M::Nominal<f64>,
    c: &Mat<f64, N>,
    start: [f64; N],
    t: &[f64; N],
    rel_step: f64,
) -> Option<[f64; N]> {
    let mut d = start;
    let mut last = f64::INFINITY;
    for _ in 0..30 {
        let g = model.residual(nom, &d, t);
        let step = mat_vec(c, &g);
        let mut sn = 0.0f64;
        let mut dn = 0.0f64;
        for i in 0..N {
            sn = sn.max(step[i].abs());
            dn = dn.max(d[i].abs());
        }
        if !sn.is_finite() || sn > 0.9 * last {
            // Not contracting any more: converged to rounding level if the step is tiny.
            return (sn <= 1e-12 * dn.max(1e-300) || sn == 0.0).then_some(d);
        }
        for i in 0..N {
            d[i] -= step[i];
        }
        if sn <= rel_step * dn || sn == 0.0 {
            return Some(d);
        }
        last = sn;
    }
    None
}

/// Float Newton–Raphson for `G(δ, t) = 0` from `start` (an estimate; `None` if it fails).
pub fn newton_f<M: Model<N>, const N: usize>(
    model: &M,
    nom: &M::Nominal<f64>,
    t: &[f64; N],
    start: [f64; N],
) -> Option<[f64; N]> {
    let mut d = start;
    for _ in 0..50 {
        let a = jac_f(model, nom, &d, t, true);
        let inv = inverse(&a)?;
        let g = model.residual(nom, &d, t);
        let step = mat_vec(&inv, &g);
        let mut sn = 0.0f64;
        let mut dn = 0.0f64;
        for i in 0..N {
            d[i] -= step[i];
            sn = sn.max(step[i].abs());
            dn = dn.max(d[i].abs());
        }
        if !sn.is_finite() {
            return None;
        }
        if sn <= 1e-16 * dn || sn == 0.0 {
            return Some(d);
        }
    }
    let g = model.residual(nom, &d, t);
    if g.iter().all(|v| v.abs() < 1e-13) {
        Some(d)
    } else {
        None
    }
}
