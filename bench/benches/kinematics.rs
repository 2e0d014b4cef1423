//! Criterion benches of every case of `kinegen_bench::cases` (the same sweeps as the
//! `kinegen-bench` table): one group per function, one bench per method, each iteration a sweep
//! over R0's 360 circle poses (throughput in poses); groups `r1j`, `r1jh`, `r1k`, `r1fwd` and
//! `r1modes` do the same for R1 (task "pose") over its 360 poses. Groups `limits-FUNCTION`
//! (`limits-rated`, `limits-preloaded`, …; benches `r0`, `r2`, `p5`) time the ratings cells and
//! `lp-r0`, `lp-p5` the preload solvers (benches `kinegen`, `microlp`, `clarabel`,
//! `clarabel-tight`); one of their iterations is 8 calls at one pose (1 for P5's
//! `stiffest-min`, about 0.1 s), throughput in calls.
//!
//! `cargo bench -p kinegen-bench` runs them all (about a minute); for a quick look
//! `cargo bench -p kinegen-bench -- --quick ^jh/`, or narrow with a filter such as `^j/gen`.

use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use kinegen_bench::cases::{cases, r1_cases, Inputs, R1_FUNCTIONS};
use kinegen_bench::limits::{limits_cases, solver_cases, Bench, LimitsFunction};
use kinegen_bench::Function;

fn sweeps(c: &mut Criterion) {
    let inputs = Inputs::new();
    let all = cases();
    for function in Function::ALL {
        let mut group = c.benchmark_group(function.name());
        group.throughput(Throughput::Elements(inputs.evaluations() as u64));
        for case in all.iter().filter(|c| c.function == function) {
            group.bench_function(case.method.name(), |b| b.iter(|| (case.sweep)(&inputs)));
        }
        group.finish();
    }
    let r1 = r1_cases();
    for function in R1_FUNCTIONS {
        let mut group = c.benchmark_group(format!("r1{}", function.name()));
        group.throughput(Throughput::Elements(inputs.r1_poses.len() as u64));
        for case in r1.iter().filter(|c| c.function == function) {
            group.bench_function(case.method.name(), |b| b.iter(|| (case.sweep)(&inputs)));
        }
        group.finish();
    }
    let lim = limits_cases();
    for function in LimitsFunction::ALL {
        let mut group = c.benchmark_group(format!("limits-{}", function.name()));
        for case in lim.iter().filter(|c| c.function == function) {
            group.throughput(Throughput::Elements(case.calls as u64));
            group.bench_function(case.robot.name(), |b| b.iter(|| (case.sweep)(&inputs)));
        }
        group.finish();
    }
    let solvers = solver_cases();
    for robot in [Bench::R0, Bench::P5] {
        let mut group = c.benchmark_group(format!("lp-{}", robot.name()));
        group.throughput(Throughput::Elements(kinegen_bench::limits::CALLS as u64));
        for case in solvers.iter().filter(|c| c.robot == robot) {
            group.bench_function(case.solver.name(), |b| b.iter(|| (case.sweep)(&inputs)));
        }
        group.finish();
    }
}

criterion_group! {
    name = benches;
    // Modest: the machine is shared, and the `kinegen-bench` table is the comparison of record.
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(30);
    targets = sweeps
}
criterion_main!(benches);
