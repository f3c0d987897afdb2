//! Drawing a figure with plotters on its SVG backend: items, axes, title (the legend is in
//! `legend.rs`, the placement of everything in `layout.rs`).
//!
//! plotters' backend coordinates are integers. To keep curves at sub-pixel precision, a figure
//! is drawn in a coordinate system [`SUPERSAMPLE`] times finer than its output pixels, and the
//! SVG's `viewBox` maps that back to the output size (the `width`/`height` attributes); line
//! widths and font sizes are scaled to match. Viewers and the PNG renderer then see smooth
//! curves with 1/8-pixel vertices.
//!
//! World items are clipped to the plot rectangle and simplified to [`SIMPLIFY_TOLERANCE_PX`]
//! before drawing.

use super::bounds::tick_label;
use super::clip::{clip_polygon, clip_polyline, simplify};
use super::figure::{Item, Side};
use super::font::{self, FAMILY};
use super::layout::*;
use super::style::{Color, Fill, Marker, MarkerStyle, Placement, Stroke};
use super::{Figure, PlotError};
use crate::C64;
use crate::field::Closure;
use plotters::backend::SVGBackend;
use plotters::coord::Shift;
use plotters::drawing::{DrawingArea, IntoDrawingArea};
use plotters::element::{Circle, PathElement, Polygon};
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{FontTransform, IntoFont, RGBAColor, ShapeStyle};

/// Drawing units per output pixel (see the module documentation).
pub(crate) const SUPERSAMPLE: u32 = 8;
const K: f64 = SUPERSAMPLE as f64;

/// Lines are simplified until no dropped vertex is farther than this from the drawn line.
pub const SIMPLIFY_TOLERANCE_PX: f64 = 0.1;

/// Builds an SVG document of `size_px` output pixels, drawing with `draw` on its root area
/// (in drawing units, [`SUPERSAMPLE`] per pixel).
pub(crate) fn svg_document(
    (w, h): (u32, u32),
    draw: impl FnOnce(&DrawingArea<SVGBackend<'_>, Shift>) -> Result<(), PlotError>,
) -> Result<String, PlotError> {
    font::register_with_plotters();
    let (big_w, big_h) = (w * SUPERSAMPLE, h * SUPERSAMPLE);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (big_w, big_h)).into_drawing_area();
        root.fill(&RGBAColor(255, 255, 255, 1.0))
            .map_err(draw_error)?;
        draw(&root)?;
        root.present().map_err(draw_error)?;
    }
    // Output size in pixels, drawing units through the viewBox.
    let drawn = format!("<svg width=\"{big_w}\" height=\"{big_h}\" ");
    if !svg.starts_with(&drawn) {
        return Err(PlotError::Draw(format!(
            "unexpected SVG header from plotters: {:?}",
            svg.lines().next().unwrap_or("")
        )));
    }
    svg.replace_range(
        ..drawn.len(),
        &format!("<svg width=\"{w}\" height=\"{h}\" "),
    );
    // Round joins and caps: plotters writes none, and mitred joins spike at sharp turns.
    let header_end = svg.find(">\n").map_or(svg.len(), |i| i + 2);
    svg.insert_str(
        header_end,
        "<style>polyline { stroke-linejoin: round; stroke-linecap: round; }</style>\n",
    );
    Ok(svg)
}

pub(crate) fn draw_error(e: impl std::fmt::Display) -> PlotError {
    PlotError::Draw(e.to_string())
}

/// The whole figure as an SVG document.
pub(crate) fn figure_svg(fig: &Figure) -> Result<String, PlotError> {
    validate(fig)?;
    let layout = Layout::of(fig);
    svg_document(layout.size_px(), |root| draw_figure(fig, &layout, root))
}

/// Checks the items that need exact, finite geometry.
pub(crate) fn validate(fig: &Figure) -> Result<(), PlotError> {
    for (index, item) in fig.items.iter().enumerate() {
        let (points, closed): (&[C64], bool) = match item {
            Item::Area { points, .. } => (points, true),
            Item::Curve {
                points,
                closure: Closure::Closed,
                ..
            } => (points, true),
            Item::Marker { at, .. } | Item::Label { at, .. } => (std::slice::from_ref(at), false),
            Item::Curve { .. } | Item::Contours { .. } => continue,
        };
        if let Some(bad) = points
            .iter()
            .position(|p| !(p.re.is_finite() && p.im.is_finite()))
        {
            return Err(PlotError::NonFinitePoint {
                item: item.describe(index),
                index: bad,
            });
        }
        if closed && points.len() < 3 {
            return Err(PlotError::DegenerateCurve {
                item: item.describe(index),
                points: points.len(),
            });
        }
    }
    Ok(())
}

