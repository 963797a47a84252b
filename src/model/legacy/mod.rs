//! Test only: the hand-written built-in models as they were before the design files (radii
//! instead of per-leg points), kept to prove that the built-ins through their embedded design
//! files give bit-for-bit the same certificates.
pub mod prr3;
pub mod rpr3;

#[cfg(test)]
mod tests {
    //! The built-ins through their embedded design files against the hand-written models of
    //! before: the same certificates, bit for bit, at the test poses (including those of
    //! the independent reference values (README, "Reference values"), whose values they must contain), for both methods.
    use crate::arith::scalar::Real;
    use crate::certify::{certify_pose, Method, PoseReport, Request};
    use crate::design::{builtin, Design, Geometry};
    use crate::model::Model;
    use crate::solve::bnb::Options;

    fn d(s: &str) -> Real {
        Real::decimal(s).unwrap()
    }

    fn pose(x: &str, y: &str, phi_deg: &str) -> [Real; 3] {
        [d(x), d(y), d(phi_deg).scaled(Real::deg())]
    }

    fn run<M: Model<3>>(m: &M, p: [Real; 3], eps: Real, method: Method) -> Option<PoseReport> {
        let req = Request {
            pose: p,
            eps: [eps; 3],
            options: Options {
                max_time: std::time::Duration::from_secs(20),
                ..Options::default()
            },
            method,
            edges: None,
        };
        certify_pose(m, &req).ok()
    }

    fn same(a: &Option<PoseReport>, b: &Option<PoseReport>, what: &str) {
        let (Some(a), Some(b)) = (a, b) else {
            assert_eq!(a.is_some(), b.is_some(), "{what}: setup differs");
            return;
        };
        assert_eq!(a.branch_proved, b.branch_proved, "{what}");
        for (ma, mb) in a.measures.iter().zip(&b.measures) {
            let bits = |x: Option<f64>| x.map(f64::to_bits);
            assert_eq!(bits(ma.lower), bits(mb.lower), "{what} {} lower", ma.key);
            assert_eq!(bits(ma.upper), bits(mb.upper), "{what} {} upper", ma.key);
            assert_eq!(ma.status, mb.status, "{what} {}", ma.key);
            assert_eq!(
                ma.witness.as_ref().map(|w| w.offset.clone()),
                mb.witness.as_ref().map(|w| w.offset.clone()),
                "{what} {} witness",
                ma.key
            );
        }
    }

    fn contains(r: &Option<PoseReport>, key: &str, value: f64) {
        let m = r.as_ref().unwrap().measure(key).unwrap();
        let (l, u) = (m.lower.unwrap(), m.upper.unwrap());
        assert!(
            l <= value * (1.0 + 1e-14) && u >= value * (1.0 - 1e-14),
            "{key}: [{l}, {u}] vs {value}"
        );
    }

    #[test]
    fn builtin_3rpr_design_gives_todays_certificates() {
        let Geometry::Rpr3(new) = Design::from_toml_str(builtin("3rpr").unwrap())
            .unwrap()
            .geometry
        else {
            panic!("3rpr design is not a 3rpr")
        };
        let old = super::rpr3::Rpr3::default();
        let poses = [
            pose("0.05", "0.02", "0"),
            pose("-0.1", "-0.1", "10"),
            pose("0.05", "-0.03", "10"),
            pose("0", "0", "0"),
            pose("0.2", "0.1", "-20"),
            pose("0.24", "0", "0"),
            pose("0.35", "0", "0"),
        ];
        for (k, p) in poses.iter().enumerate() {
            for method in [Method::Both, Method::Certify] {
                let (a, b) = (
                    run(&old, *p, d("2e-4"), method),
                    run(&new, *p, d("2e-4"), method),
                );
                same(&a, &b, &format!("3rpr pose {k} {method:?}"));
                if k == 0 {
                    contains(&b, "position", 8.12693516563121e-05);
                    contains(&b, "orientation", 5.00000052500011e-04);
                }
                if k == 1 {
                    contains(&b, "position", 1.15850331725458e-04);
                    contains(&b, "orientation", 5.19617621740568e-04);
                }
            }
        }
    }

