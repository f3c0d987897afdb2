//! The command line says the same thing everywhere: `--nodes` as scenes take it, timing only
//! when asked, one CSV error form, numbers in shortest round-trip form, points outside the
//! workspace marked on request, aligned tables, and the README's example files shipped.

mod support;

use support::{conav, stderr, stdout, temp_file};

#[test]
fn nodes_follow_the_scene_rule_and_timing_is_opt_in() {
    for (nodes, ok) in [("24", false), ("8", false), ("8192", false), ("512", true)] {
        let out = conav(&["map", "scenes/paper-fig2.toml", "--json", "--nodes", nodes]);
        if ok {
            assert!(out.status.success(), "--nodes {nodes}: {}", stderr(&out));
        } else {
            assert_eq!(
                out.status.code(),
                Some(2),
                "--nodes {nodes}: {}",
                stderr(&out)
            );
            assert!(
                stderr(&out).contains("not a power of two from 16 to 4096"),
                "{}",
                stderr(&out)
            );
        }
    }
    let help = stdout(&conav(&["map", "--help"]));
    assert!(help.contains("a power of two from 16 to 4096"), "{help}");
    assert!(help.contains("--timing"), "{help}");

    let plain = conav(&["map", "scenes/paper-fig2.toml", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&plain.stdout).unwrap();
    assert!(v.get("eval_ns").is_none(), "timed without --timing");
    let timed = conav(&["map", "scenes/paper-fig2.toml", "--json", "--timing"]);
    let v: serde_json::Value = serde_json::from_slice(&timed.stdout).unwrap();
    for key in ["eval_ns", "checked_eval_ns", "query_ns", "inverse_ns"] {
        let ns = v[key].as_f64().unwrap_or(f64::NAN);
        assert!(ns > 0.0 && ns.is_finite(), "{key} = {ns}");
    }
    let text = stdout(&conav(&["map", "scenes/paper-fig2.toml"]));
    assert!(!text.contains("on this machine"), "{text}");
}

#[test]
fn summary_columns_stay_aligned_for_long_shape_names() {
    let text = stdout(&conav(&["map", "scenes/paper-fig2.toml"]));
    let columns: Vec<usize> = text
        .lines()
        .filter(|l| l.trim_start().starts_with("obstacles["))
        .map(|l| l.find(" nodes ").expect("a nodes column"))
        .collect();
    assert_eq!(columns.len(), 4, "{text}");
    assert!(
        columns.iter().all(|&c| c == columns[0]),
        "{columns:?}\n{text}"
    );
    assert!(text.contains("obstacles[1] (inverted_ellipse)"), "{text}");
}

#[test]
fn eval_numbers_round_trip_and_outside_points_can_be_marked() {
    let out = conav(&[
        "eval",
        "scenes/paper-fig2.toml",
        "--points",
        "scenes/points/pts.csv",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    for field in text.lines().skip(1).flat_map(|l| l.split(',')) {
        let x: f64 = field.parse().unwrap_or_else(|_| panic!("{field:?}"));
        assert_eq!(format!("{x}").parse::<f64>().unwrap(), x);
        assert!(!field.contains("0.0000"), "long zeros in {field}");
        if x != 0.0 && x.abs() < 1e-3 {
            assert!(field.contains('e'), "tiny {field} not scientific");
        }
    }
    // T(0) = 0 to rounding: printed as a tiny number in scientific form.
    let first: Vec<&str> = text.lines().nth(1).unwrap().split(',').collect();
    assert!(first[2].contains("e-1"), "T(0) printed as {:?}", first[2]);

    let mixed = temp_file("mixed", "pts.csv", "x,y\n0.3,0.2\n5,5\n-0.45,0.45\n");
    let out = conav(&[
        "eval",
        "scenes/paper-fig2.toml",
        "--points",
        mixed.to_str().unwrap(),
        "--outside",
        "mark",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let lines: Vec<String> = stdout(&out).lines().map(String::from).collect();
    assert_eq!(lines[0], "x,y,Tx,Ty,dTx,dTy,location");
    assert!(
        lines[1].ends_with(",inside") && !lines[1].contains(",,"),
        "{}",
        lines[1]
    );
    assert_eq!(lines[2], "5,5,,,,,outside_outer");
    assert_eq!(lines[3], "-0.45,0.45,,,,,inside_obstacles[1]");
    assert!(!stdout(&out).contains("NaN"));
    let out = conav(&[
        "eval",
        "scenes/paper-fig2.toml",
        "--points",
        mixed.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    let err = stderr(&out);
    assert!(
        err.contains(&format!("{}, line 3: ", mixed.display())) && err.contains("--outside mark"),
        "{err}"
    );
    // A row that cannot be read says where in the same form.
    let bad = temp_file("bad", "pts.csv", "x,y\n0,0\n1,abc\n");
    let err = stderr(&conav(&[
        "eval",
        "scenes/paper-fig2.toml",
        "--points",
        bad.to_str().unwrap(),
    ]));
    assert!(
        err.contains(&format!("{}, line 3: ", bad.display())),
        "{err}"
    );
}

#[test]
fn readme_examples_run_on_the_shipped_files() {
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../README.md"))
        .expect("README.md");
    for file in ["scenes/points/pts.csv", "scenes/points/w.csv"] {
        assert!(readme.contains(file), "README does not use {file}");
    }
    let map = temp_file("readme", "fig2.map.json", "");
    let out = conav(&[
        "map",
        "scenes/paper-fig2.toml",
        "--save",
        map.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let out = conav(&[
        "eval",
        "scenes/paper-fig2.toml",
        "--points",
        "scenes/points/w.csv",
        "--inverse",
        "--map",
        map.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(stdout(&out).lines().count(), 7, "{}", stdout(&out));
}
