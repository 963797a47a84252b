//! Certified accuracy maps (issue 12): nodes equal single-pose certificates; thread counts,
//! shards and resume give byte-identical files; the CSV/JSON schema; the plots.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicBool, Ordering};

use robacc_verify::certify::robots::Robot;
use robacc_verify::certify::{Method, Request};
use robacc_verify::output::{self, journal};
use robacc_verify::sets::Region;
use robacc_verify::solve::bnb::Options;
use robacc_verify::study::map::{self, Domain, MapError, MapSpec, RunOptions, Shard, CHUNK};
use robacc_verify::Real;

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("robacc-map-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    d
}

fn planar(robot: &Robot, region: &str, phi_deg: &[f64], grid: usize) -> MapSpec {
    MapSpec {
        domain: Domain::Planar {
            region: Region::parse(region).unwrap(),
            phi: phi_deg.iter().map(|d| d.to_radians()).collect(),
        },
        grid,
        eps: [robot.reference_eps(); 3],
        options: Options {
            direction_diagnostic: false,
            ..Options::default()
        },
        method: Method::Both,
        command: "test".into(),
    }
}

/// Every file of a directory (recursively, journal excluded), by relative path.
fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut out = BTreeMap::new();
    for e in fs::read_dir(dir).unwrap() {
        let e = e.unwrap();
        let name = e.file_name().to_string_lossy().to_string();
        if e.path().is_file() {
            out.insert(name, fs::read(e.path()).unwrap());
        }
    }
    out
}

