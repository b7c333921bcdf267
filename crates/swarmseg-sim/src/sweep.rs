//! Monte-Carlo sweeps (`swarmseg sweep SPEC.toml`): a base scene, a number of runs per grid
//! cell, random draws of groups and sizes, and parameter grids. Runs are planned up front
//! (every run's scene is built and validated before anything runs or is written), executed in
//! parallel with rayon, and recorded as plain CSV rows so that shards of one sweep merge into
//! exactly what an unsharded run writes.
//!
//! Files written (all deterministic; wall time is never in them):
//! * `runs.csv` — one row per run: parameters, seed, the SPEC §6 summary fields;
//! * `series.csv` — per run, every `record_every` steps: `segregation_error`, `mixed_pairs`;
//! * `steps.csv` — per grid cell and recorded step: mean and standard deviation of both;
//! * `summary.md` — per cell: runs, fraction segregated, median and 95th-percentile
//!   `steps_to_segregation`, collisions, contacts;
//! * `manifest.json` — which sweep and which runs the folder holds.

use crate::observer::{Frame, Observer, ObserverError};
use crate::run::Simulation;
use crate::scene::{derive_seed, Scene, SceneError};
use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A sweep file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSweep {
    base: String,
    runs: i64,
    seed: Option<u64>,
    steps: Option<u64>,
    record_every: Option<u64>,
    draw: Option<RawDraw>,
    #[serde(default)]
    vary: BTreeMap<String, Vec<toml::Value>>,
    #[serde(default)]
    axes: BTreeMap<String, Vec<toml::Value>>,
    #[serde(default)]
    set: BTreeMap<String, toml::Value>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDraw {
    groups: Option<[i64; 2]>,
    sizes: Option<[i64; 2]>,
}

/// One planned run.
#[derive(Clone, Debug)]
pub struct PlannedRun {
    /// Global index in the sweep (0-based).
    pub index: usize,
    /// Grid cell label, e.g. `curve.kind=line`.
    pub cell: String,
    /// The run's seed.
    pub seed: u64,
    /// The values of the sweep's parameters (`vary`, then `axes`), in [`Sweep::params`] order;
    /// an axis not varied in this run shows the base scene's value.
    pub values: Vec<String>,
    /// The axis this run varies (`[axes]` sweeps), with its value.
    pub axis: Option<(String, String)>,
    /// The scene to run.
    pub scene: Scene,
}

/// A validated sweep: every run's scene, ready to execute.
#[derive(Debug)]
pub struct Sweep {
    /// The parameter paths of `vary`, then of `axes` (columns of `runs.csv`).
    pub params: Vec<String>,
    /// Whether the sweep has `[axes]` (then `runs.csv` has an `axis` column).
    pub has_axes: bool,
    /// Every run, in index order.
    pub runs: Vec<PlannedRun>,
    /// Series granularity in steps.
    pub record_every: u64,
    /// Fingerprint of the plan (shards of one sweep share it).
    pub fingerprint: String,
}

/// A shard `K/N` (1-based `K`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// Which slice, 1..=count.
    pub index: usize,
    /// How many slices.
    pub count: usize,
}

impl Shard {
    /// The whole sweep.
    pub const ALL: Shard = Shard { index: 1, count: 1 };

    /// Parses `K/N`.
    pub fn parse(s: &str) -> Result<Self, String> {
        let (k, n) = s
            .split_once('/')
            .ok_or_else(|| format!("expected K/N, got {s:?}"))?;
        let k: usize = k
            .trim()
            .parse()
            .map_err(|_| format!("bad shard index in {s:?}"))?;
        let n: usize = n
            .trim()
            .parse()
            .map_err(|_| format!("bad shard count in {s:?}"))?;
        if n == 0 || k == 0 || k > n {
            return Err(format!("shard {s:?} must have 1 ≤ K ≤ N"));
        }
        Ok(Self { index: k, count: n })
    }

    /// True if run `i` belongs to this shard (runs are dealt round-robin).
    pub fn owns(&self, i: usize) -> bool {
        i % self.count == self.index - 1
    }
}

fn bad(key: impl Into<String>, message: impl Into<String>) -> SceneError {
    SceneError::at(key, message)
}

