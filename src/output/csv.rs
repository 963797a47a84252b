//! `nodes.csv`: one row per node, in node order, SI units, doubles in full (round-trip)
//! precision.
//!
//! Columns (`{p}` a pose coordinate, `{m}` a measure key, `{u}` its unit `m` or `rad`):
//!
//! | column | meaning |
//! |---|---|
//! | `node` | node number in the whole map (layer, then row, then column) |
//! | `layer` | index into the `phi` (planar) or `sigma` (spherical) list |
//! | `grid_i`, `grid_j` | column and row: x and y index (planar), phi and theta index (polar) |
//! | `{p}_{u}` | the pose certified, exactly this double (x_m, y_m, phi_rad or phi_rad, theta_rad, sigma_rad) |
//! | `refused` | empty, or why no certificate was attempted: `unreachable`, `singular`, `not_finite`, `eps` |
//! | `branch_proved` | `true`/`false`: the solution branch was proved (empty when refused) |
//! | `{m}_lower_{u}` | guaranteed lower bound of the maximum error (empty: none) |
//! | `{m}_upper_{u}` | guaranteed upper bound of the maximum error (empty: none proved) |
//! | `{m}_status` | `certified`, `budget_exhausted` (bounds proved, tolerance not met), `not_certified` |
//! | `{m}_verdict` | fast-path verdict: `corners_exact`, `corners_agree`, `corners_underestimate`, `unverified`, `undecided` (empty over all sources: no corner method there) |
//! | `{m}_corner_{u}` | the float corner maximum (the papers' method; an estimate, not a bound; empty over all sources) |
//! | `{m}_direction_deg` | direction diagnostic (max over joints, deg; `inf`: unbounded; empty: not computed) |

use std::fmt::Write as _;
use std::fs;
use std::path::Path;

use rayon::prelude::*;

use crate::certify::Agreement;
use crate::solve::bnb::Status;
use crate::study::map::{Domain, MapError, MeasureCell, Node, NodeResult, Parameters, Refusal};

/// Units of the pose coordinates (`m` or `rad`).
pub(crate) fn pose_units(params: &Parameters) -> [&'static str; 3] {
    match params.domain() {
        Ok(Domain::Polar { .. }) => ["rad", "rad", "rad"],
        _ => ["m", "m", "rad"],
    }
}

/// The column names with their unit and meaning (also recorded in `map.json`).
pub(crate) fn columns(params: &Parameters) -> Vec<(String, &'static str, String)> {
    let mut c: Vec<(String, &'static str, String)> = vec![
        ("node".into(), "", "node number in the whole map".into()),
        (
            "layer".into(),
            "",
            "index into the layer list (phi or sigma)".into(),
        ),
        ("grid_i".into(), "", "column index (x or phi)".into()),
        ("grid_j".into(), "", "row index (y or theta)".into()),
    ];
    for (l, u) in params.pose_labels.iter().zip(pose_units(params)) {
        c.push((
            format!("{l}_{u}"),
            u,
            format!("nominal {l}, exactly this double"),
        ));
    }
    c.push((
        "refused".into(),
        "",
        "why no certificate was attempted (empty: none)".into(),
    ));
    c.push((
        "branch_proved".into(),
        "",
        "the solution branch was proved".into(),
    ));
    // Over all sources the bounds say so, and the corner columns are empty.
    let (over, none) = if params.sources.is_some() {
        (
            " over all sources (actuators, tolerances, clearances)",
            " (empty: no corner method over all sources)",
        )
    } else {
        ("", "")
    };
    for (m, u) in params.measures.iter().zip(&params.measure_units) {
        let u: &'static str = if u == "m" { "m" } else { "rad" };
        c.push((
            format!("{m}_lower_{u}"),
            u,
            format!("guaranteed lower bound of the maximum {m} error{over}"),
        ));
        c.push((
            format!("{m}_upper_{u}"),
            u,
            format!("guaranteed upper bound of the maximum {m} error{over}"),
        ));
        c.push((
            format!("{m}_status"),
            "",
            "certified, budget_exhausted or not_certified".into(),
        ));
        c.push((
            format!("{m}_verdict"),
            "",
            format!("fast-path verdict{none}"),
        ));
        c.push((
            format!("{m}_corner_{u}"),
            u,
            format!("float corner maximum (estimate, not a bound){none}"),
        ));
        c.push((
            format!("{m}_direction_deg"),
            "deg",
            "direction diagnostic, max over joints (upper bound)".into(),
        ));
    }
    c
}

/// The header line (without newline).
pub(crate) fn header(params: &Parameters) -> String {
    columns(params)
        .into_iter()
        .map(|c| c.0)
        .collect::<Vec<_>>()
        .join(",")
}