/// Draws `fig` laid out as `layout` on `area` (whose origin is the figure's top-left corner).
pub(crate) fn draw_figure(
    fig: &Figure,
    layout: &Layout,
    area: &DrawingArea<SVGBackend<'_>, Shift>,
) -> Result<(), PlotError> {
    let pen = Pen { area, layout };
    for item in &fig.items {
        pen.item(item)?;
    }
    pen.axes(&fig.axis_labels.0, &fig.axis_labels.1)?;
    if let Some(title) = &fig.title {
        draw_title(area, title, layout.left + 0.5 * layout.plot_w)?;
    }
    if !fig.legend.is_empty() {
        pen.legend(&fig.legend, fig.legend_position)?;
    }
    Ok(())
}

/// Draws `title` centred on `center_x` at the top margin of `area`.
pub(crate) fn draw_title(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    title: &str,
    center_x: f64,
) -> Result<(), PlotError> {
    let font = (FAMILY, TITLE_FONT * 1.24 * K).into_font();
    let style = font
        .color(&rgba(Color::BLACK))
        .pos(Pos::new(HPos::Center, VPos::Top));
    area.draw_text(title, &style, du((center_x, MARGIN)))
        .map_err(draw_error)
}

/// Draws in output pixels or world coordinates on one figure's area.
pub(crate) struct Pen<'a, 'b> {
    pub(crate) area: &'a DrawingArea<SVGBackend<'b>, Shift>,
    pub(crate) layout: &'a Layout,
}

fn rgba(c: Color) -> RGBAColor {
    RGBAColor(c.r, c.g, c.b, c.alpha.clamp(0.0, 1.0))
}

fn line_style(s: Stroke) -> ShapeStyle {
    ShapeStyle {
        color: rgba(s.color),
        filled: false,
        stroke_width: ((s.width * K).round() as u32).max(1),
    }
}

fn fill_style(c: Color) -> ShapeStyle {
    ShapeStyle {
        color: rgba(c),
        filled: true,
        stroke_width: 0,
    }
}

/// Output pixel → drawing units.
fn du((x, y): (f64, f64)) -> (i32, i32) {
    ((x * K).round() as i32, (y * K).round() as i32)
}

/// Drawing-unit vertices of a pixel path, without consecutive repeats.
fn du_path(pts: impl IntoIterator<Item = (f64, f64)>) -> Vec<(i32, i32)> {
    let mut out: Vec<(i32, i32)> = Vec::new();
    for p in pts.into_iter().map(du) {
        if out.last() != Some(&p) {
            out.push(p);
        }
    }
    out
}

/// The signed area of a closed polygon (positive if counter-clockwise in world coordinates).
fn signed_area(pts: &[C64]) -> f64 {
    let n = pts.len();
    (0..n)
        .map(|k| {
            let (p, q) = (pts[k], pts[(k + 1) % n]);
            p.re * q.im - q.re * p.im
        })
        .sum::<f64>()
        / 2.0
}

/// A closed curve simplified to pixel size (not repeating its first point).
fn simplify_closed(pts: &[C64], tol: f64) -> Vec<C64> {
    let mut ring = pts.to_vec();
    ring.push(pts[0]);
    let mut s = simplify(&ring, tol);
    s.pop();
    if s.len() < 3 { pts.to_vec() } else { s }
}

impl Pen<'_, '_> {
    fn draw_err<T>(r: Result<T, impl std::fmt::Display>) -> Result<T, PlotError> {
        r.map_err(draw_error)
    }

    /// World tolerance equivalent to [`SIMPLIFY_TOLERANCE_PX`].
    fn world_tol(&self) -> f64 {
        SIMPLIFY_TOLERANCE_PX / self.layout.scale
    }

    pub(crate) fn path_px(&self, pts: &[(f64, f64)], stroke: Stroke) -> Result<(), PlotError> {
        let path = du_path(pts.iter().copied());
        if path.len() < 2 || stroke.width <= 0.0 {
            return Ok(());
        }
        Self::draw_err(self.area.draw(&PathElement::new(path, line_style(stroke))))
    }

    pub(crate) fn polygon_px(&self, pts: &[(f64, f64)], color: Color) -> Result<(), PlotError> {
        let poly = du_path(pts.iter().copied());
        if poly.len() < 3 {
            return Ok(());
        }
        Self::draw_err(self.area.draw(&Polygon::new(poly, fill_style(color))))
    }

