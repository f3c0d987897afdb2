//! The legend: a framed box in a corner of the plot, or below it in columns, one row per entry
//! with a key symbol (line, marker or filled square) and its text.

use super::PlotError;
use super::figure::LegendEntry;
use super::font;
use super::layout::LEGEND_FONT;
use super::render::Pen;
use super::style::{Color, LegendKey, LegendPosition, MarkerStyle, Stroke};
use plotters::style::text_anchor::{HPos, VPos};

const PAD: f64 = 6.0;
const KEY_W: f64 = 20.0;
const KEY_GAP: f64 = 6.0;
const INSET: f64 = 6.0;
/// Space between the columns of a legend below the plot.
const COLUMN_GAP: f64 = 14.0;

fn row_height() -> f64 {
    1.45 * LEGEND_FONT
}

/// Width of one entry column: the key, the gap and the longest text.
fn column_width(entries: &[LegendEntry]) -> f64 {
    let text_w = entries
        .iter()
        .map(|e| font::text_width(&e.label, LEGEND_FONT))
        .fold(0.0, f64::max);
    KEY_W + KEY_GAP + text_w
}

/// Columns of a legend below a plot `plot_w` pixels wide: as many as fit, at most one per entry.
fn below_columns(entries: &[LegendEntry], plot_w: f64) -> usize {
    let col = column_width(entries) + COLUMN_GAP;
    let fit = ((plot_w - 2.0 * PAD + COLUMN_GAP) / col).floor().max(1.0) as usize;
    fit.min(entries.len()).max(1)
}

/// The size (width, height) in pixels of a legend [`LegendPosition::Below`] a plot `plot_w`
/// pixels wide.
pub(crate) fn below_size(entries: &[LegendEntry], plot_w: f64) -> (f64, f64) {
    let cols = below_columns(entries, plot_w);
    let rows = entries.len().div_ceil(cols);
    let w = 2.0 * PAD + cols as f64 * column_width(entries) + (cols - 1) as f64 * COLUMN_GAP;
    (w, PAD + rows as f64 * row_height())
}

impl Pen<'_, '_> {
    pub(crate) fn legend(
        &self,
        entries: &[LegendEntry],
        position: LegendPosition,
    ) -> Result<(), PlotError> {
        let row_h = row_height();
        let l = self.layout;
        let (cols, (w, h)) = match position {
            LegendPosition::Below => (
                below_columns(entries, l.plot_w),
                below_size(entries, l.plot_w),
            ),
            _ => (
                1,
                (
                    2.0 * PAD + column_width(entries),
                    PAD + entries.len() as f64 * row_h,
                ),
            ),
        };
        let rows = entries.len().div_ceil(cols);
        let (left, right) = (l.left + INSET, l.left + l.plot_w - INSET - w);
        let (top, bottom) = (l.top + INSET, l.top + l.plot_h - INSET - h);
        let (bx, by) = match position {
            LegendPosition::UpperRight => (right, top),
            LegendPosition::UpperLeft => (left, top),
            LegendPosition::LowerRight => (right, bottom),
            LegendPosition::LowerLeft => (left, bottom),
            // Centred under the plot.
            LegendPosition::Below => (l.left + 0.5 * (l.plot_w - w), l.legend_top),
        };
        let frame = [(bx, by), (bx + w, by), (bx + w, by + h), (bx, by + h)];
        self.polygon_px(&frame, Color::WHITE.with_alpha(0.9))?;
        let mut ring = frame.to_vec();
        ring.push(frame[0]);
        self.path_px(&ring, Stroke::new(Color::rgb(0x99, 0x99, 0x99), 0.6))?;

        let col_w = column_width(entries) + COLUMN_GAP;
        for (k, entry) in entries.iter().enumerate() {
            // Column-major: read down the first column, then the next.
            let (col, row) = (k / rows, k % rows);
            let cy = by + 0.5 * PAD + (row as f64 + 0.5) * row_h;
            let kx = bx + PAD + col as f64 * col_w;
            match entry.key {
                LegendKey::Line(stroke) => self.path_px(&[(kx, cy), (kx + KEY_W, cy)], stroke)?,
                LegendKey::Marker(marker, style) => {
                    let style = MarkerStyle {
                        size: style.size.min(row_h - 2.0),
                        ..style
                    };
                    self.marker((kx + 0.5 * KEY_W, cy), marker, style)?
                }
                LegendKey::Area(fill) => {
                    let (x0, x1) = (kx + 2.0, kx + KEY_W - 2.0);
                    let (y0, y1) = (cy - 0.3 * row_h, cy + 0.3 * row_h);
                    let rect = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)];
                    self.polygon_px(&rect, fill.color)?;
                    if let Some(edge) = fill.edge {
                        let mut ring = rect.to_vec();
                        ring.push(rect[0]);
                        self.path_px(&ring, edge)?;
                    }
                }
            }
            let at = (kx + KEY_W + KEY_GAP, cy);
            self.text(
                &entry.label,
                at,
                LEGEND_FONT,
                Color::BLACK,
                (HPos::Left, VPos::Center),
            )?;
        }
        Ok(())
    }
}
