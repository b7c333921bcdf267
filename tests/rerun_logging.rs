//! The Rerun observer: an in-memory recording has the expected entities, one point per robot
//! per logged step with class ids matching groups; a saved `.rrd` of a real scene passes the
//! real Rerun CLI (`rerun rrd verify`, `rerun rrd print`) and carries the blueprint the viewer
//! opens on; logging does not change the run.

use crate::common;

use swarmseg::swarmseg_core::Dim;
use swarmseg::swarmseg_sim::SimDim;

use rerun::log::{Chunk, LogMsg};
use rerun::StoreKind;
use std::collections::BTreeSet;
use std::process::Command;
use swarmseg::swarmseg_rerun::rerun;
use swarmseg::swarmseg_rerun::{named_path, view_origins, RerunObserver, RerunOptions, MAX_GROUPS};
use swarmseg::swarmseg_sim::{run_scene, Scene, Simulation};

/// The chunks of one store (the recording, or the blueprint sent with it).
fn chunks(storage: &rerun::sink::MemorySinkStorage, kind: StoreKind) -> Vec<Chunk> {
    storage
        .take()
        .iter()
        .filter_map(|m| match m {
            LogMsg::ArrowMsg(id, a) if id.kind() == kind => {
                Some(Chunk::from_arrow_msg(a).expect("valid chunk"))
            }
            _ => None,
        })
        .collect()
}

fn logged_robots<const D: usize>(scene: &Scene, every: u64) -> (Vec<Chunk>, BTreeSet<String>)
where
    Dim<D>: SimDim<D>,
{
    let (mut obs, storage) = RerunObserver::memory(
        scene,
        RerunOptions {
            log_every: every,
            links: true,
            labels: false,
        },
    )
    .unwrap();
    Simulation::<D>::new(scene).unwrap().run(&mut obs).unwrap();
    let all: Vec<Chunk> = chunks(&storage, StoreKind::Recording);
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
        "/swarm/formation",
        "/swarm/hulls/blue",
        "/swarm/links/comm",
        "/swarm/links/avoid",
        "/metrics/segregation/segregation_error",
        "/metrics/segregation/mixed_pairs",
        "/metrics/segregation/cohesive_groups",
        "/metrics/distance/b_mean",
        "/metrics/distance/b_spread",
        "/metrics/ranks/red",
    ] {
        assert!(paths.contains(expect), "missing {expect}; have {paths:?}");
    }
    let groups: Vec<u16> = scene.robot_groups().iter().map(|&g| g as u16).collect();
    let pos = rerun::Points2D::descriptor_positions().component;
    let ids = rerun::Points2D::descriptor_class_ids().component;
    let (mut rows, mut id_rows) = (0, 0);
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
            id_rows += 1;
        }
    }
    // Steps 0, 10, ..., 200: 21 logged frames; the class ids once (latest-at carries them).
    assert_eq!(rows, 21);
    assert_eq!(id_rows, 1, "class ids are logged once, not per frame");
    // No contact series on the ideal backend.
    assert!(!paths.iter().any(|p| p.starts_with("/metrics/contacts")));
    // GRITSbots in the walled arena: headings, chassis, the walls and their series.
    for expect in [
        "/swarm/headings",
        "/swarm/chassis",
        "/swarm/arena",
        "/metrics/robot/wheel_saturation",
        "/metrics/robot/wall_contacts",
    ] {
        assert!(paths.contains(expect), "missing {expect}; have {paths:?}");
    }
    let vectors = rerun::Arrows2D::descriptor_vectors().component;
    let arrows: Vec<usize> = all
        .iter()
        .filter(|c| c.entity_path().to_string() == "/swarm/headings")
        .flat_map(|c| {
            c.iter_component::<rerun::components::Vector2D>(vectors)
                .map(|b| b.len())
                .collect::<Vec<_>>()
        })
        .collect();
    assert_eq!(
        arrows,
        vec![scene.robot_count(); 21],
        "one heading a robot a frame"
    );
}

