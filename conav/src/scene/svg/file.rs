//! An element of an SVG file as outline subpaths: usvg resolves the document (CSS, `<use>`,
//! units, basic shapes turned into paths, transforms), and what usvg passes over silently
//! (broken path data, dropped elements, groups) is named.
//!
//! Coordinates are the user units of the root `<svg>`: the element's transform and its
//! ancestors' (nested `<svg>` viewports included) are applied, the root's own mapping to the
//! viewport (its viewBox, e.g. mm drawn to px shown, and a `transform` on it) is not. usvg folds
//! that mapping into every absolute transform, so it is measured on a probe: an untransformed
//! path inserted as the root's first child, whose absolute transform is exactly the root mapping.
//! Shapes drawn through `<use>` have no id of their own in usvg's tree and cannot be read.
//!
//! usvg stores path data in f32 and has already turned arcs (also those of circles, ellipses
//! and rounded rects) into cubics with kurbo at a fixed tolerance of 0.1 user units, at least
//! four per ellipse: a circle of radius r comes out radially off by up to 2.7·10⁻⁴·r (at most
//! 0.1). The flattening tolerance holds with respect to those cubics.

use std::path::Path;

use kurbo::{Affine, Point};
use usvg::{self, roxmltree, tiny_skia_path};

use super::path_data::{Builder, Curve, Subpath, parse_path_data};
use super::{SvgProblem, check_tolerance, outline};
use crate::C64;

/// Elements usvg turns into a path.
const SHAPE_TAGS: [&str; 7] = [
    "path", "rect", "circle", "ellipse", "polygon", "polyline", "line",
];

/// How many of the file's ids an unknown-id message lists.
const LISTED_IDS: usize = 10;

/// The same as [`super::path_outline`] for the element with id `id` of the SVG file `path` (a
/// `<path>`, or a basic shape such as `<rect>`, `<circle>`, `<ellipse>`, `<polygon>` that usvg
/// turns into a path), with the element's full transform applied, in the user units of the root
/// `<svg>`.
pub(crate) fn file_outline(path: &Path, id: &str, tolerance: f64) -> Result<Vec<C64>, SvgProblem> {
    check_tolerance(tolerance)?;
    let bytes = std::fs::read(path).map_err(|source| SvgProblem::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let in_element = |problem| SvgProblem::Element {
        path: path.to_path_buf(),
        id: id.to_string(),
        problem: Box::new(problem),
    };
    let subpaths = element_subpaths(path, &bytes, id, &in_element)?;
    outline(subpaths, tolerance).map_err(in_element)
}

fn element_subpaths(
    file: &Path,
    bytes: &[u8],
    id: &str,
    in_element: &dyn Fn(SvgProblem) -> SvgProblem,
) -> Result<Vec<Subpath>, SvgProblem> {
    let not_svg = |message: String| SvgProblem::Svg {
        path: file.to_path_buf(),
        message,
    };
    let options = usvg::Options::default();
    // The same XML reading as usvg's, so positions found here are positions in its input.
    let xml_options = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..Default::default()
    };
    let xml = std::str::from_utf8(bytes)
        .ok()
        .and_then(|text| roxmltree::Document::parse_with_options(text, xml_options).ok());
    let Some(xml) = xml else {
        // usvg's message says what is wrong (not UTF-8, compressed, the XML error and where).
        let message = match usvg::Tree::from_data(bytes, &options) {
            Err(error) => error.to_string(),
            Ok(_) => "not well-formed XML".to_string(),
        };
        return Err(not_svg(message));
    };
    let root = xml.root_element();
    if root.tag_name().name() != "svg" {
        let tag = root.tag_name().name();
        return Err(not_svg(format!("its root element is <{tag}>, not <svg>")));
    }
    let ids: Vec<&str> = xml
        .descendants()
        .filter_map(|n| n.attribute("id"))
        .collect();
    let Some(element) = xml.descendants().find(|n| n.attribute("id") == Some(id)) else {
        return Err(SvgProblem::IdNotFound {
            path: file.to_path_buf(),
            id: id.to_string(),
            present: ids.iter().take(LISTED_IDS).map(|s| s.to_string()).collect(),
            total: ids.len(),
        });
    };
    let tag = element.tag_name().name().to_string();
    // usvg keeps the part of broken path data before the error, without a word; read it here
    // to say where it breaks.
    if let ("path", Some(d)) = (tag.as_str(), element.attribute("d")) {
        parse_path_data(d).map_err(in_element)?;
    }

    let mut probe = String::from("conav-root-user-space");
    while ids.contains(&probe.as_str()) {
        probe.push('_');
    }
    let text = xml.input_text();
    let probed = with_probe(text, root, &probe);
    let tree = usvg::Tree::from_str(probed.as_deref().unwrap_or(text), &options)
        .map_err(|error| not_svg(error.to_string()))?;
    let root_mapping = tree
        .node_by_id(&probe)
        .map_or(Affine::IDENTITY, |node| affine(node.abs_transform()));
    match tree.node_by_id(id) {
        Some(usvg::Node::Path(shape)) => {
            let to_user = root_mapping.inverse() * affine(shape.abs_transform());
            Ok(subpaths_of(shape.data(), to_user))
        }
        None if SHAPE_TAGS.contains(&tag.as_str()) => Err(SvgProblem::NoDrawablePath {
            path: file.to_path_buf(),
            id: id.to_string(),
            tag,
        }),
        // A group, `<use>`, text or image, or an element usvg does not draw at all.
        _ => Err(SvgProblem::NotAShape {
            path: file.to_path_buf(),
            id: id.to_string(),
            tag,
        }),
    }
}

