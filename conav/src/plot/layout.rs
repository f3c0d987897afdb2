//! Where a figure's parts go: the plot rectangle at the world's aspect ratio, the margins
//! that the tick labels, axis labels and title need, and the tick values.
//!
//! All lengths are in output pixels. The plot rectangle has one scale for x and y; the tick
//! counts are chosen on a first guess of its size (close enough, and it avoids iterating).

use super::Figure;
use super::bounds::{Bounds, nice_ticks, tick_label};
use super::font;
use super::style::{Color, LegendPosition, Stroke};
use crate::C64;

// Typography and spacing, in output pixels.
pub(crate) const TICK_FONT: f64 = 11.0;
pub(crate) const AXIS_FONT: f64 = 12.0;
pub(crate) const TITLE_FONT: f64 = 13.5;
pub(crate) const LEGEND_FONT: f64 = 11.0;
pub(crate) const MARGIN: f64 = 8.0;
pub(crate) const TICK_LEN: f64 = 4.0;
pub(crate) const TICK_GAP: f64 = 3.0;
pub(crate) const AXIS_GAP: f64 = 6.0;
pub(crate) const TITLE_GAP: f64 = 8.0;
/// Smallest preferred distance between ticks; the 1–2–5 rule picks the step at or above it.
pub(crate) const TICK_SPACING_PX: f64 = 80.0;
pub(crate) const FRAME: Stroke = Stroke::new(Color::DARK_GREY, 0.8);

/// The SVG backend's text anchors put the baseline at +0.25 em (VPos::Center, "0.5ex") and
/// −0.25 em (VPos::Bottom, "−0.5ex") from the anchor, and glyph tops near it (VPos::Top,
/// "0.76em"). Digits are 0.73 em tall, so vertically centred digits sit this much (in em)
/// too high under VPos::Center.
pub(crate) const DIGIT_CENTER_SHIFT_EM: f64 = 0.115;

/// Where everything goes, in output pixels.
pub(crate) struct Layout {
    pub(crate) width: u32,
    pub(crate) height: u32,
    pub(crate) left: f64,
    pub(crate) top: f64,
    pub(crate) plot_w: f64,
    pub(crate) plot_h: f64,
    /// Pixels per world unit, both axes.
    pub(crate) scale: f64,
    pub(crate) bounds: Bounds,
    pub(crate) x_ticks: (Vec<f64>, usize),
    pub(crate) y_ticks: (Vec<f64>, usize),
    /// Where a legend [`LegendPosition::Below`] starts (pixels from the top).
    pub(crate) legend_top: f64,
}

/// At most this many ticks on an axis `length_px` long; at least 3, so a small panel still
/// shows a scale.
fn max_ticks(length_px: f64, spacing_px: f64) -> usize {
    ((length_px / spacing_px).floor() as usize + 1).max(3)
}

impl Layout {
    pub(crate) fn of(fig: &Figure) -> Layout {
        let b = fig.bounds;
        let width = fig.width_px as f64;
        let (x_desc, y_desc) = (&fig.axis_labels.0, &fig.axis_labels.1);

        // The tick counts need the plot size, which needs the margins, which need the tick
        // labels: count ticks on a first guess of the plot size, which is close enough.
        let guess_w = 0.8 * width;
        let guess_h = guess_w * b.height() / b.width();
        let spacing = fig.tick_spacing_px;
        let x_ticks = nice_ticks(b.x_min(), b.x_max(), max_ticks(guess_w, spacing));
        let y_ticks = nice_ticks(b.y_min(), b.y_max(), max_ticks(guess_h, spacing));

        let label_widths = |(ticks, d): &(Vec<f64>, usize)| -> Vec<f64> {
            ticks
                .iter()
                .map(|&t| font::text_width(&tick_label(t, *d), TICK_FONT))
                .collect()
        };
        let y_label_w = label_widths(&y_ticks).into_iter().fold(0.0, f64::max);
        let y_desc_w = if y_desc.is_empty() {
            0.0
        } else {
            AXIS_FONT + AXIS_GAP
        };
        let left = MARGIN + y_desc_w + y_label_w + TICK_GAP + TICK_LEN;
        // Room for half of the last x tick label, which may be centred on the right edge.
        let last_x_label = label_widths(&x_ticks).last().copied().unwrap_or(0.0);
        let right = MARGIN.max(0.5 * last_x_label + 2.0);
        let plot_w = (width - left - right).max(16.0);
        let scale = plot_w / b.width();
        let plot_h = b.height() * scale;

        let title_h = match fig.title {
            Some(_) => TITLE_HEIGHT,
            None => 0.0,
        };
        let top = MARGIN + title_h;
        let x_desc_h = if x_desc.is_empty() {
            0.0
        } else {
            AXIS_GAP + AXIS_FONT
        };
        let mut bottom = TICK_LEN + TICK_GAP + TICK_FONT + x_desc_h + MARGIN;
        let legend_top = top + plot_h + bottom;
        if fig.legend_position == LegendPosition::Below && !fig.legend.is_empty() {
            bottom += super::legend::below_size(&fig.legend, plot_w).1 + MARGIN;
        }
        Layout {
            width: fig.width_px,
            height: (top + plot_h + bottom).ceil() as u32,
            legend_top,
            left,
            top,
            plot_w,
            plot_h,
            scale,
            bounds: b,
            x_ticks,
            y_ticks,
        }
    }

    pub(crate) fn size_px(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// World point → output pixel (y down).
    pub(crate) fn to_pixel(&self, p: C64) -> (f64, f64) {
        (
            self.left + (p.re - self.bounds.x_min()) * self.scale,
            self.top + (self.bounds.y_max() - p.im) * self.scale,
        )
    }
}

/// The height a title takes above a plot or panel, in output pixels.
pub(crate) const TITLE_HEIGHT: f64 = TITLE_FONT + TITLE_GAP;
