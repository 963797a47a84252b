//! Certified accuracy maps: the certificate of every measure at every node of a grid over a
//! workspace region (planar robots) or a Tilt-and-Torsion polar grid (spherical robots).
//!
//! [`run`] computes a map in memory; [`run_stored`] computes it chunk by chunk with a
//! [`ChunkStore`], such as the journal in a directory ([`crate::output::journal`]: finished
//! chunks of nodes are written as they complete, so an interrupted run leaves a valid partial
//! result that a resumed run completes without recomputing them); [`merge`] joins the shards
//! of a map ([`Shard`]) into the map the unsharded run gives. Reading and writing the files
//! and drawing the plots are separate steps ([`crate::output`]).
//!
//! Every node is certified by [`crate::certify::summary::certify_summary`] (the computations of
//! [`Robot::certify`] without its report) with the map's request at the node's pose,
//! which is the double written in the CSV (exactly that value, not a decimal near it): a
//! node's bounds are bit for bit the single-pose certificate of that pose. A node whose pose
//! is refused (unreachable, on a singularity) is recorded as refused, never as a bound.
//!
//! When the robot's design has tolerances or clearances (`[[tolerance]]`, `[[clearance]]`;
//! planar families), every node is certified over all the error sources instead, by
//! [`Robot::certify_sources`] with the spec's gaps (the bounds of `pose` over all sources at
//! that pose, bit for bit): the upper bound is proved by interval arithmetic over the
//! actuator box × the tolerance box × the clearance disks, the lower bound is the measure
//! verified at a point of that set. The map then records its sources
//! ([`Parameters::sources`]); it has no corner values and no direction diagnostic (both are
//! of the actuator box: [`MapSpec::parameters`] refuses `Method::Corners` and the
//! diagnostic), and a family without tolerance support is refused, never mapped without
//! them. A robot without its tables ([`Robot::with_tolerances`] `None`) gives the actuator
//! map as before.
//!
//! Determinism: nodes are numbered in a fixed order (layer, then row, then column); results
//! are collected in that order whatever the number of threads, and no timing enters the
//! output, so the files are byte-identical for any thread count, shard split or resume. The
//! one exception is the branch and bound's wall-time budget (`max_time`): a node that hits it
//! could end differently on a loaded machine; the box budget (`max_boxes`) normally binds
//! first.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::arith::scalar::Real;
use crate::certify::robots::Robot;
use crate::certify::sources::NamedSources;
use crate::certify::{Agreement, Method, Request};
use crate::model::PoseError;
use crate::sets::{Region, SetError};
use crate::solve::bnb::{Options, Status};
use crate::solve::problem::SetupError;
use crate::solve::sources::{SourceOptions, Sources, SourcesError};

/// Largest grid size (10,001² ≈ 10⁸ nodes per layer: a CSV of some 25 GB).
pub const MAX_GRID: usize = 10_001;

/// Number of nodes per journal chunk (the unit of incremental writing and of resuming).
pub const CHUNK: usize = 2048;

/// Why a map could not be made.
#[derive(Debug, thiserror::Error)]
pub enum MapError {
    /// A malformed region, grid, layer list or shard.
    #[error("{0}")]
    Spec(String),
    /// The region or grid does not fit the robot (planar region for a spherical robot...).
    #[error("{0}")]
    Robot(String),
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The failure.
        source: std::io::Error,
    },
    /// A file of a map or journal is not what this version writes.
    #[error("{path}: {message}")]
    Format {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// `resume` or `merge` found parameters that differ from the run's.
    #[error("{0}")]
    Mismatch(String),
    /// The run was interrupted; the finished chunks are in the journal.
    #[error("interrupted after {done} of {total} nodes; rerun with --resume to complete it")]
    Interrupted {
        /// Nodes finished (journaled).
        done: usize,
        /// Nodes of this shard.
        total: usize,
    },
    /// A thread pool could not be built.
    #[error("cannot start {0} threads")]
    Threads(usize),
}

impl From<SetError> for MapError {
    fn from(e: SetError) -> MapError {
        MapError::Spec(e.to_string())
    }
}

/// Serde helpers writing doubles as their shortest round-trip text (`"0.245"`), parsed back
/// by Rust's correctly rounded parser: parameters survive a file round trip bit for bit.
mod f64_text {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&format!("{x:?}"))
    }
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        let t = String::deserialize(d)?;
        t.parse().map_err(serde::de::Error::custom)
    }

    pub mod vec {
        use serde::{Deserialize, Deserializer, Serializer};

        pub fn serialize<S: Serializer>(x: &[f64], s: S) -> Result<S::Ok, S::Error> {
            s.collect_seq(x.iter().map(|v| format!("{v:?}")))
        }
        pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
            let t = Vec::<String>::deserialize(d)?;
            t.iter()
                .map(|s| s.parse().map_err(serde::de::Error::custom))
                .collect()
        }
    }
}

/// The grid's domain.
#[derive(Clone, Debug, PartialEq)]
pub enum Domain {
    /// Planar robots: an `n × n` grid over the region's bounding box, nodes inside the
    /// region, one layer per orientation `phi` (rad).
    Planar {
        /// The region.
        region: Region,
        /// Orientations (rad), one layer each.
        phi: Vec<f64>,
    },
    /// Spherical robots: a Tilt-and-Torsion polar grid, `theta_j = theta_max · j / (n − 1)`
    /// (`j = 0..n`) and `phi_i = 2π i / n` (`i = 0..n`; one node at `theta = 0`), one layer
    /// per torsion `sigma` (rad).
    Polar {
        /// Largest tilt θ (rad).
        theta_max: f64,
        /// Torsions σ (rad), one layer each.
        sigma: Vec<f64>,
    },
}

