//! `swarmseg bench neighbors|step|report`: quick, criterion-free tables of means and ratios,
//! and the report (tables, fitted scaling exponents, log-log plot) of a criterion run.

use crate::bench_csv::{self, Record};
use crate::plot;
use crate::Failure;
use anyhow::Context;
use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Duration;
use swarmseg_bench::quick::{self, Row};
use swarmseg_bench::{Method, Shape, StepKind};
use swarmseg_core::{Dim, Dimension};
use swarmseg_sim::{dispatch, InDimension, SimDim};

#[derive(Args, Debug)]
pub struct BenchArgs {
    #[command(subcommand)]
    what: BenchCommand,
}

#[derive(Subcommand, Debug)]
enum BenchCommand {
    /// Time the all-pairs neighbour query ("every pair closer than r") by every method.
    Neighbors(QuickArgs),
    /// Time one control step on each backend, the bare rapier step and the neighbour pass.
    Step(QuickArgs),
    /// Tables, fitted exponents and a log-log plot from a criterion run's results.
    Report(ReportArgs),
    /// The Markdown table of files `neighbors --csv` or `step --csv` wrote (docs/benchmarks.md's
    /// tables are remade from its checked-in files in a test).
    Table(TableArgs),
}

#[derive(Args, Debug)]
struct TableArgs {
    /// Files `--csv` wrote; their rows make one table, a column per dimension, size, swarm and
    /// rapier thread count.
    files: Vec<PathBuf>,
}

#[derive(Args, Debug)]
struct QuickArgs {
    /// Swarm sizes, comma-separated.
    #[arg(long = "n", value_delimiter = ',', default_values_t = [1_000usize, 10_000, 100_000])]
    sizes: Vec<usize>,
    /// Dimension (2 or 3).
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u8).range(2..=3))]
    dim: u8,
    /// Only these methods (neighbors) or workloads (step), comma-separated names.
    #[arg(long, value_delimiter = ',')]
    only: Vec<String>,
    /// neighbors: the swarms to query, comma-separated (uniform, clumped, run-start, run-mid,
    /// run-end; default all).
    #[arg(long, value_delimiter = ',')]
    workload: Vec<String>,
    /// Time budget per method and size, seconds (at least 5 calls are timed regardless;
    /// step: each workload then goes on to the end of its 50-step window, so that all of them
    /// are compared over whole windows).
    #[arg(long, default_value_t = 1.0)]
    budget: f64,
    /// Time the methods round-robin, one call of each per round (step: the workloads, in
    /// turns of 100 ms that start with an untimed call), instead of one after the other; all
    /// their structures are then in memory at once (at 10⁶ robots, several GB), but a machine
    /// that slows for a while slows them all alike.
    #[arg(long)]
    interleave: bool,
    /// Calls made before the timed ones, untimed (neighbors: after the pair-set check; they hold
    /// a Verlet list's first build, which a long run spreads thin).
    #[arg(long, default_value_t = 0)]
    warmup: usize,
    /// step: the threads rapier's own step runs on in the rapier workloads (`[physics]
    /// threads`; above 1 only in a build with `--features parallel`).
    #[arg(long, default_value_t = 1)]
    rapier_threads: u32,
    /// Also write every row of the tables (and the share and crowd lines) to this CSV file, at
    /// the end, whole (`swarmseg bench table` makes the doc's Markdown table of it).
    #[arg(long)]
    csv: Option<PathBuf>,
}

#[derive(Args, Debug)]
struct ReportArgs {
    /// Criterion's output folder.
    #[arg(long, default_value = "target/criterion")]
    criterion: PathBuf,
    /// Read the means from a `results.csv` an earlier report wrote, instead of criterion's
    /// folder (docs/benchmarks/results.csv: the doc's tables are remade from it in a test).
    #[arg(long, conflicts_with = "criterion")]
    results: Option<PathBuf>,
    /// Where to write results.csv, benchmarks-tables.md and the PNG plots.
    #[arg(long)]
    out: PathBuf,
}

