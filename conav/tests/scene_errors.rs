//! Scene files with mistakes: every error names the file, the field or boundary, and the problem.

use conav::scene::{Scene, SceneProblem};

/// A valid scene: an ellipse with two obstacles, a goal and two robots.
const BASE: &str = r#"
[workspace]
boundary = { shape = "ellipse", center = [0, 0], semi_axes = [1.6, 1.3] }

[[obstacles]]
shape = "ellipse"
center = [0.55, 0.33]
semi_axes = [0.28, 0.12]
angle = 0.5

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
model = "dynamic"
start = [-1.0, 0.6]
damping = 3.2
"#;

/// `BASE` with the first occurrence of `from` replaced by `to`.
fn edited(from: &str, to: &str) -> String {
    assert!(BASE.contains(from), "BASE lacks {from:?}");
    BASE.replacen(from, to, 1)
}

/// Parses `text` expecting an error whose message contains every fragment.
fn expect_error(text: &str, fragments: &[&str]) -> SceneProblem {
    let err = Scene::from_toml_str(text, "test.toml").expect_err("invalid scene accepted");
    let message = err.to_string();
    assert!(
        message.starts_with("test.toml: "),
        "message {message:?} does not name the file"
    );
    for fragment in fragments {
        assert!(
            message.contains(fragment),
            "message {message:?}\nlacks {fragment:?}"
        );
    }
    *err.problem
}

#[test]
fn law_and_function_keys_are_read() {
    let text = edited(
        "start = [1.0, 0.6]",
        "start = [1.0, 0.6]\nlaw = \"gradient\"",
    )
    .replacen(
        "[navigation]\n",
        "[navigation]\nfunction = \"harmonic\"\n",
        1,
    );
    let scene = Scene::from_toml_str(&text, "test.toml").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        scene.robots[0].speed, None,
        "law = \"gradient\" is the plain law"
    );
    let nav = scene.navigation.expect("navigation");
    assert_eq!(nav.function, conav::navigation::FunctionKind::Harmonic);
    let text = edited(
        "start = [1.0, 0.6]",
        "start = [1.0, 0.6]\nlaw = \"normalised\"\nspeed = 0.2",
    );
    let scene = Scene::from_toml_str(&text, "test.toml").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(scene.robots[0].speed, Some(0.2));
    // A dynamic robot: the normalised law (its default) takes a speed and damps by itself
    // (damping 0 unless given); the plain law keeps the default damping.
    let text = edited("damping = 3.2", "law = \"normalised\"\nspeed = 0.3");
    let scene = Scene::from_toml_str(&text, "test.toml").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        (scene.robots[1].speed, scene.robots[1].damping),
        (Some(0.3), 0.0)
    );
    let text = edited("damping = 3.2", "law = \"gradient\"");
    let scene = Scene::from_toml_str(&text, "test.toml").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        (scene.robots[1].speed, scene.robots[1].damping),
        (None, conav::scene::DEFAULT_DAMPING)
    );
}

#[test]
fn the_base_scene_is_valid_and_gets_defaults() {
    let scene = Scene::from_toml_str(BASE, "test.toml").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(scene.region.obstacle_count(), 2);
    let nav = scene.navigation.expect("navigation");
    assert_eq!(nav.k, conav::scene::DEFAULT_K);
    let (kin, dynamic) = (scene.robots[0], scene.robots[1]);
    // Kinematic and dynamic robots with no `law` drive speed-normalised at the default speed;
    // the function is Koditschek–Rimon.
    assert_eq!(
        (kin.gain, kin.speed),
        (1.0, Some(conav::scene::DEFAULT_SPEED))
    );
    assert_eq!(dynamic.speed, Some(conav::scene::DEFAULT_SPEED));
    assert_eq!(
        nav.function,
        conav::navigation::FunctionKind::KoditschekRimon
    );
    assert_eq!((dynamic.mass, dynamic.damping), (1.0, 3.2));
    assert_eq!(scene.simulation, conav::scene::SimulationSpec::default());
    assert_eq!(
        (scene.center, scene.tolerance, scene.nodes),
        (None, None, None)
    );
}