impl Domain {
    /// The layer values (rad).
    pub fn layers(&self) -> &[f64] {
        match self {
            Domain::Planar { phi, .. } => phi,
            Domain::Polar { sigma, .. } => sigma,
        }
    }
    /// The layer coordinate's name (`phi` or `sigma`).
    pub fn layer_name(&self) -> &'static str {
        match self {
            Domain::Planar { .. } => "phi",
            Domain::Polar { .. } => "sigma",
        }
    }
}

/// The domain as stored (floats as round-trip text).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case")]
enum DomainRecord {
    Planar {
        region: String,
        #[serde(with = "f64_text::vec")]
        phi_rad: Vec<f64>,
    },
    Polar {
        #[serde(with = "f64_text")]
        theta_max_rad: f64,
        #[serde(with = "f64_text::vec")]
        sigma_rad: Vec<f64>,
    },
}

/// What to map.
#[derive(Clone, Debug)]
pub struct MapSpec {
    /// Where the nodes are.
    pub domain: Domain,
    /// Nodes per side (planar) or per polar coordinate; 2 to [`MAX_GRID`].
    pub grid: usize,
    /// Input error bound per joint (exact values).
    pub eps: [Real; 3],
    /// Branch-and-bound options (`direction_diagnostic` asks for the direction diagnostic).
    pub options: Options,
    /// Which computations run at each node.
    pub method: Method,
    /// The command that reproduces the map (recorded in `map.json`; without `--out`,
    /// `--shard`, `--threads`).
    pub command: String,
}

/// The run's parameters as recorded in the journal and in `map.json` (SI; doubles as
/// round-trip text).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Parameters {
    /// Robot name.
    pub robot: String,
    /// Working mode, for robots that have several.
    pub working_mode: Option<String>,
    /// Pose coordinate names.
    pub pose_labels: Vec<String>,
    /// Measure keys, in CSV order.
    pub measures: Vec<String>,
    /// SI unit of each measure (`m` or `rad`).
    pub measure_units: Vec<String>,
    #[serde(rename = "domain")]
    domain_record: DomainRecord,
    /// Grid size.
    pub grid: usize,
    /// ε per joint (the double nearest the exact value).
    #[serde(with = "f64_text::vec")]
    pub eps: Vec<f64>,
    /// Relative tolerance.
    #[serde(with = "f64_text")]
    pub rel_tol: f64,
    /// Absolute tolerance.
    #[serde(with = "f64_text")]
    pub abs_tol: f64,
    /// Box budget per measure.
    pub max_boxes: usize,
    /// Time budget per measure (s).
    #[serde(with = "f64_text")]
    pub max_time_s: f64,
    /// Whether the direction diagnostic was computed.
    pub direction: bool,
    /// Method (`corners`, `certify`, `both`; over all sources always `certify`).
    pub method: String,
    /// The reproducing command.
    pub command: String,
    /// The error sources beyond the actuator box, when the robot's design has tolerances or
    /// clearances (then every node is certified over all of them); absent: the actuator box
    /// alone (the file is then as before the sources existed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sources: Option<SourcesRecord>,
}

/// One named radius of the sources, as stored.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct RadiusRecord {
    /// The component (`leg.1.base.x`) or the joint (`leg.3.platform`).
    pub name: String,
    /// The radius (SI; round-trip text).
    #[serde(with = "f64_text")]
    pub value: f64,
    /// `m` or `rad`.
    pub unit: String,
}

/// Which error sources every node of a map is certified over, beyond the actuator box
/// ([`Parameters::sources`]).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct SourcesRecord {
    /// Always `actuators, tolerances, clearances`: the node bounds are over the actuator box ×
    /// the tolerance box × the clearance disks.
    pub included: String,
    /// Every toleranced component of a geometric parameter and its tolerance.
    pub tolerances: Vec<RadiusRecord>,
    /// Every joint with a clearance and its radius.
    pub clearances: Vec<RadiusRecord>,
    /// The branch-and-bound budget of the certificate over all sources (pieces per measure
    /// and node; `max_boxes` and `max_time` are the actuator-only certificate's).
    pub max_pieces: usize,
}

impl SourcesRecord {
    /// The record of a set of named sources.
    fn of(named: &NamedSources, max_pieces: usize) -> SourcesRecord {
        let rec = |v: &[crate::certify::sources::NamedRadius]| {
            v.iter()
                .map(|r| RadiusRecord {
                    name: r.name.clone(),
                    value: r.value,
                    unit: r.unit.to_string(),
                })
                .collect()
        };
        SourcesRecord {
            included: "actuators, tolerances, clearances".into(),
            tolerances: rec(&named.tolerances),
            clearances: rec(&named.clearances),
            max_pieces,
        }
    }
}

impl Parameters {
    /// The domain.
    pub fn domain(&self) -> Result<Domain, MapError> {
        Ok(match &self.domain_record {
            DomainRecord::Planar { region, phi_rad } => Domain::Planar {
                region: Region::parse(region)?,
                phi: phi_rad.clone(),
            },
            DomainRecord::Polar {
                theta_max_rad,
                sigma_rad,
            } => Domain::Polar {
                theta_max: *theta_max_rad,
                sigma: sigma_rad.clone(),
            },
        })
    }
}

/// The spelling of a method in files.
pub(crate) fn method_str(m: Method) -> &'static str {
    match m {
        Method::Corners => "corners",
        Method::Certify => "certify",
        Method::Both => "both",
    }
}