pub fn bench(args: BenchArgs, out: &mut dyn Write) -> Result<(), Failure> {
    match args.what {
        BenchCommand::Neighbors(q) => neighbors(q, out),
        BenchCommand::Step(q) => step(q, out),
        BenchCommand::Report(r) => report(&r, out),
        BenchCommand::Table(t) => bench_csv::table(&t.files, out),
    }
}

fn check_quick(q: &QuickArgs) -> Result<Duration, Failure> {
    if let Some(n) = q.sizes.iter().find(|&&n| n < 2) {
        return Err(Failure::bad(format!(
            "--n: a swarm needs at least 2 robots, got {n}"
        )));
    }
    let max = swarmseg_sim::scene::MAX_ROBOTS;
    if let Some(n) = q.sizes.iter().find(|&&n| n > max) {
        return Err(Failure::bad(format!("--n: at most {max} robots, got {n}")));
    }
    if !(q.budget.is_finite() && q.budget > 0.0 && q.budget <= 3600.0) {
        return Err(Failure::bad(format!(
            "--budget: expected seconds in (0, 3600], got {}",
            q.budget
        )));
    }
    if q.rapier_threads == 0 || q.rapier_threads > 256 {
        return Err(Failure::bad(format!(
            "--rapier-threads: expected 1 to 256, got {}",
            q.rapier_threads
        )));
    }
    if q.rapier_threads > 1 && !swarmseg_bench::RAPIER_THREADS {
        return Err(Failure::bad(format!(
            "--rapier-threads {}: this build runs rapier on one thread; build with \
             `--features parallel`",
            q.rapier_threads
        )));
    }
    if q.warmup > MAX_WARMUP {
        return Err(Failure::bad(format!(
            "--warmup: at most {MAX_WARMUP} untimed calls, got {}",
            q.warmup
        )));
    }
    if let Some(path) = &q.csv {
        bench_csv::check_target(path)?;
    }
    Ok(Duration::from_secs_f64(q.budget))
}

/// Writes the records to `--csv`'s file, when one was asked for.
fn save(q: &QuickArgs, records: &[Record], out: &mut dyn Write) -> Result<(), Failure> {
    if let Some(path) = &q.csv {
        crate::write_csv(path, records)?;
        writeln!(out, "wrote {}", path.display()).map_err(table_unwritten)?;
    }
    Ok(())
}

/// The most untimed calls `--warmup` takes.
const MAX_WARMUP: usize = 10_000;

/// The entries of `all` named in `only` (all of them when `only` is empty); an unknown name is
/// an error listing the known ones.
fn pick<T: Copy>(
    only: &[String],
    all: &[T],
    name: fn(T) -> &'static str,
    what: &str,
) -> Result<Vec<T>, Failure> {
    if only.is_empty() {
        return Ok(all.to_vec());
    }
    only.iter()
        .map(|wanted| {
            all.iter()
                .copied()
                .find(|&x| name(x) == wanted)
                .ok_or_else(|| {
                    let known: Vec<_> = all.iter().map(|&x| name(x)).collect();
                    Failure::bad(format!(
                        "--only: unknown {what} {wanted:?}; the {what}s are {}",
                        known.join(", ")
                    ))
                })
        })
        .collect()
}

/// A spinner naming what is being timed, on stderr only when it is a terminal.
fn spinner() -> ProgressBar {
    let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr());
    bar.set_style(ProgressStyle::with_template("{spinner} {msg}").expect("valid template"));
    bar.enable_steady_tick(Duration::from_millis(120));
    bar
}

fn dimension(q: &QuickArgs) -> Result<Dimension, Failure> {
    Dimension::new(q.dim as usize)
        .ok_or_else(|| Failure::bad(format!("--dim: 2 or 3, got {}", q.dim)))
}

/// The neighbour query of every method at one size and workload, in a dimension.
struct Neighbors<'a> {
    n: usize,
    shape: Shape,
    methods: &'a [Method],
    timing: quick::Timing,
    tell: &'a mut dyn FnMut(&str),
}

