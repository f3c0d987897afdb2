//! The command line end to end: outputs, exit codes and error messages.

mod support;

use support::{conav, stderr, temp_file};

#[test]
fn map_json_reports_the_paper_scene() {
    let out = conav(&["map", "scenes/paper-fig2.toml", "--json"]);
    assert!(
        out.status.success(),
        "exit {:?}: {}",
        out.status,
        stderr(&out)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    assert_eq!(v["converged"], true);
    let sweeps = v["sweeps"].as_u64().unwrap();
    assert!((7..=9).contains(&sweeps), "sweeps {sweeps}");
    let change = v["change"].as_f64().unwrap();
    assert!(change < 1e-13, "change {change:.2e}");
    let circ = v["circularity"].as_f64().unwrap();
    assert!(circ < 1e-12, "circularity {circ:.2e}");
    assert_eq!(v["circles"].as_array().unwrap().len(), 4);
    assert_eq!(v["nodes"].as_array().unwrap().len(), 5);
    assert_eq!(v["center"], serde_json::json!([0.0, 0.0]));
    assert!(v["build_seconds"].as_f64().unwrap() > 0.0);
    for c in v["circles"].as_array().unwrap() {
        let r = c["radius"].as_f64().unwrap();
        assert!(r > 0.0 && r < 1.0, "radius {r}");
    }
}

#[test]
fn map_summary_names_obstacles() {
    let out = conav(&["map", "scenes/paper-fig4.toml"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("obstacles[3] (ellipse)"), "{text}");
    assert!(text.contains("Converged"), "{text}");
}

#[test]
fn forced_too_few_nodes_fails_with_report() {
    let out = conav(&["map", "scenes/paper-fig2.toml", "--json", "--nodes", "16"]);
    assert!(!out.status.success(), "16 nodes cannot reach 1e-13");
    let err = stderr(&out);
    assert!(
        err.contains("did not converge") && err.contains("best change"),
        "{err}"
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("report still printed");
    assert_eq!(v["converged"], false);
    assert!(v["best_change"].as_f64().unwrap().is_finite());
}

#[test]
fn invalid_scenes_are_errors_naming_the_problem() {
    let overlap = temp_file(
        "overlap",
        "scene.toml",
        r#"
[workspace]
boundary = { shape = "circle", center = [0, 0], radius = 2 }
[[obstacles]]
shape = "circle"
center = [0, 0]
radius = 0.5
[[obstacles]]
shape = "ellipse"
center = [0.6, 0]
semi_axes = [0.3, 0.2]
"#,
    );
    let out = conav(&["map", overlap.to_str().unwrap()]);
    assert!(!out.status.success());
    let err = stderr(&out);
    assert!(
        err.contains("obstacles[0]") && err.contains("obstacles[1]"),
        "{err}"
    );

    let unknown = temp_file(
        "unknown",
        "scene.toml",
        "[workspace]\nboundary = { shape = \"circle\", center = [0, 0], radius = 1 }\ncentre = [0, 0]\n",
    );
    let out = conav(&["map", unknown.to_str().unwrap()]);
    assert!(!out.status.success());
    assert!(stderr(&out).contains("centre"), "{}", stderr(&out));

    let missing = conav(&["map", "no/such/scene.toml"]);
    assert!(!missing.status.success());
    assert!(
        stderr(&missing).contains("no/such/scene.toml"),
        "{}",
        stderr(&missing)
    );
}

#[test]
fn eval_writes_csv_and_rejects_points_outside() {
    let pts = temp_file("eval", "points.csv", "x,y\n0,0\n0.3,0.2\n1.0,0.6\n");
    let out = conav(&[
        "eval",
        "scenes/paper-fig2.toml",
        "--points",
        pts.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = String::from_utf8_lossy(&out.stdout);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "x,y,Tx,Ty,dTx,dTy");
    assert_eq!(lines.len(), 4, "{text}");
    // The map is normalised at (0, 0): T = 0 there and T′ is real and positive.
    let first: Vec<f64> = lines[1].split(',').map(|f| f.parse().unwrap()).collect();
    assert!(
        first[2].abs() < 1e-14 && first[3].abs() < 1e-14,
        "T(0) = {} + {}i",
        first[2],
        first[3]
    );
    assert!(
        first[4] > 0.0 && first[5].abs() < 1e-12,
        "T'(0) = {} + {}i",
        first[4],
        first[5]
    );
    for line in &lines[1..] {
        let v: Vec<f64> = line.split(',').map(|f| f.parse().unwrap()).collect();
        assert!(
            (v[2] * v[2] + v[3] * v[3]).sqrt() < 1.0,
            "T outside the unit disk: {line}"
        );
    }

    let bad = temp_file("eval-bad", "points.csv", "0,0\n0.55,0.33\n");
    let out = conav(&[
        "eval",
        "scenes/paper-fig2.toml",
        "--points",
        bad.to_str().unwrap(),
    ]);
    assert!(!out.status.success());
    let err = stderr(&out);
    assert!(
        err.contains("line 2") && err.contains("inside obstacles[0]"),
        "{err}"
    );
    assert!(out.stdout.is_empty(), "no partial CSV on error");
}

#[test]
fn simulate_writes_trajectories_summary_and_figures() {
    let dir = std::env::temp_dir().join(format!("conav-cli-{}-simulate", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = conav(&[
        "simulate",
        "scenes/paper-fig4.toml",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let csv = std::fs::read_to_string(dir.join("trajectories.csv")).expect("trajectories.csv");
    assert!(csv.starts_with("run,t,x,y,vx,vy,phi\n"), "{}", &csv[..40]);
    let runs: std::collections::BTreeSet<&str> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(runs.into_iter().collect::<Vec<_>>(), vec!["0", "1", "2"]);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    for run in summary["runs"].as_array().unwrap() {
        assert_eq!(run["reached_goal"], true, "{run}");
        assert!(run["min_clearance"].as_f64().unwrap() > 0.0, "{run}");
        assert!(run["final_distance"].as_f64().unwrap() <= 1e-6, "{run}");
        for key in ["start", "time", "steps"] {
            assert!(!run[key].is_null(), "summary lacks {key}: {run}");
        }
    }
    for f in [
        "workspace.svg",
        "workspace.png",
        "sphere-world.svg",
        "sphere-world.png",
    ] {
        let len = std::fs::metadata(dir.join(f)).map(|m| m.len()).unwrap_or(0);
        assert!(len > 1000, "{f}: {len} bytes");
    }
}

#[test]
fn failed_simulation_leaves_no_output() {
    let scene = temp_file(
        "simfail",
        "scene.toml",
        r#"
[workspace]
boundary = { shape = "circle", center = [0, 0], radius = 1 }
[[obstacles]]
shape = "circle"
center = [0.5, 0]
radius = 0.2
[navigation]
goal = [0, 0]
"#,
    );
    let dir = scene.parent().unwrap().join("out");
    let out = conav(&[
        "simulate",
        scene.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(!out.status.success(), "a scene without robots is an error");
    assert!(stderr(&out).contains("robots"), "{}", stderr(&out));
    assert!(!dir.exists(), "nothing may be written on failure");
}

#[test]
fn saved_map_gives_identical_answers_inverse_round_trips_and_mismatch_is_refused() {
    let dir = std::env::temp_dir().join(format!("conav-cli-{}-saved", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("fig2.map.json");
    let out = conav(&[
        "map",
        "scenes/paper-fig2.toml",
        "--json",
        "--save",
        file.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    // Timing is opt-in (`--timing`, see consistency.rs).
    assert!(v.get("eval_ns").is_none(), "timed without --timing: {v}");
    let pts = temp_file("saved", "points.csv", "x,y\n0.3,0.2\n1.0,0.6\n-0.2,-0.9\n");
    let built = conav(&[
        "eval",
        "scenes/paper-fig2.toml",
        "--points",
        pts.to_str().unwrap(),
    ]);
    let loaded = conav(&[
        "eval",
        "scenes/paper-fig2.toml",
        "--points",
        pts.to_str().unwrap(),
        "--map",
        file.to_str().unwrap(),
    ]);
    assert!(
        built.status.success() && loaded.status.success(),
        "{}",
        stderr(&loaded)
    );
    assert_eq!(
        built.stdout, loaded.stdout,
        "a reloaded map must answer bit-identically"
    );

    // T⁻¹(T(z)) = z through the CLI.
    let text = String::from_utf8(built.stdout).unwrap();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|f| f.parse().unwrap()).collect())
        .collect();
    let ws: String = rows
        .iter()
        .map(|r| format!("{},{}\n", r[2], r[3]))
        .collect();
    let wfile = temp_file("saved", "w.csv", &ws);
    let inv = conav(&[
        "eval",
        "scenes/paper-fig2.toml",
        "--points",
        wfile.to_str().unwrap(),
        "--inverse",
        "--map",
        file.to_str().unwrap(),
    ]);
    assert!(inv.status.success(), "{}", stderr(&inv));
    let inv_text = String::from_utf8(inv.stdout).unwrap();
    for (line, r) in inv_text.lines().skip(1).zip(&rows) {
        let v: Vec<f64> = line.split(',').map(|f| f.parse().unwrap()).collect();
        let err = (v[2] - r[0]).hypot(v[3] - r[1]);
        assert!(
            err < 1e-10,
            "round trip error {err:.2e} for ({}, {})",
            r[0],
            r[1]
        );
    }

    let wrong = conav(&[
        "eval",
        "scenes/paper-fig4.toml",
        "--points",
        pts.to_str().unwrap(),
        "--map",
        file.to_str().unwrap(),
    ]);
    assert!(
        !wrong.status.success(),
        "a map of another scene must be refused"
    );
    assert!(
        stderr(&wrong).contains("another geometry"),
        "{}",
        stderr(&wrong)
    );
    let truncated = dir.join("truncated.json");
    let bytes = std::fs::read(&file).unwrap();
    std::fs::write(&truncated, &bytes[..bytes.len() / 2]).unwrap();
    let bad = conav(&[
        "eval",
        "scenes/paper-fig2.toml",
        "--points",
        pts.to_str().unwrap(),
        "--map",
        truncated.to_str().unwrap(),
    ]);
    assert!(!bad.status.success(), "a truncated map must be refused");
}

#[test]
fn demo_writes_the_papers_figures_and_report() {
    let dir = std::env::temp_dir().join(format!("conav-cli-{}-demo", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = conav(&["demo", "--out", dir.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    for stem in [
        "fig1-first-sweep",
        "fig1-polar-grid",
        "fig2-workspace",
        "fig2-sphere-world",
        "fig4-workspace",
        "office-workspace",
        "office-sphere-world",
        "building-atlas",
        "building-sphere-world-chart0",
    ] {
        for ext in ["svg", "png"] {
            let len = std::fs::metadata(dir.join(format!("{stem}.{ext}")))
                .map(|m| m.len())
                .unwrap_or(0);
            assert!(len > 1000, "{stem}.{ext}: {len} bytes");
        }
    }
    // Not a terminal: one progress line per step on stderr.
    for step in 1..=5 {
        let line = format!("conav: step {step}/5: ");
        assert!(
            stderr(&out).contains(&line),
            "no {line:?}: {}",
            stderr(&out)
        );
    }
    let svg = |stem: &str| std::fs::read_to_string(dir.join(format!("{stem}.svg"))).unwrap();
    for stem in ["fig2-workspace", "fig4-workspace", "office-workspace"] {
        let text = svg(stem);
        assert!(
            text.contains("level sets of φ∘T"),
            "{stem}: no contour caption"
        );
        assert!(
            text.contains("\nobstacles[0]\n"),
            "{stem}: obstacles unlabelled"
        );
    }
    assert!(
        svg("office-sphere-world").contains("circled"),
        "tiny disk not noted"
    );
    assert!(
        !svg("fig1-polar-grid").contains("z_c"),
        "z_c printed literally"
    );
    assert!(svg("fig1-first-sweep").contains("obstacles[0] (ellipse)"));
    let report = std::fs::read_to_string(dir.join("report.md")).expect("report.md");
    for needle in [
        "5.4675e-14",
        "3.0234e-14",
        "GoalReached",
        "no spurious minimum",
        "an office occupancy-grid map",
        "closest approach to an occupied cell",
        "covered by an atlas of charts",
        "| route (charts) | hand-over times |",
    ] {
        assert!(report.contains(needle), "report.md lacks {needle:?}");
    }
    assert!(
        !report.contains("TimeLimit") && !report.contains("Stalled"),
        "every demo robot must arrive:\n{report}"
    );
    let office: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("office-summary.json")).unwrap())
            .unwrap();
    for run in office["runs"].as_array().unwrap() {
        assert_eq!(run["reached_goal"], true, "office: {run}");
    }
    for name in ["fig2-summary.json", "fig4-summary.json"] {
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join(name)).unwrap()).unwrap();
        assert_eq!(
            v["map"]["sweeps"].as_u64(),
            Some(7),
            "{name}: the paper reports 7 sweeps"
        );
        for run in v["runs"].as_array().unwrap() {
            assert_eq!(run["reached_goal"], true, "{name}: {run}");
            assert_eq!(run["lyapunov"]["non_increasing"], true, "{name}: {run}");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn map_json_reports_how_a_grid_map_became_the_workspace() {
    let out = conav(&["map", "scenes/office/office.toml", "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    assert_eq!(v["converged"], true);
    let grid = &v["occupancy"];
    assert_eq!(grid["width"], 220);
    assert_eq!(grid["specks_removed"], 4);
    let kept = grid["clearance_kept"].as_f64().unwrap();
    assert!(kept >= 0.15, "boundaries keep only {kept}");
    assert!(v["circularity"].as_f64().unwrap() < 1e-12);
}
