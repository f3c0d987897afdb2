//! Property test of the grid pipeline: random maps (walls around random blocked cells) with
//! random seeds and robot radii either give smooth boundaries that keep the radius from every
//! blocked cell and form a valid region, or an error — never a panic.

use conav::C64;
use conav::geometry::{Region, Shape};
use conav::occupancy::{Cell, GridParams, OccupancyGrid, grid_workspace};
use proptest::prelude::*;

/// A `size`×`size` map at 0.1 m with a blocked frame and the given interior cells blocked.
fn map(size: usize, blocked: &[(usize, usize)]) -> OccupancyGrid {
    let mut cells = vec![Cell::Free; size * size];
    for row in 0..size {
        for col in 0..size {
            if row == 0 || col == 0 || row == size - 1 || col == size - 1 {
                cells[row * size + col] = Cell::Occupied;
            }
        }
    }
    for &(row, col) in blocked {
        cells[(row % size) * size + col % size] = Cell::Unknown;
    }
    OccupancyGrid::new(size, size, 0.1, C64::new(0.0, 0.0), 0.0, cells)
}

/// One case: map size, blocked cells, the seed, the robot radius.
type Case = (usize, Vec<(usize, usize)>, (f64, f64), f64);

/// The cases of the property.
fn case() -> impl Strategy<Value = Case> {
    (
        12usize..40,
        proptest::collection::vec((0usize..40, 0usize..40), 0..60),
        (0.05f64..4.0, 0.05f64..4.0),
        prop_oneof![Just(0.0), 0.01f64..0.3],
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 60, ..ProptestConfig::default() })]

    #[test]
    fn random_maps_give_safe_boundaries_or_errors((size, blocked, seed, radius) in case()) {
        let grid = map(size, &blocked);
        let seeds = [("seed".to_string(), C64::new(seed.0, seed.1))];
        if let Ok(space) = grid_workspace(&grid, radius, &seeds, &GridParams::default()) {
            let field = &space.free_space.field;
            for curve in std::iter::once(&space.outer).chain(&space.holes) {
                for j in 0..2000 {
                    let p = conav::geometry::Curve::point(curve, std::f64::consts::TAU * j as f64 / 2000.0);
                    prop_assert!(p.re.is_finite() && p.im.is_finite());
                    let d = field.distance_to_blocked(p);
                    prop_assert!(d >= radius && d > 0.0, "{p} only {d} from blocked cells");
                }
            }
            // The boundaries may still fail validation (e.g. two holes closer than the
            // minimum gap); that must be an error, not a panic.
            let _ = Region::new(
                Shape::from(space.outer.clone()),
                space.holes.iter().cloned().map(Shape::from).collect(),
            );
        }
    }
}

/// Not a property: the generator must reach the smoothing and checks, not only seed errors.
#[test]
fn generated_maps_reach_the_boundaries() {
    use proptest::strategy::ValueTree;
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let (mut ok, mut holes) = (0, 0);
    for _ in 0..100 {
        let (size, blocked, seed, radius) = case().new_tree(&mut runner).unwrap().current();
        let seeds = [("seed".to_string(), C64::new(seed.0, seed.1))];
        if let Ok(space) =
            grid_workspace(&map(size, &blocked), radius, &seeds, &GridParams::default())
        {
            ok += 1;
            holes += space.holes.len();
        }
    }
    assert!(
        ok >= 10 && holes > 0,
        "{ok} of 100 maps traced, {holes} holes"
    );
}
