//! Building a design from its parsed file: the top level, then the legs of each family
//! (planar, spherical 3-RRR, Gough–Stewart), with the family's own checks.

use std::ops::Range;
use std::path::Path;

use super::node::{Entry, Node, V};
use super::*;
use crate::arith::interval::Interval;
use crate::arith::quantity::Kind;
use crate::arith::scalar::Real;
use crate::model::gough_stewart::GoughStewartParams;
use crate::model::prr3::{Prr3, Prr3Leg};
use crate::model::rpr3::Rpr3;
use crate::model::rpr3_prismatic::Rpr3Prismatic;
use crate::model::rrr3::{Rrr3, Rrr3Leg};
use crate::model::srrr3_params::{Srrr3Leg, Srrr3Params};

/// The top-level keys accepted before the family is known (the family's own list is checked
/// next); a `gough-stewart` file is checked against its own list from the start.
pub(super) const TOP_KEYS: &[&str] = &[
    "family",
    "name",
    "eps",
    "leg",
    "frame",
    "requirement",
    "tolerance",
    "clearance",
];
/// A requirements-only file: a built-in robot, its requirements, tolerances and clearances.
pub(super) const BUILTIN_TOP_KEYS: &[&str] = &["robot", "requirement", "tolerance", "clearance"];

/// Where a file was read from: its directory (requirement paths are relative to it) and
/// its text (for the line of each requirement).
pub(super) struct Source<'a> {
    pub(super) dir: Option<&'a Path>,
    pub(super) text: Option<&'a str>,
}

