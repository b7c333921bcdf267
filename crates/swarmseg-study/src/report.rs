//! What a sweep folder's runs came to: per cell statistics (`summary.md`) and per cell and
//! recorded step means (`steps.csv`, the data of the Fig. 2-style plot), from `runs.csv` and
//! `series.csv`.

use crate::execute::write;
use crate::table::{read_runs, read_series, rows_text};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

/// Mean and standard deviation of the series of one cell at one recorded step (a row of
/// `steps.csv`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct StepStats {
    /// The cell label.
    pub cell: String,
    /// The step.
    pub step: u64,
    /// Runs recorded at this step.
    pub runs: usize,
    /// Mean segregation error.
    pub segregation_error_mean: f64,
    /// Its standard deviation (population).
    pub segregation_error_std: f64,
    /// Mean mixed pairs.
    pub mixed_pairs_mean: f64,
    /// Its standard deviation.
    pub mixed_pairs_std: f64,
}

/// A cell's [`StepStats`] over the recorded steps.
#[derive(Debug, Clone, PartialEq)]
pub struct CellSeries {
    /// The cell label.
    pub cell: String,
    /// One entry per recorded step, in step order.
    pub points: Vec<StepStats>,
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
    /// The deepest overlap of two bodies in any run, m.
    pub max_penetration: f64,
    /// The largest contact force in any run, N.
    pub max_contact_force: f64,
    /// The control period of the cell's runs, s (the first run's).
    pub dt: f64,
    /// Wall contacts summed over runs (`None`: no arena).
    pub wall_contacts: Option<u64>,
    /// Wheel saturation summed over runs (`None`: holonomic robots); divide by `runs`.
    pub wheel_saturation: Option<f64>,
    /// The largest skid speed in any run, m/s (`None` but for unicycles on rapier).
    pub max_skid_speed: Option<f64>,
    /// The safety layer's changed commands (summed fractions; divide by `runs`) and infeasible
    /// QPs (summed) (`None`: no safety layer).
    pub safety_filtered: Option<f64>,
    pub safety_infeasible: Option<u64>,
}

impl CellStats {
    /// Fraction of runs segregated.
    pub fn fraction(&self) -> f64 {
        self.segregated as f64 / self.runs.max(1) as f64
    }

    /// Fraction of runs cohesive at the end.
    pub fn cohesive_fraction(&self) -> f64 {
        self.cohesive as f64 / self.runs.max(1) as f64
    }

