//! `conav simulate` with unicycle robots: trajectories.csv gains θ, v, ω, the summary reports
//! the limits against the recorded commands, figures are written, bad limits are named.

mod support;

use support::conav;

#[test]
fn simulate_the_unicycle_scene() {
    let dir = std::env::temp_dir().join(format!("conav-cli-{}-unicycle", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = conav(&[
        "simulate",
        "scenes/unicycle.toml",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("max |v|") && stdout.contains("heading error"),
        "{stdout}"
    );
    let csv = std::fs::read_to_string(dir.join("trajectories.csv")).expect("csv");
    assert!(
        csv.starts_with("run,t,x,y,vx,vy,phi,theta,v,omega\n"),
        "{}",
        &csv[..60]
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let runs = summary["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 4);
    for line in csv.lines().skip(1) {
        let f: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(f.len(), 10, "{line}");
        let u = &runs[f[0] as usize]["unicycle"];
        assert!(
            f[8].abs() <= u["max_speed"].as_f64().unwrap() * (1.0 + 1e-12),
            "{line}"
        );
        assert!(
            f[9].abs() <= u["max_turn_rate"].as_f64().unwrap() * (1.0 + 1e-12),
            "{line}"
        );
        // The velocity column is v e^{iθ}.
        assert!(
            (f[4] - f[8] * f[7].cos()).abs() <= 1e-12 && (f[5] - f[8] * f[7].sin()).abs() <= 1e-12
        );
    }
    for run in runs {
        assert_eq!(run["reached_goal"], true, "{run}");
        assert!(run["min_clearance"].as_f64().unwrap() > 0.0, "{run}");
        if let Some(e) = run["unicycle"]["heading_error"].as_f64() {
            assert!(e <= 1e-2, "{run}");
        }
    }
    for file in ["workspace.png", "workspace.svg", "sphere-world.png"] {
        assert!(dir.join(file).is_file(), "{file} missing");
    }
}

#[test]
fn bad_unicycle_limits_are_named() {
    let dir = std::env::temp_dir().join(format!("conav-cli-{}-unicycle-bad", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../scenes/unicycle.toml"
    ))
    .unwrap()
    .replacen("max_turn_rate = 2.0", "max_turn_rate = 0.0", 1);
    let path = dir.join("bad.toml");
    std::fs::write(&path, text).unwrap();
    let out = conav(&[
        "simulate",
        path.to_str().unwrap(),
        "--out",
        dir.join("out").to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        err.contains("robots[0].max_turn_rate = 0 must be positive"),
        "{err}"
    );
}