pub(super) fn build(root: &Node, src: &Source<'_>) -> R<Design> {
    let V::Table(entries) = &root.v else {
        return expected(root, "", "a table");
    };
    let line_of = |span: &Option<Range<usize>>| {
        src.text
            .zip(span.as_ref())
            .map(|(t, s)| node::line_col(t, s.start).0)
    };
    if let Some(robot_n) = get(entries, "robot") {
        // `robot = "3rpr"` and requirements: the built-in's design, with the file's
        // requirements.
        let top = table(root, "", BUILTIN_TOP_KEYS)?;
        let names: Vec<&str> = BUILTIN.iter().map(|b| b.0).collect();
        let V::Str(name) = &robot_n.v else {
            return expected(robot_n, "robot", "a built-in robot name (a string)");
        };
        let Some(text) = builtin(name.trim()) else {
            return fail(
                &robot_n.span,
                "robot",
                DesignErrorKind::UnknownName {
                    what: "robot",
                    found: name.clone(),
                    expected: names.join(", "),
                    suggestion: nearest(name.trim(), &names),
                },
            );
        };
        let inner = node::from_toml(text).expect("built-in designs are valid TOML");
        let mut d = build(
            &inner,
            &Source {
                dir: None,
                text: None,
            },
        )
        .unwrap_or_else(|_| panic!("built-in design {name} is valid"));
        let (reqs, mirrors) =
            requirement::parse_all(get(top, "requirement"), d.family, src.dir, &line_of)?;
        d.requirements = reqs;
        d.reqs = mirrors;
        d.builtin = Some(name.trim().to_string());
        if let Some((t, tm, cm)) = super::tolerance::parse(
            get(top, "tolerance"),
            get(top, "clearance"),
            d.family,
            &d.geometry,
        )? {
            d.tolerances = Some(t);
            d.tols = tm;
            d.clears = cm;
        }
        return Ok(d);
    }
    let named = entries
        .iter()
        .find(|e| e.key == "family")
        .and_then(|e| match &e.node.v {
            V::Str(f) => Family::from_name(f),
            _ => None,
        });
    let first = match named {
        Some(Family::GoughStewart) => Family::GoughStewart.top_keys(),
        _ => TOP_KEYS,
    };
    let top = table(root, "", first)?;
    let fam_node = require(top, root, "", "family", "the robot's family")?;
    let names: Vec<&str> = Family::ALL.iter().map(|f| f.name()).collect();
    let family = match &fam_node.v {
        V::Str(s) => Family::from_name(s).map_or_else(
            || {
                fail(
                    &fam_node.span,
                    "family",
                    DesignErrorKind::UnknownFamily {
                        found: s.clone(),
                        expected: names.join(", "),
                        suggestion: nearest(s, &names),
                    },
                )
            },
            Ok,
        )?,
        _ => return expected(fam_node, "family", "a family name (a string)"),
    };
    table(root, "", family.top_keys())?;
    let n = family.legs();
    let name = match get(top, "name") {
        None => None,
        Some(Node { v: V::Str(s), .. }) => Some(s.clone()),
        Some(n) => return expected(n, "name", "a string"),
    };
    let jkind = Kind::of(family.joint_is_angle());
    let leg_tables = format!("{} [[leg]] tables", if n == 6 { "six" } else { "three" });
    let eps = match get(top, "eps") {
        None => None,
        Some(node @ Node { v: V::Array(_), .. }) => {
            let what = format!(
                "one quantity, or an array of {}",
                if n == 6 { "six" } else { "three" }
            );
            let items = array(node, "eps", n, &what)?;
            let mut v = Vec::with_capacity(n);
            for (k, it) in items.iter().enumerate() {
                v.push(positive(it, &format!("eps[{}]", k + 1), jkind)?);
            }
            Some(v)
        }
        Some(node) => Some(vec![positive(node, "eps", jkind)?; n]),
    };
    let eps_all = eps.clone().unwrap_or(vec![family.default_eps(); n]);
    let eps3 = [eps_all[0], eps_all[1], eps_all[2]];
    let legs_node = require(top, root, "", "leg", &leg_tables)?;
    let V::Array(legs) = &legs_node.v else {
        return expected(legs_node, "leg", leg_tables);
    };
    if legs.len() != n {
        return fail(
            &legs_node.span,
            "leg",
            DesignErrorKind::LegCount {
                expected: n,
                found: legs.len(),
            },
        );
    }
    let keys = family.leg_keys();
    let mut entries = Vec::with_capacity(n);
    for (i, l) in legs.iter().enumerate() {
        entries.push(table(l, &format!("leg[{}]", i + 1), keys)?);
    }
    let legs_ref: Vec<&Node> = legs.iter().collect();
    let p = |i: usize, key: &str| format!("leg[{}].{key}", i + 1);
    let req = |i: usize, key: &str, what: &str| {
        require(entries[i], &legs[i], &format!("leg[{}]", i + 1), key, what)
    };
    // The per-leg values of the planar families: a required point, a required positive
    // length, the optional mode and stroke of leg `i`.
    let leg_point = |i: usize, key: &str, what: &str| point(req(i, key, what)?, &p(i, key));
    let leg_length =
        |i: usize, key: &str, what: &str| positive(req(i, key, what)?, &p(i, key), Kind::Length);
    let leg_mode = |i: usize| mode(get(entries[i], "mode"), &p(i, "mode"));
    let leg_stroke = |i: usize, kind| stroke(get(entries[i], "stroke"), &p(i, "stroke"), kind);
    let geometry = match family {
        Family::Rpr3 | Family::Rpr3Prismatic => {
            let mut base = [[Real::from_f64(0.0); 2]; 3];
            let mut platform = base;
            let mut strokes = [None; 3];
            for i in 0..3 {
                base[i] = leg_point(i, "base", "the base point A_i")?;
                platform[i] = leg_point(i, "platform", "the platform point b_i")?;
                strokes[i] = leg_stroke(i, Kind::Length)?;
            }
            distinct(&base, "base points", "A", &legs_ref)?;
            distinct(&platform, "platform points", "b", &legs_ref)?;
            if family == Family::Rpr3 {
                Geometry::Rpr3(Rpr3 {
                    base,
                    platform,
                    stroke: strokes,
                    eps: eps3,
                })
            } else {
                Geometry::Rpr3Prismatic(Rpr3Prismatic {
                    base,
                    platform,
                    stroke: strokes,
                    eps: eps3,
                })
            }
        }
        Family::Prr3 => {
            let mut out = Vec::with_capacity(3);
            for i in 0..3 {
                let (dir, unit) = direction(
                    req(i, "guide_direction", "the guide direction t_i")?,
                    &p(i, "guide_direction"),
                )?;
                out.push(Prr3Leg {
                    guide_origin: leg_point(i, "guide_origin", "the guide origin G_i")?,
                    guide_direction: dir,
                    direction_is_unit: unit,
                    length: leg_length(i, "length", "the link length L_i")?,
                    platform: leg_point(i, "platform", "the platform joint c_i")?,
                    mode: leg_mode(i)?,
                    stroke: leg_stroke(i, Kind::Length)?,
                });
            }
            let platform = [0, 1, 2].map(|i| out[i].platform);
            distinct(&platform, "platform joints", "c", &legs_ref)?;
            let legs: [Prr3Leg; 3] = out.try_into().expect("three legs");
            Geometry::Prr3(Prr3 { legs, eps: eps3 })
        }
        Family::Rrr3 => {
            let mut out = Vec::with_capacity(3);
            for i in 0..3 {
                out.push(Rrr3Leg {
                    base: leg_point(i, "base", "the base joint A_i")?,
                    proximal: leg_length(i, "proximal", "the proximal link length l1_i")?,
                    distal: leg_length(i, "distal", "the distal link length l2_i")?,
                    platform: leg_point(i, "platform", "the platform joint b_i")?,
                    mode: leg_mode(i)?,
                    stroke: leg_stroke(i, Kind::Angle)?,
                });
            }
            let base = [0, 1, 2].map(|i| out[i].base);
            distinct(&base, "base joints", "A", &legs_ref)?;
            let platform = [0, 1, 2].map(|i| out[i].platform);
            distinct(&platform, "platform joints", "b", &legs_ref)?;
            let legs: [Rrr3Leg; 3] = out.try_into().expect("three legs");
            Geometry::Rrr3(Rrr3 { legs, eps: eps3 })
        }
        Family::Spherical3rrr => Geometry::Spherical3rrr(spherical(top, &entries, legs)?),
        Family::GoughStewart => {
            Geometry::GoughStewart(gough_stewart(top, root, &entries, legs, &eps_all)?)
        }
    };
    let (requirements, reqs) =
        requirement::parse_all(get(top, "requirement"), family, src.dir, &line_of)?;
    let (tolerances, tols, clears) = match super::tolerance::parse(
        get(top, "tolerance"),
        get(top, "clearance"),
        family,
        &geometry,
    )? {
        Some((t, tm, cm)) => (Some(t), tm, cm),
        None => (None, Vec::new(), Vec::new()),
    };
    let mut top_m: Vec<(String, Mv)> = vec![("family".into(), mirror(fam_node))];
    top_m.extend(
        top.iter()
            .filter(|e| {
                !matches!(
                    e.key.as_str(),
                    "family" | "leg" | "requirement" | "tolerance" | "clearance"
                )
            })
            .map(|e| (e.key.clone(), mirror(&e.node))),
    );
    let legs_m = entries
        .iter()
        .map(|es| {
            es.iter()
                .map(|e| (e.key.clone(), mirror(&e.node)))
                .collect()
        })
        .collect();
    Ok(Design {
        family,
        name,
        eps,
        geometry,
        requirements,
        tolerances,
        builtin: None,
        top: top_m,
        legs: legs_m,
        reqs,
        tols,
        clears,
    })
}

