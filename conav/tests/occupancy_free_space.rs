//! Free space of synthetic maps: a room with a square and a round pillar against its exact
//! offset areas, the clearance bound at every vertex and along every edge, orientation,
//! rotation invariance, speck removal, hole dropping, and every error with its message.

use conav::C64;
use conav::geometry::ring::{contains, signed_area};
use conav::occupancy::paint::Canvas;
use conav::occupancy::{
    Cell, CellIndex, DistanceField, FreeSpace, FreeSpaceParams, OccupancyError, OccupancyGrid,
    OpenBorder, free_space,
};
use std::f64::consts::{PI, SQRT_2};

const RES: f64 = 0.05;
const WALL: f64 = 0.15;
/// The room's free interior: [0, 6] × [0, 4].
const W: f64 = 6.0;
const H: f64 = 4.0;
/// Square pillar [1.5, 2.1]², round pillar of radius 0.5 at (4.2, 2.0).
const SQUARE: (f64, f64, f64) = (1.5, 1.5, 0.6);
const ROUND: (f64, f64, f64) = (4.2, 2.0, 0.5);

fn p(x: f64, y: f64) -> C64 {
    C64::new(x, y)
}

fn room() -> Canvas {
    let wall = p(WALL, WALL);
    let mut c = Canvas::new(p(-0.5, -0.5), p(W + 0.5, H + 0.5), RES, Cell::Unknown);
    c.rect(p(0.0, 0.0) - wall, p(W, H) + wall, Cell::Free)
        .frame(p(0.0, 0.0) - wall, p(W, H) + wall, WALL, Cell::Occupied)
        .rect(
            p(SQUARE.0, SQUARE.1),
            p(SQUARE.0 + SQUARE.2, SQUARE.1 + SQUARE.2),
            Cell::Occupied,
        )
        .disk(p(ROUND.0, ROUND.1), ROUND.2, Cell::Occupied);
    c
}

fn seeds(points: &[(&str, C64)]) -> Vec<(String, C64)> {
    points.iter().map(|(n, z)| (n.to_string(), *z)).collect()
}

fn goal_and_start() -> Vec<(String, C64)> {
    seeds(&[
        ("navigation.goal", p(3.0, 3.3)),
        ("robots[0].start", p(0.7, 0.7)),
    ])
}

/// The smallest distance to the blocked cells over the vertices, and over 8 points on every
/// edge.
fn min_distances(free: &FreeSpace) -> (f64, f64) {
    let f: &DistanceField = &free.field;
    let (mut vertex, mut edge) = (f64::INFINITY, f64::INFINITY);
    for line in std::iter::once(&free.outer).chain(&free.holes) {
        for k in 0..line.len() {
            let (a, b) = (line[k], line[(k + 1) % line.len()]);
            vertex = vertex.min(f.distance_to_blocked(a));
            for s in 1..8 {
                edge = edge.min(f.distance_to_blocked(a + (b - a) * (s as f64 / 8.0)));
            }
        }
    }
    (vertex, edge)
}

fn check_bounds(free: &FreeSpace, what: &str) {
    let (vertex, edge) = min_distances(free);
    assert!(
        vertex >= free.vertex_distance,
        "{what}: a vertex is {vertex:.5} from blocked cells, below the bound {:.5}",
        free.vertex_distance
    );
    assert!(
        edge >= free.edge_distance,
        "{what}: an edge point is {edge:.5} from blocked cells, below the bound {:.5}",
        free.edge_distance
    );
    // The bound is O(res²) and the contour hugs the level: within the field's res/√2 margin.
    let c = free.clearance;
    assert!(
        c - free.vertex_distance <= RES * RES / (4.0 * c) + 1e-15,
        "{what}: bound"
    );
    assert!(
        vertex < c + RES,
        "{what}: vertices {vertex:.4} too far from the walls"
    );
}