/// The measures of a robot: keys and SI units (planar: position, orientation; spherical:
/// tilt, torsion).
fn measures_of(robot: &Robot) -> (Vec<&'static str>, Vec<&'static str>) {
    if robot.pose_is_angle()[0] {
        (vec!["tilt", "torsion"], vec!["rad", "rad"])
    } else {
        (vec!["position", "orientation"], vec!["m", "rad"])
    }
}

impl MapSpec {
    /// Checks the spec against the robot and records its parameters.
    pub fn parameters(&self, robot: &Robot) -> Result<Parameters, MapError> {
        if self.grid < 2 {
            return Err(MapError::Spec("--grid must be at least 2".into()));
        }
        if self.grid > MAX_GRID {
            return Err(MapError::Spec(format!("--grid must be at most {MAX_GRID}")));
        }
        if robot.dof() != 3 {
            return Err(MapError::Robot(format!(
                "robot {} has {} degrees of freedom: maps are for the planar and spherical \
                 (3-DOF) families",
                robot.name(),
                robot.dof()
            )));
        }
        let angles = robot.pose_is_angle();
        let domain_record = match &self.domain {
            Domain::Planar { region, phi } => {
                if angles != [false, false, true] {
                    return Err(MapError::Robot(format!(
                        "robot {} is not planar (x, y, phi): use --sigma and --theta-max",
                        robot.name()
                    )));
                }
                DomainRecord::Planar {
                    region: region.text(),
                    phi_rad: phi.clone(),
                }
            }
            Domain::Polar { theta_max, sigma } => {
                if angles != [true, true, true] {
                    return Err(MapError::Robot(format!(
                        "robot {} is not spherical: use --region and --phi",
                        robot.name()
                    )));
                }
                if !(*theta_max > 0.0 && theta_max.is_finite()) {
                    return Err(MapError::Spec("--theta-max must be positive".into()));
                }
                DomainRecord::Polar {
                    theta_max_rad: *theta_max,
                    sigma_rad: sigma.clone(),
                }
            }
        };
        let layers = self.domain.layers();
        if layers.is_empty() || layers.iter().any(|v| !v.is_finite()) {
            return Err(MapError::Spec(format!(
                "--{} needs at least one finite value",
                self.domain.layer_name()
            )));
        }
        let (measures, units) = measures_of(robot);
        let sources = self
            .sources(robot)?
            .map(|(_, opts, named)| SourcesRecord::of(&named, opts.max_pieces));
        Ok(Parameters {
            robot: robot.name().to_string(),
            working_mode: robot.working_mode(),
            pose_labels: robot.pose_labels().iter().map(|s| s.to_string()).collect(),
            measures: measures.iter().map(|s| s.to_string()).collect(),
            measure_units: units.iter().map(|s| s.to_string()).collect(),
            domain_record,
            grid: self.grid,
            eps: self.eps.iter().map(|e| e.f).collect(),
            rel_tol: self.options.rel_tol,
            abs_tol: self.options.abs_tol,
            max_boxes: self.options.max_boxes,
            max_time_s: self.options.max_time.as_secs_f64(),
            direction: self.options.direction_diagnostic,
            // Over all sources a node is certified, never by the corner method.
            method: if sources.is_some() {
                method_str(Method::Certify)
            } else {
                method_str(self.method)
            }
            .to_string(),
            command: self.command.clone(),
            sources,
        })
    }

    /// The sources every node is certified over when the robot's design has tolerances or
    /// clearances (`None`: the actuator box alone), with the options of their certificate
    /// (the spec's gaps, [`SourceOptions`]' default budget) and their names.
    fn sources(
        &self,
        robot: &Robot,
    ) -> Result<Option<(Sources, SourceOptions, NamedSources)>, MapError> {
        let any = robot.has_tolerances();
        if !any {
            return Ok(None);
        }
        let Some((sources, named)) = robot
            .sources(&self.eps, None)
            .and_then(|s| robot.named_sources(&s).map(|n| (s, n)))
        else {
            return Err(MapError::Robot(format!(
                "the design's [[tolerance]] and [[clearance]] tables are not supported for the \
                 {} family yet: a map without them would not be the design's accuracy (the \
                 command line's --no-tolerances maps the actuator errors alone)",
                robot.family()
            )));
        };
        if self.method == Method::Corners {
            return Err(MapError::Spec(
                "--method corners: the corner method is for the actuator box alone; over the \
                 design's tolerances and clearances every node is certified (--method certify \
                 or both), or give --no-tolerances for the actuators' corner map"
                    .into(),
            ));
        }
        if self.options.direction_diagnostic {
            return Err(MapError::Spec(
                "--direction: the direction diagnostic is for the actuator box alone; give \
                 --no-tolerances for it, or map the design's tolerances without it"
                    .into(),
            ));
        }
        let opts = SourceOptions {
            rel_tol: self.options.rel_tol,
            abs_tol: self.options.abs_tol,
            ..SourceOptions::default()
        };
        Ok(Some((sources, opts, named)))
    }
}

/// A deterministic part of a map: the nodes whose number `i` has `i mod n == k − 1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// This part, 1-based.
    pub k: usize,
    /// Number of parts.
    pub n: usize,
}

impl Default for Shard {
    fn default() -> Shard {
        Shard { k: 1, n: 1 }
    }
}

impl Shard {
    /// Parses `K/N` with `1 <= K <= N`.
    pub fn parse(text: &str) -> Result<Shard, MapError> {
        let bad = || MapError::Spec(format!("--shard {text:?}: expected K/N with 1 <= K <= N"));
        let (k, n) = text.trim().split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        if k == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard { k, n })
    }
    /// Whether node `index` is in this shard.
    pub fn has(&self, index: usize) -> bool {
        index % self.n == self.k - 1
    }
    /// `K/N`.
    pub fn text(&self) -> String {
        format!("{}/{}", self.k, self.n)
    }
}

