//! robacc-verify: certified worst-case accuracy of parallel robots.
#![warn(missing_docs)]

pub mod ad;
pub mod bnb;
pub mod interval;
pub mod kin;
pub mod linalg;
pub mod measure;
pub mod model;
pub mod problem;
pub mod scalar;

pub use interval::Interval;
pub use scalar::{Real, Scalar};
