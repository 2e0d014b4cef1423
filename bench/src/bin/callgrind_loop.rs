//! `callgrind_loop FUNCTION[:METHOD] REPS`: runs the 360-pose sweep of one function REPS times,
//! for instruction counts under `valgrind --tool=callgrind`.
//!
//! FUNCTION is `ik`, `j`, `jh`, `k`, `minmax`, `fwd`, `modes`, or `none` (the loop with no call,
//! to subtract) for R0; `r1j`, `r1jh`, `r1k`, `r1fwd`, `r1modes` or `r1none` for R1 (task
//! "pose", its own 360 poses). METHOD is `gen` (the default), `x4`, `batch`, `entries`, `loop`, `wf`,
//! `wfloop`, `dual`, `cd`, `hand` or `fused` (R1: `gen`, `x4`, and `cd` for `r1jh`; `modes` only
//! `gen`).
//! Instructions per evaluation = (Ir(FUNCTION) − Ir(none)) / (360 · REPS); for `x4` subtract
//! `none:x4`, for R1 `r1none` (`r1none:x4`). See the crate's README for the commands.

use std::process::ExitCode;

use kinegen_bench::cases::{self, Function, Inputs, Method};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = || {
        eprintln!(
            "usage: callgrind_loop FUNCTION[:METHOD] REPS\n  FUNCTION: ik j jh k minmax fwd \
             modes none (R0) | r1j r1jh r1k r1fwd r1modes r1none (R1)\n  METHOD: gen x4 batch entries loop wf \
             wfloop dual cd hand fused"
        );
        ExitCode::FAILURE
    };
    let [which, reps] = args.as_slice() else { return usage() };
    let Ok(reps) = reps.parse::<u64>() else { return usage() };
    let (function, method) = which.split_once(':').unwrap_or((which, "gen"));
    let Some(method) = Method::from_name(method) else { return usage() };
    let (r1, function) = match function.strip_prefix("r1") {
        Some(rest) => (true, rest),
        None => (false, function),
    };
    let sweep = if function == "none" {
        if r1 {
            cases::r1_overhead(method)
        } else {
            cases::overhead(method)
        }
    } else {
        let Some(function) = Function::from_name(function) else { return usage() };
        let case =
            if r1 { cases::find_r1(function, method) } else { cases::find(function, method) };
        match case {
            Some(case) => case.sweep,
            None => {
                let prefix = if r1 { "r1" } else { "" };
                eprintln!("no `{}` variant of `{prefix}{}`", method.name(), function.name());
                return ExitCode::FAILURE;
            }
        }
    };
    let inputs = Inputs::new();
    for _ in 0..reps {
        sweep(std::hint::black_box(&inputs));
    }
    ExitCode::SUCCESS
}
