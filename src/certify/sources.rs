//! Accuracy at one pose over every error source: the actuator box, the design's geometric
//! tolerances and its joint clearances ([`Robot::certify_sources`]), with the breakdown of
//! each bound per source.

use std::time::Instant;

use serde::Serialize;

use crate::arith::scalar::Real;
use crate::certify::robots::{Kinematics, Robot};
use crate::design::Tolerances;
use crate::model::measure::{Measure, SiUnit};
use crate::model::Model;
use crate::solve::bnb::Status;
use crate::solve::sources::{
    certify_sources, norm_to_measure, SourceOptions, SourceReport, Sources, SourcesError,
};

/// The JSON schema name of [`SourcesReport`].
pub const SOURCES_SCHEMA: &str = "robacc-verify/pose-sources/1";

/// One group's part of a bound.
#[derive(Clone, Debug, Serialize)]
pub struct Share {
    /// The group (`joints`, `leg.2.base`, `clearances`).
    pub source: String,
    /// Upper bound of the maximum of its first-order term alone, over its own set (the
    /// measure's unit).
    pub first_order: f64,
}

/// The breakdown of a bound.
#[derive(Clone, Debug, Serialize)]
pub struct Breakdown {
    /// Upper bound of the maximum of the first-order term of all sources together.
    pub first_order: f64,
    /// `upper − first_order`: what the second-order remainder (and the rounding) adds.
    pub remainder: f64,
    /// Per group of sources.
    pub shares: Vec<Share>,
}

/// The point of all sources where a lower bound is attained.
#[derive(Clone, Debug, Serialize)]
pub struct SourcesWitness {
    /// Joint offsets `q − q0` (rad or m).
    pub joints: Vec<f64>,
    /// The perturbation of each geometric parameter that has a tolerance (m or rad, in the
    /// frame the parameter is written in).
    pub parameters: Vec<(String, Vec<f64>)>,
    /// The displacement of each joint centre that has a clearance (m, base frame).
    pub clearances: Vec<(String, Vec<f64>)>,
}

/// One measure's certified bound over all sources.
#[derive(Clone, Debug, Serialize)]
pub struct SourcesMeasure {
    /// The measure key (`position`, `orientation`).
    pub key: &'static str,
    /// Its SI unit (`m` or `rad`).
    pub unit: &'static str,
    /// Verified lower bound of the maximum, attained at `witness`.
    pub lower: Option<f64>,
    /// Certified upper bound of the maximum.
    pub upper: Option<f64>,
    /// Certified, budget exhausted (bounds proved, gap not met) or not certified.
    pub status: &'static str,
    /// The status as a value.
    #[serde(skip)]
    pub status_value: Status,
    /// Why not certified.
    pub reason: Option<String>,
    /// Where `lower` is attained.
    pub witness: Option<SourcesWitness>,
    /// Which source matters.
    pub breakdown: Option<Breakdown>,
    /// Pieces of the branch and bound.
    pub pieces: usize,
}

/// The certificate of one pose over all sources.
#[derive(Clone, Debug, Serialize)]
pub struct SourcesReport {
    /// [`SOURCES_SCHEMA`].
    pub schema: &'static str,
    /// The robot's name.
    pub robot: String,
    /// The nominal pose (SI).
    pub pose: Vec<f64>,
    /// ε per joint.
    pub eps: Vec<f64>,
    /// The tolerance of each toleranced parameter component (`name`, value, SI).
    pub tolerances: Vec<(String, f64)>,
    /// The clearance radius of each joint that has one (m).
    pub clearances: Vec<(String, f64)>,
    /// Relative gap requested.
    pub rel_tol: f64,
    /// Whether the branch was proved over the whole set.
    pub branch_proved: bool,
    /// Why not.
    pub branch_reason: Option<String>,
    /// One per measure.
    pub measures: Vec<SourcesMeasure>,
    /// Certified when every measure is.
    pub status: &'static str,
    /// The status as a value.
    #[serde(skip)]
    pub status_value: Status,
    /// Wall time (s).
    pub elapsed_s: f64,
}

impl SourcesReport {
    /// The measure of a key.
    pub fn measure(&self, key: &str) -> Option<&SourcesMeasure> {
        self.measures.iter().find(|m| m.key == key)
    }
}

/// The set of sources of a model: ε, the tolerances, the clearances.
pub fn sources_of<M: Model<N>, const N: usize>(
    model: &M,
    eps: &[Real],
    tol: Option<&Tolerances>,
) -> Sources {
    let params = model.geometric_parameters();
    let joints = model.clearance_joints();
    match tol {
        Some(t) => Sources::new(eps, &params, &t.within, &joints, &t.clearance),
        None => Sources::new(eps, &params, &[], &joints, &[]),
    }
}

fn unit_of(m: &Measure) -> &'static str {
    match m.unit() {
        SiUnit::Length => "m",
        SiUnit::Angle => "rad",
    }
}

