//! The distance transform and point distances against brute force on random grids: exact
//! squared distances, exact point-to-squares distances, the conservative clearance field.

use conav::C64;
use conav::occupancy::{
    Cell, CellIndex, DistanceField, OccupancyGrid, distance_to_blocked, squared_distance_transform,
};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

fn random_grid(rng: &mut StdRng, w: usize, h: usize, p_blocked: f64, yaw: f64) -> OccupancyGrid {
    let cells = (0..w * h)
        .map(|_| match rng.random::<f64>() {
            x if x < p_blocked / 2.0 => Cell::Occupied,
            x if x < p_blocked => Cell::Unknown,
            _ => Cell::Free,
        })
        .collect();
    OccupancyGrid::new(w, h, 0.1, C64::new(-0.3, 1.2), yaw, cells)
}

#[test]
fn transform_equals_brute_force_exactly() {
    let mut rng = StdRng::seed_from_u64(7);
    for (w, h, p) in [
        (1, 1, 0.5),
        (7, 1, 0.2),
        (1, 9, 0.2),
        (13, 11, 0.1),
        (40, 25, 0.02),
        (31, 37, 0.5),
    ] {
        let sites: Vec<bool> = (0..w * h).map(|_| rng.random::<f64>() < p).collect();
        let fast = squared_distance_transform(&sites, w, h);
        for (k, &got) in fast.iter().enumerate() {
            let (r, c) = ((k / w) as i64, (k % w) as i64);
            let brute = (0..w * h)
                .filter(|&s| sites[s])
                .map(|s| {
                    let (sr, sc) = ((s / w) as i64, (s % w) as i64);
                    ((r - sr).pow(2) + (c - sc).pow(2)) as u32
                })
                .min()
                .unwrap_or(u32::MAX);
            assert_eq!(got, brute, "{w}×{h}, p={p}: cell (row {r}, column {c})");
        }
    }
}

#[test]
fn field_counts_the_outside_as_blocked() {
    let mut rng = StdRng::seed_from_u64(11);
    for (w, h) in [(1, 1), (5, 3), (23, 17)] {
        let g = random_grid(&mut rng, w, h, 0.05, 0.0);
        let f = DistanceField::compute(&g);
        for r in 0..h as i64 {
            for c in 0..w as i64 {
                // The ring of outside cells: the nearest is straight across the nearest edge.
                let ring = (r + 1)
                    .min(c + 1)
                    .min(h as i64 - r)
                    .min(w as i64 - c)
                    .pow(2);
                let inner = (0..h as i64)
                    .flat_map(|sr| (0..w as i64).map(move |sc| (sr, sc)))
                    .filter(|&(sr, sc)| g.blocked(sr as isize, sc as isize))
                    .map(|(sr, sc)| (r - sr).pow(2) + (c - sc).pow(2))
                    .min()
                    .unwrap_or(i64::MAX);
                let got = f.squared_cells(r as isize, c as isize) as i64;
                assert_eq!(got, ring.min(inner), "{w}×{h}: row {r}, column {c}");
            }
        }
    }
}

/// Brute force: the distance from `p` to every blocked square of the image and to the
/// outside of the image.
fn brute_distance(g: &OccupancyGrid, p: C64) -> f64 {
    let q = g.to_grid(p);
    let (w, h) = (g.width() as f64, g.height() as f64);
    if !(q.re > 0.0 && q.im > 0.0 && q.re < w && q.im < h) {
        return 0.0;
    }
    let outside = q.re.min(q.im).min(w - q.re).min(h - q.im);
    let mut best = outside;
    for r in 0..g.height() {
        for c in 0..g.width() {
            if g.cell(CellIndex::new(r, c)).is_blocked() {
                let dx = (c as f64 - q.re).max(q.re - c as f64 - 1.0).max(0.0);
                let dy = (r as f64 - q.im).max(q.im - r as f64 - 1.0).max(0.0);
                best = best.min(dx.hypot(dy));
            }
        }
    }
    best * g.resolution()
}

#[test]
fn point_distances_equal_brute_force_over_all_cells() {
    let mut rng = StdRng::seed_from_u64(3);
    for (w, h, p, yaw) in [
        (9, 7, 0.1, 0.0),
        (30, 20, 0.03, 0.4),
        (25, 25, 0.002, -1.1),
        (12, 40, 0.3, 0.0),
    ] {
        let g = random_grid(&mut rng, w, h, p, yaw);
        let f = DistanceField::compute(&g);
        let mut worst: f64 = 0.0;
        for _ in 0..400 {
            // Points over the map and a little beyond it, some on cell corners and edges.
            let mut q = C64::new(
                rng.random_range(-1.0..w as f64 + 1.0),
                rng.random_range(-1.0..h as f64 + 1.0),
            );
            if rng.random::<f64>() < 0.2 {
                q = C64::new(q.re.round(), q.im);
            }
            let pt = g.from_grid(q);
            let (fast, brute) = (f.distance_to_blocked(pt), brute_distance(&g, pt));
            worst = worst.max((fast - brute).abs());
            assert!(
                (fast - brute).abs() <= 1e-12,
                "{w}×{h} yaw {yaw}: distance {fast} vs brute force {brute} at grid point {q}"
            );
        }
        assert!(worst <= 1e-12, "worst {worst:.2e}");
        // Conservative field: c ≤ exact distance from the centre to the blocked squares.
        for r in 0..h {
            for c in 0..w {
                let i = CellIndex::new(r, c);
                let exact = brute_distance(&g, g.cell_center(i));
                assert!(
                    f.clearance(i) <= exact + 1e-12,
                    "clearance {} > exact {exact} at {i}",
                    f.clearance(i)
                );
            }
        }
    }
    let g = random_grid(&mut rng, 6, 6, 0.2, 0.0);
    let p = g.cell_center(CellIndex::new(2, 3));
    assert_eq!(
        distance_to_blocked(&g, p),
        brute_distance(&g, p),
        "the one-shot form"
    );
}

#[test]
fn nearest_blocked_names_the_cell() {
    let mut g = OccupancyGrid::filled(20, 10, 0.5, C64::new(0.0, 0.0), 0.0, Cell::Free);
    g.set(CellIndex::new(4, 12), Cell::Occupied);
    let f = DistanceField::compute(&g);
    let (d, at) = f.nearest_blocked(C64::new(5.25, 2.25)); // cell (4, 10), centre
    assert_eq!(at, Some(CellIndex::new(4, 12)));
    assert!((d - 0.75).abs() < 1e-12, "distance {d}");
    // Near the left edge of the map the outside is nearest.
    let (d, at) = f.nearest_blocked(C64::new(0.2, 2.0));
    assert!((d - 0.2).abs() < 1e-12 && at.is_none(), "{d} at {at:?}");
    assert_eq!(f.nearest_blocked(C64::new(-1.0, 2.0)), (0.0, None));
}
