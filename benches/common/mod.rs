// Shared by the criterion benches: which sizes to run and how long to sample them.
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
