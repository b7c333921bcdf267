//! `swarmseg sweep`, `swarmseg sweep-merge` and the `run --plot` recorder.

use crate::plot::{axes_figure, run_figure, sweep_figure, RunFigure};
use crate::Failure;
use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::Write;
use std::path::{Path, PathBuf};
use swarmseg_core::{ControllerKind, Dim, Vector};
use swarmseg_geometry::Space;
use swarmseg_sim::{Frame, Observer, ObserverError, Scene, Summary};
use swarmseg_study::{aggregate, cell_stats, execute, merge as merge_dirs, Shard, Sweep};

#[derive(Args, Debug)]
pub(crate) struct SweepArgs {
    /// The sweep file (TOML; see scenes/sweeps/fig2.toml).
    spec: PathBuf,
    /// Output folder (created).
    #[arg(long, default_value = "out/sweep")]
    out: PathBuf,
    /// Run only the K-th of N disjoint slices of the sweep (merge them with sweep-merge).
    #[arg(long, value_name = "K/N", value_parser = Shard::parse)]
    shard: Option<Shard>,
}

#[derive(Args, Debug)]
pub(crate) struct MergeArgs {
    /// The shard output folders.
    #[arg(required = true)]
    dirs: Vec<PathBuf>,
    /// Where to write the merged sweep.
    #[arg(long)]
    out: PathBuf,
}

fn fail(code: i32, e: impl std::fmt::Display) -> Failure {
    Failure {
        code,
        error: anyhow::anyhow!("{e}"),
    }
}

/// Writes `steps.csv`, `summary.md` and `fig.png` from a folder's `runs.csv` and `series.csv`,
/// and for an `[axes]` sweep `axes.png` (fraction segregated and median steps per axis).
fn finish(dir: &Path, title: &str) -> Result<(), Failure> {
    let series = aggregate(dir).map_err(|e| fail(1, e))?;
    sweep_figure(&dir.join("fig.png"), &series, title)
        .map_err(|e| fail(1, format!("cannot draw fig.png: {e}")))?;
    let cells = cell_stats(dir).map_err(|e| fail(1, e))?;
    if cells.iter().any(|c| c.axis.is_some()) {
        axes_figure(&dir.join("axes.png"), &cells, title)
            .map_err(|e| fail(1, format!("cannot draw axes.png: {e}")))?;
    }
    Ok(())
}

