//! Hostile input through the command line: every case exits non-zero with a message naming the
//! file, the field or the obstacle and what is wrong, prints nothing on stdout, and never
//! panics. `cargo test -p conav-cli --test hostile -- --nocapture` prints the list of cases
//! with the message a user sees.

use std::path::{Path, PathBuf};
use std::process::Command;

/// One bad input: a scene (and files next to it) and fragments its error must contain.
struct Case {
    name: &'static str,
    scene: String,
    files: Vec<(&'static str, Vec<u8>)>,
    expect: &'static [&'static str],
}

/// A valid room around the obstacles `tables` (TOML text appended after the workspace).
fn room(workspace_extra: &str, tables: &str) -> String {
    format!(
        "[workspace]\nboundary = {{ shape = \"polygon\", vertices = [[0, 0], [10, 0], [10, 7], \
         [0, 7]], corner_radius = 0.5 }}\n{workspace_extra}\n{tables}\n"
    )
}

fn case(name: &'static str, scene: String, expect: &'static [&'static str]) -> Case {
    Case {
        name,
        scene,
        files: Vec::new(),
        expect,
    }
}

fn cases() -> Vec<Case> {
    let circle = |x: f64, y: f64, r: f64| {
        format!("[[obstacles]]\nshape = \"circle\"\ncenter = [{x}, {y}]\nradius = {r}\n")
    };
    vec![
        case("malformed TOML", "[workspace\n".into(), &["scene.toml", "TOML parse error"]),
        case(
            "unknown key",
            room("colour = \"red\"", ""),
            &["unknown field `colour`"],
        ),
        case(
            "unknown shape",
            room("", "[[obstacles]]\nshape = \"star\"\n"),
            &["obstacles[0]", "unknown variant `star`"],
        ),
        case(
            "missing number",
            room("", "[[obstacles]]\nshape = \"circle\"\ncenter = [1, 1]\n"),
            &["obstacles[0]", "missing field `radius`"],
        ),
        case(
            "non-finite number",
            room("", &circle(3.0, 3.0, f64::NAN).replace("NaN", "nan")),
            &["obstacles[0]", "not a finite number"],
        ),
        case(
            "negative radius",
            room("", &circle(3.0, 3.0, -1.0)),
            &["obstacles[0]", "must be positive"],
        ),
        case(
            "self-intersecting polygon",
            room(
                "",
                "[[obstacles]]\nshape = \"polygon\"\nvertices = [[2, 2], [4, 4], [4, 2], [2, 4]]\ncorner_radius = 0.1\n",
            ),
            &["obstacles[0]", "crosses edge", "simple polygon"],
        ),
        case(
            "corner radius too large",
            room(
                "",
                "[[obstacles]]\nshape = \"polygon\"\nvertices = [[2, 2], [3, 2], [3, 3], [2, 3]]\ncorner_radius = 0.8\n",
            ),
            &["obstacles[0]", "corner_radius = 0.8 is more than half the shortest edge"],
        ),
        case(
            "overlapping obstacles",
            room("", &(circle(3.0, 3.0, 1.0) + &circle(4.0, 3.0, 1.0))),
            &["obstacles[0] (circle) and obstacles[1] (circle) overlap"],
        ),
        case(
            "nested obstacles",
            room("", &(circle(3.0, 3.0, 1.0) + &circle(3.0, 3.0, 0.5))),
            &["obstacles[1] (circle) lies inside obstacles[0] (circle)"],
        ),
        case(
            "obstacle outside the workspace",
            room("", &circle(20.0, 3.0, 1.0)),
            &["obstacles[0] (circle) lies outside the outer boundary"],
        ),
        case(
            "obstacle crossing the boundary",
            room("", &circle(9.9, 3.0, 1.0)),
            &["obstacles[0] (circle) crosses the outer boundary"],
        ),
        case(
            "goal inside an obstacle",
            room("", &(circle(3.0, 3.0, 1.0) + "[navigation]\ngoal = [3, 3]\n")),
            &["navigation.goal (3, 3) is inside obstacles[0] (circle)"],
        ),
        case(
            "start outside the workspace",
            room(
                "",
                "[navigation]\ngoal = [1, 1]\n[[robots]]\nmodel = \"kinematic\"\nstart = [12, 1]\n",
            ),
            &["robots[0].start (12, 1) is beyond the outer boundary"],
        ),
        case(
            "start too close for the robot radius",
            room(
                "robot_radius = 0.3",
                &(circle(3.0, 3.0, 1.0)
                    + "[navigation]\ngoal = [1, 1]\n[[robots]]\nmodel = \"kinematic\"\nstart = [4.2, 3]\n"),
            ),
            &["robots[0].start (4.2, 3) is inside obstacles[0] (circle) grown by the robot radius 0.3"],
        ),
        case(
            "robot does not fit between obstacles",
            room(
                "robot_radius = 0.3",
                &(circle(3.0, 3.0, 1.0) + &circle(5.5, 3.0, 1.0)),
            ),
            &["with workspace.robot_radius = 0.3", "obstacles[0] (circle) and obstacles[1] (circle)"],
        ),
        case(
            "absurd scale",
            "[workspace]\nboundary = { shape = \"circle\", center = [0, 0], radius = 1e30 }\n".into(),
            &["outer boundary (circle): absurd scale", "check the units"],
        ),
        case(
            "SVG path not closed",
            room("", "[[obstacles]]\nshape = \"svg\"\npath = \"M2 2 h1 v1\"\n"),
            &["obstacles[0]", "path is not closed"],
        ),
        Case {
            name: "SVG element missing",
            scene: room(
                "",
                "[[obstacles]]\nshape = \"svg\"\nfile = \"plan.svg\"\nid = \"desk\"\n",
            ),
            files: vec![(
                "plan.svg",
                br#"<svg xmlns="http://www.w3.org/2000/svg"><rect id="table" x="2" y="2" width="1" height="1"/></svg>"#.to_vec(),
            )],
            expect: &["obstacles[0]", "has no element with id \"desk\"", "\"table\""],
        },
        grid_case(
            "map YAML with an unknown key",
            "image: room.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nfree_tresh: 0.2\n",
            "",
            &["workspace.occupancy_map", "room.yaml", "unknown field `free_tresh`"],
        ),
        grid_case(
            "map YAML missing the resolution",
            "image: room.pgm\norigin: [0, 0, 0]\n",
            "",
            &["room.yaml", "missing key `resolution`"],
        ),
        grid_case(
            "map image missing",
            "image: nowhere.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n",
            "",
            &["room.yaml", "nowhere.pgm", "cannot read it"],
        ),
        grid_case(
            "goal in an occupied cell",
            ROOM_YAML,
            "[navigation]\ngoal = [0.05, 1.0]\n",
            &["navigation.goal (0.05, 1) lies in an occupied cell"],
        ),
        grid_case(
            "start walled off from the goal",
            ROOM_YAML,
            "[navigation]\ngoal = [0.8, 1.0]\n[[robots]]\nmodel = \"kinematic\"\nstart = [3.2, 1.0]\n",
            &["robots[0].start (3.2, 1) is not connected to navigation.goal"],
        ),
        grid_case(
            "no goal and no robots on a grid map",
            ROOM_YAML,
            "",
            &["no seed points"],
        ),
        Case {
            name: "boundary and occupancy map together",
            scene: "[workspace]\noccupancy_map = \"room.yaml\"\nboundary = { shape = \"circle\", center = [0, 0], radius = 1 }\n".into(),
            files: vec![],
            expect: &["exactly one of `boundary`", "`occupancy_map`"],
        },
        case(
            "bad node count",
            room("nodes = 100", ""),
            &["workspace.nodes = 100 must be a power of two"],
        ),
    ]
}

/// A 4 m × 2 m walled room at 0.1 m cells with a full-height wall at x ∈ [2.0, 2.2] cutting it
/// in two: (0.8, 1) and (3.2, 1) are on opposite sides.
fn room_pgm() -> Vec<u8> {
    let (w, h) = (44usize, 24usize);
    let mut bytes = format!("P5\n{w} {h}\n255\n").into_bytes();
    for row in 0..h {
        for col in 0..w {
            let (x, y) = (
                col as f64 * 0.1 - 0.2 + 0.05,
                (h - 1 - row) as f64 * 0.1 - 0.2 + 0.05,
            );
            let wall = x < 0.1 || y < 0.1 || x > 3.9 || y > 1.9 || (2.0..2.2).contains(&x);
            bytes.push(if wall { 0 } else { 254 });
        }
    }
    bytes
}

const ROOM_YAML: &str = "image: room.pgm\nresolution: 0.1\norigin: [-0.2, -0.2, 0]\n";

/// A scene on the room grid map with YAML text `yaml` and the tables `rest`.
fn grid_case(name: &'static str, yaml: &str, rest: &str, expect: &'static [&'static str]) -> Case {
    Case {
        name,
        scene: format!("[workspace]\noccupancy_map = \"room.yaml\"\n{rest}"),
        files: vec![
            ("room.yaml", yaml.as_bytes().to_vec()),
            ("room.pgm", room_pgm()),
        ],
        expect,
    }
}

/// Writes the case into a fresh directory and returns the scene path.
fn write_case(dir: &Path, case: &Case) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    for (name, bytes) in &case.files {
        std::fs::write(dir.join(name), bytes).unwrap();
    }
    let scene = dir.join("scene.toml");
    std::fs::write(&scene, &case.scene).unwrap();
    scene
}

#[test]
fn every_hostile_scene_fails_cleanly() {
    let root = std::env::temp_dir().join(format!("conav-hostile-{}", std::process::id()));
    for (i, case) in cases().iter().enumerate() {
        let dir = root.join(format!("case{i}"));
        let scene = write_case(&dir, case);
        let out = Command::new(env!("CARGO_BIN_EXE_conav"))
            .arg("map")
            .arg(&scene)
            .output()
            .expect("run conav");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{}: {stderr}", case.name);
        assert!(
            out.stdout.is_empty(),
            "{}: printed {:?}",
            case.name,
            out.stdout
        );
        assert!(!stderr.contains("panicked"), "{}: {stderr}", case.name);
        for fragment in case.expect {
            assert!(
                stderr.contains(fragment),
                "{}: message lacks {fragment:?}:\n{stderr}",
                case.name
            );
        }
        eprintln!(
            "* {} — `{}`",
            case.name,
            stderr.trim().replace(&*root.to_string_lossy(), "…")
        );
    }
    std::fs::remove_dir_all(&root).ok();
}
