//! # swarmseg-cli — the `swarmseg` command
//!
//! `swarmseg run [SCENE]` runs a scene (the built-in default when none is given) and prints a
//! human summary or, with `--json`, the docs/semantics.md §6 summary; `swarmseg check SCENE` validates a scene
//! and prints it resolved; `swarmseg sweep` runs Monte-Carlo studies; `swarmseg bench` times the
//! neighbour query and the control step. Bad input exits with code 2 and a message naming the
//! key; a run that fails (divergence, an output that cannot be written) exits with 1.
//!
//! The binary (`src/main.rs` of the root package) calls [`main_with`]; tests drive it
//! in-process. Each command loads its input, then runs in the input's dimension through
//! [`swarmseg_sim::dispatch`]; the sweep work itself is `swarmseg-study`'s, the pictures are
//! drawn here (`plot.rs`, plotters).

mod bench_cmd;
mod bench_csv;
mod plot;
mod progress;
mod sweep_cmd;
mod viewer;

pub use swarmseg_sim::threads::join_global_pool;
pub use sweep_cmd::swarm_image;

use anyhow::Context;
use clap::{Args, Parser, Subcommand};
use std::ffi::OsString;
use std::io::Write;
use std::path::PathBuf;
use swarmseg_core::Dim;
use swarmseg_sim::observer::Observers;
use swarmseg_sim::{
    dispatch, BackendKind, InDimension, Observer, Scene, SceneError, SimDim, SimError, Simulation,
    Summary,
};

/// The default scene `swarmseg run` uses without a SCENE argument (`scenes/curve-a.toml`).
pub const DEFAULT_SCENE: &str = include_str!("../../../scenes/curve-a.toml");

/// Segregation of heterogeneous robot swarms along curves (Ferreira Filho & Pimenta, ICRA 2020)
/// on ideal point masses or rapier rigid bodies.
#[derive(Parser, Debug)]
#[command(name = "swarmseg", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run a scene and print its summary.
    Run(RunArgs),
    /// Print every scene key with its unit, default, allowed values and effect (the table of
    /// docs/semantics.md §5.1).
    Keys,
    /// Validate a scene and print it with every default filled in.
    Check {
        /// The scene file (TOML, see the README for the format).
        scene: PathBuf,
    },
    /// Run a Monte-Carlo sweep (runs in parallel) and write CSVs, a plot and a summary table.
    Sweep(sweep_cmd::SweepArgs),
    /// Merge the output folders of the shards of one sweep into what one unsharded run writes.
    SweepMerge(sweep_cmd::MergeArgs),
    /// Quick benchmarks without criterion (`neighbors`, `step`) and the report of a criterion run.
    Bench(bench_cmd::BenchArgs),
}

#[derive(Args, Debug)]
struct RunArgs {
    /// The scene file; without it the built-in default scene (curve A, 3 groups) runs.
    scene: Option<PathBuf>,
    /// Override the number of control steps.
    #[arg(long)]
    steps: Option<u64>,
    /// Override the seed (0 to 2^63 − 1, the range of a TOML integer).
    #[arg(long, value_parser = clap::value_parser!(u64).range(..=i64::MAX as u64))]
    seed: Option<u64>,
    /// Override the backend (`ideal` or `rapier`).
    #[arg(long, value_parser = parse_backend)]
    backend: Option<BackendKind>,
    /// Print the run summary as one JSON object (docs/semantics.md §6) instead of text.
    #[arg(long)]
    json: bool,
    /// Log the run to Rerun: `save FILE.rrd`, `spawn` (start a viewer) or `connect [URL]`.
    #[arg(long, num_args = 1..=2, value_names = ["MODE", "ARG"])]
    rerun: Option<Vec<String>>,
    /// With --rerun: log every K-th step (default: about 2,000 frames per run).
    #[arg(long, value_name = "K", requires = "rerun")]
    log_every: Option<u64>,
    /// With --rerun: also log communication and collision-avoidance links.
    #[arg(long, requires = "rerun")]
    rerun_links: bool,
    /// With --rerun: show every robot's group name as a text label (the legend and hover name
    /// the group either way).
    #[arg(long, requires = "rerun")]
    rerun_labels: bool,
    /// Draw the final configuration and the error over time into FILE.png.
    #[arg(long, value_name = "FILE.png")]
    plot: Option<PathBuf>,
}

fn parse_backend(s: &str) -> Result<BackendKind, String> {
    BackendKind::from_name(s)
        .ok_or_else(|| format!("unknown backend {s:?} (expected `ideal` or `rapier`)"))
}

