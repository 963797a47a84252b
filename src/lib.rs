//! robacc-verify: certified worst-case accuracy of parallel robots.
#![warn(missing_docs)]
// Library code never prints: the binary owns stdout and stderr.
#![deny(clippy::print_stdout, clippy::print_stderr)]

pub mod ad;
pub mod bnb;
pub mod certify;
pub mod corners;
pub mod design;
pub mod fastpath;
pub mod interval;
pub mod linalg;
pub mod measure;
pub mod model;
pub mod output;
pub mod problem;
pub mod quantity;
pub mod report;
pub mod robots;
pub mod scalar;
pub mod study;

pub use interval::Interval;
pub use scalar::{Real, Scalar};