impl InDimension for Neighbors<'_> {
    type Output = Result<Vec<Row>, String>;
    fn run<const D: usize>(self) -> Self::Output
    where
        Dim<D>: SimDim<D>,
    {
        quick::neighbors::<D>(self.n, self.shape, self.methods, self.timing, self.tell)
    }
}

/// The step workloads at one size, in a dimension.
struct Steps<'a> {
    n: usize,
    rapier_threads: u32,
    kinds: &'a [StepKind],
    timing: quick::Timing,
    tell: &'a mut dyn FnMut(&str),
}

impl InDimension for Steps<'_> {
    type Output = quick::StepTable;
    fn run<const D: usize>(self) -> Self::Output
    where
        Dim<D>: SimDim<D>,
    {
        quick::steps::<D>(
            self.n,
            self.rapier_threads,
            self.kinds,
            self.timing,
            self.tell,
        )
    }
}

fn neighbors(q: QuickArgs, out: &mut dyn Write) -> Result<(), Failure> {
    let budget = check_quick(&q)?;
    let methods = pick(&q.only, &Method::ALL, Method::name, "method")?;
    let shapes = pick(&q.workload, &Shape::ALL, Shape::name, "workload")?;
    let bar = spinner();
    let mut records = Vec::new();
    for &n in &q.sizes {
        for &shape in &shapes {
            let mut tell =
                |m: &str| bar.set_message(format!("{}D, N = {n}, {}: {m}", q.dim, shape.name()));
            let task = Neighbors {
                n,
                shape,
                methods: &methods,
                timing: timing(&q, 5, budget),
                tell: &mut tell,
            };
            let rows = dispatch(dimension(&q)?, task).map_err(|e| Failure {
                code: 1,
                error: anyhow::anyhow!("pair sets differ: {e}"),
            })?;
            bar.suspend(|| table(out, &rows, "auto", Some(shape.name())))?;
            records.extend(Record::of_neighbors(shape.name(), &rows));
        }
    }
    bar.finish_and_clear();
    save(&q, &records, out)
}

/// The timing `--budget`, `--warmup` and `--interleave` ask for, with at least `min_samples`
/// calls timed.
fn timing(q: &QuickArgs, min_samples: usize, budget: Duration) -> quick::Timing {
    quick::Timing {
        min_samples,
        budget,
        warmup: q.warmup,
        order: if q.interleave {
            quick::Order::Interleaved
        } else {
            quick::Order::InTurn
        },
    }
}

/// A table's output that could not be written.
fn table_unwritten(e: std::io::Error) -> Failure {
    Failure::from(anyhow::Error::new(e).context("writing the table"))
}

/// Below a step table with `rapier-step`: our share of its steps, `(step − physics) /
/// physics` with rapier's part timed inside each of the same steps (every step the workload
/// took, its broad-phase rebuilds among them). With `rapier-bare-step` too, the old measure
/// against it, labelled for what it is: the bare step's teleported bodies cost rapier more
/// than its own step does, so it bounds rapier's cost from above and our share from below.
fn rapier_overhead(
    out: &mut dyn Write,
    rows: &[Row],
    share: Option<&swarmseg_bench::Share>,
) -> Result<(), Failure> {
    if let Some(s) = share {
        writeln!(
            out,
            "ours / rapier's, (rapier-step − rapier-physics) / rapier-physics: {:.2}, over the \
             same {} steps ({} broad-phase rebuilds among them)",
            s.ours_over_rapier(),
            s.steps,
            s.rebuilds
        )
        .map_err(table_unwritten)?;
        let (loops, rest) = s.split();
        let t = &s.stages;
        let us = |d: Duration| t.per_step_us(d);
        writeln!(
            out,
            "  of it, timed by stage inside those steps: the step's own loops {loops:.2} \
             (estimates {:.0} µs a step, law {:.0}, filters {:.0}, neighbour pass and measures \
             {:.0}), the rest {rest:.2} (the backend's bookkeeping around rapier's step {:.0} \
             µs a step)",
            us(t.estimates),
            us(t.law),
            us(t.filters),
            us(t.pass),
            us(t.backend)
        )
        .map_err(table_unwritten)?;
    }
    let find = |k: StepKind| rows.iter().find(|r| r.name == k.name());
    if let (Some(step), Some(bare)) = (find(StepKind::Rapier), find(StepKind::RapierBare)) {
        let over = |s: Duration, b: Duration| (s.as_secs_f64() - b.as_secs_f64()) / b.as_secs_f64();
        writeln!(
            out,
            "(rapier-step − rapier-bare-step) / rapier-bare-step: {:.2} (means), {:.2} \
             (medians); a lower bound on our share (the bare step, its bodies teleported each \
             step, is an upper bound on rapier's cost)",
            over(step.mean, bare.mean),
            over(step.median, bare.median)
        )
        .map_err(table_unwritten)?;
    }
    Ok(())
}

