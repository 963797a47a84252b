//! The accuracy gate (issue 13, item 3): requirements in design files, the verdicts and exit
//! codes of `robacc-verify check`, its JSON and JUnit output.
//!
//! Every `max` a test decides against is placed relative to an independently computed
//! maximum (the double-double kinematics of `tests/common`, sampled densely over the joint
//! box and refined): 20 % above (must pass), 20 % below (must be violated), or just above it
//! where the certificate is deliberately coarse (a huge gap: must be undecided, and pass with
//! the default gap).

// Negated comparisons are deliberate: a NaN must fail every check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use common::{box_points, refine_max, sample_max, AeDd, Dd, PlanarDd, PlanarKind, Rng};
use robacc_verify::design::{Design, Target};
use robacc_verify::study::gate::{self, GateOptions, Verdict};
use serde_json::Value;

// ---------------------------------------------------------------------------------------
// Independent values

/// The independent maxima `[position, orientation]` of the built-in 3-RPR at a pose (SI,
/// `φ` in radians) over the box `|t_k| ≤ eps`: dense samples of the box (corners, edges,
/// faces, interior), then a local refinement from the best sample of each measure.
fn rpr_max(p: [f64; 3], eps: f64) -> [f64; 2] {
    let k = PlanarDd::new(
        PlanarKind::Rpr,
        [Dd::decimal("0.35"), Dd::decimal("0.10"), Dd::ZERO],
        p.map(Dd::f),
    )
    .expect("reachable");
    let e = [eps; 3];
    let pts = box_points(&e, 6, 30, 60, &mut Rng(13));
    let s = sample_max(&pts, &|t| k.eval(t));
    assert_eq!(s.failures, 0, "independent DK failed at {p:?}");
    std::array::from_fn(|m| {
        let (v, _) = refine_max(&|t| k.eval(t).map(|v| v[m]), &e, s.at[m]);
        v.max(s.max[m])
    })
}

/// The independent value `[position, orientation]` at joint offsets `t` of a pose.
fn rpr_at(p: [f64; 3], t: &[f64; 3]) -> [f64; 2] {
    PlanarDd::new(
        PlanarKind::Rpr,
        [Dd::decimal("0.35"), Dd::decimal("0.10"), Dd::ZERO],
        p.map(Dd::f),
    )
    .expect("reachable")
    .eval(t)
    .expect("independent DK")
}

/// A length in µm as a decimal text for a requirement (`"97.5324um"`).
fn um(v: f64) -> String {
    format!("{:.4}um", v * 1e6)
}

// ---------------------------------------------------------------------------------------
// Running the binary

struct Run {
    args: Vec<String>,
    out: Output,
}

impl Run {
    fn stdout(&self) -> String {
        String::from_utf8_lossy(&self.out.stdout).into_owned()
    }
    fn stderr(&self) -> String {
        String::from_utf8_lossy(&self.out.stderr).into_owned()
    }
    fn context(&self) -> String {
        format!(
            "command: robacc-verify {}\nexit status: {}\n--- stdout ---\n{}\n--- stderr ---\n{}",
            self.args.join(" "),
            self.out.status,
            self.stdout(),
            self.stderr()
        )
    }
    #[track_caller]
    fn expect_code(&self, code: i32) -> &Run {
        assert_eq!(
            self.out.status.code(),
            Some(code),
            "exit code\n{}",
            self.context()
        );
        assert!(!self.stderr().contains("panicked"), "{}", self.context());
        self
    }
    #[track_caller]
    fn json(&self) -> Value {
        serde_json::from_str(&self.stdout())
            .unwrap_or_else(|e| panic!("stdout is not JSON: {e}\n{}", self.context()))
    }
}

fn run(args: &[&str]) -> Run {
    let out = Command::new(env!("CARGO_BIN_EXE_robacc-verify"))
        .args(args)
        .output()
        .expect("cannot start robacc-verify");
    Run {
        args: args.iter().map(|s| s.to_string()).collect(),
        out,
    }
}

/// A fresh directory for the files of one test.
fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("robacc-gate-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

/// A requirement table on the built-in 3-RPR.
fn req(name: &str, measure: &str, max: &str, target: &str) -> String {
    format!(
        "\n[[requirement]]\nname = {}\nmeasure = \"{measure}\"\nmax = \"{max}\"\n{target}\n",
        toml_str(name)
    )
}

fn toml_str(s: &str) -> String {
    format!("\"{}\"", s.replace('\\', "\\\\").replace('"', "\\\""))
}

fn requirement<'a>(json: &'a Value, name: &str) -> &'a Value {
    json["requirements"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["name"] == name)
        .unwrap_or_else(|| panic!("no requirement {name:?} in {json:#}"))
}

// ---------------------------------------------------------------------------------------
// Parsing

const POSES_FILE: &str = r#"robot = "3rpr"

[[requirement]]
name = "a"
measure = "position"
max = "20um"
poses = [["0", "0", "0"]]
"#;

/// The error message of a file (no file name: `line L, column C: ...`).
fn err(text: &str) -> String {
    Design::from_toml_str(text)
        .expect_err("the file must be refused")
        .to_string()
}

#[test]
fn requirements_parse_and_round_trip() {
    // A full design file (the 3-RRR example) with every kind of target and option.
    let base = include_str!("../examples/designs/3rrr.toml");
    let text = format!(
        "{base}{}{}{}{}",
        req(
            "disk",
            "position",
            "20um",
            "region = \"disk:0.05\"\nphi = \"0deg..10deg\"\neps = [\"1e-4\", \"2e-4\", \"1e-4\"]"
        ),
        req(
            "poses",
            "orientation",
            "30arcsec",
            "poses = [[\"10mm\", \"0\", \"5deg\"], [0.01, -0.02, \"0\"]]\ngap = 1e-3"
        ),
        req("path", "position", "0.02mm", "path = \"paths/pick.csv\""),
        req(
            "line",
            "orientation",
            "0.01deg",
            "line = \"0,0,0..50mm,0,10deg\""
        ),
    );
    let d = Design::from_toml_str(&text).unwrap();
    assert_eq!(d.requirements.len(), 4);
    let r = &d.requirements;
    assert_eq!(r[0].name, "disk");
    assert_eq!(r[0].measure, "position");
    // The exact decimal 20e-6 is enclosed, not rounded.
    assert!(r[0].max.iv.inf() <= 2e-5 && 2e-5 <= r[0].max.iv.sup());
    assert!(r[0].max.iv.wid() <= 2e-5 * 1e-15);
    assert_eq!(
        r[0].target,
        Target::Region {
            region: "disk:0.05".into(),
            phi: Some("0deg..10deg".into())
        }
    );
    assert_eq!(r[0].eps.unwrap()[1].f, 2e-4);
    assert_eq!(r[0].gap(), 1e-4);
    // 30 arcsec in radians.
    let arcsec30 = 30.0 * std::f64::consts::PI / 648_000.0;
    assert!((r[1].max.f - arcsec30).abs() <= 1e-18, "{}", r[1].max.f);
    assert_eq!(r[1].gap(), 1e-3);
    let Target::Poses(p) = &r[1].target else {
        panic!("{:?}", r[1].target)
    };
    assert_eq!(p.len(), 2);
    assert_eq!(p[0][0].f, 0.01);
    assert!((p[0][2].f - 5f64.to_radians()).abs() < 1e-16);
    assert_eq!(p[1][1].f, -0.02);
    assert!(matches!(&r[2].target, Target::Path { file, .. } if file == "paths/pick.csv"));
    let Target::Line { from, to } = &r[3].target else {
        panic!("{:?}", r[3].target)
    };
    assert_eq!(from.iter().map(|c| c.f).collect::<Vec<_>>(), [0.0; 3]);
    assert_eq!(to[0].f, 0.05);
    // Line numbers of the tables (the 3-RRR example has 28 lines).
    assert_eq!(r[0].line, Some(base.lines().count() + 2));

    // Round trip: the written file parses to the same design and requirements.
    let again = Design::from_toml_str(&d.to_toml_string()).unwrap();
    assert_eq!(again.requirements, d.requirements);
    assert!(again == d);
    // A design without requirements is unchanged: none parsed, none written.
    let plain = Design::from_toml_str(base).unwrap();
    assert!(plain.requirements.is_empty());
    assert!(!plain.to_toml_string().contains("requirement"));
    // The same requirements as JSON.
    let json = r#"{"robot": "3rpr", "requirement": [{"name": "a", "measure": "position",
        "max": "20um", "poses": [["0", "0", "0"]]}]}"#;
    let j = Design::from_json_str(json).unwrap();
    let t = Design::from_toml_str(POSES_FILE).unwrap();
    assert_eq!(j.requirements[0].target, t.requirements[0].target);
    assert_eq!(j.requirements[0].max, t.requirements[0].max);
}