#[test]
fn a_room_with_two_pillars() {
    let grid = room().into_grid();
    for clearance in [0.1, 0.2, 0.35] {
        let free = free_space(
            &grid,
            clearance,
            &goal_and_start(),
            &FreeSpaceParams::default(),
        )
        .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(free.holes.len(), 2, "clearance {clearance}: holes");
        assert!(signed_area(&free.outer) > 0.0, "outer counter-clockwise");
        for hole in &free.holes {
            assert!(signed_area(hole) < 0.0, "holes clockwise");
        }
        check_bounds(&free, &format!("clearance {clearance}"));
        // Against an axis-aligned wall the contour runs at clearance + δ, δ = (1/√2 − 1/2)·res
        // (the field's margin); the room's corners stay square.
        let delta = (std::f64::consts::FRAC_1_SQRT_2 - 0.5) * RES;
        let offset = clearance + delta;
        let exact = (W - 2.0 * offset) * (H - 2.0 * offset);
        let area = signed_area(&free.outer);
        let tol = 4.0 * RES * RES; // a cell at each corner
        assert!(
            (area - exact).abs() < tol,
            "clearance {clearance}: outer area {area:.5} vs (W − 2c′)(H − 2c′) = {exact:.5}"
        );
        assert!(
            area < (W - 2.0 * clearance) * (H - 2.0 * clearance),
            "conservative"
        );
        // The pillars grown by the clearance: a rounded square and a disk.
        let (s, r) = (SQUARE.2, ROUND.2);
        let square = s * s + 4.0 * s * offset + PI * offset * offset;
        // The painted disk's squares reach up to res/√2 beyond or short of the circle.
        let (disk_lo, disk_hi) = (
            PI * (r + clearance - RES / SQRT_2).powi(2),
            PI * (r + clearance + SQRT_2 * RES).powi(2),
        );
        let mut areas: Vec<f64> = free.holes.iter().map(|h| -signed_area(h)).collect();
        areas.sort_by(f64::total_cmp);
        // The corners are arcs about the corner cells' centres: a band of res/4.
        let perimeter = 4.0 * s + 2.0 * PI * offset;
        assert!(
            (areas[0] - square).abs() < perimeter * RES / 4.0,
            "clearance {clearance}: square hole {:.4} vs {square:.4}",
            areas[0]
        );
        assert!(
            areas[1] > disk_lo && areas[1] < disk_hi,
            "clearance {clearance}: round hole {:.4} outside [{disk_lo:.4}, {disk_hi:.4}]",
            areas[1]
        );
        for (name, z) in goal_and_start() {
            assert!(contains(&free.outer, z), "{name} inside");
            assert!(
                !free.holes.iter().any(|h| contains(h, z)),
                "{name} not in a hole"
            );
        }
        // Deterministic.
        let again = free_space(
            &grid,
            clearance,
            &goal_and_start(),
            &FreeSpaceParams::default(),
        )
        .unwrap();
        assert_eq!((&again.outer, &again.holes), (&free.outer, &free.holes));
    }
}

#[test]
fn a_rotated_map_gives_the_rotated_polygons() {
    let g0 = room().into_grid();
    let yaw = 0.7;
    let origin = p(1.0, -2.0);
    let g1 = OccupancyGrid::new(
        g0.width(),
        g0.height(),
        RES,
        origin,
        yaw,
        g0.cells().to_vec(),
    );
    // World point z on g0 ↔ the point with the same grid coordinates on g1.
    let move_pt = |z: C64| g1.from_grid(g0.to_grid(z));
    let s0 = goal_and_start();
    let s1: Vec<_> = s0.iter().map(|(n, z)| (n.clone(), move_pt(*z))).collect();
    let f0 = free_space(&g0, 0.2, &s0, &FreeSpaceParams::default()).unwrap();
    let f1 = free_space(&g1, 0.2, &s1, &FreeSpaceParams::default()).unwrap();
    assert_eq!(f1.holes.len(), 2);
    let moved: Vec<C64> = f0.outer.iter().map(|&z| move_pt(z)).collect();
    let gap = moved
        .iter()
        .zip(&f1.outer)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    assert!(gap < 1e-9, "rotated outer differs by {gap:.2e}");
    check_bounds(&f1, "rotated");
}