/// Below a step table with `rapier-crowd-step`: its robot-steps a second (from the mean step),
/// the contacts a robot and the deepest overlap its steps met, as a user comparing engines
/// reads them.
fn crowd_line(
    out: &mut dyn Write,
    rows: &[Row],
    crowd: Option<&swarmseg_bench::Crowd>,
) -> Result<(), Failure> {
    let row = rows.iter().find(|r| r.name == StepKind::RapierCrowd.name());
    if let (Some(row), Some(c)) = (row, crowd) {
        writeln!(
            out,
            "rapier-crowd-step: {:.3e} robot-steps/s (mean step {}), {:.2} contacts a robot, \
             deepest overlap {:.2}% of R over its {} steps (robots of radius {} m pushed to the \
             origin at 1 N)",
            c.robot_steps_per_s(row.mean.as_secs_f64()),
            human(row.mean),
            c.contacts_per_robot(),
            100.0 * c.deepest,
            c.steps,
            swarmseg_bench::CROWD_RADIUS
        )
        .map_err(table_unwritten)?;
    }
    Ok(())
}

/// Below a step table holding a unicycle step (or a step behind the safety layer) beside its
/// backend's plain one: what the differential drive (or the barrier certificates) cost, as the
/// ratio of the two, from the means and the medians.
fn unicycle_cost(out: &mut dyn Write, rows: &[Row]) -> Result<(), Failure> {
    let find = |k: StepKind| rows.iter().find(|r| r.name == k.name());
    for (uni, holo) in [
        (StepKind::IdealUnicycle, StepKind::Ideal),
        (StepKind::RapierUnicycle, StepKind::Rapier),
        (StepKind::IdealBarrier, StepKind::Ideal),
        (StepKind::RapierBarrier, StepKind::Rapier),
    ] {
        if let (Some(u), Some(h)) = (find(uni), find(holo)) {
            let ratio = |a: Duration, b: Duration| a.as_secs_f64() / b.as_secs_f64();
            writeln!(
                out,
                "{} / {}: {:.2} (means), {:.2} (medians)",
                uni.name(),
                holo.name(),
                ratio(u.mean, h.mean),
                ratio(u.median, h.median)
            )
            .map_err(table_unwritten)?;
        }
    }
    Ok(())
}

fn step(q: QuickArgs, out: &mut dyn Write) -> Result<(), Failure> {
    let budget = check_quick(&q)?;
    if !q.workload.is_empty() {
        return Err(Failure::bad(
            "--workload: only `bench neighbors` takes it (`bench step` picks with --only)"
                .to_string(),
        ));
    }
    let mut kinds = pick(&q.only, &StepKind::ALL, StepKind::name, "workload")?;
    if let Some(k) = kinds.iter().find(|k| !k.runs_in(q.dim as usize)) {
        if !q.only.is_empty() {
            return Err(Failure::bad(format!(
                "--only {}: unicycles are planar, a workload of --dim 2 only",
                k.name()
            )));
        }
    }
    kinds.retain(|k| k.runs_in(q.dim as usize));
    let bar = spinner();
    let mut records = Vec::new();
    for &n in &q.sizes {
        let mut tell = |k: &str| bar.set_message(format!("{}D, N = {n}: {k}", q.dim));
        let task = Steps {
            n,
            rapier_threads: q.rapier_threads,
            kinds: &kinds,
            timing: timing(&q, 3, budget),
            tell: &mut tell,
        };
        let steps = dispatch(dimension(&q)?, task);
        let rows = &steps.rows;
        bar.suspend(|| {
            table(out, rows, "neighbour-pass", None)?;
            rapier_overhead(out, rows, steps.share.as_ref())?;
            crowd_line(out, rows, steps.crowd.as_ref())?;
            unicycle_cost(out, rows)
        })?;
        records.extend(Record::of_steps(&steps, q.rapier_threads));
    }
    bar.finish_and_clear();
    save(&q, &records, out)
}