    /// The `q`-quantile of the time to segregation over all runs, s (`None` = "never").
    pub fn quantile_seconds(&self, q: f64) -> Option<f64> {
        self.quantile(q).map(|steps| steps as f64 * self.dt)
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
    let table = read_runs(&dir.join("runs.csv"))?;
    let c_cell = table.column("cell").expect("checked by read_runs");
    let c_axis = table.column("axis");
    let mut cell_of = BTreeMap::new();
    let mut cells: Vec<CellStats> = Vec::new();
    for (run, record, s) in &table.rows {
        let cell = record[c_cell].to_string();
        cell_of.insert(*run, cell.clone());
        let k = match cells.iter().position(|c| c.cell == cell) {
            Some(k) => k,
            None => {
                let axis = c_axis
                    .map(|c| record[c].to_string())
                    .filter(|a| !a.is_empty())
                    .and_then(|a| Some((a.clone(), record[table.column(&a)?].to_string())));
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
        let c = &mut cells[k];
        c.runs += 1;
        c.segregated += usize::from(s.segregated);
        c.cohesive += usize::from(s.cohesive);
        c.steps_to_segregation.extend(s.steps_to_segregation);
        c.collisions += s.collisions;
        c.contacts += s.contacts;
        c.max_penetration = c.max_penetration.max(s.max_penetration);
        c.max_contact_force = c.max_contact_force.max(s.max_contact_force);
        if c.runs == 1 {
            c.dt = s.dt;
        }
        let add = |acc: Option<f64>, x: Option<f64>| x.map(|x| acc.unwrap_or(0.0) + x).or(acc);
        c.wall_contacts = s
            .wall_contacts
            .map(|w| c.wall_contacts.unwrap_or(0) + w)
            .or(c.wall_contacts);
        c.wheel_saturation = add(c.wheel_saturation, s.wheel_saturation);
        c.max_skid_speed = s
            .max_skid_speed
            .map(|x| c.max_skid_speed.unwrap_or(0.0).max(x))
            .or(c.max_skid_speed);
        c.safety_filtered = add(c.safety_filtered, s.safety_filtered);
        c.safety_infeasible = s
            .safety_infeasible
            .map(|k| c.safety_infeasible.unwrap_or(0) + k)
            .or(c.safety_infeasible);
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

/// The summary table of `cells` (what `summary.md` holds and `swarmseg sweep` prints).
pub fn summary_table(cells: &[CellStats]) -> String {
    let mut md = String::from(
        "| cell | runs | segregated | cohesive | median steps to segregation | p95 steps to segregation | collisions | contacts | max penetration (m) | max contact force (N) |\n\
         |---|---|---|---|---|---|---|---|---|---|\n",
    );
    let never = |v: Option<u64>| v.map_or("never".to_string(), |v| v.to_string());
    for s in cells {
        let _ = writeln!(
            md,
            "| {} | {} | {:.3} | {:.3} | {} | {} | {} | {} | {:.4} | {:.1} |",
            s.cell,
            s.runs,
            s.fraction(),
            s.cohesive_fraction(),
            never(s.quantile(0.5)),
            never(s.quantile(0.95)),
            s.collisions,
            s.contacts,
            s.max_penetration,
            s.max_contact_force,
        );
    }
    md
}

/// The second table of a sweep whose runs have walls, wheels or a safety layer (`None`
/// otherwise): per cell the median time to segregation in seconds, the mean wall contacts a
/// run, the mean fraction of robot-steps with saturated wheels and the largest skid speed (`–`
/// where a cell's runs have no walls, no wheels or no rapier wheels); with a safety layer in
/// some cell also the mean fraction of commands it changed and the infeasible QPs.
pub fn robot_table(cells: &[CellStats]) -> Option<String> {
    let any = cells.iter().any(|c| {
        c.wall_contacts.is_some()
            || c.wheel_saturation.is_some()
            || c.max_skid_speed.is_some()
            || c.safety_filtered.is_some()
    });
    if !any {
        return None;
    }
    let safety = cells.iter().any(|c| c.safety_filtered.is_some());
    let mut md = String::from(
        "| cell | median time to segregation (s) | wall contacts a run | wheel saturation | max skid speed (m/s) |",
    );
    md += if safety {
        " commands the safety layer changed | infeasible QPs |\n|---|---|---|---|---|---|---|\n"
    } else {
        "\n|---|---|---|---|---|\n"
    };
    let dash = || "–".to_string();
    for c in cells {
        let runs = c.runs.max(1) as f64;
        let _ = write!(
            md,
            "| {} | {} | {} | {} | {} |",
            c.cell,
            c.quantile_seconds(0.5)
                .map_or("never".to_string(), |t| format!("{t:.1}")),
            c.wall_contacts
                .map_or_else(dash, |w| format!("{:.1}", w as f64 / runs)),
            c.wheel_saturation
                .map_or_else(dash, |w| format!("{:.1}%", 100.0 * w / runs)),
            c.max_skid_speed.map_or_else(dash, |v| format!("{v:.3}")),
        );
        if safety {
            let _ = write!(
                md,
                " {} | {} |",
                c.safety_filtered
                    .map_or_else(dash, |f| format!("{:.2}%", 100.0 * f / runs)),
                c.safety_infeasible.map_or_else(dash, |k| k.to_string()),
            );
        }
        md.push('\n');
    }
    Some(md)
}

/// What `summary.md` holds: [`summary_table`], and [`robot_table`] below it when the runs have
/// walls or wheels.
pub fn summary_text(cells: &[CellStats]) -> String {
    let mut md = summary_table(cells);
    if let Some(robot) = robot_table(cells) {
        md.push('\n');
        md.push_str(&robot);
    }
    md
}

/// Reads `runs.csv` and `series.csv` of a folder and writes `steps.csv` and `summary.md`;
/// returns the per-cell series (for plots).
pub fn aggregate(dir: &Path) -> Result<Vec<CellSeries>, String> {
    let (cells, cell_of) = read_cells(dir)?;
    // Per-step accumulation: cell -> step -> (segregation error, mixed pairs) of each run.
    type ByStep = BTreeMap<u64, Vec<(f64, f64)>>;
    let mut acc: BTreeMap<&str, ByStep> = BTreeMap::new();
    let series_path = dir.join("series.csv");
    for row in read_series(&series_path)? {
        let cell = cell_of.get(&row.run).ok_or_else(|| {
            format!(
                "{}: a row of run {}, which runs.csv does not have",
                series_path.display(),
                row.run
            )
        })?;
        acc.entry(cell)
            .or_default()
            .entry(row.step)
            .or_default()
            .push((row.segregation_error, row.mixed_pairs as f64));
    }
    let mean_std = |xs: &mut dyn Iterator<Item = f64>| {
        let xs: Vec<f64> = xs.collect();
        let n = xs.len() as f64;
        let m = xs.iter().sum::<f64>() / n;
        let v = xs.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / n;
        (m, v.sqrt())
    };
    let mut out = Vec::new();
    for c in &cells {
        let mut points = Vec::new();
        for (&step, vals) in acc.get(c.cell.as_str()).into_iter().flatten() {
            let (em, es) = mean_std(&mut vals.iter().map(|v| v.0));
            let (mm, ms) = mean_std(&mut vals.iter().map(|v| v.1));
            points.push(StepStats {
                cell: c.cell.clone(),
                step,
                runs: vals.len(),
                segregation_error_mean: em,
                segregation_error_std: es,
                mixed_pairs_mean: mm,
                mixed_pairs_std: ms,
            });
        }
        out.push(CellSeries {
            cell: c.cell.clone(),
            points,
        });
    }
    write(
        dir,
        "steps.csv",
        &rows_text(out.iter().flat_map(|c| &c.points)),
    )?;
    write(dir, "summary.md", &summary_text(&cells))?;
    Ok(out)
}