fn assert_same_files(a: &Path, b: &Path) {
    let (fa, fb) = (files(a), files(b));
    assert_eq!(
        fa.keys().collect::<Vec<_>>(),
        fb.keys().collect::<Vec<_>>(),
        "{} vs {}",
        a.display(),
        b.display()
    );
    for (k, v) in &fa {
        assert!(
            v == &fb[k],
            "{k} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
}

/// A map run with its journal in `dir` (as the command line runs it).
fn run_in_dir(
    robot: &Robot,
    spec: &MapSpec,
    opts: &RunOptions,
    dir: &Path,
    resume: bool,
) -> Result<map::Map, MapError> {
    let params = spec.parameters(robot)?;
    let mut j = journal::Journal::open(dir, &params, opts.shard, resume)?;
    map::run_stored(robot, spec, opts, &mut j)
}

/// Runs `spec` in `dir` and writes the map.
fn run_to(robot: &Robot, spec: &MapSpec, opts: &RunOptions, dir: &Path) -> map::Map {
    let m = run_in_dir(robot, spec, opts, dir, false).unwrap();
    output::write_map(&m, dir, opts.shard.n == 1).unwrap();
    m
}

/// Every node of the map of `spec` equals the single-pose report of [`Robot::certify`] at its
/// pose: refusals, branch, and per measure the bounds (bit for bit), status, verdict, float
/// corner value and direction diagnostic. Returns the number of (non-refused) nodes compared
/// and of those certified by branch and bound in some measure.
fn compare_with_reports(robot: &Robot, spec: &MapSpec) -> (usize, usize) {
    let m = map::run(robot, spec, &RunOptions::default()).unwrap();
    assert_eq!(m.nodes.len(), m.total_nodes);
    assert!(m.nodes.len() > 5);
    let (mut computed, mut by_bnb) = (0, 0);
    for r in &m.nodes {
        let req = Request {
            pose: r.node.pose.map(Real::from_f64),
            eps: spec.eps,
            options: spec.options.clone(),
            method: spec.method,
            edges: None,
        };
        match robot.certify(&req) {
            Err(_) => assert!(r.refused.is_some(), "{:?}", r.node),
            Ok(rep) => {
                computed += 1;
                assert!(r.refused.is_none());
                assert_eq!(r.branch_proved, rep.branch_proved);
                assert_eq!(r.measures.len(), rep.measures.len());
                by_bnb += usize::from(rep.measures.iter().any(|m| m.stats.boxes > 0));
                for (k, c) in m.params.measures.iter().zip(&r.measures) {
                    let mr = rep.measure(k).unwrap();
                    let bits = |v: Option<f64>| v.map(f64::to_bits);
                    assert_eq!(bits(c.lower), bits(mr.lower), "{k} {:?}", r.node);
                    assert_eq!(bits(c.upper), bits(mr.upper), "{k} {:?}", r.node);
                    assert_eq!(c.status, mr.status, "{k} {:?}", r.node);
                    assert_eq!(c.verdict, Some(mr.fast_path.verdict), "{k} {:?}", r.node);
                    assert_eq!(bits(c.corner), bits(mr.corner.as_ref().map(|c| c.value)));
                    let dir = mr.fast_path.direction_variation_deg.as_ref().map(|v| {
                        v.iter()
                            .map(|d| d.unwrap_or(f64::INFINITY))
                            .fold(0.0, f64::max)
                    });
                    assert_eq!(bits(c.direction_deg), bits(dir), "{k} {:?}", r.node);
                }
            }
        }
    }
    (computed, by_bnb)
}

#[test]
fn nodes_equal_single_pose_certificates() {
    let cases: Vec<(Robot, MapSpec)> = {
        let r = Robot::by_name("3rpr", None).unwrap();
        let mut s = planar(&r, "disk:0.26", &[0.0, 10.0], 9);
        s.options.direction_diagnostic = true;
        let p = Robot::by_name("3prr", None).unwrap();
        let sp = planar(
            &p,
            "polygon:0,0.3;-0.2598076211353316,-0.15;0.2598076211353316,-0.15",
            &[10.0],
            7,
        );
        let a = Robot::by_name("agile-eye", None).unwrap();
        let mut sa = planar(&a, "disk:1", &[0.0], 4);
        sa.domain = Domain::Polar {
            theta_max: 40f64.to_radians(),
            sigma: vec![60f64.to_radians()],
        };
        vec![(r, s), (p, sp), (a, sa)]
    };
    for (robot, spec) in &cases {
        let (computed, _) = compare_with_reports(robot, spec);
        assert!(computed > 0, "{}", robot.name());
    }
    // The 3-RPR disk of radius 0.26 crosses the singularity circle (r = 0.25 at phi = 0):
    // nodes beyond it are refused or not certified, never given a bound of the wrong branch;
    // the direction diagnostic is there where the fast path ran.
    let (robot, spec) = &cases[0];
    let m = map::run(robot, spec, &RunOptions::default()).unwrap();
    assert!(m.nodes.iter().any(|r| r
        .measures
        .first()
        .is_some_and(|c| c.direction_deg.is_some())));
}

/// The map's lean certificate near the 3-RPR's singular circle (0.25 m at φ = 0; these nodes
/// are 4.5–8.5 mm from it, where the branch proof needs many pieces and the fast path its
/// cell-by-cell tests; `examples/near_circle_stages.rs` counts them), for every method, with the direction diagnostic, and with a box budget
/// so small that the branch and bound runs out (its bound then keeps the best verified corner).
#[test]
fn lean_nodes_equal_reports_near_the_singular_circle_for_every_method() {
    let robot = Robot::by_name("3rpr", None).unwrap();
    let mut spec = planar(&robot, "box:-0.002,0.002,-0.2455,-0.2415", &[0.0], 4);
    spec.options.direction_diagnostic = true;
    for method in [Method::Both, Method::Corners, Method::Certify] {
        spec.method = method;
        let (computed, bnb) = compare_with_reports(&robot, &spec);
        assert_eq!(computed, 12, "{method:?}");
        if method == Method::Certify {
            assert_eq!(bnb, 12);
        }
    }
    spec.method = Method::Certify;
    spec.options.max_boxes = 2;
    spec.options.direction_diagnostic = false;
    let (computed, _) = compare_with_reports(&robot, &spec);
    assert_eq!(computed, 12);
    let m = map::run(&robot, &spec, &RunOptions::default()).unwrap();
    assert!(m.nodes.iter().any(|r| r
        .measures
        .iter()
        .any(|c| c.status == robacc_verify::solve::bnb::Status::BudgetExhausted)));
}

#[test]
fn thread_counts_and_shards_give_identical_files() {
    let robot = Robot::by_name("3rpr", None).unwrap();
    let spec = planar(&robot, "disk:0.245", &[0.0, 10.0], 15);
    let one = tmp("threads1");
    let two = tmp("threads2");
    let m1 = run_to(
        &robot,
        &spec,
        &RunOptions {
            threads: Some(1),
            ..Default::default()
        },
        &one,
    );
    run_to(
        &robot,
        &spec,
        &RunOptions {
            threads: Some(2),
            ..Default::default()
        },
        &two,
    );
    assert_same_files(&one, &two);
    // Three shards, merged.
    let mut parts = Vec::new();
    let mut dirs = Vec::new();
    for k in 1..=3 {
        let d = tmp(&format!("shard{k}"));
        let shard = Shard { k, n: 3 };
        let m = run_to(
            &robot,
            &spec,
            &RunOptions {
                shard,
                threads: Some(2),
                ..Default::default()
            },
            &d,
        );
        assert!(m.nodes.iter().all(|r| r.node.index % 3 == k - 1));
        dirs.push(d);
    }
    for d in &dirs {
        parts.push(journal::load(d).unwrap());
    }
    // Missing or repeated shards are refused.
    assert!(matches!(
        map::merge(parts[..2].to_vec()),
        Err(MapError::Mismatch(_))
    ));
    let mut twice = parts.clone();
    twice[2] = parts[1].clone();
    assert!(matches!(map::merge(twice), Err(MapError::Mismatch(_))));
    let merged = map::merge(parts).unwrap();
    assert_eq!(merged.nodes, m1.nodes);
    let md = tmp("merged");
    output::write_map(&merged, &md, true).unwrap();
    assert_same_files(&one, &md);
    for d in [one, two, md].iter().chain(&dirs) {
        let _ = fs::remove_dir_all(d);
    }
}

#[test]
fn resume_after_interruption_equals_an_uninterrupted_run() {
    let robot = Robot::by_name("3rpr", None).unwrap();
    // About 2 × 2900 nodes: several chunks.
    let spec = planar(&robot, "disk:0.245", &[0.0, 10.0], 61);
    let full = tmp("full");
    let m = run_to(&robot, &spec, &RunOptions::default(), &full);
    let chunks = m.nodes.len().div_ceil(CHUNK);
    assert!(chunks >= 3, "{chunks}");

    // Interrupted after the first chunk (as Ctrl-C does).
    let part = tmp("part");
    let cancel = AtomicBool::new(false);
    let stop = |_p: map::Progress| cancel.store(true, Ordering::SeqCst);
    let opts = RunOptions {
        cancel: Some(&cancel),
        progress: Some(&stop),
        ..Default::default()
    };
    match run_in_dir(&robot, &spec, &opts, &part, false) {
        Err(MapError::Interrupted { done, total }) => {
            assert_eq!(done, CHUNK);
            assert_eq!(total, m.nodes.len());
        }
        other => panic!("expected an interruption, got {other:?}"),
    }
    let jdir = journal::journal_dir(&part);
    assert!(jdir.join("chunk-000000.csv").exists());
    assert!(!jdir.join("chunk-000001.csv").exists());
    // A kill in the middle of writing leaves a temporary file: ignored.
    fs::write(jdir.join("chunk-000001.tmp"), "0,0,garbage").unwrap();
    // Without --resume an existing journal is refused; with other parameters too.
    assert!(matches!(
        run_in_dir(&robot, &spec, &RunOptions::default(), &part, false),
        Err(MapError::Mismatch(_))
    ));
    let mut other = spec.clone();
    other.grid = 60;
    assert!(matches!(
        run_in_dir(&robot, &other, &RunOptions::default(), &part, true),
        Err(MapError::Mismatch(_))
    ));
    let resumed = run_in_dir(&robot, &spec, &RunOptions::default(), &part, true).unwrap();
    output::write_map(&resumed, &part, true).unwrap();
    assert_same_files(&full, &part);

    // Finished chunks are read, not recomputed: a planted value in the journal survives a
    // resume (a recomputation would overwrite it).
    let c0 = jdir.join("chunk-000000.csv");
    let text = fs::read_to_string(&c0).unwrap();
    let first = text.lines().next().unwrap();
    let fields: Vec<&str> = first.split(',').collect();
    assert!(fields[7].is_empty(), "the first node is refused: {first}");
    let mut planted: Vec<String> = fields.iter().map(|s| s.to_string()).collect();
    planted[10] = "0.125".into(); // position_upper_m
    let new_text = text.replacen(first, &planted.join(","), 1);
    fs::write(&c0, new_text).unwrap();
    let again = run_in_dir(&robot, &spec, &RunOptions::default(), &part, true).unwrap();
    assert_eq!(again.nodes[0].measures[0].upper, Some(0.125));
    assert_eq!(again.nodes[1..], m.nodes[1..]);
    for d in [full, part] {
        let _ = fs::remove_dir_all(d);
    }
}

#[test]
fn csv_and_json_schema() {
    let robot = Robot::by_name("3rpr", None).unwrap();
    let mut spec = planar(&robot, "disk:0.26", &[0.0, 10.0], 21);
    spec.options.direction_diagnostic = true;
    spec.command = "robacc-verify map --robot 3rpr --region 'disk:0.26'".into();
    let dir = tmp("schema");
    let m = run_to(&robot, &spec, &RunOptions::default(), &dir);

    let j: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(dir.join("map.json")).unwrap()).unwrap();
    assert_eq!(j["format"], "robacc-verify map 1");
    assert_eq!(j["parameters"]["robot"], "3rpr");
    assert_eq!(j["parameters"]["domain"]["kind"], "planar");
    assert_eq!(j["parameters"]["domain"]["region"], "disk:0.26");
    assert_eq!(j["parameters"]["grid"], 21);
    assert_eq!(j["parameters"]["eps"][0], "0.0002");
    assert_eq!(j["command"], spec.command.as_str());
    assert_eq!(j["shard"], "1/1");
    let n = j["nodes"].as_u64().unwrap() as usize;
    assert_eq!(n, m.nodes.len());
    assert_eq!(j["total_nodes"].as_u64().unwrap() as usize, n);

    // The CSV: the header is the documented column list; one row per node; SI units.
    let csv = fs::read_to_string(dir.join("nodes.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let cols: Vec<&str> = j["columns"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    assert_eq!(header, cols);
    for want in [
        "node",
        "x_m",
        "y_m",
        "phi_rad",
        "refused",
        "position_lower_m",
        "position_upper_m",
        "position_status",
        "position_verdict",
        "orientation_upper_rad",
        "orientation_direction_deg",
    ] {
        assert!(header.contains(&want), "{want}");
    }
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), n);
    let (mut refused, mut max_upper) = (0, 0.0f64);
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r.len(), header.len());
        assert_eq!(r[col("node")].parse::<usize>().unwrap(), k);
        let x: f64 = r[col("x_m")].parse().unwrap();
        let y: f64 = r[col("y_m")].parse().unwrap();
        assert!(x.hypot(y) <= 0.26 + 1e-15, "metres: {x}, {y}");
        let phi: f64 = r[col("phi_rad")].parse().unwrap();
        assert!(phi == 0.0 || phi == 10f64.to_radians(), "radians: {phi}");
        if !r[col("refused")].is_empty() {
            refused += 1;
            continue;
        }
        if r[col("position_status")] == "certified" {
            let lo: f64 = r[col("position_lower_m")].parse().unwrap();
            let up: f64 = r[col("position_upper_m")].parse().unwrap();
            assert!(lo <= up && up - lo <= 1e-6 * up, "{lo} {up}");
            // Metres: the 3-RPR's position errors at eps = 2e-4 rad are micrometres to
            // millimetres (the paper's Fig. 10b: tens of µm).
            assert!(up > 1e-7 && up < 1e-1, "{up}");
            max_upper = max_upper.max(up);
        }
    }
    // The summary agrees with the rows.
    let layers = j["summary"]["layers"].as_array().unwrap();
    assert_eq!(layers.len(), 4); // 2 measures × 2 layers
    let total_refused: u64 = j["summary"]["refused"]
        .as_object()
        .unwrap()
        .values()
        .map(|v| v.as_u64().unwrap())
        .sum();
    assert_eq!(total_refused as usize, refused);
    let pos_max = layers
        .iter()
        .filter(|l| l["measure"] == "position")
        .map(|l| l["upper_max"].as_f64().unwrap())
        .fold(0.0, f64::max);
    assert_eq!(pos_max, max_upper);
    // Load reads the files back to the same map.
    let back = journal::load(&dir).unwrap();
    assert_eq!(back.nodes, m.nodes);
    assert_eq!(back.params, m.params);
    let _ = fs::remove_dir_all(dir);
}

