//! SVG → PNG: the figure's SVG document is parsed by usvg (with the embedded font) and drawn
//! anti-aliased by resvg into a tiny-skia pixmap, so the PNG shows exactly what the SVG shows.

use super::{PlotError, font};
use resvg::{tiny_skia, usvg};

/// Renders `svg` at `scale` × its nominal size and encodes it as PNG.
pub(crate) fn svg_to_png(svg: &str, scale: f32) -> Result<Vec<u8>, PlotError> {
    let options = usvg::Options {
        font_family: font::default_family().to_string(),
        fontdb: font::database(),
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_str(svg, &options).map_err(|e| PlotError::Svg(e.to_string()))?;
    let size = tree.size();
    let (w, h) = (
        (size.width() * scale).round() as u32,
        (size.height() * scale).round() as u32,
    );
    let mut pixmap = tiny_skia::Pixmap::new(w, h)
        .ok_or_else(|| PlotError::Png(format!("cannot allocate a {w}×{h} pixel image")))?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    pixmap
        .encode_png()
        .map_err(|e| PlotError::Png(e.to_string()))
}
