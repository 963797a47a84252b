//! The command line, end to end: runs the real `robacc-verify` binary and checks exit codes,
//! the JSON schema, the table, the reference values and the handling of bad input.

use std::process::{Command, Output, Stdio};

use serde_json::Value;

/// One run of the binary, with everything needed to explain a failure.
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
    fn code(&self) -> Option<i32> {
        self.out.status.code()
    }
    /// The command, exit status, stdout and stderr, for failure messages.
    fn context(&self) -> String {
        format!(
            "command: robacc-verify {}\nexit status: {}\n--- stdout ---\n{}\n--- stderr ---\n{}",
            self.args
                .iter()
                .map(|a| format!("'{a}'"))
                .collect::<Vec<_>>()
                .join(" "),
            self.out.status,
            self.stdout(),
            self.stderr()
        )
    }
    #[track_caller]
    fn check(&self, ok: bool, what: &str) {
        assert!(ok, "{what}\n{}", self.context());
    }
    #[track_caller]
    fn expect_code(&self, code: i32) -> &Run {
        self.check(
            self.code() == Some(code),
            &format!("expected exit code {code}"),
        );
        self.check(!self.stderr().contains("panicked"), "a panic");
        self
    }
    /// stdout parsed as one JSON document (nothing else may be printed there).
    #[track_caller]
    fn json(&self) -> Value {
        match serde_json::from_str(&self.stdout()) {
            Ok(v) => v,
            Err(e) => panic!("stdout is not one JSON document: {e}\n{}", self.context()),
        }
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

/// `pose --robot R --pose P <extra> --format json`.
fn pose_json(robot: &str, pose: &str, extra: &[&str]) -> Run {
    let mut a = vec!["pose", "--robot", robot, "--pose", pose];
    a.extend_from_slice(extra);
    a.extend_from_slice(&["--format", "json"]);
    run(&a)
}

fn num(r: &Run, v: &Value, path: &str) -> f64 {
    let x = v.pointer(path).and_then(Value::as_f64);
    r.check(x.is_some(), &format!("{path} is not a number"));
    x.unwrap()
}

fn three_numbers(r: &Run, v: &Value, path: &str) {
    let a = v.pointer(path).and_then(Value::as_array);
    r.check(
        a.is_some_and(|a| a.len() == 3 && a.iter().all(Value::is_number)),
        &format!("{path} is not an array of 3 numbers"),
    );
}

/// The documented JSON shape (schema `robacc-verify/pose/1`, see `PoseReport`):
/// `{"schema","version","design","robot","units","pose","eps","q0","measures":{key: M}}` with
/// `M = {"unit","lower","upper","gap","rel_gap","status","witness","corner","stats"}`, all
/// certified; `units` names the unit of every pose coordinate, joint and measure.
fn check_shape(r: &Run, robot: &str, labels: [&str; 3], keys: [&str; 2]) -> Value {
    let v = r.json();
    r.check(v["schema"] == "robacc-verify/pose/1", "schema");
    r.check(v["version"] == env!("CARGO_PKG_VERSION"), "tool version");
    r.check(v["design"]["name"] == robot, "design name");
    r.check(v["design"]["family"].is_string(), "design family");
    r.check(v["robot"] == robot, "robot");
    let (pose_units, joint_unit, measure_units): (&[&str], &str, &[&str]) = match robot {
        "agile-eye" => (&["rad"; 3], "rad", &["rad", "rad"]),
        "3prr" => (&["m", "m", "rad"], "m", &["m", "rad"]),
        _ => (&["m", "m", "rad"], "rad", &["m", "rad"]),
    };
    for (l, u) in labels.iter().zip(pose_units) {
        num(r, &v, &format!("/pose/{l}"));
        r.check(v["units"]["pose"][l] == *u, &format!("unit of pose {l}"));
    }
    for k in 0..3 {
        r.check(v["units"]["joints"][k] == joint_unit, "joint unit");
        r.check(num(r, &v, &format!("/eps/{k}")) > 0.0, "eps > 0");
    }
    for (k, u) in keys.iter().zip(measure_units) {
        r.check(v["units"]["measures"][k] == *u, "measure unit");
        r.check(v["measures"][k]["unit"] == *u, "measure's own unit");
        r.check(
            v["measures"][k]["stats"]["elapsed_s"].is_number()
                && v["measures"][k]["stats"].get("elapsed").is_none(),
            "elapsed_s inside stats",
        );
    }
    r.check(num(r, &v, "/elapsed_s") >= 0.0, "elapsed_s");
    r.check(v.get("eps_per_joint").is_none(), "one eps field");
    three_numbers(r, &v, "/eps");
    three_numbers(r, &v, "/q0");
    r.check(v["status"] == "certified", "overall status");
    let measures = v["measures"].as_object();
    r.check(
        measures.is_some_and(|m| m.len() == 2 && keys.iter().all(|k| m.contains_key(*k))),
        &format!("measures must have exactly the keys {keys:?}"),
    );
    for k in keys {
        let m = format!("/measures/{k}");
        let lower = num(r, &v, &format!("{m}/lower"));
        let upper = num(r, &v, &format!("{m}/upper"));
        r.check(
            0.0 < lower && lower <= upper,
            &format!("{k}: 0 < lower <= upper"),
        );
        r.check(
            v[&"measures"][k]["status"] == "certified",
            &format!("{k} status"),
        );
        three_numbers(r, &v, &format!("{m}/witness/q"));
        three_numbers(r, &v, &format!("{m}/witness/offset"));
        r.check(
            num(r, &v, &format!("{m}/witness/value")) == lower,
            "witness value",
        );
        num(r, &v, &format!("{m}/corner/value"));
        three_numbers(r, &v, &format!("{m}/corner/offset"));
        let signs = v
            .pointer(&format!("{m}/corner/signs"))
            .and_then(Value::as_str);
        r.check(
            signs.is_some_and(|s| s.len() == 3 && s.chars().all(|c| c == '+' || c == '-')),
            &format!("{k}: corner signs"),
        );
    }
    v
}

#[test]
fn json_shape_3rpr() {
    let r = pose_json("3rpr", "0.05,-0.03,10deg", &[]);
    r.expect_code(0);
    let v = check_shape(&r, "3rpr", ["x", "y", "phi"], ["position", "orientation"]);
    r.check(v["eps"][0] == 2e-4, "reference eps of 3rpr");
    r.check(v.get("working_mode").is_none(), "no working mode for 3rpr");
}

#[test]
fn json_shape_3prr() {
    let r = pose_json("3prr", "0.1,0,0", &[]);
    r.expect_code(0);
    let v = check_shape(&r, "3prr", ["x", "y", "phi"], ["position", "orientation"]);
    r.check(v["eps"][2] == 1e-5, "reference eps of 3prr");
}

#[test]
fn json_shape_agile_eye() {
    let r = pose_json(
        "agile-eye",
        "30deg,20deg,60deg",
        &["--working-mode", "+,-,+"],
    );
    r.expect_code(0);
    let v = check_shape(
        &r,
        "agile-eye",
        ["phi", "theta", "sigma"],
        ["tilt", "torsion"],
    );
    r.check(v["working_mode"] == "+,-,+", "working mode");
}

/// the independent reference values (README, "Reference values"): a certificate `[lower, upper]` must satisfy
/// `lower <= value (1 + 1e-9)` and `upper >= value (1 - 1e-12)`.
///
/// Erratum: for 3prr at (−0.05, 0.15, 10°) the table's sampled values are misrounded in
/// their last digits (by 7e-12 relative for the position, beyond the table's own 1e-12). The
/// maxima are at the corners (−,+,+) and (+,+,+); the direct kinematics solved there in
/// 40-digit arithmetic (mpmath, Newton on the equations of MODELS.md) gives
/// 1.3755653357804982e-5 and 8.783397895725086e-5, inside the IBEX enclosures of the table;
/// those values are used instead.
type RefCase = (
    &'static str,
    &'static str,
    &'static str,
    [(&'static str, f64); 2],
);

#[test]
fn reference_values_are_inside_the_bounds() {
    // (robot, pose, ε, [(measure, maximum); 2])
    let cases: &[RefCase] = &[
        (
            "3rpr",
            "0.05,0.02,0deg",
            "2e-4",
            [
                ("position", 8.12693516563e-05),
                ("orientation", 5.00000052500e-04),
            ],
        ),
        (
            "3rpr",
            "-0.1,-0.1,10deg",
            "2e-4",
            [
                ("position", 1.15850331725e-04),
                ("orientation", 5.19617621740e-04),
            ],
        ),
        (
            "3prr",
            "0.1,0,0deg",
            "1e-5",
            [
                ("position", 1.27912400782e-05),
                ("orientation", 1.00004225104e-04),
            ],
        ),
        (
            "3prr",
            "-0.05,0.15,10deg",
            "1e-5",
            // Erratum (see above) for the table's 1.37556533579e-05 and 8.78339789576e-05.
            [
                ("position", 1.3755653357804982e-5),
                ("orientation", 8.783397895725086e-5),
            ],
        ),
        (
            "agile-eye",
            "60deg,25deg,45deg",
            "0.01deg",
            [("tilt", 3.82952832089e-04), ("torsion", 2.55722984696e-04)],
        ),
        (
            "agile-eye",
            "200deg,45deg,110deg",
            "0.01deg",
            [("tilt", 5.07642928532e-04), ("torsion", 4.83559151195e-04)],
        ),
    ];
    for (robot, pose, eps, values) in cases {
        for method in ["both", "certify"] {
            let r = pose_json(
                robot,
                pose,
                &["--eps", eps, "--tol", "1e-9", "--method", method],
            );
            r.expect_code(0);
            let v = r.json();
            for (key, value) in values {
                let lower = num(&r, &v, &format!("/measures/{key}/lower"));
                let upper = num(&r, &v, &format!("/measures/{key}/upper"));
                r.check(
                    lower <= value * (1.0 + 1e-9) && upper >= value * (1.0 - 1e-12),
                    &format!("{key}: {value:e} not in [{lower:e}, {upper:e}]"),
                );
                r.check(
                    upper - lower <= 1e-9 * upper,
                    &format!("{key}: gap above --tol 1e-9"),
                );
            }
        }
    }
}

#[test]
fn worst_corners_match_the_reference() {
    let r = pose_json("3rpr", "0.05,0.02,0deg", &[]);
    r.expect_code(0);
    let v = r.json();
    r.check(
        v["measures"]["position"]["corner"]["signs"] == "+-+",
        "3rpr position corner",
    );
    let r = pose_json("3prr", "-0.05,0.15,10deg", &[]);
    r.expect_code(0);
    let v = r.json();
    r.check(
        v["measures"]["position"]["corner"]["signs"] == "-++",
        "3prr position corner",
    );
    let r = pose_json("agile-eye", "60deg,25deg,45deg", &[]);
    r.expect_code(0);
    let v = r.json();
    r.check(
        v["measures"]["tilt"]["corner"]["signs"] == "+-+",
        "tilt corner",
    );
    r.check(
        v["measures"]["torsion"]["corner"]["signs"] == "---",
        "torsion corner",
    );
}

fn bounds(r: &Run, keys: [&str; 2]) -> Vec<f64> {
    let v = r.json();
    keys.iter()
        .flat_map(|k| {
            [
                num(r, &v, &format!("/measures/{k}/lower")),
                num(r, &v, &format!("/measures/{k}/upper")),
            ]
        })
        .collect()
}

#[test]
fn unit_suffixes_give_the_same_bounds() {
    let pl = ["position", "orientation"];
    let a = pose_json("3rpr", "0.05,0.02,0", &[]);
    let b = pose_json("3rpr", "50mm,20mm,0deg", &[]);
    let c = pose_json("3rpr", "50000um,20000µm,0rad", &["--eps", "0.2mrad"]);
    for r in [&a, &b, &c] {
        r.expect_code(0);
    }
    // Same exact decimals, so the same enclosures and the same bounds.
    a.check(bounds(&a, pl) == bounds(&b, pl), "mm and deg vs SI");
    a.check(bounds(&a, pl) == bounds(&c, pl), "um and mrad vs SI");

    let a = pose_json("3prr", "0.1,0,0", &["--eps", "1e-5"]);
    let b = pose_json("3prr", "100mm,0mm,0°", &["--eps", "10um"]);
    a.expect_code(0);
    b.expect_code(0);
    a.check(bounds(&a, pl) == bounds(&b, pl), "3prr --eps 10um vs 1e-5");

    let tt = ["tilt", "torsion"];
    let a = pose_json("agile-eye", "60deg,25deg,45deg", &[]);
    let b = pose_json("agile-eye", "60deg,25deg,45deg", &["--eps", "0.01deg"]);
    let c = pose_json("agile-eye", "60deg,25deg,45deg", &["--eps", "36arcsec"]);
    for r in [&a, &b, &c] {
        r.expect_code(0);
    }
    let v = b.json();
    b.check(
        (num(&b, &v, "/eps/0") - 0.01f64.to_radians()).abs() < 1e-18,
        "--eps 0.01deg in radians",
    );
    b.check(bounds(&a, tt) == bounds(&b, tt), "default eps is 0.01deg");
    // 36 arcsec = 0.01°, enclosed through a different factor: equal up to rounding.
    for (x, y) in bounds(&b, tt).iter().zip(bounds(&c, tt)) {
        c.check((x - y).abs() <= 1e-12 * x, "36arcsec vs 0.01deg");
    }
}

#[test]
fn per_joint_eps() {
    let r = pose_json("3rpr", "0.05,0.02,0", &["--eps", "2e-4,1e-4,0.01deg"]);
    r.expect_code(0);
    let v = r.json();
    let e = v["eps"].as_array().cloned().unwrap_or_default();
    r.check(e.len() == 3, "three eps");
    r.check(e[0] == 2e-4 && e[1] == 1e-4, "eps values");
    r.check(
        (e[2].as_f64().unwrap_or(0.0) - 0.01f64.to_radians()).abs() < 1e-18,
        "eps 3 in degrees",
    );
}

#[test]
fn table_shows_micrometres_and_arcseconds() {
    let r = run(&["pose", "--robot", "3rpr", "--pose", "0.05,0.02,0deg"]);
    r.expect_code(0);
    let t = r.stdout();
    for want in [
        "3rpr",
        "µm",
        "arcsec",
        "certified",
        "(+,-,+)",
        "(+1,-1,+1)",
        "81.2693516",
        "x = 50 mm",
    ] {
        r.check(t.contains(want), &format!("table lacks {want:?}"));
    }
    r.check(r.stderr().is_empty(), "nothing on stderr when certified");
    let r = run(&[
        "pose",
        "--robot",
        "agile-eye",
        "--pose",
        "60deg,25deg,45deg",
    ]);
    r.expect_code(0);
    let t = r.stdout();
    for want in [
        "agile-eye",
        "working mode",
        "tilt",
        "torsion",
        "arcsec",
        "36 arcsec",
    ] {
        r.check(t.contains(want), &format!("table lacks {want:?}"));
    }
}

#[test]
fn bad_input_exits_2_with_one_line_naming_the_argument() {
    let p = "0.05,-0.03,10deg";
    let cases: &[(&[&str], &str, &str)] = &[
        (
            &["--robot", "foo", "--pose", p],
            "--robot",
            "unknown robot 'foo'",
        ),
        (
            &["--robot", "3rpr", "--pose", "0.05,-0.03,10mm"],
            "--pose",
            "coordinate 3 (phi): expected an angle",
        ),
        (
            &["--robot", "3rpr", "--pose", "NaN,0,0"],
            "--pose",
            "coordinate 1 (x): not a finite number",
        ),
        (
            &["--robot", "3rpr", "--pose", "0,inf,0"],
            "--pose",
            "coordinate 2 (y)",
        ),
        (&["--robot", "3rpr", "--pose", ""], "--pose", "empty"),
        (
            &["--robot", "3rpr", "--pose", "1,2"],
            "--pose",
            "expected 3",
        ),
        (
            &["--robot", "3rpr", "--pose", "0.05,-0.03,10deg,4"],
            "--pose",
            "got 4",
        ),
        (
            &["--robot", "3rpr", "--pose", "1e999,0,0"],
            "--pose",
            "out of range",
        ),
        (
            &["--robot", "3rpr", "--pose", "a,b,c"],
            "--pose",
            "not a number",
        ),
        (
            &["--robot", "3rpr", "--pose", "0.05,0.02,0xyz"],
            "--pose",
            "unknown unit",
        ),
        (
            &["--robot", "3rpr", "--pose", p, "--eps", "-2e-4"],
            "--eps",
            "must be positive, got -2e-4",
        ),
        (
            &["--robot", "3rpr", "--pose", p, "--eps", "0"],
            "--eps",
            "must be positive",
        ),
        (
            &["--robot", "3rpr", "--pose", p, "--eps", "nan"],
            "--eps",
            "not a finite number",
        ),
        (
            &["--robot", "3rpr", "--pose", p, "--eps", "10um"],
            "--eps",
            "expected an angle",
        ),
        (
            &["--robot", "3prr", "--pose", "0,0,0", "--eps", "0.01deg"],
            "--eps",
            "expected a length",
        ),
        (
            &["--robot", "3rpr", "--pose", p, "--eps", "1e-4,2e-4"],
            "--eps",
            "expected 1 or 3",
        ),
        (
            &["--robot", "3rpr", "--pose", p, "--eps", "1e-4,0,1e-4"],
            "--eps",
            "joint 2: must be positive",
        ),
        (
            &["--robot", "3rpr", "--pose", p, "--eps", ""],
            "--eps",
            "empty",
        ),
        (
            &["--robot", "3rpr", "--pose", p, "--tol", "0"],
            "--tol",
            "(0, 1)",
        ),
        (
            &["--robot", "3rpr", "--pose", p, "--tol", "NaN"],
            "--tol",
            "(0, 1)",
        ),
        (
            &["--robot", "3rpr", "--pose", p, "--tol", "-1e-6"],
            "--tol",
            "(0, 1)",
        ),
        (
            &["--robot", "3rpr", "--pose", p, "--tol", "1"],
            "--tol",
            "(0, 1)",
        ),
        (
            &["--robot", "3rpr", "--pose", p, "--tol", "abc"],
            "--tol",
            "(0, 1)",
        ),
        (
            &["--robot", "3rpr", "--pose", p, "--abs-tol", "-1"],
            "--abs-tol",
            ">= 0",
        ),
        (
            &["--robot", "3rpr", "--pose", p, "--abs-tol", "inf"],
            "--abs-tol",
            "not a finite number",
        ),
        (
            &["--robot", "3rpr", "--pose", p, "--max-boxes", "0"],
            "--max-boxes",
            "positive integer",
        ),
        (
            &["--robot", "3rpr", "--pose", p, "--max-boxes", "1.5"],
            "--max-boxes",
            "positive integer",
        ),
        (
            &["--robot", "3rpr", "--pose", p, "--max-time", "0s"],
            "--max-time",
            "positive duration",
        ),
        (
            &["--robot", "3rpr", "--pose", p, "--max-time", "soon"],
            "--max-time",
            "positive duration",
        ),
        (
            &["--robot", "3rpr", "--pose", p, "--max-time", "-5s"],
            "--max-time",
            "positive duration",
        ),
        (
            &["--robot", "3rpr", "--pose", p, "--edges", "0"],
            "--edges",
            "positive integer",
        ),
        (
            &["--robot", "3rpr", "--pose", p, "--edges", "99999999999"],
            "--edges",
            "at most",
        ),
        (
            &["--robot", "3rpr", "--pose", p, "--working-mode", "+,+,+"],
            "--working-mode",
            "single working mode",
        ),
        (
            &[
                "--robot",
                "agile-eye",
                "--pose",
                "0,0,60deg",
                "--working-mode",
                "+,x",
            ],
            "--working-mode",
            "invalid working mode",
        ),
        (
            &["--robot", "3prr", "--pose", "0.3,0.3,0"],
            "--pose",
            "not reachable",
        ),
    ];
    for (args, arg, message) in cases {
        let mut a = vec!["pose"];
        a.extend_from_slice(args);
        let r = run(&a);
        r.expect_code(2);
        let err = r.stderr();
        r.check(err.lines().count() == 1, "exactly one line on stderr");
        r.check(
            err.starts_with(&format!("robacc-verify: error: {arg}: ")),
            &format!("stderr names {arg}"),
        );
        r.check(err.contains(message), &format!("stderr says {message:?}"));
        r.check(r.stdout().is_empty(), "nothing on stdout");
    }
}

#[test]
fn usage_errors_exit_2() {
    for args in [
        &["pose", "--robot", "3rpr"][..],
        &["pose", "--pose", "0,0,0"],
        &[
            "pose", "--robot", "3rpr", "--pose", "0,0,0", "--format", "xml",
        ],
        &[
            "pose", "--robot", "3rpr", "--pose", "0,0,0", "--method", "guess",
        ],
        &["pose", "--robot", "3rpr", "--pose", "0,0,0", "--bogus"],
        &["frobnicate"],
        &[],
    ] {
        let r = run(args);
        r.expect_code(2);
        r.check(r.stdout().is_empty(), "nothing on stdout");
    }
}

#[test]
fn type_2_singularity_is_not_certified() {
    // On the Type 2 circle of radius 0.25 m at φ = 0: the branch cannot be proved.
    let r = run(&["pose", "--robot", "3rpr", "--pose", "0.25,0,0"]);
    r.expect_code(3);
    let err = r.stderr();
    r.check(err.lines().count() == 1, "one line on stderr");
    r.check(
        err.starts_with("robacc-verify: not certified: "),
        "says not certified",
    );
    r.check(
        r.stdout().contains("NOT certified"),
        "the report is printed",
    );
    let r = pose_json("3rpr", "0.25,0,0", &[]);
    r.expect_code(3);
    let v = r.json();
    r.check(v["status"] == "not_certified", "status");
    r.check(v["branch_proved"] == false, "branch_proved");
    r.check(
        v["measures"]["position"]["upper"].is_null(),
        "no upper bound is claimed",
    );
}

#[test]
fn type_1_singular_pose_is_a_not_certified_report() {
    // B1 = A1 = (0, 0.35) − (0, 0.10): the leg has zero length, there is no inverse
    // kinematics: still a report (issue 10 item 5), not an error.
    let r = run(&["pose", "--robot", "3rpr", "--pose", "0,0.25,0"]);
    r.expect_code(3);
    let err = r.stderr();
    r.check(err.lines().count() == 1, "one line on stderr");
    r.check(
        err.starts_with("robacc-verify: not certified: the nominal pose is on a singularity: "),
        "names the singularity",
    );
    r.check(r.stdout().contains("NOT certified"), "the table is printed");
    let r = pose_json("3rpr", "0,0.25,0", &[]);
    r.expect_code(3);
    let v = r.json();
    r.check(v["schema"] == "robacc-verify/pose/1", "schema");
    r.check(v["status"] == "not_certified", "status");
    r.check(v["branch_proved"] == false, "branch_proved");
    r.check(v["q0"].is_null(), "no nominal joints");
    let why = v["branch_reason"].as_str().unwrap_or("");
    r.check(why.contains("singularity"), "the reason");
    for k in ["position", "orientation"] {
        let m = &v["measures"][k];
        r.check(m["status"] == "not_certified", "measure status");
        r.check(
            m["lower"].is_null() && m["upper"].is_null() && m["witness"].is_null(),
            "no bound is claimed",
        );
        r.check(m["reason"] == why, "measure reason");
    }
    r.check(err_lines(&r) == 1, "one line on stderr");
}

fn err_lines(r: &Run) -> usize {
    r.stderr().lines().count()
}

#[test]
fn budget_exhausted_exits_3_with_the_report() {
    let r = pose_json(
        "3rpr",
        "0.05,0.02,0",
        &["--method", "certify", "--max-boxes", "1"],
    );
    r.expect_code(3);
    let v = r.json();
    r.check(v["status"] == "budget_exhausted", "status");
    let lower = num(&r, &v, "/measures/position/lower");
    let upper = num(&r, &v, "/measures/position/upper");
    // The reference maximum, to its 12 digits (REFERENCE-VALUES.md's rule): the lower bound is
    // now the verified worst corner, equal to it up to those digits.
    let value = 8.12693516563e-05;
    r.check(
        lower <= value * (1.0 + 1e-9) && value * (1.0 - 1e-12) <= upper,
        "sound bounds",
    );
    r.check(
        lower >= value * (1.0 - 1e-9),
        "the verified corner is the lower bound",
    );
    r.check(upper.is_finite(), "a finite upper bound after one box");
    r.check(r.stderr().contains("budget"), "stderr says why");
    r.check(r.stderr().lines().count() == 1, "one line on stderr");
}

#[test]
fn corners_method() {
    // The fast path proves the corners exact: certified without branch and bound.
    let r = pose_json("3rpr", "0.05,0.02,0", &["--method", "corners"]);
    r.expect_code(0);
    let v = r.json();
    r.check(v["method"] == "corners", "method");
    for k in ["position", "orientation"] {
        let m = &v["measures"][k];
        r.check(m["status"] == "certified", "certified by the fast path");
        r.check(m["fast_path"]["verdict"] == "corners_exact", "verdict");
        r.check(m["stats"]["boxes"] == 0, "no branch and bound");
        r.check(m["corner"]["value"].is_number(), "corner value");
    }
    // On the Type 2 circle nothing can be certified: the exit code says so.
    let r = pose_json("3rpr", "0.25,0,0", &["--method", "corners"]);
    r.expect_code(3);
    let v = r.json();
    for k in ["position", "orientation"] {
        let m = &v["measures"][k];
        r.check(m["status"] == "not_certified", "not certified");
        r.check(m["upper"].is_null(), "no upper bound");
        r.check(m["reason"].is_string(), "a reason");
    }
    r.check(
        r.stderr().starts_with("robacc-verify: not certified: "),
        "stderr",
    );
}

#[test]
fn edges_are_sampled_on_request() {
    let r = pose_json("3prr", "0.1,0,0", &["--edges", "3"]);
    r.expect_code(0);
    let v = r.json();
    r.check(
        v["measures"]["position"]["fast_path"]["edges"]["points"] == 36,
        "12 edges × 3",
    );
}

#[test]
fn help_documents_the_exit_codes() {
    for args in [&["--help"][..], &["pose", "--help"], &["help", "pose"]] {
        let r = run(args);
        r.expect_code(0);
        let h = r.stdout();
        for want in [
            "Exit codes",
            "0  every measure certified",
            "3  ",
            "2  invalid input",
            "1  internal error",
        ] {
            r.check(h.contains(want), &format!("help lacks {want:?}"));
        }
    }
    let r = run(&["pose", "--help"]);
    for want in [
        "--robot",
        "--pose",
        "--eps",
        "--tol",
        "--abs-tol",
        "--format",
        "--method",
        "--edges",
        "--working-mode",
        "--max-boxes",
        "--max-time",
        "--digits",
        "arcsec",
        "arcmin",
        "urad",
        "cm,",
        "write 10deg for degrees",
    ] {
        r.check(
            r.stdout().contains(want),
            &format!("pose --help lacks {want:?}"),
        );
    }
}

#[test]
fn closed_stdout_is_not_an_error() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_robacc-verify"))
        .args([
            "pose",
            "--robot",
            "3rpr",
            "--pose",
            "0.05,0.02,0",
            "--format",
            "json",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("cannot start robacc-verify");
    drop(child.stdout.take());
    let out = child.wait_with_output().expect("wait");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "stderr: {stderr}");
    assert!(stderr.is_empty(), "stderr: {stderr}");
}

/// Issue 10 item 5: bare numbers stay SI, but an angle no one could mean is refused, with
/// the hint to write degrees where that reading is plausible; explicit units are checked the
/// same way.
#[test]
fn implausible_angles_are_refused_with_a_hint() {
    let cases: &[(&str, &str, &str)] = &[
        (
            "3rpr",
            "0.05,-0.03,10",
            "phi: 10 rad = 573 deg is not a plausible angle (expected [-360deg, 360deg]); \
             write 10deg for degrees",
        ),
        (
            "3prr",
            "0.1,0,-7",
            "phi: -7 rad = -401 deg is not a plausible angle",
        ),
        (
            "3rpr",
            "0.05,-0.03,1000deg",
            "phi: 1000deg is not a plausible angle",
        ),
        (
            "3rpr",
            "0.05,-0.03,361deg",
            "phi: 361deg is not a plausible angle",
        ),
        (
            "agile-eye",
            "30,20,60",
            "phi: 30 rad = 1720 deg is not a plausible angle (expected [-360deg, 360deg]); \
             write 30deg for degrees",
        ),
        (
            "agile-eye",
            "30deg,4,60deg",
            "theta: 4 rad = 229 deg is not a plausible angle (expected [0, 180deg]); \
             write 4deg for degrees",
        ),
        (
            "agile-eye",
            "30deg,-10deg,60deg",
            "theta: -10deg is not a plausible angle",
        ),
        (
            "agile-eye",
            "30deg,181deg,60deg",
            "theta: 181deg is not a plausible angle",
        ),
        (
            "agile-eye",
            "30deg,20deg,400deg",
            "sigma: 400deg is not a plausible angle",
        ),
        // No degree reading is plausible either: no hint.
        ("agile-eye", "30deg,200,60deg", "theta: 200 rad = 11500 deg"),
    ];
    for (robot, pose, message) in cases {
        let r = run(&["pose", "--robot", robot, "--pose", pose]);
        r.expect_code(2);
        r.check(r.stdout().is_empty(), "nothing on stdout");
        r.check(err_lines(&r) == 1, "one line on stderr");
        let want = format!("robacc-verify: error: --pose: {message}");
        r.check(
            r.stderr().starts_with(&want),
            &format!("stderr says {want:?}"),
        );
        if pose.ends_with("200,60deg") {
            r.check(!r.stderr().contains("write"), "no hint");
        }
    }
    // Plausible angles in either notation still work (bare radians are SI).
    for (robot, pose) in [
        ("3rpr", "0.05,-0.03,0.17"),
        ("3rpr", "0.05,-0.03,-6.28"),
        ("3rpr", "0.05,-0.03,360deg"),
        ("agile-eye", "0.5,0.35,1.0"),
        ("agile-eye", "-6deg,25deg,-350deg"),
    ] {
        let r = pose_json(robot, pose, &[]);
        r.check(r.code() != Some(2), "accepted");
        r.json();
    }
}

/// Issue 10 item 5: every quantity option takes the same suffixes, `cm`, `µrad`/`urad` and
/// `arcmin` included, and `--abs-tol` takes units: a length applies to the position error, an
/// angle to the angular errors, a bare number to every measure.
#[test]
fn every_quantity_takes_every_unit_of_its_kind() {
    let pl = ["position", "orientation"];
    let a = pose_json("3rpr", "0.05,0.02,0", &[]);
    let b = pose_json("3rpr", "5cm,2cm,0arcmin", &["--eps", "200urad"]);
    let c = pose_json("3rpr", "5cm,20mm,0µrad", &["--eps", "200µrad"]);
    for r in [&a, &b, &c] {
        r.expect_code(0);
    }
    // The same exact decimals: the same enclosures, the same bounds.
    a.check(
        bounds(&a, pl) == bounds(&b, pl),
        "cm, arcmin and urad vs SI",
    );
    a.check(bounds(&a, pl) == bounds(&c, pl), "µrad vs SI");
    let tt = ["tilt", "torsion"];
    let a = pose_json("agile-eye", "60deg,25deg,45deg", &["--eps", "36arcsec"]);
    let b = pose_json(
        "agile-eye",
        "3600arcmin,25deg,45deg",
        &["--eps", "0.6arcmin"],
    );
    a.expect_code(0);
    b.expect_code(0);
    // 0.6 arcmin = 36 arcsec through different factors: equal up to rounding.
    for (x, y) in bounds(&a, tt).iter().zip(bounds(&b, tt)) {
        b.check((x - y).abs() <= 1e-12 * x, "0.6arcmin vs 36arcsec");
    }

    // --abs-tol: at --tol 1e-15 nothing meets the relative tolerance (the point enclosures
    // are wider), so a measure is certified exactly when the absolute tolerance applies to it.
    let tol = |abs: &str| {
        let r = pose_json(
            "3rpr",
            "0.05,0.02,0",
            &[
                "--method",
                "certify",
                "--tol",
                "1e-15",
                "--max-boxes",
                "3000",
                "--abs-tol",
                abs,
            ],
        );
        let v = r.json();
        let st = |k: &str| {
            v["measures"][k]["status"]
                .as_str()
                .unwrap_or("")
                .to_string()
        };
        (r, v.clone(), st("position"), st("orientation"))
    };
    for (abs, unit, position, orientation) in [
        ("0", Value::Null, "budget_exhausted", "budget_exhausted"),
        ("1um", "m".into(), "certified", "budget_exhausted"),
        ("0.0001cm", "m".into(), "certified", "budget_exhausted"),
        ("1e-6", Value::Null, "certified", "certified"),
        ("1arcsec", "rad".into(), "budget_exhausted", "certified"),
        ("5urad", "rad".into(), "budget_exhausted", "certified"),
    ] {
        let (r, v, p, o) = tol(abs);
        r.check(v["abs_tol_unit"] == unit, &format!("{abs}: abs_tol_unit"));
        r.check(
            (p.as_str(), o.as_str()) == (position, orientation),
            &format!("{abs}: position {position}, orientation {orientation}"),
        );
        for k in pl {
            let g = num(&r, &v, &format!("/measures/{k}/gap"));
            let (lo, up) = (
                num(&r, &v, &format!("/measures/{k}/lower")),
                num(&r, &v, &format!("/measures/{k}/upper")),
            );
            r.check(g >= up - lo && g >= 0.0, "gap rounded up");
            if v["measures"][k]["status"] == "certified" {
                r.check(g <= num(&r, &v, "/abs_tol"), "gap within the tolerance");
            }
        }
        r.expect_code(if position == "certified" && orientation == "certified" {
            0
        } else {
            3
        });
    }
    let (r, v, _, _) = tol("1um");
    r.check(
        num(&r, &v, "/abs_tol") <= 1e-6 && num(&r, &v, "/abs_tol") > 0.999_999e-6,
        "1um in metres, not rounded up",
    );
    for (abs, message) in [
        ("1parsec", "unknown unit \"parsec\""),
        ("-1um", "must be >= 0"),
        ("1e999um", "out of range"),
    ] {
        let r = run(&[
            "pose",
            "--robot",
            "3rpr",
            "--pose",
            "0.05,0.02,0",
            "--abs-tol",
            abs,
        ]);
        r.expect_code(2);
        r.check(
            r.stderr().starts_with("robacc-verify: error: --abs-tol: ")
                && r.stderr().contains(message),
            &format!("{abs}: {message}"),
        );
    }
}

/// Every line of the table.
fn widest_line(r: &Run) -> usize {
    r.stdout()
        .lines()
        .map(|l| l.chars().count())
        .max()
        .unwrap_or(0)
}

/// Issue 10 item 5: the table fits 100 columns, for every robot and outcome, with and
/// without --edges, at the default digits and at --digits 12.
#[test]
fn table_fits_100_columns() {
    let cases: &[(&str, &str, &[&str])] = &[
        ("3rpr", "0.05,-0.03,10deg", &[]),
        ("3rpr", "-0.1,-0.1,10deg", &["--eps", "2e-4,1e-4,0.01deg"]),
        ("3rpr", "0.25,0,0", &[]),
        ("3rpr", "0,0.25,0", &[]),
        ("3rpr", "0,0,0", &["--eps", "1"]),
        (
            "3rpr",
            "0.05,0.02,0",
            &["--method", "certify", "--max-boxes", "1"],
        ),
        ("3prr", "0.1,0,0", &[]),
        ("3prr", "-0.05,0.15,10deg", &["--method", "corners"]),
        (
            "agile-eye",
            "60deg,25deg,45deg",
            &["--working-mode", "+,-,+"],
        ),
        (
            "agile-eye",
            "7.31deg,62.42deg,73.47deg",
            &["--eps", "1deg", "--max-boxes", "5"],
        ),
    ];
    for (robot, pose, extra) in cases {
        for more in [&[][..], &["--edges", "3"], &["--digits", "12"]] {
            let mut a = vec!["pose", "--robot", robot, "--pose", pose];
            a.extend_from_slice(extra);
            a.extend_from_slice(more);
            let r = run(&a);
            r.check(matches!(r.code(), Some(0) | Some(3)), "a report");
            r.check(widest_line(&r) <= 100, "every line at most 100 columns");
            r.check(
                r.stdout().contains("position [µm]") || r.stdout().contains("tilt [deg]"),
                "units in the row labels",
            );
        }
    }
}

/// Issue 10 item 5: the table shows the digits the gap justifies (3 to 12), `--digits N`
/// overrides, and JSON keeps full precision. Directed rounding: a printed lower bound is at
/// most the JSON one, a printed upper bound at least.
#[test]
fn table_digits_follow_the_gap() {
    let shown = |r: &Run, label: &str| -> (String, String) {
        let line = r
            .stdout()
            .lines()
            .find(|l| l.starts_with(label))
            .map(str::to_string)
            .unwrap_or_default();
        let f: Vec<String> = line.split_whitespace().map(str::to_string).collect();
        r.check(f.len() >= 4, &format!("a row for {label}"));
        (f[2].clone(), f[3].clone())
    };
    let digits = |s: &str| {
        s.chars()
            .filter(char::is_ascii_digit)
            .collect::<String>()
            .trim_start_matches('0')
            .len()
    };
    let j = pose_json("3rpr", "0.05,-0.03,10deg", &[]);
    let v = j.json();
    let (lj, uj) = (
        num(&j, &v, "/measures/position/lower") * 1e6,
        num(&j, &v, "/measures/position/upper") * 1e6,
    );
    // Certified at --tol 1e-6 the gap is far below: 12 digits.
    let r = run(&["pose", "--robot", "3rpr", "--pose", "0.05,-0.03,10deg"]);
    r.expect_code(0);
    let (l, u) = shown(&r, "position [µm]");
    r.check(digits(&l) == 12 && digits(&u) == 12, "12 digits");
    let (lf, uf): (f64, f64) = (l.parse().unwrap_or(f64::NAN), u.parse().unwrap_or(f64::NAN));
    r.check(
        lf <= lj * (1.0 + 1e-15) && uf >= uj * (1.0 - 1e-15),
        "directed",
    );
    r.check(
        (uf - lf) / uf < 1e-10,
        "at most a few units of the 12th digit apart",
    );
    // --digits 4.
    let r = run(&[
        "pose",
        "--robot",
        "3rpr",
        "--pose",
        "0.05,-0.03,10deg",
        "--digits",
        "4",
    ]);
    r.expect_code(0);
    let (l, u) = shown(&r, "position [µm]");
    r.check(
        (l.as_str(), u.as_str()) == ("78.81", "78.82"),
        "4 digits, rounded outward",
    );
    // A wide gap (budget exhausted): few digits, at least 3.
    let r = run(&[
        "pose",
        "--robot",
        "agile-eye",
        "--pose",
        "7.31deg,62.42deg,73.47deg",
        "--eps",
        "1deg",
        "--max-boxes",
        "5",
    ]);
    r.expect_code(3);
    let (l, u) = shown(&r, "tilt [deg]");
    r.check(
        digits(&l) <= 3 && digits(&u) <= 3 && digits(&u) >= 2,
        "3 digits for a 50 % gap",
    );
    // JSON: full double precision (the shortest text that round-trips).
    r.check(
        format!("{}", num(&j, &v, "/measures/position/lower")).len() > 14,
        "JSON is not rounded to the table's digits",
    );
    for bad in ["0", "18", "x"] {
        let r = run(&[
            "pose", "--robot", "3rpr", "--pose", "0,0,0", "--digits", bad,
        ]);
        r.expect_code(2);
        r.check(r.stderr().contains("--digits"), "names --digits");
    }
}

/// Issue 10 item 6: partial answers say what they are. With a budget that runs out, `upper`
/// is still a proved finite bound (the pieces' enclosures at worst), the verdict is not
/// `corners_agree`, the lower bound is at least the verified corner value, and every such
/// `[lower, upper]` contains the certified maximum.
#[test]
fn budget_exhausted_measures_are_partial_answers() {
    let pose = "7.31deg,62.42deg,73.47deg";
    for eps in ["1deg", "2deg"] {
        let full = pose_json("agile-eye", pose, &["--eps", eps, "--tol", "1e-9"]);
        full.expect_code(0);
        let fv = full.json();
        for boxes in ["1", "2", "3", "4", "5"] {
            let r = pose_json("agile-eye", pose, &["--eps", eps, "--max-boxes", boxes]);
            r.expect_code(3);
            let v = r.json();
            r.check(v["status"] == "budget_exhausted", "status");
            for k in ["tilt", "torsion"] {
                let m = &v["measures"][k];
                if m["status"] == "certified" {
                    continue;
                }
                r.check(m["status"] == "budget_exhausted", "measure status");
                let lower = num(&r, &v, &format!("/measures/{k}/lower"));
                let upper = num(&r, &v, &format!("/measures/{k}/upper"));
                r.check(
                    upper.is_finite() && lower <= upper,
                    &format!("{k}: a finite upper"),
                );
                // The certified maximum (a separate run to --tol 1e-9) is inside.
                let (fl, fu) = (
                    num(&full, &fv, &format!("/measures/{k}/lower")),
                    num(&full, &fv, &format!("/measures/{k}/upper")),
                );
                r.check(
                    lower <= fu && fl <= upper,
                    &format!("{k}: [{lower}, {upper}] vs [{fl}, {fu}]"),
                );
                // The float corner value is a sample of the same maximum: the lower bound,
                // at least the best verified corner, is not far below it.
                let corner = num(&r, &v, &format!("/measures/{k}/corner/value"));
                r.check(
                    lower >= corner * (1.0 - 1e-9),
                    &format!("{k}: lower {lower} vs corner {corner}"),
                );
                let verdict = m["fast_path"]["verdict"].as_str().unwrap_or("");
                r.check(
                    matches!(verdict, "undecided" | "corners_underestimate"),
                    &format!("{k}: verdict {verdict} without a certificate"),
                );
                if verdict == "undecided" {
                    r.check(
                        m["rel_gap"].as_f64().is_some_and(|g| g > 1e-6),
                        "the gap is given",
                    );
                }
            }
        }
    }
    // Every robot, branch and bound only, one box: a finite proved upper bound.
    for (robot, pose) in [
        ("3rpr", "0.05,0.02,0"),
        ("3prr", "0.1,0,0"),
        ("agile-eye", "60deg,25deg,45deg"),
    ] {
        let r = pose_json(
            robot,
            pose,
            &[
                "--method",
                "certify",
                "--max-boxes",
                "1",
                "--eps",
                "0.05deg",
            ],
        );
        let r = if r.code() == Some(2) {
            pose_json(
                robot,
                pose,
                &["--method", "certify", "--max-boxes", "1", "--eps", "20um"],
            )
        } else {
            r
        };
        r.expect_code(3);
        let v = r.json();
        for (k, m) in v["measures"].as_object().cloned().unwrap_or_default() {
            r.check(m["status"] == "budget_exhausted", &format!("{k}: budget"));
            r.check(
                m["upper"].as_f64().is_some_and(f64::is_finite),
                &format!("{k}: upper"),
            );
            r.check(
                m["fast_path"]["verdict"] != "corners_agree",
                &format!("{k}: verdict"),
            );
        }
    }
}

/// Issue 10 item 5: a refusal says in the designer's terms what was found and what to try;
/// the technical detail is in the JSON.
#[test]
fn branch_refusals_a_designer_can_act_on() {
    let r = run(&["pose", "--robot", "3rpr", "--pose", "0,0,0", "--eps", "1"]);
    r.expect_code(3);
    let err = r.stderr();
    r.check(err_lines(&r) == 1, "one line");
    for want in [
        "robacc-verify: not certified: the error box is too large for the assembly branch to be \
         isolated (linearised, the errors reach position about ",
        " mm, orientation about ",
        " deg): a Type 2 singularity or another assembly mode may be within reach; try a \
         smaller eps",
    ] {
        r.check(err.contains(want), &format!("stderr says {want:?}"));
    }
    let r = pose_json("3rpr", "0,0,0", &["--eps", "1"]);
    r.expect_code(3);
    let v = r.json();
    let detail = v["branch_reason_detail"].as_str().unwrap_or("");
    r.check(
        detail.contains("Krawczyk") && detail.contains("grid 16"),
        "technical detail",
    );
    r.check(
        v["measures"]["position"]["reason_detail"] == detail,
        "per measure too",
    );
    // At the reference ε of 3rpr the linearised orientation error is ε-sized: at ε = 1 rad the
    // message's orientation figure is of order 1 rad (57 deg), not a unit slip.
    let why = v["branch_reason"].as_str().unwrap_or("");
    let deg: f64 = why
        .split("orientation about ")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .and_then(|s| s.parse().ok())
        .unwrap_or(f64::NAN);
    r.check(
        deg > 20.0 && deg < 500.0,
        &format!("orientation about {deg} deg"),
    );
}

/// A fresh directory for one test's outputs.
fn out_dir(name: &str) -> std::path::PathBuf {
    let d = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("cli-{name}"));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// A design file is a robot for `map` as for every other subcommand (issue 24, item 1), and a
/// node's certificate is the one `pose` gives at the same pose.
#[test]
fn map_takes_a_design_file_and_agrees_with_pose() {
    let dir = out_dir("map-design");
    let d = dir.to_str().unwrap();
    let design = "examples/designs/3rrr.toml";
    let r = run(&[
        "map",
        "--robot",
        design,
        "--region",
        "disk:50mm",
        "--grid",
        "11",
        "--out",
        d,
        "--no-plots",
        "--quiet",
    ]);
    r.expect_code(0);
    r.check(
        r.stdout()
            .contains("position phi=0deg: 81 nodes, 81 certified"),
        "81 nodes",
    );
    let csv = std::fs::read_to_string(dir.join("nodes.csv")).expect("nodes.csv");
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |k: &str| head.iter().position(|h| *h == k).unwrap();
    let node: Vec<&str> = lines
        .map(|l| l.split(',').collect::<Vec<_>>())
        .find(|f| f[col("x_m")] == "0.0" && f[col("y_m")] == "-0.05")
        .expect("the node (0, -50 mm)");
    let p = pose_json(design, "0,-0.05,0", &[]);
    p.expect_code(0);
    let v = p.json();
    for (key, unit) in [("position", "m"), ("orientation", "rad")] {
        for end in ["lower", "upper"] {
            let at_node: f64 = node[col(&format!("{key}_{end}_{unit}"))].parse().unwrap();
            let at_pose = num(&p, &v, &format!("/measures/{key}/{end}"));
            p.check(
                at_node == at_pose,
                &format!("{key} {end}: map {at_node}, pose {at_pose}"),
            );
        }
    }
    // The hexapod has no map, and says so (before anything is written).
    let dir = out_dir("map-hexapod");
    let r = run(&[
        "map",
        "--robot",
        "hexapod",
        "--region",
        "disk:50mm",
        "--out",
        dir.to_str().unwrap(),
    ]);
    r.expect_code(2);
    r.check(
        r.stderr().contains(
            "error: --robot: robot hexapod (gough-stewart) has 6 joints: maps are for the planar \
             and spherical (3-DOF) families",
        ),
        "the hexapod is refused",
    );
    r.check(!dir.exists(), "nothing written");
    // Its region and path studies take six-coordinate sets (tests/hexapod_sets.rs); a planar
    // region is refused naming --region.
    let r = run(&["region", "--robot", "hexapod", "--region", "disk:1mm"]);
    r.expect_code(2);
    r.check(
        r.stderr()
            .contains("error: --region: region \"disk:1mm\": expected box:x0,x1,y0,y1,z0,z1"),
        "a disk is refused for the hexapod, naming --region",
    );
}

/// `Robot::by_name` does not offer design files, `Robot::resolve` does; both name the nearest
/// built-in.
#[test]
fn unknown_robot_names_say_what_is_accepted() {
    use robacc_verify::certify::robots::Robot;
    let e = Robot::by_name("3rp", None).unwrap_err().to_string();
    assert_eq!(
        e,
        "unknown robot '3rp': did you mean 3rpr? (known: 3rpr, 3prr, agile-eye, hexapod)"
    );
    let e = Robot::resolve("3rp", None).unwrap_err().to_string();
    assert_eq!(
        e,
        "unknown robot '3rp': did you mean 3rpr? (known: 3rpr, 3prr, agile-eye, hexapod; or a \
         design file ending in .toml or .json)"
    );
    let e = Robot::resolve("scara", None).unwrap_err().to_string();
    assert!(e.starts_with("unknown robot 'scara' (known: "), "{e}");
    let out = out_dir("unknown-robot");
    let out = out.to_str().unwrap();
    let cases: &[&[&str]] = &[
        &["pose", "--pose", "0,0,0"],
        &["map", "--region", "disk:1mm", "--out", out],
        &["region", "--region", "disk:1mm"],
        &["path", "--line", "0,0,0..0.001,0,0"],
    ];
    for args in cases {
        let mut a = args.to_vec();
        a.extend(["--robot", "3rp"]);
        let r = run(&a);
        r.expect_code(2);
        r.check(
            r.stderr().starts_with(
                "robacc-verify: error: --robot: unknown robot '3rp': did you mean 3rpr? (known: \
                 3rpr, 3prr, agile-eye, hexapod; or a design file ending in .toml or .json)",
            ),
            "did you mean 3rpr",
        );
    }
}

/// Every subcommand's help names what it takes now: the hexapod and design files, the pose
/// of each kind of robot, ε per joint, working modes per leg (issue 24, item 3); and it fits
/// a 100-column terminal.
#[test]
fn help_is_current_and_fits_100_columns() {
    let cases: &[(&str, &[&str])] = &[
        (
            "pose",
            &[
                "3rpr, 3prr, agile-eye, hexapod",
                "or a design file",
                "x,y,phi",
                "phi,theta,sigma",
                "x,y,z,phi,theta,sigma for the hexapod",
                "one value for every joint or one per joint",
                "one sign per leg",
                "spherical-3rrr such as agile-eye",
            ],
        ),
        (
            "map",
            &[
                "or a design file",
                "The hexapod (six joints) has no map",
                "one value for every joint or one per joint",
                "one sign per leg",
                "Ignore the design's [[tolerance]] and [[clearance]] tables",
            ],
        ),
        (
            "region",
            &[
                "or a design file",
                "box:x0,x1,y0,y1,z0,z1",
                "--orientation phi,theta,sigma",
                "one value for every joint or one per joint",
                "one sign per leg",
            ],
        ),
        (
            "path",
            &["or a design file", "x,y,z,phi,theta,sigma", "one sign per leg"],
        ),
        (
            "check",
            &["The hexapod (six joints) takes region = \"box:x0,x1,y0,y1,z0,z1\" with orientation"],
        ),
    ];
    for (cmd, wants) in cases {
        let r = run(&[cmd, "--help"]);
        r.expect_code(0);
        let out = r.stdout();
        // Words as a reader sees them, whatever the line breaks.
        let words = out.split_whitespace().collect::<Vec<_>>().join(" ");
        for want in *wants {
            r.check(words.contains(want), &format!("{cmd} --help says {want:?}"));
        }
        r.check(
            !out.contains("P1,P2,P3"),
            "no three-coordinate pose placeholder",
        );
        for line in out.lines() {
            r.check(
                line.chars().count() <= 100,
                &format!("line too wide: {line:?}"),
            );
        }
        let r = run(&[cmd, "-h"]);
        r.expect_code(0);
        for line in r.stdout().lines() {
            let wide = line.chars().count() > 100;
            r.check(!wide, &format!("-h line too wide: {line:?}"));
        }
    }
}

/// Messages in a designer's units and magnitudes (issue 24, item 4).
#[test]
fn messages_in_a_designers_units() {
    // (a) On the singular circle the linearised errors are not a figure.
    let r = run(&["pose", "--robot", "3rpr", "--pose", "0.25,0,0"]);
    r.expect_code(3);
    r.check(
        r.stderr().contains(
            "robacc-verify: not certified: the error box is too large for the assembly branch \
             to be isolated (linearised, the errors are unbounded: position, orientation): the \
             pose is at or next to a Type 2 singularity",
        ),
        "unbounded, at a singularity",
    );
    r.check(
        !r.stdout().contains("803698"),
        "no absurd figure in the report",
    );
    // (b) An unreachable pose in millimetres, 6 significant digits.
    let r = run(&[
        "pose",
        "--robot",
        "examples/designs/3rrr.toml",
        "--pose",
        "1,0,0",
    ]);
    r.expect_code(2);
    r.check(
        r.stderr()
            == "robacc-verify: error: --pose: pose is not reachable: leg 1 cannot reach: B1 is \
                1044.03 mm from A1, the links reach 0 mm to 500 mm\n",
        "in mm",
    );
    let r = run(&["pose", "--robot", "3prr", "--pose", "1,0,0"]);
    r.expect_code(2);
    r.check(
        r.stderr()
            .contains("slider 1 would be at q = 1312.25 mm, outside its stroke [-260 mm, 500 mm]"),
        "a stroke in mm",
    );
    // (c) A design file's error starts with its path, once.
    let dir = out_dir("check-messages");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("badgate1.toml");
    std::fs::write(
        &file,
        "robot = \"3rpr\"\n[[requirement]]\nname = \"a\"\nmeasure = \"position\"\nmax = \"1mm\"\n\
         region = \"disc:10mm\"\n",
    )
    .unwrap();
    let f = file.to_str().unwrap();
    let r = run(&["check", f]);
    r.expect_code(2);
    r.check(
        r.stderr()
            == format!(
                "robacc-verify: error: {f}:6:10: requirement[1].region: \"disc:10mm\": unknown \
                 region kind \"disc\": did you mean disk? (expected disk:R[@x,y], \
                 box:x0,x1,y0,y1 or polygon:x,y;...)\n"
            ),
        "no FILE: prefix, did you mean disk",
    );
    let missing = dir.join("missing.toml");
    let r = run(&["check", missing.to_str().unwrap()]);
    r.expect_code(2);
    r.check(
        r.stderr().starts_with(&format!(
            "robacc-verify: error: {}: cannot read",
            missing.display()
        )),
        "a missing file named once",
    );
    // (d) did you mean, on the command line too.
    let r = run(&["region", "--robot", "3rpr", "--region", "disc:10mm"]);
    r.expect_code(2);
    r.check(
        r.stderr().contains(
            "error: --region: \"disc:10mm\": unknown region kind \"disc\": did you mean disk?",
        ),
        "did you mean disk",
    );
    // (e) One segment is a segment.
    let r = run(&[
        "path",
        "--robot",
        "3rpr",
        "--line",
        "0,0,0..0.01,0,0",
        "--gap",
        "1e-2",
    ]);
    r.expect_code(0);
    r.check(
        r.stdout().contains("path of 2 vertices (1 segment)"),
        "singular segment",
    );
}

/// One grammar: `map` takes lists of layers, `region` ranges; each given the other form says
/// which it expects and why (issue 24, item 2).
#[test]
fn lists_for_map_ranges_for_region() {
    let dir = out_dir("grammar");
    let d = dir.to_str().unwrap();
    for (args, want) in [
        (
            &[
                "map",
                "--robot",
                "3rpr",
                "--region",
                "disk:0.05",
                "--phi",
                "0deg..10deg",
                "--out",
                d,
            ][..],
            "robacc-verify: error: --phi: \"0deg..10deg\": a map takes a list of layers (e.g. \
             0deg,10deg), one map each; a range a..b is for `region`, which covers every value \
             from a to b\n",
        ),
        (
            &[
                "map",
                "--robot",
                "agile-eye",
                "--sigma",
                "0deg..10deg",
                "--out",
                d,
            ][..],
            "robacc-verify: error: --sigma: \"0deg..10deg\": a map takes a list of layers (e.g. \
             0deg,10deg), one map each; a range a..b is for `region`, which covers every value \
             from a to b\n",
        ),
        (
            &[
                "region",
                "--robot",
                "3rpr",
                "--region",
                "disk:10mm",
                "--phi",
                "0deg,10deg",
            ][..],
            "robacc-verify: error: --phi: phi \"0deg,10deg\": expected a range a..b (e.g. \
             0deg..10deg) or one value, not a list: a study covers every value from a to b; a \
             list of layers (one map each) is for `map`\n",
        ),
        (
            &[
                "region",
                "--robot",
                "agile-eye",
                "--theta-max",
                "10deg",
                "--sigma",
                "0deg,10deg",
            ][..],
            "robacc-verify: error: --sigma: sigma \"0deg,10deg\": expected a range a..b (e.g. \
             0deg..10deg) or one value, not a list: a study covers every value from a to b; a \
             list of layers (one map each) is for `map`\n",
        ),
    ] {
        let r = run(args);
        r.expect_code(2);
        r.check(r.stdout().is_empty(), "nothing on stdout");
        r.check(r.stderr() == want, &format!("stderr is {want:?}"));
    }
    assert!(!dir.exists(), "nothing written");
    // Each form where it belongs still works.
    let r = run(&[
        "map",
        "--robot",
        "3rpr",
        "--region",
        "disk:0.01",
        "--phi",
        "0deg,10deg",
        "--grid",
        "2",
        "--out",
        d,
        "--no-plots",
        "--quiet",
    ]);
    r.expect_code(0);
    r.check(r.stdout().contains("phi=10deg"), "two layers");
}

/// The plots' footer counts the unreachable (light grey) nodes as it counts the hatched ones,
/// and says when the 3-RPR's singularity circle lies outside the plot (issue 24, item 6).
#[test]
fn plot_footers_count_unreachable_nodes() {
    let dir = out_dir("plot-footer");
    let d = dir.to_str().unwrap();
    let r = run(&[
        "map", "--robot", "3prr", "--region", "disk:0.3", "--grid", "11", "--method", "corners",
        "--out", d, "--quiet",
    ]);
    r.expect_code(3);
    let csv = std::fs::read_to_string(dir.join("nodes.csv")).unwrap();
    let unreachable = csv.lines().filter(|l| l.contains(",unreachable,")).count();
    r.check(unreachable > 0, "some nodes are unreachable");
    let svg = std::fs::read_to_string(dir.join("position_phi0deg.svg")).unwrap();
    let want = format!("light grey: unreachable ({unreachable})");
    r.check(svg.contains(&want), &format!("the footer says {want:?}"));
    let dir = out_dir("plot-circle");
    let d = dir.to_str().unwrap();
    let r = run(&[
        "map", "--robot", "3rpr", "--region", "disk:0.1", "--grid", "5", "--method", "corners",
        "--out", d, "--quiet",
    ]);
    r.expect_code(0);
    let svg = std::fs::read_to_string(dir.join("position_phi0deg.svg")).unwrap();
    r.check(
        svg.contains("light grey: unreachable (0); Type 2 singularity circle outside the plot"),
        "the circle is said to be outside",
    );
}

/// The region study's JSON witness encloses the exact pose its certificate was made at: the
/// issue-19 triangle, whose maximum is at the vertex V = (0.13124999999989997, …) written in
/// decimal (not a double): the enclosure holds V's decimal, is at most a few ulps wide, and
/// holds the witness's nearest doubles.
#[test]
fn region_witness_carries_the_exact_pose_enclosure() {
    let r = run(&[
        "region",
        "--robot",
        "3rpr",
        "--region",
        "polygon:0.13124999999989997,0.13124999999989997;0.15,0;0,0.15",
        "--phi",
        "0",
        "--gap",
        "1e-2",
        "--max-cells",
        "400",
        "--format",
        "json",
    ]);
    r.expect_code(0);
    // Numbers read with Rust's correctly rounded parser (serde_json's default float parsing
    // may be an ulp off).
    let text = r.stdout();
    let pos = &text[text.find("\"position\"").unwrap()..];
    let enc = &pos[pos.find("\"pose_enclosure\"").unwrap()..];
    let pair = |k: &str| -> [f64; 2] {
        let s = &enc[enc.find(&format!("\"{k}\": [")).unwrap() + k.len() + 5..];
        let s = &s[..s.find(']').unwrap()];
        let v: Vec<f64> = s.split(',').map(|x| x.trim().parse().unwrap()).collect();
        [v[0], v[1]]
    };
    let vx: f64 = "0.13124999999989997".parse().unwrap();
    for k in ["x", "y"] {
        let [lo, hi] = pair(k);
        assert!(
            lo <= hi && hi - lo <= 4.0 * f64::EPSILON * hi.abs(),
            "{k}: [{lo}, {hi}]"
        );
        // The maximum is at the vertex V (issue 19): its enclosure holds V's coordinates.
        assert!(lo <= vx && vx <= hi, "{k}: V's {vx} not in [{lo}, {hi}]");
    }
    assert_eq!(pair("phi"), [0.0, 0.0]);
}
