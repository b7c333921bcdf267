//! The README's two set-up commands are the ones the project runs: the test command is the one
//! `.ci/run` runs, and the main command names a scene that exists and a subcommand that works.

use crate::common;

/// The commands of the README's "The two commands" block: (main job, test command).
fn readme_commands() -> (String, String) {
    let readme = std::fs::read_to_string(common::root().join("README.md")).unwrap();
    let section = readme
        .split("## The two commands")
        .nth(1)
        .expect("README has a section \"The two commands\"");
    let block = section
        .split("```")
        .nth(1)
        .expect("with a code block")
        .lines()
        .skip(1) // the fence's language tag
        .map(|l| l.split('#').next().unwrap().trim().to_string())
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>();
    assert_eq!(block.len(), 2, "two commands: {block:?}");
    (block[0].clone(), block[1].clone())
}

#[test]
fn ci_runs_the_readme_test_command() {
    let (_, test) = readme_commands();
    let ci = std::fs::read_to_string(common::root().join(".ci/run")).unwrap();
    assert!(
        ci.lines().any(|l| l.trim() == test),
        ".ci/run must run the README's test command `{test}` as one line"
    );
}

#[test]
fn the_main_command_runs_the_default_scene() {
    let (main, _) = readme_commands();
    let args = main
        .split_once(" -- ")
        .map(|(_, a)| a)
        .expect("a cargo run command with arguments");
    let args: Vec<&str> = args.split_whitespace().chain(["--steps", "50"]).collect();
    let (code, out, err) = common::cli(&args);
    assert_eq!(code, 0, "{main}: {err}");
    assert!(out.contains("curve-a"), "{out}");
}

#[test]
fn the_example_summary_is_what_the_default_run_prints() {
    let readme = std::fs::read_to_string(common::root().join("README.md")).unwrap();
    let example = readme
        .split("ends with a summary")
        .nth(1)
        .and_then(|rest| rest.split("```").nth(1))
        .expect("an example summary block");
    let (code, out, err) = common::cli(&["run"]);
    assert_eq!(code, 0, "{err}");
    let printed: Vec<&str> = out
        .lines()
        .filter(|l| !l.starts_with("wall time"))
        .collect();
    let shown: Vec<&str> = example.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(
        shown, printed,
        "README's example summary drifted from the code"
    );
}

/// The README's field lists are the schema the code writes: the JSON summary's fields (docs/semantics.md §6
/// order) and the columns of `series.csv`.
#[test]
fn the_field_lists_are_the_code_s() {
    let readme = std::fs::read_to_string(common::root().join("README.md")).unwrap();
    let json = readme
        .split("`--json` prints one object (docs/semantics.md §6): ")
        .nth(1)
        .and_then(|rest| rest.split(". The same scene").next())
        .expect("the README lists the JSON fields");
    // The names are the code spans (odd pieces between backticks), comma-separated.
    let listed: Vec<&str> = json
        .split('`')
        .skip(1)
        .step_by(2)
        .flat_map(|span| span.split(','))
        .map(str::trim)
        .collect();
    let (code, out, err) = common::cli(&["run", "--steps", "5", "--json"]);
    assert_eq!(code, 0, "{err}");
    let printed: Vec<String> = out
        .lines()
        .filter_map(|l| l.trim().strip_prefix('"'))
        .filter_map(|l| l.split('"').next())
        .map(str::to_string)
        .collect();
    assert_eq!(listed, printed, "README's JSON field list");
    let series = readme
        .split("`series.csv` (per run, per recorded step:\n`")
        .nth(1)
        .and_then(|rest| rest.split('`').next())
        .expect("the README lists series.csv's columns");
    let written = swarmseg::swarmseg_study::table::rows_text(&[
        swarmseg::swarmseg_study::table::SeriesRow::default(),
    ]);
    assert_eq!(
        series.replace(' ', ""),
        written.lines().next().unwrap(),
        "README's series.csv columns"
    );
}
