//! The font embedded in the binary (DejaVu Sans 2.37, see `assets/fonts/LICENSE-DejaVu.txt`).
//!
//! plotters needs it registered to lay out text, the layout code measures text with it
//! (ab_glyph advances and kerning), and the PNG renderer draws the SVG's text with it (usvg's
//! font database holds only this face), so layout and glyphs agree and no system font is ever
//! consulted. The SVG names the family "DejaVu Sans, sans-serif", so a browser without DejaVu
//! falls back to its own sans-serif.

use ab_glyph::{Font, FontRef};
use resvg::usvg::fontdb;
use std::sync::{Arc, OnceLock};

/// The CSS font-family list written into the SVG, also the name registered with plotters.
pub(crate) const FAMILY: &str = "DejaVu Sans, sans-serif";

/// The family name inside the font file.
const FACE_NAME: &str = "DejaVu Sans";

/// The font file (≈ 740 KiB).
static DEJAVU_SANS: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");

/// The embedded face, parsed once. It is a constant of the build, so a parse failure is a
/// corrupt build, not a runtime condition.
fn face() -> &'static FontRef<'static> {
    static FACE: OnceLock<FontRef<'static>> = OnceLock::new();
    FACE.get_or_init(|| {
        FontRef::try_from_slice(DEJAVU_SANS).expect("the embedded DejaVu Sans is a valid font")
    })
}

/// Registers the embedded font with plotters, once per process (plotters keeps a global font
/// table: the one piece of global state this module needs).
pub(crate) fn register_with_plotters() {
    static REGISTERED: OnceLock<()> = OnceLock::new();
    REGISTERED.get_or_init(|| {
        // Validated by `face()`; plotters parses the same bytes the same way.
        face();
        if plotters::style::register_font(FAMILY, plotters::style::FontStyle::Normal, DEJAVU_SANS)
            .is_err()
        {
            unreachable!("plotters rejected the embedded font that ab_glyph accepted");
        }
    });
}

/// The advance width of `text` at font size `em` (pixels per em), with kerning.
pub(crate) fn text_width(text: &str, em: f64) -> f64 {
    let font = face();
    let units_per_em = font.units_per_em().unwrap_or(2048.0) as f64;
    let mut width = 0.0f64;
    let mut prev = None;
    for c in text.chars() {
        let g = font.glyph_id(c);
        width += font.h_advance_unscaled(g) as f64;
        if let Some(p) = prev {
            width += font.kern_unscaled(p, g) as f64;
        }
        prev = Some(g);
    }
    width / units_per_em * em
}

/// A font database holding only the embedded face, with every generic family mapped to it.
pub(crate) fn database() -> Arc<fontdb::Database> {
    static DB: OnceLock<Arc<fontdb::Database>> = OnceLock::new();
    DB.get_or_init(|| {
        let mut db = fontdb::Database::new();
        db.load_font_data(DEJAVU_SANS.to_vec());
        db.set_sans_serif_family(FACE_NAME);
        db.set_serif_family(FACE_NAME);
        db.set_monospace_family(FACE_NAME);
        Arc::new(db)
    })
    .clone()
}

/// The family the PNG renderer uses when the SVG names none.
pub(crate) fn default_family() -> &'static str {
    FACE_NAME
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_embedded_font_measures_text() {
        let w = super::text_width("0.5", 10.0);
        // DejaVu Sans digits advance 0.636 em, the period 0.318 em.
        assert!((w - 15.9).abs() < 0.1, "width {w}");
        super::register_with_plotters();
        assert!(super::database().len() == 1);
    }
}
