//! `swarmseg sweep`: reproducible outputs, shards that merge into the unsharded output, the
//! paper's setting segregates every run, and bad sweep files are rejected with the path named.

use crate::common;

use std::path::{Path, PathBuf};

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("swarmseg-sweep-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write_sweep(dir: &Path, body: &str) -> PathBuf {
    let p = dir.join("sweep.toml");
    let base = common::root().join("scenes/curve-a.toml");
    std::fs::write(&p, format!("base = {:?}\n{body}", base.to_str().unwrap())).unwrap();
    p
}

const SMALL: &str = "runs = 3\nseed = 5\nsteps = 1500\n[draw]\ngroups = [1, 3]\nsizes = [1, 3]\n[vary]\n\"curve.kind\" = [\"line\", \"sqrt-spiral\"]\n";

fn sweep(spec: &Path, out: &Path, extra: &[&str]) {
    let mut args = vec![
        "sweep",
        spec.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let (code, _, err) = common::cli(&args);
    assert_eq!(code, 0, "{err}");
}

fn read(dir: &Path, name: &str) -> Vec<u8> {
    std::fs::read(dir.join(name)).unwrap_or_else(|e| panic!("{}: {e}", dir.join(name).display()))
}

const FILES: [&str; 6] = [
    "runs.csv",
    "series.csv",
    "steps.csv",
    "summary.md",
    "manifest.json",
    "fig.png",
];

#[test]
fn same_sweep_twice_is_byte_identical_and_shards_merge_to_it() {
    let dir = temp("repro");
    let spec = write_sweep(&dir, SMALL);
    let (a, b) = (dir.join("a"), dir.join("b"));
    sweep(&spec, &a, &[]);
    sweep(&spec, &b, &[]);
    for f in FILES {
        assert_eq!(
            read(&a, f),
            read(&b, f),
            "{f} differs between two identical sweeps"
        );
    }
    let runs = String::from_utf8(read(&a, "runs.csv")).unwrap();
    assert_eq!(runs.lines().count(), 1 + 6, "header + 2 cells × 3 runs");
    // The one file that differs from run to run: the sweep's wall time, with what it timed.
    let time = String::from_utf8(read(&a, "time.csv")).unwrap();
    let lines: Vec<&str> = time.lines().collect();
    assert_eq!(lines[0], "runs,sweep_runs,shard,seconds,threads", "{time}");
    let row: Vec<&str> = lines[1].split(',').collect();
    assert_eq!((row[0], row[1], row[2]), ("6", "6", "all"), "{time}");
    let seconds: f64 = row[3].parse().unwrap();
    assert!(seconds > 0.0 && seconds < 600.0, "{time}");
    assert!(row[4].parse::<usize>().unwrap() >= 1, "{time}");
    assert_eq!(lines.len(), 2, "{time}");
    let shards: Vec<PathBuf> = (1..=3).map(|k| dir.join(format!("shard{k}"))).collect();
    for (k, s) in shards.iter().enumerate() {
        sweep(&spec, s, &["--shard", &format!("{}/3", k + 1)]);
        let time = String::from_utf8(read(s, "time.csv")).unwrap();
        let shard = format!("2,6,{}/3,", k + 1);
        assert!(time.lines().nth(1).unwrap().starts_with(&shard), "{time}");
    }
    let merged = dir.join("merged");
    let mut args = vec!["sweep-merge"];
    let names: Vec<String> = shards
        .iter()
        .rev()
        .map(|s| s.to_str().unwrap().to_string())
        .collect();
    args.extend(names.iter().map(String::as_str));
    args.extend(["--out", merged.to_str().unwrap()]);
    let (code, _, err) = common::cli(&args);
    assert_eq!(code, 0, "{err}");
    for f in FILES {
        assert_eq!(
            read(&a, f),
            read(&merged, f),
            "merged {f} differs from the unsharded one"
        );
    }
    assert!(
        !merged.join("time.csv").exists(),
        "the merge ran nothing to time"
    );
    // An incomplete merge is refused.
    let (code, _, err) = common::cli(&[
        "sweep-merge",
        shards[0].to_str().unwrap(),
        "--out",
        dir.join("partial").to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("missing"), "{err}");
}

#[test]
fn paper_setting_segregates_every_run_on_ideal() {
    let dir = temp("paper");
    let spec = write_sweep(
        &dir,
        "runs = 6\nseed = 11\nsteps = 20000\n[draw]\ngroups = [1, 4]\nsizes = [1, 4]\n",
    );
    let out = dir.join("out");
    sweep(&spec, &out, &[]);
    let md = String::from_utf8(read(&out, "summary.md")).unwrap();
    let row = md
        .lines()
        .find(|l| l.starts_with("| all "))
        .expect("one cell");
    let cols: Vec<&str> = row.split('|').map(str::trim).collect();
    assert_eq!(cols[2], "6");
    assert!(cols[3].starts_with("1.00 ["), "fraction segregated: {md}");
}

#[test]
fn bad_sweep_files_name_the_path() {
    let dir = temp("bad");
    let cases = [
        (
            "runs = 2\n[vary]\n\"robot.max_forc\" = [0.5]\n",
            "robot.max_forc",
        ),
        (
            "runs = 2\n[vary]\n\"robot.max_force\" = []\n",
            "robot.max_force",
        ),
        ("runs = 0\n", "runs"),
        ("runs = 2\n[draw]\ngroups = [3, 1]\n", "draw.groups"),
        ("runs = 2\nrepeat = 3\n", "repeat"),
    ];
    for (body, needle) in cases {
        common::sweep_refused(&dir, body, &[needle]);
    }
    let (code, _, err) = common::cli(&["sweep", "x.toml", "--shard", "4/3"]);
    assert_eq!(code, 2);
    assert!(err.contains("K ≤ N"), "{err}");
}

#[test]
fn vary_grid_applies_values() {
    let dir = temp("grid");
    let spec = write_sweep(&dir, "runs = 1\nsteps = 200\n[vary]\n\"robot.max_force\" = [0.5, 2.0]\nbackend = [\"ideal\", \"rapier\"]\n");
    let out = dir.join("out");
    sweep(&spec, &out, &[]);
    let runs = String::from_utf8(read(&out, "runs.csv")).unwrap();
    let lines: Vec<&str> = runs.lines().collect();
    assert_eq!(lines.len(), 5);
    assert!(
        lines[0].starts_with("run,cell,seed,backend,robot.max_force,"),
        "{}",
        lines[0]
    );
    // max_applied never exceeds the grid's max_force.
    let header: Vec<&str> = lines[0].split(',').collect();
    let col = header.iter().position(|h| *h == "max_applied").unwrap();
    for l in &lines[1..] {
        // The quoted cell label holds one comma: naive splitting shifts later fields by one.
        let fields: Vec<&str> = l.split(',').collect();
        let shift = fields.len() - header.len();
        let limit: f64 = fields[4 + shift].parse().unwrap();
        let applied: f64 = fields[col + shift].parse().unwrap();
        assert!(applied <= limit * (1.0 + 1e-6), "{l}");
    }
}

#[test]
fn a_case_with_another_number_of_groups_drops_the_base_s_names_and_colours() {
    // curve-a.toml names its 3 groups (red, green, blue): a case with 4 groups gets the
    // default names and colours, one that keeps 3 keeps them, and a case that sets its own
    // names keeps those.
    let dir = temp("regroup");
    let spec = write_sweep(
        &dir,
        "runs = 1\nsteps = 50\n[[cases]]\nlabel = \"three\"\n[[cases]]\nlabel = \"four\"\nset = { \"groups.sizes\" = [3, 3, 3, 3] }\n[[cases]]\nlabel = \"named\"\nset = { \"groups.sizes\" = [3, 3], \"groups.names\" = [\"a\", \"b\"] }\n",
    );
    let plan = swarmseg::swarmseg_study::Sweep::load(&spec).unwrap();
    let names: Vec<Vec<String>> = plan
        .runs
        .iter()
        .map(|r| r.scene.groups().iter().map(|g| g.name.clone()).collect())
        .collect();
    assert_eq!(names[0], ["red", "green", "blue"]);
    assert_eq!(names[1].len(), 4);
    assert!(!names[1].contains(&"red".to_string()), "{names:?}");
    assert_eq!(names[2], ["a", "b"]);
}
