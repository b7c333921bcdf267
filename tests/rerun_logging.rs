//! The Rerun observer: an in-memory recording has the expected entities, one point per robot
//! per logged step with class ids matching groups; a saved `.rrd` of a real scene passes the
//! real Rerun CLI (`rerun rrd verify`, `rerun rrd print`); logging does not change the run.

mod common;

use swarmseg::swarmseg_core::Dim;
use swarmseg::swarmseg_sim::SimDim;

use rerun::log::{Chunk, LogMsg};
use std::collections::BTreeSet;
use std::process::Command;
use swarmseg::swarmseg_rerun::rerun;
use swarmseg::swarmseg_rerun::{RerunObserver, RerunOptions};
use swarmseg::swarmseg_sim::{run_scene, Scene, Simulation};

fn chunks(storage: &rerun::sink::MemorySinkStorage) -> Vec<Chunk> {
    storage
        .take()
        .iter()
        .filter_map(|m| match m {
            LogMsg::ArrowMsg(_, a) => Some(Chunk::from_arrow_msg(a).expect("valid chunk")),
            _ => None,
        })
        .collect()
}

fn logged_robots<const D: usize>(scene: &Scene, every: u64) -> (Vec<Chunk>, BTreeSet<String>)
where
    Dim<D>: SimDim<D>,
{
    let (mut obs, storage) = RerunObserver::memory(RerunOptions {
        log_every: every,
        links: true,
    })
    .unwrap();
    Simulation::<D>::new(scene).unwrap().run(&mut obs).unwrap();
    let all = chunks(&storage);
    let paths = all.iter().map(|c| c.entity_path().to_string()).collect();
    (all, paths)
}

#[test]
fn memory_recording_2d_has_entities_points_and_class_ids() {
    let scene = common::shipped("robotarium").with_steps(200).unwrap();
    let (all, paths) = logged_robots::<2>(&scene, 10);
    for expect in [
        "/swarm",
        "/swarm/robots",
        "/swarm/desired",
        "/swarm/curve",
        "/swarm/hulls/blue",
        "/swarm/links/comm",
        "/swarm/links/avoid",
        "/metrics/segregation_error",
        "/metrics/mixed_pairs",
        "/metrics/b_mean",
        "/metrics/b_spread",
        "/metrics/rank/red",
    ] {
        assert!(paths.contains(expect), "missing {expect}; have {paths:?}");
    }
    let groups: Vec<u16> = scene.robot_groups().iter().map(|&g| g as u16).collect();
    let pos = rerun::Points2D::descriptor_positions().component;
    let ids = rerun::Points2D::descriptor_class_ids().component;
    let mut rows = 0;
    for c in all
        .iter()
        .filter(|c| c.entity_path().to_string() == "/swarm/robots")
    {
        for batch in c.iter_component::<rerun::components::Position2D>(pos) {
            assert_eq!(batch.len(), scene.robot_count(), "one point per robot");
            rows += 1;
        }
        for batch in c.iter_component::<rerun::components::ClassId>(ids) {
            let got: Vec<u16> = batch.iter().map(|c| c.0 .0).collect();
            assert_eq!(got, groups, "class id = group");
        }
    }
    // Steps 0, 10, ..., 200: 21 logged frames.
    assert_eq!(rows, 21);
}

#[test]
fn memory_recording_3d_logs_points3d() {
    let scene = common::shipped("line-3d").with_steps(50).unwrap();
    let (all, paths) = logged_robots::<3>(&scene, 25);
    assert!(paths.contains("/swarm/hulls/cyan"), "{paths:?}");
    let pos = rerun::Points3D::descriptor_positions().component;
    let rows: usize = all
        .iter()
        .filter(|c| c.entity_path().to_string() == "/swarm/robots")
        .map(|c| {
            c.iter_component::<rerun::components::Position3D>(pos)
                .map(|b| assert_eq!(b.len(), 37))
                .count()
        })
        .sum();
    assert_eq!(rows, 3, "steps 0, 25, 50");
}

