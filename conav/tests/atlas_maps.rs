//! Atlases on real map_server maps from `../shared/maps/` (or `$CONAV_MAPS`) (not shipped: ignored by default, run
//! with `cargo test --release -p conav --test atlas_maps -- --ignored --nocapture`). Each prints
//! the charts (sweeps, accuracy, nodes, crowding), the build time and every robot's outcome.

use conav::C64;
use conav::atlas::{Atlas, AtlasParams, AtlasRunParams};
use conav::scene::load_occupancy_map;
use std::path::PathBuf;

/// `$CONAV_MAPS/<name>/map.yaml`, else the shared maps next to the repository (or its worktree).
fn map(name: &str) -> Option<PathBuf> {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    std::env::var_os("CONAV_MAPS")
        .map(PathBuf::from)
        .into_iter()
        .chain([
            here.join("../../shared/maps"),
            here.join("../../../shared/maps"),
        ])
        .map(|dir| dir.join(name).join("map.yaml"))
        .find(|p| p.exists())
}

fn try_map(name: &str, radius: f64, goal: C64, starts: &[C64]) -> usize {
    let Some(path) = map(name) else {
        eprintln!("{name}: not found, skipped");
        return 0;
    };
    try_grid(
        name,
        &load_occupancy_map(&path).unwrap(),
        radius,
        goal,
        starts,
    )
}

fn try_grid(
    name: &str,
    grid: &conav::occupancy::OccupancyGrid,
    radius: f64,
    goal: C64,
    starts: &[C64],
) -> usize {
    let grid = grid.clone();
    let atlas = match Atlas::build(&grid, radius, &AtlasParams::default()) {
        Ok(a) => a,
        Err(e) => {
            eprintln!("{name}: build failed: {e}");
            return 0;
        }
    };
    eprintln!(
        "{name}: {}×{} cells, {} charts, {} doors, build {:.2}s",
        grid.width(),
        grid.height(),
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
            "  chart {}: {:?} sweeps {} best {:.1e} nodes {:?} aspect {:.2} crowding {:.1e} {:.2}s",
            c.piece,
            r.termination,
            r.sweeps,
            r.best_change,
            r.nodes,
            r.aspect,
            r.crowding,
            r.build_seconds
        );
    }
    let fig = conav::atlas::atlas_figure(&atlas, &[], 900).unwrap();
    let saved = fig
        .save(
            std::path::Path::new(env!("CARGO_TARGET_TMPDIR")),
            &format!("atlas_{}", name.replace(' ', "_")),
        )
        .unwrap();
    eprintln!("  figure: {}", saved.png.display());
    let mut arrived = 0;
    for &s in starts {
        let outcome = atlas.route(s, goal).and_then(|route| {
            let run = atlas.run_kinematic(&route, &AtlasRunParams::default())?;
            Ok((route, run))
        });
        match outcome {
            Ok((route, run)) => {
                let res = atlas.grid.resolution();
                let mut closest = f64::INFINITY;
                for w in run.samples.windows(2) {
                    let n = ((w[1].z - w[0].z).norm() / (0.25 * res)).ceil().max(1.0) as usize;
                    for j in 0..=n {
                        let p = w[0].z + (w[1].z - w[0].z) * (j as f64 / n as f64);
                        closest = closest.min(atlas.field.distance_to_blocked(p));
                    }
                }
                arrived += usize::from(run.reached_goal);
                eprintln!(
                    "  start {s}: route {:?}, reached {} (distance {:.1e}), t {:.1}, switches {}, closest {closest:.3}",
                    route.charts(),
                    run.reached_goal,
                    run.final_distance,
                    run.samples.last().map_or(0.0, |x| x.t),
                    run.switches.len()
                );
                assert!(
                    closest >= radius,
                    "{name}: closest {closest} below {radius}"
                );
            }
            Err(e) => eprintln!("  start {s}: {e}"),
        }
    }
    arrived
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
    // Measured, not asserted: on 2026-12-18 five of its 13 charts fail in the conformal
    // engine (see the report in the atlas commit), so no robot has a route yet.
    let arrived = try_grid("hospital wing", &grid, 0.2, p(10.5, 2.5), &starts);
    eprintln!("hospital wing: {arrived} of {} arrived", starts.len());
}
