//! Using robacc-verify as a library: certify one pose of a built-in robot or of a design file
//! and print the certified bounds.
//!
//! ```sh
//! cargo run --example certify_pose                       # 3rpr at (50 mm, −30 mm, 10°)
//! cargo run --example certify_pose -- examples/designs/3rrr.toml 20mm,-10mm,5deg
//! ```
//! The CI also builds this file as the `main.rs` of a separate crate that depends on
//! robacc-verify (`.ci/run`), with nothing but what the crate's documentation says.

use robacc_verify::arith::quantity::{parse_list, Kind};
use robacc_verify::{Request, Robot, Status};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let robot = Robot::resolve(args.first().map_or("3rpr", String::as_str), None)?;
    let pose_text = args.get(1).map_or("50mm,-30mm,10deg", String::as_str);
    // Units by coordinate: lengths for x, y; angles for φ (or the T&T angles).
    let kinds: Vec<Kind> = robot.pose_is_angle().into_iter().map(Kind::of).collect();
    let p = parse_list(pose_text, &kinds)?;
    // 3 pose coordinates and joints, or 6 for a Gough–Stewart platform.
    let report = match robot.dof() {
        6 => {
            let pose: [_; 6] = p.try_into().map_err(|_| "expected 6 pose coordinates")?;
            robot.certify(&Request::new(pose, robot.default_eps_n().ok_or("eps")?))?
        }
        _ => {
            let pose: [_; 3] = p.try_into().map_err(|_| "expected 3 pose coordinates")?;
            robot.certify(&Request::new(pose, robot.default_eps_n().ok_or("eps")?))?
        }
    };

    println!(
        "{} ({}) at {pose_text}: {}",
        report.robot,
        robot.family(),
        report.status.as_str()
    );
    for m in &report.measures {
        match (m.lower, m.upper) {
            (Some(lower), Some(upper)) => println!(
                "  {:<12} [{lower:.6e}, {upper:.6e}] {}  {}",
                m.key,
                m.unit,
                m.status.as_str()
            ),
            _ => println!(
                "  {:<12} {}: {}",
                m.key,
                m.status.as_str(),
                m.reason.as_deref().unwrap_or("")
            ),
        }
    }
    if report.status != Status::Certified {
        std::process::exit(3);
    }
    Ok(())
}
