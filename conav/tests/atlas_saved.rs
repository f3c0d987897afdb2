//! Saved atlases of version 4 carry their decomposition, so a load reads it instead of
//! decomposing the grid again: the loaded atlas equals the built one (the decomposition field
//! by field, every chart's T and T′ at sample points bit for bit, the chart index), even when
//! decomposing with the options handed to the load would cut the grid otherwise; a version-3
//! file (the decomposition as a stamp) still loads, by decomposing, and equals; a changed map
//! or robot radius is refused naming what differs; and a tampered decomposition (label runs
//! that miss cells or name a piece that is not there, a door to a missing piece, a piece whose
//! cell count its labels contradict) is refused with a `SavedAtlasError` naming the problem.

use conav::C64;
use conav::atlas::{Atlas, AtlasParams, Decomposed, Decomposition, SavedAtlasError, samples};
use conav::occupancy::{Cell, OccupancyGrid};
use conav::transform::Transformation;
use serde_json::{Value, json};
use std::sync::OnceLock;

const RADIUS: f64 = 0.2;

fn grid() -> OccupancyGrid {
    samples::three_rooms()
}

fn built() -> &'static Atlas {
    static ATLAS: OnceLock<Atlas> = OnceLock::new();
    ATLAS.get_or_init(|| {
        Atlas::build(&grid(), RADIUS, &AtlasParams::default()).expect("three rooms")
    })
}

fn saved() -> Value {
    serde_json::from_str(&built().to_json().expect("to_json")).expect("JSON")
}

fn load(value: &Value, params: &AtlasParams) -> Result<Atlas, SavedAtlasError> {
    Atlas::from_json(&value.to_string(), &grid(), RADIUS, params)
}

/// Bits of a number, so that NaN (a cut piece's crowding cost) equals NaN.
fn bits(v: f64) -> u64 {
    v.to_bits()
}

fn assert_same_decomposition(a: &Decomposition, b: &Decomposition) {
    assert!(a.labels == b.labels, "the labels differ");
    assert_eq!(a.pieces.len(), b.pieces.len(), "pieces");
    for (i, (p, q)) in a.pieces.iter().zip(&b.pieces).enumerate() {
        assert_eq!(
            (
                bits(p.peak.re),
                bits(p.peak.im),
                bits(p.peak_clearance),
                p.cells,
                bits(p.aspect),
                bits(p.crowding_cost)
            ),
            (
                bits(q.peak.re),
                bits(q.peak.im),
                bits(q.peak_clearance),
                q.cells,
                bits(q.aspect),
                bits(q.crowding_cost)
            ),
            "piece {i}: {p:?} against {q:?}"
        );
    }
    assert_eq!(a.doors, b.doors, "doors");
    assert_eq!(bits(a.robot_radius), bits(b.robot_radius), "robot radius");
    assert_eq!(
        bits(a.single_chart_crowding),
        bits(b.single_chart_crowding),
        "single-chart crowding {} against {}",
        a.single_chart_crowding,
        b.single_chart_crowding
    );
    assert_eq!(
        bits(a.single_chart_boundary),
        bits(b.single_chart_boundary),
        "single-chart boundary"
    );
}

/// The loaded atlas equals the built one: decomposition, cuts, charts (their maps at points
/// over the whole grid, bit for bit), index, and the routes planned on them.
fn assert_same_atlas(atlas: &Atlas, loaded: &Atlas) {
    assert_same_decomposition(&atlas.decomposition, &loaded.decomposition);
    assert_eq!(atlas.splits, loaded.splits, "splits");
    assert!(atlas.grid == loaded.grid, "the cleaned grids differ");
    assert_eq!(atlas.charts.len(), loaded.charts.len(), "charts");
    let g = &atlas.grid;
    let (w, h, res) = (g.width(), g.height(), g.resolution());
    let mut compared = 0;
    for (i, (a, b)) in atlas.charts.iter().zip(&loaded.charts).enumerate() {
        assert_eq!((a.piece, a.center), (b.piece, b.center), "chart {i}");
        for row in (0..h).step_by(7) {
            for col in (0..w).step_by(7) {
                let z = g.origin() + C64::new((col as f64 + 0.3) * res, (row as f64 + 0.6) * res);
                match (a.map.eval(z), b.map.eval(z)) {
                    (Ok(x), Ok(y)) => {
                        assert_eq!(
                            (bits(x.w.re), bits(x.w.im), bits(x.dw.re), bits(x.dw.im)),
                            (bits(y.w.re), bits(y.w.im), bits(y.dw.re), bits(y.dw.im)),
                            "chart {i} at {z}: built {x:?}, loaded {y:?}"
                        );
                        compared += 1;
                    }
                    (Err(_), Err(_)) => {}
                    (x, y) => panic!("chart {i} at {z}: built {x:?}, loaded {y:?}"),
                }
            }
        }
    }
    assert!(compared > 500, "only {compared} points inside the charts");
    assert!(
        loaded.index == atlas.index,
        "the loaded index differs ({} lists, built {})",
        loaded.index.lists(),
        atlas.index.lists()
    );
    let (s, goal) = (C64::new(1.0, 1.2), C64::new(7.5, 5.0));
    assert_eq!(
        atlas.route(s, goal).expect("route on the built atlas"),
        loaded.route(s, goal).expect("route on the loaded atlas")
    );
}

