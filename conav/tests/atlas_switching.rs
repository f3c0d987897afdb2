//! Atlases end to end: decomposition, charts, route, hand-overs and a kinematic run, on the
//! two-room dumbbell, the crowding family Ω_L and the three-room plan; each step of the
//! composition argument checked (conav::atlas module doc).

use conav::C64;
use conav::atlas::{
    Atlas, AtlasParams, AtlasRun, AtlasRunParams, Route, atlas_figure, samples, stadium,
};
use conav::occupancy::rasterize;

/// Checks a run against its route: arrival, one recorded switch per hand-over, each inside
/// its ball and in both charts, charts in route order, the clearance to the blocked cells
/// along the densified path. Returns the closest approach.
fn check_run(atlas: &Atlas, route: &Route, run: &AtlasRun, what: &str) -> f64 {
    let r = atlas.decomposition.robot_radius;
    assert!(
        run.reached_goal,
        "{what}: not arrived, {:.3e} from the goal after {} samples",
        run.final_distance,
        run.samples.len()
    );
    assert_eq!(run.switches.len(), route.switches(), "{what}: switches");
    for (s, stage) in run.switches.iter().zip(&route.stages) {
        let off = (s.at - s.local_goal).norm();
        assert!(
            off < s.ball,
            "{what}: switch {off:.3e} from its local goal, ball {:.3e}",
            s.ball
        );
        assert_eq!(
            (s.from, s.local_goal),
            (stage.chart, stage.goal),
            "{what}: switch order"
        );
        let (cf, ct) = (
            atlas.charts[s.from].clearance(s.at),
            atlas.charts[s.to].clearance(s.at),
        );
        assert!(
            cf > 0.0 && ct > 0.0,
            "{what}: switch at {} clearances {cf:.3e} {ct:.3e}",
            s.at
        );
        // The ball lies inside the next chart.
        assert!(
            ct >= s.ball - off - 1e-12,
            "{what}: ball not inside chart {}",
            s.to
        );
    }
    let charts: Vec<usize> = run.samples.iter().map(|s| s.chart).collect();
    let mut seen = charts.clone();
    seen.dedup();
    assert_eq!(
        seen,
        route.charts(),
        "{what}: charts visited out of route order"
    );
    let res = atlas.grid.resolution();
    let mut closest = f64::INFINITY;
    for pair in run.samples.windows(2) {
        let (a, b) = (pair[0].z, pair[1].z);
        let n = ((b - a).norm() / (0.25 * res)).ceil().max(1.0) as usize;
        for j in 0..=n {
            let p = a + (b - a) * (j as f64 / n as f64);
            closest = closest.min(atlas.field.distance_to_blocked(p));
        }
    }
    assert!(
        closest >= r,
        "{what}: came within {closest:.4} of a blocked cell (radius {r})"
    );
    closest
}