pub(super) fn cross(a: &[Real; 3], b: &[Real; 3]) -> [Interval; 3] {
    [
        a[1].iv * b[2].iv - a[2].iv * b[1].iv,
        a[2].iv * b[0].iv - a[0].iv * b[2].iv,
        a[0].iv * b[1].iv - a[1].iv * b[0].iv,
    ]
}

pub(super) fn dot(a: &[Real; 3], b: &[Real; 3]) -> Interval {
    a[0].iv * b[0].iv + a[1].iv * b[1].iv + a[2].iv * b[2].iv
}

pub(super) fn spherical(top: &[Entry], entries: &[&[Entry]], legs: &[Node]) -> R<Srrr3Params> {
    let one = Real::from_f64(1.0);
    let zero = Real::from_f64(0.0);
    let frame = match get(top, "frame") {
        None => [[one, zero, zero], [zero, one, zero], [zero, zero, one]],
        Some(n) => {
            let items = array(n, "frame", 3, "three axes [x_S, y_S, z_S]")?;
            let f = [
                vec3(&items[0], "frame[1]")?,
                vec3(&items[1], "frame[2]")?,
                vec3(&items[2], "frame[3]")?,
            ];
            for (a, b) in [(0, 1), (0, 2), (1, 2)] {
                if !dot(&f[a], &f[b]).contains(0.0) {
                    return fail(
                        &n.span,
                        "frame",
                        DesignErrorKind::Degenerate(format!(
                            "the frame axes {} and {} are not orthogonal",
                            a + 1,
                            b + 1
                        )),
                    );
                }
            }
            let c = cross(&f[0], &f[1]);
            let det = c[0] * f[2][0].iv + c[1] * f[2][1].iv + c[2] * f[2][2].iv;
            if !(det.inf() > 0.0) {
                return fail(
                    &n.span,
                    "frame",
                    DesignErrorKind::Degenerate("the frame is not right-handed".into()),
                );
            }
            f
        }
    };
    let mut out = Vec::with_capacity(3);
    for i in 0..3 {
        let path = format!("leg[{}]", i + 1);
        let p = |k: &str| format!("{path}.{k}");
        let e = entries[i];
        let req = |k: &str, what: &str| require(e, &legs[i], &path, k, what);
        let base_axis = vec3(req("base_axis", "the base axis u_i")?, &p("base_axis"))?;
        let zero_n = req("zero", "the zero direction x_i")?;
        let zero_dir = vec3(zero_n, &p("zero"))?;
        if cross(&base_axis, &zero_dir).iter().all(|c| c.contains(0.0)) {
            return fail(
                &zero_n.span,
                &p("zero"),
                DesignErrorKind::Degenerate(
                    "the zero direction is parallel to the base axis".into(),
                ),
            );
        }
        out.push(Srrr3Leg {
            base_axis,
            zero: zero_dir,
            proximal: positive(
                req("proximal", "the proximal link angle")?,
                &p("proximal"),
                Kind::Angle,
            )?,
            distal: positive(
                req("distal", "the distal link angle")?,
                &p("distal"),
                Kind::Angle,
            )?,
            platform_axis: vec3(
                req("platform_axis", "the platform axis v_i")?,
                &p("platform_axis"),
            )?,
            mode: mode(get(e, "mode"), &p("mode"))?,
        });
    }
    Ok(Srrr3Params {
        frame,
        legs: out.try_into().expect("three legs"),
    })
}