fn human(d: Duration) -> String {
    bench_csv::human(d.as_secs_f64())
}

/// Prints one size's rows with each mean's ratio to the row named `base`.
fn table(
    out: &mut dyn Write,
    rows: &[Row],
    base: &str,
    workload: Option<&str>,
) -> Result<(), Failure> {
    let Some(first) = rows.first() else {
        return Ok(());
    };
    let base_t = rows.iter().find(|r| r.name == base).map(|r| r.mean);
    let pairs = first
        .pairs
        .map(|p| format!(", {p} pairs"))
        .unwrap_or_default();
    let workload = workload.map(|w| format!(", {w}")).unwrap_or_default();
    let w = table_unwritten;
    writeln!(out, "\n{}D, N = {}{workload}{pairs}", first.dim, first.n).map_err(w)?;
    writeln!(
        out,
        "{:<18} {:>8} {:>12} {:>12} {:>9} {:>8}",
        "method",
        "threads",
        "mean",
        "median",
        format!("× {base}"),
        "samples"
    )
    .map_err(w)?;
    for r in rows {
        let ratio = base_t.map_or("—".to_string(), |b| {
            format!("{:.2}", r.mean.as_secs_f64() / b.as_secs_f64())
        });
        writeln!(
            out,
            "{:<18} {:>8} {:>12} {:>12} {:>9} {:>8}",
            r.name,
            if r.multi_threaded { "all" } else { "1" },
            human(r.mean),
            human(r.median),
            ratio,
            r.samples
        )
        .map_err(w)?;
    }
    Ok(())
}

/// `group → method → n → mean seconds`, read from criterion's `estimates.json` files.
type Results = BTreeMap<String, BTreeMap<String, BTreeMap<usize, f64>>>;

fn read_criterion(dir: &Path) -> Result<Results, Failure> {
    let mut results = Results::new();
    let groups = std::fs::read_dir(dir).map_err(|e| {
        Failure::bad(format!(
            "--criterion: cannot read {}: {e} (run `cargo bench` first)",
            dir.display()
        ))
    })?;
    for group in groups.flatten() {
        let gname = group.file_name().to_string_lossy().to_string();
        if !(gname.starts_with("neighbors-") || gname.starts_with("step-")) {
            continue;
        }
        for method in std::fs::read_dir(group.path())
            .into_iter()
            .flatten()
            .flatten()
        {
            let mname = method.file_name().to_string_lossy().to_string();
            for size in std::fs::read_dir(method.path())
                .into_iter()
                .flatten()
                .flatten()
            {
                let Ok(n) = size.file_name().to_string_lossy().parse::<usize>() else {
                    continue;
                };
                let file = size.path().join("new").join("estimates.json");
                let Ok(text) = std::fs::read_to_string(&file) else {
                    continue;
                };
                let v: serde_json::Value = serde_json::from_str(&text)
                    .map_err(|e| Failure::bad(format!("{}: {e}", file.display())))?;
                let mean_ns = v["mean"]["point_estimate"].as_f64().ok_or_else(|| {
                    Failure::bad(format!("{}: no mean.point_estimate", file.display()))
                })?;
                results
                    .entry(gname.clone())
                    .or_default()
                    .entry(mname.clone())
                    .or_default()
                    .insert(n, mean_ns * 1e-9);
            }
        }
    }
    if results.is_empty() {
        return Err(Failure::bad(format!(
            "--criterion: no neighbors-*/step-* results under {}",
            dir.display()
        )));
    }
    Ok(results)
}

