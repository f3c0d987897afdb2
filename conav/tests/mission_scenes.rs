//! Missions on the shipped paper scenes: every robot reaches the goal with positive clearance
//! from every boundary and a non-increasing Lyapunov function, the paper's k = 6 passes the
//! critical-point check, and moving the goal reuses the map.

use conav::C64;
use conav::conformal::ConformalMap;
use conav::mission::{Mission, RobotRun};
use conav::navigation::CriticalPointParams;
use conav::scene::{RobotModel, RobotSpec, Scene};
use conav::sim::StopReason;
use conav::transform::{Location, Transformation};

mod support;
use support::{default_map as build, shipped_scene as load};

fn describe(run: &RobotRun) -> String {
    let s = &run.summary;
    format!(
        "robots[{}] {:?} from {}: {:?} t {:.3} dist {:.2e} |v| {:.2e} clearance {:.4} steps {}/{}/{} \
         V {:.4e}→{:.4e} max ΔV {:.2e} (tol {:.2e}) over {} samples",
        run.index,
        run.robot.model,
        s.start,
        s.stop,
        s.time,
        s.final_distance,
        s.final_speed,
        s.min_clearance,
        s.accepted_steps,
        s.rejected_steps,
        s.unsafe_steps,
        s.lyapunov.initial,
        s.lyapunov.last,
        s.lyapunov.max_increase,
        s.lyapunov.tolerance,
        s.lyapunov.samples
    )
}

/// Everything the controllers promise, for every run.
fn check_runs(scene: &Scene, map: &ConformalMap, goal: C64, runs: &[RobotRun]) {
    assert_eq!(runs.len(), scene.robots.len());
    for (i, run) in runs.iter().enumerate() {
        let what = describe(run);
        println!("{what}");
        let s = &run.summary;
        assert_eq!(run.index, i, "{what}");
        assert_eq!(s.start, scene.robots[i].start, "{what}");
        assert!(
            s.reached_goal && s.stop == StopReason::GoalReached,
            "{what}"
        );
        assert!(
            s.final_distance <= scene.simulation.goal_tolerance,
            "{what}"
        );
        assert!(
            (run.record.last().x - goal).norm() <= scene.simulation.goal_tolerance,
            "{what}"
        );
        if run.robot.model == RobotModel::Dynamic {
            assert!(s.final_speed <= 1e-6, "dynamic robot not at rest: {what}");
        }
        assert_eq!(s.clearance.len(), scene.region.obstacle_count() + 1);
        for c in &s.clearance {
            assert!(
                c.distance > 0.0,
                "{} clearance {:e}: {what}",
                c.boundary,
                c.distance
            );
        }
        for sample in &run.record.samples {
            assert_eq!(map.locate(sample.x), Location::Inside, "{what}: {sample:?}");
        }
        assert!(s.lyapunov.non_increasing, "{what}");
        assert_eq!(s.lyapunov.samples, run.record.samples.len());
        assert!(s.verified(), "{what}");
    }
}

fn check_k6(mission: &Mission<'_>, name: &str) {
    let report = mission.check_critical_points(&CriticalPointParams::default());
    println!(
        "{name}: k = {} critical points: {} minima, {} saddles, {} maxima, {} degenerate; \
         descent {:?}; ok {}",
        report.exponent,
        report.minima.len(),
        report.saddles.len(),
        report.maxima.len(),
        report.degenerate.len(),
        report.descent,
        report.ok
    );
    assert_eq!(report.exponent, 6);
    assert!(
        report.ok,
        "{name}: k = 6 fails the critical-point check: {report:?}"
    );
    assert_eq!(report.minima.len(), 1, "{name}");
    assert_eq!(
        report.saddles.len(),
        mission.map().circles().len(),
        "{name}: one saddle per obstacle"
    );
}

#[test]
fn paper_fig2_kinematic_robots_reach_the_goal() {
    let scene = load("paper-fig2.toml");
    let map = build(&scene);
    let mission = Mission::from_scene(&map, &scene).unwrap();
    let runs = mission.run().unwrap();
    check_runs(&scene, &map, scene.navigation.unwrap().goal, &runs);
    check_k6(&mission, "paper-fig2");
}

#[test]
fn paper_fig4_dynamic_robots_reach_the_goal_at_rest() {
    let scene = load("paper-fig4.toml");
    let map = build(&scene);
    let mission = Mission::from_scene(&map, &scene).unwrap();
    let runs = mission.run().unwrap();
    check_runs(&scene, &map, scene.navigation.unwrap().goal, &runs);
    check_k6(&mission, "paper-fig4");
    // Heavier damping: a slower, tighter path (Fig. 4: the larger λ, the closer to the
    // kinematic path).
    assert!(
        runs[1].summary.time > runs[0].summary.time,
        "λ = 5 slower than λ = 3.2"
    );
}