/// A spatial point: three lengths, or `{ radius, angle, z }` (`z` optional, default 0).
pub(super) fn point3(n: &Node, path: &str) -> R<[Real; 3]> {
    const WHAT: &str = "a point: an array of three lengths, or { radius = <length>, angle = \
                        <angle>, z = <length> }";
    if let V::Table(_) = &n.v {
        let e = table(n, path, &["radius", "angle", "z"])?;
        let r = quantity(
            require(e, n, path, "radius", "a length")?,
            &join(path, "radius"),
            Kind::Length,
        )?;
        let (u, _) = unit_of(
            require(e, n, path, "angle", "an angle")?,
            &join(path, "angle"),
        )?;
        let z = match get(e, "z") {
            Some(z) => quantity(z, &join(path, "z"), Kind::Length)?,
            None => Real::from_f64(0.0),
        };
        return Ok([r.scaled(u[0]), r.scaled(u[1]), z]);
    }
    let items = array(n, path, 3, WHAT)?;
    Ok([
        quantity(&items[0], &item_path(path, 0), Kind::Length)?,
        quantity(&items[1], &item_path(path, 1), Kind::Length)?,
        quantity(&items[2], &item_path(path, 2), Kind::Length)?,
    ])
}

/// The `gough-stewart` geometry: six legs with `base`, `platform`, optional `stroke`; top-level
/// optional `tool` (a point, default the origin) and `tool_axis` (three numbers, default z).
pub(super) fn gough_stewart(
    top: &[Entry],
    root: &Node,
    entries: &[&[Entry]],
    legs: &[Node],
    eps: &[Real],
) -> R<GoughStewartParams> {
    let zero = Real::from_f64(0.0);
    let mut base = [[zero; 3]; 6];
    let mut platform = base;
    let mut strokes = [None; 6];
    for i in 0..6 {
        let path = format!("leg[{}]", i + 1);
        let p = |k: &str| format!("{path}.{k}");
        let e = entries[i];
        let req = |k: &str, what: &str| require(e, &legs[i], &path, k, what);
        base[i] = point3(req("base", "the base joint A_i")?, &p("base"))?;
        platform[i] = point3(req("platform", "the platform joint b_i")?, &p("platform"))?;
        strokes[i] = stroke(get(e, "stroke"), &p("stroke"), Kind::Length)?;
        if let Some([lo, _]) = strokes[i] {
            if !(lo.iv.inf() >= 0.0) {
                return fail(
                    &get(e, "stroke").and_then(|n| n.span.clone()),
                    &p("stroke"),
                    DesignErrorKind::Degenerate("a leg length stroke must be >= 0".into()),
                );
            }
        }
    }
    for (pts, what, letter) in [
        (&base, "base joints", "A"),
        (&platform, "platform joints", "b"),
    ] {
        for i in 0..6 {
            for j in i + 1..6 {
                if !differ(&pts[i], &pts[j]) {
                    return fail(
                        &legs[j].span,
                        &format!("leg[{}]", j + 1),
                        DesignErrorKind::Degenerate(format!(
                            "{what} {letter}{} and {letter}{} coincide",
                            i + 1,
                            j + 1
                        )),
                    );
                }
            }
        }
    }
    let tool = match get(top, "tool") {
        Some(n) => point3(n, "tool")?,
        None => [zero; 3],
    };
    let tool_axis = match get(top, "tool_axis") {
        Some(n) => vec3(n, "tool_axis")?,
        None => [zero, zero, Real::from_f64(1.0)],
    };
    let _ = root;
    Ok(GoughStewartParams {
        base,
        platform,
        stroke: strokes,
        tool,
        tool_axis,
        eps: std::array::from_fn(|i| eps[i]),
    })
}
