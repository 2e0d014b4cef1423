//! The timing harness: every case calibrated to a sample time, then sampled round-robin (so a
//! noisy neighbour on the machine slows all cases alike instead of one), median per case.

use std::time::{Duration, Instant};

use crate::cases::{Case, Inputs};

/// How long and how often to sample.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Options {
    /// The target duration of one sample (a whole number of sweeps).
    pub sample_time: Duration,
    /// Samples per case; the report gives their median.
    pub samples: usize,
}

impl Default for Options {
    /// 2 ms samples, 51 of them: about eight seconds for all the tables. Short samples, many of
    /// them, round-robin: a time slice lost to another process spoils a few samples, which the
    /// median ignores, instead of one case's whole measurement.
    fn default() -> Self {
        Options { sample_time: Duration::from_millis(2), samples: 51 }
    }
}

impl Options {
    /// Tiny samples for tests and smoke runs (the numbers are noisy).
    pub fn quick() -> Self {
        Options { sample_time: Duration::from_micros(200), samples: 3 }
    }
}

/// The time a case slower than the sample time is sampled for, at most (but see
/// [`MIN_SAMPLES`]).
pub const SLOW_BUDGET: Duration = Duration::from_millis(500);

/// The fewest samples of any case (fewer only if [`Options::samples`] asks for fewer).
pub const MIN_SAMPLES: usize = 5;

/// The measured time of one case.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Measurement {
    /// The median over the samples, ns per evaluation (per pose).
    pub median_ns: f64,
    /// The fastest sample, ns per evaluation.
    pub min_ns: f64,
    /// Sweeps per sample.
    pub sweeps: u64,
    /// Samples taken: [`Options::samples`], fewer for a slow case ([`SLOW_BUDGET`]).
    pub samples: usize,
}

/// One timed sweep: a function of the inputs and how many evaluations one call of it makes (the
/// divisor of its time).
#[derive(Copy, Clone, Debug)]
pub struct Sweep {
    /// The sweep.
    pub sweep: fn(&Inputs),
    /// Evaluations per sweep: 360 poses for the kinematics cases, a few calls at one pose for
    /// the ratings and preload cases ([`crate::limits`]).
    pub evaluations: usize,
}

fn time(sweep: fn(&Inputs), inputs: &Inputs, sweeps: u64) -> Duration {
    let start = Instant::now();
    for _ in 0..sweeps {
        sweep(inputs);
    }
    start.elapsed()
}

/// Times every case, in the order given.
pub fn measure(cases: &[Case], inputs: &Inputs, options: &Options) -> Vec<Measurement> {
    let sweeps: Vec<Sweep> = cases
        .iter()
        .map(|case| Sweep { sweep: case.sweep, evaluations: inputs.evaluations() })
        .collect();
    measure_sweeps(&sweeps, inputs, options)
}

/// Times every sweep, in the order given: each calibrated to the sample time, then all sampled
/// round-robin; ns per evaluation. A sweep longer than the sample time takes one sweep per
/// sample and only as many samples as fit in [`SLOW_BUDGET`] (at least [`MIN_SAMPLES`]).
pub fn measure_sweeps(cases: &[Sweep], inputs: &Inputs, options: &Options) -> Vec<Measurement> {
    // Per case: sweeps per sample, and the calibrated time of one sweep (s).
    let (sweeps, calibration): (Vec<u64>, Vec<f64>) = cases
        .iter()
        .map(|case| {
            // Warm up (caches, branch predictors, frequency), then size the sample.
            let mut n = 1u64;
            loop {
                let t = time(case.sweep, inputs, n);
                if t >= options.sample_time / 4 || n >= 1 << 30 {
                    let per = t.as_secs_f64() / n as f64;
                    let sweeps = (options.sample_time.as_secs_f64() / per).ceil() as u64;
                    break (sweeps.max(1), per);
                }
                n *= 2;
            }
        })
        .unzip();
    let samples = options.samples.max(1);
    // A case slower than the sample time (one sweep per sample) is sampled only until it has
    // spent SLOW_BUDGET, but at least MIN_SAMPLES times, so that one slow case cannot stretch
    // the run.
    let budget: Vec<usize> = sweeps
        .iter()
        .zip(&calibration)
        .map(|(&n, &per)| {
            let sample = per * n as f64;
            if sample <= options.sample_time.as_secs_f64() * 2.0 {
                samples
            } else {
                let fit = (SLOW_BUDGET.as_secs_f64() / sample).ceil() as usize;
                samples.min(fit.max(MIN_SAMPLES))
            }
        })
        .collect();
    let mut ns: Vec<Vec<f64>> = vec![Vec::with_capacity(samples); cases.len()];
    for round in 0..samples {
        for (i, case) in cases.iter().enumerate() {
            if round >= budget[i] {
                continue;
            }
            let t = time(case.sweep, inputs, sweeps[i]);
            ns[i].push(t.as_nanos() as f64 / (sweeps[i] as f64 * case.evaluations as f64));
        }
    }
    ns.into_iter()
        .zip(sweeps)
        .map(|(mut v, sweeps)| {
            v.sort_by(f64::total_cmp);
            let median = if v.len() % 2 == 1 {
                v[v.len() / 2]
            } else {
                0.5 * (v[v.len() / 2 - 1] + v[v.len() / 2])
            };
            Measurement { median_ns: median, min_ns: v[0], sweeps, samples: v.len() }
        })
        .collect()
}