/// An error with the exit code it should produce.
#[derive(Debug)]
pub(crate) struct Failure {
    code: i32,
    error: anyhow::Error,
}

impl Failure {
    /// Bad input named by `message`: exit code 2.
    pub(crate) fn bad(message: String) -> Failure {
        Failure {
            code: 2,
            error: anyhow::anyhow!(message),
        }
    }
}

/// Writes `rows` to the CSV file `path` whole: a temporary file beside it, renamed into place,
/// so a command that fails or is interrupted leaves no half-written file.
pub(crate) fn write_csv<T: serde::Serialize>(
    path: &std::path::Path,
    rows: &[T],
) -> Result<(), Failure> {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".partial");
    let partial = path.with_file_name(name);
    let result = (|| -> anyhow::Result<()> {
        let mut w = csv::Writer::from_path(&partial)?;
        for r in rows {
            w.serialize(r)?;
        }
        w.flush()?;
        std::fs::rename(&partial, path)?;
        Ok(())
    })();
    result.map_err(|e| {
        let _ = std::fs::remove_file(&partial);
        Failure::from(e.context(format!("writing {}", path.display())))
    })
}

impl From<SceneError> for Failure {
    fn from(e: SceneError) -> Self {
        Failure {
            code: 2,
            error: anyhow::Error::new(e).context("invalid scene"),
        }
    }
}

impl From<SimError> for Failure {
    fn from(e: SimError) -> Self {
        match e {
            SimError::Scene(e) => e.into(),
            other => Failure {
                code: 1,
                error: anyhow::Error::new(other).context("run failed"),
            },
        }
    }
}

impl From<anyhow::Error> for Failure {
    fn from(error: anyhow::Error) -> Self {
        Failure { code: 1, error }
    }
}

/// Runs the command line `args` (including the program name), writing to `out` and `err`;
/// returns the process exit code.
pub fn main_with<I, T>(args: I, out: &mut dyn Write, err: &mut dyn Write) -> i32
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            let text = e.render().ansi().to_string();
            let _ = if e.use_stderr() {
                write!(err, "{text}")
            } else {
                write!(out, "{text}")
            };
            return e.exit_code();
        }
    };
    let result = match cli.command {
        Command::Run(args) => run(args, out, err),
        Command::Keys => {
            let _ = write!(out, "{}", swarmseg_sim::scene::keys::markdown_table());
            Ok(())
        }
        Command::Check { scene } => check(&scene, out, err),
        Command::Sweep(args) => sweep_cmd::sweep(args, out, err),
        Command::SweepMerge(args) => sweep_cmd::merge(args, out),
        Command::Bench(args) => bench_cmd::bench(args, out),
    };
    match result {
        Ok(()) => 0,
        Err(f) => {
            let _ = writeln!(err, "error: {:#}", f.error);
            f.code
        }
    }
}

/// Loads `path` (or the default scene) with the command line's overrides, each compiled like
/// the file (a seed or backend changes topology and placement).
fn load_scene(
    path: Option<&PathBuf>,
    steps: Option<u64>,
    seed: Option<u64>,
    backend: Option<BackendKind>,
) -> Result<Scene, Failure> {
    let scene = match path {
        Some(p) => Scene::load(p)?,
        None => Scene::from_toml_str(DEFAULT_SCENE)?,
    };
    if steps == Some(0) {
        return Err(SceneError::at("steps", "--steps must be at least 1").into());
    }
    if steps.is_none() && seed.is_none() && backend.is_none() {
        return Ok(scene);
    }
    Ok(scene.edit(|raw| {
        raw.steps = steps.or(raw.steps);
        raw.seed = seed.or(raw.seed);
        raw.backend = backend.map(|b| b.name().into()).or(raw.backend.take());
    })?)
}

fn print_warnings(scene: &Scene, err: &mut dyn Write) {
    for w in scene.warnings() {
        let _ = writeln!(err, "warning: {w}");
    }
}

