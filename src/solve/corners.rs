//! The corner method of the papers, in plain floating point: solve the direct kinematics at
//! the `2ⁿ` corners of the input-error box (and, on request, at `m` points along each of its
//! `n·2ⁿ⁻¹` edges) and keep the largest error. These values are *estimates*; whether they are
//! the maximum is what [`crate::solve::fastpath`] proves or the certificate checks.

use serde::Serialize;

use crate::arith::linalg::{mat_vec, Mat};
use crate::arith::scalar::Real;
use crate::model::measure::Measure;
use crate::model::{Model, PoseError};
use crate::solve::problem::{chord_f, linearise_f, newton_f, Problem};

/// The largest float value of a measure over a set of sample points of the box.
#[derive(Clone, Debug, Serialize)]
pub struct SampleMax {
    /// The measure value there (SI units; an estimate).
    pub value: f64,
    /// Joint offsets `t = q − q0` of the point.
    pub offset: Vec<f64>,
    /// Joint values `q` of the point (estimates).
    pub q: Vec<f64>,
    /// Signs of the offsets (`+`, `-`, or `0` for interior coordinates), e.g. `"+-+"`.
    pub signs: String,
    /// Number of points evaluated.
    pub points: usize,
}

/// Float data for evaluating the direct kinematics near a nominal pose.
pub struct FloatKinematics<'m, M: Model<N>, const N: usize> {
    model: &'m M,
    nom: M::Nominal<f64>,
    c: Mat<f64, N>,
    jf: Mat<f64, N>,
    eps: [f64; N],
    q0: [f64; N],
}

impl<'m, M: Model<N>, const N: usize> FloatKinematics<'m, M, N> {
    /// Float nominal data at a pose (no interval work at all: the paper's method).
    pub fn new(model: &'m M, pose: &[Real; N], eps: &[Real; N]) -> Result<Self, PoseError> {
        let nom = model.nominal::<f64>(pose)?;
        let zero = [0.0; N];
        let (c, jf) = linearise_f(model, &nom, &zero, &zero).ok_or_else(|| {
            PoseError::Singular("Type 2 singularity: the pose Jacobian is singular".into())
        })?;
        let q0 = model.nominal_joints(&nom);
        Ok(FloatKinematics {
            model,
            nom,
            c,
            jf,
            eps: eps.map(|e| e.f),
            q0,
        })
    }

    /// The same data from a prepared [`Problem`] (its float nominal data and linearisation),
    /// without computing them again; `None` where the problem has no linearisation (a Type 2
    /// singular nominal pose).
    pub fn from_problem(p: &Problem<'m, M, N>) -> Option<Self> {
        p.linearised.then(|| FloatKinematics {
            model: p.model,
            nom: p.nom_f.clone(),
            c: p.c,
            jf: p.jf,
            eps: p.eps.map(|e| e.f),
            q0: p.q0(),
        })
    }

    /// Pose increment at joint offsets `t`: chord iterations with the nominal inverse
    /// Jacobian from the linear prediction (Newton if they stall).
    pub fn solve(&self, t: &[f64; N]) -> Option<[f64; N]> {
        let start = mat_vec(&self.jf, t);
        chord_f(self.model, &self.nom, &self.c, start, t, 1e-15)
            .or_else(|| newton_f(self.model, &self.nom, t, start))
    }

    /// Float value of a measure at joint offsets `t`.
    pub fn value(&self, m: &Measure, t: &[f64; N]) -> Option<f64> {
        self.solve(t).map(|d| m.value_f64(m.merit(&d)))
    }

    /// The offsets of corner `mask` (bit `k` set: `t_k = +ε_k`).
    pub fn corner(&self, mask: usize) -> [f64; N] {
        std::array::from_fn(|k| {
            if mask >> k & 1 == 1 {
                self.eps[k]
            } else {
                -self.eps[k]
            }
        })
    }

    /// Maximum of each measure over the `2ⁿ` corners.
    pub fn corners(&self, measures: &[Measure]) -> Vec<Option<SampleMax>> {
        let pts: Vec<[f64; N]> = (0..1usize << N).map(|m| self.corner(m)).collect();
        self.max_over(measures, &pts)
    }

    /// Maximum of each measure over `m` evenly spaced points on every edge of the box
    /// (interior points of the edges; the corners are not repeated).
    pub fn edges(&self, measures: &[Measure], m: usize) -> Vec<Option<SampleMax>> {
        let mut pts = Vec::new();
        for k in 0..N {
            for mask in 0..1usize << N {
                if mask >> k & 1 == 1 {
                    continue;
                }
                let base = self.corner(mask);
                for j in 1..=m {
                    let mut t = base;
                    t[k] = -self.eps[k] + 2.0 * self.eps[k] * (j as f64) / ((m + 1) as f64);
                    pts.push(t);
                }
            }
        }
        self.max_over(measures, &pts)
    }

    fn max_over(&self, measures: &[Measure], pts: &[[f64; N]]) -> Vec<Option<SampleMax>> {
        let mut best: Vec<Option<(f64, [f64; N])>> = vec![None; measures.len()];
        for t in pts {
            let Some(d) = self.solve(t) else { continue };
            for (b, m) in best.iter_mut().zip(measures) {
                let v = m.value_f64(m.merit(&d));
                if b.is_none_or(|(bv, _)| v > bv) {
                    *b = Some((v, *t));
                }
            }
        }
        best.into_iter()
            .map(|b| {
                b.map(|(value, t)| SampleMax {
                    value,
                    offset: t.to_vec(),
                    q: (0..N).map(|k| self.q0[k] + t[k]).collect(),
                    signs: signs_of(&t, &self.eps),
                    points: pts.len(),
                })
            })
            .collect()
    }
}

/// `"+-0"`-style signs of offsets relative to ε (0 for points strictly inside).
pub fn signs_of(t: &[f64], eps: &[f64]) -> String {
    t.iter()
        .zip(eps)
        .map(|(x, e)| {
            if *x >= *e * (1.0 - 1e-12) {
                '+'
            } else if *x <= -*e * (1.0 - 1e-12) {
                '-'
            } else {
                '0'
            }
        })
        .collect()
}