/// A grid node.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Node {
    /// Number of the node in the whole map (fixed order: layer, row, column).
    pub index: usize,
    /// Layer (index into the `phi` or `sigma` list).
    pub layer: usize,
    /// Column: x index (planar) or phi index (polar).
    pub i: usize,
    /// Row: y index (planar) or theta index (polar).
    pub j: usize,
    /// The pose certified (SI, exactly these doubles).
    pub pose: [f64; 3],
}

/// Grid coordinate `k` of `n` between `a` and `b` (exact at both ends, symmetric).
fn lerp(a: f64, b: f64, k: usize, n: usize) -> f64 {
    let m = (n - 1) as f64;
    (a * (m - k as f64) + b * k as f64) / m
}

/// All nodes of a domain, in map order.
pub fn nodes(domain: &Domain, grid: usize) -> Vec<Node> {
    let mut out = Vec::new();
    let n = grid.max(2);
    match domain {
        Domain::Planar { region, phi } => {
            let (lo, hi) = region.bbox();
            for (layer, &ph) in phi.iter().enumerate() {
                for j in 0..n {
                    let y = lerp(lo[1], hi[1], j, n);
                    for i in 0..n {
                        let x = lerp(lo[0], hi[0], i, n);
                        if region.contains(x, y) {
                            out.push(Node {
                                index: out.len(),
                                layer,
                                i,
                                j,
                                pose: [x, y, ph],
                            });
                        }
                    }
                }
            }
        }
        Domain::Polar { theta_max, sigma } => {
            for (layer, &s) in sigma.iter().enumerate() {
                for j in 0..n {
                    let theta = lerp(0.0, *theta_max, j, n);
                    for i in 0..n {
                        if j == 0 && i > 0 {
                            break;
                        }
                        let phi = std::f64::consts::TAU * (i as f64) / (n as f64);
                        out.push(Node {
                            index: out.len(),
                            layer,
                            i,
                            j,
                            pose: [phi, theta, s],
                        });
                    }
                }
            }
        }
    }
    out
}

/// Why a node's pose was refused (no certificate attempted).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Refusal {
    /// The pose is out of reach (no inverse kinematics in the working mode).
    Unreachable,
    /// The pose is, or may be within rounding, on a singularity.
    Singular,
    /// A pose coordinate is not finite.
    NotFinite,
    /// ε is not usable.
    Eps,
}

impl Refusal {
    /// The CSV spelling.
    pub fn as_str(&self) -> &'static str {
        match self {
            Refusal::Unreachable => "unreachable",
            Refusal::Singular => "singular",
            Refusal::NotFinite => "not_finite",
            Refusal::Eps => "eps",
        }
    }
    /// Parses the CSV spelling.
    pub fn parse(s: &str) -> Option<Refusal> {
        [
            Refusal::Unreachable,
            Refusal::Singular,
            Refusal::NotFinite,
            Refusal::Eps,
        ]
        .into_iter()
        .find(|r| r.as_str() == s)
    }
}

/// The certificate of one measure at one node (what the CSV holds).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeasureCell {
    /// Guaranteed lower bound of the maximum (SI), when computed.
    pub lower: Option<f64>,
    /// Guaranteed upper bound of the maximum (SI), when proved.
    pub upper: Option<f64>,
    /// Status of the bound.
    pub status: Status,
    /// Fast-path verdict (`None` over all sources: no corner method there).
    pub verdict: Option<Agreement>,
    /// The float corner maximum (the papers' method; an estimate, not a bound; `None` over
    /// all sources).
    pub corner: Option<f64>,
    /// Direction diagnostic: the largest over the joints of the certified upper bound of the
    /// variation of the direction of `∂X/∂q_k` (deg); infinite when some joint has none;
    /// `None` when not computed.
    pub direction_deg: Option<f64>,
}

impl MeasureCell {
    /// The value drawn on a map: the certified upper bound, when it is proved (certified or
    /// budget exhausted).
    pub fn plotted(&self) -> Option<f64> {
        match self.status {
            Status::NotCertified => None,
            _ => self.upper,
        }
    }
}

/// The result at one node.
#[derive(Clone, Debug, PartialEq)]
pub struct NodeResult {
    /// The node.
    pub node: Node,
    /// Why the pose was refused, if it was.
    pub refused: Option<Refusal>,
    /// Whether the solution branch was proved (false when refused).
    pub branch_proved: bool,
    /// One per measure, in [`Parameters::measures`] order (empty when refused).
    pub measures: Vec<MeasureCell>,
}

/// The refusal a setup error stands for.
fn refusal_of(e: &SetupError) -> Result<Refusal, MapError> {
    Ok(match e {
        SetupError::Pose(PoseError::Unreachable(_)) => Refusal::Unreachable,
        SetupError::Pose(PoseError::Singular(_)) => Refusal::Singular,
        SetupError::Pose(PoseError::NotFinite { .. }) => Refusal::NotFinite,
        SetupError::Eps { .. } => Refusal::Eps,
        SetupError::Dof { .. } => return Err(MapError::Robot(e.to_string())),
    })
}

/// How the nodes of a map are certified.
pub(crate) enum Certifier {
    /// The actuator box alone ([`crate::certify::summary::certify_summary`]).
    Actuators,
    /// Every source of the design ([`Robot::certify_sources`]).
    Sources(Sources, SourceOptions),
}

