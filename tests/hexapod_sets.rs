//! Worst cases over sets of poses of the six-joint hexapod (issue 22, item 4): boxes of
//! positions at a fixed orientation, Tilt-and-Torsion caps of orientations, paths of
//! six-coordinate poses, through the library and the CLI.
//!
//! Every expected value comes from the independent float kinematics of
//! `tests/common/hexapod.rs` (written from the README, Newton on `(p, R)`): the certified
//! `upper` of each measure is at least the error sampled densely over poses of the set × the
//! joint box (its 64 corners, points on its edges, interior points), and the witness of `lower`
//! lies in the set and attains its value when re-evaluated independently. A bound that misses a
//! corner of the joint box, a cell that does not cover its poses, or a witness outside the set
//! fails these tests.

#![allow(clippy::neg_cmp_op_on_partial_ord)]

#[path = "common/hexapod.rs"]
mod hx;

use hx::{box_points, errors, pose, sampled_max, Rng};
use robacc_verify::certify::robots::Robot;
use robacc_verify::sets::{Orientation, PoseSet};
use robacc_verify::solve::bnb::{Options, Status};
use robacc_verify::study::worst::{certify_worst, WorstReport, WorstSpec};

/// Samples' relative slack (their direct kinematics converge to 1e-15 m in the legs).
const SLACK: f64 = 1e-9;

fn hexapod() -> Robot {
    Robot::by_name("hexapod", None).unwrap()
}

fn spec(set: PoseSet, gap: f64, cells: usize) -> WorstSpec {
    WorstSpec {
        set,
        eps: hexapod().default_eps(),
        gap,
        options: Options {
            max_boxes: cells,
            max_time: std::time::Duration::from_secs(600),
            ..Options::default()
        },
        measures: None,
        threshold: None,
        sources: None,
    }
}

fn study(set: PoseSet, gap: f64, cells: usize) -> (WorstSpec, WorstReport) {
    let s = spec(set, gap, cells);
    let r = certify_worst(&hexapod(), &s).unwrap();
    (s, r)
}

/// Every measure's upper bound is at least the sampled maximum over `poses` × the joint box,
/// and the witness attains its value independently. Returns the sampled maxima.
fn check(r: &WorstReport, poses: &[[f64; 6]], inside: impl Fn(&[f64]) -> bool) -> [f64; 3] {
    let h = hx::reference();
    let eps = 1e-5;
    assert!(r.failed.is_empty(), "{:?}", r.failed);
    let mut rng = Rng(11);
    let pts = box_points(eps, 1, 8, &mut rng);
    let mut best = [0.0f64; 3];
    for x in poses {
        let m = sampled_max(&h, &pose(*x), &pts).expect("independent DK");
        for k in 0..3 {
            best[k] = best[k].max(m[k]);
        }
    }
    for (k, m) in r.measures.iter().enumerate() {
        let u = m.upper.expect("an upper bound over the whole set");
        assert!(
            best[k] <= u * (1.0 + SLACK),
            "{}: sampled {:e} above the certified upper {u:e}",
            m.key,
            best[k]
        );
        let l = m.lower.expect("a lower bound");
        assert!(l <= u, "{}: {l:e} > {u:e}", m.key);
        let w = m.witness.as_ref().expect("a witness");
        assert_eq!(w.pose.len(), 6);
        assert_eq!(w.offsets.len(), 6);
        assert!(inside(&w.pose), "{}: witness outside the set {w:?}", m.key);
        assert!(w.offsets.iter().all(|t| t.abs() <= eps), "{w:?}");
        let x0 = pose(w.pose.as_slice().try_into().unwrap());
        let q0 = h.ik(&x0);
        let q: [f64; 6] = std::array::from_fn(|i| q0[i] + w.offsets[i]);
        let x1 = h.dk(&q, &x0).expect("independent DK at the witness");
        let e = errors(&x0, &x1)[k];
        assert!(
            (e - w.value).abs() <= 1e-8 * w.value,
            "{}: independent {e:e} vs witness {:e}",
            m.key,
            w.value
        );
    }
    best
}

