//! Every input path around the scene parser, one test per case found by hand or by the fuzzers
//! (issue 15): sweep files, `sweep-merge` inputs, huge scenes, `check`'s memory estimate. Each
//! case must end in exit 2 with the file, key or line named, no panic and nothing written.

use crate::common;

use std::path::{Path, PathBuf};
use std::time::Instant;

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("swarmseg-bad-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// [`common::sweep_refused`] in a fresh folder of its own.
fn sweep_refused(name: &str, body: &str, needles: &[&str]) {
    common::sweep_refused(&temp(name), body, needles);
}

#[test]
fn sweep_that_sets_groups_beside_a_draw_table_is_refused_not_a_panic() {
    // Was a panic ("groups table", exit 101).
    let draw = "[draw]\ngroups = [1, 3]\nsizes = [1, 3]\n";
    sweep_refused(
        "set-groups",
        &format!("runs = 2\n[set]\ngroups = 1\n{draw}"),
        &["groups", "[draw]"],
    );
    sweep_refused(
        "set-groups-sizes",
        &format!("runs = 2\n[set]\n\"groups.sizes\" = [1, 2]\n{draw}"),
        &["groups.sizes", "[draw]"],
    );
    sweep_refused(
        "vary-groups",
        &format!("runs = 2\n[vary]\n\"groups.names\" = [[\"a\"]]\n{draw}"),
        &["groups.names", "[draw]"],
    );
    sweep_refused(
        "case-groups",
        &format!(
            "runs = 2\n{draw}[[cases]]\nlabel = \"two\"\nset = {{ \"groups.sizes\" = [2] }}\n"
        ),
        &["groups.sizes", "[draw]"],
    );
}

#[test]
fn sweep_draw_bounds_are_checked_before_anything_is_allocated() {
    // Unchecked, `n*(n-1)` overflowed and every draw allocated its size.
    sweep_refused(
        "draw-huge",
        "runs = 2\n[draw]\ngroups = [1, 3]\nsizes = [1, 9223372036854775807]\n",
        &["draw.sizes"],
    );
    sweep_refused(
        "draw-negative",
        "runs = 2\n[draw]\ngroups = [-4, 3]\nsizes = [1, 3]\n",
        &["draw.groups"],
    );
    sweep_refused("runs-huge", "runs = 1000000000\n", &["runs", "1000000000"]);
}

#[test]
fn complete_topology_of_100000_robots_is_refused_up_front_with_the_edge_count() {
    // Was: `check` allocated all 24 GB and was killed by the kernel after 77 s.
    let dir = temp("complete");
    let scene = dir.join("complete.toml");
    std::fs::write(
        &scene,
        "name = \"complete\"\ndim = 2\nseed = 1\nsteps = 10\ndt = 0.01\n\
         [curve]\nkind = \"line\"\n[groups]\nsizes = [50000, 50000]\n\
         [topology]\nkind = \"complete\"\n\
         [init]\nkind = \"uniform\"\ncenter = [0.0, 0.0]\nhalf_extent = [200.0, 200.0]\n",
    )
    .unwrap();
    let started = Instant::now();
    let (code, out, err) = common::cli(&["check", scene.to_str().unwrap()]);
    assert_eq!(code, 2, "{out}{err}");
    assert!(
        err.contains("topology.kind") && err.contains("4999950000"),
        "names the key and the number of edges: {err}"
    );
    // Not a timing assertion on speed, a bound on "it did not build the graph first": the
    // graph itself takes minutes.
    assert!(started.elapsed().as_secs() < 60);
}

#[test]
fn check_prints_the_estimated_memory_of_a_run() {
    let scene = common::root().join("scenes/curve-c.toml");
    let (code, out, err) = common::cli(&["check", scene.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("memory"),
        "check should estimate memory: {out}"
    );
}

/// A real two-shard sweep (tiny), for the merge cases to edit.
fn shards(name: &str) -> (PathBuf, PathBuf, PathBuf) {
    let dir = temp(name);
    let spec = dir.join("sweep.toml");
    let base = common::root().join("scenes/curve-a.toml");
    std::fs::write(
        &spec,
        format!(
            "base = {:?}\nruns = 4\nseed = 3\nsteps = 60\nrecord_every = 20\n",
            base.to_str().unwrap()
        ),
    )
    .unwrap();
    let (a, b) = (dir.join("a"), dir.join("b"));
    for (shard, out) in [("1/2", &a), ("2/2", &b)] {
        let (code, _, err) = common::cli(&[
            "sweep",
            spec.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--shard",
            shard,
        ]);
        assert_eq!(code, 0, "{err}");
    }
    (dir, a, b)
}

/// `sweep-merge a b --out merged` refused, naming every needle; `merged` not written.
fn merge_refused(dir: &Path, a: &Path, b: &Path, needles: &[&str]) {
    let out = dir.join("merged");
    let _ = std::fs::remove_dir_all(&out);
    let (code, _, err) = common::cli(&[
        "sweep-merge",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    for needle in needles {
        assert!(err.contains(needle), "should name {needle:?}: {err}");
    }
    assert!(!out.exists(), "nothing half-written: {err}");
}

fn edit(path: &Path, f: impl FnOnce(String) -> String) {
    let text = std::fs::read_to_string(path).unwrap();
    std::fs::write(path, f(text)).unwrap();
}

#[test]
fn merge_of_a_truncated_series_line_names_the_file_and_line() {
    // Was: passed `sweep-merge` and panicked in the aggregation (`f[1..3]`).
    let (dir, a, b) = shards("truncated");
    let series = b.join("series.csv");
    edit(&series, |t| {
        let mut lines: Vec<&str> = t.lines().collect();
        let last = lines.pop().unwrap();
        let cut = &last[..last.len() / 2];
        format!("{}\n{cut}\n", lines.join("\n"))
    });
    let lines = std::fs::read_to_string(&series).unwrap().lines().count();
    merge_refused(&dir, &a, &b, &["series.csv", &format!("line {lines}")]);
}

#[test]
fn merge_of_non_finite_or_disordered_values_is_refused() {
    let (dir, a, b) = shards("nan");
    let runs = b.join("runs.csv");
    let good = std::fs::read_to_string(&runs).unwrap();
    // A NaN in a summary field.
    edit(&runs, |t| {
        let mut lines: Vec<String> = t.lines().map(str::to_string).collect();
        let fields: Vec<&str> = lines[1].split(',').collect();
        let mut fields: Vec<String> = fields.iter().map(|s| s.to_string()).collect();
        let last = fields.len() - 1;
        fields[last] = "NaN".into();
        lines[1] = fields.join(",");
        lines.join("\n") + "\n"
    });
    merge_refused(&dir, &a, &b, &["runs.csv", "line 2"]);
    std::fs::write(&runs, good).unwrap();
    // Steps that go backwards within a run in series.csv.
    let series = a.join("series.csv");
    edit(&series, |t| {
        let mut lines: Vec<&str> = t.lines().collect();
        lines.swap(1, 2);
        lines.join("\n") + "\n"
    });
    merge_refused(&dir, &a, &b, &["series.csv", "line 3"]);
}

#[test]
fn merge_of_an_edited_manifest_is_refused_without_a_huge_allocation() {
    let (dir, a, b) = shards("manifest");
    let manifest = b.join("manifest.json");
    let good = std::fs::read_to_string(&manifest).unwrap();
    // total_runs far beyond any sweep: refused before anything is sized by it.
    edit(&manifest, |t| {
        t.replace("\"total_runs\": 4", "\"total_runs\": 1000000000000000")
            .replace("\"total_runs\":4", "\"total_runs\":1000000000000000")
    });
    assert_ne!(std::fs::read_to_string(&manifest).unwrap(), good, "edited");
    merge_refused(&dir, &a, &b, &["manifest.json", "total_runs"]);
    // Another sweep's shard.
    edit(&manifest, |_| {
        good.replace("\"fingerprint\": \"", "\"fingerprint\": \"0")
    });
    merge_refused(&dir, &a, &b, &["different sweep", "fingerprint"]);
    // Not JSON at all.
    std::fs::write(&manifest, "{\"total_runs\": ").unwrap();
    merge_refused(&dir, &a, &b, &["manifest.json"]);
    // A shard missing: the count and the first missing run.
    std::fs::write(&manifest, &good).unwrap();
    let out = dir.join("merged");
    let (code, _, err) = common::cli(&[
        "sweep-merge",
        a.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("2 of 4 runs are missing"), "{err}");
    assert!(!out.exists());
}