impl Certifier {
    /// The certifier of a map of `robot` (checked by [`MapSpec::parameters`]).
    pub(crate) fn of(robot: &Robot, spec: &MapSpec) -> Result<Certifier, MapError> {
        Ok(match spec.sources(robot)? {
            Some((s, o, _)) => Certifier::Sources(s, o),
            None => Certifier::Actuators,
        })
    }
}

/// Certifies one node: the lean certificate of [`crate::certify::summary::certify_summary`] (the
/// bounds, statuses and verdicts of [`Robot::certify`] bit for bit, without its report), or
/// over all sources the certificate of [`Robot::certify_sources`] (its bounds and statuses bit
/// for bit).
pub(crate) fn certify_node(
    robot: &Robot,
    spec: &MapSpec,
    certifier: &Certifier,
    measures: &[String],
    node: Node,
) -> Result<NodeResult, MapError> {
    use crate::certify::robots::Kinematics;
    use crate::certify::summary::certify_summary;
    let refused = |r| NodeResult {
        node,
        refused: Some(r),
        branch_proved: false,
        measures: Vec::new(),
    };
    let no_measure =
        |k: &str| MapError::Robot(format!("robot {} has no measure {k}", robot.name()));
    if let Certifier::Sources(sources, opts) = certifier {
        let pose = node.pose.map(Real::from_f64);
        return Ok(match robot.certify_sources(&pose, sources, opts) {
            Err(SourcesError::Setup(e)) => refused(refusal_of(&e)?),
            Err(SourcesError::Invalid(m)) => return Err(MapError::Robot(m)),
            Ok(rep) => {
                let mut cells = Vec::with_capacity(measures.len());
                for k in measures {
                    let c = rep.measure(k).ok_or_else(|| no_measure(k))?;
                    cells.push(MeasureCell {
                        lower: c.lower,
                        upper: c.upper,
                        status: c.status_value,
                        verdict: None,
                        corner: None,
                        direction_deg: None,
                    });
                }
                NodeResult {
                    node,
                    refused: None,
                    branch_proved: rep.branch_proved,
                    measures: cells,
                }
            }
        });
    }
    let req = Request {
        pose: node.pose.map(Real::from_f64),
        eps: spec.eps,
        options: spec.options.clone(),
        method: spec.method,
        edges: None,
    };
    let summary = match robot.kinematics() {
        Kinematics::Rpr3(m) => certify_summary(m, &req),
        Kinematics::Rpr3Prismatic(m) => certify_summary(m, &req),
        Kinematics::Prr3(m) => certify_summary(m, &req),
        Kinematics::Rrr3(m) => certify_summary(m, &req),
        Kinematics::Srrr3(m) => certify_summary(m, &req),
        Kinematics::GoughStewart(_) => Err(SetupError::Dof {
            robot: robot.name().to_string(),
            dof: robot.dof(),
            found: 3,
        }),
    };
    Ok(match summary {
        Err(e) => refused(refusal_of(&e)?),
        Ok(s) => {
            let mut cells = Vec::with_capacity(measures.len());
            for k in measures {
                let c = s.measure(k).ok_or_else(|| no_measure(k))?;
                cells.push(MeasureCell {
                    lower: c.lower,
                    upper: c.upper,
                    status: c.status,
                    verdict: Some(c.verdict),
                    corner: c.corner,
                    direction_deg: c.direction_deg,
                });
            }
            NodeResult {
                node,
                refused: None,
                branch_proved: s.branch_proved,
                measures: cells,
            }
        }
    })
}

/// A map: its parameters and the results at its nodes, in node order.
#[derive(Clone, Debug)]
pub struct Map {
    /// The parameters.
    pub params: Parameters,
    /// The shard these nodes are (the whole map: `1/1`).
    pub shard: Shard,
    /// Number of nodes of the whole map (all shards).
    pub total_nodes: usize,
    /// The results of this shard's nodes, in node order.
    pub nodes: Vec<NodeResult>,
}

/// Progress of a run.
#[derive(Clone, Copy, Debug)]
pub struct Progress {
    /// Nodes finished (including those resumed from the journal).
    pub done: usize,
    /// Nodes of this shard.
    pub total: usize,
}

/// How to run a map.
#[derive(Clone, Copy, Default)]
pub struct RunOptions<'a> {
    /// Worker threads (`None`: all cores).
    pub threads: Option<usize>,
    /// Which part of the nodes to compute.
    pub shard: Shard,
    /// Set to stop after the chunk in progress ([`MapError::Interrupted`]).
    pub cancel: Option<&'a AtomicBool>,
    /// Called after each chunk.
    pub progress: Option<&'a (dyn Fn(Progress) + Sync)>,
}

fn pool(threads: Option<usize>) -> Result<rayon::ThreadPool, MapError> {
    let n = threads.unwrap_or(0);
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .map_err(|_| MapError::Threads(n))
}

fn compute_chunk(
    robot: &Robot,
    spec: &MapSpec,
    certifier: &Certifier,
    measures: &[String],
    chunk: &[Node],
) -> Result<Vec<NodeResult>, MapError> {
    chunk
        .par_iter()
        .map(|n| certify_node(robot, spec, certifier, measures, *n))
        .collect()
}

/// Where a run keeps its finished chunks and finds them again: the map's journal in a
/// directory is one ([`crate::output::journal::Journal`]); [`run`] keeps none.
pub trait ChunkStore: Send {
    /// The stored results of chunk `c` when they hold exactly the nodes `expect` (with
    /// `n_measures` measures each); `None` to compute the chunk.
    fn stored(&mut self, c: usize, expect: &[Node], n_measures: usize) -> Option<Vec<NodeResult>>;
    /// Keeps the results of chunk `c` once computed.
    fn store(&mut self, c: usize, rows: &[NodeResult], n_measures: usize) -> Result<(), MapError>;
}