/// A holonomic scene in the open plane logs no headings, chassis, walls or their series.
#[test]
fn holonomic_open_recording_has_no_drive_or_walls() {
    let scene = common::shipped("curve-a").with_steps(20).unwrap();
    let (_, paths) = logged_robots::<2>(&scene, 10);
    for absent in ["/swarm/headings", "/swarm/chassis", "/swarm/arena"] {
        assert!(!paths.contains(absent), "{absent} logged: {paths:?}");
    }
    assert!(
        !paths.iter().any(|p| p.starts_with("/metrics/robot")),
        "{paths:?}"
    );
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
        "/metrics/segregation/segregation_error",
    ] {
        assert!(text.contains(entity), "rrd print should show {entity}");
    }
    // The blueprint travels in the file: `rrd print -vvv` shows each view's class, name and
    // origin, and they are the ones `view_origins` names.
    let print = rerun_cli()
        .args(["rrd", "print", "-vvv"])
        .arg(&rrd)
        .output()
        .unwrap();
    assert!(print.status.success());
    let text = String::from_utf8_lossy(&print.stdout);
    let scene = common::shipped("robotarium");
    for (name, origin) in view_origins(&scene) {
        assert!(
            text.contains(&format!("[{name}]")) && text.contains(&format!("[{origin}]")),
            "the saved blueprint should have the view {name:?} at {origin}"
        );
    }
    for class in ["[2D]", "[TimeSeries]"] {
        assert!(
            text.contains(class),
            "the saved blueprint should have a {class} view"
        );
    }
}

/// The views of the blueprint a memory recording carries: (class, name, origin).
fn blueprint_views(storage: &rerun::sink::MemorySinkStorage) -> Vec<(String, String, String)> {
    use rerun::blueprint::components::{ViewClass, ViewOrigin};
    use rerun::external::re_sdk_types::blueprint::archetypes::ViewBlueprint;
    let mut views = Vec::new();
    for c in chunks(storage, StoreKind::Blueprint) {
        let class = ViewBlueprint::descriptor_class_identifier().component;
        let name = ViewBlueprint::descriptor_display_name().component;
        let origin = ViewBlueprint::descriptor_space_origin().component;
        let classes: Vec<String> = c
            .iter_component::<ViewClass>(class)
            .flat_map(|b| b.iter().map(|v| v.0.to_string()).collect::<Vec<_>>())
            .collect();
        let names: Vec<String> = c
            .iter_component::<rerun::components::Name>(name)
            .flat_map(|b| b.iter().map(|v| v.to_string()).collect::<Vec<_>>())
            .collect();
        let origins: Vec<String> = c
            .iter_component::<ViewOrigin>(origin)
            .flat_map(|b| b.iter().map(|v| v.0.to_string()).collect::<Vec<_>>())
            .collect();
        for ((class, name), origin) in classes.into_iter().zip(names).zip(origins) {
            views.push((class, name, origin));
        }
    }
    views.sort();
    views
}

