//! Unicycle robots on the shipped scenes (the paper's, twelve ellipses, the office grid map)
//! and in scene files: every run arrives (position within the goal tolerance ≤ 1e-3 and, when
//! asked, heading within 1e-3 rad), never exceeds its limits (checked from the recorded v, ω),
//! keeps a positive clearance, and its Lyapunov function never rises; hostile scene entries
//! are errors naming `robots[i].field`.

use conav::C64;
use conav::control::unicycle::wrap;
use conav::mission::{Mission, RobotRun};
use conav::navigation::CriticalPointParams;
use conav::scene::{NavigationSpec, RobotModel, RobotSpec, Scene, UnicycleSpec};
use std::f64::consts::PI;

mod support;
use support::{default_map as build, shipped_scene as load};

/// Per scene start: a unicycle facing each of four directions, alternately forward-only and
/// reversing, every other one with a final heading.
fn unicycles(scene: &Scene, max_speed: f64) -> Vec<RobotSpec> {
    let mut out = Vec::new();
    for (i, r) in scene.robots.iter().enumerate() {
        for k in 0..2 {
            let j = 2 * i + k;
            out.push(RobotSpec {
                model: RobotModel::Unicycle,
                speed: None,
                unicycle: Some(UnicycleSpec {
                    heading: 0.5 * PI * j as f64 + 0.3,
                    max_speed,
                    max_turn_rate: 1.5,
                    max_acceleration: None,
                    reverse: j % 3 == 1,
                    final_heading: (k == 1).then_some(-1.0 + 0.7 * i as f64),
                }),
                ..*r
            });
        }
    }
    out
}

fn check(name: &str, scene: &Scene, runs: &[RobotRun]) {
    for run in runs {
        let u = run.robot.unicycle.expect("a unicycle");
        let s = &run.summary;
        let (mut vmax, mut wmax) = (0.0f64, 0.0f64);
        for p in &run.record.poses {
            vmax = vmax.max(p.v.abs());
            wmax = wmax.max(p.omega.abs());
        }
        let last = run.record.poses.last().expect("poses");
        let heading_error = u.final_heading.map(|h| wrap(last.theta - h).abs());
        println!(
            "{name} robots[{}] from ({:.2}, {:.2}) θ0 {:+.2}{}{}: {:?} t {:.1} |Δx| {:.1e} Δθ {} |v|max {:.3}/{} |ω|max {:.3}/{} clearance {:.4} V↑ {:.1e}",
            run.index,
            s.start.re,
            s.start.im,
            u.heading,
            if u.reverse { " rev" } else { "" },
            u.final_heading
                .map_or(String::new(), |h| format!(" θf {h:+.2}")),
            s.stop,
            s.time,
            s.final_distance,
            heading_error.map_or("-".into(), |e| format!("{e:.1e}")),
            vmax,
            u.max_speed,
            wmax,
            u.max_turn_rate,
            s.min_clearance,
            s.lyapunov.max_increase,
        );
        let what = format!("{name} robots[{}]", run.index);
        assert!(s.reached_goal, "{what}: {:?} at t {}", s.stop, s.time);
        assert!(
            s.final_distance <= scene.simulation.goal_tolerance.max(1e-6)
                && s.final_distance <= 1e-3,
            "{what}"
        );
        if let Some(e) = heading_error {
            assert!(e <= 1e-3, "{what}: heading error {e:.2e}");
        }
        assert!(vmax <= u.max_speed * (1.0 + 1e-12), "{what}: |v| {vmax}");
        assert!(
            wmax <= u.max_turn_rate * (1.0 + 1e-12),
            "{what}: |ω| {wmax}"
        );
        if !u.reverse {
            assert!(
                run.record.poses.iter().all(|p| p.v >= 0.0),
                "{what}: reversed"
            );
        }
        assert!(s.min_clearance > 0.0, "{what}");
        assert!(
            s.lyapunov.non_increasing,
            "{what}: V rose by {:.2e}",
            s.lyapunov.max_increase
        );
    }
}