pub(crate) fn sweep(
    args: SweepArgs,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<(), Failure> {
    let sweep = Sweep::load(&args.spec).map_err(|e| fail(2, format!("invalid sweep: {e}")))?;
    let shard = args.shard.unwrap_or(Shard::ALL);
    let mine = sweep.runs.iter().filter(|r| shard.owns(r.index)).count();
    let bar = ProgressBar::with_draw_target(Some(mine as u64), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template("{bar:30.cyan/blue} {pos}/{len} runs  {elapsed}  {msg}")
            .expect("template"),
    );
    let start = std::time::Instant::now();
    // The time left, priced per kind of run from the finished ones (crate::progress::SweepEta),
    // and the robots × steps done, for the throughput.
    let mut eta = crate::progress::SweepEta::default();
    for run in sweep.runs.iter().filter(|r| shard.owns(r.index)) {
        eta.plan(
            run.scene.backend(),
            run.scene.robot_count(),
            run.scene.steps(),
        );
    }
    let eta = std::sync::Mutex::new((eta, 0u64));
    let tick = |run: &swarmseg_study::PlannedRun, seconds: f64| {
        let (robots, steps) = (run.scene.robot_count(), run.scene.steps());
        let mut guard = eta.lock().unwrap_or_else(|e| e.into_inner());
        let (eta, done) = &mut *guard;
        eta.finished(run.scene.backend(), robots, steps, seconds);
        *done = done.saturating_add((robots as u64).saturating_mul(steps));
        let elapsed = start.elapsed().as_secs_f64();
        let left = eta
            .remaining(elapsed)
            .map_or("–".into(), crate::progress::human_seconds);
        bar.set_message(format!(
            "eta {left}  {}",
            crate::progress::robot_steps_rate(1, *done, elapsed)
        ));
        bar.inc(1);
    };
    execute(&sweep, shard, &args.out, &tick).map_err(|e| fail(1, e))?;
    bar.finish_and_clear();
    let title = args
        .spec
        .file_stem()
        .map_or("sweep".into(), |s| s.to_string_lossy().to_string());
    finish(&args.out, &title)?;
    let time = SweepTime {
        runs: mine,
        sweep_runs: sweep.runs.len(),
        shard: if shard == Shard::ALL {
            "all".to_string()
        } else {
            format!("{}/{}", shard.index, shard.count)
        },
        seconds: (start.elapsed().as_secs_f64() * 1000.0).round() / 1000.0,
        threads: rayon::current_num_threads(),
    };
    crate::write_csv(&args.out.join("time.csv"), std::slice::from_ref(&time))?;
    let _ = writeln!(
        err,
        "{mine} runs ({} of the sweep's {}) in {:.3} s on {} threads",
        if shard == Shard::ALL {
            time.shard.clone()
        } else {
            format!("shard {}", time.shard)
        },
        time.sweep_runs,
        time.seconds,
        time.threads
    );
    let md = std::fs::read_to_string(args.out.join("summary.md")).unwrap_or_default();
    let _ = write!(out, "{md}");
    Ok(())
}

/// How long a sweep took, written to its folder as `time.csv` (one row) so that a study's
/// "N runs in T s" has its data beside its `runs.csv`. The one file of a sweep's folder that
/// differs from run to run; `sweep-merge` writes none (the shards' own are the record).
#[derive(serde::Serialize)]
struct SweepTime {
    /// Runs this invocation ran (its shard's).
    runs: usize,
    /// Runs in the whole sweep.
    sweep_runs: usize,
    /// `all`, or the shard as `K/N`.
    shard: String,
    /// Wall time from the first run's start to the folder written, figures drawn, to the
    /// millisecond.
    seconds: f64,
    /// Threads the runs shared (rayon's pool).
    threads: usize,
}

pub(crate) fn merge(args: MergeArgs, out: &mut dyn Write) -> Result<(), Failure> {
    merge_dirs(&args.dirs, &args.out).map_err(|e| fail(2, e))?;
    finish(&args.out, "sweep")?;
    let md = std::fs::read_to_string(args.out.join("summary.md")).unwrap_or_default();
    let _ = write!(out, "{md}");
    Ok(())
}

/// Collects what `run --plot` draws.
pub(crate) struct FigureRecorder {
    every: u64,
    series: Vec<(u64, f64, usize)>,
    robots: Vec<(f64, f64, usize)>,
    curve: Vec<(f64, f64)>,
    hulls: Vec<(usize, Vec<(f64, f64)>)>,
    headings: Option<Vec<f64>>,
    robot_series: Vec<(u64, f64, usize)>,
}

impl FigureRecorder {
    pub(crate) fn new(scene: &Scene) -> Self {
        Self {
            every: (scene.steps() / 1000).max(1),
            series: Vec::new(),
            robots: Vec::new(),
            curve: Vec::new(),
            hulls: Vec::new(),
            headings: None,
            robot_series: Vec::new(),
        }
    }

    /// Saturation (a unicycle's wheels, a car's steering) and wall contacts at this frame, for
    /// headed robots or an arena.
    fn record_robot<const D: usize>(&mut self, f: &Frame<'_, D>) {
        let scene = f.scene;
        if !scene.robot().drive.headed() && scene.arena_spec().is_none() {
            return;
        }
        let n = f.positions.len().max(1) as f64;
        let saturated = 100.0 * f.report.saturated as f64 / n;
        self.robot_series
            .push((f.step, saturated, f.report.wall_contacts_active));
    }

    /// The final configuration, projected on x-y: robots, the curve over the range of `d` in
    /// use, each group's hull (in 3D, the hull's edges).
    fn capture<const D: usize>(&mut self, f: &Frame<'_, D>)
    where
        Dim<D>: Space<D>,
    {
        let xy = |p: &Vector<D>| (p[0], p[1]);
        self.headings = f.headings.map(<[f64]>::to_vec);
        self.robots = f
            .positions
            .iter()
            .zip(f.group)
            .map(|(p, &g)| (p[0], p[1], g as usize))
            .collect();
        // The `santos2014` baseline has no curve to draw.
        if f.scene.controller_kind().is_curve() {
            let end = f.d_max().max(0.1) * 1.2;
            self.curve = f.curve_samples(end, 300).iter().map(xy).collect();
        }
        self.hulls = f
            .hull_outlines()
            .into_iter()
            .enumerate()
            .flat_map(|(g, strips)| {
                strips
                    .into_iter()
                    .map(move |s| (g, s.iter().map(xy).collect()))
            })
            .collect();
    }

    pub(crate) fn draw(
        &self,
        path: &Path,
        scene: &Scene,
        summary: &Summary,
    ) -> Result<(), Box<dyn std::error::Error>> {
        let verdict = match summary.steps_to_segregation {
            Some(s) => format!("segregated from step {s}"),
            None => "not segregated".into(),
        };
        let projection = if scene.dim() == 3 {
            ", x-y projection"
        } else {
            ""
        };
        let title = format!(
            "{} [{}{}] after {} steps: {verdict}{projection}",
            scene.name(),
            summary.backend,
            match scene.controller_kind() {
                ControllerKind::Curve => "",
                ControllerKind::Santos2014(_) => ", santos2014",
            },
            summary.steps
        );
        run_figure(path, &self.figure(scene, title))
    }

    /// What [`FigureRecorder::draw`] draws, titled `title`.
    fn figure(&self, scene: &Scene, title: String) -> RunFigure {
        let names: Vec<String> = scene.groups().iter().map(|g| g.name.clone()).collect();
        RunFigure {
            title,
            robots: self.robots.clone(),
            radius: scene.robot().radius,
            curve: self.curve.clone(),
            hulls: self.hulls.clone(),
            colors: (0..names.len())
                .map(|k| {
                    let [r, g, b] = scene.group_color(k);
                    plotters::style::RGBColor(r, g, b)
                })
                .collect(),
            series: self.series.clone(),
            headings: self.headings.clone().zip(scene.robot().drive.chassis()),
            arena: scene
                .arena_spec()
                .map(|a| [(a.min[0], a.min[1]), (a.max[0], a.max[1])]),
            robot_series: self.robot_series.clone(),
            names,
        }
    }
}

/// The swarm at `f`, as `run --plot`'s left panel draws it (the curve, the arena, the groups'
/// hulls and colours, headed robots' chassis and headings), titled with the step and the
/// segregation error: `width × height` RGB pixels, row by row from the top. What the Python
/// environment's `render_mode="rgb_array"` returns.
pub fn swarm_image<const D: usize>(
    f: &Frame<'_, D>,
    width: u32,
    height: u32,
) -> Result<Vec<u8>, Box<dyn std::error::Error>>
where
    Dim<D>: Space<D>,
{
    let mut recorder = FigureRecorder::new(f.scene);
    recorder.capture(f);
    let title = format!(
        "{} [{}] step {}: M = {:.3}, {} mixed pairs",
        f.scene.name(),
        f.scene.backend().name(),
        f.step,
        f.segregation_error(),
        f.mixed_pairs()
    );
    crate::plot::swarm_rgb(&recorder.figure(f.scene, title), width, height)
}

impl<const D: usize> Observer<D> for FigureRecorder
where
    Dim<D>: Space<D>,
{
    fn start(&mut self, f: &Frame<'_, D>) -> Result<(), ObserverError> {
        self.series
            .push((0, f.segregation_error(), f.mixed_pairs()));
        self.record_robot(f);
        self.capture(f);
        Ok(())
    }
    fn step(&mut self, f: &Frame<'_, D>) -> Result<(), ObserverError> {
        if f.step % self.every == 0 || f.step == f.scene.steps() {
            self.series
                .push((f.step, f.segregation_error(), f.mixed_pairs()));
            self.record_robot(f);
        }
        if f.step == f.scene.steps() {
            self.capture(f);
        }
        Ok(())
    }
}