#[test]
fn requirements_only_files_name_a_built_in() {
    let d = Design::from_toml_str(POSES_FILE).unwrap();
    assert_eq!(d.builtin(), Some("3rpr"));
    let robot = gate::robot_of(&d).unwrap();
    assert_eq!(robot.name(), "3rpr");
    // Written out in full: the built-in's design and the requirements; parses back equal.
    let text = d.to_toml_string();
    assert!(text.starts_with("family = \"3rpr\""), "{text}");
    let again = Design::from_toml_str(&text).unwrap();
    assert!(again == d);
    assert_eq!(again.builtin(), None);
    // Spherical built-in: tilt targets.
    let eye = "robot = \"agile-eye\"\n[[requirement]]\nname = \"t\"\nmeasure = \"tilt\"\n\
               max = \"0.02deg\"\ntheta_max = \"30deg\"\nsigma = \"0..60deg\"\n";
    let d = Design::from_toml_str(eye).unwrap();
    assert_eq!(
        d.requirements[0].target,
        Target::Tilt {
            theta_max: "30deg".into(),
            sigma: Some("0..60deg".into())
        }
    );
}

#[test]
fn each_bad_field_has_its_one_line_error() {
    let cases: &[(&str, &str, &str)] = &[
        (
            "measure = \"position\"",
            "measure = \"positon\"",
            "line 5, column 11: requirement[1].measure: unknown measure \"positon\"; expected \
             one of position, orientation (did you mean \"position\"?)",
        ),
        (
            "measure = \"position\"",
            "measure = \"tilt\"",
            "line 5, column 11: requirement[1].measure: unknown measure \"tilt\"; expected one \
             of position, orientation",
        ),
        (
            "max = \"20um\"",
            "max = \"0.01deg\"",
            "line 6, column 7: requirement[1].max: expected a length (m, cm, mm, um), found \
             \"0.01deg\" (an angle)",
        ),
        (
            "max = \"20um\"",
            "max = \"-1um\"",
            "line 6, column 7: requirement[1].max: expected a length (m, cm, mm, um) greater \
             than zero, found \"-1um\"",
        ),
        (
            "max = \"20um\"",
            "max = \"20 parsecs\"",
            "line 6, column 7: requirement[1].max: expected a length (m, cm, mm, um), found \
             \"20 parsecs\" (unknown unit \"parsecs\")",
        ),
        (
            "max = \"20um\"\n",
            "",
            "line 3, column 1: requirement[1]: missing key \"max\" (the largest error allowed, \
             a length (m, cm, mm, um))",
        ),
        (
            "name = \"a\"\n",
            "",
            "line 3, column 1: requirement[1]: missing key \"name\" (the requirement's name)",
        ),
        (
            "name = \"a\"",
            "name = 3",
            "line 4, column 8: requirement[1].name: expected a string, found 3",
        ),
        (
            "poses = [[\"0\", \"0\", \"0\"]]",
            "",
            "line 3, column 1: requirement[1]: no target: give exactly one of region (with \
             phi), poses, path or line",
        ),
        (
            "poses = [[\"0\", \"0\", \"0\"]]",
            "poses = [[\"0\", \"0\", \"0\"]]\nregion = \"disk:0.1\"",
            "line 8, column 10: requirement[1].region: two targets (poses and region): give \
             exactly one of region (with phi), poses, path or line",
        ),
        (
            "poses = [[\"0\", \"0\", \"0\"]]",
            "theta_max = \"30deg\"",
            "line 7, column 13: requirement[1].theta_max: a 3rpr robot is planar: give a region \
             (and phi), not theta_max",
        ),
        (
            "poses = [[\"0\", \"0\", \"0\"]]",
            "region = \"disk:0.1\"\nsigma = \"0..1deg\"",
            "line 8, column 9: requirement[1].sigma: sigma goes with theta_max",
        ),
        (
            "poses = [[\"0\", \"0\", \"0\"]]",
            "region = \"circle:0.1\"",
            "line 7, column 10: requirement[1].region: \"circle:0.1\": unknown region kind \
             \"circle\" (expected disk:R[@x,y], box:x0,x1,y0,y1 or polygon:x,y;...)",
        ),
        (
            "poses = [[\"0\", \"0\", \"0\"]]",
            "region = \"disc:10mm\"",
            "line 7, column 10: requirement[1].region: \"disc:10mm\": unknown region kind \
             \"disc\": did you mean disk? (expected disk:R[@x,y], box:x0,x1,y0,y1 or \
             polygon:x,y;...)",
        ),
        (
            "poses = [[\"0\", \"0\", \"0\"]]",
            "region = \"disk:0.1\"\nphi = \"10deg..0deg\"",
            "line 8, column 7: requirement[1].phi: phi \"10deg..0deg\": expected a..b with a ≤ b",
        ),
        (
            "poses = [[\"0\", \"0\", \"0\"]]",
            "region = \"disk:0.1\"\nphi = \"0deg,10deg\"",
            "line 8, column 7: requirement[1].phi: phi \"0deg,10deg\": expected a range a..b \
             (e.g. 0deg..10deg) or one value, not a list: a study covers every value from a to \
             b; a list of layers (one map each) is for `map`",
        ),
        (
            "poses = [[\"0\", \"0\", \"0\"]]",
            "poses = [[\"0\", \"0\"]]",
            "line 7, column 10: requirement[1].poses[1]: expected a pose: an array of three \
             quantities (x, y, phi), found an array of 2 values",
        ),
        (
            "poses = [[\"0\", \"0\", \"0\"]]",
            "poses = [[\"0\", \"0\", \"5mm\"]]",
            "line 7, column 21: requirement[1].poses[1][3]: expected an angle (rad, mrad, urad, \
             deg, arcmin, arcsec), found \"5mm\" (a length)",
        ),
        (
            "poses = [[\"0\", \"0\", \"0\"]]",
            "poses = []",
            "line 7, column 9: requirement[1].poses: no poses: give at least one",
        ),
        (
            "poses = [[\"0\", \"0\", \"0\"]]",
            "line = \"0,0,0\"",
            "line 7, column 8: requirement[1].line: expected two poses POSE..POSE \
             (x,y,phi..x,y,phi), found \"0,0,0\"",
        ),
        (
            "poses = [[\"0\", \"0\", \"0\"]]",
            "line = \"0,0,0..1,1\"",
            "line 7, column 8: requirement[1].line: second pose: expected 3 comma-separated \
             values (x,y,phi), got 2",
        ),
        (
            "poses = [[\"0\", \"0\", \"0\"]]",
            "path = \"\"",
            "line 7, column 8: requirement[1].path: the file name is empty",
        ),
        (
            "poses = [[\"0\", \"0\", \"0\"]]",
            "poses = [[\"0\", \"0\", \"0\"]]\neps = \"1mm\"",
            "line 8, column 7: requirement[1].eps: expected an angle (rad, mrad, urad, deg, \
             arcmin, arcsec), found \"1mm\" (a length)",
        ),
        (
            "poses = [[\"0\", \"0\", \"0\"]]",
            "poses = [[\"0\", \"0\", \"0\"]]\ngap = 2",
            "line 8, column 7: requirement[1].gap: expected a relative gap: a number in (0, 1), \
             found 2",
        ),
        (
            "poses = [[\"0\", \"0\", \"0\"]]",
            "poses = [[\"0\", \"0\", \"0\"]]\ngaps = 0.1",
            "line 8, column 1: requirement[1].gaps: unknown key \"gaps\"; expected one of \
             name, measure, max, region, phi, theta_max, sigma, orientation, poses, path, line, \
             eps, gap (did you mean \"gap\"?)",
        ),
        (
            "robot = \"3rpr\"",
            "robot = \"3rp\"",
            "line 1, column 9: robot: unknown robot \"3rp\"; expected one of 3rpr, 3prr, \
             agile-eye, hexapod (did you mean \"3rpr\"?)",
        ),
        (
            "robot = \"3rpr\"",
            "robot = \"3rpr\"\nfamily = \"3rpr\"",
            "line 2, column 1: family: unknown key \"family\"; expected one of robot, requirement, tolerance, clearance",
        ),
    ];
    for (from, to, want) in cases {
        assert!(POSES_FILE.contains(from), "{from}");
        let text = POSES_FILE.replacen(from, to, 1);
        let got = err(&text);
        assert_eq!(&got, want, "file:\n{text}");
        assert!(!got.contains('\n'));
    }
    // Duplicate names.
    let text = format!(
        "{POSES_FILE}{}",
        req("a", "orientation", "1deg", "poses = [[0, 0, 0]]")
    );
    assert_eq!(
        err(&text),
        "line 10, column 8: requirement[2].name: duplicate requirement name \"a\" (also \
         requirement[1])"
    );
    // Spherical: a region is refused.
    let eye = "robot = \"agile-eye\"\n[[requirement]]\nname = \"t\"\nmeasure = \"tilt\"\n\
               max = \"0.02deg\"\nregion = \"disk:0.1\"\n";
    assert_eq!(
        err(eye),
        "line 6, column 10: requirement[1].region: a spherical-3rrr robot is spherical: give \
         theta_max (and sigma), not a region"
    );
    let eye = eye.replace("region = \"disk:0.1\"", "theta_max = \"190deg\"");
    assert_eq!(
        err(&eye),
        "line 6, column 13: requirement[1].theta_max: the largest tilt must be in (0°, 180°), \
         found \"190deg\""
    );
}

