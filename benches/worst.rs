//! The worst case over a region (issue 13's and issue 22's performance cases: the 3-RPR disk,
//! the 3-PRR triangle, the Agile Eye's cap, the hexapod's box, the 3-RPR path): cells, wall
//! time and the relative gap reached within the budget, beside the time of a dense map (no
//! guarantee between its nodes; none for the hexapod's box and the path). Not a timed test: it prints a table. Budgets: `WORST_MAX_TIME` (s,
//! default 60, per case) and `WORST_MAX_CELLS` (default 200000, per case and measure: each
//! measure is studied on its own); `MAP_GRID` (default 41).
//! Run: `cargo bench --bench worst`.

use std::time::{Duration, Instant};

use robacc_verify::certify::robots::Robot;
use robacc_verify::certify::Method;
use robacc_verify::sets::{PoseSet, Region};
use robacc_verify::solve::bnb::Options;
use robacc_verify::study::map::{self, Domain, MapSpec, RunOptions};
use robacc_verify::study::worst::{certify_worst, WorstSpec};

/// Robot, region, phi, theta_max, sigma, gap.
type Case<'a> = (
    &'a str,
    Option<String>,
    Option<&'a str>,
    Option<&'a str>,
    Option<&'a str>,
    f64,
);

fn env(name: &str, default: f64) -> f64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn main() {
    let max_time = Duration::from_secs_f64(env("WORST_MAX_TIME", 60.0));
    let max_cells = env("WORST_MAX_CELLS", 200_000.0) as usize;
    let grid = env("MAP_GRID", 41.0) as usize;
    // The 3-PRR triangle 0.3 (cos a_i, sin a_i) shrunk by 5 mm from every edge: inradius
    // 0.145, circumradius 0.29.
    let r = 0.29;
    let tri = format!(
        "polygon:0,{r};{},{};{},{}",
        -r * 30f64.to_radians().cos(),
        -r * 0.5,
        r * 30f64.to_radians().cos(),
        -r * 0.5
    );
    let cases: Vec<Case> = vec![
        (
            "3rpr",
            Some("disk:0.245".into()),
            Some("0deg..10deg"),
            None,
            None,
            1e-4,
        ),
        (
            "3prr",
            Some(tri.clone()),
            Some("0deg..10deg"),
            None,
            None,
            1e-4,
        ),
        (
            "agile-eye",
            None,
            None,
            Some("60deg"),
            Some("0deg..120deg"),
            1e-3,
        ),
        (
            "hexapod",
            Some("box:-50mm,50mm,-50mm,50mm,0.45,0.55".into()),
            None,
            None,
            None,
            1e-3,
        ),
    ];
    let mut sets: Vec<(&str, PoseSet, f64)> = cases
        .into_iter()
        .map(|(name, region, phi, theta, sigma, gap)| {
            let robot = Robot::by_name(name, None).expect("robot");
            let set =
                PoseSet::from_texts(&robot, region.as_deref(), phi, theta, sigma).expect("set");
            (name, set, gap)
        })
        .collect();
    // The path: (−0.2, −0.1, 0°) → (0.2, −0.1, 5°) → (0.2, 0.1, 10°) → (−0.2, 0.1, 0°).
    let rpr = Robot::by_name("3rpr", None).expect("robot");
    let path = "x,y,phi\n-0.2,-0.1,0\n0.2,-0.1,5deg\n0.2,0.1,10deg\n-0.2,0.1,0\n";
    let vertices = robacc_verify::study::worst::parse_path_csv(&rpr, path).expect("path");
    sets.push(("3rpr", PoseSet::Path { vertices }, 1e-5));
    println!("| case | gap asked | cells | time (s) | gap reached | status | failed parts | map {grid}x{grid} nodes (s) |");
    println!("|---|--:|--:|--:|--:|---|--:|--:|");
    for (name, set, gap) in sets {
        let robot = Robot::by_name(name, None).expect("robot");
        let spec = WorstSpec {
            set: set.clone(),
            eps: robot.default_eps(),
            gap,
            options: Options {
                max_boxes: max_cells,
                max_time,
                ..Options::default()
            },
            measures: None,
            threshold: None,
            sources: None,
        };
        let t0 = Instant::now();
        let rep = certify_worst(&robot, &spec).expect("study");
        let t = t0.elapsed().as_secs_f64();
        let reached: Vec<String> = rep
            .measures
            .iter()
            .map(|m| match (m.lower, m.upper) {
                // With unproved parts `upper` covers the rest only: no gap over the set.
                _ if !rep.failed.is_empty() => format!("{} – (parts unproved)", m.key),
                (Some(l), Some(u)) if u > 0.0 => format!("{} {:.2e}", m.key, (u - l) / u),
                _ => format!("{} -", m.key),
            })
            .collect();
        let status: Vec<&str> = rep.measures.iter().map(|m| m.status.as_str()).collect();
        // A map over the same set (two layers: the ends of the phi/sigma range).
        let domain = match &set {
            PoseSet::Planar { region, phi } => Some(Domain::Planar {
                region: Region::parse(&region.text()).expect("region"),
                phi: vec![phi[0].f, phi[1].f],
            }),
            PoseSet::Polar { theta_max, sigma } => Some(Domain::Polar {
                theta_max: theta_max.f,
                sigma: vec![sigma[0].f, sigma[1].f],
            }),
            PoseSet::Spatial { .. } | PoseSet::Path { .. } => None,
        };
        let map_text = match domain {
            None => "-".to_string(),
            Some(domain) => {
                let mspec = MapSpec {
                    domain,
                    grid,
                    eps: robot.default_eps_n::<3>().unwrap(),
                    options: Options {
                        direction_diagnostic: false,
                        ..Options::default()
                    },
                    method: Method::Both,
                    command: String::new(),
                };
                let t1 = Instant::now();
                let m = map::run(&robot, &mspec, &RunOptions::default()).expect("map");
                let tm = t1.elapsed().as_secs_f64();
                format!("{} nodes, {tm:.1}", m.nodes.len())
            }
        };
        let kind = match &set {
            PoseSet::Path { .. } => "path",
            _ => "region",
        };
        println!(
            "| {name} {kind} | {gap:e} | {} | {t:.1} | {} | {} | {} | {map_text} |",
            rep.cells,
            reached.join(", "),
            status.join(", "),
            rep.failed.len(),
        );
    }
}
