//! Saved maps: bit-identical answers after a round trip through a file, and a specific error
//! for every kind of damaged or mismatched file.

#[path = "support/regions.rs"]
mod regions;

use std::path::PathBuf;

use conav::C64;
use conav::conformal::fingerprint::GeometryMismatch;
use conav::conformal::{ConformalMap, KoebeParams, LoadError};
use conav::transform::{BoundaryRole, Transformation};
use regions::{ExactMap, ExactRegion, grid_holes, holes};
use serde_json::Value;

fn build(ex: &ExactRegion) -> ConformalMap {
    ConformalMap::compute(
        &ex.region,
        Some(ex.phi.center()),
        &KoebeParams::default(),
        &mut |_| {},
    )
    .expect("exact region maps")
}

/// A resampled map (strides > 1 on the obstacles).
fn quadratic() -> ExactRegion {
    ExactRegion::new(ExactMap::Quadratic(C64::new(0.2, 0.1)), grid_holes(4))
}

/// A directory of this test process (`tag` keeps tests running in parallel apart).
fn temp_dir(tag: &str) -> PathBuf {
    std::env::temp_dir().join(format!("conav-saved-{tag}-{}", std::process::id()))
}

#[test]
fn answers_after_reload_are_bit_identical() {
    let h = holes(4);
    let eps = [
        C64::new(0.3, 0.1),
        C64::new(-0.2, 0.2),
        C64::new(0.25, 0.0),
        C64::new(0.1, -0.3),
    ];
    for (label, ex) in [
        ("quadratic, resampled", quadratic()),
        (
            "pole sum",
            ExactRegion::new(ExactMap::pole_sum(&h, &eps), h),
        ),
    ] {
        let map = build(&ex);
        let dir = temp_dir("round-trip");
        std::fs::create_dir_all(&dir).expect("temp dir");
        let path = dir.join(format!("{}.json", label.replace([' ', ','], "_")));
        map.save(&path).expect("saves");
        let leftovers: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
            .collect();
        assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
        let loaded = ConformalMap::load(&path, &ex.region).expect("loads");
        let bytes = std::fs::metadata(&path).unwrap().len();

        assert!(
            !loaded.composed().has_composition(),
            "a loaded map has no composition"
        );
        assert_eq!(loaded.circles(), map.circles(), "{label}: circles");
        assert_eq!(
            loaded.report().history,
            map.report().history,
            "{label}: history"
        );
        assert_eq!(loaded.report().nodes, map.report().nodes, "{label}: nodes");
        assert_eq!(
            loaded.composed().compact().strides(),
            map.composed().compact().strides(),
            "{label}: strides"
        );
        assert_eq!(
            loaded.compact_report().saved_agreement,
            map.compact_report().saved_agreement,
            "{label}: saved agreement"
        );
        assert!(loaded.compact_agreement(&Default::default()).is_none());

        let pts = ex.sample(300, &[1e-2, 1e-6, 1e-9, 0.0], 30);
        let mut count = 0;
        for &w in &pts {
            let z = ex.phi.f(w);
            assert_eq!(
                loaded.composed().eval(z),
                map.composed().eval(z),
                "{label}: eval at {z}"
            );
            assert_eq!(loaded.eval(z), map.eval(z), "{label}: checked eval at {z}");
            assert_eq!(
                loaded.eval_inverse(w),
                map.eval_inverse(w),
                "{label}: inverse at {w}"
            );
            count += 1;
        }
        // Saving the loaded map gives the same file.
        assert_eq!(
            loaded.to_json().unwrap(),
            map.to_json().unwrap(),
            "{label}: re-saved text differs"
        );
        println!(
            "{label}: {bytes} bytes, {} compact nodes of {}, {count} points bit-identical",
            loaded.compact_report().kept_nodes(),
            loaded.compact_report().built_nodes()
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

/// The saved text of the quadratic map, its region, and a loader for edited texts.
struct Fixture {
    ex: ExactRegion,
    text: String,
}

impl Fixture {
    fn new() -> Self {
        let ex = quadratic();
        let text = build(&ex).to_json().expect("serialises");
        Fixture { ex, text }
    }
    fn load(&self, text: &str) -> Result<ConformalMap, LoadError> {
        ConformalMap::from_json(text, &self.ex.region)
    }
    /// The text with its JSON edited (the checksum is left as it was).
    fn edited(&self, edit: impl FnOnce(&mut Value)) -> String {
        let mut doc: Value = serde_json::from_str(&self.text).unwrap();
        edit(&mut doc);
        doc.to_string()
    }
}

#[test]
fn the_fixture_loads() {
    let f = Fixture::new();
    f.load(&f.text).expect("unedited text loads");
    // Reformatting keeps the checksum valid (it is over the parsed payload).
    let pretty =
        serde_json::to_string_pretty(&serde_json::from_str::<Value>(&f.text).unwrap()).unwrap();
    f.load(&pretty).expect("pretty-printed text loads");
}

#[test]
fn truncated_file() {
    let f = Fixture::new();
    for cut in [0, 10, f.text.len() / 2, f.text.len() - 3] {
        match f.load(&f.text[..cut]) {
            Err(LoadError::Truncated { bytes }) => assert_eq!(bytes, cut),
            other => panic!("cut at {cut}: expected Truncated, got {:?}", other.err()),
        }
    }
    let msg = f.load(&f.text[..100]).err().unwrap().to_string();
    assert!(msg.contains("truncated"), "{msg}");
}

#[test]
fn flipped_digit_in_the_payload() {
    let f = Fixture::new();
    // The first digit of the first number of the outer boundary's images.
    let start = f.text.find("\"image\":[").expect("image array") + "\"image\":[".len();
    let pos = start + f.text[start..].find(|c: char| c.is_ascii_digit()).unwrap();
    let mut bytes = f.text.clone().into_bytes();
    bytes[pos] = if bytes[pos] == b'1' { b'2' } else { b'1' };
    let text = String::from_utf8(bytes).unwrap();
    match f.load(&text) {
        Err(e @ LoadError::Corrupt { .. }) => {
            assert!(e.to_string().contains("corrupt"), "{e}");
        }
        other => panic!("expected Corrupt, got {:?}", other.err()),
    }
}

#[test]
fn wrong_version_and_wrong_format() {
    let f = Fixture::new();
    let text = f.edited(|d| d["version"] = Value::from(2));
    match f.load(&text) {
        Err(e @ LoadError::UnsupportedVersion { .. }) => {
            assert!(e.to_string().contains("version 2"), "{e}")
        }
        other => panic!("expected UnsupportedVersion, got {:?}", other.err()),
    }
    let text = f.edited(|d| d["format"] = Value::from("conav-scene"));
    match f.load(&text) {
        Err(LoadError::NotAMapFile { found }) => assert_eq!(found.as_deref(), Some("conav-scene")),
        other => panic!("expected NotAMapFile, got {:?}", other.err()),
    }
    assert!(matches!(
        f.load("[1, 2, 3]"),
        Err(LoadError::NotAMapFile { found: None })
    ));
    assert!(matches!(
        f.load("{\"a\": 1}"),
        Err(LoadError::NotAMapFile { found: None })
    ));
    assert!(matches!(f.load("conav"), Err(LoadError::Malformed { .. })));
}

#[test]
fn mismatched_geometry() {
    let f = Fixture::new();
    // The same holes under a slightly different φ: every boundary moves.
    let other = ExactRegion::new(ExactMap::Quadratic(C64::new(0.2, 0.11)), grid_holes(4));
    match ConformalMap::from_json(&f.text, &other.region) {
        Err(LoadError::WrongGeometry(GeometryMismatch::Boundary {
            boundary,
            deviation,
            ..
        })) => {
            assert_eq!(boundary, BoundaryRole::Outer);
            assert!(deviation > 1e-3, "deviation {deviation:.2e}");
        }
        other => panic!("expected WrongGeometry, got {:?}", other.err()),
    }
    // One hole moved: that obstacle is named.
    let mut moved = grid_holes(4);
    moved[2].0 += C64::new(0.01, 0.0);
    let other = ExactRegion::new(ExactMap::Quadratic(C64::new(0.2, 0.1)), moved);
    let err = ConformalMap::from_json(&f.text, &other.region)
        .err()
        .unwrap();
    assert!(
        matches!(
            err,
            LoadError::WrongGeometry(GeometryMismatch::Boundary {
                boundary: BoundaryRole::Obstacle(2),
                ..
            })
        ),
        "{err:?}"
    );
    assert!(err.to_string().contains("another geometry"), "{err}");
    // Another number of obstacles.
    let other = ExactRegion::new(ExactMap::Quadratic(C64::new(0.2, 0.1)), grid_holes(3));
    match ConformalMap::from_json(&f.text, &other.region) {
        Err(LoadError::WrongGeometry(GeometryMismatch::ObstacleCount {
            saved: 4,
            region: 3,
        })) => {}
        other => panic!("expected ObstacleCount, got {:?}", other.err()),
    }
}

#[test]
fn non_finite_numbers() {
    let f = Fixture::new();
    let text = f.edited(|d| d["payload"]["boundaries"][1]["eta"][5] = Value::Null);
    match f.load(&text) {
        Err(LoadError::NonFinite { field, index }) => {
            assert_eq!(field, "boundaries[1].eta");
            assert_eq!(index, Some(5));
        }
        other => panic!("expected NonFinite, got {:?}", other.err()),
    }
    let text = f.edited(|d| d["payload"]["report"]["c_spread"] = Value::Null);
    match f.load(&text) {
        Err(LoadError::NonFinite { field, index: None }) => assert_eq!(field, "report.c_spread"),
        other => panic!("expected NonFinite, got {:?}", other.err()),
    }
    // An overflowing literal: JSON's only spelling of infinity.
    let start = f.text.find("\"deriv\":[").unwrap() + "\"deriv\":[".len();
    let end = start + f.text[start..].find(',').unwrap();
    let text = format!("{}1e999{}", &f.text[..start], &f.text[end..]);
    match f.load(&text) {
        Err(e @ LoadError::NonFinite { .. }) => {
            assert!(e.to_string().contains("non-finite"), "{e}")
        }
        other => panic!("expected NonFinite, got {:?}", other.err()),
    }
}

#[test]
fn wrong_lengths() {
    let f = Fixture::new();
    let text = f.edited(|d| {
        let a = d["payload"]["boundaries"][2]["image"]
            .as_array_mut()
            .unwrap();
        a.truncate(a.len() - 2);
    });
    match f.load(&text) {
        Err(e @ LoadError::Inconsistent { .. }) => {
            let LoadError::Inconsistent { field, .. } = &e else {
                unreachable!()
            };
            assert_eq!(field, "boundaries[2].image", "{e}");
        }
        other => panic!("expected Inconsistent, got {:?}", other.err()),
    }
    // A node count that the arrays do not have.
    let text = f.edited(|d| {
        let n = d["payload"]["boundaries"][0]["nodes"].as_u64().unwrap();
        d["payload"]["boundaries"][0]["nodes"] = Value::from(2 * n);
    });
    match f.load(&text) {
        Err(LoadError::Inconsistent { field, .. }) => assert_eq!(field, "boundaries[0].eta"),
        other => panic!("expected Inconsistent, got {:?}", other.err()),
    }
    // A stride that does not divide the node count.
    let text = f.edited(|d| d["payload"]["boundaries"][1]["stride"] = Value::from(3));
    match f.load(&text) {
        Err(LoadError::Inconsistent { field, .. }) => assert_eq!(field, "boundaries[1].stride"),
        other => panic!("expected Inconsistent, got {:?}", other.err()),
    }
    // A circle too few.
    let text = f.edited(|d| {
        d["payload"]["report"]["circles"]
            .as_array_mut()
            .unwrap()
            .pop();
    });
    match f.load(&text) {
        Err(LoadError::Inconsistent { field, .. }) => assert_eq!(field, "report.circles"),
        other => panic!("expected Inconsistent, got {:?}", other.err()),
    }
    // A missing field.
    let text = f.edited(|d| {
        d["payload"]["boundaries"][0]
            .as_object_mut()
            .unwrap()
            .remove("tangent");
    });
    match f.load(&text) {
        Err(LoadError::Malformed { message }) => assert!(message.contains("tangent"), "{message}"),
        other => panic!("expected Malformed, got {:?}", other.err()),
    }
}

#[test]
fn missing_file_is_an_io_error() {
    let f = Fixture::new();
    let path = temp_dir("missing").join("does-not-exist.json");
    match ConformalMap::load(&path, &f.ex.region) {
        Err(e @ LoadError::Io { .. }) => assert!(e.to_string().contains("does-not-exist"), "{e}"),
        other => panic!("expected Io, got {:?}", other.err()),
    }
}