#[test]
fn the_parser_never_panics_on_mutated_requirement_files() {
    let full = format!(
        "{POSES_FILE}{}{}",
        req(
            "r",
            "position",
            "1mm",
            "region = \"disk:0.1\"\nphi = \"0..5deg\""
        ),
        req(
            "l",
            "orientation",
            "1deg",
            "line = \"0,0,0..1mm,0,1deg\"\ngap = 0.5"
        )
    );
    let bytes: Vec<char> = full.chars().collect();
    let mut rng = Rng(99);
    let junk = [
        '"', '[', ']', '=', ',', '.', '\n', 'x', '0', '-', ' ', '#', '{',
    ];
    for i in 0..600 {
        let mut c = bytes.clone();
        let k = (rng.unit() * c.len() as f64) as usize % c.len();
        match i % 3 {
            0 => c.truncate(k),
            1 => c[k] = junk[i % junk.len()],
            _ => {
                c.remove(k);
            }
        }
        let text: String = c.into_iter().collect();
        // Either a design or a one-line error; never a panic.
        if let Err(e) = Design::from_toml_str(&text) {
            assert!(!e.to_string().contains('\n'), "{e}\n{text}");
        }
    }
}

// ---------------------------------------------------------------------------------------
// Verdicts and exit codes with `poses` requirements

/// Two poses of the built-in 3-RPR (the reference table's) and their independent maxima.
const P1: [&str; 3] = ["0.05", "0.02", "0deg"];
const P2: [&str; 3] = ["-0.1", "-0.1", "10deg"];

fn p_si(p: [&str; 3]) -> [f64; 3] {
    let f = |s: &str| s.trim_end_matches("deg").parse::<f64>().unwrap();
    [f(p[0]), f(p[1]), f(p[2]).to_radians()]
}

fn poses_target() -> String {
    format!(
        "poses = [[\"{}\", \"{}\", \"{}\"], [\"{}\", \"{}\", \"{}\"]]",
        P1[0], P1[1], P1[2], P2[0], P2[1], P2[2]
    )
}

#[test]
fn exit_0_when_every_requirement_is_proved() {
    let [m1, m2] = [rpr_max(p_si(P1), 2e-4), rpr_max(p_si(P2), 2e-4)];
    let pos = m1[0].max(m2[0]);
    let ori = m1[1].max(m2[1]);
    // The reference table's values (README, "Reference values"): the sampler is right.
    assert!((m2[0] - 1.15850331725e-04).abs() < 1e-14, "{}", m2[0]);
    let d = dir("pass");
    let file = write(
        &d,
        "gate.toml",
        &format!(
            "robot = \"3rpr\"\n{}{}",
            req("pos", "position", &um(1.2 * pos), &poses_target()),
            req(
                "ori",
                "orientation",
                &format!("{:.6}deg", (1.2 * ori).to_degrees()),
                &poses_target()
            )
        ),
    );
    let r = run(&["check", &file, "--format", "json"]);
    r.expect_code(0);
    let j = r.json();
    assert_eq!(j["schema"], "robacc-verify/check/1");
    assert_eq!(j["verdict"], "passed");
    assert_eq!(j["exit_code"], 0);
    for (name, m) in [("pos", pos), ("ori", ori)] {
        let q = requirement(&j, name);
        assert_eq!(q["verdict"], "passed", "{q:#}");
        assert_eq!(q["status"], "certified");
        let (lo, up) = (q["lower"].as_f64().unwrap(), q["upper"].as_f64().unwrap());
        // The certified bounds contain the independent maximum, and upper ≤ max.
        assert!(
            lo <= m * (1.0 + 1e-9) && up >= m * (1.0 - 1e-12),
            "{q:#} vs {m}"
        );
        assert!(up <= q["max"].as_f64().unwrap());
        assert!(q["reason"].is_null());
    }
    // The table: one line per requirement, within 100 columns.
    let r = run(&["check", &file]);
    r.expect_code(0);
    let out = r.stdout();
    assert!(out.lines().all(|l| l.chars().count() <= 100), "{out}");
    assert!(
        out.lines()
            .any(|l| l.starts_with("PASSED") && l.contains("pos")),
        "{out}"
    );
    assert!(out.contains("0 violated, 0 undecided"), "{out}");
}