#[test]
fn specks_are_dropped_and_real_obstacles_never() {
    let mut c = room();
    c.rect(p(3.0, 2.9), p(3.05, 2.95), Cell::Occupied); // one cell of noise
    let with_speck = c.grid().clone();
    let free = free_space(
        &with_speck,
        0.2,
        &goal_and_start(),
        &FreeSpaceParams::default(),
    )
    .unwrap();
    assert_eq!(free.holes.len(), 2, "the speck is no hole");
    assert_eq!(free.specks.specks.len(), 1, "{:?}", free.specks);
    assert_eq!(free.specks.cells(), 1);
    check_bounds(&free, "speck");
    let keep_all = FreeSpaceParams {
        min_speck_cells: 0,
        ..FreeSpaceParams::default()
    };
    let free = free_space(&with_speck, 0.2, &goal_and_start(), &keep_all).unwrap();
    assert_eq!(free.holes.len(), 3, "kept as an obstacle");
    // Small real obstacles (2×2 cells, above the speck threshold) with a huge
    // min_hole_area: every hole that goes must hold no blocked cell, so every blocked cell
    // centre stays outside the free region.
    for (k, &(x, y)) in [(0.6, 3.3), (2.8, 0.6), (5.3, 3.3), (5.35, 0.62)]
        .iter()
        .enumerate()
    {
        c.rect(p(x, y), p(x + 0.1, y + 0.1), Cell::Occupied);
        let grid = c.grid().clone();
        let params = FreeSpaceParams {
            min_hole_area: 1e6,
            ..FreeSpaceParams::default()
        };
        let seeds = seeds(&[("navigation.goal", p(3.0, 3.3))]);
        let free = free_space(&grid, 0.12, &seeds, &params).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(free.holes.len(), 3 + k, "every obstacle is still a hole");
        let g = free.field.grid();
        for r in 0..g.height() {
            for col in 0..g.width() {
                let i = CellIndex::new(r, col);
                let z = g.cell_center(i);
                let in_free =
                    contains(&free.outer, z) && !free.holes.iter().any(|h| contains(h, z));
                assert!(
                    !(g.cell(i).is_blocked() && in_free),
                    "blocked {i} inside the free space"
                );
            }
        }
    }
}

fn error(grid: &OccupancyGrid, clearance: f64, seeds: &[(String, C64)]) -> OccupancyError {
    match free_space(grid, clearance, seeds, &FreeSpaceParams::default()) {
        Ok(_) => panic!("free space found"),
        Err(e) => e,
    }
}

