//! The legend: a framed box in a corner of the plot, one row per entry with a key symbol
//! (line, marker or filled square) and its text.

use super::PlotError;
use super::figure::LegendEntry;
use super::font;
use super::layout::LEGEND_FONT;
use super::render::Pen;
use super::style::{Color, LegendKey, LegendPosition, MarkerStyle, Stroke};
use plotters::style::text_anchor::{HPos, VPos};

impl Pen<'_, '_> {
    pub(crate) fn legend(
        &self,
        entries: &[LegendEntry],
        position: LegendPosition,
    ) -> Result<(), PlotError> {
        const PAD: f64 = 6.0;
        const KEY_W: f64 = 20.0;
        const KEY_GAP: f64 = 6.0;
        const INSET: f64 = 6.0;
        let row_h = 1.45 * LEGEND_FONT;
        let text_w = entries
            .iter()
            .map(|e| font::text_width(&e.label, LEGEND_FONT))
            .fold(0.0, f64::max);
        let (w, h) = (
            2.0 * PAD + KEY_W + KEY_GAP + text_w,
            PAD + entries.len() as f64 * row_h,
        );
        let l = self.layout;
        let (left, right) = (l.left + INSET, l.left + l.plot_w - INSET - w);
        let (top, bottom) = (l.top + INSET, l.top + l.plot_h - INSET - h);
        let (bx, by) = match position {
            LegendPosition::UpperRight => (right, top),
            LegendPosition::UpperLeft => (left, top),
            LegendPosition::LowerRight => (right, bottom),
            LegendPosition::LowerLeft => (left, bottom),
        };
        let frame = [(bx, by), (bx + w, by), (bx + w, by + h), (bx, by + h)];
        self.polygon_px(&frame, Color::WHITE.with_alpha(0.9))?;
        let mut ring = frame.to_vec();
        ring.push(frame[0]);
        self.path_px(&ring, Stroke::new(Color::rgb(0x99, 0x99, 0x99), 0.6))?;

        for (k, entry) in entries.iter().enumerate() {
            let cy = by + 0.5 * PAD + (k as f64 + 0.5) * row_h;
            let kx = bx + PAD;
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