#[test]
fn exit_1_when_a_requirement_is_proved_violated_with_its_witness() {
    let m2 = rpr_max(p_si(P2), 2e-4);
    let m1 = rpr_max(p_si(P1), 2e-4);
    // The worst pose of the two is P2 (115.9 µm against 81.3 µm).
    assert!(m2[0] > 1.2 * m1[0]);
    let max = 0.8 * m2[0];
    assert!(max > m1[0]);
    let d = dir("violated");
    let file = write(
        &d,
        "gate.toml",
        &format!(
            "robot = \"3rpr\"\n{}",
            req("pos", "position", &um(max), &poses_target())
        ),
    );
    let r = run(&["check", &file, "--format", "json"]);
    r.expect_code(1);
    let j = r.json();
    assert_eq!(j["verdict"], "violated");
    let q = requirement(&j, "pos");
    assert_eq!(q["verdict"], "violated");
    let w = &q["witness"];
    assert_eq!(w["pose_index"], 1, "{w:#}");
    let pose = [
        w["pose"]["x"].as_f64().unwrap(),
        w["pose"]["y"].as_f64().unwrap(),
        w["pose"]["phi"].as_f64().unwrap(),
    ];
    assert_eq!(pose, p_si(P2));
    let t: Vec<f64> = w["offset"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert!(t.iter().all(|t| t.abs() <= 2e-4), "{t:?}");
    // The witness is checked independently: the error there exceeds max.
    let value = w["value"].as_f64().unwrap();
    let indep = rpr_at(pose, &[t[0], t[1], t[2]])[0];
    assert!((indep - value).abs() <= 1e-9 * value, "{indep} vs {value}");
    assert!(indep > max);
    assert_eq!(q["lower"].as_f64().unwrap(), value);
    // The table and stderr print the violating pose and joint errors.
    let r = run(&["check", &file]);
    r.expect_code(1);
    let out = r.stdout();
    assert!(out.contains("VIOLATED"), "{out}");
    let out = out.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(
        out.contains("nominal pose (-100 mm, -100 mm, 10°)")
            && out.contains("joint offsets (-1,+1,+1)·ε"),
        "{out}"
    );
    assert!(
        r.stderr().contains("violated: 1 requirement violated"),
        "{}",
        r.stderr()
    );
}

#[test]
fn exit_3_when_undecided_and_violated_wins() {
    // (a) A pose on the Type 2 circle of the 3-RPR (r = 0.25 m at φ = 0): no bound there.
    // (b) A small region whose worst case, certified with a coarse gap (0.3), straddles a max
    //     10 % above the independent (sampled) maximum; with the gap 0.05 the same max passes.
    let phis = [0.0, 1f64.to_radians(), 2f64.to_radians()];
    let m = rpr_max_over(&disk_poses(0.05, &phis), 0);
    let max = um(1.1 * m);
    let near = "region = \"disk:0.05\"\nphi = \"0deg..2deg\"";
    let d = dir("undecided");
    let coarse = write(
        &d,
        "coarse.toml",
        &format!(
            "robot = \"3rpr\"\n{}{}",
            req(
                "singular",
                "orientation",
                "1deg",
                "poses = [[\"0.25\", \"0\", \"0\"], [\"0.05\", \"0\", \"0\"]]"
            ),
            req("near", "position", &max, &format!("{near}\ngap = 0.3")),
        ),
    );
    let r = run(&["check", &coarse, "--format", "json"]);
    r.expect_code(3);
    let j = r.json();
    assert_eq!(j["verdict"], "undecided");
    let s = requirement(&j, "singular");
    assert_eq!(s["verdict"], "undecided");
    assert!(s["upper"].is_null());
    let why = s["reason"].as_str().unwrap();
    assert!(
        why.starts_with("pose 1 (250 mm, 0 mm, 0°) not certified") && why.contains("singularity"),
        "{why}"
    );
    let n = requirement(&j, "near");
    assert_eq!(n["verdict"], "undecided", "{n:#}");
    let (lo, up) = (n["lower"].as_f64().unwrap(), n["upper"].as_f64().unwrap());
    assert!(lo <= 1.1 * m && up >= 1.1 * m, "[{lo}, {up}] vs {m}");
    assert!(n["reason"].as_str().unwrap().contains("straddle"), "{n:#}");
    // The table prints the reasons.
    let r = run(&["check", &coarse]);
    r.expect_code(3);
    assert!(r.stdout().contains("UNDECIDED"), "{}", r.context());
    assert!(
        r.stderr().contains("undecided: 2 requirements undecided"),
        "{}",
        r.context()
    );

    // With a finer gap the near requirement is proved.
    let fine = write(
        &d,
        "fine.toml",
        &format!(
            "robot = \"3rpr\"\n{}",
            req("near", "position", &max, &format!("{near}\ngap = 0.05"))
        ),
    );
    run(&["check", &fine]).expect_code(0);

    // Undecided and violated together: the proof of a violation wins (exit 1).
    let both = write(
        &d,
        "both.toml",
        &format!(
            "robot = \"3rpr\"\n{}{}",
            req(
                "singular",
                "orientation",
                "1deg",
                "poses = [[\"0.25\", \"0\", \"0\"]]"
            ),
            req(
                "too tight",
                "position",
                &um(0.8 * rpr_max([0.246, 0.0, 0.0], 2e-4)[0]),
                "poses = [[\"0.246\", \"0\", \"0\"]]"
            ),
        ),
    );
    let r = run(&["check", &both, "--format", "json"]);
    r.expect_code(1);
    let j = r.json();
    assert_eq!(requirement(&j, "singular")["verdict"], "undecided");
    assert_eq!(requirement(&j, "too tight")["verdict"], "violated");
}

#[test]
fn exit_2_on_invalid_input() {
    let d = dir("invalid");
    // A bad field: the file, line, column and key on stderr, nothing on stdout.
    let bad = write(
        &d,
        "bad.toml",
        &POSES_FILE.replace("\"position\"", "\"positon\""),
    );
    let r = run(&["check", &bad]);
    r.expect_code(2);
    assert!(r.stdout().is_empty(), "{}", r.context());
    assert!(
        r.stderr().contains(&format!(
            "{bad}:5:11: requirement[1].measure: unknown measure"
        )),
        "{}",
        r.context()
    );
    // An unreachable pose (3-RPR legs reach everywhere but on A_i; the 3-PRR's do not).
    let far = write(
        &d,
        "far.toml",
        "robot = \"3prr\"\n[[requirement]]\nname = \"far\"\nmeasure = \"position\"\nmax = \"1um\"\nposes = [[\"5\", \"0\", \"0\"]]\n",
    );
    let r = run(&["check", &far]);
    r.expect_code(2);
    assert!(
        r.stderr()
            .contains("requirement \"far\": pose 1 (5000 mm, 0 mm, 0°): "),
        "{}",
        r.context()
    );
    // No requirements; a missing file; a missing path file; a bad option.
    let none = write(
        &d,
        "none.toml",
        include_str!("../examples/designs/3rrr.toml"),
    );
    let r = run(&["check", &none]);
    r.expect_code(2);
    assert!(
        r.stderr().contains("no [[requirement]] tables"),
        "{}",
        r.context()
    );
    run(&["check", &d.join("missing.toml").display().to_string()]).expect_code(2);
    let path = write(
        &d,
        "path.toml",
        "robot = \"3rpr\"\n[[requirement]]\nname = \"p\"\nmeasure = \"position\"\nmax = \"1um\"\npath = \"nowhere.csv\"\n",
    );
    let r = run(&["check", &path]);
    r.expect_code(2);
    assert!(
        r.stderr()
            .contains("requirement \"p\": path \"nowhere.csv\": cannot read the file"),
        "{}",
        r.context()
    );
    run(&["check", &far, "--threads", "0"]).expect_code(2);
    let ok = write(&d, "ok.toml", POSES_FILE);
    let r = run(&[
        "check",
        &ok,
        "--junit",
        &d.join("no/such/dir/r.xml").display().to_string(),
    ]);
    r.expect_code(2);
    assert!(
        r.stdout().is_empty() && r.stderr().contains("--junit: cannot write"),
        "{}",
        r.context()
    );
    run(&["check", &far, "--max-time", "soon"]).expect_code(2);
}

#[test]
fn the_example_gate_files_pass_and_fail_as_documented() {
    let r = run(&["check", "examples/designs/gate.toml", "--format", "json"]);
    r.expect_code(0);
    let j = r.json();
    // Each requirement's max is above the independent maximum by a margin.
    for q in j["requirements"].as_array().unwrap() {
        let up = q["upper"].as_f64().unwrap();
        assert!(up < q["max"].as_f64().unwrap(), "{q:#}");
    }
    let pos = rpr_max(p_si(P1), 2e-4)[0].max(rpr_max(p_si(P2), 2e-4)[0]);
    assert!(pos < 150e-6 && pos > 100e-6, "{pos}");
    // The region requirement: its certified upper bound contains the sampled maximum.
    let phis = [0.0, 1f64.to_radians(), 2f64.to_radians()];
    let disk = rpr_max_over(&disk_poses(0.02, &phis), 0);
    let q = requirement(&j, "position over a small working disk");
    assert!(
        q["upper"].as_f64().unwrap() >= disk && disk > 50e-6,
        "{disk} {q:#}"
    );
    // gate-fails.toml: max 100 µm below the 115.85 µm of P2.
    let r = run(&["check", "examples/designs/gate-fails.toml"]);
    r.expect_code(1);
}

#[test]
fn spherical_requirements_against_the_independent_agile_eye() {
    // The reference pose (60°, 25°, 45°) of the Agile Eye, ε = 0.01°: independent maxima of
    // tilt and torsion by dense sampling of the box and refinement.
    let k = AeDd::decimal(["60", "25", "45"], "+,+,+").unwrap();
    let e = [0.01f64.to_radians(); 3];
    let pts = box_points(&e, 6, 30, 60, &mut Rng(5));
    let s = sample_max(&pts, &|t| k.eval(t));
    assert_eq!(s.failures, 0);
    let m: [f64; 2] = std::array::from_fn(|j| {
        refine_max(&|t| k.eval(t).map(|v| v[j]), &e, s.at[j])
            .0
            .max(s.max[j])
    });
    // The reference table's tilt (README, "Reference values").
    assert!((m[0] - 3.82952832089e-04).abs() < 1e-14, "{}", m[0]);
    let arcsec = |v: f64| format!("{:.4}arcsec", v.to_degrees() * 3600.0);
    let pose = "poses = [[\"60deg\", \"25deg\", \"45deg\"]]";
    let d = dir("eye");
    let file = write(
        &d,
        "eye.toml",
        &format!(
            "robot = \"agile-eye\"\n{}{}",
            req("tilt", "tilt", &arcsec(1.2 * m[0]), pose),
            req("torsion", "torsion", &arcsec(0.8 * m[1]), pose),
        ),
    );
    let r = run(&["check", &file, "--format", "json", "--threads", "1"]);
    r.expect_code(1);
    let j = r.json();
    assert_eq!(j["robot"], "agile-eye");
    let t = requirement(&j, "tilt");
    assert_eq!(t["verdict"], "passed", "{t:#}");
    assert!(t["upper"].as_f64().unwrap() >= m[0] * (1.0 - 1e-12));
    let q = requirement(&j, "torsion");
    assert_eq!(q["verdict"], "violated", "{q:#}");
    let w = &q["witness"];
    let off: Vec<f64> = w["offset"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let indep = k.eval(&[off[0], off[1], off[2]]).unwrap()[1];
    assert!(indep > 0.8 * m[1] && (indep - w["value"].as_f64().unwrap()).abs() <= 1e-9 * indep);
    // The table shows the bounds in arcsec, as max was written.
    let r = run(&["check", &file]);
    r.expect_code(1);
    assert!(r.stdout().contains("arcsec (max "), "{}", r.context());
}

// ---------------------------------------------------------------------------------------
// JUnit

#[test]
fn junit_has_one_case_per_requirement_with_failures_errors_and_escaping() {
    let m = rpr_max(p_si(P2), 2e-4)[0];
    let d = dir("junit");
    let weird = "a<b & \"c\" 'd' ]]>";
    let file = write(
        &d,
        "gate.toml",
        &format!(
            "robot = \"3rpr\"\n{}{}{}",
            req(
                "passes",
                "position",
                &um(1.2 * m),
                "poses = [[\"-0.1\", \"-0.1\", \"10deg\"]]"
            ),
            req(
                weird,
                "position",
                &um(0.8 * m),
                "poses = [[\"-0.1\", \"-0.1\", \"10deg\"]]"
            ),
            req(
                "singular",
                "orientation",
                "1deg",
                "poses = [[\"0.25\", \"0\", \"0\"]]"
            ),
        ),
    );
    let xml = d.join("report.xml");
    let r = run(&["check", &file, "--junit", &xml.display().to_string()]);
    r.expect_code(1);
    let text = std::fs::read_to_string(&xml).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
    let suites: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("testsuite"))
        .collect();
    assert_eq!(suites.len(), 1, "{text}");
    let s = suites[0];
    assert_eq!(s.attribute("tests"), Some("3"));
    assert_eq!(s.attribute("failures"), Some("1"));
    assert_eq!(s.attribute("errors"), Some("1"));
    let cases: Vec<_> = s
        .children()
        .filter(|n| n.has_tag_name("testcase"))
        .collect();
    assert_eq!(cases.len(), 3);
    let names: Vec<&str> = cases.iter().map(|c| c.attribute("name").unwrap()).collect();
    assert_eq!(names, ["passes", weird, "singular"]);
    fn child<'a, 'i>(c: roxmltree::Node<'a, 'i>, tag: &str) -> Option<roxmltree::Node<'a, 'i>> {
        c.children().find(|n| n.has_tag_name(tag))
    }
    assert!(child(cases[0], "failure").is_none() && child(cases[0], "error").is_none());
    let f = child(cases[1], "failure").expect("a failure element");
    assert_eq!(f.attribute("type"), Some("violated"));
    let msg = f.attribute("message").unwrap();
    assert!(
        msg.contains("nominal pose (-100 mm, -100 mm, 10°)") && msg.contains("·ε"),
        "{msg}"
    );
    assert!(f.text().unwrap().contains("> max"), "{text}");
    let e = child(cases[2], "error").expect("an error element");
    assert_eq!(e.attribute("type"), Some("undecided"));
    assert!(
        e.attribute("message").unwrap().contains("singularity"),
        "{text}"
    );
    // Escaped in the file, not only parsed: the raw name never appears unescaped.
    assert!(
        !text.contains(weird) && text.contains("a&lt;b &amp;"),
        "{text}"
    );
}

// ---------------------------------------------------------------------------------------
// The library API directly

#[test]
fn the_library_decides_like_the_command_line() {
    let m = rpr_max(p_si(P1), 2e-4);
    let text = format!(
        "robot = \"3rpr\"\n{}{}",
        req(
            "pos",
            "position",
            &um(1.2 * m[0]),
            "poses = [[\"0.05\", \"0.02\", \"0\"]]"
        ),
        req(
            "ori",
            "orientation",
            &format!("{:.6}deg", (0.8 * m[1]).to_degrees()),
            "poses = [[\"0.05\", \"0.02\", \"0\"]]"
        ),
    );
    let d = Design::from_toml_str(&text).unwrap();
    let robot = gate::robot_of(&d).unwrap();
    let rep = gate::check(&robot, &d.requirements, &GateOptions::default()).unwrap();
    assert_eq!(rep.results[0].verdict, Verdict::Passed);
    assert_eq!(rep.results[1].verdict, Verdict::Violated);
    assert_eq!(rep.verdict(), Verdict::Violated);
    assert_eq!(rep.exit_code(), 1);
    assert_eq!(rep.counts(), (1, 1, 0));
    let w = rep.results[1].witness.as_ref().unwrap();
    let indep = rpr_at(
        [w.pose[0], w.pose[1], w.pose[2]],
        &[w.offset[0], w.offset[1], w.offset[2]],
    )[1];
    assert!(indep > 0.8 * m[1] && (indep - w.value).abs() <= 1e-9 * indep);
}

// ---------------------------------------------------------------------------------------
// Region and path requirements (need the region engine, `certify_worst`)

/// The independent maximum of a measure over sampled nominal poses of the 3-RPR.
fn rpr_max_over(poses: &[[f64; 3]], measure: usize) -> f64 {
    poses
        .iter()
        .map(|p| rpr_max(*p, 2e-4)[measure])
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Poses of the disk `r ≤ radius` at the orientations `phis` (rad): a polar grid with the
/// boundary circle sampled densely (the maxima lie near it, towards the singular circle).
fn disk_poses(radius: f64, phis: &[f64]) -> Vec<[f64; 3]> {
    let mut out = Vec::new();
    for &phi in phis {
        for k in 0..=4 {
            let r = radius * k as f64 / 4.0;
            let n = if k == 0 { 1 } else { 12 * k };
            for j in 0..n {
                let a = std::f64::consts::TAU * j as f64 / n as f64;
                out.push([r * a.cos(), r * a.sin(), phi]);
            }
        }
    }
    out
}

#[test]
fn region_requirements_pass_and_fail_against_dense_sampling() {
    // A region the engine decides quickly at a 5 % gap (the engine's bounds tighten only
    // linearly with the cell size: see the README), ±20 % around the sampled maximum.
    let phis = [0.0, 1f64.to_radians(), 2f64.to_radians()];
    let poses = disk_poses(0.05, &phis);
    let pos = rpr_max_over(&poses, 0);
    let d = dir("region");
    let target = "region = \"disk:0.05\"\nphi = \"0deg..2deg\"\ngap = 0.05";
    let file = write(
        &d,
        "region.toml",
        &format!(
            "robot = \"3rpr\"\n{}{}{}",
            req("above", "position", &um(1.2 * pos), target),
            req("below", "position", &um(0.8 * pos), target),
            req(
                "singular",
                "position",
                "10mm",
                "region = \"disk:0.25\"\nphi = \"0deg\""
            ),
        ),
    );
    let r = run(&["check", &file, "--format", "json", "--max-time", "10s"]);
    r.expect_code(1);
    let j = r.json();
    let a = requirement(&j, "above");
    assert_eq!(a["verdict"], "passed", "{a:#}");
    assert!(a["upper"].as_f64().unwrap() >= pos * (1.0 - 1e-12));
    let b = requirement(&j, "below");
    assert_eq!(b["verdict"], "violated", "{b:#}");
    let w = &b["witness"];
    let pose = [
        w["pose"]["x"].as_f64().unwrap(),
        w["pose"]["y"].as_f64().unwrap(),
        w["pose"]["phi"].as_f64().unwrap(),
    ];
    assert!(
        pose[0].hypot(pose[1]) <= 0.05 + 1e-12
            && (-1e-12..=2f64.to_radians() + 1e-12).contains(&pose[2]),
        "{pose:?}"
    );
    let t: Vec<f64> = w["offset"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let indep = rpr_at(pose, &[t[0], t[1], t[2]])[0];
    assert!(indep > 0.8 * pos && (indep - w["value"].as_f64().unwrap()).abs() <= 1e-9 * indep);
    // The disk of radius 0.25 m touches the singular circle at φ = 0: refused.
    let s = requirement(&j, "singular");
    assert_eq!(s["verdict"], "undecided", "{s:#}");
    assert!(s["upper"].is_null());
}

#[test]
fn path_and_line_requirements_pass_and_fail_against_fine_sampling() {
    // A polyline (0, 0, 0) → (0.1, 0.05, 5°) → (0.15, -0.05, 10°), sampled finely.
    let v = [
        [0.0, 0.0, 0.0],
        [0.1, 0.05, 5f64.to_radians()],
        [0.15, -0.05, 10f64.to_radians()],
    ];
    let mut samples = Vec::new();
    for s in 0..2 {
        for k in 0..=40 {
            let f = k as f64 / 40.0;
            samples.push(std::array::from_fn(|c| {
                v[s][c] + f * (v[s + 1][c] - v[s][c])
            }));
        }
    }
    let pos = rpr_max_over(&samples, 0);
    let ori = rpr_max_over(&samples[..41], 1);
    let d = dir("path");
    std::fs::create_dir_all(d.join("paths")).unwrap();
    write(
        &d,
        "paths/pick.csv",
        "# a pick path\nx,y,phi\n0,0,0\n100mm,50mm,5deg\n150mm,-50mm,10deg\n",
    );
    let file = write(
        &d,
        "path.toml",
        &format!(
            "robot = \"3rpr\"\n{}{}{}",
            req(
                "path above",
                "position",
                &um(1.2 * pos),
                "path = \"paths/pick.csv\""
            ),
            req(
                "path below",
                "position",
                &um(0.8 * pos),
                "path = \"paths/pick.csv\""
            ),
            req(
                "line above",
                "orientation",
                &format!("{:.6}deg", (1.2 * ori).to_degrees()),
                "line = \"0,0,0..100mm,50mm,5deg\""
            ),
        ),
    );
    // Run from elsewhere: the path is relative to the design file.
    let r = run(&["check", &file, "--format", "json"]);
    r.expect_code(1);
    let j = r.json();
    assert_eq!(requirement(&j, "path above")["verdict"], "passed");
    assert_eq!(requirement(&j, "line above")["verdict"], "passed");
    let b = requirement(&j, "path below");
    assert_eq!(b["verdict"], "violated", "{b:#}");
    assert!(b["witness"]["along"]["segment"].as_u64().unwrap() <= 1);
}

// ---------------------------------------------------------------------------------------
// The hexapod (six joints): `poses` targets

#[path = "common/hexapod.rs"]
mod hx;

/// Poses of the hexapod as written (`x, y, z` in mm, angles in degrees): the README's
/// example pose and two of the workspace grid of README "The hexapod", where the maxima are
/// proved to be at corners of the joint box.
const HEX_POSES: [[&str; 6]; 3] = [
    ["0", "0", "500", "0", "5", "0"],
    ["50", "-50", "450", "120", "15", "-30"],
    ["-50", "0", "550", "300", "10", "30"],
];

/// How the table prints each of [`HEX_POSES`].
const HEX_POSE_TEXTS: [&str; 3] = [
    "(0 mm, 0 mm, 500 mm, 0°, 5°, 0°)",
    "(50 mm, -50 mm, 450 mm, 120°, 15°, -30°)",
    "(-50 mm, 0 mm, 550 mm, 300°, 10°, 30°)",
];

const HEX_KEYS: [&str; 3] = ["position", "tilt", "torsion"];

/// A pose of [`HEX_POSES`] in SI (m, rad).
fn hex_si(p: &[&str; 6]) -> [f64; 6] {
    std::array::from_fn(|k| {
        let v: f64 = p[k].parse().unwrap();
        if k < 3 {
            v / 1e3
        } else {
            v.to_radians()
        }
    })
}

/// The `poses = [...]` line of [`HEX_POSES`].
fn hex_poses_target() -> String {
    let one = |p: &[&str; 6]| {
        let v: Vec<String> = (0..6)
            .map(|k| format!("\"{}{}\"", p[k], if k < 3 { "mm" } else { "deg" }))
            .collect();
        format!("[{}]", v.join(", "))
    };
    let all: Vec<String> = HEX_POSES.iter().map(one).collect();
    format!("poses = [{}]", all.join(", "))
}

/// The independent maximum of each measure (position, tilt, torsion) over the 64 corners of
/// the box `|t_k| ≤ eps` at each pose of [`HEX_POSES`] (`tests/common/hexapod.rs`: Newton on
/// `(p, R)`): a lower bound of the true maximum, equal to it where it is at a corner.
fn hex_corner_max(eps: f64) -> [[f64; 3]; 3] {
    let h = hx::reference();
    let corners = hx::box_points(eps, 0, 0, &mut hx::Rng(1));
    assert_eq!(corners.len(), 64);
    HEX_POSES.map(|p| {
        hx::sampled_max(&h, &hx::pose(hex_si(&p)), &corners).expect("independent DK converges")
    })
}

/// The independent error `(position, tilt, torsion)` at joint offsets `t` of a pose (SI).
fn hex_at(p: [f64; 6], t: &[f64]) -> [f64; 3] {
    let h = hx::reference();
    let x0 = hx::pose(p);
    let q0 = h.ik(&x0);
    let q: [f64; 6] = std::array::from_fn(|i| q0[i] + t[i]);
    hx::errors(&x0, &h.dk(&q, &x0).expect("independent DK converges"))
}

fn arcsec(v: f64) -> String {
    format!("{:.4}arcsec", v.to_degrees() * 3600.0)
}

fn offsets(w: &Value) -> Vec<f64> {
    w["offset"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect()
}

#[test]
fn hexapod_requirements_pass_above_the_independent_corner_maxima() {
    let m = hex_corner_max(10e-6);
    let worst: [f64; 3] = std::array::from_fn(|j| m.iter().map(|p| p[j]).fold(0.0, f64::max));
    assert!(worst[0] > 10e-6 && worst[0] < 100e-6, "{worst:?}");
    let target = hex_poses_target();
    let d = dir("hexapod-pass");
    let file = write(
        &d,
        "hexapod.toml",
        &format!(
            "robot = \"hexapod\"\n{}{}{}",
            req("pos", "position", &um(1.5 * worst[0]), &target),
            req("tilt", "tilt", &arcsec(1.5 * worst[1]), &target),
            req(
                "torsion",
                "torsion",
                &arcsec(1.5 * worst[2]),
                &format!(
                    "{target}\neps = [\"10um\", \"10um\", \"10um\", \"10um\", \"10um\", \"10um\"]"
                )
            ),
        ),
    );
    let r = run(&["check", &file, "--format", "json"]);
    r.expect_code(0);
    let j = r.json();
    assert_eq!(j["robot"], "hexapod");
    assert_eq!(j["verdict"], "passed");
    for (k, name) in ["pos", "tilt", "torsion"].into_iter().enumerate() {
        let q = requirement(&j, name);
        assert_eq!(q["verdict"], "passed", "{q:#}");
        assert_eq!(q["measure"], HEX_KEYS[k]);
        assert_eq!(q["status"], "certified");
        assert_eq!(q["evaluated"], 3);
        let (lo, up) = (q["lower"].as_f64().unwrap(), q["upper"].as_f64().unwrap());
        // The certified maximum is at least the independent corner maximum, at most max; the
        // corners are where the maxima are (README), so the bounds meet it.
        assert!(up >= worst[k] * (1.0 - 1e-9), "{q:#} vs {}", worst[k]);
        assert!(up <= q["max"].as_f64().unwrap());
        assert!(
            (lo - worst[k]).abs() <= 1e-9 * worst[k],
            "{q:#} vs {}",
            worst[k]
        );
        // The witness is re-evaluated independently.
        let w = &q["witness"];
        let i = w["pose_index"].as_u64().unwrap() as usize;
        let t = offsets(w);
        assert_eq!(t.len(), 6);
        assert!(t.iter().all(|t| t.abs() <= 10e-6), "{t:?}");
        let indep = hex_at(hex_si(&HEX_POSES[i]), &t)[k];
        assert!((indep - lo).abs() <= 1e-9 * lo, "{indep} vs {lo}");
    }
    // The table: one line per requirement, within 100 columns.
    let r = run(&["check", &file]);
    r.expect_code(0);
    let out = r.stdout();
    assert!(out.starts_with("robot hexapod: 3 requirements"), "{out}");
    assert!(out.lines().all(|l| l.chars().count() <= 100), "{out}");
    assert!(out.contains("3 passed, 0 violated, 0 undecided"), "{out}");
}

#[test]
fn hexapod_requirement_violated_with_its_six_coordinate_witness() {
    let m = hex_corner_max(10e-6);
    // The worst pose for the position error, well apart from the others.
    let (worst, wm) = (0..3)
        .map(|i| (i, m[i][0]))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    let max = 0.5 * wm;
    let d = dir("hexapod-violated");
    let file = write(
        &d,
        "hexapod.toml",
        &format!(
            "robot = \"hexapod\"\n{}{}",
            req("pos", "position", &um(max), &hex_poses_target()),
            req(
                "tilt",
                "tilt",
                &arcsec(1.5 * m[1][1]),
                "poses = [[\"50mm\", \"-50mm\", \"450mm\", \"120deg\", \"15deg\", \"-30deg\"]]"
            ),
        ),
    );
    let junit = d.join("junit.xml");
    let r = run(&[
        "check",
        &file,
        "--format",
        "json",
        "--junit",
        &junit.display().to_string(),
    ]);
    r.expect_code(1);
    let j = r.json();
    assert_eq!(j["verdict"], "violated");
    assert_eq!(j["counts"]["passed"], 1);
    assert_eq!(j["counts"]["violated"], 1);
    let q = requirement(&j, "pos");
    assert_eq!(q["verdict"], "violated", "{q:#}");
    let w = &q["witness"];
    assert_eq!(w["pose_index"], worst, "{w:#}");
    // Six pose coordinates, the pose as written (SI).
    let labels = ["x", "y", "z", "phi", "theta", "sigma"];
    let pose_obj = w["pose"].as_object().unwrap();
    assert_eq!(pose_obj.len(), 6, "{w:#}");
    let p = hex_si(&HEX_POSES[worst]);
    for (k, l) in labels.iter().enumerate() {
        let v = pose_obj[*l].as_f64().unwrap();
        assert!((v - p[k]).abs() <= 1e-15, "{l}: {v} vs {}", p[k]);
    }
    let t = offsets(w);
    assert_eq!(t.len(), 6);
    assert!(t.iter().all(|t| t.abs() <= 10e-6), "{t:?}");
    // The witness is checked independently: the error there exceeds max.
    let value = w["value"].as_f64().unwrap();
    let indep = hex_at(p, &t)[0];
    assert!((indep - value).abs() <= 1e-9 * value, "{indep} vs {value}");
    assert!(indep > max);
    assert_eq!(q["lower"].as_f64().unwrap(), value);
    // The table, stderr and the JUnit failure print the violating pose (six coordinates) and
    // the six joint offsets.
    let r = run(&["check", &file]);
    r.expect_code(1);
    let flat = |s: &str| s.split_whitespace().collect::<Vec<_>>().join(" ");
    let out = flat(&r.stdout());
    let at = format!(
        "nominal pose {} (pose {})",
        HEX_POSE_TEXTS[worst],
        worst + 1
    );
    assert!(out.contains("VIOLATED") && out.contains(&at), "{out}");
    let err = r.stderr();
    assert!(
        err.contains("violated: 1 requirement violated; requirement \"pos\"") && err.contains(&at),
        "{err}"
    );
    let offsets_text = out
        .split("joint offsets (")
        .nth(1)
        .and_then(|s| s.split(")·ε").next())
        .unwrap_or_else(|| panic!("{out}"));
    assert_eq!(offsets_text.split(',').count(), 6, "{out}");
    let xml = std::fs::read_to_string(&junit).unwrap();
    assert!(
        xml.contains("<failure") && xml.contains(HEX_POSE_TEXTS[worst]),
        "{xml}"
    );
}

#[test]
fn hexapod_json_has_six_pose_coordinates_and_six_joints() {
    let target = "poses = [[\"0\", \"0\", \"500mm\", \"0\", \"5deg\", \"0\"]]\neps = [\"10um\", \"10um\", \"10um\", \"10um\", \"10um\", \"20um\"]";
    let d = dir("hexapod-json");
    let file = write(
        &d,
        "hexapod.toml",
        &format!(
            "robot = \"hexapod\"\n{}",
            req("tilt", "tilt", "1deg", target)
        ),
    );
    let r = run(&["check", &file, "--format", "json"]);
    r.expect_code(0);
    let j = r.json();
    assert_eq!(j["schema"], "robacc-verify/check/1");
    let units = &j["units"];
    let pose_units: Vec<(&str, &str)> = ["x", "y", "z", "phi", "theta", "sigma"]
        .iter()
        .map(|l| (*l, units["pose"][*l].as_str().unwrap()))
        .collect();
    assert_eq!(
        pose_units,
        [
            ("x", "m"),
            ("y", "m"),
            ("z", "m"),
            ("phi", "rad"),
            ("theta", "rad"),
            ("sigma", "rad")
        ]
    );
    assert_eq!(units["pose"].as_object().unwrap().len(), 6);
    assert_eq!(
        units["joints"],
        serde_json::json!(["m", "m", "m", "m", "m", "m"])
    );
    let q = requirement(&j, "tilt");
    assert_eq!(q["unit"], "rad");
    assert_eq!(q["target"]["kind"], "poses");
    let p = q["target"]["poses"].as_array().unwrap();
    assert_eq!(p.len(), 1);
    assert_eq!(p[0].as_array().unwrap().len(), 6);
    assert_eq!(p[0][2].as_f64(), Some(0.5));
    assert_eq!(q["eps"].as_array().unwrap().len(), 6);
    assert_eq!(q["eps"][5].as_f64(), Some(2e-5));
    let w = &q["witness"];
    assert_eq!(w["pose"].as_object().unwrap().len(), 6, "{w:#}");
    assert_eq!(w["pose"]["z"].as_f64(), Some(0.5));
    assert!((w["pose"]["theta"].as_f64().unwrap() - 5f64.to_radians()).abs() <= 1e-16);
    assert_eq!(offsets(w).len(), 6);
    assert_eq!(w["pose_index"], 0);
    assert!(w["along"].is_null());
    // The library's witness: the whole pose.
    let design = Design::load(Path::new(&file)).unwrap();
    let robot = gate::robot_of(&design).unwrap();
    let rep = gate::check(&robot, &design.requirements, &GateOptions::default()).unwrap();
    let w = rep.results[0].witness.as_ref().unwrap();
    assert_eq!(w.pose.len(), 6);
    assert_eq!(w.pose[..3], [0.0, 0.0, 0.5]);
    assert!((w.pose[4] - 5f64.to_radians()).abs() <= 1e-16);
}

#[test]
fn hexapod_design_files_take_requirements_and_round_trip() {
    // A full gough-stewart design file (the built-in's) with [[requirement]] tables.
    let base = std::fs::read_to_string("src/design/builtin/hexapod.toml").unwrap();
    let m = hex_corner_max(10e-6);
    let text = format!(
        "{base}{}",
        req(
            "pos",
            "position",
            &um(1.5 * m[0][0]),
            "poses = [[\"0\", \"0\", \"500mm\", \"0\", \"5deg\", \"0\"]]\neps = \"10um\""
        )
    );
    let d = Design::from_toml_str(&text).unwrap();
    assert_eq!(d.builtin(), None);
    assert_eq!(d.requirements.len(), 1);
    let r = &d.requirements[0];
    let Target::Poses(p) = &r.target else {
        panic!("{:?}", r.target)
    };
    assert_eq!(p[0].len(), 6);
    assert_eq!(p[0][2].f, 0.5);
    assert_eq!(r.eps.unwrap().len(), 6);
    let again = Design::from_toml_str(&d.to_toml_string()).unwrap();
    assert_eq!(again.requirements, d.requirements);
    assert!(again == d);
    let dd = dir("hexapod-design");
    let file = write(&dd, "design.toml", &text);
    let r = run(&["check", &file, "--format", "json"]);
    r.expect_code(0);
    let j = r.json();
    let q = requirement(&j, "pos");
    assert!(
        q["upper"].as_f64().unwrap() >= m[0][0] * (1.0 - 1e-9),
        "{q:#}"
    );
    // The example file passes.
    run(&["check", "examples/designs/hexapod-gate.toml"]).expect_code(0);
}

#[test]
fn hexapod_region_line_and_cap_requirements_are_decided() {
    // A square of positions at one height (orientation 0): its worst position error is at a
    // corner, 24.5387 µm (independently: the sampled maximum over the joint box's corners at
    // (5, −5, 500) mm); 30 µm passes, 20 µm is violated there. A line and a cap of tilts
    // against generous limits pass.
    let h = hx::reference();
    let corner = hx::sampled_max(
        &h,
        &hx::pose([0.005, -0.005, 0.5, 0.0, 0.0, 0.0]),
        &hx::box_points(1e-5, 0, 0, &mut hx::Rng(1)),
    )
    .unwrap()[0];
    assert!((corner - 24.5387e-6).abs() < 1e-10, "{corner:e}");
    let square = "region = \"box:-5mm,5mm,-5mm,5mm,500mm,500mm\"\ngap = 1e-2";
    let d = dir("hexapod-sets");
    let file = write(
        &d,
        "hexapod.toml",
        &format!(
            "robot = \"hexapod\"\n{}{}{}{}",
            req("square", "position", "30um", square),
            req("square-tight", "position", "20um", square),
            req(
                "line",
                "tilt",
                "1deg",
                "line = \"0,0,0.5,0,0,0..1cm,0,0.5,0,1deg,0\"\ngap = 1e-2"
            ),
            req(
                "cap",
                "torsion",
                "1deg",
                "region = \"box:0,0,0,0,0.5,0.5\"\ntheta_max = \"1deg\"\ngap = 0.1"
            ),
        ),
    );
    let r = run(&["check", &file, "--format", "json"]);
    r.expect_code(1);
    let j = r.json();
    let q = requirement(&j, "square");
    assert_eq!(q["verdict"], "passed", "{q:#}");
    assert_eq!(q["target"]["kind"], "spatial", "{q:#}");
    let up = q["upper"].as_f64().unwrap();
    assert!(corner <= up * (1.0 + 1e-9) && up <= 30e-6, "{q:#}");
    let q = requirement(&j, "square-tight");
    assert_eq!(q["verdict"], "violated", "{q:#}");
    let lo = q["lower"].as_f64().unwrap();
    assert!(lo > 20e-6 && lo <= corner * (1.0 + 1e-9), "{q:#}");
    assert_eq!(q["witness"]["pose"].as_object().unwrap().len(), 6, "{q:#}");
    assert_eq!(requirement(&j, "line")["verdict"], "passed");
    assert_eq!(requirement(&j, "cap")["verdict"], "passed");
    // Round trip of the new keys.
    let design = Design::load(Path::new(&file)).unwrap();
    let again = Design::from_toml_str(&design.to_toml_string()).unwrap();
    assert_eq!(again.requirements, design.requirements);
    // Mistakes name the entry.
    for (target, entry, message) in [
        (
            "region = \"disk:10mm\"",
            "requirement[1].region",
            "expected box:x0,x1,y0,y1,z0,z1",
        ),
        (
            "region = \"box:0,0,0,0,0.5,0.5\"\nphi = \"0\"",
            "requirement[1].phi",
            "phi does not apply to a robot of six pose coordinates",
        ),
        (
            "region = \"box:0,0,0,0,0.5,0.5\"\norientation = \"0,0\"",
            "requirement[1].orientation",
            "expected φ,θ,σ",
        ),
        (
            "orientation = \"0,0,0\"\nposes = [[0, 0, 0.5, 0, 0, 0]]",
            "requirement[1].orientation",
            "orientation goes with region",
        ),
    ] {
        let file = write(
            &d,
            "bad.toml",
            &format!(
                "robot = \"hexapod\"\n{}",
                req("reach", "position", "20um", target)
            ),
        );
        let r = run(&["check", &file]);
        r.expect_code(2);
        assert!(r.stdout().is_empty(), "{}", r.context());
        let e = r.stderr();
        assert!(
            e.contains(entry) && e.contains(message) && e.lines().count() == 1,
            "{target}: {}",
            r.context()
        );
    }
    let e = err(&format!(
        "robot = \"3rpr\"\n{}",
        req(
            "o",
            "position",
            "20um",
            "region = \"disk:1mm\"\norientation = \"0,0,0\""
        )
    ));
    assert!(
        e.contains("orientation (φ,θ,σ) is for robots of six pose coordinates"),
        "{e}"
    );
    // Other hexapod mistakes: a 3-RPR measure, three coordinates, three ε.
    let cases = [
        (
            "measure = \"orientation\"\nmax = \"1deg\"\nposes = [[0, 0, 0.5, 0, 0, 0]]",
            "unknown measure \"orientation\"; expected one of position, tilt, torsion",
        ),
        (
            "measure = \"tilt\"\nmax = \"1deg\"\nposes = [[0, 0, 0.5]]",
            "expected a pose: an array of six quantities (x, y, z, phi, theta, sigma), found an \
             array of 3 values",
        ),
        (
            "measure = \"tilt\"\nmax = \"1deg\"\neps = [\"1um\", \"1um\", \"1um\"]\nposes = [[0, 0, 0.5, 0, 0, 0]]",
            "expected one quantity, or an array of six, found an array of 3 values",
        ),
    ];
    for (body, message) in cases {
        let e = err(&format!(
            "robot = \"hexapod\"\n[[requirement]]\nname = \"x\"\n{body}\n"
        ));
        assert!(e.contains(message), "{e}");
    }
    // The library refuses a planar region given to a robot of six joints (parsed for a
    // planar robot): no study is run.
    let planar = Design::from_toml_str(&format!(
        "robot = \"3rpr\"\n{}",
        req("disk", "position", "20um", "region = \"disk:10mm\"")
    ))
    .unwrap();
    let hexapod = robacc_verify::certify::robots::Robot::by_name("hexapod", None).unwrap();
    let e = gate::check(&hexapod, &planar.requirements, &GateOptions::default())
        .expect_err("refused")
        .to_string();
    assert!(e.starts_with("requirement \"disk\": "), "{e}");
}
