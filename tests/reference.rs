//! Every row of the independent reference values (README, "Reference values"): the certified interval must be consistent
//! with the independently computed maxima (`lower ≤ value·(1+1e-9)`,
//! `upper ≥ value·(1−1e-12)`), overlap the IBEX enclosure where one is given, and be attained
//! at the table's worst corner.

// Negated comparisons are deliberate: a NaN must fail every check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod common;

use common::*;
use robacc_verify::certify::robots::Robot;
use robacc_verify::solve::bnb::Status;
use robacc_verify::Real;

/// One row of the reference table.
struct Row {
    robot: &'static str,
    /// Pose: planar `(x, y, φ°)` or T&T `(φ°, θ°, σ°)`, as decimal text.
    pose: [&'static str; 3],
    eps: &'static str,
    measure: &'static str,
    value: f64,
    /// IBEX enclosure of the maximum (already un-squared where the table gives squares).
    ibex: Option<(f64, f64)>,
    /// Accepted worst corners.
    corners: &'static [&'static str],
    /// Where the table's "max (sampled)" is *above* the true maximum by more than the
    /// 1e-12 relative the check allows (pose (−0.05, 0.15, 10°) of the 3-PRR: position
    /// 0.95 units of the last digit = 6.9e-12 relative, orientation 3.5 units = 4.0e-12): the
    /// maximum recomputed with 50-digit arithmetic (mpmath: IK, Newton DK at the 8 corners;
    /// the corner is a strict local maximum, and the value lies in the IBEX enclosure),
    /// used instead of the table value.
    erratum: Option<f64>,
}

fn rows() -> Vec<Row> {
    let sq = |a: f64, b: f64| Some((a.sqrt(), b.sqrt()));
    vec![
        Row {
            robot: "3rpr",
            pose: ["0.05", "0.02", "0"],
            eps: "2e-4",
            measure: "position",
            value: 8.12693516563e-05,
            ibex: Some((8.126935165595e-05, 8.126935169659e-05)),
            erratum: None,
            corners: &["+-+"],
        },
        Row {
            robot: "3rpr",
            pose: ["0.05", "0.02", "0"],
            eps: "2e-4",
            measure: "orientation",
            value: 5.00000052500e-04,
            ibex: Some((5.000000524985e-04, 5.000000529986e-04)),
            erratum: None,
            corners: &["---", "+++"],
        },
        Row {
            robot: "3rpr",
            pose: ["-0.1", "-0.1", "10"],
            eps: "2e-4",
            measure: "position",
            value: 1.15850331725e-04,
            ibex: sq(1.3421299360842e-08, 1.3421299365160e-08),
            erratum: None,
            corners: &["-++"],
        },
        Row {
            robot: "3rpr",
            pose: ["-0.1", "-0.1", "10"],
            eps: "2e-4",
            measure: "orientation",
            value: 5.19617621740e-04,
            ibex: Some((5.1961762173938e-04, 5.1961762186162e-04)),
            erratum: None,
            corners: &["---"],
        },
        Row {
            robot: "3prr",
            pose: ["0.1", "0", "0"],
            eps: "1e-5",
            measure: "position",
            value: 1.27912400782e-05,
            ibex: sq(1.6361582273e-10, 1.6361582330e-10),
            erratum: None,
            corners: &["++-"],
        },
        Row {
            robot: "3prr",
            pose: ["0.1", "0", "0"],
            eps: "1e-5",
            measure: "orientation",
            value: 1.00004225104e-04,
            ibex: Some((1.00004225103e-04, 1.00004225276e-04)),
            erratum: None,
            corners: &["+++"],
        },
        Row {
            robot: "3prr",
            pose: ["-0.05", "0.15", "10"],
            eps: "1e-5",
            measure: "position",
            value: 1.37556533579e-05,
            ibex: sq(1.8921799929e-10, 1.8921800002e-10),
            erratum: Some(1.3755653357804982e-5),
            corners: &["-++"],
        },
        Row {
            robot: "3prr",
            pose: ["-0.05", "0.15", "10"],
            eps: "1e-5",
            measure: "orientation",
            value: 8.78339789576e-05,
            ibex: Some((8.7833978956e-05, 8.7833979117e-05)),
            erratum: Some(8.783397895725086e-5),
            corners: &["+++"],
        },
        Row {
            robot: "agile-eye",
            pose: ["60", "25", "45"],
            eps: "0.01",
            measure: "tilt",
            value: 3.82952832089e-04,
            ibex: None,
            erratum: None,
            corners: &["+-+"],
        },
        Row {
            robot: "agile-eye",
            pose: ["60", "25", "45"],
            eps: "0.01",
            measure: "torsion",
            value: 2.55722984696e-04,
            ibex: None,
            erratum: None,
            corners: &["---"],
        },
        Row {
            robot: "agile-eye",
            pose: ["200", "45", "110"],
            eps: "0.01",
            measure: "tilt",
            value: 5.07642928532e-04,
            ibex: None,
            erratum: None,
            corners: &["-++"],
        },
        Row {
            robot: "agile-eye",
            pose: ["200", "45", "110"],
            eps: "0.01",
            measure: "torsion",
            value: 4.83559151195e-04,
            ibex: None,
            erratum: None,
            corners: &["---"],
        },
    ]
}

/// Exact pose and ε of a row (angles in degrees become exact radians).
fn inputs(row: &Row) -> ([Real; 3], Real) {
    if row.robot == "agile-eye" {
        (row.pose.map(deg), deg(row.eps))
    } else {
        (
            [d(row.pose[0]), d(row.pose[1]), deg(row.pose[2])],
            d(row.eps),
        )
    }
}

