//! **robacc-verify**: certified worst-case accuracy of parallel robots.
//!
//! Given a robot design, a nominal pose and bounded actuator errors (every active joint
//! within ±ε of its nominal value), the crate returns **guaranteed** bounds `[lower, upper]`
//! on the maximum output error over the whole input-error box: position and orientation
//! errors of planar robots, tilt α (of the tool's symmetry axis) and torsion β (about it) of
//! spherical ones.
//!
//! # The soundness contract
//! - Every `upper` ([`MeasureReport::upper`]) is computed only with outward-rounded interval
//!   arithmetic: it is ≥ the true maximum over the exact box `[q0 − ε, q0 + ε]`, for the
//!   exact decimal values of the geometry, the pose and ε as written (`"0.05"` is not rounded
//!   to a double first).
//! - Every `lower` is the verified value at an actual point of the box, the
//!   [`Witness`] (its `offset` is authoritative).
//! - The actual pose is the direct-kinematics solution in the assembly mode of the nominal
//!   pose; the certificate proves that this branch exists, is unique in its enclosure, and
//!   keeps the working mode, no Type 1 singularity and the strokes over the whole box.
//! - [`Status::Certified`] means both bounds hold and `upper − lower` meets the tolerance;
//!   [`Status::BudgetExhausted`] means both hold but the gap is wider (a sound `upper` is
//!   always given once the branch is proved); [`Status::NotCertified`] claims nothing
//!   (`upper` is `None`) and says why in `reason` (e.g. a singularity may be within reach).
//!
//! # Example
//! ```
//! use robacc_verify::arith::quantity::{parse_quantity, Kind};
//! use robacc_verify::{Request, Robot, Status};
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! // A built-in robot (or `Robot::resolve("my-robot.toml", None)` for a design file).
//! let robot = Robot::by_name("3rpr", None)?;
//! // The nominal pose x, y, φ, exactly as written.
//! let pose = [
//!     parse_quantity("50mm", Kind::Length)?,
//!     parse_quantity("-30mm", Kind::Length)?,
//!     parse_quantity("10deg", Kind::Angle)?,
//! ];
//! // ε of each joint: the design's default (2e-4 rad for this robot).
//! let eps = robot.default_eps_n().expect("three joints");
//! let report = robot.certify(&Request::new(pose, eps))?;
//!
//! let position = report.measure("position").expect("planar robots report the position");
//! assert_eq!(position.status, Status::Certified);
//! let (lower, upper) = (position.lower.unwrap(), position.upper.unwrap());
//! assert!(lower <= upper && upper - lower <= 1e-6 * upper);
//! // About 79 µm: the worst position error over the whole input-error box.
//! assert!((7.8e-5..8.0e-5).contains(&upper));
//! # Ok(())
//! # }
//! ```
//!
//! # What the crate offers
//! - [`Robot`]: a robot from a built-in name ([`Robot::by_name`]), a design file
//!   ([`Robot::resolve`], [`Design::load`]) or a parsed [`Design`]; [`Robot::certify`] takes a
//!   [`Request`] (pose, ε, [`Options`], [`Method`]) and returns a [`PoseReport`] (one
//!   [`MeasureReport`] per measure, serialisable to the JSON of the command line).
//! - [`design`]: design files (TOML or JSON) of the families `3rpr`, `3rpr-prismatic`,
//!   `3prr`, `3rrr` and `spherical-3rrr`, with errors that name the file, line, column and key.
//! - [`quantity`]: unit-suffixed exact quantities (`"350mm"`, `"10deg"`).
//! - [`study`]: many certificates, one answer: certified accuracy maps of a workspace
//!   ([`study::map`]); [`output`] writes them (CSV, JSON, PNG/SVG plots) and never computes a
//!   bound; [`output::table`] renders a [`PoseReport`] as the command line's table.
//!
//! # Building
//! The build is pure Rust and needs no target CPU: a dependent builds with a plain
//! `cargo build`, on any target. The outward rounding is the crate's own portable interval
//! kernel, which never changes the floating-point rounding mode (error-free transformations
//! in round-to-nearest arithmetic, a bound moved one ulp outward only where the exact error
//! term says so). With FMA (`-C target-cpu=x86-64-v3` or later on x86-64, every AArch64) its
//! error terms are single instructions; without it the kernel uses Dekker's product and is
//! slower, still sound.
//!
//! The optional feature `inari-kernel` puts [inari](https://docs.rs/inari) behind the same
//! `Interval` type instead (the project's benches compare both kernels; inari is also the
//! reference of the kernel's property tests). inari needs FMA and AVX2 on x86-64
//! (`RUSTFLAGS="-C target-cpu=x86-64-v3"`); it comes as a patched path dependency (one
//! register class changed so that its AVX-512 code survives link-time optimisation across
//! crates), so a dependent needs no `[patch]` of its own.
//!
//! The command-line tool's dependencies (clap) sit behind the default feature `cli`; a
//! library-only dependent can use `default-features = false`.
//!
//! # How it works
//! - **Models**: each family is written once over a number type, evaluated in `f64` (float
//!   paths), in intervals (certificates) and in forward-mode automatic differentiation over
//!   either (Jacobians, second derivatives). The unknown is the pose *increment* δ relative to
//!   the nominal pose, in a parameterisation without cancellation: `(dx, dy, tan(Δφ/2))` for
//!   planar robots, the Gibbs (Cayley) vector of `R0ᵀR1` for spherical ones; sines of the tiny
//!   joint offsets are Taylor polynomials with rigorous remainders.
//! - **Measures** are smooth merits of δ: `dx² + dy²`, `tan²(Δφ/2)`,
//!   `sin²(α/2) = (g1² + g2²)/(1 + |g|²)`, `tan²(β/2) = g3²` (no division by `sin α`).
//! - **The branch proof**: a parametric Krawczyk test over the joint box (ε-inflation from
//!   the linearised image of the box), on a grid of pieces glued along shared faces near
//!   singularities, then the validity conditions (working mode, Type 1, strokes) over every
//!   piece.
//! - **The corner fast path** (the papers' method, proved): if every line of the box along
//!   every joint has its maximum at an end, the maximum is at a corner and the verified
//!   corner enclosures are the certificate. The tests, cheapest first: monotonicity; a signed
//!   derivative of one sign (the paper's "no two leg wrenches parallel"); a *line lemma* on the
//!   enclosures of δ and `dδ/dq` (an interior maximum of a line is beaten by its farther end
//!   when `ε·q > γ`, `q` a lower bound of the curvature along the line and `γ` a bound of the
//!   gradient's variation: the paper's "the direction of ∂X/∂q barely changes", made
//!   quantitative); then convexity and a cell-by-cell version. The proofs are written out in
//!   the source of the `fastpath` module (`cargo doc --document-private-items`).
//! - **Branch and bound** over the joint box where the fast path cannot prove the corners
//!   exact: mean-value enclosures with the implicit-function Jacobian, monotonicity and
//!   coordinate-convexity tests, best-first search.
//! - **The cross-check**: the papers' float corner value is reported beside every
//!   certificate with a verdict ([`Agreement`]): `corners_exact` (proved), `corners_agree`
//!   (within the tolerance), `corners_underestimate` (the maximum is inside the box: by how
//!   much and where), `undecided` (budget exhausted) or `unverified`.
//!
//! The layers below the studies (`arith`, `model`, `solve`, `certify`) are public for the
//! project's tests, benchmarks and studies but hidden from this documentation: they are not
//! a stable API.
#![warn(missing_docs)]
// Library code never prints: the binary owns stdout and stderr.
#![deny(clippy::print_stdout, clippy::print_stderr)]

// The layers, lowest first: arith, model, sets, design, solve, certify, study, output (the
// command line, src/cli/, on top); imports only go down (README, "Layout"; tests/layers.rs).
#[doc(hidden)]
pub mod arith;
#[doc(hidden)]
pub mod certify;
pub mod design;
#[doc(hidden)]
pub mod model;
pub mod output;
pub mod sets;
#[doc(hidden)]
pub mod solve;
pub mod study;

pub use arith::quantity;
pub use certify::summary;

pub use arith::interval::Interval;
pub use arith::scalar::Real;
#[doc(hidden)]
pub use arith::scalar::Scalar;
pub use certify::robots::{Robot, RobotError};
pub use certify::{Agreement, FastPathReport, MeasureReport, Method, PoseReport, Request, Witness};
pub use design::{Design, DesignError, Family};
pub use model::measure::SiUnit;
pub use model::PoseError;
pub use solve::bnb::{Options, Stats, Status};
pub use solve::problem::SetupError;
