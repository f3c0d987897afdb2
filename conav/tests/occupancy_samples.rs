//! The shipped office map (scenes/office) and the scattered-obstacles map: the committed
//! files are the generator's output, the layout is as documented, and the free space for a
//! robot of radius 0.15 m (plus a 0.05 m margin) has the expected holes and connectivity.

use conav::C64;
use conav::geometry::ring::contains;
use conav::occupancy::samples::{self, OFFICE_GOAL, OFFICE_INSIDE_C, OFFICE_STARTS};
use conav::occupancy::{
    Cell, CellIndex, DEFAULT_MIN_SPECK_CELLS, FreeSpace, FreeSpaceParams, OccupancyError,
    OccupancyGrid, free_space, remove_specks,
};
use conav::scene::load_occupancy_map;
use std::path::PathBuf;

fn office_yaml() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenes/office/office.yaml")
}

fn office_seeds() -> Vec<(String, C64)> {
    std::iter::once(("navigation.goal".to_string(), OFFICE_GOAL))
        .chain(
            OFFICE_STARTS
                .iter()
                .enumerate()
                .map(|(i, &z)| (format!("robots[{i}].start"), z)),
        )
        .collect()
}

/// Robot radius 0.15 m plus a 0.05 m margin for the smoothing of the boundaries.
const CLEARANCE: f64 = 0.2;

fn check_vertices(free: &FreeSpace) {
    for (k, line) in std::iter::once(&free.outer).chain(&free.holes).enumerate() {
        for &z in line {
            let d = free.field.distance_to_blocked(z);
            assert!(
                d >= free.vertex_distance,
                "loop {k}: vertex {z} is {d:.5} from blocked cells, below {:.5}",
                free.vertex_distance
            );
        }
    }
}

#[test]
fn the_committed_office_map_is_the_generated_one() {
    let loaded = load_occupancy_map(&office_yaml()).unwrap_or_else(|e| panic!("{e}"));
    let drawn = samples::office();
    assert_eq!((loaded.width(), loaded.height()), (220, 160));
    assert_eq!(loaded.resolution(), 0.05);
    assert_eq!((loaded.origin(), loaded.yaw()), (C64::new(-0.5, -0.5), 0.0));
    assert!(
        loaded == drawn,
        "scenes/office differs from samples::office(): rerun make_office_map"
    );
    // Unknown exactly outside the building (0, 0)–(10, 7); its wall is occupied.
    for r in 0..loaded.height() {
        for c in 0..loaded.width() {
            let i = CellIndex::new(r, c);
            let z = loaded.cell_center(i);
            let inside = z.re > 0.0 && z.re < 10.0 && z.im > 0.0 && z.im < 7.0;
            assert_eq!(loaded.cell(i) == Cell::Unknown, !inside, "{i} at {z}");
            let in_wall = inside && !(z.re > 0.15 && z.re < 9.85 && z.im > 0.15 && z.im < 6.85);
            if in_wall {
                assert_eq!(loaded.cell(i), Cell::Occupied, "wall at {i}");
            }
        }
    }
}

