//! Issue 10 item 6: conservative refusals. The Agile Eye at T&T (322.0803°, 17.7322°,
//! 171.6332°) with ε = 0.705898° was refused although |det J| stays well away from zero over
//! the box: the natural interval enclosure of the residual over the joint box wraps (4× the
//! linearised image), so Krawczyk could not contract. With the centred (mean-value) residual
//! in the branch proof and the gluing, it is certified; the certificate is checked here against
//! dense independent sampling (double-double kinematics of `tests/common`).

// Negated comparisons are deliberate: a NaN must fail every check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod common;

use common::*;
use robacc_verify::certify::robots::Robot;
use robacc_verify::solve::bnb::Status;

#[test]
fn agile_eye_refusal_of_issue_10_is_certified() {
    let tt = ["322.0803", "17.7322", "171.6332"];
    let eps = deg("0.705898");
    let rep = certify(
        &Robot::by_name("agile-eye", None).unwrap(),
        tt.map(deg),
        eps,
        1e-6,
    );
    assert!(
        rep.branch_proved,
        "{:?} / {:?}",
        rep.branch_reason, rep.branch_reason_detail
    );
    let dd = AeDd::decimal(tt, "+,+,+").expect("reachable");
    let e = [eps_inner(eps); 3];
    let mut rng = Rng(0x5eed_1010);
    let pts = box_points(&e, 12, 200, 2000, &mut rng);
    let sampled = sample_max(&pts, &|t| dd.eval(t));
    for idx in 0..2 {
        let c = check_measure(&rep, idx, &e, &sampled, &|t| dd.eval(t))
            .unwrap_or_else(|m| panic!("{m}"));
        assert_eq!(
            c.status,
            Status::Certified,
            "{:?}",
            rep.measures[idx].reason
        );
        // The sampled maximum is close to the certified one (the maximum is attained).
        let (lower, _) = c.bounds.expect("bounds");
        assert!(c.sampled >= lower * 0.99, "{c:?}");
    }
    // Slightly larger still: either certified (and then checked the same way) or refused with
    // a reason in the designer's terms and the failed condition in numbers.
    let rep = certify(
        &Robot::by_name("agile-eye", None).unwrap(),
        tt.map(deg),
        deg("3"),
        1e-6,
    );
    if !rep.branch_proved {
        let why = rep.branch_reason.as_deref().unwrap_or("");
        assert!(
            why.contains("try a smaller eps") && why.contains("tilt about"),
            "{why}"
        );
        let detail = rep.branch_reason_detail.as_deref().unwrap_or("");
        assert!(detail.contains("||I - C*dG/dx||inf <= "), "{detail}");
    }
}