#[test]
fn plots_are_produced_and_not_trivial() {
    let robot = Robot::by_name("3rpr", None).unwrap();
    let mut spec = planar(&robot, "disk:0.26", &[0.0], 31);
    spec.options.direction_diagnostic = true;
    let dir = tmp("plots");
    run_to(&robot, &spec, &RunOptions::default(), &dir);
    for stem in [
        "position_phi0deg",
        "orientation_phi0deg",
        "position_direction_phi0deg",
    ] {
        let png = dir.join(format!("{stem}.png"));
        let img = image::open(&png).unwrap().to_rgb8();
        assert_eq!(img.dimensions(), output::plot::SIZE);
        let colours: std::collections::HashSet<[u8; 3]> = img.pixels().map(|p| p.0).collect();
        assert!(colours.len() > 50, "{stem}: {} colours", colours.len());
        // The hatching of uncertified nodes beyond the singularity circle (r = 0.25).
        // (Some 20 nodes of ~17 × 17 pixels, half of them dark: thousands of pixels; text
        // anti-aliasing gives a few grey pixels at most.)
        let count = |c: [u8; 3]| img.pixels().filter(|p| p.0 == c).count();
        let (dark, light) = (count([110, 110, 110]), count([205, 205, 205]));
        assert!(
            dark > 1000 && light > 1000,
            "{stem}: no hatching ({dark}, {light})"
        );
        let svg = fs::read_to_string(dir.join(format!("{stem}.svg"))).unwrap();
        assert!(svg.starts_with("<svg"), "{stem}");
        let unit = if stem.contains("direction") || stem.starts_with("orientation") {
            "deg"
        } else {
            "µm"
        };
        let texts = svg_texts(&svg);
        assert!(
            texts.iter().any(|t| t == unit),
            "{stem}: colour-bar unit {unit}: {texts:?}"
        );
        assert!(
            texts.iter().any(|t| t.contains("certified")),
            "{stem}: footnote"
        );
    }
    // The colour bar carries numeric labels that span the plotted values (in µm).
    let m = journal::load(&dir).unwrap();
    let ups: Vec<f64> = m
        .nodes
        .iter()
        .filter_map(|r| r.measures.first().and_then(|c| c.plotted()))
        .collect();
    let (lo, hi) = ups
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(*v), b.max(*v)));
    let svg = fs::read_to_string(dir.join("position_phi0deg.svg")).unwrap();
    let labels: Vec<f64> = svg_texts(&svg)
        .iter()
        .filter_map(|t| t.parse::<f64>().ok())
        .collect();
    assert!(
        labels.iter().any(|v| *v >= lo * 1e6 && *v <= hi * 1e6),
        "no colour-bar label within [{}, {}] µm: {labels:?}",
        lo * 1e6,
        hi * 1e6
    );
    let _ = fs::remove_dir_all(dir);
}