/// Least-squares slope of `log t` against `log N`: time grows as `N^slope`.
pub fn fitted_exponent(points: &BTreeMap<usize, f64>) -> Option<f64> {
    if points.len() < 2 {
        return None;
    }
    let xy: Vec<(f64, f64)> = points
        .iter()
        .map(|(&n, &t)| ((n as f64).ln(), t.ln()))
        .collect();
    let k = xy.len() as f64;
    let (mx, my) = (
        xy.iter().map(|p| p.0).sum::<f64>() / k,
        xy.iter().map(|p| p.1).sum::<f64>() / k,
    );
    let sxx: f64 = xy.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = xy.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    Some(sxy / sxx)
}

fn seconds(t: f64) -> String {
    human(Duration::from_secs_f64(t))
}

/// The header of `results.csv`: one row per group, method and size, the mean in seconds.
const RESULTS_HEADER: &str = "group,method,n,mean_s";

/// A `results.csv` larger than this is not one a report wrote.
const RESULTS_MAX_BYTES: u64 = 16 << 20;

/// `results` as CSV (`{}` of an `f64` round-trips exactly).
fn results_csv(results: &Results) -> String {
    let mut csv = format!("{RESULTS_HEADER}\n");
    for (group, methods) in results {
        for (method, sizes) in methods {
            for (n, mean) in sizes {
                csv += &format!("{group},{method},{n},{mean}\n");
            }
        }
    }
    csv
}

/// Reads a `results.csv` ([`results_csv`]); a bad line is an error naming the file and line.
fn read_results(path: &Path) -> Result<Results, Failure> {
    let at = |line: usize, what: String| {
        Failure::bad(format!("--results {}:{line}: {what}", path.display()))
    };
    let size = std::fs::metadata(path)
        .map_err(|e| Failure::bad(format!("--results: cannot read {}: {e}", path.display())))?
        .len();
    if size > RESULTS_MAX_BYTES {
        return Err(Failure::bad(format!(
            "--results: {} is {size} bytes, more than a report writes ({RESULTS_MAX_BYTES})",
            path.display()
        )));
    }
    let text = std::fs::read_to_string(path)
        .map_err(|e| Failure::bad(format!("--results: cannot read {}: {e}", path.display())))?;
    let mut lines = text.lines();
    if lines.next().map(str::trim) != Some(RESULTS_HEADER) {
        return Err(at(1, format!("expected the header {RESULTS_HEADER:?}")));
    }
    let mut results = Results::new();
    for (k, line) in lines.enumerate() {
        let line_no = k + 2;
        if line.trim().is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let [group, method, n, mean] = fields[..] else {
            return Err(at(
                line_no,
                format!("expected 4 fields ({RESULTS_HEADER}), got {}", fields.len()),
            ));
        };
        if !(group.starts_with("neighbors-") || group.starts_with("step-")) || method.is_empty() {
            return Err(at(line_no, format!("expected a neighbors-* or step-* group and a method, got {group:?}, {method:?}")));
        }
        let n: usize = n
            .parse()
            .map_err(|_| at(line_no, format!("n: expected a swarm size, got {n:?}")))?;
        let mean: f64 = mean
            .parse()
            .ok()
            .filter(|t: &f64| t.is_finite() && *t > 0.0)
            .ok_or_else(|| {
                at(
                    line_no,
                    format!("mean_s: expected positive seconds, got {mean:?}"),
                )
            })?;
        let slot = results
            .entry(group.to_string())
            .or_default()
            .entry(method.to_string())
            .or_default();
        if slot.insert(n, mean).is_some() {
            return Err(at(
                line_no,
                format!("{group} {method} at n = {n} given twice"),
            ));
        }
    }
    if results.is_empty() {
        return Err(Failure::bad(format!(
            "--results: {} holds no results",
            path.display()
        )));
    }
    Ok(results)
}

