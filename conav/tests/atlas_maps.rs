//! Atlases on real map_server maps from `../shared/maps/` (not shipped: ignored by default, run
//! with `cargo test --release -p conav --test atlas_maps -- --ignored --nocapture`). Each prints
//! the charts (sweeps, accuracy, nodes, crowding), the build time and every robot's outcome.

use conav::C64;
use conav::atlas::{Atlas, AtlasParams, AtlasRunParams};
use conav::scene::load_occupancy_map;
use std::path::PathBuf;

fn map(name: &str) -> Option<PathBuf> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/maps")
        .join(name)
        .join("map.yaml");
    p.exists().then_some(p)
}

fn try_map(name: &str, radius: f64, goal: C64, starts: &[C64]) -> usize {
    let Some(path) = map(name) else {
        eprintln!("{name}: not found, skipped");
        return 0;
    };
    let grid = load_occupancy_map(&path).unwrap();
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
