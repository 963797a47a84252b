//! Solving one pose's problem, independent of any robot, measure or output format: the
//! nominal data and the branch proof ([`problem`]), the float corner evaluation ([`corners`]),
//! the corner fast path with its proofs ([`fastpath`]) and the branch and bound ([`bnb`]).

pub mod bnb;
pub mod corners;
pub mod fastpath;
pub mod pose_cell;
pub mod pose_slope;
pub mod problem;
pub mod sources;
