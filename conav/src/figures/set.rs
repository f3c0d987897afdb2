//! [`FigureSet`]: figures owned together and drawn side by side. A [`Panel`] only borrows its
//! figures, so functions that make several figures return this and the caller asks for the panel.

use crate::plot::{Figure, Panel, PlotError, SavedFiles};
use std::path::Path;

/// Several figures in a grid of `columns`, with an optional overall title.
#[derive(Clone, Debug)]
pub struct FigureSet {
    pub figures: Vec<Figure>,
    pub columns: usize,
    pub title: Option<String>,
}

impl FigureSet {
    /// The figures as one panel (rows of `columns`).
    ///
    /// # Panics
    /// If there are no figures or `columns` is 0.
    pub fn panel(&self) -> Panel<'_> {
        let panel = Panel::new(&self.figures, self.columns);
        match &self.title {
            Some(title) => panel.title(title.clone()),
            None => panel,
        }
    }

    /// Writes the panel as `dir/stem.svg` and `dir/stem.png` (see [`Panel::save`]).
    pub fn save(&self, dir: &Path, stem: &str) -> Result<SavedFiles, PlotError> {
        self.panel().save(dir, stem)
    }
}
