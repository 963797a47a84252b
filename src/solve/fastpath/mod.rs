//! The corner fast path of the papers, *proved* with interval enclosures over the whole box.
//!
//! # The argument
//! Let `s(t)` be a measure's merit over the input-error box `T` (see [`crate::model::measure`]).
//! The maximum of `s` over `T` is at a corner when, for every joint, the lines of `T` along
//! the joint (or at least those through a global maximum point) have their maximum at an end.
//! Each sub-module holds one argument, with its proof:
//! - `corner_lemma.rs`: the coordinate lemma (`s` monotone or convex in each joint), the
//!   signed lemma (`s = u²` with `u` monotone in each joint) and their cell-by-cell version:
//!   the tests of one measure;
//! - `line_lemma.rs`: the line lemma (first derivatives only: `ε_k·q > γ`), tried first;
//! - `verified_corners.rs`: which corners are verified, and the certificate from their
//!   enclosures;
//! - `direction.rs`: the paper's direction diagnostic (reported, not part of the proof).
//!
//! All derivatives are enclosed over `X × T` (the proved branch enclosure times the box) with
//! the implicit-function theorem and Taylor jets (see [`crate::solve::problem`]). Where the conditions
//! are proved, the maximum is at a corner and the verified enclosures of the pose at the `2ⁿ`
//! corners give the certificate directly: no branch and bound.

mod corner_lemma;
mod direction;
mod line_lemma;
mod verified_corners;

use serde::Serialize;

use crate::arith::interval::Interval;
use crate::arith::linalg::Mat;
use crate::model::measure::Measure;
use crate::model::Model;
use crate::solve::bnb::Options;
use crate::solve::problem::{half_box, IBox, JacobianEnclosure, Problem};

use corner_lemma::analyse_measure;
use direction::direction_variation;
use verified_corners::{corner_certificate, mean_value_corners, VerifiedCorners};

pub use verified_corners::corner_enclosures;

/// Outcome of one interval test.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Check {
    /// Proved over the whole box.
    Proved,
    /// Not proved: the enclosure allows a violation somewhere in the box.
    NotProved,
}

impl Check {
    fn of(b: bool) -> Check {
        if b {
            Check::Proved
        } else {
            Check::NotProved
        }
    }
}

/// One named condition, per joint.
#[derive(Clone, Debug, Serialize)]
pub struct Condition {
    /// Machine name (`monotone`, `convex`, `no_parallel_wrenches`, …).
    pub name: &'static str,
    /// What it means.
    pub description: &'static str,
    /// Per joint.
    pub per_joint: PerJoint,
}

impl Condition {
    /// Whether it holds for every joint.
    pub fn all(&self) -> bool {
        self.per_joint.iter().all(|c| *c == Check::Proved)
    }
}

/// The outcomes of one test per joint (at most 32 joints), stored as bits; serialised as a
/// list of `"proved"` / `"not_proved"`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct PerJoint {
    len: u8,
    proved: u32,
}

impl PerJoint {
    /// Number of joints.
    pub fn len(&self) -> usize {
        usize::from(self.len)
    }
    /// Whether there are no joints.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
    /// The outcomes in joint order.
    pub fn iter(&self) -> impl Iterator<Item = &'static Check> {
        let bits = self.proved;
        (0..self.len()).map(move |k| check_bit(bits, k))
    }
}

/// The outcome stored in bit `k`.
fn check_bit(bits: u32, k: usize) -> &'static Check {
    if bits >> k & 1 == 1 {
        &Check::Proved
    } else {
        &Check::NotProved
    }
}

impl std::ops::Index<usize> for PerJoint {
    type Output = Check;
    fn index(&self, k: usize) -> &Check {
        assert!(k < self.len(), "joint {k} out of range");
        check_bit(self.proved, k)
    }
}

impl FromIterator<Check> for PerJoint {
    fn from_iter<I: IntoIterator<Item = Check>>(iter: I) -> Self {
        let mut out = PerJoint::default();
        for c in iter {
            assert!(out.len < 32, "at most 32 joints");
            if c == Check::Proved {
                out.proved |= 1 << out.len;
            }
            out.len += 1;
        }
        out
    }
}

impl Serialize for PerJoint {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(self.iter())
    }
}

/// The fast-path analysis of one measure.
#[derive(Clone, Debug, Serialize)]
pub struct FastPath {
    /// Whether the maximum is proved to be at a corner.
    pub corners_exact: bool,
    /// The interval tests.
    pub conditions: Vec<Condition>,
    /// Certified upper bound of the variation of the direction of `∂X/∂q_k` over the box (deg)
    /// (position and tilt only; `None` where the enclosure contains zero).
    pub direction_variation_deg: Option<Vec<Option<f64>>>,
    /// When `corners_exact`: certified `[lower, upper]` of the maximum (SI) from the verified
    /// corner enclosures.
    pub certified: Option<[f64; 2]>,
    /// The corner of the certified maximum, as signs (`"+-+"`).
    pub certified_corner: Option<String>,
    /// The measure at that corner, evaluated at the midpoint of its verified enclosure (an
    /// estimate inside `certified`, as accurate as the float corner path's value).
    pub corner_estimate: Option<f64>,
}

