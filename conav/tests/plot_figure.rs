//! Figures end to end: the SVG's elements, the PNG's size and pixels, panels, input errors,
//! and a demo workspace figure written to the temp directory for inspection.

use conav::C64;
use conav::plot::*;
use resvg::tiny_skia::Pixmap;
use resvg::usvg;
use std::f64::consts::TAU;
use std::path::PathBuf;

fn circle(c: C64, r: f64, n: usize) -> Vec<C64> {
    (0..n)
        .map(|k| c + C64::from_polar(r, k as f64 * TAU / n as f64))
        .collect()
}

/// The demo scene: a unit-disk workspace with two disk obstacles.
const OBSTACLES: [(f64, f64, f64); 2] = [(-0.35, 0.2, 0.22), (0.3, -0.35, 0.16)];
const GOAL: C64 = C64::new(0.55, 0.45);

/// A Koditschek–Rimon navigation function on the demo sphere world (κ = 3), NaN outside.
fn navigation(z: C64) -> f64 {
    let mut beta = 1.0 - z.norm_sqr();
    for (x, y, r) in OBSTACLES {
        beta *= (z - C64::new(x, y)).norm_sqr() - r * r;
    }
    if beta <= 0.0 || z.norm() >= 1.0 {
        return f64::NAN;
    }
    let d2 = (z - GOAL).norm_sqr();
    d2 / (d2.powi(3) + beta).powf(1.0 / 3.0)
}

/// Normalised gradient descent on `navigation` with central differences.
fn descend(start: C64, steps: usize, h: f64) -> Vec<C64> {
    let mut z = start;
    let mut path = vec![z];
    for _ in 0..steps {
        let e = 1e-6;
        let g = C64::new(
            navigation(z + e) - navigation(z - e),
            navigation(z + C64::new(0.0, e)) - navigation(z - C64::new(0.0, e)),
        ) / (2.0 * e);
        let gn = g.norm();
        if gn.is_nan() || gn <= 1e-12 || (z - GOAL).norm() < h {
            break;
        }
        z -= g / gn * h;
        path.push(z);
    }
    path.push(GOAL);
    path
}

fn demo_figure() -> Figure {
    let bounds = Bounds::square(C64::new(0.0, 0.0), 1.08).unwrap();
    let mut fig = Figure::new(bounds, 560)
        .title("Workspace and navigation function")
        .legend_position(LegendPosition::LowerLeft);
    let field = ScalarGrid::sample(&bounds, 300, 300, navigation);
    let levels: Vec<f64> = (1..=14).map(|k| k as f64 / 15.0).collect();
    fig.fill_outside(&circle(C64::new(0.0, 0.0), 1.0, 400), Fill::EXTERIOR)
        .contours(&field, &levels, ContourStyle::default());
    for (x, y, r) in OBSTACLES {
        fig.filled_closed_curve(&circle(C64::new(x, y), r, 200), Fill::OBSTACLE);
    }
    let starts = [C64::new(-0.75, -0.35), C64::new(-0.1, 0.75)];
    for (i, &s) in starts.iter().enumerate() {
        fig.polyline(&descend(s, 4000, 0.002), Stroke::trajectory(i))
            .marker(s, Marker::Circle, MarkerStyle::new(palette(i), 7.0))
            .legend_entry(
                format!("trajectory {}", i + 1),
                LegendKey::Line(Stroke::trajectory(i)),
            );
    }
    let gold = MarkerStyle::new(Color::rgb(0xff, 0xc4, 0x00), 12.0);
    fig.marker(GOAL, Marker::Star, gold)
        .label(
            GOAL,
            "goal",
            TextStyle::new(Color::BLACK, 11.0, Placement::Above).with_offset(8.0),
        )
        .legend_entry(
            "start",
            LegendKey::Marker(Marker::Circle, MarkerStyle::new(Color::DARK_GREY, 7.0)),
        )
        .legend_entry("goal", LegendKey::Marker(Marker::Star, gold))
        .legend_entry("obstacle", LegendKey::Area(Fill::OBSTACLE));
    fig
}