#[test]
fn version_4_round_trip_equals_the_build() {
    let value = saved();
    assert_eq!(value["version"], json!(4));
    assert!(
        value["decomposition"]["labels"].is_array(),
        "no labels saved"
    );
    let loaded = load(&value, &AtlasParams::default()).expect("a version-4 atlas loads");
    assert_same_atlas(built(), &loaded);
    assert_eq!(loaded.index.evaluations, 0, "the index was built, not read");
}

/// Options under which the three rooms decompose into one piece (step 4 of the decomposition
/// always serves the free space with one chart).
fn one_piece() -> AtlasParams {
    let mut params = AtlasParams::default();
    params.decompose.min_single_crowding = 0.0;
    params.decompose.max_single_boundary = f64::INFINITY;
    params
}

/// The load reads the decomposition: decomposing with the options handed to it would give one
/// piece, and a saved number edited in the file comes back as edited.
#[test]
fn version_4_reads_the_decomposition_instead_of_computing_it() {
    let params = one_piece();
    let here = Decomposed::new(&grid(), RADIUS, &params).expect("three rooms, every cut");
    assert_ne!(
        here.decomposition.pieces.len(),
        built().decomposition.pieces.len(),
        "the options do not change the decomposition: the test proves nothing"
    );
    let loaded = load(&saved(), &params).expect("a version-4 atlas loads");
    assert_same_atlas(built(), &loaded);

    let mut value = saved();
    value["decomposition"]["pieces"][0]["aspect"] = json!(123.5);
    let loaded = load(&value, &AtlasParams::default()).expect("an edited aspect loads");
    assert_eq!(loaded.decomposition.pieces[0].aspect, 123.5);
}

/// The stamp versions 2 and 3 saved: pieces, doors and an FNV-1a hash of every label (as a
/// little-endian u64, u64::MAX for no piece).
fn stamp(d: &Decomposition) -> Value {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for label in &d.labels {
        for byte in label.map_or(u64::MAX, u64::from).to_le_bytes() {
            hash ^= u64::from(byte);
            hash = hash.wrapping_mul(0x0100_0000_01b3);
        }
    }
    json!({
        "pieces": d.pieces.len(),
        "doors": d.doors.len(),
        "labels": format!("fnv1a64:{hash:016x}"),
    })
}

#[test]
fn version_3_file_still_loads_and_equals() {
    let mut value = saved();
    value["version"] = json!(3);
    value["decomposition"] = stamp(&built().decomposition);
    let loaded = load(&value, &AtlasParams::default()).expect("a version-3 atlas loads");
    assert_same_atlas(built(), &loaded);
    // Version 3 decomposes again: the saved stamp must then match.
    let params = one_piece();
    let err = load(&value, &params)
        .expect_err("another decomposition")
        .to_string();
    assert!(err.contains("another decomposition"), "{err}");
    // A version-4 decomposition in a version-3 file, and the other way round, are named.
    let mut mixed = saved();
    mixed["version"] = json!(3);
    let err = load(&mixed, &AtlasParams::default())
        .expect_err("version 3 with a full decomposition")
        .to_string();
    assert!(err.contains("\"decomposition\""), "{err}");
    value["version"] = json!(4);
    let err = load(&value, &AtlasParams::default())
        .expect_err("version 4 with a stamp")
        .to_string();
    assert!(
        err.contains("saved decomposition does not fit") && err.contains("\"decomposition\""),
        "{err}"
    );
}

#[test]
fn another_map_or_radius_is_refused_by_name() {
    let value = saved();
    let mut other = grid();
    // A 0.4 m box in the first room (not a speck, which speck removal would clear).
    for i in 0..8 {
        for j in 0..8 {
            let c = other
                .cell_at(C64::new(3.0 + 0.05 * i as f64, 3.0 + 0.05 * j as f64))
                .expect("inside the map");
            other.set(c, Cell::Occupied);
        }
    }
    match Atlas::from_json(&value.to_string(), &other, RADIUS, &AtlasParams::default()) {
        Err(e @ SavedAtlasError::OtherGrid { .. }) => {
            let msg = e.to_string();
            assert!(msg.contains("saved for another map"), "{msg}");
        }
        other => panic!("another map: {:?}", other.map(|a| a.charts.len())),
    }
    match Atlas::from_json(&value.to_string(), &grid(), 0.25, &AtlasParams::default()) {
        Err(e @ SavedAtlasError::OtherRadius { .. }) => {
            let msg = e.to_string();
            assert!(
                msg.contains("robot radius 0.2") && msg.contains("0.25"),
                "{msg}"
            );
        }
        other => panic!("another radius: {:?}", other.map(|a| a.charts.len())),
    }
}