#[test]
fn malformed_toml_reports_the_line() {
    let problem = expect_error(
        &edited("[navigation]", "[navigation"),
        &["line 16", "[navigation"],
    );
    assert!(matches!(problem, SceneProblem::Syntax(_)), "{problem:?}");
}

#[test]
fn unknown_keys_are_rejected_with_the_allowed_ones() {
    expect_error(
        &edited("[navigation]\n", "[navigation]\nkk = 6\n"),
        &["unknown field `kk`", "`goal`", "`k`"],
    );
    expect_error(
        &edited("radius = 0.2", "radius = 0.2\nradiu = 0.2"),
        &[
            "obstacles[1] (line 11): unknown field `radiu`",
            "`center`",
            "`radius`",
        ],
    );
    expect_error(
        &format!("{BASE}\n[simulations]\nt_max = 1\n"),
        &["unknown field `simulations`"],
    );
}

#[test]
fn unknown_shapes_and_models_list_what_is_allowed() {
    expect_error(
        &edited("shape = \"circle\"", "shape = \"blob\""),
        &[
            "obstacles[1] (line 11): unknown variant `blob`",
            "`circle`",
            "`inverted_ellipse`",
            "`letter_c`",
        ],
    );
    expect_error(
        &edited("model = \"dynamic\"", "model = \"wheeled\""),
        &[
            "robots[1] (line 23): unknown variant `wheeled`",
            "`kinematic`",
            "`dynamic`",
        ],
    );
}

#[test]
fn missing_fields_are_named() {
    expect_error(
        &edited("radius = 0.2\n", ""),
        &["obstacles[1] (line 11): missing field `radius`"],
    );
    expect_error(
        &edited("start = [1.0, 0.6]\n", ""),
        &["robots[0] (line 19): missing field `start`"],
    );
    expect_error(
        &edited("semi_axes = [1.6, 1.3] }", "semi_axes = [1.6, \"x\"] }"),
        &["workspace.boundary (line 3): invalid type: string \"x\", expected f64"],
    );
    expect_error(
        "[navigation]\ngoal = [0, 0]\n",
        &["missing field `workspace`"],
    );
}

#[test]
fn non_finite_numbers_are_rejected() {
    let problem = expect_error(
        &edited("radius = 0.2", "radius = nan"),
        &["obstacles[1]: circle: `radius` = NaN is not a finite number"],
    );
    assert!(matches!(problem, SceneProblem::Shape { .. }), "{problem:?}");
    expect_error(
        &edited("goal = [0.0, 0.0]", "goal = [inf, 0.0]"),
        &["navigation.goal[0] = inf is not a finite number"],
    );
    expect_error(
        &edited("damping = 3.2", "damping = -inf"),
        &["robots[1].damping = -inf is not a finite number"],
    );
}

#[test]
fn points_outside_the_workspace_are_rejected_with_the_boundary() {
    let problem = expect_error(
        &edited("goal = [0.0, 0.0]", "goal = [0.55, 0.33]"),
        &["navigation.goal (0.55, 0.33) is inside obstacles[0] (ellipse)"],
    );
    assert!(
        matches!(problem, SceneProblem::Placement { .. }),
        "{problem:?}"
    );
    expect_error(
        &edited("start = [-1.0, 0.6]", "start = [5.0, 0.0]"),
        &["robots[1].start (5, 0) is beyond the outer boundary (ellipse)"],
    );
    expect_error(
        &edited("[workspace]\n", "[workspace]\ncenter = [-0.5, -0.2]\n"),
        &["workspace.center (-0.5, -0.2) is on obstacles[1] (circle)"],
    );
}