fn report(args: &ReportArgs, out: &mut dyn Write) -> Result<(), Failure> {
    let results = match &args.results {
        Some(path) => read_results(path)?,
        None => read_criterion(&args.criterion)?,
    };
    std::fs::create_dir_all(&args.out)
        .map_err(|e| Failure::bad(format!("--out: cannot create {}: {e}", args.out.display())))?;
    let csv = args.out.join("results.csv");
    std::fs::write(&csv, results_csv(&results))
        .with_context(|| format!("writing {}", csv.display()))?;
    writeln!(out, "wrote {}", csv.display()).context("writing")?;
    let mut md = String::new();
    for (group, methods) in &results {
        let base = if group.starts_with("neighbors") {
            "auto"
        } else {
            "neighbour-pass"
        };
        let sizes: Vec<usize> = {
            let mut s: Vec<usize> = methods.values().flat_map(|m| m.keys().copied()).collect();
            s.sort_unstable();
            s.dedup();
            s
        };
        md += &format!("### {group}\n\nMean time per call (criterion), ratio to `{base}` in brackets.\n\n| method | ");
        md += &sizes
            .iter()
            .map(|n| format!("N = {n}"))
            .collect::<Vec<_>>()
            .join(" | ");
        md += " | exponent |\n|---|";
        md += &"---:|".repeat(sizes.len() + 1);
        md += "\n";
        for (m, pts) in ordered(methods) {
            md += &format!("| {m} |");
            for n in &sizes {
                md += &match (pts.get(n), methods.get(base).and_then(|b| b.get(n))) {
                    (Some(t), Some(b)) => format!(" {} ({:.2}) |", seconds(*t), t / b),
                    (Some(t), None) => format!(" {} |", seconds(*t)),
                    _ => " — |".to_string(),
                };
            }
            md += &match fitted_exponent(pts) {
                Some(e) => format!(" {e:.2} |\n"),
                None => " — |\n".to_string(),
            };
        }
        md += "\n";
        let png = args.out.join(format!("{group}.png"));
        let series: Vec<(String, Vec<(usize, f64)>)> = ordered(methods)
            .map(|(m, pts)| (m.clone(), pts.iter().map(|(&n, &t)| (n, t)).collect()))
            .collect();
        plot::loglog_figure(&png, &format!("{group}: mean time per call"), &series)
            .map_err(|e| anyhow::anyhow!("cannot draw {}: {e}", png.display()))?;
        writeln!(out, "wrote {}", png.display()).context("writing")?;
    }
    let table = args.out.join("benchmarks-tables.md");
    std::fs::write(&table, md).with_context(|| format!("writing {}", table.display()))?;
    writeln!(out, "wrote {}", table.display()).context("writing")?;
    Ok(())
}

/// Methods in the order of [`Method::ALL`] / [`StepKind::ALL`], unknown names last.
fn ordered(
    methods: &BTreeMap<String, BTreeMap<usize, f64>>,
) -> impl Iterator<Item = (&String, &BTreeMap<usize, f64>)> {
    let rank = |name: &str| {
        Method::ALL
            .iter()
            .position(|m| m.name() == name)
            .or_else(|| StepKind::ALL.iter().position(|k| k.name() == name))
            .unwrap_or(usize::MAX)
    };
    let mut v: Vec<_> = methods.iter().collect();
    v.sort_by_key(|(name, _)| (rank(name), name.to_string()));
    v.into_iter()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exponent_of_a_power_law() {
        let pts: BTreeMap<usize, f64> = [1_000usize, 10_000, 100_000]
            .iter()
            .map(|&n| (n, 3e-9 * (n as f64).powf(1.2)))
            .collect();
        let e = fitted_exponent(&pts).unwrap();
        assert!((e - 1.2).abs() < 1e-9, "{e}");
        assert_eq!(fitted_exponent(&BTreeMap::from([(10, 1.0)])), None);
    }
}
