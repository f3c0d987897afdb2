//! The world rectangle a figure shows, and the "nice" tick values of its axes.
//!
//! Ticks follow the usual 1–2–5 rule: the step is the smallest of 1, 2, 5 (× a power of ten)
//! that gives at most the requested number of intervals over the range.

use super::PlotError;
use crate::C64;

/// An axis-aligned rectangle [x_min, x_max] × [y_min, y_max] of the world plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    x_min: f64,
    x_max: f64,
    y_min: f64,
    y_max: f64,
}

impl Bounds {
    /// The rectangle with corners `lower_left` and `upper_right`.
    pub fn new(lower_left: C64, upper_right: C64) -> Result<Bounds, PlotError> {
        let b = Bounds {
            x_min: lower_left.re,
            x_max: upper_right.re,
            y_min: lower_left.im,
            y_max: upper_right.im,
        };
        let ok = [b.x_min, b.x_max, b.y_min, b.y_max]
            .iter()
            .all(|v| v.is_finite())
            && b.x_min < b.x_max
            && b.y_min < b.y_max;
        if ok {
            Ok(b)
        } else {
            Err(PlotError::InvalidBounds {
                x_min: b.x_min,
                x_max: b.x_max,
                y_min: b.y_min,
                y_max: b.y_max,
            })
        }
    }

    /// The square of half-width `half_width` centred at `center`.
    pub fn square(center: C64, half_width: f64) -> Result<Bounds, PlotError> {
        let h = C64::new(half_width, half_width);
        Bounds::new(center - h, center + h)
    }

    /// The bounding box of the finite `points`, widened on every side by `margin` times its
    /// larger side (e.g. 0.05). An error if there is no finite point or all coincide.
    pub fn around(points: impl IntoIterator<Item = C64>, margin: f64) -> Result<Bounds, PlotError> {
        let (mut lo, mut hi) = (
            C64::new(f64::INFINITY, f64::INFINITY),
            C64::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
        );
        for p in points
            .into_iter()
            .filter(|p| p.re.is_finite() && p.im.is_finite())
        {
            lo = C64::new(lo.re.min(p.re), lo.im.min(p.im));
            hi = C64::new(hi.re.max(p.re), hi.im.max(p.im));
        }
        let pad = margin * (hi.re - lo.re).max(hi.im - lo.im);
        Bounds::new(lo - C64::new(pad, pad), hi + C64::new(pad, pad))
    }

    pub fn x_min(&self) -> f64 {
        self.x_min
    }
    pub fn x_max(&self) -> f64 {
        self.x_max
    }
    pub fn y_min(&self) -> f64 {
        self.y_min
    }
    pub fn y_max(&self) -> f64 {
        self.y_max
    }
    pub fn width(&self) -> f64 {
        self.x_max - self.x_min
    }
    pub fn height(&self) -> f64 {
        self.y_max - self.y_min
    }

    /// Whether `p` lies in the closed rectangle.
    pub fn contains(&self, p: C64) -> bool {
        (self.x_min..=self.x_max).contains(&p.re) && (self.y_min..=self.y_max).contains(&p.im)
    }
}

/// Tick positions on [lo, hi]: the smallest step of a 1–2–5 size that gives at most
/// `max_ticks` ticks (at least 2), and the number of decimals that prints them all exactly.
pub(crate) fn nice_ticks(lo: f64, hi: f64, max_ticks: usize) -> (Vec<f64>, usize) {
    let max_ticks = max_ticks.max(2);
    let ticks_with = |step: f64| {
        let first = (lo / step - 1e-9).ceil() as i64;
        let last = (hi / step + 1e-9).floor() as i64;
        (first, last)
    };
    // Start a decade below the step that spreads max_ticks evenly, and grow.
    let mut mag = 10f64.powf(((hi - lo) / max_ticks as f64).log10().floor() - 1.0);
    let step = 'search: loop {
        for m in [1.0, 2.0, 5.0] {
            let (first, last) = ticks_with(m * mag);
            if last - first < max_ticks as i64 {
                break 'search m * mag;
            }
        }
        mag *= 10.0;
    };
    // Decimals: enough for the step (steps are 1, 2 or 5 × 10ᵏ, one digit per decade).
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    let (first, last) = ticks_with(step);
    let ticks = (first..=last).map(|k| k as f64 * step).collect();
    (ticks, decimals)
}

/// A tick label: fixed decimals, a true minus sign, and no "−0".
pub(crate) fn tick_label(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    let negative_zero = s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.');
    if negative_zero {
        s[1..].to_string()
    } else {
        s.replacen('-', "\u{2212}", 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_nice_and_cover_the_range() {
        let (t, d) = nice_ticks(-1.1, 1.1, 6);
        assert_eq!(t, vec![-1.0, -0.5, 0.0, 0.5, 1.0], "ticks {t:?}");
        assert_eq!(d, 1);
        let (t, d) = nice_ticks(0.0, 10.0, 6);
        assert_eq!(t, vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0], "ticks {t:?}");
        assert_eq!(d, 0);
        let (t, d) = nice_ticks(-1.1, 1.1, 3);
        assert_eq!(t, vec![-1.0, 0.0, 1.0], "ticks {t:?}");
        assert_eq!(d, 0);
        let (t, d) = nice_ticks(0.013, 0.0171, 5);
        assert_eq!(t.len(), 5, "ticks {t:?}");
        assert_eq!(d, 3);
    }

    #[test]
    fn labels_use_a_minus_sign_and_no_negative_zero() {
        assert_eq!(tick_label(-0.5, 1), "\u{2212}0.5");
        assert_eq!(tick_label(-1e-17, 1), "0.0");
        assert_eq!(tick_label(2.0, 0), "2");
    }

    #[test]
    fn invalid_bounds_are_rejected() {
        assert!(Bounds::new(C64::new(1.0, 0.0), C64::new(0.0, 1.0)).is_err());
        assert!(Bounds::new(C64::new(0.0, 0.0), C64::new(f64::NAN, 1.0)).is_err());
        assert!(Bounds::around([C64::new(1.0, 1.0)], 0.1).is_err());
    }
}
