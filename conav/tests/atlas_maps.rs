//! Atlases on the real map_server maps shipped in `scenes/maps/` (or `$CONAV_MAPS`) and on the
//! synthetic buildings of `atlas::samples` (slow: ignored by default, run with
//! `cargo test --release -p conav --test atlas_maps -- --ignored --nocapture --test-threads 1`).
//! Each prints the size, the charts (sweeps, accuracy, nodes, crowding), the build time and
//! every robot's outcome (time, switches, closest approach to an occupied cell, densified),
//! and asserts that every chart built, every robot arrived and none came closer than its
//! radius to an occupied cell.

use conav::C64;
use conav::atlas::{Atlas, AtlasParams, AtlasRunParams};
use conav::occupancy::DistanceField;
use conav::scene::load_occupancy_map;
use std::path::PathBuf;

/// The YAML file of `$CONAV_MAPS/<name>/`, else of the maps shipped in `scenes/maps/`.
fn map(name: &str) -> Option<PathBuf> {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    std::env::var_os("CONAV_MAPS")
        .map(PathBuf::from)
        .into_iter()
        .chain([here.join("../scenes/maps")])
        .filter_map(|dir| {
            let mut yaml: Vec<PathBuf> = std::fs::read_dir(dir.join(name))
                .ok()?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
                .collect();
            yaml.sort();
            yaml.into_iter().next()
        })
        .next()
}

fn try_map(name: &str, radius: f64, goal: C64, starts: &[C64]) {
    let Some(path) = map(name) else {
        eprintln!("{name}: not found, skipped");
        return;
    };
    try_grid(
        name,
        &load_occupancy_map(&path).unwrap(),
        radius,
        goal,
        starts,
    );
}

fn try_grid(
    name: &str,
    grid: &conav::occupancy::OccupancyGrid,
    radius: f64,
    goal: C64,
    starts: &[C64],
) {
    let grid = grid.clone();
    let atlas = match Atlas::build(&grid, radius, &AtlasParams::default()) {
        Ok(a) => a,
        Err(e) => panic!("{name}: build failed: {e}"),
    };
    let res = grid.resolution();
    eprintln!(
        "{name}: {}×{} cells @ {res} m ({:.1} m × {:.1} m), {} charts, {} doors, build {:.2}s",
        grid.width(),
        grid.height(),
        grid.width() as f64 * res,
        grid.height() as f64 * res,
        atlas.charts.len(),
        atlas.decomposition.doors.len(),
        atlas.build_seconds
    );
    for e in &atlas.failed {
        eprintln!("  not built: {e}");
    }
    for c in &atlas.charts {
        let r = &c.report;
        eprintln!(
            "  chart {} centre ({:.2}, {:.2}): {:?} sweeps {} best {:.1e} nodes {:?} aspect {:.2} crowding {:.1e} (est {:.1e}) {:.2}s",
            c.piece,
            c.center.re,
            c.center.im,
            r.termination,
            r.sweeps,
            r.best_change,
            r.nodes,
            r.aspect,
            r.crowding,
            r.crowding_estimate,
            r.build_seconds
        );
    }
    // Clearance against the map as given (specks included), not the cleaned one.
    let original = DistanceField::compute(&grid);
    let mut runs = Vec::new();
    let mut arrived = 0;
    let mut failures = Vec::new();
    for &s in starts {
        let outcome = atlas.route(s, goal).and_then(|route| {
            let run = atlas.run_kinematic(&route, &AtlasRunParams::default())?;
            Ok((route, run))
        });
        match outcome {
            Ok((route, run)) => {
                let mut closest = f64::INFINITY;
                for w in run.samples.windows(2) {
                    let n = ((w[1].z - w[0].z).norm() / (0.25 * res)).ceil().max(1.0) as usize;
                    for j in 0..=n {
                        let p = w[0].z + (w[1].z - w[0].z) * (j as f64 / n as f64);
                        closest = closest.min(original.distance_to_blocked(p));
                    }
                }
                arrived += usize::from(run.reached_goal);
                if !run.reached_goal {
                    failures.push(format!("start {s}: not arrived"));
                }
                eprintln!(
                    "  start {s}: route {:?}, reached {} (distance {:.1e}), t {:.1}, switches {} at t {:?}, closest {closest:.3}",
                    route.charts(),
                    run.reached_goal,
                    run.final_distance,
                    run.samples.last().map_or(0.0, |x| x.t),
                    run.switches.len(),
                    run.switches
                        .iter()
                        .map(|s| (s.t * 10.0).round() / 10.0)
                        .collect::<Vec<_>>()
                );
                if closest < radius {
                    failures.push(format!("start {s}: closest {closest} below {radius}"));
                }
                runs.push((route, run));
            }
            Err(e) => {
                eprintln!("  start {s}: {e}");
                failures.push(format!("start {s}: {e}"));
            }
        }
    }
    let pairs: Vec<_> = runs.iter().map(|(r, x)| (r, x)).collect();
    let fig = conav::atlas::atlas_figure(&atlas, &pairs, 900).unwrap();
    let saved = fig
        .save(
            std::path::Path::new(env!("CARGO_TARGET_TMPDIR")),
            &format!("atlas_{}", name.replace(' ', "_")),
        )
        .unwrap();
    eprintln!("  figure: {}", saved.png.display());
    eprintln!("{name}: {arrived} of {} arrived", starts.len());
    assert!(
        atlas.failed.is_empty(),
        "{name}: charts not built: {:?}",
        atlas.failed
    );
    assert!(failures.is_empty(), "{name}: {failures:?}");
}

