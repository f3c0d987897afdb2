//! A figure: a world rectangle shown at equal aspect ratio, with items drawn in the order
//! they were added (painter's order), axes, an optional title and an optional legend.
//!
//! Building never fails; data problems (a NaN vertex of a closed curve, …) are reported by
//! [`Figure::to_svg_string`], naming the item.

use super::style::{
    ContourStyle, Fill, LegendKey, LegendPosition, Marker, MarkerStyle, Stroke, TextStyle,
};
use super::{Bounds, PlotError, ScalarGrid, layout, output, raster, render};
use crate::C64;
use crate::field::{Closure, ContourLine, contour_lines_at};
use std::path::{Path, PathBuf};

/// Narrowest and widest figure accepted by [`Figure::new`], in pixels.
pub const WIDTH_RANGE_PX: std::ops::RangeInclusive<u32> = 160..=8192;

/// Which side of a closed curve an area item fills.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Side {
    Inside,
    Outside,
}

/// One thing drawn on a figure.
#[derive(Clone, Debug)]
pub(crate) enum Item {
    Area {
        points: Vec<C64>,
        fill: Fill,
        side: Side,
    },
    Curve {
        points: Vec<C64>,
        stroke: Stroke,
        closure: Closure,
    },
    Contours {
        lines: Vec<ContourLine>,
        style: ContourStyle,
        /// The smallest and largest requested level, for colouring by value.
        level_range: (f64, f64),
    },
    Marker {
        at: C64,
        marker: Marker,
        style: MarkerStyle,
    },
    Label {
        at: C64,
        text: String,
        style: TextStyle,
    },
}

impl Item {
    /// A name for error messages.
    pub(crate) fn describe(&self, index: usize) -> String {
        let kind = match self {
            Item::Area {
                side: Side::Inside, ..
            } => "filled closed curve",
            Item::Area {
                side: Side::Outside,
                ..
            } => "exterior fill",
            Item::Curve {
                closure: Closure::Closed,
                ..
            } => "closed curve",
            Item::Curve { .. } => "polyline",
            Item::Contours { .. } => "contours",
            Item::Marker { .. } => "marker",
            Item::Label { .. } => "label",
        };
        format!("figure item {index} ({kind})")
    }
}

/// A legend line: a key symbol and its text.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct LegendEntry {
    pub(crate) label: String,
    pub(crate) key: LegendKey,
}

/// A workspace figure. See the [module documentation](super) for an example.
#[derive(Clone, Debug)]
pub struct Figure {
    pub(crate) bounds: Bounds,
    pub(crate) width_px: u32,
    pub(crate) title: Option<String>,
    pub(crate) axis_labels: (String, String),
    pub(crate) legend_position: LegendPosition,
    pub(crate) legend: Vec<LegendEntry>,
    pub(crate) items: Vec<Item>,
    pub(crate) png_scale: f32,
    /// Smallest preferred distance between ticks, in output pixels.
    pub(crate) tick_spacing_px: f64,
}

/// The files written by [`Figure::save`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SavedFiles {
    pub svg: PathBuf,
    pub png: PathBuf,
}

impl Figure {
    /// An empty figure showing `bounds`, `width_px` pixels wide; the height follows from the
    /// equal aspect ratio. Axes are labelled "x" and "y".
    ///
    /// # Panics
    /// If `width_px` is outside [`WIDTH_RANGE_PX`].
    pub fn new(bounds: Bounds, width_px: u32) -> Figure {
        assert!(
            WIDTH_RANGE_PX.contains(&width_px),
            "figure width {width_px} px is outside {WIDTH_RANGE_PX:?}"
        );
        Figure {
            bounds,
            width_px,
            title: None,
            axis_labels: ("x".to_string(), "y".to_string()),
            legend_position: LegendPosition::default(),
            legend: Vec::new(),
            items: Vec::new(),
            png_scale: 1.0,
            tick_spacing_px: layout::TICK_SPACING_PX,
        }
    }

    /// Sets the smallest preferred distance between axis ticks in output pixels (default 80;
    /// small panels want less to show more than two ticks).
    ///
    /// # Panics
    /// If `px` is not in [20, 400].
    pub fn tick_spacing(mut self, px: f64) -> Figure {
        assert!(
            (20.0..=400.0).contains(&px),
            "tick spacing {px} px is outside [20, 400]"
        );
        self.tick_spacing_px = px;
        self
    }

    /// Sets the title shown above the plot.
    pub fn title(mut self, title: impl Into<String>) -> Figure {
        self.title = Some(title.into());
        self
    }

    /// Sets the axis labels (default "x", "y"); an empty string omits a label.
    pub fn axis_labels(mut self, x: impl Into<String>, y: impl Into<String>) -> Figure {
        self.axis_labels = (x.into(), y.into());
        self
    }

    /// The height in pixels of a legend box with `entries` rows (for making room for it).
    pub fn legend_height_px(entries: usize) -> f64 {
        // PAD + rows of 1.45 font sizes + the inset from the plot edge (see `legend`).
        6.0 + entries as f64 * 1.45 * super::layout::LEGEND_FONT + 12.0
    }

    /// Where the legend goes (default: upper right).
    pub fn legend_position(mut self, position: LegendPosition) -> Figure {
        self.legend_position = position;
        self
    }

