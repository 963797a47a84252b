//! The direction diagnostic over the papers' workspaces: certified upper bounds of the
//! variation of the direction of ∂X/∂q_k over the box, against an independent float sample
//! (float Jacobians on a 3×3×3 grid of the box, which includes its corners: the paper's own
//! estimate). Usage: cargo run --release --example dirscan
use robacc_verify::arith::linalg::inverse;
use robacc_verify::certify::robots::Robot;
use robacc_verify::certify::{Method, Request};
use robacc_verify::model::{prr3::Prr3, rpr3::Rpr3, Model};
use robacc_verify::solve::problem::{jac_f, Problem};
use robacc_verify::Real;

/// Spread (deg) of the direction of ∂X/∂q_k over an n×n×n grid of the box, per joint.
fn sampled<M: Model<3>>(m: &M, pose: [f64; 3], eps: f64, n: usize) -> Option<[f64; 3]> {
    let p = Problem::new(m, &pose.map(Real::from_f64), &[Real::from_f64(eps); 3]).ok()?;
    let mut out = [0.0; 3];
    for (k, o) in out.iter_mut().enumerate() {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for idx in 0..n * n * n {
            let ijk = [idx % n, idx / n % n, idx / (n * n)];
            let t = ijk.map(|i| eps * (2.0 * i as f64 / (n - 1) as f64 - 1.0));
            let d = p.solve_f(&t)?;
            let ci = inverse(&jac_f(m, &p.nom_f, &d, &t, true))?;
            let gt = jac_f(m, &p.nom_f, &d, &t, false);
            let jx: f64 = -(0..3).map(|j| ci[0][j] * gt[j][k]).sum::<f64>();
            let jy: f64 = -(0..3).map(|j| ci[1][j] * gt[j][k]).sum::<f64>();
            let a = jy.atan2(jx);
            lo = lo.min(a);
            hi = hi.max(a);
        }
        *o = (hi - lo).to_degrees();
    }
    Some(out)
}

fn main() {
    for name in ["3rpr", "3prr"] {
        let r = Robot::by_name(name, None).expect("robot");
        for phi in [0.0f64, 10.0] {
            let (mut cert, mut samp, mut ratio) = (vec![], vec![], vec![]);
            let mut worst = (0.0f64, [0.0; 2]);
            for i in 0..=40 {
                for j in 0..=40 {
                    let (x, y) = (-0.3 + 0.015 * i as f64, -0.3 + 0.015 * j as f64);
                    let inside = if name == "3rpr" {
                        x.hypot(y) <= 0.245
                    } else {
                        y >= -0.15 && y <= 0.3 - 3f64.sqrt() * x.abs()
                    };
                    if !inside {
                        continue;
                    }
                    let pose = [x, y, phi.to_radians()];
                    let req = Request {
                        pose: [Real::from_f64(x), Real::from_f64(y), Real::degrees(phi)],
                        eps: [r.reference_eps(); 3],
                        options: Default::default(),
                        method: Method::Corners,
                        edges: None,
                    };
                    let Ok(rep) = r.certify(&req) else { continue };
                    let Some(v) = rep
                        .measure("position")
                        .and_then(|m| m.fast_path.direction_variation_deg.clone())
                    else {
                        continue;
                    };
                    let s = if name == "3rpr" {
                        sampled(&Rpr3::default(), pose, 2e-4, 3)
                    } else {
                        sampled(&Prr3::default(), pose, 1e-5, 3)
                    };
                    let Some(s) = s else { continue };
                    // Joint 1 only, as the paper's Figs. 9 and 14 (the others by symmetry).
                    let c = v[0].unwrap_or(f64::INFINITY);
                    cert.push(c);
                    samp.push(s[0]);
                    ratio.push(c / s[0].max(1e-12));
                    if c > worst.0 {
                        worst = (c, [x, y]);
                    }
                }
            }
            let stats = |v: &mut Vec<f64>| {
                v.sort_by(|a, b| a.total_cmp(b));
                (v[v.len() / 2], v[v.len() * 95 / 100], v[v.len() - 1])
            };
            let (cm, c95, cmax) = stats(&mut cert);
            let (sm, s95, smax) = stats(&mut samp);
            let (rm, r95, rmax) = stats(&mut ratio);
            println!(
                "{name} phi={phi}: {} poses; joint 1, deg: certified median {cm:.4} / 95% {c95:.4} / max {cmax:.4} (at {:?}); sampled median {sm:.4} / 95% {s95:.4} / max {smax:.4}; certified/sampled median {rm:.3} / 95% {r95:.3} / max {rmax:.3}",
                cert.len(),
                worst.1
            );
        }
    }
}