/// The store of a run in memory: keeps nothing.
struct NoStore;

impl ChunkStore for NoStore {
    fn stored(&mut self, _: usize, _: &[Node], _: usize) -> Option<Vec<NodeResult>> {
        None
    }
    fn store(&mut self, _: usize, _: &[NodeResult], _: usize) -> Result<(), MapError> {
        Ok(())
    }
}

/// Computes a map (this shard's nodes) in memory.
///
/// ```
/// use robacc_verify::sets::Region;
/// use robacc_verify::study::map::{run, Domain, MapSpec, RunOptions};
/// use robacc_verify::{Method, Options, Robot};
///
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let robot = Robot::by_name("3rpr", None)?;
/// let spec = MapSpec {
///     // 11 × 11 nodes over the disk r ≤ 0.2 m (spacing 4 cm), one layer, φ = 0.
///     domain: Domain::Planar { region: Region::parse("disk:0.2")?, phi: vec![0.0] },
///     grid: 11,
///     eps: robot.default_eps_n().ok_or("three joints")?,
///     options: Options { direction_diagnostic: false, ..Options::default() },
///     method: Method::Both,
///     command: String::new(),
/// };
/// let map = run(&robot, &spec, &RunOptions { threads: Some(1), ..Default::default() })?;
/// assert!(map.all_certified());
/// let position = &map.summary()[0];
/// assert_eq!(position.measure, "position");
/// assert_eq!(position.nodes, map.nodes.len());
/// assert_eq!(position.certified, position.nodes);
/// // The largest certified node value (not a bound between nodes): 320.0006 µm at the node
/// // (0, −0.2 m), as `pose --robot 3rpr --pose 0,-0.2,0` certifies.
/// let max = position.upper_max.ok_or("a certified node")?;
/// assert!((320.0005e-6..320.0006e-6).contains(&max), "{max}");
/// let [x, y, _] = position.upper_max_pose.ok_or("its pose")?;
/// assert!(x.abs() < 1e-12 && (y + 0.2).abs() < 1e-12);
/// # Ok(())
/// # }
/// ```
pub fn run(robot: &Robot, spec: &MapSpec, opts: &RunOptions) -> Result<Map, MapError> {
    run_stored(robot, spec, opts, &mut NoStore)
}

/// Computes a map (this shard's nodes) chunk by chunk ([`CHUNK`] nodes): a chunk the store
/// holds is taken from it, every other one is computed and handed to the store at once (so
/// that an interrupted or killed run leaves its finished chunks).
pub fn run_stored(
    robot: &Robot,
    spec: &MapSpec,
    opts: &RunOptions,
    store: &mut dyn ChunkStore,
) -> Result<Map, MapError> {
    let params = spec.parameters(robot)?;
    let certifier = Certifier::of(robot, spec)?;
    let all = nodes(&spec.domain, spec.grid);
    let total_nodes = all.len();
    let mine: Vec<Node> = all
        .into_iter()
        .filter(|n| opts.shard.has(n.index))
        .collect();
    let nm = params.measures.len();
    let pool = pool(opts.threads)?;
    let mut out = Vec::with_capacity(mine.len());
    for (c, chunk) in mine.chunks(CHUNK).enumerate() {
        if let Some(rows) = store.stored(c, chunk, nm) {
            out.extend(rows);
        } else {
            if opts.cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
                return Err(MapError::Interrupted {
                    done: out.len(),
                    total: mine.len(),
                });
            }
            let rows =
                pool.install(|| compute_chunk(robot, spec, &certifier, &params.measures, chunk))?;
            pool.install(|| store.store(c, &rows, nm))?;
            out.extend(rows);
        }
        if let Some(p) = opts.progress {
            p(Progress {
                done: out.len(),
                total: mine.len(),
            });
        }
    }
    Ok(Map {
        params,
        shard: opts.shard,
        total_nodes,
        nodes: out,
    })
}

/// Joins the shards of one map into the whole map (every shard `1/N..N/N` exactly once,
/// with the same parameters).
pub fn merge(parts: Vec<Map>) -> Result<Map, MapError> {
    let first = parts
        .first()
        .ok_or_else(|| MapError::Mismatch("merge: no map given".into()))?;
    let n = first.shard.n;
    let params = first.params.clone();
    let total = first.total_nodes;
    let mut seen = vec![false; n];
    for p in &parts {
        if p.params != params {
            return Err(MapError::Mismatch(
                "merge: the maps have different parameters".into(),
            ));
        }
        if p.shard.n != n || p.total_nodes != total {
            return Err(MapError::Mismatch(format!(
                "merge: shard {} does not belong to a split in {n}",
                p.shard.text()
            )));
        }
        if std::mem::replace(&mut seen[p.shard.k - 1], true) {
            return Err(MapError::Mismatch(format!(
                "merge: shard {} given twice",
                p.shard.text()
            )));
        }
    }
    if let Some(k) = seen.iter().position(|s| !s) {
        return Err(MapError::Mismatch(format!(
            "merge: shard {}/{n} missing",
            k + 1
        )));
    }
    let mut nodes: Vec<NodeResult> = parts.into_iter().flat_map(|p| p.nodes).collect();
    nodes.sort_by_key(|r| r.node.index);
    let expect = crate::study::map::nodes(&params.domain()?, params.grid);
    if nodes.len() != expect.len()
        || nodes
            .iter()
            .zip(&expect)
            .any(|(r, e)| r.node.index != e.index || r.node.pose != e.pose)
    {
        return Err(MapError::Mismatch(
            "merge: the shards do not hold exactly the map's nodes (an unfinished shard?)".into(),
        ));
    }
    Ok(Map {
        params,
        shard: Shard::default(),
        total_nodes: total,
        nodes,
    })
}