fn value_label(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

fn set_path(root: &mut toml::Value, path: &str, value: toml::Value) -> Result<(), String> {
    let mut cur = root;
    let parts: Vec<&str> = path.split('.').collect();
    for p in &parts[..parts.len() - 1] {
        let table = cur
            .as_table_mut()
            .ok_or_else(|| format!("`{p}` is not a table"))?;
        cur = table
            .entry(p.to_string())
            .or_insert_with(|| toml::Value::Table(Default::default()));
    }
    let table = cur
        .as_table_mut()
        .ok_or_else(|| "not a table".to_string())?;
    table.insert(parts[parts.len() - 1].to_string(), value);
    Ok(())
}

impl Sweep {
    /// Reads and plans a sweep file; `base` is resolved relative to the file.
    pub fn load(path: &Path) -> Result<Self, SceneError> {
        let text = crate::scene::read_text(path)?;
        let raw: RawSweep = toml::from_str(&text).map_err(|e| SceneError {
            key: None,
            message: format!("invalid sweep TOML in {}: {e}", path.display()),
        })?;
        let dir = path.parent().unwrap_or(Path::new("."));
        Self::plan(raw, dir)
    }

    fn plan(raw: RawSweep, dir: &Path) -> Result<Self, SceneError> {
        if raw.runs <= 0 {
            return Err(bad("runs", format!("must be at least 1, got {}", raw.runs)));
        }
        let base_path: PathBuf = dir.join(&raw.base);
        let base = Scene::load(&base_path)
            .map_err(|e| bad("base", format!("{}: {e}", base_path.display())))?;
        let master = raw.seed.unwrap_or(0);
        let draw_range =
            |key: &str, r: Option<[i64; 2]>| -> Result<Option<(usize, usize)>, SceneError> {
                match r {
                    None => Ok(None),
                    Some([lo, hi]) if lo >= 1 && lo <= hi => Ok(Some((lo as usize, hi as usize))),
                    Some([lo, hi]) => Err(bad(
                        format!("draw.{key}"),
                        format!("needs 1 ≤ low ≤ high, got [{lo}, {hi}]"),
                    )),
                }
            };
        let (groups_range, sizes_range) = match &raw.draw {
            Some(d) => (
                draw_range("groups", d.groups)?,
                draw_range("sizes", d.sizes)?,
            ),
            None => (None, None),
        };
        for (p, values) in raw.vary.iter().chain(&raw.axes) {
            let table = if raw.vary.contains_key(p) {
                "vary"
            } else {
                "axes"
            };
            if values.is_empty() {
                return Err(bad(
                    format!("{table}.\"{p}\""),
                    "the grid for this parameter is empty",
                ));
            }
        }
        if let Some(p) = raw.axes.keys().find(|p| raw.vary.contains_key(*p)) {
            return Err(bad(
                format!("axes.\"{p}\""),
                "is also in [vary]: a parameter is either crossed (vary) or varied alone (axes)",
            ));
        }
        let grid_params: Vec<String> = raw.vary.keys().cloned().collect();
        // Cartesian product of the grid, first parameter slowest.
        let mut grid: Vec<Vec<toml::Value>> = vec![Vec::new()];
        for p in &grid_params {
            grid = grid
                .into_iter()
                .flat_map(|prefix| {
                    raw.vary[p].iter().map(move |v| {
                        let mut c = prefix.clone();
                        c.push(v.clone());
                        c
                    })
                })
                .collect();
        }
        // Each grid cell, times each value of each axis varied alone (the others at the base
        // scene's value): `None` in a cell means "the base's value".
        let axis_params: Vec<String> = raw.axes.keys().cloned().collect();
        let mut cells: Vec<(Vec<Option<toml::Value>>, Option<usize>)> = Vec::new();
        for g in &grid {
            let fixed: Vec<Option<toml::Value>> = g.iter().cloned().map(Some).collect();
            if axis_params.is_empty() {
                cells.push((fixed, None));
                continue;
            }
            for (a, p) in axis_params.iter().enumerate() {
                for v in &raw.axes[p] {
                    let mut c = fixed.clone();
                    c.extend((0..axis_params.len()).map(|k| (k == a).then(|| v.clone())));
                    cells.push((c, Some(grid_params.len() + a)));
                }
            }
        }
        let params: Vec<String> = grid_params.iter().chain(&axis_params).cloned().collect();
        let mut base_value: toml::Value =
            toml::from_str(&base.to_toml()).expect("resolved scene is TOML");
        // `[set]`: the same value in every run (an edit of the base scene).
        for (p, value) in &raw.set {
            if raw.vary.contains_key(p) || raw.axes.contains_key(p) {
                return Err(bad(
                    format!("set.\"{p}\""),
                    "is also varied ([vary] or [axes])",
                ));
            }
            set_path(&mut base_value, p, value.clone())
                .map_err(|m| bad(format!("set.\"{p}\""), m))?;
        }
        let steps = raw.steps.unwrap_or(base.steps);
        let mut runs = Vec::new();
        let mut fingerprint = String::new();
        let base_label = |path: &str| -> String {
            path.split('.')
                .try_fold(&base_value, |v, key| v.get(key))
                .map_or("none".to_string(), value_label)
        };
        for (c, (values, axis)) in cells.iter().enumerate() {
            let cell = if params.is_empty() {
                "all".to_string()
            } else {
                params
                    .iter()
                    .zip(values)
                    .filter_map(|(p, v)| v.as_ref().map(|v| format!("{p}={}", value_label(v))))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            let labels: Vec<String> = params
                .iter()
                .zip(values)
                .map(|(p, v)| v.as_ref().map_or_else(|| base_label(p), value_label))
                .collect();
            for r in 0..raw.runs as usize {
                let index = c * raw.runs as usize + r;
                // TOML integers are i64: keep seeds in that range so the scene and runs.csv agree.
                let seed = derive_seed(master, index as u64) & i64::MAX as u64;
                let mut v = base_value.clone();
                for (p, value) in params.iter().zip(values) {
                    if let Some(value) = value {
                        let table = if raw.vary.contains_key(p) {
                            "vary"
                        } else {
                            "axes"
                        };
                        set_path(&mut v, p, value.clone())
                            .map_err(|m| bad(format!("{table}.\"{p}\""), m))?;
                    }
                }
                set_path(&mut v, "seed", toml::Value::Integer(seed as i64)).expect("top level");
                set_path(&mut v, "steps", toml::Value::Integer(steps as i64)).expect("top level");
                let mut rng = SmallRng::seed_from_u64(derive_seed(seed, 99));
                if groups_range.is_some() || sizes_range.is_some() {
                    let current: Vec<i64> = base.groups.iter().map(|g| g.size as i64).collect();
                    let count =
                        groups_range.map_or(current.len(), |(lo, hi)| rng.random_range(lo..=hi));
                    let sizes: Vec<toml::Value> = (0..count)
                        .map(|k| {
                            let s = sizes_range.map_or(current[k % current.len()], |(lo, hi)| {
                                rng.random_range(lo..=hi) as i64
                            });
                            toml::Value::Integer(s)
                        })
                        .collect();
                    let n: i64 = sizes.iter().filter_map(|s| s.as_integer()).sum();
                    let groups = v
                        .get_mut("groups")
                        .and_then(|g| g.as_table_mut())
                        .expect("groups table");
                    groups.insert("sizes".into(), toml::Value::Array(sizes));
                    groups.remove("names");
                    groups.remove("order");
                    // A drawn swarm may be too small for the base's extra edges: keep as many
                    // as it has non-edges.
                    if let Some(extra) =
                        v.get_mut("topology").and_then(|t| t.get_mut("extra_edges"))
                    {
                        let non_edges = (n * (n - 1) / 2 - (n - 1)).max(0);
                        if let Some(e) = extra.as_integer() {
                            *extra = toml::Value::Integer(e.min(non_edges));
                        }
                    }
                }
                let text = toml::to_string(&v).expect("TOML value serialises");
                let scene = Scene::from_toml_str(&text).map_err(|e| {
                    match (&e.key, e.message.contains("unknown field")) {
                        (None, true) => {
                            let p = params
                                .iter()
                                .chain(raw.set.keys())
                                .find(|p| {
                                    e.message
                                        .contains(&format!("`{}`", p.rsplit('.').next().unwrap()))
                                })
                                .cloned()
                                .unwrap_or_default();
                            let table = if raw.axes.contains_key(&p) {
                                "axes"
                            } else if raw.set.contains_key(&p) {
                                "set"
                            } else {
                                "vary"
                            };
                            bad(
                                format!("{table}.\"{p}\""),
                                format!(
                                    "unknown parameter path: {}",
                                    e.message.lines().last().unwrap_or("")
                                ),
                            )
                        }
                        (Some(k), _) => bad(
                            format!("run {index} ({cell})"),
                            format!("`{k}`: {}", e.message),
                        ),
                        (None, false) => bad(format!("run {index} ({cell})"), e.message.clone()),
                    }
                })?;
                let _ = writeln!(fingerprint, "{index}|{cell}|{seed}|{}", scene.robot_count());
                runs.push(PlannedRun {
                    index,
                    cell: cell.clone(),
                    seed,
                    values: labels.clone(),
                    axis: axis.map(|a| (params[a].clone(), labels[a].clone())),
                    scene,
                });
            }
        }
        let record_every = raw.record_every.unwrap_or((steps / 400).max(1)).max(1);
        let fingerprint = format!("{:016x}", fnv1a(fingerprint.as_bytes()));
        Ok(Self {
            has_axes: !axis_params.is_empty(),
            params,
            runs,
            record_every,
            fingerprint,
        })
    }
}

fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

/// Records the series of one run.
struct SeriesRecorder {
    every: u64,
    last: u64,
    rows: Vec<(u64, f64, usize)>,
}

impl<const D: usize> Observer<D> for SeriesRecorder {
    fn start(&mut self, f: &Frame<'_, D>) -> Result<(), ObserverError> {
        self.rows
            .push((0, f.measures.segregation_error, f.measures.mixed_pairs));
        Ok(())
    }
    fn step(&mut self, f: &Frame<'_, D>) -> Result<(), ObserverError> {
        if f.step % self.every == 0 || f.step == self.last {
            self.rows
                .push((f.step, f.measures.segregation_error, f.measures.mixed_pairs));
        }
        Ok(())
    }
}

/// The CSV header of `runs.csv` (after the grid columns).
const RUN_FIELDS: &str = "groups,sizes,segregated,cohesive,steps_to_segregation,segregation_error,mixed_pairs,ranks_correct,b_mean,b_spread,min_distance,collisions,contacts,max_applied,max_contact_force,contact_impulse,max_penetration";

/// Runs the shard's part of the sweep in parallel and writes `runs.csv`, `series.csv` and
/// `manifest.json` into `out`; `progress` is called after each finished run.
pub fn execute(
    sweep: &Sweep,
    shard: Shard,
    out: &Path,
    progress: &(dyn Fn() + Sync),
) -> Result<(), String> {
    let mine: Vec<&PlannedRun> = sweep.runs.iter().filter(|r| shard.owns(r.index)).collect();
    let results: Vec<Result<(String, String), String>> = mine
        .par_iter()
        .map(|run| {
            let mut rec = SeriesRecorder {
                every: sweep.record_every,
                last: run.scene.steps,
                rows: Vec::new(),
            };
            let summary = match run.scene.dim {
                2 => Simulation::<2>::new(&run.scene).and_then(|mut s| s.run(&mut rec)),
                _ => Simulation::<3>::new(&run.scene).and_then(|mut s| s.run(&mut rec)),
            }
            .map_err(|e| format!("run {} ({}): {e}", run.index, run.cell))?;
            let s = summary;
            let sizes: Vec<String> = run
                .scene
                .groups
                .iter()
                .map(|g| g.size.to_string())
                .collect();
            let opt = |x: Option<u64>| x.map_or(String::new(), |v| v.to_string());
            let mut row = format!("{},{},{}", run.index, csv(&run.cell), run.seed);
            if sweep.has_axes {
                row += &format!(",{}", run.axis.as_ref().map_or("", |a| a.0.as_str()));
            }
            for v in &run.values {
                row += &format!(",{}", csv(v));
            }
            row += &format!(
                ",{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                s.groups,
                sizes.join(";"),
                s.segregated,
                s.cohesive,
                opt(s.steps_to_segregation),
                s.segregation_error,
                s.mixed_pairs,
                s.ranks_correct,
                s.b_mean,
                s.b_spread,
                s.min_distance.map_or(String::new(), |d| d.to_string()),
                s.collisions,
                s.contacts,
                s.max_applied,
                s.max_contact_force,
                s.contact_impulse,
                s.max_penetration
            );
            let mut series = String::new();
            for (step, err, mixed) in &rec.rows {
                let _ = writeln!(series, "{},{step},{err},{mixed}", run.index);
            }
            progress();
            Ok((row, series))
        })
        .collect();
    let mut runs_csv = runs_header(sweep);
    let mut series_csv = String::from("run,step,segregation_error,mixed_pairs\n");
    for r in results {
        let (row, series) = r?;
        runs_csv += &row;
        series_csv += &series;
    }
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    write(out, "runs.csv", &runs_csv)?;
    write(out, "series.csv", &series_csv)?;
    let manifest = Manifest {
        fingerprint: sweep.fingerprint.clone(),
        total_runs: sweep.runs.len(),
        runs: mine.iter().map(|r| r.index).collect(),
    };
    write(
        out,
        "manifest.json",
        &(serde_json::to_string_pretty(&manifest).expect("json") + "\n"),
    )
}

fn runs_header(sweep: &Sweep) -> String {
    let mut h = String::from("run,cell,seed");
    if sweep.has_axes {
        h += ",axis";
    }
    for p in &sweep.params {
        h += &format!(",{}", csv(p));
    }
    h + "," + RUN_FIELDS + "\n"
}

fn csv(s: &str) -> String {
    if s.contains(',') || s.contains('"') {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

fn write(dir: &Path, name: &str, text: &str) -> Result<(), String> {
    std::fs::write(dir.join(name), text)
        .map_err(|e| format!("cannot write {}: {e}", dir.join(name).display()))
}

/// Which runs a sweep folder holds.
#[derive(Debug, Serialize, Deserialize, PartialEq)]
pub struct Manifest {
    /// Fingerprint of the sweep's plan.
    pub fingerprint: String,
    /// Runs in the whole sweep.
    pub total_runs: usize,
    /// Runs in this folder.
    pub runs: Vec<usize>,
}

/// Merges shard folders into `out`: the union of their rows, in run order, checked to be one
/// complete sweep. The result is byte-identical to an unsharded run's `runs.csv`,
/// `series.csv` and `manifest.json`.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<(), String> {
    let mut fingerprint = None;
    let mut total = 0;
    let mut header = None;
    let mut rows: BTreeMap<usize, String> = BTreeMap::new();
    let mut series: BTreeMap<usize, String> = BTreeMap::new();
    for d in dirs {
        let read = |name: &str| {
            std::fs::read_to_string(d.join(name))
                .map_err(|e| format!("{}: {e}", d.join(name).display()))
        };
        let m: Manifest = serde_json::from_str(&read("manifest.json")?)
            .map_err(|e| format!("{}: {e}", d.display()))?;
        match &fingerprint {
            None => {
                fingerprint = Some(m.fingerprint.clone());
                total = m.total_runs;
            }
            Some(f) if *f != m.fingerprint => {
                return Err(format!(
                    "{} holds a different sweep ({} ≠ {f})",
                    d.display(),
                    m.fingerprint
                ))
            }
            _ => {}
        }
        let runs = read("runs.csv")?;
        let mut lines = runs.lines();
        let h = lines.next().unwrap_or_default().to_string();
        if header.get_or_insert_with(|| h.clone()) != &h {
            return Err(format!("{}: runs.csv has another header", d.display()));
        }
        for line in lines {
            let i: usize = line
                .split(',')
                .next()
                .and_then(|x| x.parse().ok())
                .ok_or_else(|| format!("{}: bad row {line:?}", d.display()))?;
            if rows.insert(i, format!("{line}\n")).is_some() {
                return Err(format!("run {i} appears in more than one shard"));
            }
        }
        for line in read("series.csv")?.lines().skip(1) {
            let i: usize = line
                .split(',')
                .next()
                .and_then(|x| x.parse().ok())
                .ok_or_else(|| format!("{}: bad series row", d.display()))?;
            series.entry(i).or_default().push_str(&format!("{line}\n"));
        }
    }
    let missing: Vec<usize> = (0..total).filter(|i| !rows.contains_key(i)).collect();
    if !missing.is_empty() {
        return Err(format!(
            "{} of {total} runs are missing (first: run {}); merge every shard",
            missing.len(),
            missing[0]
        ));
    }
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    write(
        out,
        "runs.csv",
        &(header.unwrap_or_default() + "\n" + &rows.values().cloned().collect::<String>()),
    )?;
    write(
        out,
        "series.csv",
        &(String::from("run,step,segregation_error,mixed_pairs\n")
            + &series.values().cloned().collect::<String>()),
    )?;
    let manifest = Manifest {
        fingerprint: fingerprint.unwrap_or_default(),
        total_runs: total,
        runs: (0..total).collect(),
    };
    write(
        out,
        "manifest.json",
        &(serde_json::to_string_pretty(&manifest).expect("json") + "\n"),
    )
}

/// Mean and standard deviation per cell and recorded step.
#[derive(Debug, Clone, PartialEq)]
pub struct CellSeries {
    /// The cell label.
    pub cell: String,
    /// `(step, runs, err_mean, err_std, mixed_mean, mixed_std)`.
    pub points: Vec<(u64, usize, f64, f64, f64, f64)>,
}

/// What the runs of one cell came to (from `runs.csv`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CellStats {
    /// The cell label.
    pub cell: String,
    /// In an `[axes]` sweep: the axis this cell varies and its value.
    pub axis: Option<(String, String)>,
    /// The cell label without the axis (the `vary` part, e.g. `backend=rapier`).
    pub series: String,
    /// Runs.
    pub runs: usize,
    /// Runs segregated at the end.
    pub segregated: usize,
    /// Runs whose groups were all one cluster at the end.
    pub cohesive: usize,
    /// `steps_to_segregation` of the segregated runs, sorted.
    pub steps_to_segregation: Vec<u64>,
    /// Collisions, summed over runs.
    pub collisions: u64,
    /// Contacts, summed over runs.
    pub contacts: u64,
}

impl CellStats {
    /// Fraction of runs segregated.
    pub fn fraction(&self) -> f64 {
        self.segregated as f64 / self.runs.max(1) as f64
    }

    /// The `q`-quantile of steps to segregation over *all* runs, a run that never segregated
    /// ranking above every finite value (`None` = "never").
    pub fn quantile(&self, q: f64) -> Option<u64> {
        let k = ((q * self.runs as f64).ceil() as usize).clamp(1, self.runs.max(1));
        self.steps_to_segregation.get(k - 1).copied()
    }
}

/// Per-cell statistics of a sweep folder's `runs.csv`, in first-appearance order, and the run →
/// cell map.
fn read_cells(dir: &Path) -> Result<(Vec<CellStats>, BTreeMap<usize, String>), String> {
    let path = dir.join("runs.csv");
    let runs = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = runs.lines();
    let header: Vec<String> = split_csv(lines.next().unwrap_or_default());
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| format!("runs.csv has no column {name}"))
    };
    let (c_cell, c_seg, c_coh, c_sts, c_col, c_con) = (
        col("cell")?,
        col("segregated")?,
        col("cohesive")?,
        col("steps_to_segregation")?,
        col("collisions")?,
        col("contacts")?,
    );
    let c_axis = col("axis").ok();
    let mut cell_of: BTreeMap<usize, String> = BTreeMap::new();
    let mut cells: Vec<CellStats> = Vec::new();
    for line in lines {
        let f = split_csv(line);
        if f.len() != header.len() {
            return Err(format!("runs.csv: row {line:?} does not match the header"));
        }
        let i: usize = f[0]
            .parse()
            .map_err(|_| format!("bad run index in {line:?}"))?;
        let cell = f[c_cell].clone();
        cell_of.insert(i, cell.clone());
        let k = match cells.iter().position(|c| c.cell == cell) {
            Some(k) => k,
            None => {
                let axis = c_axis
                    .map(|c| f[c].clone())
                    .filter(|a| !a.is_empty())
                    .and_then(|a| Some((a.clone(), f[col(&a).ok()?].clone())));
                let series = match &axis {
                    Some((a, _)) => cell
                        .split(", ")
                        .filter(|part| !part.starts_with(&format!("{a}=")))
                        .collect::<Vec<_>>()
                        .join(", "),
                    None => cell.clone(),
                };
                cells.push(CellStats {
                    cell: cell.clone(),
                    axis,
                    series,
                    ..Default::default()
                });
                cells.len() - 1
            }
        };
        let s = &mut cells[k];
        s.runs += 1;
        if f[c_seg] == "true" {
            s.segregated += 1;
        }
        if f[c_coh] == "true" {
            s.cohesive += 1;
        }
        if let Ok(v) = f[c_sts].parse::<u64>() {
            s.steps_to_segregation.push(v);
        }
        s.collisions += f[c_col].parse::<u64>().unwrap_or(0);
        s.contacts += f[c_con].parse::<u64>().unwrap_or(0);
    }
    for c in &mut cells {
        c.steps_to_segregation.sort_unstable();
    }
    Ok((cells, cell_of))
}

