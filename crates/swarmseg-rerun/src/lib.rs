//! # swarmseg-rerun — watch runs in the Rerun viewer
//!
//! [`RerunObserver`] plugs into the run loop ([`swarmseg_sim::Observer`]) and logs, on the
//! timelines `step` and `sim_time`:
//!
//! | entity | archetype | what |
//! |---|---|---|
//! | `swarm` | `AnnotationContext` (static) | one class per group: its name and colour |
//! | `swarm/robots` | `Points2D` / `Points3D` | positions, radius `R_b`, class id = group |
//! | `swarm/desired` | `Points2D` / `Points3D` | each robot's desired point `s(d_i) + w_i` |
//! | `swarm/curve` | `LineStrips2D` / `LineStrips3D` | `s(d)` over the range of `d` in use |
//! | `swarm/hulls/<group>` | `LineStrips2D` / `LineStrips3D` | the group's convex hull |
//! | `swarm/links/comm`, `swarm/links/avoid` | line segments | pairs within `c` and within `c_out` (with `links`) |
//! | `metrics/...` | `Scalars` | `segregation_error`, `mixed_pairs`, `b_mean`, `b_spread`, `rank/<group>`, `contacts` |
//!
//! The observer only reads frames, so a run logged to Rerun has the same summary as one that is
//! not.

/// The Rerun SDK this observer logs with (re-exported so tests and users match its version).
pub use rerun;

use rerun::{
    AnnotationContext, LineStrips2D, LineStrips3D, Points2D, Points3D, RecordingStream,
    RecordingStreamBuilder, Rgba32, Scalars,
};
use std::path::Path;
use swarmseg_core::{Dim, Select, Vector};
use swarmseg_geometry::Space;
use swarmseg_sim::{Frame, Observer, ObserverError, Summary};

/// Where a recording goes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum RerunTarget {
    /// Write an `.rrd` file.
    Save(std::path::PathBuf),
    /// Start a viewer (`rerun` on PATH) and stream to it.
    Spawn,
    /// Stream to a running viewer over gRPC (`None`: the default local address).
    Connect(Option<String>),
}

/// What to log and how often.
#[derive(Clone, Debug, PartialEq)]
pub struct RerunOptions {
    /// Log every `log_every`-th control step (and always step 0 and the last one).
    pub log_every: u64,
    /// Also log communication and collision-avoidance links.
    pub links: bool,
}

impl RerunOptions {
    /// The default cadence: about 2,000 logged frames per run, so a 20,000-step run scrubs
    /// smoothly in the viewer.
    pub fn default_for(steps: u64) -> Self {
        Self {
            log_every: steps.div_ceil(2000).max(1),
            links: false,
        }
    }
}

/// Why a recording could not be started.
#[derive(Debug, thiserror::Error)]
pub enum RerunError {
    /// The SDK refused the sink (file not writable, viewer not found, bad URL).
    #[error("{what}: {source}")]
    Sink {
        /// What was being set up.
        what: String,
        /// The SDK's error.
        #[source]
        source: rerun::RecordingStreamError,
    },
}

/// Logs every `log_every`-th frame of a run to a Rerun recording.
pub struct RerunObserver {
    rec: RecordingStream,
    options: RerunOptions,
    last_step: u64,
    /// The end of the curve's logged range of `d` (re-logged when the range in use grows).
    curve_end: f64,
}

/// The colour of group `k` ([`swarmseg_sim::observer::group_rgb`], shared with the plots).
pub fn group_color(k: usize) -> Rgba32 {
    let [r, g, b] = swarmseg_sim::observer::group_rgb(k);
    Rgba32::from_rgb(r, g, b)
}

impl RerunObserver {
    /// Opens a recording for `scene_name` at `target`.
    pub fn open(
        target: &RerunTarget,
        scene_name: &str,
        options: RerunOptions,
    ) -> Result<Self, RerunError> {
        let builder = RecordingStreamBuilder::new("swarmseg").recording_name(scene_name);
        let sink = |what: String| move |source| RerunError::Sink { what, source };
        let rec = match target {
            RerunTarget::Save(path) => builder
                .save(path)
                .map_err(sink(format!("cannot write {}", path.display())))?,
            RerunTarget::Spawn => builder.spawn().map_err(sink(
                "cannot start the Rerun viewer (install it with `pip install rerun-sdk==0.36.3`)"
                    .into(),
            ))?,
            RerunTarget::Connect(url) => match url {
                Some(u) => builder.connect_grpc_opts(u.clone()),
                None => builder.connect_grpc(),
            }
            .map_err(sink("cannot connect to the Rerun viewer".into()))?,
        };
        Ok(Self::new(rec, options))
    }