fn run_scene(name: &str, max_speed: f64) {
    let mut scene = load(name);
    let map = build(&scene);
    // A scene without a goal and robots (twelve ellipses, a map benchmark): the goal at the
    // map centre between the rows, four starts near the outer boundary, and k = 10 (with
    // k = 6 the unicycle from (−1.5, −0.9) had not arrived at t_max = 200, not investigated
    // further; with k = 10 the critical-point check finds one minimum and 12 saddles).
    let nav = scene.navigation.unwrap_or(NavigationSpec {
        goal: C64::new(0.0, 0.3),
        k: 10.0,
        function: conav::navigation::FunctionKind::KoditschekRimon,
    });
    if scene.robots.is_empty() {
        let template = Scene::from_toml_str(
            "[workspace]\nboundary = { shape = \"circle\", center = [0, 0], radius = 1 }\n[[robots]]\nmodel = \"kinematic\"\nstart = [0, 0]\n",
            "template",
        )
        .expect("template")
        .robots[0];
        for start in [(-1.5, -0.9), (1.6, 0.3), (0.8, -1.1), (-0.8, 1.0)] {
            scene.robots.push(RobotSpec {
                start: C64::new(start.0, start.1),
                ..template
            });
        }
    }
    let robots = unicycles(&scene, max_speed);
    let mission = Mission::new(&map, &nav, &robots, &scene.simulation).expect("mission");
    let critical = mission.check_critical_points(&CriticalPointParams::default());
    println!(
        "{name}: k = {}, {} minima, {} saddles, ok {}",
        nav.k,
        critical.minima.len(),
        critical.saddles.len(),
        critical.ok
    );
    let runs = mission.run().expect("runs");
    check(name, &scene, &runs);
}

#[test]
fn unicycles_on_paper_fig2() {
    run_scene("paper-fig2.toml", 0.5);
}

#[test]
fn unicycles_on_paper_fig4() {
    run_scene("paper-fig4.toml", 0.5);
}

#[test]
fn unicycles_among_twelve_ellipses() {
    run_scene("twelve-ellipses.toml", 0.5);
}

#[test]
fn unicycles_in_the_office() {
    run_scene("office/office.toml", 0.5);
}

#[test]
fn the_shipped_unicycle_scene_runs() {
    let scene = load("unicycle.toml");
    assert!(scene.robots.iter().all(|r| r.model == RobotModel::Unicycle));
    let map = build(&scene);
    let mission = Mission::from_scene(&map, &scene).expect("mission");
    let runs = mission.run().expect("runs");
    check("unicycle.toml", &scene, &runs);
}

const BASE: &str = r#"
[workspace]
boundary = { shape = "ellipse", center = [0, 0], semi_axes = [1.6, 1.3] }
[[obstacles]]
shape = "circle"
center = [-0.5, -0.4]
radius = 0.2
[navigation]
goal = [0.0, 0.0]
[[robots]]
model = "kinematic"
start = [1.0, 0.6]
[[robots]]
model = "unicycle"
start = [-1.0, 0.6]
heading = 1.0
max_speed = 0.5
max_turn_rate = 2.0
"#;

fn error(from: &str, to: &str) -> String {
    assert!(BASE.contains(from), "{from}");
    Scene::from_toml_str(&BASE.replacen(from, to, 1), "u.toml")
        .expect_err("accepted")
        .to_string()
}

#[test]
fn hostile_unicycle_entries_name_the_field() {
    let ok = Scene::from_toml_str(BASE, "u.toml").expect("base");
    let u = ok.robots[1].unicycle.expect("unicycle");
    assert_eq!(
        (u.heading, u.max_speed, u.max_turn_rate, u.reverse),
        (1.0, 0.5, 2.0, false)
    );
    for (from, to, fragment) in [
        (
            "max_speed = 0.5",
            "max_speed = 0.0",
            "robots[1].max_speed = 0 must be positive",
        ),
        (
            "max_speed = 0.5",
            "max_speed = -1.0",
            "robots[1].max_speed = -1 must be positive",
        ),
        (
            "max_speed = 0.5",
            "max_speed = nan",
            "robots[1].max_speed = NaN is not a finite number",
        ),
        (
            "max_turn_rate = 2.0",
            "max_turn_rate = 0",
            "robots[1].max_turn_rate",
        ),
        (
            "max_turn_rate = 2.0",
            "max_turn_rate = -inf",
            "robots[1].max_turn_rate = -inf is not a finite",
        ),
        (
            "heading = 1.0",
            "heading = inf",
            "robots[1].heading = inf is not a finite number",
        ),
        (
            "heading = 1.0",
            "final_heading = nan",
            "robots[1].final_heading = NaN is not a finite number",
        ),
        (
            "heading = 1.0",
            "final_heading = inf",
            "robots[1].final_heading = inf",
        ),
        (
            "heading = 1.0",
            "max_acceleration = 0.0",
            "robots[1].max_acceleration = 0 must be positive",
        ),
        (
            "heading = 1.0",
            "gain = 2.0",
            "robots[1].gain is only allowed for kinematic and dynamic robots",
        ),
        (
            "start = [1.0, 0.6]",
            "start = [1.0, 0.6]\nheading = 0.5",
            "robots[0].heading is only allowed for unicycle robots",
        ),
        (
            "start = [1.0, 0.6]",
            "start = [1.0, 0.6]\nmax_speed = 0.5",
            "robots[0].max_speed is only allowed for unicycle",
        ),
        ("heading = 1.0", "reverse = 1", "robots[1]"),
    ] {
        let message = error(from, to);
        assert!(message.contains(fragment), "{to}: {message}");
    }
}