fn run(args: RunArgs, out: &mut dyn Write, err: &mut dyn Write) -> Result<(), Failure> {
    let scene = load_scene(args.scene.as_ref(), args.steps, args.seed, args.backend)?;
    let target = args.rerun.as_deref().map(viewer::parse).transpose()?;
    if args.log_every == Some(0) {
        return Err(Failure {
            code: 2,
            error: anyhow::anyhow!("--log-every must be at least 1"),
        });
    }
    if let Some(p) = &args.plot {
        if p.extension().is_none_or(|e| e != "png") {
            return Err(Failure {
                code: 2,
                error: anyhow::anyhow!("--plot: the file should end in .png, got {}", p.display()),
            });
        }
    }
    print_warnings(&scene, err);
    let mut figure = args
        .plot
        .as_ref()
        .map(|_| sweep_cmd::FigureRecorder::new(&scene));
    let mut rerun = match &target {
        Some(t) => Some(viewer::open(
            t,
            &scene,
            args.log_every,
            args.rerun_links,
            args.rerun_labels,
        )?),
        None => None,
    };
    let result = dispatch(
        scene.dimension(),
        RunWith {
            scene: &scene,
            rerun: rerun.as_mut(),
            figure: figure.as_mut(),
        },
    );
    let summary = match result {
        Ok(s) => s,
        Err(e) => {
            // Nothing half-written: a failed run leaves no recording behind.
            viewer::discard(rerun, target.as_ref());
            return Err(e);
        }
    };
    if let (Some(path), Some(fig)) = (&args.plot, &figure) {
        fig.draw(path, &scene, &summary)
            .map_err(|e| anyhow::anyhow!("cannot draw {}: {e}", path.display()))?;
    }
    if args.json {
        let text =
            serde_json::to_string_pretty(&summary.to_json()).context("serialising the summary")?;
        writeln!(out, "{text}").context("writing the summary")?;
    } else {
        write!(out, "{}", summary.human()).context("writing the summary")?;
        if summary.max_penetration > 0.1 * scene.robot().radius {
            let _ = writeln!(
                err,
                "warning: bodies overlapped by up to {:.4} m (more than 10% of R_b = {})",
                summary.max_penetration,
                scene.robot().radius
            );
        }
    }
    Ok(())
}

/// A run with its observers, in the scene's dimension.
struct RunWith<'a> {
    scene: &'a Scene,
    rerun: Option<&'a mut viewer::Recorder>,
    figure: Option<&'a mut sweep_cmd::FigureRecorder>,
}

impl InDimension for RunWith<'_> {
    type Output = Result<Summary, Failure>;

    fn run<const D: usize>(self) -> Self::Output
    where
        Dim<D>: SimDim<D>,
    {
        let mut sim = Simulation::<D>::new(self.scene)?;
        let mut progress = progress::ProgressObserver::new(self.scene.steps());
        let mut list: Vec<&mut dyn Observer<D>> = vec![&mut progress];
        if let Some(r) = self.rerun {
            list.push(r);
        }
        if let Some(f) = self.figure {
            list.push(f);
        }
        Ok(sim.run(&mut Observers(list))?)
    }
}

fn check(path: &std::path::Path, out: &mut dyn Write, err: &mut dyn Write) -> Result<(), Failure> {
    let scene = Scene::load(path)?;
    print_warnings(&scene, err);
    let topology = scene
        .build_topology()
        .map_err(|e| SceneError::at("topology", e.to_string()))?;
    match scene.controller_kind() {
        swarmseg_core::ControllerKind::Curve => {
            let _ = writeln!(
                out,
                "# OK: {}D scene {:?}: {} robots in {} groups, backend {}, curve {}, topology with {} edges (max degree {})",
                scene.dim(),
                scene.name(),
                scene.robot_count(),
                scene.groups().len(),
                scene.backend().name(),
                scene.curve().label(),
                topology.edge_count(),
                topology.max_degree()
            );
        }
        swarmseg_core::ControllerKind::Santos2014(p) => {
            let _ = writeln!(
                out,
                "# OK: {}D scene {:?}: {} robots in {} groups, backend {}, controller santos2014 \
                 (α = {}, d_same = {}, d_other = {}, {} neighbourhood)",
                scene.dim(),
                scene.name(),
                scene.robot_count(),
                scene.groups().len(),
                scene.backend().name(),
                p.alpha,
                p.d_same,
                p.d_other,
                p.neighbourhood.name()
            );
        }
    }
    let memory = scene.memory_estimate();
    let _ = writeln!(
        out,
        "# estimated memory of a run: {} ({}; a scene may need at most {})",
        swarmseg_sim::scene::memory::human(memory.total()),
        memory.breakdown(),
        swarmseg_sim::scene::memory::human(swarmseg_sim::scene::memory::MAX_BYTES),
    );
    write!(out, "{}", scene.to_toml()).context("writing the scene")?;
    Ok(())
}
