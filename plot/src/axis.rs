//! The axes of the line charts: what the x axis shows ([`XAxis`]), tick positions of our own
//! choosing, and tick labels as a paper prints them.

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};

/// What the x axis of a [`Panel`](crate::Panel) shows.
#[derive(Clone, Debug, PartialEq)]
pub enum XAxis {
    /// Plain numbers, ticked at round values.
    Plain,
    /// An angle around a circle (deg), ticked at 0, 90, 180, 270 and 360.
    Turn,
    /// The passes of a line traversed forward and back: the axis value `u` runs from `p` to
    /// `p + 1` over pass `p` (0-based), and the ticks are labelled with the position `x` (mm),
    /// from `from` to `to` on even passes and back on odd ones; each pass is captioned with its
    /// entry of `labels` (e.g. its load).
    Passes {
        /// `x` at the start of the first pass (mm).
        from: f64,
        /// `x` at its end (mm).
        to: f64,
        /// One caption per pass.
        labels: Vec<String>,
    },
}

impl XAxis {
    /// The x range the axis spans for data spanning `data`.
    pub(super) fn range(&self, data: (f64, f64)) -> (f64, f64) {
        match self {
            XAxis::Plain => data,
            XAxis::Turn => (0.0, 360.0),
            XAxis::Passes { labels, .. } => (0.0, labels.len() as f64),
        }
    }

    /// The tick positions over `range`.
    pub(super) fn ticks(&self, range: (f64, f64)) -> Vec<f64> {
        match self {
            XAxis::Plain => nice_ticks(range, 8),
            XAxis::Turn => vec![0.0, 90.0, 180.0, 270.0, 360.0],
            XAxis::Passes { labels, .. } => {
                (0..=4 * labels.len()).map(|k| k as f64 / 4.0).collect()
            }
        }
    }

    /// The label of the tick at `u`.
    pub(super) fn label(&self, u: f64) -> String {
        match self {
            XAxis::Plain | XAxis::Turn => number(u),
            XAxis::Passes { from, to, labels } => {
                let pass = (u.floor() as usize).min(labels.len().saturating_sub(1));
                let t = u - pass as f64;
                let t = if pass % 2 == 0 { t } else { 1.0 - t };
                number(from + (to - from) * t)
            }
        }
    }
}

/// A linear f64 axis ticked at given values (plotters' own picks round steps only, never
/// 0/90/180/270/360 or the positions of a pass).
pub(super) struct Ticked {
    /// The lower end of the range.
    pub lo: f64,
    /// The upper end.
    pub hi: f64,
    /// The tick positions.
    pub ticks: Vec<f64>,
}

impl Ranged for Ticked {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let t = (v - self.lo) / (self.hi - self.lo);
        let length = f64::from(limit.1 - limit.0);
        if !t.is_finite() {
            return limit.0;
        }
        // As plotters maps its own f64 ranges.
        if length >= 0.0 {
            limit.0 + (length * t + 1e-3).floor() as i32
        } else {
            limit.0 + (length * t - 1e-3).ceil() as i32
        }
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.lo..self.hi
    }
}

/// About `count` round tick values (1-2-5 steps) inside `(lo, hi)`.
pub fn nice_ticks((lo, hi): (f64, f64), count: usize) -> Vec<f64> {
    let raw = (hi - lo) / count.max(1) as f64;
    if !(raw > 0.0 && raw.is_finite()) {
        return vec![lo];
    }
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * mag).find(|s| *s >= raw).unwrap_or(raw);
    let (first, last) = ((lo / step).ceil() as i64, (hi / step).floor() as i64);
    (first..=last).map(|k| k as f64 * step).collect()
}

/// Decade ticks (log10 units) inside `(lo, hi)`, with 2 and 5 between them over a short range.
pub(super) fn log_ticks((lo, hi): (f64, f64)) -> Vec<f64> {
    let decades = (lo.floor() as i32)..=(hi.ceil() as i32);
    let pick = |mantissas: &[f64]| -> Vec<f64> {
        decades
            .clone()
            .flat_map(|e| mantissas.iter().map(move |m| f64::from(e) + m.log10()))
            .filter(|v| (lo..=hi).contains(v))
            .collect()
    };
    let t = pick(&[1.0]);
    if t.len() >= 3 {
        t
    } else {
        pick(&[1.0, 2.0, 5.0])
    }
}

/// `10^v` as a label: `10⁻³`, or `2×10⁻³` between decades.
pub(super) fn power_label(v: f64) -> String {
    const SUPERSCRIPT: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let e = (v + 1e-9).floor();
    let m = 10f64.powf(v - e).round();
    let digits: String = (e.abs() as i64)
        .to_string()
        .chars()
        .map(|c| SUPERSCRIPT[c.to_digit(10).unwrap_or(0) as usize])
        .collect();
    let power = format!("10{}{digits}", if e < 0.0 { "⁻" } else { "" });
    if m == 1.0 {
        power
    } else {
        format!("{}×{power}", number(m))
    }
}

/// `v` as a tick label or in a title: at most `digits` decimals without trailing zeros
/// (`350`, not `350.0`; `0.25`; never `-0`).
pub fn number_with(v: f64, digits: usize) -> String {
    let s = format!("{v:.digits$}");
    let s = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.') } else { &s };
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

/// [`number_with`] at most 2 decimals.
pub fn number(v: f64) -> String {
    number_with(v, 2)
}