/// The contents of the `<text>` elements of an SVG, trimmed.
fn svg_texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let body = t.split_once('>')?.1;
            Some(body.split("</text>").next()?.trim().to_string())
        })
        .collect()
}

#[test]
fn polar_plots_of_the_agile_eye() {
    let robot = Robot::by_name("agile-eye", None).unwrap();
    let mut spec = planar(&robot, "disk:1", &[0.0], 7);
    spec.domain = Domain::Polar {
        theta_max: 60f64.to_radians(),
        sigma: vec![30f64.to_radians()],
    };
    let dir = tmp("polar");
    let m = run_to(&robot, &spec, &RunOptions::default(), &dir);
    assert_eq!(m.nodes.len(), 1 + 6 * 7);
    for stem in ["tilt_sigma30deg", "torsion_sigma30deg"] {
        let img = image::open(dir.join(format!("{stem}.png")))
            .unwrap()
            .to_rgb8();
        let colours: std::collections::HashSet<[u8; 3]> = img.pixels().map(|p| p.0).collect();
        assert!(colours.len() > 20, "{stem}: {} colours", colours.len());
        let texts = svg_texts(&fs::read_to_string(dir.join(format!("{stem}.svg"))).unwrap());
        for t in ["90°", "180°", "deg", "θ cos φ (deg)"] {
            assert!(
                texts.iter().any(|x| x == t),
                "{stem}: no {t:?} in {texts:?}"
            );
        }
    }
    let _ = fs::remove_dir_all(dir);
}

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_robacc-verify"))
}

