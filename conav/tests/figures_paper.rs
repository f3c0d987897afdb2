//! The paper's figures from the shipped scenes: each renders to SVG and PNG (written to the temp
//! directory `conav-figures` for inspection), with one polyline per trajectory, the contour
//! levels drawn, and the panels holding the expected number of figures.

use conav::conformal::KoebeParams;
use conav::figures::*;
use conav::mission::{Mission, RobotRun};
use conav::plot::{Color, Figure, palette};
use resvg::tiny_skia::Pixmap;
use resvg::usvg;
use std::path::PathBuf;

mod support;
use support::{default_map as build, shipped_scene as load};

fn out_dir() -> PathBuf {
    let dir = std::env::temp_dir().join("conav-figures");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn hex(c: Color) -> String {
    format!("#{:02X}{:02X}{:02X}", c.r, c.g, c.b)
}

/// Number of `polyline` elements stroked in `color` with width `width` (legend keys are drawn
/// with the same stroke, so they count too).
fn polylines(svg: &str, color: Color) -> usize {
    let doc = usvg::roxmltree::Document::parse(svg).expect("well-formed SVG");
    doc.descendants()
        .filter(|n| n.tag_name().name() == "polyline")
        .filter(|n| n.attribute("stroke") == Some(hex(color).as_str()))
        .count()
}

/// Saves `fig`, checks the PNG decodes at the figure's size, returns the SVG text.
fn save(fig: &Figure, stem: &str) -> String {
    let saved = fig
        .save(&out_dir(), stem)
        .unwrap_or_else(|e| panic!("{stem}: {e}"));
    let png = Pixmap::decode_png(&std::fs::read(&saved.png).unwrap()).expect("PNG decodes");
    assert_eq!((png.width(), png.height()), fig.size_px(), "{stem}");
    println!("{stem}: {}", saved.png.display());
    std::fs::read_to_string(&saved.svg).unwrap()
}

fn runs(mission: &Mission<'_>) -> Vec<RobotRun> {
    let runs = mission.run().unwrap();
    assert!(runs.iter().all(|r| r.summary.reached_goal));
    runs
}

/// One trajectory per colour (plus its legend key), no other polyline in a trajectory colour.
fn check_trajectories(svg: &str, colors: &[Color], stem: &str) {
    for (i, &c) in colors.iter().enumerate() {
        let count = polylines(svg, c);
        assert_eq!(
            count,
            2,
            "{stem}: robots[{i}] has {count} polylines in {}",
            hex(c)
        );
    }
    let extra = palette(colors.len());
    if !colors.contains(&extra) {
        assert_eq!(polylines(svg, extra), 0, "{stem}: no extra trajectory");
    }
}

/// Contour lines are drawn in viridis colours by level: count the distinct stroke colours of
/// polylines other than the trajectories' and the outlines'.
fn check_contours(svg: &str, levels: usize, trajectory: &[Color], stem: &str) {
    let doc = usvg::roxmltree::Document::parse(svg).expect("well-formed SVG");
    let skip: Vec<String> = trajectory
        .iter()
        .chain(&[Color::DARK_GREY, Color::BLACK])
        .map(|&c| hex(c))
        .collect();
    let mut colors: Vec<&str> = doc
        .descendants()
        .filter(|n| n.tag_name().name() == "polyline")
        .filter_map(|n| n.attribute("stroke"))
        .filter(|s| !skip.iter().any(|k| k == s))
        .collect();
    colors.sort_unstable();
    colors.dedup();
    assert!(
        colors.len() >= levels - 1,
        "{stem}: {} contour colours for {levels} levels: {colors:?}",
        colors.len()
    );
}

#[test]
fn workspace_and_sphere_world_figures_of_paper_fig2() {
    let scene = load("paper-fig2.toml");
    let map = build(&scene);
    let mission = Mission::from_scene(&map, &scene).unwrap();
    let runs = runs(&mission);
    let params = NavigationFigureParams::default();
    let nav = mission.navigation();

    let fig = workspace_figure(nav, &runs, &params).unwrap();
    let svg = save(&fig, "paper-fig2-workspace");
    let colors: Vec<Color> = (0..4).map(palette).collect();
    check_trajectories(&svg, &colors, "fig2 workspace");
    check_contours(&svg, params.levels.len(), &colors, "fig2 workspace");
    assert!(
        svg.contains("kinematic from (1, 0.6)"),
        "legend names the starts"
    );
    assert!(
        svg.contains("kinematic from (−1, 0.6)"),
        "Unicode minus in labels"
    );
    let contour_lines = svg.matches("<polyline").count();
    assert!(
        contour_lines > 40,
        "only {contour_lines} polylines: contours missing?"
    );

    let fig = sphere_world_figure(nav, &runs, &params).unwrap();
    let svg = save(&fig, "paper-fig3-sphere-world");
    check_trajectories(&svg, &colors, "fig3 sphere world");
    check_contours(&svg, params.levels.len(), &colors, "fig3 sphere world");
}

#[test]
fn workspace_figure_of_paper_fig4() {
    let scene = load("paper-fig4.toml");
    let map = build(&scene);
    let mission = Mission::from_scene(&map, &scene).unwrap();
    let runs = runs(&mission);
    let nav = mission.navigation();
    // The paper's colours: orange λ = 3.2, red λ = 5, dark green kinematic.
    let colors = vec![
        Color::rgb(0xff, 0x7f, 0x0e),
        Color::rgb(0xd6, 0x27, 0x28),
        Color::rgb(0x1b, 0x7a, 0x1b),
    ];
    let params = NavigationFigureParams {
        colors: colors.clone(),
        ..NavigationFigureParams::default()
    };
    let fig = workspace_figure(nav, &runs, &params).unwrap();
    let svg = save(&fig, "paper-fig4-workspace");
    check_trajectories(&svg, &colors, "fig4 workspace");
    check_contours(&svg, params.levels.len(), &colors, "fig4 workspace");
    for label in ["dynamic λ = 3.2", "dynamic λ = 5", ">\nkinematic\n<"] {
        assert!(svg.contains(label), "legend {label:?}");
    }
    assert!(
        !svg.contains(" from ("),
        "one shared start: no start in the labels"
    );
    let fig = sphere_world_figure(nav, &runs, &params).unwrap();
    let svg = save(&fig, "paper-fig4-sphere-world");
    check_trajectories(&svg, &colors, "fig4 sphere world");
}

#[test]
fn first_sweep_panel_of_paper_fig1() {
    let scene = load("paper-fig1.toml");
    let (map, set) = first_sweep(
        &scene.region,
        scene.center,
        &KoebeParams::default(),
        &SweepParams::default(),
    )
    .unwrap();
    let m = scene.region.obstacle_count();
    assert_eq!(set.figures.len(), m + 2, "original + one per step");
    assert!(map.report().converged());
    let saved = set.save(&out_dir(), "paper-fig1-first-sweep").unwrap();
    println!("fig1: {}", saved.png.display());
    let svg = std::fs::read_to_string(&saved.svg).unwrap();
    for title in [
        "0: workspace",
        "1: obstacles[0] (ellipse) → disk",
        "outer boundary → unit disk",
    ] {
        assert!(svg.contains(title), "panel title {title:?}");
    }
    let png = Pixmap::decode_png(&std::fs::read(&saved.png).unwrap()).unwrap();
    assert_eq!((png.width(), png.height()), set.panel().size_px());
}

#[test]
fn polar_grid_panel() {
    let scene = load("paper-fig2.toml");
    let map = build(&scene);
    let set = polar_grid(&map, &PolarGridParams::default()).unwrap();
    assert_eq!(set.figures.len(), 2);
    let saved = set.save(&out_dir(), "paper-fig2-polar-grid").unwrap();
    println!("polar: {}", saved.png.display());
    let svg = std::fs::read_to_string(&saved.svg).unwrap();
    let circles = polylines(&svg, palette(0));
    let rays = polylines(&svg, palette(1));
    // Both panels, each line at least one piece (clipping splits some).
    assert!(
        circles >= 2 * 12 && rays >= 2 * 24,
        "{circles} circle and {rays} ray pieces"
    );
}