#[test]
fn geometry_errors_name_the_obstacles() {
    let problem = expect_error(
        &edited("center = [-0.5, -0.4]", "center = [0.4, 0.3]"),
        &["obstacles[0] (ellipse) and obstacles[1] (circle) overlap"],
    );
    assert!(matches!(problem, SceneProblem::Geometry(_)), "{problem:?}");
    expect_error(
        &edited("center = [-0.5, -0.4]", "center = [-1.5, -0.4]"),
        &["obstacles[1] (circle) crosses the outer boundary"],
    );
}

#[test]
fn out_of_range_values_are_rejected() {
    let cases = [
        (
            ("damping = 3.2", "damping = -1"),
            "robots[1].damping = -1 must be ≥ 0",
        ),
        (
            ("[navigation]\n", "[navigation]\nk = 0.5\n"),
            "navigation.k = 0.5 must be ≥ 1",
        ),
        (
            ("start = [1.0, 0.6]", "start = [1.0, 0.6]\ngain = 0"),
            "robots[0].gain = 0 must be positive",
        ),
        (
            ("start = [1.0, 0.6]", "start = [1.0, 0.6]\nspeed = -0.5"),
            "robots[0].speed = -0.5 must be positive",
        ),
        (
            ("[workspace]\n", "[workspace]\nnodes = 100\n"),
            "workspace.nodes = 100 must be a power of two between 16 and 4096",
        ),
        (
            ("[workspace]\n", "[workspace]\ntolerance = 0\n"),
            "workspace.tolerance = 0 must lie in (0, 1)",
        ),
        (
            ("start = [1.0, 0.6]", "start = [1.0, 0.6]\nmass = 2"),
            "robots[0].mass is only allowed for dynamic robots, but this robot is kinematic",
        ),
        (
            (
                "damping = 3.2",
                "damping = 3.2\nlaw = \"gradient\"\nspeed = 1",
            ),
            "robots[1].speed is set but law = \"gradient\" has no speed",
        ),
        (
            (
                "start = [1.0, 0.6]",
                "start = [1.0, 0.6]\nlaw = \"gradient\"\nspeed = 0.5",
            ),
            "robots[0].speed is set but law = \"gradient\" has no speed",
        ),
        (
            ("[navigation]\n", "[navigation]\nfunction = \"harmonik\"\n"),
            "unknown variant `harmonik`",
        ),
        (
            ("radius = 0.2", "radius = -0.2"),
            "obstacles[1]: circle: `radius` = -0.2 must be positive",
        ),
    ];
    for ((from, to), fragment) in cases {
        expect_error(&edited(from, to), &[fragment]);
    }
    let text = format!("{BASE}\n[simulation]\nt_max = -5\n");
    expect_error(&text, &["simulation.t_max = -5 must be positive"]);
}

#[test]
fn fourier_and_polar_terms_are_checked() {
    let polar = r#"shape = "polar"
center = [-0.5, -0.4]
radius = [[0, 0.2, 0.0], [2.5, 0.01, 0.0]]"#;
    expect_error(
        &edited(
            "shape = \"circle\"\ncenter = [-0.5, -0.4]\nradius = 0.2",
            polar,
        ),
        &["obstacles[1].radius[1] (k) = 2.5 must be an integer frequency"],
    );
    let looped = r#"shape = "fourier"
coefficients = [[0, -0.5, -0.4], [1, 0.15, 0.0], [-2, 0.12, 0.0]]"#;
    expect_error(
        &edited(
            "shape = \"circle\"\ncenter = [-0.5, -0.4]\nradius = 0.2",
            looped,
        ),
        &["obstacles[1] (fourier) intersects itself near ("],
    );
}

#[test]
fn unreadable_files_are_named() {
    let err = Scene::load("/nonexistent/scene.toml").expect_err("missing file loaded");
    let message = err.to_string();
    assert!(
        message.starts_with("/nonexistent/scene.toml: cannot read the file"),
        "message {message:?}"
    );
}