fn out_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("conav-plot-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn demo_figure_saves_svg_and_png() {
    let fig = demo_figure();
    let dir = std::env::temp_dir().join("conav-plot-demo");
    std::fs::create_dir_all(&dir).unwrap();
    let saved = fig.save(&dir, "workspace").expect("save the demo figure");
    let svg = std::fs::read_to_string(&saved.svg).unwrap();
    let png = Pixmap::decode_png(&std::fs::read(&saved.png).unwrap()).expect("decode the PNG");
    assert_eq!((png.width(), png.height()), fig.size_px());
    assert!(svg.contains("Workspace and navigation function"));
    for label in ["trajectory 1", "trajectory 2", "start", "goal", "obstacle"] {
        assert!(
            svg.contains(&format!(">\n{label}\n<")),
            "legend text {label:?}"
        );
    }
    let scaled = fig.clone().png_scale(2.0).to_png_bytes().unwrap();
    let scaled = Pixmap::decode_png(&scaled).unwrap();
    let (w, h) = fig.size_px();
    assert_eq!((scaled.width(), scaled.height()), (2 * w, 2 * h));
}

/// Counts elements named `tag` whose attribute `attr` equals `value` (any, if `None`).
fn count(svg: &str, tag: &str, attr: Option<(&str, &str)>) -> usize {
    let doc = usvg::roxmltree::Document::parse(svg).expect("the SVG is well-formed XML");
    doc.descendants()
        .filter(|n| n.tag_name().name() == tag)
        .filter(|n| attr.is_none_or(|(a, v)| n.attribute(a) == Some(v)))
        .count()
}