/// The independent value (double-double polished `kin` DK) at joint offsets `t`.
fn independent_at(row: &Row, t: &[f64; 3]) -> Option<f64> {
    let [a, b, c] = row.pose;
    let v = match row.robot {
        "3rpr" => PlanarDd::rpr_decimal(a, b, c).eval(t)?,
        "3prr" => PlanarDd::prr_decimal(a, b, c).eval(t)?,
        _ => AeDd::decimal(row.pose, "+,+,+").ok()?.eval(t)?,
    };
    Some(if matches!(row.measure, "position" | "tilt") {
        v[0]
    } else {
        v[1]
    })
}

/// Joint offsets of a corner `"+-+"` of the box `|t_k| ≤ e`.
fn corner(signs: &str, e: f64) -> [f64; 3] {
    let b = signs.as_bytes();
    std::array::from_fn(|k| if b[k] == b'+' { e } else { -e })
}

#[test]
fn every_reference_row_is_certified_and_consistent() {
    let mut failures = Vec::new();
    for row in rows() {
        let robot = Robot::by_name(row.robot, None).unwrap();
        let (pose, eps) = inputs(&row);
        let rep = certify(&robot, pose, eps, 1e-9);
        let m = measure(&rep, row.measure);
        let tag = format!("{} {:?} {}", row.robot, row.pose, row.measure);
        if m.status != Status::Certified {
            failures.push(format!("{tag}: status {:?} ({:?})", m.status, m.reason));
            continue;
        }
        let (l, u) = (m.lower.unwrap(), m.upper.unwrap());
        // The independent value at the table's corner must reproduce the table.
        let e = eps_inner(eps);
        let at_corner = independent_at(&row, &corner(row.corners[0], e));
        // The table prints 12 significant digits: its value is within one unit of the last
        // digit of the maximum (rounded or truncated; erratum rows: up to 4 units).
        let unit = 10f64.powf(row.value.log10().floor() - 11.0);
        let table_acc = if row.erratum.is_some() { 4.0 } else { 1.0 } * unit;
        match at_corner {
            Some(x) if (x - row.value).abs() <= table_acc => {}
            other => failures.push(format!(
                "{tag}: independent value {other:?} at corner {} vs table {:e}",
                row.corners[0], row.value
            )),
        }
        if let (Some(x), Some(hp)) = (at_corner, row.erratum) {
            if (x - hp).abs() > 1e-14 * hp {
                failures.push(format!("{tag}: independent {x:e} vs 50-digit {hp:e}"));
            }
        }
        let v = row.erratum.unwrap_or(row.value);
        if !(l <= v * (1.0 + 1e-9)) {
            failures.push(format!("{tag}: lower {l:.13e} > value {v:.12e}"));
        }
        if !(u >= v * (1.0 - 1e-12)) {
            failures.push(format!("{tag}: upper {u:.13e} < value {v:.12e}"));
        }
        if !(l <= u && u - l <= 1e-9 * u) {
            failures.push(format!("{tag}: [{l:e}, {u:e}] wider than the tolerance"));
        }
        if let Some((il, iu)) = row.ibex {
            // Both are enclosures of the same maximum: they must overlap.
            if !(l <= iu * (1.0 + 1e-15) && u >= il * (1.0 - 1e-15)) {
                failures.push(format!(
                    "{tag}: [{l:.13e}, {u:.13e}] disjoint from IBEX [{il:.13e}, {iu:.13e}]"
                ));
            }
        }
        let w = m.witness.as_ref().expect("certified measure has a witness");
        let s = signs(&w.offset, &rep.eps_per_joint);
        if !row.corners.contains(&s.as_str()) {
            failures.push(format!(
                "{tag}: worst corner {s}, table says {:?}",
                row.corners
            ));
        }
        let t = [w.offset[0], w.offset[1], w.offset[2]];
        match independent_at(&row, &t) {
            Some(x) if (x - l).abs() <= 1e-9 * l => {}
            other => failures.push(format!(
                "{tag}: independent value at witness {other:?} differs from lower {l:e}"
            )),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn prr_home_pose_position_is_1_0408e_5() {
    let robot = Robot::by_name("3prr", None).unwrap();
    let pose = [d("0"), d("0"), deg("0")];
    let rep = certify(&robot, pose, d("1e-5"), 1e-9);
    let (l, u) = bounds(&rep, "position");
    // The table gives 4 digits: some value rounding to 1.0408e-5 lies in [l, u].
    assert!(
        l <= 1.04085e-5 && u >= 1.04075e-5 && u - l <= 1e-9 * u,
        "home pose position [{l:e}, {u:e}], expected ≈ 1.0408e-5"
    );
    // Ties by symmetry: the independent maximum over the corners is attained at several.
    let s = PlanarDd::prr_decimal("0", "0", "0");
    let e = 1e-5;
    let corner_vals: Vec<f64> = (0..8)
        .map(|m| {
            let t: [f64; 3] = std::array::from_fn(|k| if m >> k & 1 == 1 { e } else { -e });
            s.eval(&t).unwrap()[0]
        })
        .collect();
    let best = corner_vals.iter().cloned().fold(0.0, f64::max);
    let ties = corner_vals
        .iter()
        .filter(|&&v| v >= best * (1.0 - 1e-12))
        .count();
    assert_eq!(ties, 3, "expected three tied corners, got {corner_vals:?}");
    // 50-digit value (mpmath): 1.0408354301560266e-5.
    assert!(
        (best - 1.0408354301560266e-5).abs() <= 1e-14 * best,
        "independent {best:e}"
    );
    assert!(
        l <= best * (1.0 + 1e-12) && best <= u * (1.0 + SAMPLER_REL),
        "independent corner max {best:e} vs [{l:e}, {u:e}]"
    );
}