/// Runs the fast path for every measure; `None` if the branch is not proved. Every test is
/// made on every piece of the branch proof (see [`Problem::pieces`]): a derivative that has
/// one sign on every piece has it on the whole box.
///
/// The tests are made in order of cost: first those that need only the enclosure of `dδ/dt`
/// over each piece (monotone, signed, line lemma); then, for the measures still unproved (or
/// when the direction diagnostic is requested), the second derivatives; then finer cells.
///
/// Uses `opts.direction_diagnostic` (compute the diagnostic; ignored for more than three
/// joints) and `opts.line_lemma`.
pub fn analyse<M: Model<N>, const N: usize>(
    p: &Problem<'_, M, N>,
    measures: &[Measure],
    opts: &Options,
) -> Option<Vec<FastPath>> {
    // The direction diagnostic is for 3-DOF robots (see `direction_variation`).
    let (diagnostic, line_lemma) = (opts.direction_diagnostic && N <= 3, opts.line_lemma);
    let root = *p.root.as_ref().ok()?;
    // Cells: the pieces first; where a measure is not proved, every cell is split in 2ⁿ
    // (three times at most) and the tests are repeated on the finer cells (still over the
    // whole box).
    let mut cells: Vec<(usize, IBox<N>, IBox<N>)> = p
        .pieces
        .iter()
        .enumerate()
        .map(|(i, pc)| (i, pc.t, pc.x))
        .collect();
    let mut data = cell_data(p, &cells)?;
    let mut verified = VerifiedCorners::new();
    let mut out: Vec<FastPath> = measures
        .iter()
        .map(|m| analyse_measure(p, m, &data, &root, &mut verified, line_lemma))
        .collect();
    if diagnostic {
        with_second_derivatives(p, &mut data);
        for (m, f) in measures.iter().zip(out.iter_mut()) {
            f.direction_variation_deg = direction_variation(p, m, &data);
        }
    }
    for level in 0..4 {
        if out.iter().all(|f| f.corners_exact) {
            break;
        }
        if level > 0 {
            if cells.len() << N > 512 {
                break;
            }
            cells = refine(p, &cells);
            data = cell_data(p, &cells)?;
        }
        with_second_derivatives(p, &mut data);
        for (m, f) in measures.iter().zip(out.iter_mut()) {
            if !f.corners_exact {
                let variation = f.direction_variation_deg.take();
                *f = analyse_measure(p, m, &data, &root, &mut verified, line_lemma);
                f.direction_variation_deg = variation;
            }
        }
    }
    let mut cheap: Option<Vec<IBox<N>>> = None;
    for (m, f) in measures.iter().zip(out.iter_mut()) {
        if f.corners_exact {
            let cheap = cheap.get_or_insert_with(|| mean_value_corners(p, &root, &hulls(&data).1));
            match corner_certificate(p, m, &root, cheap, &mut verified) {
                Some((bounds, corner, estimate)) => {
                    f.certified = Some(bounds);
                    f.certified_corner = Some(corner);
                    f.corner_estimate = Some(estimate);
                }
                None => f.corners_exact = false,
            }
        }
    }
    Some(out)
}

struct CellData<const N: usize> {
    t: IBox<N>,
    x: IBox<N>,
    jac: JacobianEnclosure<N>,
    /// `½·∂²δ/∂t_k²` over the cell, per joint, once computed (shared by all measures).
    w: Option<Vec<Option<IBox<N>>>>,
}

fn cell_data<M: Model<N>, const N: usize>(
    p: &Problem<'_, M, N>,
    cells: &[(usize, IBox<N>, IBox<N>)],
) -> Option<Vec<CellData<N>>> {
    // Exact capacity (a collect into `Option<Vec>` would reserve for four cells, which is
    // beyond the allocator's fast path for one).
    let mut out = Vec::with_capacity(cells.len());
    for (_, t, x) in cells {
        out.push(CellData {
            t: *t,
            x: *x,
            jac: p.jacobian(x, t)?,
            w: None,
        });
    }
    Some(out)
}

fn with_second_derivatives<M: Model<N>, const N: usize>(
    p: &Problem<'_, M, N>,
    data: &mut [CellData<N>],
) {
    for d in data.iter_mut().filter(|d| d.w.is_none()) {
        d.w = Some(
            (0..N)
                .map(|k| p.delta_second_derivative(&d.x, &d.t, &d.jac, k))
                .collect(),
        );
    }
}

/// Splits every cell in `2ⁿ` and encloses the branch on each half-size cell.
fn refine<M: Model<N>, const N: usize>(
    p: &Problem<'_, M, N>,
    cells: &[(usize, IBox<N>, IBox<N>)],
) -> Vec<(usize, IBox<N>, IBox<N>)> {
    let mut out = Vec::with_capacity(cells.len() << N);
    for (piece, t, x) in cells {
        for mask in 0..1usize << N {
            let st = half_box(t, mask);
            let c = p
                .centre_f(&st.map(|v| v.mid()))
                .unwrap_or_else(|| x.map(|v| v.mid()));
            let sx = p.enclose_in(&p.pieces[*piece], &st, &c, x).unwrap_or(*x);
            out.push((*piece, st, sx));
        }
    }
    out
}

/// The hulls of the cells' enclosures of `δ` and of `dδ/dt` (enclosures over the whole box).
fn hulls<const N: usize>(data: &[CellData<N>]) -> (IBox<N>, Mat<Interval, N>) {
    let mut x = data[0].x;
    let mut j = data[0].jac.j;
    for d in &data[1..] {
        for i in 0..N {
            x[i] = x[i].hull(d.x[i]);
            for k in 0..N {
                j[i][k] = j[i][k].hull(d.jac.j[i][k]);
            }
        }
    }
    (x, j)
}