fn opt(s: &mut String, v: Option<f64>) {
    s.push(',');
    if let Some(x) = v {
        let _ = write!(s, "{x:?}");
    }
}

fn parse_status(s: &str) -> Option<Status> {
    [
        Status::Certified,
        Status::BudgetExhausted,
        Status::NotCertified,
    ]
    .into_iter()
    .find(|v| v.as_str() == s)
}

fn parse_verdict(s: &str) -> Option<Agreement> {
    [
        Agreement::CornersExact,
        Agreement::CornersAgree,
        Agreement::CornersUnderestimate,
        Agreement::Unverified,
        Agreement::Undecided,
    ]
    .into_iter()
    .find(|v| v.as_str() == s)
}

/// Appends one row (with its newline) of a map with `n_measures` measures.
pub(crate) fn write_row(r: &NodeResult, n_measures: usize, s: &mut String) {
    let n = &r.node;
    let _ = write!(
        s,
        "{},{},{},{},{:?},{:?},{:?},",
        n.index, n.layer, n.i, n.j, n.pose[0], n.pose[1], n.pose[2]
    );
    match r.refused {
        Some(why) => {
            s.push_str(why.as_str());
            s.push(',');
            // Refused: every measure column empty.
            for _ in 0..6 * n_measures {
                s.push(',');
            }
        }
        None => {
            s.push_str(if r.branch_proved { ",true" } else { ",false" });
            for c in &r.measures {
                opt(s, c.lower);
                opt(s, c.upper);
                s.push(',');
                s.push_str(c.status.as_str());
                s.push(',');
                if let Some(v) = c.verdict {
                    s.push_str(v.as_str());
                }
                opt(s, c.corner);
                opt(s, c.direction_deg);
            }
        }
    }
    s.push('\n');
}

/// Rows of `nodes` for a map with `n_measures` measures, in order (formatted in parallel).
pub(crate) fn write_rows(nodes: &[NodeResult], n_measures: usize) -> String {
    nodes
        .par_chunks(4096)
        .map(|ch| {
            let mut s = String::with_capacity(ch.len() * 200);
            for r in ch {
                write_row(r, n_measures, &mut s);
            }
            s
        })
        .collect::<Vec<_>>()
        .concat()
}

/// Parses one row (without newline) of a map with `n_measures` measures.
pub(crate) fn parse_row(line: &str, n_measures: usize) -> Result<NodeResult, String> {
    let f: Vec<&str> = line.split(',').collect();
    if f.len() != 9 + 6 * n_measures {
        return Err(format!(
            "expected {} fields, found {}",
            9 + 6 * n_measures,
            f.len()
        ));
    }
    let int = |s: &str| s.parse::<usize>().map_err(|_| format!("bad integer {s:?}"));
    let num = |s: &str| s.parse::<f64>().map_err(|_| format!("bad number {s:?}"));
    let onum = |s: &str| {
        if s.is_empty() {
            Ok(None)
        } else {
            num(s).map(Some)
        }
    };
    let node = Node {
        index: int(f[0])?,
        layer: int(f[1])?,
        i: int(f[2])?,
        j: int(f[3])?,
        pose: [num(f[4])?, num(f[5])?, num(f[6])?],
    };
    if !f[7].is_empty() {
        let why = Refusal::parse(f[7]).ok_or_else(|| format!("bad refusal {:?}", f[7]))?;
        if f[8..].iter().any(|s| !s.is_empty()) {
            return Err("a refused node has values".into());
        }
        return Ok(NodeResult {
            node,
            refused: Some(why),
            branch_proved: false,
            measures: Vec::new(),
        });
    }
    let branch_proved = match f[8] {
        "true" => true,
        "false" => false,
        b => return Err(format!("bad branch_proved {b:?}")),
    };
    let mut measures = Vec::with_capacity(n_measures);
    for g in f[9..].chunks(6) {
        measures.push(MeasureCell {
            lower: onum(g[0])?,
            upper: onum(g[1])?,
            status: parse_status(g[2]).ok_or_else(|| format!("bad status {:?}", g[2]))?,
            verdict: if g[3].is_empty() {
                None
            } else {
                Some(parse_verdict(g[3]).ok_or_else(|| format!("bad verdict {:?}", g[3]))?)
            },
            corner: onum(g[4])?,
            direction_deg: onum(g[5])?,
        });
    }
    Ok(NodeResult {
        node,
        refused: None,
        branch_proved,
        measures,
    })
}