#[test]
fn dumbbell_has_two_charts_and_one_switch() {
    let grid = samples::dumbbell();
    let atlas = Atlas::build(&grid, 0.2, &AtlasParams::default()).unwrap();
    assert_eq!(
        atlas.charts.len(),
        2,
        "pieces {:?}",
        atlas.decomposition.pieces
    );
    assert_eq!(atlas.decomposition.doors.len(), 1);
    let door = &atlas.decomposition.doors[0];
    assert!(
        (door.midpoint - C64::new(4.5, 2.0)).norm() < 0.15,
        "door found at {}",
        door.midpoint
    );
    for c in &atlas.charts {
        assert!(
            c.report.best_change < 1e-12,
            "chart {} reached {:.2e}",
            c.piece,
            c.report.best_change
        );
    }
    let (start, goal) = (C64::new(1.5, 1.0), C64::new(7.5, 3.0));
    let route = atlas.route(start, goal).unwrap();
    assert_eq!(route.switches(), 1, "route {:?}", route.charts());
    let run = atlas
        .run_kinematic(&route, &AtlasRunParams::default())
        .unwrap();
    let closest = check_run(&atlas, &route, &run, "dumbbell");
    eprintln!(
        "dumbbell: build {:.2}s, charts {:?}, switch at t={:.2}, arrival t={:.2}, closest {closest:.3}",
        atlas.build_seconds,
        atlas
            .charts
            .iter()
            .map(|c| (c.report.sweeps, c.report.nodes.clone(), c.report.crowding))
            .collect::<Vec<_>>(),
        run.switches[0].t,
        run.samples.last().unwrap().t
    );
    // A start in the overlap begins in the chart further along its route.
    let overlap = route.stages[0].goal;
    let from_door = atlas.route(overlap, goal).unwrap();
    assert_eq!(from_door.switches(), 0, "a start in both charts switched");
    assert_eq!(from_door.stages[0].chart, route.stages[1].chart);
    // Outside the free space: named.
    let err = atlas
        .route(C64::new(4.5, 0.5), goal)
        .unwrap_err()
        .to_string();
    assert!(err.contains("the start (4.5, 0.5)"), "{err}");
}

#[test]
fn a_closed_door_gives_no_route_naming_both_ends() {
    let mut grid = samples::dumbbell();
    // Close the door.
    for j in 0..40 {
        let p = C64::new(4.5, 1.5 + j as f64 * 0.025);
        let c = grid.cell_at(p).unwrap();
        grid.set(c, conav::occupancy::Cell::Occupied);
    }
    let atlas = Atlas::build(&grid, 0.2, &AtlasParams::default()).unwrap();
    assert_eq!(
        (atlas.charts.len(), atlas.decomposition.doors.len()),
        (2, 0)
    );
    let err = atlas
        .route(C64::new(1.5, 1.0), C64::new(7.5, 3.0))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("no route from the start (1.5, 1)") && err.contains("to the goal (7.5, 3)"),
        "{err}"
    );
}

#[test]
fn crowding_family_one_chart_when_short_several_when_long() {
    // Ω_L rasterised at 2 cm, robot radius 5 cm: the pieces follow the aspect ≈ 1.27·L.
    let mut counts = Vec::new();
    for l in [2.0, 3.0, 4.0, 6.0, 8.0] {
        let region = stadium(l).unwrap();
        let grid = rasterize(&region, 0.02);
        let atlas = Atlas::build(&grid, 0.05, &AtlasParams::default()).unwrap();
        let n = atlas.charts.len();
        let (start, goal) = (C64::new(-(l - 1.0), 0.1), C64::new(l - 1.0, -0.1));
        let route = atlas.route(start, goal).unwrap();
        let run = atlas
            .run_kinematic(&route, &AtlasRunParams::default())
            .unwrap();
        let closest = check_run(&atlas, &route, &run, &format!("Ω_{l}"));
        eprintln!(
            "Ω_{l}: {n} charts, build {:.2}s, aspects {:.2?}, crowding {:?}, best change {:?}; route {:?}, arrival t={:.2}, closest {closest:.3}",
            atlas.build_seconds,
            atlas
                .charts
                .iter()
                .map(|c| c.report.aspect)
                .collect::<Vec<_>>(),
            atlas
                .charts
                .iter()
                .map(|c| c.report.crowding)
                .collect::<Vec<_>>(),
            atlas
                .charts
                .iter()
                .map(|c| c.report.best_change)
                .collect::<Vec<_>>(),
            route.charts(),
            run.samples.last().unwrap().t
        );
        for c in &atlas.charts {
            assert!(
                c.report.best_change < 1e-13,
                "Ω_{l}: chart {} reached {:.2e}",
                c.piece,
                c.report.best_change
            );
            assert!(
                n == 1 || c.report.aspect < 3.0,
                "Ω_{l}: chart aspect {:.2}",
                c.report.aspect
            );
        }
        // The route runs from one end to the other through every chart.
        assert_eq!(route.stages.len(), n, "Ω_{l}: route {:?}", route.charts());
        counts.push(n);
    }
    assert_eq!(counts[0], 1, "Ω_2 is one chart: {counts:?}");
    assert!(
        counts[2] > 1 && counts.windows(2).all(|w| w[0] <= w[1]),
        "charts per L {counts:?}"
    );
}