#[test]
fn cli_map_shards_and_merge() {
    let base = [
        "map",
        "--robot",
        "3rpr",
        "--region",
        "disk:0.2",
        "--phi",
        "0deg,10deg",
        "--grid",
        "11",
        "--quiet",
    ];
    let whole = tmp("cli-whole");
    let out = bin().args(base).arg("--out").arg(&whole).output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("position phi=0deg:"), "{text}");
    let mut dirs = Vec::new();
    for k in 1..=2 {
        let d = tmp(&format!("cli-shard{k}"));
        let out = bin()
            .args(base)
            .args(["--shard", &format!("{k}/2"), "--threads", "1", "--out"])
            .arg(&d)
            .output()
            .unwrap();
        assert_eq!(
            out.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        dirs.push(d);
    }
    let merged = tmp("cli-merged");
    let out = bin()
        .arg("merge")
        .args(&dirs)
        .arg("--out")
        .arg(&merged)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_same_files(&whole, &merged);
    // The command recorded reproduces the map.
    let j: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(whole.join("map.json")).unwrap()).unwrap();
    let cmd = j["command"].as_str().unwrap();
    assert!(
        cmd.starts_with(
            "robacc-verify map --robot 3rpr --region 'disk:0.2' --phi '0deg,10deg' --grid '11'"
        ),
        "{cmd}"
    );
    // Bad input: exit 2 naming the argument.
    for (args, arg) in [
        (vec!["--region", "disk:-1"], "--region"),
        (vec!["--region", "disk:0.1", "--shard", "3/2"], "--shard"),
        (vec!["--sigma", "0deg"], "--robot"),
        (vec!["--region", "disk:0.1", "--grid", "1"], "--grid"),
        (vec!["--region", "disk:0.1", "--phi", "5parsec"], "--phi"),
    ] {
        let d = tmp("cli-bad");
        let out = bin()
            .args(["map", "--robot", "3rpr", "--quiet", "--out"])
            .arg(&d)
            .args(&args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(&format!("error: {arg}:")), "{args:?}: {err}");
    }
    for d in [whole, merged].iter().chain(&dirs) {
        let _ = fs::remove_dir_all(d);
    }
}
