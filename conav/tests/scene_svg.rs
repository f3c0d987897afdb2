//! `shape = "svg"` in scene files: path data and file elements (relative to the scene file)
//! become rounded boundaries the engine maps to near machine precision; mistakes name the field.

mod support;

use conav::scene::Scene;
use std::path::PathBuf;
use support::{boundary_residual, default_map};

const PLAN: &str = r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 12 8">
  <path id="walls" d="M0 0 H12 V8 H0 Z"/>
  <path id="desk" transform="translate(3,2)" d="M0 0 h2 v1 h-2 Z"/>
  <circle id="pillar" cx="6" cy="5.5" r="0.4"/>
  <g id="layer"><path d="M1 1 h1 v1 z"/></g>
</svg>"#;

const SCENE: &str = r#"
[workspace]
boundary = { shape = "svg", file = "plan.svg", id = "walls", corner_radius = 0.3 }
[[obstacles]]
shape = "svg"
file = "plan.svg"
id = "desk"
corner_radius = 0.1
[[obstacles]]
shape = "svg"
path = "M8 2 C 9 1, 10 3, 9.5 3.5 S 8 4, 8 2 Z"
[[obstacles]]
shape = "svg"
file = "plan.svg"
id = "pillar"
"#;

/// A fresh directory holding plan.svg.
fn plan_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("conav-scene-svg-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("plan.svg"), PLAN).unwrap();
    dir
}

#[test]
fn svg_outlines_map_to_circles_between_the_nodes() {
    let dir = plan_dir("ok");
    std::fs::write(dir.join("scene.toml"), SCENE).unwrap();
    let scene = Scene::load(dir.join("scene.toml")).unwrap_or_else(|e| panic!("{e}"));
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(scene.region.obstacle_count(), 3);
    // The desk is translated by the element's transform: (4, 2.5) is its centre.
    let desk = scene
        .region
        .boundary(conav::transform::BoundaryRole::Obstacle(0));
    let mean = (0..64)
        .map(|j| desk.point(j as f64 * std::f64::consts::TAU / 64.0))
        .sum::<conav::C64>()
        / 64.0;
    assert!((mean - conav::C64::new(4.0, 2.5)).norm() < 0.05, "{mean}");
    let map = default_map(&scene);
    let report = map.report();
    assert!(report.converged());
    let residual = boundary_residual(&map, 4000);
    eprintln!(
        "svg: {} sweeps, circularity {:.2e}, residual {residual:.2e}, nodes {:?}",
        report.sweeps,
        report.max_circularity(),
        report.nodes
    );
    assert!(residual < 1e-10, "{residual:.3e}");
}

#[test]
fn svg_mistakes_name_the_field() {
    let dir = plan_dir("bad");
    let cases = [
        (
            "shape = \"svg\"\nfile = \"plan.svg\"\nid = \"nowhere\"",
            "has no element with id \"nowhere\"",
        ),
        (
            "shape = \"svg\"\nfile = \"plan.svg\"\nid = \"layer\"",
            "is a <g>, not a path or basic shape",
        ),
        (
            "shape = \"svg\"\nfile = \"missing.svg\"\nid = \"x\"",
            "cannot read SVG file",
        ),
        (
            "shape = \"svg\"\npath = \"M0 0 L1 x Z\"",
            "malformed path data",
        ),
        (
            "shape = \"svg\"\npath = \"M5 5 h1 v1 Z M7 7 h1 v1 Z\"",
            "2 subpaths",
        ),
        ("shape = \"svg\"\npath = \"M5 5 h1 v1\"", "is not closed"),
        (
            "shape = \"svg\"",
            "give either `path` (SVG path data) or both `file` and `id`",
        ),
        (
            "shape = \"svg\"\npath = \"M5 5 h1 v1 h-1 Z\"\ncorner_radius = -1",
            "corner_radius` = -1 must be positive",
        ),
    ];
    for (table, fragment) in cases {
        let text = format!(
            "[workspace]\nboundary = {{ shape = \"circle\", center = [6, 4], radius = 9 }}\n\
             [[obstacles]]\n{table}\n"
        );
        let error = Scene::from_toml_str_in(&text, "bad.toml", &dir).expect_err(table);
        let message = error.to_string();
        assert!(
            message.starts_with("bad.toml: obstacles[0]") && message.contains(fragment),
            "{table:?}: {message}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}
