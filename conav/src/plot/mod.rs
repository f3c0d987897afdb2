//! Figures of workspaces, trajectories and level sets, as SVG and PNG, from plain data.
//!
//! Points are [`C64`](crate::C64) (x + i·y); nothing here knows about maps or navigation. A
//! [`Figure`] shows a world rectangle at equal aspect ratio with framed axes, ticks and labels;
//! items are drawn in the order added. The SVG is drawn with plotters; the PNG is that SVG
//! rendered by resvg (anti-aliased, with the font embedded in the binary), so both look the
//! same on any machine. Files are written atomically.
//!
//! * [`bounds`] — the world rectangle ([`Bounds`]) and tick values.
//! * [`ScalarGrid`] and [`contour_lines`] — sampled fields and their level sets, from
//!   [`crate::field`] (re-exported here); `grid` adds [`ScalarGrid::sample`] over a [`Bounds`].
//! * [`style`] — colours, palette, strokes, fills, markers, text and legend styles.
//! * [`figure`] — the [`Figure`] builder and saving.
//! * [`panel`] — several figures in one image ([`Panel`]).
//! * `layout` — margins, plot rectangle and ticks; `render` — drawing with plotters;
//!   `legend` — the legend box;
//!   `clip` — clipping and simplification;
//!   `raster` — SVG → PNG; `font` — the embedded font; `output` — atomic writes.
//! * [`error`] — [`PlotError`].
//!
//! # Example
//!
//! An outer circle, two obstacles, the level sets of a function and two trajectories:
//!
//! ```
//! use conav::C64;
//! use conav::plot::*;
//!
//! let circle = |c: C64, r: f64| -> Vec<C64> {
//!     (0..256).map(|k| c + r * C64::from_polar(1.0, k as f64 * std::f64::consts::TAU / 256.0)).collect()
//! };
//! let bounds = Bounds::square(C64::new(0.0, 0.0), 1.1)?;
//! let mut fig = Figure::new(bounds, 560).title("Workspace");
//! let field = ScalarGrid::sample(&bounds, 200, 200, |z| {
//!     if z.norm() < 1.0 { (z - C64::new(0.5, 0.5)).norm_sqr() } else { f64::NAN }
//! });
//! fig.fill_outside(&circle(C64::new(0.0, 0.0), 1.0), Fill::EXTERIOR)
//!     .contours(&field, &[0.1, 0.3, 0.6, 1.0, 1.5], ContourStyle::default())
//!     .filled_closed_curve(&circle(C64::new(-0.4, 0.1), 0.2), Fill::OBSTACLE)
//!     .filled_closed_curve(&circle(C64::new(0.3, -0.4), 0.15), Fill::OBSTACLE);
//! for (i, start) in [C64::new(-0.7, -0.5), C64::new(0.2, 0.8)].into_iter().enumerate() {
//!     let path: Vec<C64> = (0..=100).map(|k| start + (C64::new(0.5, 0.5) - start) * (k as f64 / 100.0)).collect();
//!     fig.polyline(&path, Stroke::trajectory(i))
//!         .marker(start, Marker::Circle, MarkerStyle::new(palette(i), 7.0))
//!         .legend_entry(format!("robot {}", i + 1), LegendKey::Line(Stroke::trajectory(i)));
//! }
//! fig.marker(C64::new(0.5, 0.5), Marker::Star, MarkerStyle::new(Color::rgb(0xff, 0xc0, 0x00), 11.0));
//! let svg = fig.to_svg_string()?;
//! assert!(svg.starts_with("<svg"));
//! # Ok::<(), PlotError>(())
//! ```

pub mod bounds;
mod clip;
pub mod error;
pub mod figure;
pub(crate) mod font;
mod grid;
mod layout;
mod legend;
mod output;
pub mod panel;
mod raster;
mod render;
pub mod style;

pub use crate::field::contour;
pub use crate::field::{Closure, ContourLine, ScalarGrid, contour_lines, contour_lines_at};
pub use bounds::Bounds;
pub use error::PlotError;
pub use figure::{Figure, SavedFiles, WIDTH_RANGE_PX};
pub use panel::Panel;
pub use render::SIMPLIFY_TOLERANCE_PX;
pub use style::{
    Color, ContourStyle, Fill, LegendKey, LegendPosition, LevelColors, Marker, MarkerStyle,
    PALETTE, Placement, Stroke, TextStyle, palette, viridis,
};