/// One named radius of a set of sources: a toleranced component of a geometric parameter, or
/// a clearance.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NamedRadius {
    /// The component (`leg.1.base.x`, `leg.2.guide_direction`) or the joint
    /// (`leg.3.platform`).
    pub name: String,
    /// The radius (the double nearest the exact value), SI.
    pub value: f64,
    /// Its unit, `m` or `rad`.
    pub unit: &'static str,
}

/// The sources of a set beyond the actuators, named: every toleranced component of a
/// geometric parameter (in the model's order) and every joint with a clearance.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NamedSources {
    /// The tolerances (non-zero only).
    pub tolerances: Vec<NamedRadius>,
    /// The clearance radii (non-zero only; metres).
    pub clearances: Vec<NamedRadius>,
}

impl NamedSources {
    /// Whether there is no tolerance and no clearance.
    pub fn is_empty(&self) -> bool {
        self.tolerances.is_empty() && self.clearances.is_empty()
    }
}

/// The names of the non-zero radii of `sources` on a model of `N` joints.
fn named_of<M: Model<N>, const N: usize>(model: &M, sources: &Sources) -> NamedSources {
    let radius = |k: usize| sources.radius.get(k).map_or(0.0, |r| r.f);
    let mut tolerances = Vec::new();
    let mut at = N;
    for p in model.geometric_parameters() {
        for c in p.components {
            if radius(at) > 0.0 {
                tolerances.push(NamedRadius {
                    name: if c.is_empty() {
                        p.name.clone()
                    } else {
                        format!("{}.{c}", p.name)
                    },
                    value: radius(at),
                    unit: if p.angle { "rad" } else { "m" },
                });
            }
            at += 1;
        }
    }
    let mut clearances = Vec::new();
    for j in model.clearance_joints() {
        if radius(at) > 0.0 {
            clearances.push(NamedRadius {
                name: j.name.clone(),
                value: radius(at),
                unit: "m",
            });
        }
        at += j.dim;
    }
    NamedSources {
        tolerances,
        clearances,
    }
}

/// The point `w = (t, g)` of a model's sources by name: the joints, each toleranced
/// parameter, each joint with a clearance.
fn witness_of<M: Model<N>, const N: usize>(
    model: &M,
    sources: &Sources,
    w: &[f64],
) -> SourcesWitness {
    let mut parameters = Vec::new();
    let mut k = N;
    let radius = |i: usize| sources.radius.get(i).map_or(0.0, |r| r.f);
    let part = |a: usize, n: usize| w.get(a..a + n).map_or_else(Vec::new, <[f64]>::to_vec);
    for p in model.geometric_parameters() {
        let n = p.components.len();
        if (k..k + n).any(|i| radius(i) > 0.0) {
            parameters.push((p.name.clone(), part(k, n)));
        }
        k += n;
    }
    let mut clearances = Vec::new();
    for j in model.clearance_joints() {
        if radius(k) > 0.0 {
            clearances.push((j.name.clone(), part(k, j.dim)));
        }
        k += j.dim;
    }
    SourcesWitness {
        joints: part(0, N.min(w.len())),
        parameters,
        clearances,
    }
}

fn report_of<M: Model<N>, const N: usize>(
    model: &M,
    robot: &str,
    pose: &[Real; N],
    sources: &Sources,
    rep: SourceReport<N>,
    opts: &SourceOptions,
    start: Instant,
) -> SourcesReport {
    let named = named_of(model, sources);
    let tolerances: Vec<(String, f64)> = named
        .tolerances
        .into_iter()
        .map(|t| (t.name, t.value))
        .collect();
    let clearances: Vec<(String, f64)> = named
        .clearances
        .into_iter()
        .map(|t| (t.name, t.value))
        .collect();
    let to_measure = norm_to_measure;
    let measures: Vec<SourcesMeasure> = rep
        .bounds
        .iter()
        .map(|b| {
            let witness = b.witness.as_ref().map(|w| witness_of(model, sources, w));
            let breakdown = b.first_order.is_finite().then(|| {
                let fo = to_measure(&b.measure, b.first_order);
                Breakdown {
                    first_order: fo,
                    remainder: b.upper.map_or(f64::NAN, |u| u - fo),
                    shares: sources
                        .groups
                        .iter()
                        .zip(&b.shares)
                        .map(|(g, &s)| Share {
                            source: g.label.clone(),
                            first_order: to_measure(&b.measure, s),
                        })
                        .collect(),
                }
            });
            SourcesMeasure {
                key: b.measure.key(),
                unit: unit_of(&b.measure),
                lower: b.lower,
                upper: b.upper,
                status: b.status.as_str(),
                status_value: b.status,
                reason: b.reason.clone(),
                witness,
                breakdown,
                pieces: b.pieces,
            }
        })
        .collect();
    let status = if measures.iter().all(|m| m.status_value == Status::Certified) {
        Status::Certified
    } else if measures
        .iter()
        .any(|m| m.status_value == Status::NotCertified)
    {
        Status::NotCertified
    } else {
        Status::BudgetExhausted
    };
    SourcesReport {
        schema: SOURCES_SCHEMA,
        robot: robot.to_string(),
        pose: pose.iter().map(|p| p.f).collect(),
        eps: sources.radius[..N].iter().map(|r| r.f).collect(),
        tolerances,
        clearances,
        rel_tol: opts.rel_tol,
        branch_proved: rep.branch.is_ok(),
        branch_reason: rep.branch.err(),
        measures,
        status: status.as_str(),
        status_value: status,
        elapsed_s: start.elapsed().as_secs_f64(),
    }
}