    /// Logs into an in-memory recording (for tests and embedding).
    pub fn memory(
        options: RerunOptions,
    ) -> Result<(Self, rerun::sink::MemorySinkStorage), RerunError> {
        let (rec, storage) =
            RecordingStreamBuilder::new("swarmseg")
                .memory()
                .map_err(|source| RerunError::Sink {
                    what: "cannot create a memory recording".into(),
                    source,
                })?;
        Ok((Self::new(rec, options), storage))
    }

    /// Wraps an existing recording stream.
    pub fn new(rec: RecordingStream, options: RerunOptions) -> Self {
        Self {
            rec,
            options,
            last_step: 0,
            curve_end: 0.0,
        }
    }

    /// Writes the recording out (blocks until the sink has everything).
    pub fn flush(&self) -> Result<(), ObserverError> {
        self.rec
            .flush_blocking()
            .map_err(|e| Box::new(e) as ObserverError)
    }

    fn log_frame<const D: usize>(&mut self, f: &Frame<'_, D>) -> Result<(), ObserverError>
    where
        Dim<D>: Space<D>,
    {
        self.rec.set_time_sequence("step", f.step as i64);
        self.rec.set_duration_secs("sim_time", f.time);
        self.log_curve(f)?;
        let rec = &self.rec;
        let class_ids: Vec<u16> = f.group.iter().map(|&g| g as u16).collect();
        let radius = f.scene.robot().radius as f32;
        points(rec, "swarm/robots", f.positions, radius, &class_ids)?;
        points(rec, "swarm/desired", f.desired, 0.3 * radius, &class_ids)?;
        self.log_hulls(f)?;
        if self.options.links {
            segments(rec, "swarm/links/comm", f.positions, f.pass.comm.pairs())?;
            segments(rec, "swarm/links/avoid", f.positions, f.pass.avoid.pairs())?;
        }
        let m = &f.measures;
        rec.log(
            "metrics/segregation_error",
            &Scalars::single(f.segregation_error()),
        )?;
        rec.log(
            "metrics/mixed_pairs",
            &Scalars::single(m.mixed_pairs as f64),
        )?;
        rec.log(
            "metrics/cohesive_groups",
            &Scalars::single(f.cohesive_groups() as f64),
        )?;
        rec.log("metrics/b_mean", &Scalars::single(m.b_mean))?;
        rec.log("metrics/b_spread", &Scalars::single(m.b_spread))?;
        if f.scene.backend() == swarmseg_sim::BackendKind::Rapier {
            rec.log(
                "metrics/contacts",
                &Scalars::single(f.report.contacts_active as f64),
            )?;
        }
        let groups = f.scene.groups().len();
        let mut sums = vec![(0u64, 0u64); groups];
        for (i, &g) in f.group.iter().enumerate() {
            sums[g as usize].0 += f.state.rank[i] as u64;
            sums[g as usize].1 += 1;
        }
        for (k, (sum, count)) in sums.iter().enumerate() {
            let path = format!("metrics/rank/{}", f.scene.groups()[k].name);
            rec.log(path, &Scalars::single(*sum as f64 / (*count).max(1) as f64))?;
        }
        Ok(())
    }

    fn log_curve<const D: usize>(&mut self, f: &Frame<'_, D>) -> Result<(), ObserverError>
    where
        Dim<D>: Space<D>,
    {
        let d_max = f.d_max();
        // Show the curve a quarter beyond the farthest desired point; log it again only when
        // that range has grown past what was logged, so long runs do not carry one curve per
        // frame.
        if self.curve_end > 0.0 && d_max * 1.1 <= self.curve_end {
            return Ok(());
        }
        let end = (d_max * 1.25).max(0.1);
        self.curve_end = end;
        strips(
            &self.rec,
            "swarm/curve",
            vec![f.curve_samples(end, 300)],
            Rgba32::from_rgb(200, 200, 200),
        )
    }

    fn log_hulls<const D: usize>(&self, f: &Frame<'_, D>) -> Result<(), ObserverError>
    where
        Dim<D>: Space<D>,
    {
        for (k, (g, lines)) in f.scene.groups().iter().zip(f.hull_outlines()).enumerate() {
            let path = format!("swarm/hulls/{}", g.name);
            strips(&self.rec, &path, lines, group_color(k))?;
        }
        Ok(())
    }
}

fn points<const D: usize>(
    rec: &RecordingStream,
    path: &str,
    pts: &[Vector<D>],
    radius: f32,
    class_ids: &[u16],
) -> Result<(), ObserverError>
where
    Dim<D>: Space<D>,
{
    let ids = || class_ids.iter().copied();
    <Dim<D>>::select(
        pts,
        |p| {
            let p = p.iter().map(|p| (p.x as f32, p.y as f32));
            let points = Points2D::new(p).with_radii([radius]).with_class_ids(ids());
            rec.log(path, &points)
        },
        |p| {
            let p = p.iter().map(|p| (p.x as f32, p.y as f32, p.z as f32));
            let points = Points3D::new(p).with_radii([radius]).with_class_ids(ids());
            rec.log(path, &points)
        },
    )?;
    Ok(())
}

fn strips<const D: usize>(
    rec: &RecordingStream,
    path: &str,
    lines: Vec<Vec<Vector<D>>>,
    color: Rgba32,
) -> Result<(), ObserverError>
where
    Dim<D>: Space<D>,
{
    // One flat slice of the strips' points, cut back into strips in the dimension's arm.
    let lengths: Vec<usize> = lines.iter().map(Vec::len).collect();
    let flat: Vec<Vector<D>> = lines.into_iter().flatten().collect();
    fn cut<T: Copy>(flat: &[T], lengths: &[usize]) -> Vec<Vec<T>> {
        let mut rest = flat;
        lengths
            .iter()
            .map(|&n| {
                let (strip, tail) = rest.split_at(n);
                rest = tail;
                strip.to_vec()
            })
            .collect()
    }
    <Dim<D>>::select(
        &flat,
        |p| {
            let p: Vec<[f32; 2]> = p.iter().map(|p| [p.x as f32, p.y as f32]).collect();
            rec.log(
                path,
                &LineStrips2D::new(cut(&p, &lengths)).with_colors([color]),
            )
        },
        |p| {
            let p: Vec<[f32; 3]> = p
                .iter()
                .map(|p| [p.x as f32, p.y as f32, p.z as f32])
                .collect();
            rec.log(
                path,
                &LineStrips3D::new(cut(&p, &lengths)).with_colors([color]),
            )
        },
    )?;
    Ok(())
}

fn segments<const D: usize>(
    rec: &RecordingStream,
    path: &str,
    pts: &[Vector<D>],
    pairs: impl Iterator<Item = (u32, u32)>,
) -> Result<(), ObserverError>
where
    Dim<D>: Space<D>,
{
    let lines: Vec<Vec<Vector<D>>> = pairs
        .map(|(i, j)| vec![pts[i as usize], pts[j as usize]])
        .collect();
    strips(rec, path, lines, Rgba32::from_rgb(120, 120, 120))
}

impl<const D: usize> Observer<D> for RerunObserver
where
    Dim<D>: Space<D>,
{
    fn start(&mut self, f: &Frame<'_, D>) -> Result<(), ObserverError> {
        let classes: Vec<(u16, &str, Rgba32)> = f
            .scene
            .groups()
            .iter()
            .enumerate()
            .map(|(k, g)| (k as u16, g.name.as_str(), group_color(k)))
            .collect();
        self.rec
            .log_static("swarm", &AnnotationContext::new(classes))?;
        self.last_step = f.scene.steps();
        self.log_frame(f)
    }

    fn step(&mut self, f: &Frame<'_, D>) -> Result<(), ObserverError> {
        if f.step % self.options.log_every == 0 || f.step == self.last_step {
            self.log_frame(f)?;
        }
        Ok(())
    }

    fn finish(&mut self, _: &Summary) -> Result<(), ObserverError> {
        self.flush()
    }
}

/// True if `path` looks like an `.rrd` recording name.
pub fn is_rrd(path: &Path) -> bool {
    path.extension().is_some_and(|e| e == "rrd")
}