#[test]
#[ignore]
fn turtlebot3_world() {
    let p = C64::new;
    try_map(
        "turtlebot3-world",
        0.105,
        p(-2.0, -0.5),
        &[p(1.8, 0.5), p(0.55, -0.55), p(-0.5, 1.8), p(0.5, -1.9)],
    );
}

#[test]
#[ignore]
fn aws_small_house() {
    let p = C64::new;
    try_map(
        "aws-small-house",
        0.15,
        p(1.0, 0.5),
        &[p(-8.0, -3.0), p(8.0, -1.0), p(-1.5, 4.8), p(-1.0, -4.5)],
    );
}

#[test]
#[ignore]
fn hospital_wing() {
    let p = C64::new;
    let starts = [
        p(3.5, 10.0),
        p(24.5, 10.0),
        p(27.0, 6.0),
        p(1.0, 6.0),
        p(24.0, 2.0),
    ];
    let grid = conav::atlas::samples::hospital_wing();
    try_grid("hospital wing", &grid, 0.2, p(10.5, 2.5), &starts);
}

#[test]
#[ignore]
fn three_rooms() {
    let p = C64::new;
    let starts = [p(1.0, 8.5), p(13.5, 4.0), p(14.0, 1.2), p(0.6, 0.6)];
    let grid = conav::atlas::samples::three_rooms();
    try_grid("three rooms", &grid, 0.2, p(7.5, 6.0), &starts);
}

#[test]
#[ignore]
fn aws_small_warehouse() {
    let p = C64::new;
    try_map(
        "aws-small-warehouse",
        0.2,
        p(0.0, 0.0),
        &[p(3.5, -5.0), p(5.5, -7.0)],
    );
}

#[test]
#[ignore]
fn nav2_depot() {
    let p = C64::new;
    try_map(
        "nav2-depot",
        0.2,
        p(4.0, 7.5),
        &[p(19.7, 3.3), p(22.3, 5.6), p(25.0, 4.4), p(10.0, 13.0)],
    );
}

#[test]
#[ignore]
fn nav2_warehouse() {
    // Goal in the open north-west hall; starts between the southern racks, east of them and
    // in the middle hall.
    let p = C64::new;
    try_map(
        "nav2-warehouse",
        0.25,
        p(-12.9, 21.6),
        &[p(-5.4, -12.5), p(2.1, -14.3), p(10.7, -7.1), p(2.8, 14.4)],
    );
}

#[test]
#[ignore]
fn lse_arena() {
    // Goal in the south hall; starts behind the L-shaped wall, north-west and south-east.
    let p = C64::new;
    try_map(
        "lse-arena",
        0.15,
        p(1.0, 0.725),
        &[p(3.0, 1.975), p(0.5, 1.975), p(3.5, 0.725)],
    );
}