#[test]
fn a_box_of_positions_bounds_dense_samples() {
    let robot = hexapod();
    let set = PoseSet::from_texts(
        &robot,
        Some("box:-20mm,20mm,-10mm,30mm,0.49,0.51"),
        None,
        None,
        None,
    )
    .unwrap();
    let (_, r) = study(set, 2e-2, 4000);
    for m in &r.measures {
        assert_eq!(m.status, Status::Certified, "{m:?}");
    }
    // Poses: the box's corners (where the worst cases are found) and random interior ones.
    let mut rng = Rng(5);
    let mut poses = Vec::new();
    for c in 0..8 {
        let x = if c & 1 == 0 { -0.02 } else { 0.02 };
        let y = if c & 2 == 0 { -0.01 } else { 0.03 };
        let z = if c & 4 == 0 { 0.49 } else { 0.51 };
        poses.push([x, y, z, 0.0, 0.0, 0.0]);
    }
    for _ in 0..24 {
        poses.push([
            rng.range(-0.02, 0.02),
            rng.range(-0.01, 0.03),
            rng.range(0.49, 0.51),
            0.0,
            0.0,
            0.0,
        ]);
    }
    let inside = |p: &[f64]| {
        (-0.02..=0.02).contains(&p[0])
            && (-0.01..=0.03).contains(&p[1])
            && (0.49..=0.51).contains(&p[2])
            && p[3..] == [0.0; 3]
    };
    let best = check(&r, &poses, inside);
    // Tight: the certified maximum is the sampled one within the gap.
    for (k, m) in r.measures.iter().enumerate() {
        assert!(
            m.upper.unwrap() <= best[k] / (1.0 - 2e-2) * (1.0 + 1e-6),
            "{m:?}"
        );
    }
}

#[test]
fn a_fixed_orientation_and_a_single_height() {
    // One height (z0 = z1) and a tilted orientation: the set is a square of positions.
    let robot = hexapod();
    let set = PoseSet::from_texts_oriented(
        &robot,
        Some("box:-10mm,10mm,-10mm,10mm,0.5,0.5"),
        None,
        None,
        None,
        Some("30deg,5deg,-10deg"),
    )
    .unwrap();
    let PoseSet::Spatial {
        position,
        orientation: Orientation::Fixed(a),
    } = &set
    else {
        panic!("{set:?}")
    };
    assert_eq!(position[2][0], position[2][1]);
    assert!((a[1].f - 5f64.to_radians()).abs() < 1e-15);
    let (_, r) = study(set, 1e-2, 4000);
    let o = [30f64.to_radians(), 5f64.to_radians(), (-10f64).to_radians()];
    let mut rng = Rng(8);
    let mut poses = vec![];
    for _ in 0..24 {
        poses.push([
            rng.range(-0.01, 0.01),
            rng.range(-0.01, 0.01),
            0.5,
            o[0],
            o[1],
            o[2],
        ]);
    }
    for c in 0..4 {
        let x = if c & 1 == 0 { -0.01 } else { 0.01 };
        let y = if c & 2 == 0 { -0.01 } else { 0.01 };
        poses.push([x, y, 0.5, o[0], o[1], o[2]]);
    }
    let inside = |p: &[f64]| {
        p[0].abs() <= 0.01
            && p[1].abs() <= 0.01
            && p[2] == 0.5
            && (0..3).all(|k| (p[3 + k] - o[k]).abs() < 1e-15)
    };
    check(&r, &poses, inside);
}

#[test]
fn a_cap_of_orientations_bounds_dense_samples() {
    // Every orientation of tilt at most 2° and torsion in 0..5° at one position (converging
    // slowly: the pole θ = 0, where every φ is one orientation, is seen through intervals of
    // φ; the bounds are sound at any budget).
    let robot = hexapod();
    let set = PoseSet::from_texts(
        &robot,
        Some("box:0,0,0,0,0.5,0.5"),
        None,
        Some("2deg"),
        Some("0deg..5deg"),
    )
    .unwrap();
    let (_, r) = study(set, 5e-2, 2000);
    let (tm, s1) = (2f64.to_radians(), 5f64.to_radians());
    let mut rng = Rng(21);
    let mut poses = vec![];
    for _ in 0..40 {
        poses.push([
            0.0,
            0.0,
            0.5,
            rng.range(0.0, std::f64::consts::TAU),
            rng.range(0.0, tm),
            rng.range(0.0, s1),
        ]);
    }
    // The cap's rim at both torsions.
    for j in 0..12 {
        let phi = std::f64::consts::TAU * j as f64 / 12.0;
        poses.push([0.0, 0.0, 0.5, phi, tm, 0.0]);
        poses.push([0.0, 0.0, 0.5, phi, tm, s1]);
    }
    let inside = |p: &[f64]| {
        p[..3] == [0.0, 0.0, 0.5]
            && (0.0..=std::f64::consts::TAU).contains(&p[3])
            && (0.0..=tm).contains(&p[4])
            && (0.0..=s1 + 1e-16).contains(&p[5])
    };
    check(&r, &poses, inside);
}

