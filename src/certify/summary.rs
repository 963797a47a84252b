//! The lean certificate of one pose, for maps and other bulk studies: per measure the bounds,
//! the status and the fast-path verdict (and the float corner value and direction diagnostic
//! the map's CSV holds), without the report that [`crate::certify::certify_pose`] builds
//! around them (labels, units, witnesses, reasons, conditions, JSON values).
//!
//! [`certify_summary`] runs exactly the computations of [`crate::certify::certify_pose`] in
//! the same order with the same request, so its bounds, statuses and verdicts are bit for bit
//! those of the full report (tested in `tests/map.rs` and below); it only skips building the
//! report. The summary itself does not allocate (the fast path's analysis still does).

use crate::certify::{best_verified_corner, Agreement, Method, Request};
use crate::model::measure::Measure;
use crate::model::{Model, PoseError};
use crate::solve::bnb::{maximise, Status};
use crate::solve::corners::FloatKinematics;
use crate::solve::fastpath::analyse;
use crate::solve::problem::{Problem, SetupError};

/// Most measures a summary holds (every model has two).
pub(crate) const MAX_MEASURES: usize = 4;

/// The certificate of one measure (SI units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeasureSummary {
    /// The measure.
    pub measure: Measure,
    /// Guaranteed lower bound of the maximum, when computed.
    pub lower: Option<f64>,
    /// Guaranteed upper bound of the maximum, when proved.
    pub upper: Option<f64>,
    /// Status of the bound.
    pub status: Status,
    /// Fast-path verdict.
    pub verdict: Agreement,
    /// The float corner maximum (the papers' method; an estimate, not a bound).
    pub corner: Option<f64>,
    /// Direction diagnostic (position, tilt; when requested): the largest over the joints of
    /// the certified upper bound of the variation of the direction of `∂X/∂q_k` (deg),
    /// infinite when some joint has none.
    pub direction_deg: Option<f64>,
}

/// The certificate of one pose: whether the branch was proved, and one [`MeasureSummary`] per
/// measure of the model, in the model's order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoseSummary {
    /// Whether the solution branch was proved.
    pub branch_proved: bool,
    len: usize,
    cells: [Option<MeasureSummary>; MAX_MEASURES],
}

impl PoseSummary {
    /// The measures, in the model's order.
    pub fn measures(&self) -> impl Iterator<Item = &MeasureSummary> {
        self.cells[..self.len].iter().flatten()
    }
    /// The summary of a measure by key (`position`, `orientation`, `tilt`, `torsion`).
    pub fn measure(&self, key: &str) -> Option<&MeasureSummary> {
        self.measures().find(|m| m.measure.key() == key)
    }
}

fn empty(m: &Measure, corner: Option<f64>) -> MeasureSummary {
    MeasureSummary {
        measure: *m,
        lower: None,
        upper: None,
        status: Status::NotCertified,
        verdict: Agreement::Unverified,
        corner,
        direction_deg: None,
    }
}

fn direction_of(v: &Option<Vec<Option<f64>>>) -> Option<f64> {
    v.as_ref().map(|v| {
        v.iter()
            .map(|d| d.unwrap_or(f64::INFINITY))
            .fold(0.0, f64::max)
    })
}

/// Certifies the measures of `model` at one nominal pose, as [`crate::certify::certify_pose`]
/// does (same errors: invalid input; a pose on a singularity is a summary with every measure
/// `not_certified`), returning only the summary. Edge sampling (`req.edges`) is not done: it
/// changes no bound. At most 4 measures (`MAX_MEASURES`) are summarised.
pub fn certify_summary<M: Model<N>, const N: usize>(
    model: &M,
    req: &Request<N>,
) -> Result<PoseSummary, SetupError> {
    let measures = &model.measures()[..model.measures().len().min(MAX_MEASURES)];
    let mut out = PoseSummary {
        branch_proved: false,
        len: measures.len(),
        cells: [None; MAX_MEASURES],
    };
    let p = match Problem::new(model, &req.pose, &req.eps) {
        Ok(p) => p,
        Err(SetupError::Pose(PoseError::Singular(_))) => {
            for (c, m) in out.cells.iter_mut().zip(measures) {
                *c = Some(empty(m, None));
            }
            return Ok(out);
        }
        Err(e) => return Err(e),
    };
    let fast = if req.method == Method::Certify {
        None
    } else {
        analyse(&p, measures, &req.options)
    };
    let tol_ok = |m: &Measure, l: f64, u: f64| {
        l <= u && u - l <= (req.options.rel_tol * u).max(req.options.abs_tol_of(m))
    };
    // As in `certify_pose`: where the fast path certifies every measure, the corner values are
    // the midpoints of its verified corner enclosures; else the float corner solves.
    let all_fast = fast.as_ref().is_some_and(|f| {
        f.iter().zip(measures).all(|(f, m)| {
            f.certified.is_some_and(|[l, u]| tol_ok(m, l, u)) && f.certified_corner.is_some()
        })
    });
    let mut corners = [None; MAX_MEASURES];
    if all_fast {
        for (c, f) in corners.iter_mut().zip(fast.iter().flatten()) {
            *c = f.certified.map(|[l, _]| f.corner_estimate.unwrap_or(l));
        }
    } else if let Some(fk) = FloatKinematics::from_problem(&p) {
        for (c, s) in corners.iter_mut().zip(fk.corners(measures)) {
            *c = s.map(|s| s.value);
        }
    }
    for (i, m) in measures.iter().enumerate() {
        let fp = fast.as_ref().map(|f| &f[i]);
        let mut r = empty(m, corners[i]);
        let corners_exact = fp.is_some_and(|f| f.corners_exact);
        let fast_cert = fp.and_then(|f| {
            r.direction_deg = direction_of(&f.direction_variation_deg);
            let [l, u] = f.certified?;
            f.certified_corner.as_ref()?;
            tol_ok(m, l, u).then_some((l, u))
        });
        if let Some((l, u)) = fast_cert.filter(|_| req.method != Method::Certify) {
            r.lower = Some(l);
            r.upper = Some(u);
            r.status = Status::Certified;
            r.verdict = Agreement::CornersExact;
        } else if req.method != Method::Corners {
            let b = maximise(&p, *m, &req.options);
            r.status = b.status;
            if b.status != Status::NotCertified {
                let mut lower = b.lower;
                if b.status == Status::BudgetExhausted {
                    if let Some((v, _)) = best_verified_corner(&p, m) {
                        lower = lower.max(v);
                    }
                }
                r.lower = Some(lower);
                r.upper = b.upper.is_finite().then_some(b.upper);
                if let Some(c) = r.corner {
                    let tol = (req.options.rel_tol * b.upper).max(req.options.abs_tol_of(m));
                    r.verdict = if lower > c + tol {
                        Agreement::CornersUnderestimate
                    } else if corners_exact {
                        Agreement::CornersExact
                    } else if b.status == Status::Certified {
                        Agreement::CornersAgree
                    } else {
                        Agreement::Undecided
                    };
                }
            }
        }
        out.cells[i] = Some(r);
    }
    out.branch_proved = p.root.is_ok();
    Ok(out)
}