#[test]
fn three_room_plan() {
    let grid = samples::three_rooms();
    let atlas = Atlas::build(&grid, 0.2, &AtlasParams::default()).unwrap();
    eprintln!(
        "three rooms: {} charts, build {:.2}s",
        atlas.charts.len(),
        atlas.build_seconds
    );
    for c in &atlas.charts {
        let r = &c.report;
        eprintln!(
            "  chart {} centre {:.2}: {:?} sweeps {} best {:.1e} nodes {:?} aspect {:.2} crowding {:.2e} (est {:.1e}) {:.2}s",
            c.piece,
            c.center,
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
    assert!(atlas.charts.len() >= 4, "{} charts", atlas.charts.len());
    let goal = C64::new(7.5, 6.0);
    let mut runs = Vec::new();
    for start in [
        C64::new(1.0, 8.5),
        C64::new(13.5, 4.0),
        C64::new(14.0, 1.2),
        C64::new(0.6, 0.6),
    ] {
        let route = atlas.route(start, goal).unwrap();
        let run = atlas
            .run_kinematic(&route, &AtlasRunParams::default())
            .unwrap();
        let closest = check_run(&atlas, &route, &run, &format!("start {start}"));
        eprintln!(
            "  start {start}: route {:?} switches at {:?}, arrival t={:.1}, closest {closest:.3}, k {:?}",
            route.charts(),
            run.switches
                .iter()
                .map(|s| (s.t * 10.0).round() / 10.0)
                .collect::<Vec<_>>(),
            run.samples.last().unwrap().t,
            run.exponents
        );
        runs.push((route, run));
    }
    let pairs: Vec<_> = runs.iter().map(|(r, x)| (r, x)).collect();
    let fig = atlas_figure(&atlas, &pairs, 900).unwrap();
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"));
    let saved = fig.save(dir, "atlas_three_rooms").unwrap();
    eprintln!("  figure: {saved:?}");
}

#[test]
fn a_door_narrower_than_the_robot_is_named() {
    // The dumbbell's door narrowed to 0.3 m (y ∈ [1.85, 2.15]); the robot's diameter is 0.4 m.
    let mut grid = samples::dumbbell();
    for j in 0..31 {
        for y in [1.55 + j as f64 * 0.01, 2.15 + j as f64 * 0.01] {
            for x in [4.47, 4.53] {
                if let Some(c) = grid.cell_at(C64::new(x, y))
                    && !(1.85..2.15).contains(&y)
                {
                    grid.set(c, conav::occupancy::Cell::Occupied);
                }
            }
        }
    }
    let atlas = Atlas::build(&grid, 0.2, &AtlasParams::default()).unwrap();
    let err = atlas
        .route(C64::new(1.5, 1.0), C64::new(7.5, 3.0))
        .unwrap_err()
        .to_string();
    let (at, width) = atlas
        .widest_passage(C64::new(1.5, 1.0), C64::new(7.5, 3.0))
        .unwrap();
    assert!(
        (at - C64::new(4.5, 2.0)).norm() < 0.1 && (width - 0.3).abs() < 0.06,
        "door at {at}, width {width}"
    );
    assert!(
        err.contains("no route from the start (1.5, 1)")
            && err.contains("to the goal (7.5, 3)")
            && err.contains(&format!(
                "a door {width:.3} wide at ({:.3}, {:.3})",
                at.re, at.im
            ))
            && err.contains("narrower than the robot's diameter 0.400"),
        "{err}"
    );
}