/// Writes the whole file to `path` atomically (a temporary file renamed over it), formatting
/// and writing it in pieces so that the text of a large map is never all in memory.
pub fn write_csv(path: &Path, params: &Parameters, nodes: &[NodeResult]) -> Result<(), MapError> {
    use std::io::Write;
    let tmp = path.with_extension("tmp");
    let io = |p: &Path| {
        let p = p.to_path_buf();
        move |source| MapError::Io { path: p, source }
    };
    let f = fs::File::create(&tmp).map_err(io(&tmp))?;
    let mut w = std::io::BufWriter::new(f);
    let mut head = header(params);
    head.push('\n');
    w.write_all(head.as_bytes()).map_err(io(&tmp))?;
    for piece in nodes.chunks(1 << 16) {
        w.write_all(write_rows(piece, params.measures.len()).as_bytes())
            .map_err(io(&tmp))?;
    }
    let f = w.into_inner().map_err(|e| io(&tmp)(e.into_error()))?;
    f.sync_data().map_err(io(&tmp))?;
    drop(f);
    fs::rename(&tmp, path).map_err(io(path))
}

/// Reads `nodes.csv` of a map with these parameters.
pub(crate) fn read_csv(path: &Path, params: &Parameters) -> Result<Vec<NodeResult>, MapError> {
    let text = fs::read_to_string(path).map_err(|source| MapError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let fmt = |m: String| MapError::Format {
        path: path.to_path_buf(),
        message: m,
    };
    let mut lines = text.lines();
    if lines.next() != Some(header(params).as_str()) {
        return Err(fmt("the header is not that of the map's parameters".into()));
    }
    let nm = params.measures.len();
    lines
        .enumerate()
        .map(|(k, l)| parse_row(l, nm).map_err(|e| fmt(format!("line {}: {e}", k + 2))))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Vec<NodeResult> {
        let node = |index| Node {
            index,
            layer: 0,
            i: index,
            j: 1,
            pose: [0.1 * index as f64, -1e-7, 0.17453292519943295],
        };
        vec![
            NodeResult {
                node: node(0),
                refused: None,
                branch_proved: true,
                measures: vec![
                    MeasureCell {
                        lower: Some(1.2345678901234567e-5),
                        upper: Some(1.2345678901234568e-5),
                        status: Status::Certified,
                        verdict: Some(Agreement::CornersExact),
                        corner: Some(1.2345678901234567e-5),
                        direction_deg: Some(f64::INFINITY),
                    },
                    MeasureCell {
                        lower: None,
                        upper: None,
                        status: Status::NotCertified,
                        verdict: Some(Agreement::Unverified),
                        corner: None,
                        direction_deg: None,
                    },
                ],
            },
            NodeResult {
                node: node(2),
                refused: None,
                branch_proved: true,
                measures: vec![
                    // Over all sources: no verdict, no corner value.
                    MeasureCell {
                        lower: Some(1.6087e-4),
                        upper: Some(1.6088e-4),
                        status: Status::Certified,
                        verdict: None,
                        corner: None,
                        direction_deg: None,
                    },
                    MeasureCell {
                        lower: Some(1.1e-3),
                        upper: Some(1.2e-3),
                        status: Status::BudgetExhausted,
                        verdict: None,
                        corner: None,
                        direction_deg: None,
                    },
                ],
            },
            NodeResult {
                node: node(1),
                refused: Some(Refusal::Singular),
                branch_proved: false,
                measures: vec![],
            },
        ]
    }

    #[test]
    fn rows_round_trip_bit_for_bit() {
        let rows = sample();
        let text = write_rows(&rows, 2);
        let back: Vec<NodeResult> = text.lines().map(|l| parse_row(l, 2).unwrap()).collect();
        assert_eq!(back, rows);
        assert_eq!(write_rows(&back, 2), text);
        // Every line has the same number of fields.
        for l in text.lines() {
            assert_eq!(l.split(',').count(), 9 + 12, "{l}");
        }
        assert!(text.contains(",singular,,"));
        assert!(text.contains(",certified,,,,0.0011,0.0012,budget_exhausted,,,\n"));
        assert!(text.contains("1.2345678901234568e-5"));
    }

    #[test]
    fn malformed_rows_are_refused() {
        for bad in [
            "",
            "0,0,0,0,0,0,0,,true",
            "x,0,0,0,0,0,0,,true,,,certified,corners_exact,,,,,certified,corners_exact,,",
            "0,0,0,0,0,0,0,,maybe,,,certified,corners_exact,,,,,certified,corners_exact,,",
            "0,0,0,0,0,0,0,,true,,,sure,corners_exact,,,,,certified,corners_exact,,",
            "0,0,0,0,0,0,0,lost,,,,,,,,,,,,,",
            "0,0,0,0,0,0,0,singular,,1,,,,,,,,,,,",
        ] {
            assert!(parse_row(bad, 2).is_err(), "{bad}");
        }
    }
}