#[test]
fn recordings_carry_the_layout_a_researcher_wants() {
    // 2D ideal: the swarm as a 2D view and three time series; rapier adds the contacts; 3D
    // makes the swarm a 3D view.
    for (scene, class, series) in [
        (common::shipped("curve-c").with_steps(20).unwrap(), "2D", 3),
        (
            common::shipped("saturated-contact").with_steps(20).unwrap(),
            "2D",
            4,
        ),
        (common::shipped("line-3d").with_steps(20).unwrap(), "3D", 3),
        // The 2014 baseline: no ranks, no b, no curve; on rapier the contacts.
        (
            common::shipped("santos2014-curve-a")
                .with_steps(20)
                .unwrap(),
            "2D",
            1,
        ),
        (
            common::shipped("santos2014-curve-a")
                .with_steps(20)
                .unwrap()
                .with_backend(swarmseg::swarmseg_sim::BackendKind::Rapier)
                .unwrap(),
            "2D",
            2,
        ),
        // GRITSbots in walls: the "wheels and walls" series beside the curve controller's
        // three; on rapier the contacts too.
        (
            common::shipped("robotarium").with_steps(20).unwrap(),
            "2D",
            4,
        ),
        (
            common::shipped("robotarium")
                .with_steps(20)
                .unwrap()
                .with_backend(swarmseg::swarmseg_sim::BackendKind::Rapier)
                .unwrap(),
            "2D",
            5,
        ),
    ] {
        let (mut obs, storage) =
            RerunObserver::memory(&scene, RerunOptions::default_for(20)).unwrap();
        let views = blueprint_views(&storage);
        let mut want: Vec<(String, String, String)> = view_origins(&scene)
            .into_iter()
            .enumerate()
            .map(|(k, (name, origin))| {
                let class = if k == 0 { class } else { "TimeSeries" };
                (class.to_string(), name.to_string(), origin.to_string())
            })
            .collect();
        want.sort();
        assert_eq!(views, want, "{}", scene.name());
        assert_eq!(
            views.iter().filter(|v| v.0 == "TimeSeries").count(),
            series,
            "{}",
            scene.name()
        );
        // Every view's origin is somewhere the run logs to.
        match scene.dim() {
            2 => Simulation::<2>::new(&scene).unwrap().run(&mut obs).unwrap(),
            _ => Simulation::<3>::new(&scene).unwrap().run(&mut obs).unwrap(),
        };
        let paths: BTreeSet<String> = chunks(&storage, StoreKind::Recording)
            .iter()
            .map(|c| c.entity_path().to_string())
            .collect();
        for (_, _, origin) in &views {
            assert!(
                paths.iter().any(|p| p.starts_with(origin.as_str())),
                "{}: nothing logged under {origin}; have {paths:?}",
                scene.name()
            );
        }
        // What only the curve controller has is logged only for it.
        let curve = scene.controller_kind().is_curve();
        for only_curve in [
            "/swarm/curve",
            "/swarm/formation",
            "/swarm/desired",
            "/metrics/ranks",
            "/metrics/distance",
        ] {
            assert_eq!(
                paths.iter().any(|p| p.starts_with(only_curve)),
                curve,
                "{}: {only_curve}; have {paths:?}",
                scene.name()
            );
        }
        assert!(
            paths.contains("/swarm/robots") && paths.iter().any(|p| p.starts_with("/swarm/hulls"))
        );
    }
}

#[test]
fn group_names_are_one_path_part_and_too_many_groups_are_refused() {
    // A `/` in a group name stays in the name: the path has three parts, not four.
    let path = named_path(&["swarm", "hulls"], "north/east");
    assert_eq!(path.len(), 3, "{path}");
    assert_eq!(path.last().unwrap().unescaped_str(), "north/east");
    assert_ne!(path, named_path(&["swarm", "hulls", "north"], "east"));

    // One group more than Rerun's 16-bit class ids: exit 2 naming `groups`, no file written.
    let dir = std::env::temp_dir().join(format!("swarmseg-rrd-groups-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("many.toml");
    let sizes = vec!["1"; MAX_GROUPS + 1].join(",");
    std::fs::write(
        &scene,
        format!(
            "name = \"many\"\ndim = 2\nseed = 1\nsteps = 1\ndt = 0.01\n\
             [curve]\nkind = \"line\"\n[groups]\nsizes = [{sizes}]\n\
             [topology]\nkind = \"path\"\n\
             [init]\nkind = \"uniform\"\ncenter = [0.0, 0.0]\nhalf_extent = [60.0, 60.0]\n"
        ),
    )
    .unwrap();
    let rrd = dir.join("many.rrd");
    let (code, _, err) = common::cli(&[
        "run",
        scene.to_str().unwrap(),
        "--rerun",
        "save",
        rrd.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("`groups`") && err.contains("65537"), "{err}");
    assert!(!rrd.exists(), "nothing half-written");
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
    let (mut obs, _storage) =
        RerunObserver::memory(&scene, RerunOptions::default_for(300)).unwrap();
    let mut a = Simulation::<2>::new(&scene).unwrap().run(&mut obs).unwrap();
    let mut b = run_scene(&scene).unwrap();
    a.wall_s = 0.0;
    b.wall_s = 0.0;
    assert_eq!(a, b);
}