impl Robot {
    /// The robot's model's set of sources for ε and a design's tolerances (`None`: the
    /// design's own, if any).
    pub fn sources(&self, eps: &[Real], tol: Option<&Tolerances>) -> Option<Sources> {
        let tol = tol.or_else(|| self.design().and_then(|d| d.tolerances.as_ref()));
        Some(match self.kinematics() {
            Kinematics::Rpr3(m) => sources_of(m, eps, tol),
            Kinematics::Rpr3Prismatic(m) => sources_of(m, eps, tol),
            Kinematics::Prr3(m) => sources_of(m, eps, tol),
            Kinematics::Rrr3(m) => sources_of(m, eps, tol),
            Kinematics::GoughStewart(m) => sources_of(m, eps, tol),
            Kinematics::Srrr3(m) => sources_of(m, eps, tol),
        })
    }

    /// The tolerances and clearances of `sources` by name (`None` for the families without
    /// tolerance support).
    pub fn named_sources(&self, sources: &Sources) -> Option<NamedSources> {
        Some(match self.kinematics() {
            Kinematics::Rpr3(m) => named_of(m, sources),
            Kinematics::Rpr3Prismatic(m) => named_of(m, sources),
            Kinematics::Prr3(m) => named_of(m, sources),
            Kinematics::Rrr3(m) => named_of(m, sources),
            Kinematics::GoughStewart(m) => named_of(m, sources),
            Kinematics::Srrr3(m) => named_of(m, sources),
        })
    }

    /// A point `w = (t, g)` of `sources` by name (`None` for the families without tolerance
    /// support), as in a certificate's witness.
    pub fn sources_witness(&self, sources: &Sources, w: &[f64]) -> Option<SourcesWitness> {
        Some(match self.kinematics() {
            Kinematics::Rpr3(m) => witness_of(m, sources, w),
            Kinematics::Rpr3Prismatic(m) => witness_of(m, sources, w),
            Kinematics::Prr3(m) => witness_of(m, sources, w),
            Kinematics::Rrr3(m) => witness_of(m, sources, w),
            Kinematics::GoughStewart(m) => witness_of(m, sources, w),
            Kinematics::Srrr3(m) => witness_of(m, sources, w),
        })
    }

    /// Certified bounds of each measure at `pose` over the set of sources `sources`
    /// ([`Robot::sources`], possibly scaled): the actuator box × the tolerance box × the
    /// clearance disks, with the breakdown per source.
    ///
    /// ```
    /// use robacc_verify::{Design, Real, Robot};
    /// use robacc_verify::solve::sources::SourceOptions;
    ///
    /// let text = include_str!("../../examples/designs/3rpr-tolerances.toml");
    /// let robot = Robot::from_design(Design::from_toml_str(text).unwrap()).unwrap();
    /// let d = |s: &str| Real::decimal(s).unwrap();
    /// let pose = [d("0.05"), d("-0.03"), d("10").scaled(Real::deg())];
    /// let sources = robot.sources(&robot.default_eps(), None).unwrap();
    /// let rep = robot.certify_sources(&pose, &sources, &SourceOptions::default()).unwrap();
    /// let pos = rep.measure("position").unwrap();
    /// assert_eq!(pos.status, "certified");
    /// assert!(pos.lower.unwrap() <= pos.upper.unwrap());
    /// ```
    ///
    /// `pose` has [`Robot::dof`] coordinates (else [`SourcesError::Invalid`]).
    pub fn certify_sources(
        &self,
        pose: &[Real],
        sources: &Sources,
        opts: &SourceOptions,
    ) -> Result<SourcesReport, SourcesError> {
        let start = Instant::now();
        macro_rules! run {
            ($m:expr, $n:literal) => {{
                let pose: &[Real; $n] = pose.try_into().map_err(|_| {
                    SourcesError::Invalid(format!(
                        "the pose has {} coordinates; robot {} has {}",
                        pose.len(),
                        self.name(),
                        $n
                    ))
                })?;
                let rep = certify_sources($m, pose, sources, opts)?;
                Ok(report_of($m, self.name(), pose, sources, rep, opts, start))
            }};
        }
        match self.kinematics() {
            Kinematics::Rpr3(m) => run!(m, 3),
            Kinematics::Rpr3Prismatic(m) => run!(m, 3),
            Kinematics::Prr3(m) => run!(m, 3),
            Kinematics::Rrr3(m) => run!(m, 3),
            Kinematics::GoughStewart(m) => run!(m, 6),
            Kinematics::Srrr3(m) => run!(m, 3),
        }
    }
}
