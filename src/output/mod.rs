//! Writing a map: `nodes.csv` ([`csv`]), `map.json` (`map_json`) and the plots
//! ([`plot`]); the accuracy gate's JUnit XML and summary ([`junit`]). Nothing here computes
//! a bound.

pub mod csv;
pub mod gate;
pub mod journal;
pub mod junit;
pub mod plot;
pub mod table;
mod text;
pub mod worst;

use std::fs;
use std::path::{Path, PathBuf};

use serde_json::json;

use crate::study::map::{Map, MapError, Refusal};
use journal::write_atomic;

/// The version tag of `map.json`.
pub(crate) const MAP_FORMAT: &str = "robacc-verify map 1";

/// Why the files of a map could not be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// Writing a file failed.
    #[error(transparent)]
    Map(#[from] MapError),
    /// Drawing a plot failed.
    #[error(transparent)]
    Plot(#[from] plot::PlotError),
    /// The JSON could not be serialised (a bug).
    #[error("cannot serialise map.json: {0}")]
    Json(String),
}

/// `map.json`: parameters, shard, columns of the CSV, summary, the reproducing command and
/// the plot files. Deterministic (no timing, no paths).
pub(crate) fn map_json(map: &Map, plots: &[String]) -> Result<String, OutputError> {
    let mut refused = serde_json::Map::new();
    for r in [
        Refusal::Unreachable,
        Refusal::Singular,
        Refusal::NotFinite,
        Refusal::Eps,
    ] {
        let n = map.nodes.iter().filter(|n| n.refused == Some(r)).count();
        refused.insert(r.as_str().into(), json!(n));
    }
    let nm = map.params.measures.len();
    let certified_all = map
        .nodes
        .iter()
        .filter(|r| {
            r.refused.is_none()
                && r.measures.len() == nm
                && r.measures
                    .iter()
                    .all(|c| c.status == crate::solve::bnb::Status::Certified)
        })
        .count();
    let columns: Vec<_> = csv::columns(&map.params)
        .into_iter()
        .map(|(name, unit, meaning)| json!({"name": name, "unit": unit, "meaning": meaning}))
        .collect();
    let v = json!({
        "format": MAP_FORMAT,
        "parameters": map.params,
        "shard": map.shard.text(),
        "total_nodes": map.total_nodes,
        "nodes": map.nodes.len(),
        "csv": "nodes.csv",
        "columns": columns,
        "summary": {
            "nodes_all_certified": certified_all,
            "certified_share": certified_all as f64 / map.nodes.len().max(1) as f64,
            "refused": refused,
            "layers": map.summary(),
        },
        "command": map.params.command,
        "plots": plots,
    });
    serde_json::to_string_pretty(&v)
        .map(|s| s + "\n")
        .map_err(|e| OutputError::Json(e.to_string()))
}

/// Writes `nodes.csv`, the plots (when `plots`) and `map.json` (last) into `dir`; returns
/// the paths written.
///
/// ```
/// use robacc_verify::sets::Region;
/// use robacc_verify::study::map::{run, Domain, MapSpec, RunOptions};
/// use robacc_verify::{output, Method, Options, Robot};
///
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let robot = Robot::by_name("3rpr", None)?;
/// let spec = MapSpec {
///     domain: Domain::Planar { region: Region::parse("disk:0.1")?, phi: vec![0.0] },
///     grid: 5,
///     eps: robot.default_eps_n().ok_or("three joints")?,
///     options: Options { direction_diagnostic: false, ..Options::default() },
///     method: Method::Both,
///     command: "robacc-verify map --robot 3rpr --region disk:0.1 --grid 5".into(),
/// };
/// let map = run(&robot, &spec, &RunOptions::default())?;
/// let dir = std::env::temp_dir().join(format!("robacc-write-map-{}", std::process::id()));
/// let written = output::write_map(&map, &dir, true)?;
/// let names: Vec<_> = written.iter().filter_map(|p| p.file_name()?.to_str()).collect();
/// assert_eq!(
///     names,
///     ["nodes.csv", "position_phi0deg.png", "position_phi0deg.svg",
///      "orientation_phi0deg.png", "orientation_phi0deg.svg", "map.json"]
/// );
/// // One row per node after the header; the nodes inside the disk of a 5 × 5 grid.
/// let csv = std::fs::read_to_string(dir.join("nodes.csv"))?;
/// assert_eq!(csv.lines().count(), 1 + map.nodes.len());
/// assert_eq!(map.nodes.len(), 13);
/// std::fs::remove_dir_all(&dir)?;
/// # Ok(())
/// # }
/// ```
pub fn write_map(map: &Map, dir: &Path, plots: bool) -> Result<Vec<PathBuf>, OutputError> {
    fs::create_dir_all(dir).map_err(|source| MapError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let csv_path = dir.join("nodes.csv");
    csv::write_csv(&csv_path, &map.params, &map.nodes)?;
    let mut out = vec![csv_path];
    let plot_files = if plots {
        plot::plot_map(map, dir)?
    } else {
        Vec::new()
    };
    out.extend(plot_files.iter().map(|f| dir.join(f)));
    let jpath = dir.join("map.json");
    write_atomic(&jpath, map_json(map, &plot_files)?.as_bytes())?;
    out.push(jpath);
    Ok(out)
}
