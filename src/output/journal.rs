//! The journal of a map run in a directory (`DIR/journal/`: the parameters in `spec.json`,
//! each finished chunk of nodes as `chunk-NNNNNN.csv`), and the reading of a finished map
//! back ([`load`]). The journal is the [`ChunkStore`] of [`crate::study::map::run_stored`].

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::csv;
use crate::study::map::{ChunkStore, Map, MapError, Node, NodeResult, Parameters, Shard, CHUNK};

pub(crate) fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> MapError + '_ {
    move |source| MapError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// The journal's header: parameters, shard and chunk size (a resumed run must match it).
#[derive(Serialize, Deserialize)]
struct JournalHeader {
    format: String,
    parameters: Parameters,
    shard: String,
    chunk: usize,
}

const JOURNAL_FORMAT: &str = "robacc-verify map journal 1";

/// The journal directory of an output directory.
pub fn journal_dir(dir: &Path) -> PathBuf {
    dir.join("journal")
}

fn chunk_path(dir: &Path, c: usize) -> PathBuf {
    journal_dir(dir).join(format!("chunk-{c:06}.csv"))
}

/// Writes `text` to `path` atomically (a temporary file renamed over it).
pub(crate) fn write_atomic(path: &Path, text: &[u8]) -> Result<(), MapError> {
    let tmp = path.with_extension("tmp");
    let mut f = fs::File::create(&tmp).map_err(io_err(&tmp))?;
    f.write_all(text).map_err(io_err(&tmp))?;
    f.sync_data().map_err(io_err(&tmp))?;
    drop(f);
    fs::rename(&tmp, path).map_err(io_err(path))
}

fn header_text(params: &Parameters, shard: Shard) -> Result<String, MapError> {
    let h = JournalHeader {
        format: JOURNAL_FORMAT.into(),
        parameters: params.clone(),
        shard: shard.text(),
        chunk: CHUNK,
    };
    serde_json::to_string_pretty(&h)
        .map(|s| s + "\n")
        .map_err(|e| MapError::Spec(format!("cannot serialise the parameters: {e}")))
}

/// Reads a finished chunk; `None` when it is missing or does not hold exactly `expect`.
fn read_chunk(path: &Path, expect: &[Node], n_measures: usize) -> Option<Vec<NodeResult>> {
    let text = fs::read_to_string(path).ok()?;
    let rows: Vec<NodeResult> = text
        .lines()
        .map(|l| csv::parse_row(l, n_measures))
        .collect::<Result<_, _>>()
        .ok()?;
    let same = rows.len() == expect.len()
        && rows
            .iter()
            .zip(expect)
            .all(|(r, n)| r.node.index == n.index && r.node.pose == n.pose);
    same.then_some(rows)
}

/// Reads the map written in `dir` (its `map.json` and `nodes.csv`).
pub fn load(dir: &Path) -> Result<Map, MapError> {
    let jpath = dir.join("map.json");
    let text = fs::read_to_string(&jpath).map_err(io_err(&jpath))?;
    let fmt = |m: String| MapError::Format {
        path: jpath.clone(),
        message: m,
    };
    let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| fmt(e.to_string()))?;
    let params: Parameters = serde_json::from_value(v["parameters"].clone())
        .map_err(|e| fmt(format!("parameters: {e}")))?;
    let shard =
        Shard::parse(v["shard"].as_str().unwrap_or("1/1")).map_err(|e| fmt(e.to_string()))?;
    let total_nodes = v["total_nodes"]
        .as_u64()
        .ok_or_else(|| fmt("no total_nodes".into()))? as usize;
    let cpath = dir.join("nodes.csv");
    let nodes = csv::read_csv(&cpath, &params)?;
    Ok(Map {
        params,
        shard,
        total_nodes,
        nodes,
    })
}

/// The journal of a run in a directory: finished chunks are written as they complete and,
/// with `resume`, read back instead of recomputed.
pub struct Journal {
    dir: PathBuf,
    resume: bool,
}

impl Journal {
    /// Opens the journal of a run with `params` and `shard` in `dir/journal/`. With `resume`,
    /// an existing journal must hold the same parameters and shard (its chunks are then
    /// taken as they are); without it, an existing journal is an error. A new journal starts
    /// with its `spec.json`.
    pub fn open(
        dir: &Path,
        params: &Parameters,
        shard: Shard,
        resume: bool,
    ) -> Result<Journal, MapError> {
        let jdir = journal_dir(dir);
        let head = header_text(params, shard)?;
        let head_path = jdir.join("spec.json");
        if head_path.exists() {
            if !resume {
                return Err(MapError::Mismatch(format!(
                    "{} holds a map already: use --resume to complete it, or another --out",
                    dir.display()
                )));
            }
            let old = fs::read_to_string(&head_path).map_err(io_err(&head_path))?;
            if old != head {
                return Err(MapError::Mismatch(format!(
                    "the parameters or shard differ from those of the run in {} \
                     (see {})",
                    dir.display(),
                    head_path.display()
                )));
            }
        } else {
            fs::create_dir_all(&jdir).map_err(io_err(&jdir))?;
            write_atomic(&head_path, head.as_bytes())?;
        }
        Ok(Journal {
            dir: dir.to_path_buf(),
            resume,
        })
    }
}

impl ChunkStore for Journal {
    fn stored(&mut self, c: usize, expect: &[Node], n_measures: usize) -> Option<Vec<NodeResult>> {
        self.resume
            .then(|| read_chunk(&chunk_path(&self.dir, c), expect, n_measures))
            .flatten()
    }
    fn store(&mut self, c: usize, rows: &[NodeResult], n_measures: usize) -> Result<(), MapError> {
        let text = csv::write_rows(rows, n_measures);
        write_atomic(&chunk_path(&self.dir, c), text.as_bytes())
    }
}