#[test]
fn office_free_space_for_a_robot_of_radius_0_15() {
    let grid = load_occupancy_map(&office_yaml()).unwrap();
    let free = free_space(
        &grid,
        CLEARANCE,
        &office_seeds(),
        &FreeSpaceParams::default(),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    // The C, desks A–C, the square and the round pillar, the round table; the meeting-room
    // wall joins the outer boundary.
    assert_eq!(free.holes.len(), 7, "holes");
    assert_eq!(free.specks.specks.len(), 4, "specks {:?}", free.specks);
    assert_eq!(free.specks.cells(), 6);
    assert_eq!(free.dropped_holes, 0);
    check_vertices(&free);
    for (name, z) in office_seeds() {
        assert!(contains(&free.outer, z), "{name} inside the outer boundary");
        assert!(
            !free.holes.iter().any(|h| contains(h, z)),
            "{name} in a hole"
        );
    }
    // The start inside the C is connected to the goal on its own too.
    let two = vec![
        ("navigation.goal".to_string(), OFFICE_GOAL),
        ("robots[0].start".to_string(), OFFICE_INSIDE_C),
    ];
    assert!(free_space(&grid, CLEARANCE, &two, &FreeSpaceParams::default()).is_ok());
    // Without speck removal each speck is an obstacle.
    let keep = FreeSpaceParams {
        min_speck_cells: 0,
        ..FreeSpaceParams::default()
    };
    let noisy = free_space(&grid, CLEARANCE, &office_seeds(), &keep).unwrap();
    assert_eq!(noisy.holes.len(), 11, "7 obstacles and 4 specks");
}

/// The 8-connected blocked components of `grid` after speck removal, each as its cells with
/// a free 4-neighbour (its rim).
fn component_rims(grid: &OccupancyGrid) -> Vec<Vec<(isize, isize)>> {
    let mut g = grid.clone();
    remove_specks(&mut g, DEFAULT_MIN_SPECK_CELLS);
    let (w, h) = (g.width() as isize, g.height() as isize);
    let mut label = vec![usize::MAX; (w * h) as usize];
    let mut rims = Vec::new();
    for start in 0..w * h {
        if label[start as usize] != usize::MAX || !g.blocked(start / w, start % w) {
            continue;
        }
        let id = rims.len();
        let mut rim = Vec::new();
        let mut stack = vec![start];
        label[start as usize] = id;
        while let Some(k) = stack.pop() {
            let (r, c) = (k / w, k % w);
            let free_beside = [(r - 1, c), (r + 1, c), (r, c - 1), (r, c + 1)]
                .iter()
                .any(|&(rr, cc)| rr >= 0 && cc >= 0 && rr < h && cc < w && !g.blocked(rr, cc));
            if free_beside {
                rim.push((r, c));
            }
            for (dr, dc) in [
                (-1, -1),
                (-1, 0),
                (-1, 1),
                (0, -1),
                (0, 1),
                (1, -1),
                (1, 0),
                (1, 1),
            ] {
                let (rr, cc) = (r + dr, c + dc);
                if rr >= 0 && cc >= 0 && rr < h && cc < w && g.blocked(rr, cc) {
                    let n = (rr * w + cc) as usize;
                    if label[n] == usize::MAX {
                        label[n] = id;
                        stack.push(rr * w + cc);
                    }
                }
            }
        }
        rims.push(rim);
    }
    rims
}

/// The gap between two sets of cell squares, in cells.
fn gap(a: &[(isize, isize)], b: &[(isize, isize)]) -> f64 {
    let mut best = f64::INFINITY;
    for &(r1, c1) in a {
        for &(r2, c2) in b {
            let dr = ((r1 - r2).abs() - 1).max(0) as f64;
            let dc = ((c1 - c2).abs() - 1).max(0) as f64;
            best = best.min(dr.hypot(dc));
        }
    }
    best
}

#[test]
fn office_passages_are_at_least_0_8_m_wide() {
    let grid = samples::office();
    // Exactly, on the cells: the outer wall (with the meeting-room wall and the unknown
    // outside), the C, three desks, two pillars and the table, ≥ 0.8 m apart pairwise.
    let rims = component_rims(&grid);
    assert_eq!(rims.len(), 8, "blocked components");
    for i in 0..rims.len() {
        for j in 0..i {
            let g = gap(&rims[i], &rims[j]) * grid.resolution();
            assert!(
                g >= 0.8 - 1e-12,
                "components {j} and {i} are {g:.3} m apart"
            );
        }
    }
    // The C's mouth: every column of the slot has 0.8 m free across y = 4.8.
    let inside = grid.cell_at(OFFICE_INSIDE_C).unwrap();
    for col in inside.col + 7..=inside.col + 16 {
        let free_run = (0..grid.height())
            .filter(|&r| r.abs_diff(inside.row) <= 10)
            .filter(|&r| !grid.cell(CellIndex::new(r, col)).is_blocked())
            .count();
        assert!(
            free_run >= 16,
            "column {col}: mouth {} m",
            free_run as f64 * 0.05
        );
    }
    // A robot needing clearance 0.36 still gets everywhere, every obstacle its own hole.
    let free = free_space(&grid, 0.36, &office_seeds(), &FreeSpaceParams::default())
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(free.holes.len(), 7, "an obstacle merged with a neighbour");
    // Nothing needing 0.4 fits through the 0.8 m mouth: the C's inside is cut off.
    let two = vec![
        ("navigation.goal".to_string(), OFFICE_GOAL),
        ("robots[0].start".to_string(), OFFICE_INSIDE_C),
    ];
    let e = free_space(&grid, 0.4, &two, &FreeSpaceParams::default()).unwrap_err();
    assert!(matches!(e, OccupancyError::NotConnected { .. }), "{e}");
}

#[test]
fn scattered_obstacles_give_one_hole_each() {
    for n in [1, 5, 20] {
        let grid = samples::scattered_obstacles(n);
        let seeds = vec![("navigation.goal".to_string(), C64::new(0.0, 0.0))];
        let free = free_space(&grid, CLEARANCE, &seeds, &FreeSpaceParams::default())
            .unwrap_or_else(|e| panic!("{n} obstacles: {e}"));
        assert_eq!(free.holes.len(), n, "{n} obstacles");
        check_vertices(&free);
        // 0.8 m between obstacles and 0.85 m to the walls: still separate at 0.36.
        let wide = free_space(&grid, 0.36, &seeds, &FreeSpaceParams::default()).unwrap();
        assert_eq!(wide.holes.len(), n, "{n} obstacles at clearance 0.36");
    }
    assert!(
        samples::scattered_obstacles(20) == samples::scattered_obstacles(20),
        "deterministic"
    );
}