#[test]
fn svg_holds_the_expected_elements() {
    let bounds = Bounds::new(C64::new(-1.0, -0.5), C64::new(1.0, 0.5)).unwrap();
    let mut fig = Figure::new(bounds, 400).title("Two lines");
    let red = Color::rgb(0xaa, 0x00, 0x00);
    let obstacle = Fill::solid(Color::rgb(0x80, 0x80, 0x80)).with_edge(Stroke::new(red, 1.0));
    fig.filled_closed_curve(&circle(C64::new(0.0, 0.0), 0.3, 64), obstacle)
        .polyline(
            &[C64::new(-0.9, -0.4), C64::new(0.9, 0.4)],
            Stroke::trajectory(0),
        )
        .polyline(
            &[C64::new(-0.9, 0.4), C64::new(0.9, -0.4)],
            Stroke::trajectory(1),
        )
        .marker(C64::new(0.5, 0.0), Marker::Disk, MarkerStyle::new(red, 6.0));
    let svg = fig.to_svg_string().unwrap();

    let stroke = |c: Color| format!("#{:02X}{:02X}{:02X}", c.r, c.g, c.b);
    let lines = |c| count(&svg, "polyline", Some(("stroke", &stroke(c))));
    assert_eq!(lines(palette(0)), 1, "first trajectory");
    assert_eq!(lines(palette(1)), 1, "second trajectory");
    assert_eq!(lines(red), 1, "obstacle edge");
    assert_eq!(
        count(&svg, "polygon", Some(("fill", "#808080"))),
        1,
        "obstacle fill"
    );
    assert_eq!(
        count(&svg, "circle", Some(("fill", &stroke(red)))),
        1,
        "marker"
    );
    assert!(
        count(&svg, "text", None) >= 2 + 5 + 3,
        "title, axis labels and tick labels"
    );
    assert!(svg.contains(r#"font-family="DejaVu Sans, sans-serif""#));

    // Output size in the attributes, drawing units in the viewBox; equal aspect ratio.
    let (w, h) = fig.size_px();
    assert_eq!(w, 400);
    assert!(svg.starts_with(&format!(
        r#"<svg width="{w}" height="{h}" viewBox="0 0 {} {}""#,
        8 * w,
        8 * h
    )));
    let (x0, y0) = fig.to_pixel(C64::new(-1.0, -0.5));
    let (x1, y1) = fig.to_pixel(C64::new(1.0, 0.5));
    let ratio = (x1 - x0) / (y0 - y1);
    assert!(
        (ratio - 2.0).abs() < 1e-12,
        "x:y pixel ratio {ratio} for a 2:1 world"
    );

    let tree = usvg::Tree::from_str(&svg, &usvg::Options::default()).expect("usvg parses the SVG");
    assert_eq!(
        (tree.size().width(), tree.size().height()),
        (w as f32, h as f32)
    );
}

#[test]
fn png_shows_filled_obstacles_and_exterior() {
    let fig = demo_figure();
    let png = Pixmap::decode_png(&fig.to_png_bytes().unwrap()).unwrap();
    let (w, h) = fig.size_px();
    assert_eq!((png.width(), png.height()), (w, h));
    let rgb = |(x, y): (f64, f64)| {
        let p = png.pixel(x as u32, y as u32).unwrap();
        (p.red(), p.green(), p.blue())
    };
    // Every pixel well inside the first obstacle is the obstacle grey.
    let (cx, cy, r) = OBSTACLES[0];
    let (px, py) = fig.to_pixel(C64::new(cx, cy));
    let r_px = fig.to_pixel(C64::new(cx + r, cy)).0 - px;
    let (mut inside, mut grey) = (0, 0);
    for dy in -(r_px as i32)..=(r_px as i32) {
        for dx in -(r_px as i32)..=(r_px as i32) {
            if ((dx * dx + dy * dy) as f64).sqrt() < 0.8 * r_px {
                inside += 1;
                let c = rgb((px + dx as f64, py + dy as f64));
                grey += (c == (0xbd, 0xbd, 0xbd)) as usize;
            }
        }
    }
    assert!(inside > 500, "obstacle covers only {inside} pixels");
    assert_eq!(
        grey, inside,
        "{grey} of {inside} obstacle pixels are obstacle grey"
    );
    // The exterior corner is shaded; a free point in the workspace is white.
    assert_eq!(rgb(fig.to_pixel(C64::new(1.0, -1.0))), (0xe4, 0xe4, 0xe4));
    assert_eq!(rgb(fig.to_pixel(C64::new(0.0, -0.9))), (255, 255, 255));
    // Text was rendered (the embedded font): the title row has dark pixels.
    let dark = (0..w)
        .flat_map(|x| (0..20).map(move |y| (x, y)))
        .filter(|&(x, y)| png.pixel(x, y).unwrap().red() < 100)
        .count();
    assert!(dark > 100, "only {dark} dark pixels in the title row");
}

#[test]
fn exterior_fill_is_clipped_to_the_plot_when_the_boundary_leaves_it() {
    // Zoomed in on the right half of the unit disk: the outer circle crosses the frame.
    let b = Bounds::new(C64::new(0.3, -0.4), C64::new(1.2, 0.9)).unwrap();
    let mut fig = Figure::new(b, 300);
    fig.fill_outside(&circle(C64::new(0.0, 0.0), 1.0, 300), Fill::EXTERIOR)
        .polyline(
            &[C64::new(0.5, 0.0), C64::new(2.0, 0.5)],
            Stroke::new(Color::BLACK, 3.0),
        );
    let png = Pixmap::decode_png(&fig.to_png_bytes().unwrap()).unwrap();
    let rgb = |p: C64| {
        let (x, y) = fig.to_pixel(p);
        let c = png.pixel(x as u32, y as u32).unwrap();
        (c.red(), c.green(), c.blue())
    };
    assert_eq!(
        rgb(C64::new(1.1, 0.8)),
        (0xe4, 0xe4, 0xe4),
        "outside the disk"
    );
    assert_eq!(
        rgb(C64::new(1.15, -0.35)),
        (0xe4, 0xe4, 0xe4),
        "outside the disk"
    );
    assert_eq!(rgb(C64::new(0.5, -0.2)), (255, 255, 255), "inside the disk");
    assert_eq!(
        rgb(C64::new(0.35, 0.85)),
        (255, 255, 255),
        "inside the disk"
    );
    // Nothing spills into the margins: the corner of the image and the area right of the frame
    // where the line would continue are white.
    let (w, _) = fig.size_px();
    // The line leaves through the right edge at y = 0.7/3.
    let (x_frame, y_exit) = fig.to_pixel(C64::new(1.2, 0.7 / 3.0));
    let c = png.pixel(x_frame as u32 - 2, y_exit as u32).unwrap();
    assert!(c.red() < 80, "the line reaches the frame");
    for (x, y) in [(1, 1), (w - 2, y_exit as u32), (w - 2, 1)] {
        let c = png.pixel(x, y).unwrap();
        assert_eq!(
            (c.red(), c.green(), c.blue()),
            (255, 255, 255),
            "margin pixel ({x}, {y})"
        );
    }
}

#[test]
fn panel_places_figures_in_a_grid() {
    let figs: Vec<Figure> = (0..3)
        .map(|k| {
            let b = Bounds::square(C64::new(0.0, 0.0), 1.1).unwrap();
            let mut f = Figure::new(b, 240).title(format!("step {k}"));
            f.closed_curve(
                &circle(C64::new(0.0, 0.0), 1.0 - 0.2 * k as f64, 100),
                Stroke::OUTLINE,
            );
            f
        })
        .collect();
    let panel = Panel::new(&figs, 2).title("First sweep");
    let (w, h) = panel.size_px();
    let (fw, fh) = figs[0].size_px();
    assert_eq!(w, 2 * fw);
    assert!(
        h > 2 * fh,
        "two rows plus the title: {h} vs figure height {fh}"
    );
    let svg = panel.to_svg_string().unwrap();
    for k in 0..3 {
        assert!(
            svg.contains(&format!("step {k}")),
            "panel title of figure {k}"
        );
    }
    let png = Pixmap::decode_png(&panel.to_png_bytes().unwrap()).unwrap();
    assert_eq!((png.width(), png.height()), (w, h));
    let dir = out_dir("panel");
    panel.save(&dir, "sweep").unwrap();
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn non_finite_vertices_of_closed_curves_are_errors() {
    let b = Bounds::square(C64::new(0.0, 0.0), 1.0).unwrap();
    let mut fig = Figure::new(b, 300);
    fig.polyline(
        &[
            C64::new(0.0, 0.0),
            C64::new(f64::NAN, 0.0),
            C64::new(1.0, 1.0),
        ],
        Stroke::OUTLINE,
    );
    assert!(fig.to_svg_string().is_ok(), "NaN breaks a polyline");
    let mut tri = circle(C64::new(0.0, 0.0), 0.5, 3);
    tri[1] = C64::new(f64::INFINITY, 0.0);
    fig.filled_closed_curve(&tri, Fill::OBSTACLE);
    match fig.to_svg_string() {
        Err(PlotError::NonFinitePoint { item, index }) => {
            assert_eq!(index, 1);
            assert!(item.contains("item 1"), "{item}");
        }
        other => panic!("expected NonFinitePoint, got {other:?}"),
    }
    let mut fig = Figure::new(b, 300);
    fig.closed_curve(&[C64::new(0.0, 0.0), C64::new(1.0, 0.0)], Stroke::OUTLINE);
    assert!(matches!(
        fig.to_svg_string(),
        Err(PlotError::DegenerateCurve { points: 2, .. })
    ));
}

#[test]
fn saving_into_a_missing_directory_fails_and_leaves_nothing() {
    let fig = demo_figure();
    let missing = out_dir("missing").join("no-such-dir");
    match fig.save(&missing, "fig") {
        Err(PlotError::Write { path, .. }) => assert_eq!(path, missing.join("fig.svg")),
        other => panic!("expected a write error, got {other:?}"),
    }
    assert!(!missing.exists(), "save created {}", missing.display());
    std::fs::remove_dir_all(missing.parent().unwrap()).unwrap();
}

#[test]
fn a_failed_rename_leaves_no_temporary_file() {
    let fig = demo_figure();
    let dir = out_dir("blocked");
    // A directory where the PNG should go makes the final rename fail.
    std::fs::create_dir(dir.join("fig.png")).unwrap();
    let err = fig.save(&dir, "fig").unwrap_err();
    assert!(
        matches!(&err, PlotError::Write { path, .. } if path.ends_with("fig.png")),
        "{err}"
    );
    assert!(
        err.to_string().contains("fig.png"),
        "message names the file: {err}"
    );
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    // The SVG was complete and landed; the PNG did not, and no temporary remains.
    assert_eq!(names, vec!["fig.png".to_string(), "fig.svg".to_string()]);
    assert!(dir.join("fig.png").is_dir());
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn invalid_stems_are_rejected_before_writing() {
    let fig = demo_figure();
    let dir = out_dir("stem");
    for stem in ["", "a/b", "..", "x\\y"] {
        assert!(
            matches!(fig.save(&dir, stem), Err(PlotError::InvalidStem { .. })),
            "stem {stem:?}"
        );
    }
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
    std::fs::remove_dir_all(dir).unwrap();
}