#[test]
fn moving_the_goal_reuses_the_map() {
    let scene = load("paper-fig2.toml");
    let map = build(&scene);
    let build_seconds = map.report().build_seconds;
    let mut mission = Mission::from_scene(&map, &scene).unwrap();
    let goal = C64::new(-0.2, -0.15);
    mission.set_goal(goal).unwrap();
    assert!(
        std::ptr::eq(mission.map(), &map),
        "the mission borrows the same map"
    );
    assert_eq!(mission.goal(), goal);
    assert_eq!(
        mission.navigation().goal_image().w,
        map.eval(goal).unwrap().w
    );
    let runs = mission.run().unwrap();
    check_runs(&scene, &map, goal, &runs);
    let report = mission.check_critical_points(&CriticalPointParams::default());
    println!(
        "goal {goal}: k = 6 ok {} ({} saddles)",
        report.ok,
        report.saddles.len()
    );
    assert_eq!(
        map.report().build_seconds,
        build_seconds,
        "the map was not rebuilt"
    );
    // A goal inside an obstacle is refused and the previous goal kept.
    let err = mission.set_goal(C64::new(0.62, -0.37)).unwrap_err();
    assert!(err.to_string().contains("goal"), "{err}");
    assert_eq!(mission.goal(), goal);
}

#[test]
fn speed_normalised_robots_keep_the_paths_and_arrive_sooner() {
    let scene = load("paper-fig2.toml");
    let map = build(&scene);
    let plain = scene.robots.clone();
    let fast: Vec<RobotSpec> = plain
        .iter()
        .map(|r| RobotSpec {
            speed: Some(0.5),
            ..*r
        })
        .collect();
    let nav = scene.navigation.unwrap();
    let plain_runs = Mission::new(&map, &nav, &plain, &scene.simulation)
        .unwrap()
        .run()
        .unwrap();
    let fast_mission = Mission::new(&map, &nav, &fast, &scene.simulation).unwrap();
    let fast_runs = fast_mission.run().unwrap();
    let fast_scene = Scene {
        robots: fast.clone(),
        ..scene.clone()
    };
    check_runs(&fast_scene, &map, nav.goal, &fast_runs);
    for (p, f) in plain_runs.iter().zip(&fast_runs) {
        // Same path: every speed-normalised sample lies close to the plain polyline.
        let dist = |z: C64| {
            p.record
                .samples
                .windows(2)
                .map(|w| {
                    let (a, b) = (w[0].x, w[1].x);
                    let t = ((z - a) * (b - a).conj()).re / (b - a).norm_sqr().max(1e-300);
                    (z - (a + (b - a) * t.clamp(0.0, 1.0))).norm()
                })
                .fold(f64::INFINITY, f64::min)
        };
        let worst = f
            .record
            .samples
            .iter()
            .map(|s| dist(s.x))
            .fold(0.0, f64::max);
        println!(
            "robots[{}]: plain t {:.2}, speed 0.5 t {:.2}, path deviation {worst:.1e}",
            p.index, p.summary.time, f.summary.time
        );
        // The plain polyline is coarse (tens of samples): its chords are ~1e-3 off the path.
        assert!(
            worst < 5e-3,
            "robots[{}] path deviates by {worst:.2e}",
            p.index
        );
    }
}

#[test]
fn dynamic_robots_given_only_model_and_start_arrive_in_reasonable_time() {
    // paper-fig4's start as a dynamic robot written the obvious way (`model = "dynamic"`,
    // `start`): the default, speed-normalised law, for both navigation functions. Measured
    // (examples/arrival.rs): time / (shortest / speed) 2.18 (K-R) and 2.35 (harmonic), the
    // stop within the slow-down radius included; path / shortest 1.13 and 1.31.
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../scenes/paper-fig4.toml"
    ))
    .unwrap();
    let plain = text.split("[[robots]]").next().unwrap().to_string()
        + "[[robots]]\nmodel = \"dynamic\"\nstart = [-1.0, 0.1]\n";
    for function in ["koditschek-rimon", "harmonic"] {
        let text = plain.replacen(
            "[navigation]\n",
            &format!("[navigation]\nfunction = \"{function}\"\n"),
            1,
        );
        let scene = Scene::from_toml_str(&text, "fig4-dynamic.toml").unwrap();
        let robot = scene.robots[0];
        assert_eq!(
            (robot.speed, robot.damping),
            (Some(conav::scene::DEFAULT_SPEED), 0.0),
            "the default dynamic law"
        );
        let map = build(&scene);
        let mission = Mission::from_scene(&map, &scene).unwrap();
        let run = mission.run_robot(0).unwrap();
        let what = format!("{function}: {}", describe(&run));
        assert!(run.summary.verified(), "{what}");
        let p = mission.path_report(&run);
        let (time, length) = (p.time_ratio.unwrap(), p.length_ratio.unwrap());
        assert!(
            time < 2.6 && length < 1.35,
            "{what}: time / ideal {time:.3}, length / shortest {length:.3}"
        );
    }
}