    /// A world polyline: split at NaNs, clipped to the plot, simplified, drawn.
    fn polyline_world(&self, pts: &[C64], stroke: Stroke) -> Result<(), PlotError> {
        for piece in clip_polyline(pts, &self.layout.bounds) {
            let piece = simplify(&piece, self.world_tol());
            let px: Vec<_> = piece.iter().map(|&p| self.layout.to_pixel(p)).collect();
            self.path_px(&px, stroke)?;
        }
        Ok(())
    }

    fn closed_world(&self, pts: &[C64], stroke: Stroke) -> Result<(), PlotError> {
        let mut ring = pts.to_vec();
        ring.push(pts[0]);
        self.polyline_world(&ring, stroke)
    }

    fn polygon_world(&self, pts: &[C64], color: Color) -> Result<(), PlotError> {
        let clipped = clip_polygon(pts, &self.layout.bounds);
        let px: Vec<_> = clipped.iter().map(|&p| self.layout.to_pixel(p)).collect();
        self.polygon_px(&px, color)
    }

    fn item(&self, item: &Item) -> Result<(), PlotError> {
        match item {
            Item::Area { points, fill, side } => self.area_item(points, *fill, *side),
            Item::Curve {
                points,
                stroke,
                closure: Closure::Closed,
            } => self.closed_world(points, *stroke),
            Item::Curve { points, stroke, .. } => self.polyline_world(points, *stroke),
            Item::Contours {
                lines,
                style,
                level_range: (lo, hi),
            } => {
                for line in lines {
                    let stroke = Stroke::new(style.colors.color(line.level, *lo, *hi), style.width);
                    match line.closure {
                        Closure::Closed => self.closed_world(&line.points, stroke)?,
                        Closure::Open => self.polyline_world(&line.points, stroke)?,
                    }
                }
                Ok(())
            }
            Item::Marker { at, marker, style } => {
                if self.layout.bounds.contains(*at) {
                    self.marker(self.layout.to_pixel(*at), *marker, *style)?;
                }
                Ok(())
            }
            Item::Label { at, text, style } => {
                if !self.layout.bounds.contains(*at) {
                    return Ok(());
                }
                let (x, y) = self.layout.to_pixel(*at);
                let (d, em) = (style.offset, style.size);
                let (anchor, pos) = match style.placement {
                    Placement::Center => ((x, y), (HPos::Center, VPos::Center)),
                    Placement::Right => ((x + d, y), (HPos::Left, VPos::Center)),
                    Placement::Left => ((x - d, y), (HPos::Right, VPos::Center)),
                    // VPos::Bottom puts the baseline 0.25 em above the anchor.
                    Placement::Above => ((x, y - d + 0.25 * em), (HPos::Center, VPos::Bottom)),
                    Placement::Below => ((x, y + d), (HPos::Center, VPos::Top)),
                };
                self.text(text, anchor, em, style.color, pos)
            }
        }
    }

    fn area_item(&self, points: &[C64], fill: Fill, side: Side) -> Result<(), PlotError> {
        let ring = simplify_closed(points, self.world_tol());
        match side {
            Side::Inside => self.polygon_world(&ring, fill.color)?,
            Side::Outside => {
                // A keyhole polygon: the plot rectangle counter-clockwise, a bridge to the curve,
                // the curve clockwise, and back along the bridge. The bridge's two traversals
                // cancel, so the winding number is 1 outside the curve and 0 inside it, and
                // coincident edges leave no visible seam.
                let b = &self.layout.bounds;
                let mut hole = ring.clone();
                if signed_area(&hole) > 0.0 {
                    hole.reverse();
                }
                let corner = C64::new(b.x_min(), b.y_min());
                let mut keyhole = vec![
                    corner,
                    C64::new(b.x_max(), b.y_min()),
                    C64::new(b.x_max(), b.y_max()),
                    C64::new(b.x_min(), b.y_max()),
                    corner,
                ];
                keyhole.extend_from_slice(&hole);
                keyhole.push(hole[0]);
                self.polygon_world(&keyhole, fill.color)?;
            }
        }
        match fill.edge {
            Some(edge) => self.closed_world(&ring, edge),
            None => Ok(()),
        }
    }

