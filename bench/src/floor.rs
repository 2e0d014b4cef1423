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

    /// `$n` times the instructions `$ins`, eight independent ones reading `$input` (2.0 in each
    /// lane: a value that takes no fast path) and each writing its own register of `$out`, so
    /// that none waits for another.
    macro_rules! block {
        ($n:expr, $input:tt = $value:expr, [$($out:tt),+], $($ins:literal),+) => {
            for _ in 0..$n {
                // SAFETY: arithmetic on registers the block declares as clobbered (the callers of
                // the 256-bit blocks have AVX).
                unsafe { asm!($($ins,)+ in($input) $value, $(out($out) _,)+ options(nomem, nostack)) }
            }
        };
    }

    /// [`block`] on `xmm1`..`xmm9`.
    macro_rules! xmm_block {
        ($n:expr, $($ins:literal),+) => {
            block!($n, "xmm1" = f64x2_two(),
                ["xmm2", "xmm3", "xmm4", "xmm5", "xmm6", "xmm7", "xmm8", "xmm9"], $($ins),+)
        };
    }

    /// [`block`] on `ymm1`..`ymm9`.
    macro_rules! ymm_block {
        ($n:expr, $($ins:literal),+) => {
            block!($n, "ymm1" = std::arch::x86_64::_mm256_set1_pd(2.0),
                ["ymm2", "ymm3", "ymm4", "ymm5", "ymm6", "ymm7", "ymm8", "ymm9"], $($ins),+)
        };
    }

    /// `[2.0, 2.0]` as an `xmm` operand.
    fn f64x2_two() -> std::arch::x86_64::__m128d {
        // SAFETY: SSE2 is part of x86-64.
        unsafe { std::arch::x86_64::_mm_set1_pd(2.0) }
    }

    fn sqrt_sd(n: u64) {
        xmm_block!(
            n,
            "sqrtsd xmm2, xmm1",
            "sqrtsd xmm3, xmm1",
            "sqrtsd xmm4, xmm1",
            "sqrtsd xmm5, xmm1",
            "sqrtsd xmm6, xmm1",
            "sqrtsd xmm7, xmm1",
            "sqrtsd xmm8, xmm1",
            "sqrtsd xmm9, xmm1"
        );
    }

    fn sqrt_pd(n: u64) {
        xmm_block!(
            n,
            "sqrtpd xmm2, xmm1",
            "sqrtpd xmm3, xmm1",
            "sqrtpd xmm4, xmm1",
            "sqrtpd xmm5, xmm1",
            "sqrtpd xmm6, xmm1",
            "sqrtpd xmm7, xmm1",
            "sqrtpd xmm8, xmm1",
            "sqrtpd xmm9, xmm1"
        );
    }

    fn div_sd(n: u64) {
        xmm_block!(
            n,
            "movapd xmm2, xmm1",
            "divsd xmm2, xmm1",
            "movapd xmm3, xmm1",
            "divsd xmm3, xmm1",
            "movapd xmm4, xmm1",
            "divsd xmm4, xmm1",
            "movapd xmm5, xmm1",
            "divsd xmm5, xmm1",
            "movapd xmm6, xmm1",
            "divsd xmm6, xmm1",
            "movapd xmm7, xmm1",
            "divsd xmm7, xmm1",
            "movapd xmm8, xmm1",
            "divsd xmm8, xmm1",
            "movapd xmm9, xmm1",
            "divsd xmm9, xmm1"
        );
    }

    fn div_pd(n: u64) {
        xmm_block!(
            n,
            "movapd xmm2, xmm1",
            "divpd xmm2, xmm1",
            "movapd xmm3, xmm1",
            "divpd xmm3, xmm1",
            "movapd xmm4, xmm1",
            "divpd xmm4, xmm1",
            "movapd xmm5, xmm1",
            "divpd xmm5, xmm1",
            "movapd xmm6, xmm1",
            "divpd xmm6, xmm1",
            "movapd xmm7, xmm1",
            "divpd xmm7, xmm1",
            "movapd xmm8, xmm1",
            "divpd xmm8, xmm1",
            "movapd xmm9, xmm1",
            "divpd xmm9, xmm1"
        );
    }

    /// # Safety
    /// The CPU must have AVX.
    #[target_feature(enable = "avx")]
    unsafe fn sqrt_ymm(n: u64) {
        ymm_block!(
            n,
            "vsqrtpd ymm2, ymm1",
            "vsqrtpd ymm3, ymm1",
            "vsqrtpd ymm4, ymm1",
            "vsqrtpd ymm5, ymm1",
            "vsqrtpd ymm6, ymm1",
            "vsqrtpd ymm7, ymm1",
            "vsqrtpd ymm8, ymm1",
            "vsqrtpd ymm9, ymm1"
        );
    }

    /// # Safety
    /// The CPU must have AVX.
    #[target_feature(enable = "avx")]
    unsafe fn div_ymm(n: u64) {
        ymm_block!(
            n,
            "vdivpd ymm2, ymm1, ymm1",
            "vdivpd ymm3, ymm1, ymm1",
            "vdivpd ymm4, ymm1, ymm1",
            "vdivpd ymm5, ymm1, ymm1",
            "vdivpd ymm6, ymm1, ymm1",
            "vdivpd ymm7, ymm1, ymm1",
            "vdivpd ymm8, ymm1, ymm1",
            "vdivpd ymm9, ymm1, ymm1"
        );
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
