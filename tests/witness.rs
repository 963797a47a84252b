//! Issue 10 item 6: the witness of a lower bound is the point `q0 + offset` with the *exact*
//! nominal joints and the reported offsets (exact doubles inside the box). Recomputed there
//! independently (double-double kinematics of `tests/common`, no library solver), the error
//! is at least the reported lower bound — also at a tiny ε (1e-12), where rounding the point
//! to the doubles of `witness.q` would change the error in its leading digits.

// Negated comparisons are deliberate: a NaN must fail every check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod common;

use common::*;
use robacc_verify::certify::robots::Robot;
use robacc_verify::certify::PoseReport;
use robacc_verify::solve::bnb::Status;
use robacc_verify::Real;

/// Checks every measure of `rep`: the error recomputed at the witness offsets is at least the
/// lower bound (up to the 1e-13 relative accuracy of the double-double evaluation at these
/// tiny errors), the offsets lie in the box, and the value recorded is the lower bound.
fn check(rep: &PoseReport, eval: &dyn Fn(&[f64; 3]) -> Option<[f64; 2]>, eps: f64) {
    for (idx, m) in rep.measures.iter().enumerate() {
        assert_eq!(
            m.status,
            Status::Certified,
            "{} {:?}: {:?}",
            m.key,
            rep.pose,
            m.reason
        );
        let lower = m.lower.expect("lower bound");
        let w = m.witness.as_ref().expect("witness");
        assert_eq!(w.value, lower);
        let t: [f64; 3] = std::array::from_fn(|k| w.offset[k]);
        assert!(
            t.iter().all(|x| x.abs() <= eps),
            "offsets {t:?} outside the box"
        );
        let v = eval(&t).expect("independent evaluation")[idx];
        assert!(
            v >= lower * (1.0 - 1e-13),
            "{} at {:?}: recomputed {v:e} < lower {lower:e} ({:e} relative)",
            m.key,
            rep.pose,
            (lower - v) / lower
        );
        assert!(
            v <= m.upper.expect("upper") * (1.0 + 1e-13),
            "{}: above upper",
            m.key
        );
    }
}

#[test]
fn witness_offsets_attain_the_lower_bound_at_tiny_eps() {
    let eps = d("1e-12");
    let e = eps.f;
    for (x, y, phi) in [
        ("0.05", "0.02", "0"),
        ("-0.1", "-0.1", "10"),
        ("0.05", "-0.03", "10"),
    ] {
        let rep = certify(
            &Robot::by_name("3rpr", None).unwrap(),
            [d(x), d(y), deg(phi)],
            eps,
            1e-6,
        );
        let dd = PlanarDd::rpr_decimal(x, y, phi);
        check(&rep, &|t| dd.eval(t), e);
    }
    for (x, y, phi) in [("0.1", "0", "0"), ("-0.05", "0.15", "10")] {
        let rep = certify(
            &Robot::by_name("3prr", None).unwrap(),
            [d(x), d(y), deg(phi)],
            eps,
            1e-6,
        );
        let dd = PlanarDd::prr_decimal(x, y, phi);
        check(&rep, &|t| dd.eval(t), e);
    }
    for tt in [
        ["60", "25", "45"],
        ["200", "45", "110"],
        ["7.31", "62.42", "73.47"],
    ] {
        let pose: [Real; 3] = tt.map(deg);
        let rep = certify(&Robot::by_name("agile-eye", None).unwrap(), pose, eps, 1e-6);
        let dd = AeDd::decimal(tt, "+,+,+").expect("reachable");
        check(&rep, &|t| dd.eval(t), e);
    }
}