/// Summary of one measure on one layer.
#[derive(Clone, Debug, Serialize)]
pub struct LayerSummary {
    /// Measure key.
    pub measure: String,
    /// Layer value (rad).
    pub layer_rad: f64,
    /// Nodes of the layer in this map.
    pub nodes: usize,
    /// Nodes refused (unreachable, singular...).
    pub refused: usize,
    /// Nodes with status certified.
    pub certified: usize,
    /// Nodes whose bounds are proved but not to the tolerance.
    pub budget_exhausted: usize,
    /// Nodes computed but not certified.
    pub not_certified: usize,
    /// `certified / nodes`.
    pub certified_share: f64,
    /// Smallest certified upper bound (SI).
    pub upper_min: Option<f64>,
    /// Largest certified upper bound (SI): the layer's worst case is at most this, over the
    /// nodes with a proved bound.
    pub upper_max: Option<f64>,
    /// The pose (SI) of `upper_max`.
    pub upper_max_pose: Option<[f64; 3]>,
    /// Largest guaranteed lower bound (SI).
    pub lower_max: Option<f64>,
    /// Nodes per fast-path verdict.
    pub corners_exact: usize,
    /// See [`Agreement::CornersAgree`].
    pub corners_agree: usize,
    /// See [`Agreement::CornersUnderestimate`].
    pub corners_underestimate: usize,
    /// See [`Agreement::Unverified`].
    pub unverified: usize,
    /// See [`Agreement::Undecided`].
    pub undecided: usize,
    /// Largest direction diagnostic (deg), when computed.
    pub direction_max_deg: Option<f64>,
}

impl Map {
    /// Per measure and layer: counts and extremes.
    pub fn summary(&self) -> Vec<LayerSummary> {
        let layers = self
            .params
            .domain()
            .map(|d| d.layers().to_vec())
            .unwrap_or_default();
        let mut out = Vec::new();
        for (mi, key) in self.params.measures.iter().enumerate() {
            for (li, &lv) in layers.iter().enumerate() {
                let mut s = LayerSummary {
                    measure: key.clone(),
                    layer_rad: lv,
                    nodes: 0,
                    refused: 0,
                    certified: 0,
                    budget_exhausted: 0,
                    not_certified: 0,
                    certified_share: 0.0,
                    upper_min: None,
                    upper_max: None,
                    upper_max_pose: None,
                    lower_max: None,
                    corners_exact: 0,
                    corners_agree: 0,
                    corners_underestimate: 0,
                    unverified: 0,
                    undecided: 0,
                    direction_max_deg: None,
                };
                for r in self.nodes.iter().filter(|r| r.node.layer == li) {
                    s.nodes += 1;
                    let Some(c) = r.measures.get(mi) else {
                        s.refused += 1;
                        continue;
                    };
                    match c.status {
                        Status::Certified => s.certified += 1,
                        Status::BudgetExhausted => s.budget_exhausted += 1,
                        Status::NotCertified => s.not_certified += 1,
                    }
                    match c.verdict {
                        Some(Agreement::CornersExact) => s.corners_exact += 1,
                        Some(Agreement::CornersAgree) => s.corners_agree += 1,
                        Some(Agreement::CornersUnderestimate) => s.corners_underestimate += 1,
                        Some(Agreement::Unverified) => s.unverified += 1,
                        Some(Agreement::Undecided) => s.undecided += 1,
                        None => {}
                    }
                    if let Some(u) = c.plotted() {
                        s.upper_min = Some(s.upper_min.map_or(u, |m| m.min(u)));
                        if s.upper_max.is_none_or(|m| u > m) {
                            s.upper_max = Some(u);
                            s.upper_max_pose = Some(r.node.pose);
                        }
                    }
                    if let Some(l) = c.lower.filter(|_| c.status != Status::NotCertified) {
                        s.lower_max = Some(s.lower_max.map_or(l, |m| m.max(l)));
                    }
                    if let Some(d) = c.direction_deg {
                        s.direction_max_deg = Some(s.direction_max_deg.map_or(d, |m| m.max(d)));
                    }
                }
                s.certified_share = if s.nodes > 0 {
                    s.certified as f64 / s.nodes as f64
                } else {
                    0.0
                };
                out.push(s);
            }
        }
        out
    }

