//! The floor that square roots and divisions alone put under R0's `J`, `J+H` and `K`.
//!
//! On current x86 cores one unit computes both, and its throughput is set per lane: a 256-bit
//! `vsqrtpd` takes about twice as long as a 128-bit one, which takes as long as a scalar
//! `sqrtsd`. So a function with `s` square roots and `d` divisions per pose cannot take less than
//! `s·t_sqrt + d·t_div` per pose, where `t` is the time per lane at the widest width used, with
//! every other instruction hidden behind them. [`measure`] times the instructions themselves on
//! this CPU (independent instructions back to back, so throughput, not latency), and the report
//! sets the floors beside the measured times: how far each function is from it says what is
//! left to gain by anything but fewer square roots and divisions.

use serde::Serialize;

/// The divider's throughput on this CPU, in ns per instruction, per width.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DividerTimes {
    /// `(lanes, ns)` of `sqrt`: 1 (`sqrtsd`), 2 (`sqrtpd` on 128 bits), 4 (`vsqrtpd` on 256 bits,
    /// where the CPU has AVX).
    pub sqrt: Vec<(usize, f64)>,
    /// `(lanes, ns)` of division, the same widths.
    pub div: Vec<(usize, f64)>,
}

impl DividerTimes {
    /// ns per lane of the widest width measured: `(sqrt, div)`.
    pub fn widest_per_lane(&self) -> (f64, f64) {
        let per_lane = |v: &[(usize, f64)]| v.last().map_or(f64::NAN, |&(l, ns)| ns / l as f64);
        (per_lane(&self.sqrt), per_lane(&self.div))
    }

    /// ns of one scalar instruction: `(sqrt, div)`.
    pub fn scalar(&self) -> (f64, f64) {
        let one = |v: &[(usize, f64)]| v.first().map_or(f64::NAN, |&(_, ns)| ns);
        (one(&self.sqrt), one(&self.div))
    }
}

/// One function's floor against its measured times.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FloorRow {
    /// The function (`J`, `J+H`, `K`).
    pub function: String,
    /// Square roots per pose in the generated code.
    pub sqrt: usize,
    /// Divisions per pose.
    pub div: usize,
    /// The floor with one lane per instruction (scalar code that packs nothing), ns per pose.
    pub one_lane_ns: f64,
    /// The floor at the widest width, every lane used, ns per pose.
    pub widest_ns: f64,
    /// The generated code over `f64`, ns per pose (from the timing table).
    pub scalar_ns: f64,
    /// `kinegen::batch`, ns per pose (from the timing table).
    pub batch_ns: f64,
    /// `kinegen::batch` by entry, ns per pose (from the timing table).
    pub by_entry_ns: f64,
}

/// The floor section of the report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FloorSection {
    /// The instruction times; `None` off x86-64.
    pub divider: Option<DividerTimes>,
    /// One row per function.
    pub rows: Vec<FloorRow>,
}

/// Times `sqrt` and division at each width this CPU has, best of `repeats` runs of `iterations`
/// blocks of eight independent instructions. `None` off x86-64.
pub fn measure(iterations: u64, repeats: usize) -> Option<DividerTimes> {
    imp::measure(iterations, repeats)
}

#[cfg(target_arch = "x86_64")]
mod imp {
    use std::arch::asm;
    use std::time::Instant;

    use super::DividerTimes;

    /// Best ns per instruction of `run(iterations)`, which executes `8 · iterations` of them.
    fn best(iterations: u64, repeats: usize, run: impl Fn(u64)) -> f64 {
        (0..repeats.max(1))
            .map(|_| {
                let start = Instant::now();
                run(iterations);
                start.elapsed().as_secs_f64() * 1e9 / (8 * iterations) as f64
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// `$n` times eight independent `$op dst, src` (`$op dst, src, src` with `, three`), each
    /// writing its own register of class `$class`, every one first loaded with `$input` (2.0 in
    /// each lane: a value that takes no fast path), so that none waits for another or for its
    /// previous value.
    macro_rules! eight {
        ($n:expr, $class:ident = $input:expr, $op:literal $(, $three:ident)?) => {{
            let input = $input;
            for _ in 0..$n {
                // SAFETY: arithmetic on registers the block allocates (the callers of the 256-bit
                // blocks have AVX).
                unsafe {
                    asm!(
                        concat!($op, " {0}, {i}" $(, eight!(@$three))?),
                        concat!($op, " {1}, {i}" $(, eight!(@$three))?),
                        concat!($op, " {2}, {i}" $(, eight!(@$three))?),
                        concat!($op, " {3}, {i}" $(, eight!(@$three))?),
                        concat!($op, " {4}, {i}" $(, eight!(@$three))?),
                        concat!($op, " {5}, {i}" $(, eight!(@$three))?),
                        concat!($op, " {6}, {i}" $(, eight!(@$three))?),
                        concat!($op, " {7}, {i}" $(, eight!(@$three))?),
                        inout($class) input => _,
                        inout($class) input => _,
                        inout($class) input => _,
                        inout($class) input => _,
                        inout($class) input => _,
                        inout($class) input => _,
                        inout($class) input => _,
                        inout($class) input => _,
                        i = in($class) input,
                        options(nomem, nostack),
                    )
                }
            }
        }};
        (@three) => {
            ", {i}"
        };
    }

    /// `[2.0, 2.0]` as an `xmm` operand.
    fn f64x2_two() -> std::arch::x86_64::__m128d {
        // SAFETY: SSE2 is part of x86-64.
        unsafe { std::arch::x86_64::_mm_set1_pd(2.0) }
    }

    fn sqrt_sd(n: u64) {
        eight!(n, xmm_reg = f64x2_two(), "sqrtsd");
    }

    fn sqrt_pd(n: u64) {
        eight!(n, xmm_reg = f64x2_two(), "sqrtpd");
    }

    fn div_sd(n: u64) {
        eight!(n, xmm_reg = f64x2_two(), "divsd");
    }

    fn div_pd(n: u64) {
        eight!(n, xmm_reg = f64x2_two(), "divpd");
    }

    /// # Safety
    /// The CPU must have AVX.
    #[target_feature(enable = "avx")]
    unsafe fn sqrt_ymm(n: u64) {
        eight!(n, ymm_reg = std::arch::x86_64::_mm256_set1_pd(2.0), "vsqrtpd");
    }

    /// # Safety
    /// The CPU must have AVX.
    #[target_feature(enable = "avx")]
    unsafe fn div_ymm(n: u64) {
        eight!(n, ymm_reg = std::arch::x86_64::_mm256_set1_pd(2.0), "vdivpd", three);
    }

    pub(super) fn measure(iterations: u64, repeats: usize) -> Option<DividerTimes> {
        let mut sqrt =
            vec![(1, best(iterations, repeats, sqrt_sd)), (2, best(iterations, repeats, sqrt_pd))];
        let mut div =
            vec![(1, best(iterations, repeats, div_sd)), (2, best(iterations, repeats, div_pd))];
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the CPU has AVX (just detected).
            sqrt.push((4, best(iterations, repeats, |n| unsafe { sqrt_ymm(n) })));
            // SAFETY: as above.
            div.push((4, best(iterations, repeats, |n| unsafe { div_ymm(n) })));
        }
        Some(DividerTimes { sqrt, div })
    }
}

#[cfg(not(target_arch = "x86_64"))]
mod imp {
    pub(super) fn measure(_: u64, _: usize) -> Option<super::DividerTimes> {
        None
    }
}