/// Per-cell statistics of a sweep folder (its `runs.csv`), in first-appearance order.
pub fn cell_stats(dir: &Path) -> Result<Vec<CellStats>, String> {
    Ok(read_cells(dir)?.0)
}

/// Reads `runs.csv` and `series.csv` of a folder and writes `steps.csv` and `summary.md`;
/// returns the per-cell series (for plots).
pub fn aggregate(dir: &Path) -> Result<Vec<CellSeries>, String> {
    let read = |name: &str| {
        std::fs::read_to_string(dir.join(name))
            .map_err(|e| format!("{}: {e}", dir.join(name).display()))
    };
    let (cells, cell_of) = read_cells(dir)?;
    let order: Vec<String> = cells.iter().map(|c| c.cell.clone()).collect();
    // Per-step accumulation: cell -> step -> values.
    let mut acc: BTreeMap<String, BTreeMap<u64, Vec<(f64, f64)>>> = BTreeMap::new();
    for line in read("series.csv")?.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let i: usize = f[0].parse().map_err(|_| "bad series row".to_string())?;
        let step: u64 = f[1].parse().map_err(|_| "bad series step".to_string())?;
        let err: f64 = f[2].parse().map_err(|_| "bad series value".to_string())?;
        let mixed: f64 = f[3].parse().map_err(|_| "bad series value".to_string())?;
        let cell = cell_of
            .get(&i)
            .ok_or_else(|| format!("series row for unknown run {i}"))?;
        acc.entry(cell.clone())
            .or_default()
            .entry(step)
            .or_default()
            .push((err, mixed));
    }
    let mean_std = |xs: &[f64]| {
        let n = xs.len() as f64;
        let m = xs.iter().sum::<f64>() / n;
        let v = xs.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / n;
        (m, v.sqrt())
    };
    let mut out = Vec::new();
    let mut steps_csv = String::from("cell,step,runs,segregation_error_mean,segregation_error_std,mixed_pairs_mean,mixed_pairs_std\n");
    for cell in &order {
        let mut points = Vec::new();
        for (step, vals) in acc.get(cell).into_iter().flatten() {
            let errs: Vec<f64> = vals.iter().map(|v| v.0).collect();
            let mixed: Vec<f64> = vals.iter().map(|v| v.1).collect();
            let (em, es) = mean_std(&errs);
            let (mm, ms) = mean_std(&mixed);
            let _ = writeln!(
                steps_csv,
                "{},{step},{},{em},{es},{mm},{ms}",
                csv(cell),
                vals.len()
            );
            points.push((*step, vals.len(), em, es, mm, ms));
        }
        out.push(CellSeries {
            cell: cell.clone(),
            points,
        });
    }
    write(dir, "steps.csv", &steps_csv)?;
    let mut md = String::from("| cell | runs | segregated | cohesive | median steps to segregation | p95 steps to segregation | collisions | contacts |\n|---|---|---|---|---|---|---|---|\n");
    let never = |v: Option<u64>| v.map_or("never".to_string(), |v| v.to_string());
    for s in &cells {
        let _ = writeln!(
            md,
            "| {} | {} | {:.3} | {:.3} | {} | {} | {} | {} |",
            s.cell,
            s.runs,
            s.fraction(),
            s.cohesive as f64 / s.runs.max(1) as f64,
            never(s.quantile(0.5)),
            never(s.quantile(0.95)),
            s.collisions,
            s.contacts
        );
    }
    write(dir, "summary.md", &md)?;
    Ok(out)
}

fn split_csv(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                cur.push('"');
                chars.next();
            }
            '"' => quoted = !quoted,
            ',' if !quoted => out.push(std::mem::take(&mut cur)),
            c => cur.push(c),
        }
    }
    out.push(cur);
    out
}