/// The label runs of a saved atlas.
fn labels(v: &mut Value) -> &mut Vec<Value> {
    v["decomposition"]["labels"]
        .as_array_mut()
        .expect("label runs")
}

#[test]
fn tampered_decomposition_is_refused_by_name() {
    let value = saved();
    let pieces = built().decomposition.pieces.len();
    let doors = built().decomposition.doors.len();
    assert!(doors > 0, "three rooms without doors");
    type Edit = Box<dyn Fn(&mut Value)>;
    let cases: Vec<(&str, Edit, String)> = vec![
        (
            "a run too few",
            Box::new(move |v| {
                let runs = labels(v);
                runs.truncate(runs.len() - 2);
            }),
            "the label runs cover".to_string(),
        ),
        (
            "a run too long",
            Box::new(move |v| {
                let runs = labels(v);
                let n = runs[1].as_u64().expect("count");
                runs[1] = json!(n + 1);
            }),
            "the label runs cover more cells than the".to_string(),
        ),
        (
            "half a run",
            Box::new(move |v| labels(v).push(json!(0))),
            "not pairs".to_string(),
        ),
        (
            "a run of no cells",
            Box::new(move |v| {
                let runs = labels(v);
                runs.splice(0..0, [json!(0), json!(0)]);
            }),
            "label run 0 is of no cells".to_string(),
        ),
        (
            "a piece out of range",
            Box::new(move |v| {
                let runs = labels(v);
                let k = (0..runs.len() / 2)
                    .find(|&k| runs[2 * k].as_u64() != Some(0))
                    .expect("a run in a piece");
                runs[2 * k] = json!(pieces + 1);
            }),
            format!("names piece {pieces}, and there are {pieces} pieces"),
        ),
        (
            "cells moved to another piece",
            Box::new(move |v| {
                let runs = labels(v);
                let k = (0..runs.len() / 2)
                    .find(|&k| runs[2 * k].as_u64() == Some(1))
                    .expect("a run in piece 0");
                runs[2 * k] = json!(2);
            }),
            "piece 0 has".to_string(),
        ),
        (
            "a door naming a missing piece",
            Box::new(move |v| v["decomposition"]["doors"][0]["b"] = json!(pieces)),
            "door 0 joins pieces".to_string(),
        ),
        (
            "a door joining a piece to itself",
            Box::new(move |v| {
                let a = v["decomposition"]["doors"][0]["a"].clone();
                v["decomposition"]["doors"][0]["b"] = a;
            }),
            "door 0 joins pieces".to_string(),
        ),
        (
            "no pieces",
            Box::new(move |v| v["decomposition"]["pieces"] = json!([])),
            "no pieces".to_string(),
        ),
        (
            "a peak that is not a number",
            Box::new(move |v| v["decomposition"]["pieces"][0]["peak"] = json!([null, 1.0])),
            "\"decomposition\"".to_string(),
        ),
        (
            "a door clearance that is null",
            Box::new(move |v| v["decomposition"]["doors"][0]["clearance"] = json!(null)),
            "\"decomposition\"".to_string(),
        ),
        (
            "an unknown field",
            Box::new(move |v| v["decomposition"]["stamp"] = json!(1)),
            "unknown field".to_string(),
        ),
        (
            "no labels",
            Box::new(move |v| {
                v["decomposition"]
                    .as_object_mut()
                    .expect("object")
                    .remove("labels");
            }),
            "missing field `labels`".to_string(),
        ),
    ];
    for (what, edit, expected) in cases {
        let mut edited = value.clone();
        edit(&mut edited);
        match load(&edited, &AtlasParams::default()) {
            Err(e @ SavedAtlasError::Decomposition(_)) => {
                let msg = e.to_string();
                assert!(
                    msg.contains("saved decomposition does not fit the map")
                        && msg.contains(&expected),
                    "{what}: {msg}"
                );
            }
            Err(e) => panic!("{what}: refused, but not as a decomposition: {e}"),
            Ok(_) => panic!("{what}: loaded"),
        }
    }
    // A missing decomposition is a format error of version 4.
    let mut edited = value.clone();
    edited
        .as_object_mut()
        .expect("object")
        .remove("decomposition");
    let err = load(&edited, &AtlasParams::default())
        .expect_err("no decomposition")
        .to_string();
    assert!(
        err.contains("version 4 without a \"decomposition\""),
        "{err}"
    );
    // Cuts that name a piece not there are named.
    let mut edited = value.clone();
    edited["splits"] = json!([pieces]);
    let err = load(&edited, &AtlasParams::default())
        .expect_err("a cut of a missing piece")
        .to_string();
    assert!(err.contains(&format!("piece {pieces}")), "{err}");
}
