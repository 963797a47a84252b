//! Diagnostics of the 3-RPR map nodes near the singular circle (issue 12): which nodes the
//! fast path does not prove, which of its tests fail, and what the branch and bound costs.
//! Usage: cargo run --release --example near_circle -- [GRID] [R_MIN] [MAX_NODES]
use std::time::Instant;

use robacc_verify::certify::robots::Robot;
use robacc_verify::certify::{Agreement, Method, Request};
use robacc_verify::sets::Region;
use robacc_verify::solve::bnb::Options;
use robacc_verify::solve::fastpath::Check;
use robacc_verify::study::map::{nodes, Domain};
use robacc_verify::Real;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let grid: usize = a.get(1).and_then(|s| s.parse().ok()).unwrap_or(1001);
    let r_min: f64 = a.get(2).and_then(|s| s.parse().ok()).unwrap_or(0.2435);
    let max: usize = a.get(3).and_then(|s| s.parse().ok()).unwrap_or(20);
    let robot = Robot::by_name("3rpr", None).expect("built-in");
    let domain = Domain::Planar {
        region: Region::parse("disk:0.245").expect("region"),
        phi: vec![0.0],
    };
    let all = nodes(&domain, grid);
    let near: Vec<_> = all
        .iter()
        .filter(|n| n.pose[0].hypot(n.pose[1]) >= r_min)
        .collect();
    println!("{} nodes, {} with r >= {r_min}", all.len(), near.len());
    let (mut slow, mut t_fast, mut t_slow, mut shown) = (0usize, 0.0, 0.0, 0usize);
    for n in &near {
        let req = Request {
            pose: n.pose.map(Real::from_f64),
            eps: [robot.reference_eps(); 3],
            options: Options {
                direction_diagnostic: false,
                ..Options::default()
            },
            method: Method::Both,
            edges: None,
        };
        let t = Instant::now();
        let r = robot.certify(&req).expect("certify");
        let dt = t.elapsed().as_secs_f64();
        let exact = r
            .measures
            .iter()
            .all(|m| m.fast_path.verdict == Agreement::CornersExact && m.stats.boxes == 0);
        if exact {
            t_fast += dt;
            continue;
        }
        slow += 1;
        t_slow += dt;
        if shown < max {
            shown += 1;
            let rr = n.pose[0].hypot(n.pose[1]);
            println!(
                "node ({:.5}, {:.5}) r = {rr:.5} (circle - r = {:.2} mm): {:.1} ms",
                n.pose[0],
                n.pose[1],
                (0.25 - rr) * 1e3,
                dt * 1e3
            );
            for m in &r.measures {
                let failed: Vec<String> = m
                    .fast_path
                    .conditions
                    .iter()
                    .map(|c| {
                        let s: String = c
                            .per_joint
                            .iter()
                            .map(|p| if *p == Check::Proved { '1' } else { '0' })
                            .collect();
                        format!("{}={s}", c.name)
                    })
                    .collect();
                println!(
                    "  {}: {:?} {:?} boxes {} mono {} convex {} bisected {} {:.1} ms; [{:?}, {:?}]  {}",
                    m.key,
                    m.status,
                    m.fast_path.verdict,
                    m.stats.boxes,
                    m.stats.monotone,
                    m.stats.convex,
                    m.stats.bisected,
                    m.stats.elapsed.as_secs_f64() * 1e3,
                    m.lower,
                    m.upper,
                    failed.join(" ")
                );
            }
        }
    }
    println!(
        "not fast-path: {slow} of {} ({:.1} ms each); fast: {:.1} us each",
        near.len(),
        t_slow / slow.max(1) as f64 * 1e3,
        t_fast / (near.len() - slow).max(1) as f64 * 1e6
    );
}