/// The Rerun CLI (`rerun` on PATH, or `$SWARMSEG_RERUN`), or `None` after saying the test
/// part that needs it is skipped (a failure under CI).
fn rerun_cli(test: &str) -> Option<impl Fn() -> Command> {
    let path = common::outside_tool(
        test,
        "rerun",
        "SWARMSEG_RERUN",
        &["--version"],
        common::PYTHON_TOOLS,
    )?;
    Some(move || {
        let mut cmd = Command::new(&path);
        cmd.env("RERUN_ANALYTICS", "0");
        cmd
    })
}

#[test]
fn saved_rrd_passes_the_rerun_cli_and_the_summary_is_unchanged() {
    let dir = std::env::temp_dir().join(format!("swarmseg-rrd-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let rrd = dir.join("robotarium.rrd");
    let scene_path = common::root().join("scenes/robotarium.toml");
    let (code, with, err) = common::cli(&[
        "run",
        scene_path.to_str().unwrap(),
        "--json",
        "--rerun",
        "save",
        rrd.to_str().unwrap(),
        "--log-every",
        "25",
    ]);
    assert_eq!(code, 0, "{err}");
    let (_, without, _) = common::cli(&["run", scene_path.to_str().unwrap(), "--json"]);
    let strip = |s: &str| {
        let mut v: serde_json::Value = serde_json::from_str(s).unwrap();
        v.as_object_mut().unwrap().remove("wall_s");
        v
    };
    assert_eq!(
        strip(&with),
        strip(&without),
        "logging must not change the run"
    );

    assert!(rrd.metadata().unwrap().len() > 0, "a recording was written");
    let Some(rerun_cli) = rerun_cli("saved_rrd_passes_the_rerun_cli (rrd verify, rrd print)")
    else {
        return;
    };
    let verify = rerun_cli()
        .args(["rrd", "verify"])
        .arg(&rrd)
        .output()
        .unwrap();
    assert!(
        verify.status.success(),
        "rrd verify: {}",
        String::from_utf8_lossy(&verify.stderr)
    );
    let print = rerun_cli()
        .args(["rrd", "print"])
        .arg(&rrd)
        .output()
        .unwrap();
    assert!(print.status.success());
    let text = String::from_utf8_lossy(&print.stdout);
    for entity in [
        "/swarm/robots",
        "/swarm/desired",
        "/swarm/curve",
        "/metrics/segregation_error",
    ] {
        assert!(text.contains(entity), "rrd print should show {entity}");
    }
}

#[test]
fn bad_rerun_arguments_are_rejected_before_anything_is_written() {
    let (code, _, err) = common::cli(&["run", "--rerun", "save"]);
    assert_eq!(code, 2);
    assert!(err.contains("needs a file name"), "{err}");
    let (code, _, err) = common::cli(&["run", "--rerun", "save", "/nonexistent-dir/x.rrd"]);
    assert_eq!(code, 2);
    assert!(err.contains("does not exist"), "{err}");
    let (code, _, err) = common::cli(&["run", "--rerun", "record"]);
    assert_eq!(code, 2);
    assert!(err.contains("spawn"), "{err}");
    let (code, _, _) = common::cli(&["run", "--log-every", "5"]);
    assert_eq!(code, 2, "--log-every needs --rerun");
    // A bad scene with --rerun save writes no file.
    let dir = std::env::temp_dir().join(format!("swarmseg-rrd-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "dim = 5\n").unwrap();
    let rrd = dir.join("never.rrd");
    let (code, _, _) = common::cli(&[
        "run",
        bad.to_str().unwrap(),
        "--rerun",
        "save",
        rrd.to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(!rrd.exists());
    // Same summary with and without: also true of the library path.
    let scene = common::shipped("curve-a").with_steps(300).unwrap();
    let (mut obs, _storage) = RerunObserver::memory(RerunOptions::default_for(300)).unwrap();
    let mut a = Simulation::<2>::new(&scene).unwrap().run(&mut obs).unwrap();
    let mut b = run_scene(&scene).unwrap();
    a.wall_s = 0.0;
    b.wall_s = 0.0;
    assert_eq!(a, b);
}
