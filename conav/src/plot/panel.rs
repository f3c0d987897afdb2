//! Several figures in one image, in a grid of rows and columns (e.g. the workspace after each
//! step of a sweep), with an optional overall title.

use super::figure::{SavedFiles, save_svg_and_png};
use super::layout::{Layout, MARGIN, TITLE_HEIGHT};
use super::render::{self, SUPERSAMPLE};
use super::{Figure, PlotError, raster};
use std::path::Path;

/// A grid of figures drawn side by side, row by row; each keeps its own size, axes and title.
#[derive(Clone, Debug)]
pub struct Panel<'a> {
    figures: &'a [Figure],
    columns: usize,
    title: Option<String>,
    png_scale: f32,
}

/// Where each figure goes, in output pixels.
struct PanelLayout {
    size: (u32, u32),
    cells: Vec<(u32, u32, Layout)>,
}

impl<'a> Panel<'a> {
    /// `figures` in rows of `columns` (the last row may be shorter).
    ///
    /// # Panics
    /// If `figures` is empty or `columns` is 0.
    pub fn new(figures: &'a [Figure], columns: usize) -> Panel<'a> {
        assert!(!figures.is_empty(), "a panel needs at least one figure");
        assert!(columns > 0, "a panel needs at least one column");
        Panel {
            figures,
            columns,
            title: None,
            png_scale: 1.0,
        }
    }

    /// Sets the title above the whole panel.
    pub fn title(mut self, title: impl Into<String>) -> Panel<'a> {
        self.title = Some(title.into());
        self
    }

    /// Renders the PNG at `scale` × the SVG's pixel size (default 1).
    ///
    /// # Panics
    /// If `scale` is not in (0, 8].
    pub fn png_scale(mut self, scale: f32) -> Panel<'a> {
        assert!(
            scale > 0.0 && scale <= 8.0,
            "PNG scale {scale} is outside (0, 8]"
        );
        self.png_scale = scale;
        self
    }

    fn layout(&self) -> PanelLayout {
        let layouts: Vec<Layout> = self.figures.iter().map(Layout::of).collect();
        let rows = self.figures.len().div_ceil(self.columns);
        let mut col_w = vec![0u32; self.columns];
        let mut row_h = vec![0u32; rows];
        for (k, l) in layouts.iter().enumerate() {
            let (w, h) = l.size_px();
            col_w[k % self.columns] = col_w[k % self.columns].max(w);
            row_h[k / self.columns] = row_h[k / self.columns].max(h);
        }
        let top = match self.title {
            Some(_) => (MARGIN + TITLE_HEIGHT).ceil() as u32,
            None => 0,
        };
        let offset = |sizes: &[u32], n: usize| sizes[..n].iter().sum::<u32>();
        let cells = layouts
            .into_iter()
            .enumerate()
            .map(|(k, l)| {
                let (c, r) = (k % self.columns, k / self.columns);
                (offset(&col_w, c), top + offset(&row_h, r), l)
            })
            .collect();
        PanelLayout {
            size: (col_w.iter().sum(), top + row_h.iter().sum::<u32>()),
            cells,
        }
    }

    /// The output size (width, height) in pixels.
    pub fn size_px(&self) -> (u32, u32) {
        self.layout().size
    }

    /// The panel as a standalone SVG document.
    pub fn to_svg_string(&self) -> Result<String, PlotError> {
        for fig in self.figures {
            render::validate(fig)?;
        }
        let layout = self.layout();
        render::svg_document(layout.size, |root| {
            if let Some(title) = &self.title {
                render::draw_title(root, title, 0.5 * layout.size.0 as f64)?;
            }
            for (fig, (x, y, l)) in self.figures.iter().zip(&layout.cells) {
                let (w, h) = l.size_px();
                let cell = root.clone().shrink(
                    (x * SUPERSAMPLE, y * SUPERSAMPLE),
                    (w * SUPERSAMPLE, h * SUPERSAMPLE),
                );
                render::draw_figure(fig, l, &cell)?;
            }
            Ok(())
        })
    }

    /// The panel as PNG bytes.
    pub fn to_png_bytes(&self) -> Result<Vec<u8>, PlotError> {
        raster::svg_to_png(&self.to_svg_string()?, self.png_scale)
    }

    /// Writes `dir/stem.svg` and `dir/stem.png`, each atomically, as [`Figure::save`] does.
    pub fn save(&self, dir: &Path, stem: &str) -> Result<SavedFiles, PlotError> {
        save_svg_and_png(&self.to_svg_string()?, self.png_scale, dir, stem)
    }
}