#[test]
fn a_path_of_six_coordinate_poses_bounds_dense_samples() {
    let v = |x: [&str; 6]| {
        x.iter()
            .map(|t| robacc_verify::Real::decimal(t).unwrap())
            .collect()
    };
    // Metres and radians (bare numbers are SI).
    let vertices: Vec<Vec<_>> = vec![
        v(["-0.02", "0", "0.48", "0", "0", "0"]),
        v(["0.03", "0.01", "0.52", "0.5", "0.05", "0.1"]),
    ];
    let (_, r) = study(PoseSet::Path { vertices }, 1e-2, 4000);
    let (a, b) = (
        [-0.02, 0.0, 0.48, 0.0, 0.0, 0.0],
        [0.03, 0.01, 0.52, 0.5, 0.05, 0.1],
    );
    let poses: Vec<[f64; 6]> = (0..=40)
        .map(|j| {
            let f = j as f64 / 40.0;
            std::array::from_fn(|k| a[k] + f * (b[k] - a[k]))
        })
        .collect();
    let on_path = |p: &[f64]| {
        // The fraction along x, the other coordinates at it.
        let f = (p[0] - a[0]) / (b[0] - a[0]);
        (0.0..=1.0).contains(&f)
            && (0..6).all(|k| (p[k] - (a[k] + f * (b[k] - a[k]))).abs() <= 1e-12)
    };
    check(&r, &poses, on_path);
    for m in &r.measures {
        assert!(m.witness.as_ref().unwrap().along.is_some(), "{m:?}");
    }
}

fn cli(args: &[&str]) -> (i32, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_robacc-verify"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// `region` of the hexapod over the 10 mm square at z = 0.5 m, with more arguments.
fn square(more: &[&str]) -> (i32, String, String) {
    let mut a = vec![
        "region",
        "--robot",
        "hexapod",
        "--region",
        "box:-5mm,5mm,-5mm,5mm,0.5,0.5",
    ];
    a.extend(more);
    cli(&a)
}

#[test]
fn cli_region_and_path_of_the_hexapod() {
    let (code, out, err) = square(&["--gap", "1e-2", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(j["set"]["kind"], "spatial");
    assert_eq!(j["set"]["orientation"]["kind"], "fixed");
    assert_eq!(j["set"]["position"]["z"], serde_json::json!([0.5, 0.5]));
    let w = &j["measures"]["position"]["witness"];
    assert_eq!(w["offset"].as_array().unwrap().len(), 6);
    for k in ["x", "y", "z", "phi", "theta", "sigma"] {
        assert!(w["pose"][k].is_number(), "{w}");
    }
    // The worst position error of this square at a corner (independently: the sampled
    // maximum over the corners of the square, 24.5387 µm at (5, −5) mm).
    let h = hx::reference();
    let pts = box_points(1e-5, 0, 0, &mut Rng(1));
    let corner = sampled_max(&h, &pose([0.005, -0.005, 0.5, 0.0, 0.0, 0.0]), &pts).unwrap();
    let (lo, up) = (
        j["measures"]["position"]["lower"].as_f64().unwrap(),
        j["measures"]["position"]["upper"].as_f64().unwrap(),
    );
    assert!(lo <= corner[0] * (1.0 + SLACK) && corner[0] <= up * (1.0 + SLACK));
    assert!((corner[0] - 24.5387e-6).abs() < 1e-10, "{corner:?}");
    // One measure: only it is certified and reported; an unknown one names --measures.
    let (code, out, err) = square(&["--gap", "1e-2", "--measures", "torsion", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    let keys: Vec<&String> = j["measures"].as_object().unwrap().keys().collect();
    assert_eq!(keys, ["torsion"]);
    let (code, out, err) = square(&["--measures", "orientation"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        out.is_empty() && err.contains("--measures") && err.contains("tilt"),
        "{err}"
    );
    // A line of six-coordinate poses, the table in 100 columns.
    let (code, out, err) = cli(&[
        "path",
        "--robot",
        "hexapod",
        "--line",
        "0,0,0.5,0,0,0..1cm,0,0.5,0,1deg,0",
        "--gap",
        "1e-2",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.lines().all(|l| l.chars().count() <= 100), "{out}");
    assert!(out.contains("worst position: at x"), "{out}");
    // Bad input names its flag (exit 2).
    for (args, flag) in [
        (
            vec!["--region", "box:-5mm,5mm,-5mm,5mm", "--phi", "0"],
            "--phi",
        ),
        (vec!["--region", "box:-5mm,5mm,-5mm,5mm"], "--region"),
        (vec!["--region", "box:5mm,-5mm,0,0,0.5,0.5"], "--region"),
        (
            vec!["--region", "box:0,0,0,0,0.5,0.5", "--orientation", "0,0"],
            "--orientation",
        ),
        (
            vec![
                "--region",
                "box:0,0,0,0,0.5,0.5",
                "--orientation",
                "0,0,0",
                "--theta-max",
                "5deg",
            ],
            "--orientation",
        ),
    ] {
        let mut a = vec!["region", "--robot", "hexapod"];
        a.extend(args.iter());
        let (code, out, err) = cli(&a);
        assert_eq!(code, 2, "{a:?}: {err}");
        assert!(out.is_empty());
        assert!(err.contains(flag), "{a:?}: {err}");
    }
    // An orientation is for six-coordinate robots.
    let (code, _, err) = cli(&[
        "region",
        "--robot",
        "3rpr",
        "--region",
        "disk:0.01",
        "--orientation",
        "0,0,0",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--orientation"), "{err}");
}