/// `text` with an untransformed path `probe_id` as the first child of the root element, or
/// `None` if the root is empty (`<svg …/>`: no element to read, no mapping to measure).
fn with_probe(text: &str, root: roxmltree::Node, probe_id: &str) -> Option<String> {
    let range = root.range();
    let bytes = text.as_bytes();
    // The end of the start tag: the first `>` outside a quoted attribute value.
    let mut quote = None;
    let mut tag_end = None;
    for i in range.clone() {
        match (quote, bytes[i]) {
            (Some(q), c) if c == q => quote = None,
            (Some(_), _) => {}
            (None, c @ (b'"' | b'\'')) => quote = Some(c),
            (None, b'>') => {
                tag_end = Some(i);
                break;
            }
            (None, _) => {}
        }
    }
    let tag_end = tag_end?;
    if bytes[tag_end - 1] == b'/' {
        return None;
    }
    // Its own xmlns: the root may use a prefix (`<svg:svg>`).
    let probe = format!(
        r#"<path xmlns="http://www.w3.org/2000/svg" id="{probe_id}" d="M0 0 L1 0 L0 1 Z"/>"#
    );
    let mut probed = String::with_capacity(text.len() + probe.len());
    probed.push_str(&text[..=tag_end]);
    probed.push_str(&probe);
    probed.push_str(&text[tag_end + 1..]);
    Some(probed)
}

fn affine(t: tiny_skia_path::Transform) -> Affine {
    // tiny-skia maps x' = sx·x + kx·y + tx, y' = ky·x + sy·y + ty; kurbo's [a b c d e f] maps
    // x' = a·x + c·y + e, y' = b·x + d·y + f.
    let c = [t.sx, t.ky, t.kx, t.sy, t.tx, t.ty].map(f64::from);
    Affine::new(c)
}

/// usvg's path data mapped by `to_user`, as subpaths; segments are numbered as usvg stores them.
fn subpaths_of(data: &tiny_skia_path::Path, to_user: Affine) -> Vec<Subpath> {
    use tiny_skia_path::PathSegment as S;
    let at = |p: tiny_skia_path::Point| to_user * Point::new(f64::from(p.x), f64::from(p.y));
    let mut b = Builder::default();
    for (index, segment) in data.segments().enumerate() {
        let number = index + 1;
        match segment {
            S::MoveTo(p) => b.move_to(number, at(p)),
            S::LineTo(p) => b.push(number, 'L', Curve::Line(at(p))),
            S::QuadTo(p1, p) => b.push(number, 'Q', Curve::Quad(at(p1), at(p))),
            S::CubicTo(p1, p2, p) => b.push(number, 'C', Curve::Cubic(at(p1), at(p2), at(p))),
            S::Close => b.close(),
        }
    }
    b.subpaths
}

#[cfg(test)]
mod tests {
    use super::*;
    // Through the module's API, as the scene reads it.
    use crate::scene::svg::file_outline;

    /// A directory of its own under the system's temporary one, removed on drop (also when a
    /// test fails).
    struct TempDir(std::path::PathBuf);

    impl TempDir {
        fn new(name: &str) -> TempDir {
            let dir = std::env::temp_dir().join(format!("conav-svg-{name}-{}", std::process::id()));
            std::fs::create_dir_all(&dir).expect("temporary directory");
            TempDir(dir)
        }

        fn write(&self, name: &str, text: &str) -> std::path::PathBuf {
            let path = self.0.join(name);
            std::fs::write(&path, text).expect("temporary file");
            path
        }
    }

