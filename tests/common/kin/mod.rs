//! Plain floating-point kinematics of the reference robots (closed-form direct kinematics,
//! inverse kinematics, singularity tests). Independent of the generic models in
//! `robacc_verify::model`: used for the paper's float corner method and as an independent check.

pub mod agile_eye;
pub mod planar;