#[test]
fn every_error_names_the_seed_and_place() {
    let grid = room().into_grid();
    let goal = ("navigation.goal", p(3.0, 3.3));
    for bad in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        let e = error(&grid, bad, &goal_and_start());
        assert!(
            matches!(e, OccupancyError::InvalidClearance { .. }),
            "{e:?}"
        );
        assert_eq!(
            e.to_string(),
            format!("the clearance must be positive and finite, got {bad}")
        );
    }
    let params = FreeSpaceParams {
        min_hole_area: -1.0,
        ..FreeSpaceParams::default()
    };
    let e = free_space(&grid, 0.2, &goal_and_start(), &params).unwrap_err();
    assert_eq!(
        e.to_string(),
        "free-space parameter min_hole_area = -1 must be finite and ≥ 0"
    );
    assert_eq!(
        error(&grid, 0.2, &[]).to_string(),
        "no seed points: the free space is the region around the goal and the robots' starts, \
         and none was given"
    );
    let cases: Vec<(Vec<(&str, C64)>, String)> = vec![
        (
            vec![goal, ("robots[0].start", p(9.0, 1.0))],
            "robots[0].start (9, 1) lies outside the map (x from -0.5 to 6.5, y from -0.5 to 4.5)".into(),
        ),
        (
            vec![goal, ("robots[1].start", p(1.8, 1.8))],
            format!("robots[1].start (1.8, 1.8) lies in an occupied cell ({})", grid.cell_at(p(1.8, 1.8)).unwrap()),
        ),
        (
            vec![("navigation.goal", p(-0.375, 2.01))],
            "navigation.goal (-0.375, 2.01) lies in an unknown cell (row 50, column 2)".into(),
        ),
        (
            vec![goal, ("robots[2].start", p(0.1, 2.01))],
            "robots[2].start (0.1, 2.01) is 0.100 from the nearest blocked cell (row 50, column 9), \
             less than the clearance 0.2".into(),
        ),
        (
            vec![goal, ("robots[3].start", p(0.201, 2.01))],
            "robots[3].start (0.201, 2.01) is 0.201 from the nearest blocked cell, too close to the \
             clearance 0.2 for the grid to certify it (points 0.271 or more from blocked cells \
             always are); move it away from the walls".into(),
        ),
    ];
    for (s, expected) in cases {
        assert_eq!(error(&grid, 0.2, &seeds(&s)).to_string(), expected);
    }
    // A wall across the room with a 0.3 m gap: too narrow for clearance 0.2.
    let mut c = room();
    c.rect(p(3.0, -0.1), p(3.15, 1.7), Cell::Occupied).rect(
        p(3.0, 2.0),
        p(3.15, 4.1),
        Cell::Occupied,
    );
    let split = c.into_grid();
    let goal_left = seeds(&[
        ("navigation.goal", p(2.5, 3.3)),
        ("robots[2].start", p(5.5, 0.5)),
    ]);
    assert!(
        free_space(&split, 0.1, &goal_left, &FreeSpaceParams::default()).is_ok(),
        "0.3 m passes 2·0.1"
    );
    assert_eq!(
        error(&split, 0.2, &goal_left).to_string(),
        "robots[2].start (5.5, 0.5) is not connected to navigation.goal: the free space around it \
         is separated by walls or by passages narrower than twice the clearance 0.2"
    );
    // An open map: the free space runs off the image. Refused when asked to…
    let mut c = Canvas::new(p(0.0, 0.0), p(3.0, 2.0), RES, Cell::Free);
    c.disk(p(1.5, 1.0), 0.3, Cell::Occupied);
    let open = c.into_grid();
    let goal = seeds(&[("navigation.goal", p(0.5, 1.0))]);
    let refuse = FreeSpaceParams {
        open_border: OpenBorder::Refuse,
        ..FreeSpaceParams::default()
    };
    let e = free_space(&open, 0.2, &goal, &refuse).expect_err("an open map is refused");
    let OccupancyError::OpenMap { index, .. } = e else {
        panic!("{e:?}")
    };
    let on_border = |i: CellIndex| i.row == 0 || i.col == 0 || i.row == 39 || i.col == 59;
    assert!(
        on_border(index),
        "{index} is not on the border of the 60×40 map"
    );
    assert_eq!(
        e.to_string(),
        format!(
            "the free space around navigation.goal reaches the map border at {index}: the map \
             must enclose it with occupied or unknown cells (open_border = \"refuse\"), or leave \
             out open_border to take what lies beyond the image as unknown"
        )
    );
    // …and by default the edge is unknown: the free space stops `clearance` short of it.
    let space = free_space(&open, 0.2, &goal, &FreeSpaceParams::default()).expect("open map");
    assert_eq!(
        space.open_border,
        Some(index),
        "the border cell is reported"
    );
    let (lo, hi) = (C64::new(0.0, 0.0), C64::new(3.0, 2.0));
    let edge_gap = space
        .outer
        .iter()
        .map(|z| {
            (z.re - lo.re)
                .min(hi.re - z.re)
                .min(z.im - lo.im)
                .min(hi.im - z.im)
        })
        .fold(f64::INFINITY, f64::min);
    assert!(
        edge_gap >= space.vertex_distance - 1e-12,
        "a vertex is {edge_gap:.4} from the image edge, less than {:.4}",
        space.vertex_distance
    );
    assert!(
        edge_gap < 0.2 + RES,
        "the free space should run up to the edge's clearance, stops {edge_gap:.4} short"
    );
}