    impl Drop for TempDir {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    /// Drawn at 2 px per user unit (viewBox 100 in a 200 px viewport), which the outlines must
    /// not show.
    const PLAN: &str = r##"<?xml version="1.0" encoding="UTF-8"?>
<svg xmlns="http://www.w3.org/2000/svg" width="200" height="200" viewBox="0 0 100 100">
  <g id="layer" transform="translate(10,0)">
    <path id="plan" transform="translate(2,3) scale(2)" d="M0 0 H1 V1 H0 Z"/>
  </g>
  <rect id="box" x="1" y="2" width="3" height="4" fill="none" stroke="black"/>
  <circle id="disc" cx="50" cy="50" r="20"/>
  <polygon id="tri" points="0,0 4,0 0,3"/>
  <rect id="flat" x="0" y="0" width="0" height="4"/>
  <path id="broken" d="M0 0 L1 1 L2 x Z"/>
  <path id="two" d="M0 0 H1 V1 Z M2 2 H3 V3 Z"/>
  <polyline id="open" points="0,0 1,0 1,1"/>
  <text id="label" x="0" y="0">hi</text>
  <defs><path id="hidden" d="M0 0 H1 V1 Z"/></defs>
</svg>
"##;

    fn c64s(points: &[(f64, f64)]) -> Vec<C64> {
        points.iter().map(|&(x, y)| C64::new(x, y)).collect()
    }

    #[test]
    fn elements_come_with_their_transforms_in_user_units() {
        let dir = TempDir::new("elements");
        let file = dir.write("plan.svg", PLAN);
        let outline = |id| file_outline(&file, id, 1e-3).unwrap_or_else(|e| panic!("{id}: {e}"));
        // translate(10,0) · translate(2,3) · scale(2) of the unit square.
        let plan = c64s(&[(12.0, 3.0), (14.0, 3.0), (14.0, 5.0), (12.0, 5.0)]);
        assert_eq!(outline("plan"), plan);
        let rect = c64s(&[(1.0, 2.0), (4.0, 2.0), (4.0, 6.0), (1.0, 6.0)]);
        assert_eq!(outline("box"), rect);
        assert_eq!(outline("tri"), c64s(&[(0.0, 0.0), (4.0, 0.0), (0.0, 3.0)]));
        // usvg's quarter-arc cubics are radially off by up to 2.7e-4·r.
        let disc = outline("disc");
        let off = disc
            .iter()
            .map(|z| ((z - C64::new(50.0, 50.0)).norm() - 20.0).abs())
            .fold(0.0, f64::max);
        assert!(
            off <= 2.8e-4 * 20.0 + 1e-3,
            "circle points up to {off:.2e} off radius 20"
        );
    }

    #[test]
    fn file_problems_are_named() {
        let dir = TempDir::new("problems");
        let file = dir.write("plan.svg", PLAN);
        let problem = |id| match file_outline(&file, id, 1e-3) {
            Ok(points) => panic!("{id} gave {} points", points.len()),
            Err(problem) => problem,
        };
        let missing = problem("nowhere");
        assert!(
            matches!(&missing, SvgProblem::IdNotFound { present, total: 11, .. }
                if present.len() == LISTED_IDS && present[0] == "layer"),
            "{missing:?}"
        );
        assert!(missing.to_string().contains("\"plan\""), "{missing}");
        for (id, tag) in [("layer", "g"), ("label", "text")] {
            let p = problem(id);
            assert!(
                matches!(&p, SvgProblem::NotAShape { tag: t, .. } if t == tag),
                "{p:?}"
            );
        }
        for id in ["flat", "hidden"] {
            let p = problem(id);
            assert!(
                matches!(p, SvgProblem::NoDrawablePath { .. }),
                "{id}: {p:?}"
            );
        }
        let inner = |p: SvgProblem| match p {
            SvgProblem::Element { problem, .. } => *problem,
            other => panic!("not an element problem: {other:?}"),
        };
        let broken = inner(problem("broken"));
        assert!(matches!(broken, SvgProblem::Syntax { .. }), "{broken:?}");
        let two = inner(problem("two"));
        assert!(matches!(two, SvgProblem::Subpaths { count: 2 }), "{two:?}");
        let open = inner(problem("open"));
        assert!(matches!(open, SvgProblem::NotClosed { .. }), "{open:?}");

        let absent = dir.0.join("absent.svg");
        let io = file_outline(&absent, "plan", 1e-3).expect_err("no file");
        assert!(matches!(io, SvgProblem::Io { .. }), "{io:?}");
        for (name, text) in [("bad.svg", "<svg><path</svg>"), ("html.svg", "<html/>")] {
            let bad = file_outline(&dir.write(name, text), "plan", 1e-3).expect_err(name);
            assert!(matches!(bad, SvgProblem::Svg { .. }), "{name}: {bad:?}");
        }
        let bad_tolerance = file_outline(&file, "plan", -1.0).expect_err("tolerance");
        assert!(
            matches!(bad_tolerance, SvgProblem::BadTolerance(_)),
            "{bad_tolerance:?}"
        );
    }
}