    #[test]
    fn builtin_3prr_design_gives_todays_certificates() {
        let Geometry::Prr3(new) = Design::from_toml_str(builtin("3prr").unwrap())
            .unwrap()
            .geometry
        else {
            panic!("3prr design is not a 3prr")
        };
        let old = super::prr3::Prr3::default();
        let poses = [
            pose("0.1", "0", "0"),
            pose("-0.05", "0.15", "10"),
            pose("0", "0", "0"),
            pose("0.02", "-0.07", "5"),
            pose("0.3", "0.3", "0"),
            pose("0.14", "-0.08", "10"),
        ];
        for (k, p) in poses.iter().enumerate() {
            for method in [Method::Both, Method::Certify] {
                let (a, b) = (
                    run(&old, *p, d("1e-5"), method),
                    run(&new, *p, d("1e-5"), method),
                );
                same(&a, &b, &format!("3prr pose {k} {method:?}"));
                if k == 0 {
                    contains(&b, "position", 1.27912400782152e-05);
                    contains(&b, "orientation", 1.00004225103999e-04);
                }
                if k == 1 {
                    contains(&b, "position", 1.37556533578050e-05);
                    contains(&b, "orientation", 8.78339789572509e-05);
                }
            }
        }
    }

    /// Cost of a certificate through the design against the hand-written model of before,
    /// interleaved in one process (min of 60 rounds of 40 certificates each).
    #[test]
    #[ignore = "timing: cargo test --lib legacy_vs_design_timing -- --ignored --nocapture"]
    #[allow(clippy::print_stderr)]
    fn legacy_vs_design_timing() {
        fn time<M: Model<3>>(m: &M, p: [Real; 3], eps: Real) -> f64 {
            let t = std::time::Instant::now();
            for _ in 0..40 {
                std::hint::black_box(run(m, p, eps, Method::Both));
            }
            t.elapsed().as_secs_f64() / 40.0
        }
        let Geometry::Rpr3(rn) = Design::from_toml_str(builtin("3rpr").unwrap())
            .unwrap()
            .geometry
        else {
            panic!()
        };
        let Geometry::Prr3(pn) = Design::from_toml_str(builtin("3prr").unwrap())
            .unwrap()
            .geometry
        else {
            panic!()
        };
        let (ro, po) = (super::rpr3::Rpr3::default(), super::prr3::Prr3::default());
        for (name, p) in [
            ("3rpr 0.05,0.02,0", pose("0.05", "0.02", "0")),
            ("3rpr -0.1,-0.1,10", pose("-0.1", "-0.1", "10")),
            ("3rpr 0.2,0.05,0", pose("0.2", "0.05", "0")),
        ] {
            let (mut a, mut b) = (f64::MAX, f64::MAX);
            for _ in 0..60 {
                a = a.min(time(&ro, p, d("2e-4")));
                b = b.min(time(&rn, p, d("2e-4")));
            }
            eprintln!(
                "{name}: before {:.1} us, design {:.1} us, ratio {:.3}",
                a * 1e6,
                b * 1e6,
                b / a
            );
        }
        for (name, p) in [
            ("3prr 0.1,0,0", pose("0.1", "0", "0")),
            ("3prr -0.05,0.15,10", pose("-0.05", "0.15", "10")),
            ("3prr 0,0,0", pose("0", "0", "0")),
        ] {
            let (mut a, mut b) = (f64::MAX, f64::MAX);
            for _ in 0..60 {
                a = a.min(time(&po, p, d("1e-5")));
                b = b.min(time(&pn, p, d("1e-5")));
            }
            eprintln!(
                "{name}: before {:.1} us, design {:.1} us, ratio {:.3}",
                a * 1e6,
                b * 1e6,
                b / a
            );
        }
    }
}
