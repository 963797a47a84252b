//! A prepared accuracy problem at one nominal pose: nominal data, the input-error box, the
//! preconditioner, and the *proved* enclosure of the solution branch.
//!
//! The set-up ([`Problem::new`]) is here; the rest, one argument a file:
//! - `branch.rs`: the branch proof (parametric Krawczyk with ε-inflation, pieces glued along
//!   shared faces, the validity conditions);
//! - `enclose.rs`: enclosures of the branch over sub-boxes and points, contracted from the
//!   proved pieces, and of its derivatives (Jacobians, second derivatives, merit gradients);
//! - `float.rs`: float estimates (chord and Newton iterations, the linearisation) that centre
//!   and precondition the enclosures, never a bound;
//! - `reasons.rs`: why a branch proof failed, in the designer's terms and in detail.

mod branch;
mod enclose;
mod float;
mod reasons;

use crate::arith::interval::Interval;
use crate::arith::linalg::Mat;
use crate::arith::scalar::Real;
use crate::model::{Model, PoseError};

pub use branch::Piece;
pub use enclose::{merit_second_along, JacobianEnclosure};
pub use float::{chord_f, jac_f, linearise_f, newton_f};

/// A box of interval coordinates.
pub type IBox<const N: usize> = [Interval; N];

/// Why a problem cannot be set up at all (invalid input).
#[derive(Clone, Debug, thiserror::Error, PartialEq)]
pub enum SetupError {
    /// The nominal pose is unusable.
    #[error("{0}")]
    Pose(#[from] PoseError),
    /// A request whose number of joints is not the robot's.
    #[error("robot {robot} has {dof} joints and pose coordinates, the request has {found}")]
    Dof {
        /// The robot's name.
        robot: String,
        /// Its number of joints.
        dof: usize,
        /// The request's.
        found: usize,
    },
    /// ε is not a positive finite number.
    #[error("eps for joint {joint} must be a positive finite number, got {value}")]
    Eps {
        /// Joint index (0-based).
        joint: usize,
        /// The offending value.
        value: f64,
    },
}

/// A prepared problem: everything that depends on the pose and ε but not on the measure.
pub struct Problem<'m, M: Model<N>, const N: usize> {
    /// The robot.
    pub model: &'m M,
    /// Nominal data, float estimates.
    pub nom_f: M::Nominal<f64>,
    /// Nominal data, enclosures.
    pub nom_i: M::Nominal<Interval>,
    /// ε per joint, exactly as given.
    pub eps: [Real; N],
    /// Outer box `[−ε_sup, ε_sup]` (contains the exact box).
    pub t_outer: IBox<N>,
    /// Lower ends of the ε enclosures: points with `|t_k| ≤ eps_inner[k]` are in the exact box.
    pub eps_inner: [f64; N],
    /// Preconditioner `C ≈ (∂G/∂δ(0,0))⁻¹` (float).
    pub c: Mat<f64, N>,
    /// Float Jacobian `dδ/dt` at the nominal pose (predictions only).
    pub jf: Mat<f64, N>,
    /// Whether `c` and `jf` exist (false at a Type 2 singular nominal pose: both are zero).
    pub linearised: bool,
    /// The hull of the proved branch enclosure over `t_outer`, or why it could not be proved
    /// (one line in the designer's terms: what was found, what to try).
    pub root: Result<IBox<N>, String>,
    /// When the branch is not proved: the technical detail (which proof step failed on which
    /// piece grid, with its numbers).
    pub branch_detail: Option<String>,
    /// The pieces of the proof (one when the whole box is proved at once); they tile
    /// `t_outer`.
    pub pieces: Vec<Piece<N>>,
    /// Enclosures of the branch over point-like boxes (vertices), shared by all measures.
    point_cache: std::sync::Mutex<rustc_hash::FxHashMap<[(u64, u64); N], IBox<N>>>,
}

impl<'m, M: Model<N>, const N: usize> Problem<'m, M, N> {
    /// Prepares the problem and attempts the branch proof.
    pub fn new(model: &'m M, pose: &[Real; N], eps: &[Real; N]) -> Result<Self, SetupError> {
        for (joint, e) in eps.iter().enumerate() {
            if !(e.f > 0.0 && e.f.is_finite() && e.iv.inf() > 0.0 && e.iv.sup().is_finite()) {
                return Err(SetupError::Eps { joint, value: e.f });
            }
        }
        let nom_f = model.nominal::<f64>(pose)?;
        let nom_i = model.nominal::<Interval>(pose)?;
        let t_outer: IBox<N> =
            std::array::from_fn(|k| Interval::new(-eps[k].iv.sup(), eps[k].iv.sup()).unwrap());
        let eps_inner = std::array::from_fn(|k| eps[k].iv.inf());
        let zero = [0.0; N];
        let lin = linearise_f(model, &nom_f, &zero, &zero);
        let mut p = Problem {
            model,
            nom_f,
            nom_i,
            eps: *eps,
            t_outer,
            eps_inner,
            c: [[0.0; N]; N],
            jf: [[0.0; N]; N],
            linearised: false,
            root: Err(String::new()),
            branch_detail: None,
            pieces: Vec::new(),
            point_cache: std::sync::Mutex::new(rustc_hash::FxHashMap::default()),
        };
        let Some((c, jf)) = lin else {
            p.root = Err(
                "the nominal pose is a Type 2 (parallel) singularity: the constraint \
                          Jacobian with respect to the pose is singular"
                    .into(),
            );
            return Ok(p);
        };
        p.c = c;
        p.jf = jf;
        p.linearised = true;
        match p.prove_branch() {
            Ok(pieces) => {
                let mut hull = pieces[0].x;
                for pc in &pieces[1..] {
                    for i in 0..N {
                        hull[i] = hull[i].hull(pc.x[i]);
                    }
                }
                p.root = Ok(hull);
                p.pieces = pieces;
            }
            Err(fail) => {
                p.root = Err(p.designer_reason(&fail));
                p.branch_detail = Some(fail.detail());
            }
        }
        Ok(p)
    }

    /// Nominal joint values (estimates).
    pub fn q0(&self) -> [f64; N] {
        self.model.nominal_joints(&self.nom_f)
    }
}

/// The half of the box `t` selected by `mask` (bit `k` set: the upper half in coordinate `k`,
/// split at the midpoint); `t`'s coordinate is kept where it cannot be split.
pub(crate) fn half_box<const N: usize>(t: &IBox<N>, mask: usize) -> IBox<N> {
    std::array::from_fn(|k| {
        let m = t[k].mid();
        let h = if mask >> k & 1 == 1 {
            Interval::new(m, t[k].sup())
        } else {
            Interval::new(t[k].inf(), m)
        };
        h.unwrap_or(t[k])
    })
}
