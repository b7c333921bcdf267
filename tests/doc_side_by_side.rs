//! docs/benchmarks.md's readings of two builds timed side by side, held to their data: the
//! binaries alternated three times a dimension, one `--csv` file a run, checked in under
//! docs/benchmarks/quick/<change>/ as `before-Dd-K.csv` and `after-Dd-K.csv` (K = 1, 2, 3).

use crate::claims;
use crate::doc_benchmarks::mean_at;

use claims::*;

/// One change's side-by-side runs (docs/benchmarks/quick/`dir`/).
struct SideBySide {
    dir: &'static str,
}

impl SideBySide {
    /// The three runs of `build` (`before` or `after`) in dimension `d` (`2d`, `3d`).
    fn runs(&self, build: &str, d: &str) -> Vec<Vec<Row>> {
        (1..=3)
            .map(|k| rows(self.dir, &format!("{build}-{d}-{k}.csv")))
            .collect()
    }

    /// After over before, alternation by alternation, of `method`'s mean at `n` robots.
    fn ratios(&self, d: &str, n: &str, method: &str) -> Vec<f64> {
        let at = |r: &[Row]| mean_at(r, n, method).expect("timed in every run");
        self.runs("after", d)
            .iter()
            .zip(self.runs("before", d))
            .map(|(a, b)| at(a) / at(&b))
            .collect()
    }

    /// The same ratios in both dimensions.
    fn both(&self, n: &str, method: &str) -> Vec<f64> {
        ["2d", "3d"]
            .iter()
            .flat_map(|d| self.ratios(d, n, method))
            .collect()
    }

    /// The share line at 10⁴, run by run, as `lo–hi`: before and after in 2D, then in 3D.
    fn shares(&self) -> [String; 4] {
        let at_10k = |r: &Vec<Row>| {
            num(
                select(r, &[("method", "rapier-step"), ("n", "10000")])[0],
                "share",
            )
        };
        let of = |build: &str, d: &str| span(self.runs(build, d).iter().map(at_10k), d2);
        [
            of("before", "2d"),
            of("after", "2d"),
            of("before", "3d"),
            of("after", "3d"),
        ]
    }
}

/// `lo–hi×` of ratios.
fn x(v: Vec<f64>) -> String {
    format!("{}×", span(v, d2))
}

/// The run loop on rayon's pool (commit bbda0d9) against the build before it (9446090)
/// (docs/benchmarks/quick/workers/); and the threads' threshold, from 1,000 robots against
/// from 20,000 (`threshold-from-T-2d-k.csv`, two alternations).
#[test]
fn the_pool_change_is_its_side_by_side_runs() {
    let runs = SideBySide {
        dir: "benchmarks/quick/workers",
    };
    let mut at_1000 = runs.both("1000", "ideal-step");
    at_1000.extend(runs.both("1000", "rapier-step"));
    let threshold = |method: &str, sizes: &[&str]| -> String {
        let ratios = (1..=2).flat_map(|k| {
            let file = |from: u32| rows(runs.dir, &format!("threshold-from-{from}-2d-{k}.csv"));
            let (on, off) = (file(1000), file(20000));
            sizes
                .iter()
                .map(|n| mean_at(&on, n, method).unwrap() / mean_at(&off, n, method).unwrap())
                .collect::<Vec<_>>()
        });
        x(ratios.collect())
    };
    let (small, large) = (["1000", "2000"], ["5000", "10000"]);
    let [b2, a2, b3, a3] = runs.shares();
    says(
        "benchmarks.md",
        &[format!(
            "with the threads the ideal step took {} its time at 1,000 and 2,000 robots and {} at \
             5,000 and 10⁴, the rapier step {} and {}",
            threshold("ideal-step", &small),
            threshold("ideal-step", &large),
            threshold("rapier-step", &small),
            threshold("rapier-step", &large)
        )],
    );
    says(
        "benchmarks.md",
        &[
            format!(
                "at 10⁴ the ideal step took {} its time before in 2D and {} in 3D",
                x(runs.ratios("2d", "10000", "ideal-step")),
                x(runs.ratios("3d", "10000", "ideal-step"))
            ),
            format!(
                "the whole rapier step {} (2D) and {} (3D), against {} at 10³, where no \
                 code a step runs changed",
                x(runs.ratios("2d", "10000", "rapier-step")),
                x(runs.ratios("3d", "10000", "rapier-step")),
                x(at_1000)
            ),
            format!("our share at 10⁴ went from {b2} to {a2} in 2D and from {b3} to {a3} in 3D"),
        ],
    );
}

/// The rapier backend's per-body loops on the threads (commit 3d3a0e4, taken out again)
/// against the build before (bbda0d9) (docs/benchmarks/quick/bookkeeping/): the share did
/// not move, nor the crowd beyond what 10³ moved with no code changed.
#[test]
fn the_threaded_bookkeeping_is_its_side_by_side_runs() {
    let runs = SideBySide {
        dir: "benchmarks/quick/bookkeeping",
    };
    let [b2, a2, b3, a3] = runs.shares();
    says(
        "benchmarks.md",
        &[
            format!(
                "our share at 10⁴ read {b2} before and {a2} after in 2D, {b3} before and {a3} \
                 after in 3D"
            ),
            format!(
                "the crowd's step at 10⁴ took {} its time before in 2D and {} in 3D, against {} \
                 at 10³, where the loops stayed in order",
                x(runs.ratios("2d", "10000", "rapier-crowd-step")),
                x(runs.ratios("3d", "10000", "rapier-crowd-step")),
                x(runs.both("1000", "rapier-crowd-step"))
            ),
        ],
    );
}