    /// Renders the PNG at `scale` × the SVG's pixel size (default 1; 2 for print).
    ///
    /// # Panics
    /// If `scale` is not in (0, 8].
    pub fn png_scale(mut self, scale: f32) -> Figure {
        assert!(
            scale > 0.0 && scale <= 8.0,
            "PNG scale {scale} is outside (0, 8]"
        );
        self.png_scale = scale;
        self
    }

    /// The world rectangle shown.
    pub fn bounds(&self) -> &Bounds {
        &self.bounds
    }

    /// The output size (width, height) in pixels of the SVG (and of the PNG at scale 1).
    pub fn size_px(&self) -> (u32, u32) {
        layout::Layout::of(self).size_px()
    }

    /// Where the world point `p` lands in the output image, in pixels from the top-left
    /// corner (x right, y down).
    pub fn to_pixel(&self, p: C64) -> (f64, f64) {
        layout::Layout::of(self).to_pixel(p)
    }

    /// Shades everything outside the closed curve `boundary` (the workspace's outer boundary)
    /// and, if `fill` has an edge, draws the curve. Either orientation works.
    pub fn fill_outside(&mut self, boundary: &[C64], fill: Fill) -> &mut Figure {
        self.push(Item::Area {
            points: boundary.to_vec(),
            fill,
            side: Side::Outside,
        })
    }

    /// Fills the inside of the closed curve `points` (an obstacle) and draws its edge.
    pub fn filled_closed_curve(&mut self, points: &[C64], fill: Fill) -> &mut Figure {
        self.push(Item::Area {
            points: points.to_vec(),
            fill,
            side: Side::Inside,
        })
    }

    /// Draws the closed curve through `points` (the last point joins the first).
    pub fn closed_curve(&mut self, points: &[C64], stroke: Stroke) -> &mut Figure {
        self.push(Item::Curve {
            points: points.to_vec(),
            stroke,
            closure: Closure::Closed,
        })
    }

    /// Draws the open polyline through `points` (a trajectory). A non-finite point breaks the
    /// line: the pieces before and after it are drawn separately.
    pub fn polyline(&mut self, points: &[C64], stroke: Stroke) -> &mut Figure {
        self.push(Item::Curve {
            points: points.to_vec(),
            stroke,
            closure: Closure::Open,
        })
    }

    /// Draws the level sets {f = level} of the sampled field `field` for each of `levels`
    /// (marching squares; cells with a NaN corner draw nothing).
    pub fn contours(
        &mut self,
        field: &ScalarGrid,
        levels: &[f64],
        style: ContourStyle,
    ) -> &mut Figure {
        let finite = levels.iter().copied().filter(|l| l.is_finite());
        let level_range = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), l| {
            (lo.min(l), hi.max(l))
        });
        self.push(Item::Contours {
            lines: contour_lines_at(field, levels),
            style,
            level_range,
        })
    }

    /// Draws a marker at `at` (start: [`Marker::Circle`], goal: [`Marker::Star`]).
    pub fn marker(&mut self, at: C64, marker: Marker, style: MarkerStyle) -> &mut Figure {
        self.push(Item::Marker { at, marker, style })
    }

    /// Writes `text` next to the point `at`.
    pub fn label(&mut self, at: C64, text: impl Into<String>, style: TextStyle) -> &mut Figure {
        self.push(Item::Label {
            at,
            text: text.into(),
            style,
        })
    }

    /// Adds a legend line; the legend is drawn when it has at least one entry.
    pub fn legend_entry(&mut self, label: impl Into<String>, key: LegendKey) -> &mut Figure {
        self.legend.push(LegendEntry {
            label: label.into(),
            key,
        });
        self
    }

    fn push(&mut self, item: Item) -> &mut Figure {
        self.items.push(item);
        self
    }

    /// The figure as a standalone SVG document.
    pub fn to_svg_string(&self) -> Result<String, PlotError> {
        render::figure_svg(self)
    }

    /// The figure as PNG bytes, rendered from its SVG at the figure's PNG scale.
    pub fn to_png_bytes(&self) -> Result<Vec<u8>, PlotError> {
        raster::svg_to_png(&self.to_svg_string()?, self.png_scale)
    }

    /// Writes `dir/stem.svg` and `dir/stem.png`. Both are rendered in memory first, so a drawing
    /// error writes nothing; each file is written to a temporary name in `dir`, synced and
    /// renamed into place, so a failure never leaves a partial file under the final name.
    pub fn save(&self, dir: &Path, stem: &str) -> Result<SavedFiles, PlotError> {
        save_svg_and_png(&self.to_svg_string()?, self.png_scale, dir, stem)
    }
}

/// Writes an SVG document and its PNG rendering as `dir/stem.svg` and `dir/stem.png`.
///
/// Both are rendered in memory first, so a drawing or rendering error writes nothing; each
/// file is then written to a temporary name in `dir` and renamed into place, so a failed
/// write never leaves a partial file under the final name.
pub(crate) fn save_svg_and_png(
    svg: &str,
    png_scale: f32,
    dir: &Path,
    stem: &str,
) -> Result<SavedFiles, PlotError> {
    output::check_stem(stem)?;
    let png = raster::svg_to_png(svg, png_scale)?;
    let files = SavedFiles {
        svg: dir.join(format!("{stem}.svg")),
        png: dir.join(format!("{stem}.png")),
    };
    output::write_atomic(&files.svg, svg.as_bytes())?;
    output::write_atomic(&files.png, &png)?;
    Ok(files)
}
