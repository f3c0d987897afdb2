//! Figures a reader can check against the reports: a grid map's figure spans the whole grid
//! (outer walls included), the legend sits below the plot without changing its range, every
//! obstacle is labelled as the reports name it, disks too small to see are circled, and the
//! legend says what the contours are.

use conav::C64;
use conav::figures::*;
use conav::mission::Mission;
use conav::plot::{Bounds, Figure, LegendKey, LegendPosition, Stroke, palette};
use conav::transform::Transformation;

mod support;
use support::{default_map, shipped_scene};

#[test]
fn legend_below_leaves_the_plot_range_and_scale_alone() {
    let bounds = Bounds::new(C64::new(0.0, 0.0), C64::new(2.0, 1.0)).unwrap();
    let bare = Figure::new(bounds, 500).legend_position(LegendPosition::Below);
    let mut with = bare.clone();
    for i in 0..7 {
        with.legend_entry(
            format!("entry {i}"),
            LegendKey::Line(Stroke::new(palette(i), 1.0)),
        );
    }
    for p in [C64::new(0.0, 0.0), C64::new(2.0, 1.0), C64::new(0.7, 0.3)] {
        let (a, b) = (bare.to_pixel(p), with.to_pixel(p));
        assert!(
            (a.0 - b.0).abs() < 1e-9 && (a.1 - b.1).abs() < 1e-9,
            "{p}: {a:?} without the legend, {b:?} with it"
        );
    }
    let (h0, h1) = (bare.size_px().1, with.size_px().1);
    // Seven short entries fit in columns: at least two rows of 16 px, fewer than seven.
    assert!(
        h1 >= h0 + 30 && h1 < h0 + 7 * 16,
        "height {h0} px → {h1} px with the legend"
    );
    let svg = with.to_svg_string().unwrap();
    assert!(svg.contains("entry 6"), "legend text missing");
}

#[test]
fn office_figures_show_the_walls_name_the_obstacles_and_circle_tiny_disks() {
    let scene = shipped_scene("office/office.toml");
    let map = default_map(&scene);
    let mission = Mission::from_scene(&map, &scene).unwrap();
    let runs = mission.run().unwrap();
    let grid = scene.occupancy.as_ref().unwrap().free_space.field.grid();
    let params = NavigationFigureParams {
        grid: 160,
        ..Default::default()
    };
    let fig = workspace_figure_on_grid(mission.navigation(), &runs, &params, grid).unwrap();
    let b = *fig.bounds();
    // The range is the map's known part (free or occupied cells, a 4-cell margin) ...
    let (lo, hi) = conav::figures::cells::known_extent(grid);
    for corner in [lo, hi] {
        assert!(
            b.contains(corner),
            "known-extent corner {corner} outside {b:?}"
        );
    }
    for row in 0..grid.height() {
        for col in 0..grid.width() {
            let cell = conav::occupancy::CellIndex::new(row, col);
            if grid.cell(cell) == conav::occupancy::Cell::Occupied {
                let c = grid.cell_center(cell);
                assert!(b.contains(c), "occupied cell at {c} outside {b:?}");
            }
        }
    }
    // ... plus a 3 % margin on every side, no headroom for a legend.
    let pad = 0.03 * (hi - lo).re.max((hi - lo).im);
    let top_gap = b.y_max() - hi.im;
    assert!(
        (top_gap - pad).abs() < 1e-9,
        "space above the map {top_gap:.3} (margin {pad:.3})"
    );
    let svg = fig.to_svg_string().unwrap();
    let m = scene.region.obstacle_count();
    for i in 0..m {
        assert!(
            svg.contains(&format!("\nobstacles[{i}]\n")),
            "no label obstacles[{i}]"
        );
    }
    assert!(svg.contains("level sets of φ∘T"), "no contour caption");

    // The smallest sphere-world disk of the office is far below a pixel: circled and noted.
    let world = map.sphere_world();
    let (tiny, r) = world
        .obstacles
        .iter()
        .enumerate()
        .map(|(i, d)| (i, d.radius))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    let sphere = sphere_world_figure(mission.navigation(), &runs, &params).unwrap();
    let svg = sphere.to_svg_string().unwrap();
    let px = r * (sphere.to_pixel(C64::new(1.0, 0.0)).0 - sphere.to_pixel(C64::new(0.0, 0.0)).0);
    assert!(
        px < 5.0,
        "the office's smallest disk is {px:.1} px: pick another test"
    );
    assert!(
        svg.contains(&format!("obstacles[{tiny}]: radius")) && svg.contains("circled"),
        "tiny disk obstacles[{tiny}] (radius {r:.2e}, {px:.1} px) not noted"
    );
    assert!(svg.contains("level sets of φ"), "no contour caption");
}

#[test]
fn panel_titles_count_obstacles_from_zero_and_print_no_underscores() {
    let scene = shipped_scene("paper-fig1.toml");
    let (map, sweep) = first_sweep(
        &scene.region,
        scene.center,
        &conav::conformal::KoebeParams::default(),
        &SweepParams::default(),
    )
    .unwrap();
    let svg = sweep.panel().to_svg_string().unwrap();
    for i in 0..scene.region.obstacle_count() {
        assert!(
            svg.contains(&format!("obstacles[{i}]")),
            "no obstacles[{i}]"
        );
    }
    assert!(!svg.contains("obstacle 1"), "counted from 1");
    let polar = polar_grid(&map, &PolarGridParams::default())
        .unwrap()
        .panel()
        .to_svg_string()
        .unwrap();
    assert!(!polar.contains("z_c"), "a title prints z_c literally");
}
