// Shared by the criterion benches: which sizes, workloads and methods to run and how long to
// sample them.
#![allow(dead_code)]
use criterion::measurement::WallTime;
use criterion::BenchmarkGroup;
use std::time::Duration;

/// The sizes to run: `SWARMSEG_BENCH_SIZES` (comma-separated) or `default`.
pub fn sizes(default: &[usize]) -> Vec<usize> {
    match std::env::var("SWARMSEG_BENCH_SIZES") {
        Ok(list) => list
            .split(',')
            .map(|s| {
                s.trim()
                    .parse()
                    .unwrap_or_else(|_| panic!("SWARMSEG_BENCH_SIZES: {s:?} is not a size"))
            })
            .collect(),
        Err(_) => default.to_vec(),
    }
}

/// Fewer, longer samples for the big sizes (a query of 10⁶ robots takes about a second).
pub fn configure(group: &mut BenchmarkGroup<'_, WallTime>, n: usize) {
    if n >= 100_000 {
        group.sample_size(10);
        group.warm_up_time(Duration::from_millis(500));
        group.measurement_time(Duration::from_secs(4));
    } else {
        group.sample_size(20);
        group.warm_up_time(Duration::from_millis(500));
        group.measurement_time(Duration::from_secs(2));
    }
}

fn list(var: &str) -> Option<Vec<String>> {
    std::env::var(var)
        .ok()
        .map(|l| l.split(',').map(|s| s.trim().to_string()).collect())
}

/// The workloads to run: `SWARMSEG_BENCH_SHAPES` (names) or all.
pub fn shapes() -> Vec<swarmseg::swarmseg_bench::Shape> {
    use swarmseg::swarmseg_bench::Shape;
    match list("SWARMSEG_BENCH_SHAPES") {
        Some(names) => names
            .iter()
            .map(|n| {
                Shape::ALL
                    .into_iter()
                    .find(|s| s.name() == n)
                    .unwrap_or_else(|| panic!("SWARMSEG_BENCH_SHAPES: no workload {n:?}"))
            })
            .collect(),
        None => Shape::ALL.to_vec(),
    }
}

/// The methods to run: `SWARMSEG_BENCH_METHODS` (names) or all.
pub fn methods() -> Vec<swarmseg::swarmseg_bench::Method> {
    use swarmseg::swarmseg_bench::Method;
    match list("SWARMSEG_BENCH_METHODS") {
        Some(names) => names
            .iter()
            .map(|n| {
                Method::from_name(n)
                    .unwrap_or_else(|| panic!("SWARMSEG_BENCH_METHODS: no method {n:?}"))
            })
            .collect(),
        None => Method::ALL.to_vec(),
    }
}
