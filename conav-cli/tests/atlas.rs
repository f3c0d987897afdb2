//! The command line on a building covered by an atlas of charts (`scenes/three-rooms`): `map`
//! reports the charts, `eval` answers with the chart, `simulate` writes the chart of every
//! sample, the routes and the hand-over times, the figures per chart; one-map options are
//! refused with the reason.

mod support;

use support::{conav, stderr, stdout, temp_dir, temp_file};

const SCENE: &str = "scenes/three-rooms/three-rooms.toml";

#[test]
fn map_reports_every_chart() {
    let out = conav(&["map", SCENE, "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    assert_eq!(v["atlas"], true);
    assert_eq!(v["converged"], true);
    let charts = v["charts"].as_array().unwrap();
    assert!(charts.len() >= 4, "{} charts", charts.len());
    for c in charts {
        let change = c["best_change"].as_f64().unwrap();
        assert!(change < 1e-13, "chart {}: change {change:.2e}", c["chart"]);
        assert_eq!(c["map"]["converged"], true);
        let crowding = c["crowding"].as_f64().unwrap();
        assert!(crowding > 1e-5 && crowding <= 1.0, "crowding {crowding}");
    }
    assert!(v["doors"].as_array().unwrap().len() >= 3);
    let text = stdout(&conav(&["map", SCENE]));
    assert!(
        text.contains("charts over") && text.contains("door 0:"),
        "{text}"
    );
}

#[test]
fn simulate_writes_charts_routes_and_switches() {
    let dir = temp_dir("atlas-simulate");
    let out = conav(&["simulate", SCENE, "--out", dir.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "exit {:?}: {}",
        out.status,
        stderr(&out)
    );
    let csv = std::fs::read_to_string(dir.join("trajectories.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert_eq!(header, "run,t,x,y,vx,vy,phi,chart,theta,v,omega");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let runs = summary["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 4);
    for run in runs {
        assert_eq!(run["reached_goal"], true, "{run}");
        let charts = run["route"]["charts"].as_array().unwrap();
        let switches = run["switches"].as_array().unwrap();
        assert_eq!(switches.len() + 1, charts.len(), "{run}");
        assert!(run["closest_to_blocked"].as_f64().unwrap() >= 0.2, "{run}");
        // The chart column follows the route, switching at the recorded times.
        let robot = run["robot"].as_u64().unwrap().to_string();
        let rows: Vec<Vec<&str>> = csv
            .lines()
            .skip(1)
            .map(|l| l.split(',').collect::<Vec<_>>())
            .filter(|f| f[0] == robot)
            .collect();
        let mut seen: Vec<u64> = Vec::new();
        for r in &rows {
            let c: u64 = r[7].parse().unwrap();
            if seen.last() != Some(&c) {
                seen.push(c);
            }
        }
        let route: Vec<u64> = charts.iter().map(|c| c.as_u64().unwrap()).collect();
        assert_eq!(seen, route, "robots[{robot}]");
        for (s, pair) in switches.iter().zip(route.windows(2)) {
            let t = s["t"].as_f64().unwrap();
            let first_after = rows
                .iter()
                .find(|r| r[7].parse::<u64>().unwrap() == pair[1])
                .unwrap();
            assert!(first_after[1].parse::<f64>().unwrap() > t, "switch {s}");
        }
    }
    for f in ["atlas.png", "atlas.svg"] {
        assert!(dir.join(f).exists(), "{f}");
    }
    let spheres = std::fs::read_dir(&dir)
        .unwrap()
        .filter(|e| {
            let n = e.as_ref().unwrap().file_name();
            let n = n.to_string_lossy();
            n.starts_with("sphere-world-chart") && n.ends_with(".png")
        })
        .count();
    assert!(spheres >= 4, "{spheres} sphere-world figures");
}

#[test]
fn eval_names_the_chart_and_marks_points_outside() {
    let points = temp_file("atlas-eval", "p.csv", "x,y\n1.5,1.0\n2.5,7.5\n5.0,5.0\n");
    let out = conav(&[
        "eval",
        SCENE,
        "--points",
        points.to_str().unwrap(),
        "--outside",
        "mark",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "x,y,chart,Tx,Ty,dTx,dTy,location");
    assert!(
        lines[1].ends_with(",inside") && lines[2].ends_with(",inside"),
        "{text}"
    );
    // (5, 5) is inside the wall between the west and middle rooms.
    assert_eq!(lines[3], "5,5,,,,,,outside_charts");
    for l in &lines[1..3] {
        let w: Vec<f64> = l
            .split(',')
            .skip(3)
            .take(2)
            .map(|x| x.parse().unwrap())
            .collect();
        assert!(w[0].hypot(w[1]) < 1.0, "{l}");
    }
    let out = conav(&["eval", SCENE, "--points", points.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stderr(&out).contains("line 4") && stderr(&out).contains("no chart"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn a_saved_atlas_is_reused_and_checked() {
    let dir = temp_dir("atlas-saved");
    let file = dir.join("building.atlas.json");
    let out = conav(&["map", SCENE, "--save", file.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(stdout(&out).contains("saved the atlas"), "{}", stdout(&out));
    let points = temp_file("atlas-saved", "p.csv", "x,y\n1.5,1.0\n2.5,7.5\n13,8\n");
    let eval = |extra: &[&str]| {
        let mut args = vec!["eval", SCENE, "--points", points.to_str().unwrap()];
        args.extend_from_slice(extra);
        let out = conav(&args);
        assert!(out.status.success(), "{}", stderr(&out));
        stdout(&out)
    };
    // The loaded atlas answers bit for bit as the one built.
    assert_eq!(eval(&[]), eval(&["--map", file.to_str().unwrap()]));
    let sim = dir.join("sim");
    let out = conav(&[
        "simulate",
        SCENE,
        "--map",
        file.to_str().unwrap(),
        "--out",
        sim.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    // Another scene's grid, or a map of one chart, is refused naming the reason.
    let office = conav(&[
        "eval",
        "scenes/office/office.toml",
        "--points",
        points.to_str().unwrap(),
        "--map",
        file.to_str().unwrap(),
    ]);
    assert_eq!(office.status.code(), Some(1));
    let err = stderr(&office);
    assert!(
        err.contains("conav-atlas") || err.contains("another map"),
        "{err}"
    );
    let truncated = dir.join("truncated.json");
    let bytes = std::fs::read(&file).unwrap();
    std::fs::write(&truncated, &bytes[..bytes.len() / 2]).unwrap();
    let bad = conav(&[
        "eval",
        SCENE,
        "--points",
        points.to_str().unwrap(),
        "--map",
        truncated.to_str().unwrap(),
    ]);
    assert_eq!(bad.status.code(), Some(1));
    assert!(
        stderr(&bad).contains("not a saved atlas"),
        "{}",
        stderr(&bad)
    );
}

#[test]
fn one_map_options_are_refused_with_the_reason() {
    let dir = temp_dir("atlas-refused");
    let points = temp_file("atlas-refused", "p.csv", "x,y\n0.1,0.1\n");
    for args in [
        vec!["map", SCENE, "--figure", dir.to_str().unwrap()],
        vec!["map", SCENE, "--timing"],
        vec![
            "eval",
            SCENE,
            "--points",
            points.to_str().unwrap(),
            "--inverse",
        ],
    ] {
        let out = conav(&args);
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        let err = stderr(&out);
        assert!(
            err.contains("atlas") && err.contains("workspace.atlas = \"off\""),
            "{err}"
        );
    }
}
