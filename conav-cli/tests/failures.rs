//! Loud failures: runs in which a robot does not arrive write every output, exit with status 3
//! and say on stderr which robot, how it ended and what to change — and the advice works: each
//! test applies it and checks that the robot then arrives.

mod support;

use support::{conav, stderr, temp_dir};

use std::path::{Path, PathBuf};
use std::process::Output;

/// An ellipse room with one thin ellipse at (0.5, 0), the goal `goal`, `robots` and `extra`.
fn room(goal: &str, k: &str, robots: &str, extra: &str) -> String {
    format!(
        r#"
[workspace]
boundary = {{ shape = "ellipse", center = [0, 0], semi_axes = [1.5, 1.0] }}
center = [0.0, 0.0]
[[obstacles]]
shape = "ellipse"
center = [0.5, 0.0]
semi_axes = [0.1, 0.3]
[navigation]
goal = {goal}
{k}
{robots}
{extra}
"#
    )
}

/// Runs `simulate` on `scene` written into `dir`; returns the output and the output directory.
fn simulate(dir: &Path, name: &str, scene: &str) -> (Output, PathBuf) {
    let file = dir.join(format!("{name}.toml"));
    std::fs::write(&file, scene).expect("write scene");
    let out_dir = dir.join(format!("out-{name}"));
    let out = conav(&[
        "simulate",
        file.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    (out, out_dir)
}

/// Exit status 3, the robot named, every output written with the verdict in summary.json.
fn assert_not_arrived(out: &Output, out_dir: &Path, ending: &str, expect: &[&str]) -> String {
    let err = stderr(out);
    assert_eq!(out.status.code(), Some(3), "exit {:?}: {err}", out.status);
    for want in expect {
        assert!(err.contains(want), "stderr lacks {want:?}: {err}");
    }
    for file in ["trajectories.csv", "summary.json", "workspace.png"] {
        assert!(out_dir.join(file).is_file(), "{file} not written: {err}");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(
        summary["runs"][0]["verdict"]["ending"], ending,
        "{summary:#}"
    );
    assert_eq!(summary["runs"][0]["reached_goal"], false);
    err
}

fn assert_arrives(out: &Output) {
    assert_eq!(
        out.status.code(),
        Some(0),
        "after the advice: {}",
        stderr(out)
    );
    assert!(!stderr(out).contains("did not reach"), "{}", stderr(out));
}

/// The number after "to about " in the advice.
fn suggested_t_max(err: &str) -> f64 {
    let at = err.find("to about ").expect("a suggested t_max") + "to about ".len();
    let digits: String = err[at..]
        .chars()
        .take_while(|c| c.is_ascii_digit() || *c == '.')
        .collect();
    digits.parse().expect("a number")
}

const KINEMATIC: &str = "[[robots]]\nmodel = \"kinematic\"\nstart = [1.0, 0.1]\n";
/// The same robot on the paper's plain gradient law.
const PLAIN: &str = "[[robots]]\nmodel = \"kinematic\"\nstart = [1.0, 0.1]\nlaw = \"gradient\"\n";

#[test]
fn time_limit_names_the_robot_and_a_t_max_that_works() {
    let dir = temp_dir("time");
    let scene = |t_max: f64| {
        room(
            "[0.0, 0.0]",
            "",
            KINEMATIC,
            &format!("[simulation]\nt_max = {t_max}"),
        )
    };
    let (out, out_dir) = simulate(&dir, "short", &scene(0.5));
    let err = assert_not_arrived(
        &out,
        &out_dir,
        "time_limit",
        &[
            "robots[0]",
            "ran out of time (t_max = 0.5)",
            "raise `t_max` in [simulation]",
            "exit status 3",
        ],
    );
    let t_max = suggested_t_max(&err);
    assert!(
        (5.0..=1000.0).contains(&t_max),
        "suggested t_max {t_max}: {err}"
    );
    assert_arrives(&simulate(&dir, "longer", &scene(t_max)).0);
}

#[test]
fn flat_field_of_the_plain_law_suggests_the_speed_normalised_law() {
    // Behind the obstacle φ∘T is flat near 1 (k = 6): the plain law creeps at |∇φ̃| ≈ 1e-3.
    let dir = temp_dir("flat");
    let (out, out_dir) = simulate(&dir, "flat", &room("[-0.6, 0.3]", "", PLAIN, ""));
    let err = assert_not_arrived(
        &out,
        &out_dir,
        "flat_field",
        &[
            "robots[0]",
            "flat field",
            "|∇φ̃| =",
            "remove its `law = \"gradient\"`",
        ],
    );
    assert_arrives(&simulate(&dir, "default", &room("[-0.6, 0.3]", "", KINEMATIC, "")).0);
    // The other way out it names works too.
    let t_max = suggested_t_max(&err);
    let longer = format!("[simulation]\nt_max = {t_max}");
    assert_arrives(&simulate(&dir, "tmax", &room("[-0.6, 0.3]", "", PLAIN, &longer)).0);
}

#[test]
fn start_on_a_saddles_stable_manifold_is_told_to_move() {
    let dir = temp_dir("saddle");
    // The plain law: the normalised one amplifies the rounding off the axis and escapes.
    let on_axis = "[[robots]]\nmodel = \"kinematic\"\nstart = [1.0, 0.0]\nlaw = \"gradient\"\n";
    let (out, out_dir) = simulate(&dir, "saddle", &room("[0.0, 0.0]", "", on_axis, ""));
    assert_not_arrived(
        &out,
        &out_dir,
        "saddle",
        &[
            "robots[0]",
            "stalled at a saddle",
            "move `start` of robots[0]",
        ],
    );
    let off_axis = "[[robots]]\nmodel = \"kinematic\"\nstart = [1.0, 0.001]\nlaw = \"gradient\"\n";
    assert_arrives(&simulate(&dir, "moved", &room("[0.0, 0.0]", "", off_axis, "")).0);
}

/// A disk with two circular holes symmetric about the real axis, goal near the right edge:
/// k = 2 leaves a spurious minimum on the left (the sphere world of `navigation_critical`).
fn two_holes(k: u32) -> String {
    format!(
        r#"
[workspace]
boundary = {{ shape = "circle", center = [0, 0], radius = 1.0 }}
center = [0.0, 0.0]
[[obstacles]]
shape = "circle"
center = [0.0, 0.5]
radius = 0.3
[[obstacles]]
shape = "circle"
center = [0.0, -0.5]
radius = 0.3
[navigation]
goal = [0.9, 0.0]
k = {k}
[[robots]]
model = "kinematic"
start = [-0.8, 0.1]
speed = 0.5
"#
    )
}

#[test]
fn spurious_minimum_warns_and_names_a_k_that_passes() {
    let dir = temp_dir("minimum");
    let (out, out_dir) = simulate(&dir, "k2", &two_holes(2));
    let err = assert_not_arrived(
        &out,
        &out_dir,
        "spurious_minimum",
        &[
            "warning:",
            "critical-point check of the navigation function (k = 2) failed",
            "spurious minima",
            "robots[0]",
            "stalled at a spurious minimum",
            "raise `k` in [navigation] (now 2)",
        ],
    );
    let at = err.find("passes for k = ").expect("a k that passes") + "passes for k = ".len();
    let k: u32 = err[at..]
        .chars()
        .take_while(char::is_ascii_digit)
        .collect::<String>()
        .parse()
        .unwrap();
    assert!((3..=18).contains(&k), "suggested k {k}: {err}");
    assert_arrives(&simulate(&dir, "better", &two_holes(k)).0);
}

#[test]
fn demo_and_simulate_document_the_exit_codes() {
    let out = conav(&["--help"]);
    let help = String::from_utf8_lossy(&out.stdout);
    for want in ["Exit status", "0 ", "1 ", "2 ", "3 "] {
        assert!(help.contains(want), "--help lacks {want:?}: {help}");
    }
    let usage = conav(&["simulate"]);
    assert_eq!(usage.status.code(), Some(2), "{}", stderr(&usage));
    let error = conav(&["simulate", "no-such-scene.toml"]);
    assert_eq!(error.status.code(), Some(1), "{}", stderr(&error));
}