    pub(crate) fn marker(
        &self,
        (x, y): (f64, f64),
        marker: Marker,
        style: MarkerStyle,
    ) -> Result<(), PlotError> {
        let r = 0.5 * style.size;
        let lw = style.line_width;
        let line = Stroke::new(style.color, lw);
        let area = self.area;
        let circle = |radius: f64, s: ShapeStyle| {
            let radius = ((radius * K).round() as i32).max(1);
            Self::draw_err(area.draw(&Circle::new(du((x, y)), radius, s)))
        };
        match marker {
            Marker::Circle => {
                circle(r, fill_style(Color::WHITE))?;
                circle(r - 0.5 * lw, line_style(line))
            }
            Marker::Disk => circle(r, fill_style(style.color)),
            Marker::Star => {
                // Five points up; inner radius 0.45 r (a little fuller than the regular 0.38).
                let star: Vec<_> = (0..10)
                    .map(|k| {
                        let rho = if k % 2 == 0 { r } else { 0.45 * r };
                        let t =
                            -std::f64::consts::FRAC_PI_2 + k as f64 * std::f64::consts::PI / 5.0;
                        (x + rho * t.cos(), y + rho * t.sin())
                    })
                    .collect();
                self.polygon_px(&star, style.color)?;
                let mut ring = star.clone();
                ring.push(star[0]);
                self.path_px(&ring, Stroke::new(Color::BLACK.with_alpha(0.7), 0.5))
            }
            Marker::Cross => {
                let a = 0.75 * r;
                self.path_px(&[(x - a, y - a), (x + a, y + a)], line)?;
                self.path_px(&[(x - a, y + a), (x + a, y - a)], line)
            }
            Marker::Plus => {
                self.path_px(&[(x - r, y), (x + r, y)], line)?;
                self.path_px(&[(x, y - r), (x, y + r)], line)
            }
            Marker::Square => {
                let a = 0.85 * r;
                let sq = [
                    (x - a, y - a),
                    (x + a, y - a),
                    (x + a, y + a),
                    (x - a, y + a),
                ];
                self.polygon_px(&sq, style.color)
            }
        }
    }

    pub(crate) fn text(
        &self,
        text: &str,
        at: (f64, f64),
        em: f64,
        color: Color,
        (h, v): (HPos, VPos),
    ) -> Result<(), PlotError> {
        self.text_with(text, at, em, color, Pos::new(h, v), FontTransform::None)
    }

    fn text_with(
        &self,
        text: &str,
        at: (f64, f64),
        em: f64,
        color: Color,
        pos: Pos,
        transform: FontTransform,
    ) -> Result<(), PlotError> {
        if text.is_empty() {
            return Ok(());
        }
        // plotters writes font-size = size / 1.24 into the SVG.
        let font = (FAMILY, em * 1.24 * K).into_font().transform(transform);
        let style = font.color(&rgba(color)).pos(pos);
        Self::draw_err(self.area.draw_text(text, &style, du(at)))
    }

    fn axes(&self, x_desc: &str, y_desc: &str) -> Result<(), PlotError> {
        let l = self.layout;
        let (x0, y0, x1, y1) = (l.left, l.top, l.left + l.plot_w, l.top + l.plot_h);
        self.path_px(&[(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)], FRAME)?;
        let (ticks, d) = &l.x_ticks;
        for &t in ticks {
            let (x, _) = l.to_pixel(C64::new(t, l.bounds.y_min()));
            self.path_px(&[(x, y1), (x, y1 + TICK_LEN)], FRAME)?;
            let at = (x, y1 + TICK_LEN + TICK_GAP);
            self.text(
                &tick_label(t, *d),
                at,
                TICK_FONT,
                Color::BLACK,
                (HPos::Center, VPos::Top),
            )?;
        }
        let (ticks, d) = &l.y_ticks;
        for &t in ticks {
            let (_, y) = l.to_pixel(C64::new(l.bounds.x_min(), t));
            self.path_px(&[(x0 - TICK_LEN, y), (x0, y)], FRAME)?;
            let at = (
                x0 - TICK_LEN - TICK_GAP,
                y + DIGIT_CENTER_SHIFT_EM * TICK_FONT,
            );
            self.text(
                &tick_label(t, *d),
                at,
                TICK_FONT,
                Color::BLACK,
                (HPos::Right, VPos::Center),
            )?;
        }
        let x_desc_at = (
            x0 + 0.5 * l.plot_w,
            y1 + TICK_LEN + TICK_GAP + TICK_FONT + AXIS_GAP,
        );
        self.text(
            x_desc,
            x_desc_at,
            AXIS_FONT,
            Color::BLACK,
            (HPos::Center, VPos::Top),
        )?;
        // Rotated a quarter turn counter-clockwise; "top" of the text faces the left edge.
        self.text_with(
            y_desc,
            (MARGIN, y0 + 0.5 * l.plot_h),
            AXIS_FONT,
            Color::BLACK,
            Pos::new(HPos::Center, VPos::Top),
            FontTransform::Rotate270,
        )
    }
}