    /// Whether every node of the map is certified in every measure.
    pub fn all_certified(&self) -> bool {
        self.nodes.iter().all(|r| {
            r.refused.is_none() && r.measures.iter().all(|c| c.status == Status::Certified)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regions_parse_and_round_trip() {
        let d = Region::parse("disk:245mm").unwrap();
        assert_eq!(
            d,
            Region::Disk {
                r: Real::decimal("0.245").unwrap(),
                cx: Real::from_f64(0.0),
                cy: Real::from_f64(0.0)
            }
        );
        for t in [
            "disk:0.1@0.02,-0.03",
            "box:-0.1,0.2,-0.05,0.05",
            "polygon:0,0.3;-0.26,-0.15;0.26,-0.15",
        ] {
            let r = Region::parse(t).unwrap();
            assert_eq!(Region::parse(&r.text()).unwrap(), r, "{t}");
        }
        for bad in [
            "disk:-1",
            "disk:0",
            "box:1,0,0,1",
            "polygon:0,0;1,1",
            "circle:1",
            "disk",
            "disk:1@2",
            "box:0,1,0",
            "disk:nan",
        ] {
            assert!(Region::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn polygon_membership() {
        // The unit square as a polygon agrees with the box on a dense grid.
        let sq = Region::parse("polygon:0,0;1,0;1,1;0,1").unwrap();
        let bx = Region::parse("box:0,1,0,1").unwrap();
        for a in -5..=25 {
            for b in -5..=25 {
                let (x, y) = (a as f64 / 20.0, b as f64 / 20.0);
                assert_eq!(sq.contains(x, y), bx.contains(x, y), "({x}, {y})");
            }
        }
        // A triangle: the centroid is in, a point past a vertex is out.
        let t = Region::parse("polygon:0,0.3;-0.26,-0.15;0.26,-0.15").unwrap();
        assert!(t.contains(0.0, 0.0));
        assert!(!t.contains(0.0, 0.31));
        assert!(!t.contains(0.2, 0.2));
    }

    #[test]
    fn disk_grid_counts_nodes_inside() {
        // 11 × 11 grid over [-1, 1]²: nodes at multiples of 0.2; inside the unit disk are the
        // integer points (a, b) with a² + b² <= 25: 81 of them (counted independently).
        let d = Domain::Planar {
            region: Region::parse("disk:1").unwrap(),
            phi: vec![0.0, 0.1],
        };
        let n = nodes(&d, 11);
        let mut count = 0;
        for a in -5i32..=5 {
            for b in -5i32..=5 {
                if a * a + b * b <= 25 {
                    count += 1;
                }
            }
        }
        assert_eq!(count, 81);
        assert_eq!(n.len(), 2 * count);
        assert!(n.iter().enumerate().all(|(k, v)| v.index == k));
        assert_eq!(n[count].layer, 1);
        // Symmetric and exact: the centre node is (0, 0).
        assert!(n.iter().any(|v| v.pose == [0.0, 0.0, 0.0]));
    }

    #[test]
    fn polar_grid_has_one_centre_node() {
        let d = Domain::Polar {
            theta_max: 1.0,
            sigma: vec![0.5],
        };
        let n = nodes(&d, 4);
        assert_eq!(n.len(), 1 + 3 * 4);
        assert_eq!(n[0].pose, [0.0, 0.0, 0.5]);
        assert_eq!(n.last().unwrap().pose[1], 1.0);
    }

    /// A map of a robot whose design has tolerances is over all sources or refused: never
    /// the actuator box alone under the design's name.
    #[test]
    fn tolerances_are_mapped_or_refused() {
        use crate::design::Tolerances;
        let spec = |domain: Domain| MapSpec {
            domain,
            grid: 3,
            eps: [Real::from_f64(1e-4); 3],
            options: Options {
                direction_diagnostic: false,
                ..Options::default()
            },
            method: Method::Both,
            command: String::new(),
        };
        let planar = || Domain::Planar {
            region: Region::parse("disk:0.05").unwrap(),
            phi: vec![0.0],
        };
        // The spherical family: its axis and link-angle tolerances are recorded.
        let base = Robot::by_name("agile-eye", None).unwrap();
        let (params, joints) =
            crate::design::tolerance::source_lists(&base.design().unwrap().geometry);
        assert!(joints.is_empty());
        let n: usize = params.iter().map(|p| p.components.len()).sum();
        assert_eq!(n, 18);
        let eye = base.with_tolerances(Some(Tolerances {
            within: vec![Real::from_f64(1e-4); n],
            params,
            clearance: Vec::new(),
            joints,
        }));
        let polar = Domain::Polar {
            theta_max: 0.3,
            sigma: vec![0.0],
        };
        let rec = spec(polar.clone())
            .parameters(&eye)
            .unwrap()
            .sources
            .unwrap();
        assert_eq!(rec.tolerances.len(), 18);
        assert!(rec.clearances.is_empty());
        let without = eye.with_tolerances(None);
        assert!(spec(polar).parameters(&without).unwrap().sources.is_none());
        // The 3-RPR: recorded; the corner method and the direction diagnostic refused.
        let rpr = Robot::by_name("3rpr", None).unwrap();
        let (params, joints) =
            crate::design::tolerance::source_lists(&rpr.design().unwrap().geometry);
        let n: usize = params.iter().map(|p| p.components.len()).sum();
        let tol = Tolerances {
            within: vec![Real::from_f64(0.0); n],
            params,
            clearance: vec![Real::from_f64(5e-6); joints.len()],
            joints,
        };
        let rpr = rpr.with_tolerances(Some(tol));
        let p = spec(planar()).parameters(&rpr).unwrap();
        let rec = p.sources.unwrap();
        assert_eq!(rec.clearances.len(), 3);
        assert!(rec.tolerances.is_empty());
        assert_eq!(p.method, "certify");
        let mut corners = spec(planar());
        corners.method = Method::Corners;
        assert!(
            matches!(corners.parameters(&rpr), Err(MapError::Spec(m)) if m.starts_with("--method"))
        );
        let mut dir = spec(planar());
        dir.options.direction_diagnostic = true;
        assert!(
            matches!(dir.parameters(&rpr), Err(MapError::Spec(m)) if m.starts_with("--direction"))
        );
    }

    #[test]
    fn shards_partition_the_nodes() {
        assert!(Shard::parse("0/3").is_err());
        assert!(Shard::parse("4/3").is_err());
        assert!(Shard::parse("3").is_err());
        let s: Vec<Shard> = (1..=3)
            .map(|k| Shard::parse(&format!("{k}/3")).unwrap())
            .collect();
        for i in 0..100 {
            assert_eq!(s.iter().filter(|s| s.has(i)).count(), 1);
        }
    }
}
