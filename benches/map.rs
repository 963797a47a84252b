//! Map benchmark (issue 12): a 3-RPR disk map at φ = 0°, both measures certified at tol 1e-6
//! without the direction diagnostic, against a float corner map of the same grid in the same
//! run; then the CSV and the plots.
//!
//! `cargo bench --bench map` (grid 1001, about 790,000 nodes; `MAP_GRID=301` for a quick
//! run, `MAP_THREADS=K`, `MAP_REGION=disk:0.2` for another region). Prints wall and CPU time (the machine may be shared), nodes per
//! second and the ratio. Peak memory: run the bench binary under `/usr/bin/time -v`.

use std::time::Instant;

use rayon::prelude::*;

use robacc_verify::certify::robots::Robot;
use robacc_verify::certify::Method;
use robacc_verify::model::{rpr3::Rpr3, Model};
use robacc_verify::output;
use robacc_verify::sets::Region;
use robacc_verify::solve::bnb::Options;
use robacc_verify::solve::corners::FloatKinematics;
use robacc_verify::study::map::{self, Domain, MapSpec, RunOptions};
use robacc_verify::Real;

/// CPU time of the process (user + system, s), from /proc (Linux; 100 ticks per second).
fn cpu_s() -> f64 {
    std::fs::read_to_string("/proc/self/stat")
        .ok()
        .and_then(|s| {
            let rest = s.rsplit_once(')')?.1;
            let f: Vec<&str> = rest.split_whitespace().collect();
            let u: f64 = f.get(11)?.parse().ok()?;
            let k: f64 = f.get(12)?.parse().ok()?;
            Some((u + k) / 100.0)
        })
        .unwrap_or(f64::NAN)
}

fn main() {
    // `cargo bench` passes `--bench`; nothing else is accepted.
    let grid: usize = std::env::var("MAP_GRID")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1001);
    let region = std::env::var("MAP_REGION").unwrap_or_else(|_| "disk:0.245".into());
    let threads: Option<usize> = std::env::var("MAP_THREADS")
        .ok()
        .and_then(|v| v.parse().ok());
    let robot = Robot::by_name("3rpr", None).expect("built-in");
    let spec = MapSpec {
        domain: Domain::Planar {
            region: Region::parse(&region).expect("region"),
            phi: vec![0.0],
        },
        grid,
        eps: [robot.reference_eps(); 3],
        options: Options {
            rel_tol: 1e-6,
            direction_diagnostic: false,
            ..Options::default()
        },
        method: Method::Both,
        command: "bench".into(),
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .expect("pool");
    let nodes = map::nodes(&spec.domain, grid);
    let model = Rpr3::default();
    let measures = model.measures();

    let (c0, t0) = (cpu_s(), Instant::now());
    let float_max: f64 = pool.install(|| {
        nodes
            .par_iter()
            .map(|n| {
                let pose = n.pose.map(Real::from_f64);
                FloatKinematics::new(&model, &pose, &spec.eps)
                    .ok()
                    .map(|fk| {
                        fk.corners(measures)
                            .iter()
                            .flatten()
                            .map(|s| s.value)
                            .fold(0.0, f64::max)
                    })
                    .unwrap_or(0.0)
            })
            .reduce(|| 0.0, f64::max)
    });
    let (t_float, c_float) = (t0.elapsed().as_secs_f64(), cpu_s() - c0);

    let (c1, t1) = (cpu_s(), Instant::now());
    let m = map::run(
        &robot,
        &spec,
        &RunOptions {
            threads,
            ..Default::default()
        },
    )
    .expect("map");
    let (t_cert, c_cert) = (t1.elapsed().as_secs_f64(), cpu_s() - c1);

    let dir = std::env::temp_dir().join(format!("robacc-map-bench-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("dir");
    let t2 = Instant::now();
    let csv_path = dir.join("nodes.csv");
    output::csv::write_csv(&csv_path, &m.params, &m.nodes).expect("csv");
    let t_csv = t2.elapsed().as_secs_f64();
    let csv_len = std::fs::metadata(&csv_path).map(|m| m.len()).unwrap_or(0);
    let t3 = Instant::now();
    let plots = output::plot::plot_map(&m, &dir).expect("plots");
    let t_plot = t3.elapsed().as_secs_f64();
    let _ = std::fs::remove_dir_all(&dir);

    let n = m.nodes.len();
    let certified = m
        .nodes
        .iter()
        .filter(|r| {
            r.measures
                .iter()
                .all(|c| c.status == robacc_verify::solve::bnb::Status::Certified)
                && r.refused.is_none()
        })
        .count();
    let bnb = m
        .nodes
        .iter()
        .filter(|r| {
            r.measures
                .iter()
                .any(|c| c.verdict != Some(robacc_verify::certify::Agreement::CornersExact))
        })
        .count();
    println!(
        "{region}, grid {grid}: {n} nodes inside, {certified} certified in both measures, \
         {bnb} of them by branch and bound in some measure"
    );
    println!(
        "float corner map:  {t_float:.3} s wall, {c_float:.2} s CPU, {:.0} nodes/s (max {float_max:.3e})",
        n as f64 / t_float
    );
    println!(
        "certified map:     {t_cert:.3} s wall, {c_cert:.2} s CPU, {:.0} nodes/s",
        n as f64 / t_cert
    );
    println!(
        "ratio certified / float: {:.2}x wall, {:.2}x CPU",
        t_cert / t_float,
        c_cert / c_float
    );
    println!(
        "nodes.csv: {t_csv:.3} s ({:.1} MB); plots ({} files, PNG + SVG): {t_plot:.3} s",
        csv_len as f64 / 1e6,
        plots.len()
    );
}
