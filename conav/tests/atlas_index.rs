//! The chart index ([`conav::atlas::ChartIndex`]) against the brute-force lookup (every chart's
//! exact clearance): `charts_at`, `deepest_chart` and `chart_holds` must give exactly the
//! brute-force answer on random points of the three-rooms sample and of a real map (the LSE
//! arena), on points a hair's breadth either side of every chart's boundary, on cell edges and
//! corners, off the grid and at NaN. A saved atlas carries its index (version ≥ 3): the index
//! read at load equals the one built at build, as does the one a version-2 file (no index)
//! builds again, and an index that does not fit the atlas is refused by name.

use conav::C64;
use conav::atlas::{Atlas, AtlasParams, Cover, samples};
use conav::scene::load_occupancy_map;
use rand::{Rng, SeedableRng, rngs::StdRng};
use std::path::PathBuf;
use std::sync::OnceLock;

fn three_rooms() -> &'static Atlas {
    static ATLAS: OnceLock<Atlas> = OnceLock::new();
    ATLAS.get_or_init(|| {
        Atlas::build(&samples::three_rooms(), 0.2, &AtlasParams::default()).expect("three rooms")
    })
}

/// The LSE arena shipped in `scenes/maps/` (robot radius 0.15 m, as its scene; two charts).
fn arena() -> &'static Atlas {
    static ATLAS: OnceLock<Atlas> = OnceLock::new();
    ATLAS.get_or_init(|| {
        let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../scenes/maps/lse-arena/lse_arena.yaml");
        let grid = load_occupancy_map(&path).expect("the shipped LSE arena map");
        Atlas::build(&grid, 0.15, &AtlasParams::default()).expect("LSE arena atlas")
    })
}

/// Every chart's exact clearance at `z`, the charts holding it.
fn brute(atlas: &Atlas, z: C64) -> Vec<(usize, f64)> {
    atlas
        .charts
        .iter()
        .enumerate()
        .map(|(i, c)| (i, c.clearance(z)))
        .filter(|&(_, c)| c > 0.0)
        .collect()
}

/// Random points: half over the grid's extent and a band of two metres around it, half over
/// the charts' bounding box grown by half a metre.
fn random_points(atlas: &Atlas, n: usize, seed: u64) -> Vec<C64> {
    let grid = &atlas.grid;
    let (w, h) = (grid.width() as f64, grid.height() as f64);
    let band = 2.0 / grid.resolution();
    let bb = atlas
        .charts
        .iter()
        .map(|c| c.region().bounding_box())
        .reduce(|a, b| a.union(b))
        .expect("charts");
    let mut rng = StdRng::seed_from_u64(seed);
    (0..n)
        .map(|k| {
            if k % 2 == 0 {
                grid.from_grid(C64::new(
                    rng.random_range(-band..w + band),
                    rng.random_range(-band..h + band),
                ))
            } else {
                C64::new(
                    rng.random_range(bb.min.re - 0.5..bb.max.re + 0.5),
                    rng.random_range(bb.min.im - 0.5..bb.max.im + 0.5),
                )
            }
        })
        .collect()
}

/// Points on every chart boundary, moved along the normal by ±1e-12 … ±1 cell.
fn border_points(atlas: &Atlas, per_boundary: usize, seed: u64) -> Vec<C64> {
    let mut rng = StdRng::seed_from_u64(seed);
    let res = atlas.grid.resolution();
    let offsets = [
        0.0,
        1e-12,
        1e-9,
        1e-6,
        1e-3 * res,
        0.1 * res,
        0.5 * res,
        res,
    ];
    let mut out = Vec::new();
    for chart in &atlas.charts {
        let region = chart.region();
        for role in region.roles() {
            let curve = region.boundary(role);
            for _ in 0..per_boundary {
                let t = rng.random_range(0.0..std::f64::consts::TAU);
                let (p, d) = (curve.point(t), curve.deriv(t));
                let normal = C64::new(0.0, 1.0) * d / d.norm();
                let off = offsets[rng.random_range(0..offsets.len())];
                let sign = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
                out.push(p + sign * off * normal);
            }
        }
    }
    out
}

/// Cell corners and edge midpoints (where a point's cell is decided by rounding).
fn cell_edge_points(atlas: &Atlas, n: usize, seed: u64) -> Vec<C64> {
    let grid = &atlas.grid;
    let mut rng = StdRng::seed_from_u64(seed);
    (0..n)
        .map(|k| {
            let col = rng.random_range(0..=grid.width()) as f64;
            let row = rng.random_range(0..=grid.height()) as f64;
            let q = match k % 3 {
                0 => C64::new(col, row),
                1 => C64::new(col + 0.5, row),
                _ => C64::new(col, row + 0.5),
            };
            grid.from_grid(q)
        })
        .collect()
}

/// The indexed lookups equal the brute force at every point of `points`; returns how many
/// points lay in at least one chart.
fn check(atlas: &Atlas, points: &[C64], what: &str) -> usize {
    let mut held = 0;
    for &z in points {
        let exact = brute(atlas, z);
        let got = atlas.charts_at(z);
        assert_eq!(
            got, exact,
            "{what}: charts_at({z}) differs from brute force"
        );
        let deepest = exact.iter().copied().max_by(|a, b| a.1.total_cmp(&b.1));
        assert_eq!(
            atlas.deepest_chart(z),
            deepest,
            "{what}: deepest_chart({z})"
        );
        for i in 0..atlas.charts.len() {
            let holds = exact.iter().any(|&(c, _)| c == i);
            assert_eq!(
                atlas.chart_holds(i, z),
                holds,
                "{what}: chart_holds({i}, {z}), clearance {:.3e}",
                atlas.charts[i].clearance(z)
            );
        }
        // A cell the index marks as wholly inside a chart is inside by more than half a cell.
        if let Some(list) = atlas.index.candidates(z) {
            for c in list.iter().filter(|c| c.cover == Cover::Whole) {
                let clear = atlas.charts[c.chart].clearance(z);
                assert!(
                    clear > 0.5 * atlas.grid.resolution(),
                    "{what}: {z} in a cell wholly inside chart {} has clearance {clear:.3e}",
                    c.chart
                );
            }
        }
        held += usize::from(!exact.is_empty());
    }
    held
}

fn check_atlas(atlas: &Atlas, name: &str) {
    assert!(
        atlas.charts.len() > 1,
        "{name}: {} charts",
        atlas.charts.len()
    );
    let random = random_points(atlas, 20_000, 1);
    let held = check(atlas, &random, &format!("{name}, random"));
    // The sample must exercise both answers.
    assert!(
        held > 1_000 && held < 19_000,
        "{name}: {held} of 20000 random points in a chart"
    );
    let border = border_points(atlas, 300, 2);
    check(atlas, &border, &format!("{name}, chart borders"));
    check(
        atlas,
        &cell_edge_points(atlas, 5_000, 3),
        &format!("{name}, cell edges"),
    );
    for z in [
        C64::new(f64::NAN, 1.0),
        C64::new(1.0, f64::INFINITY),
        C64::new(-1e9, 1e9),
    ] {
        assert_eq!(atlas.charts_at(z), vec![], "{name}: {z}");
        assert_eq!(atlas.deepest_chart(z), None, "{name}: {z}");
        assert!(!atlas.chart_holds(0, z), "{name}: {z}");
    }
}

#[test]
fn three_rooms_lookup_equals_brute_force() {
    check_atlas(three_rooms(), "three rooms");
}

#[test]
fn lse_arena_lookup_equals_brute_force() {
    check_atlas(arena(), "LSE arena");
}

/// The index is what makes the lookup cheap: a free cell has few candidates.
#[test]
fn cells_have_few_candidates() {
    for (atlas, name) in [(three_rooms(), "three rooms"), (arena(), "LSE arena")] {
        let grid = &atlas.grid;
        let (mut free, mut total) = (0usize, 0usize);
        for row in 0..grid.height() {
            for col in 0..grid.width() {
                let z = grid.cell_center(conav::occupancy::CellIndex::new(row, col));
                if atlas.field.distance_to_blocked(z) > atlas.decomposition.robot_radius {
                    free += 1;
                    total += atlas.index.candidates(z).expect("on the grid").len();
                }
            }
        }
        let mean = total as f64 / free as f64;
        assert!(
            mean < 2.0 && atlas.index.max_candidates() <= 4,
            "{name}: {mean:.2} candidates per free cell on average, at most {} ({} charts, {} lists)",
            atlas.index.max_candidates(),
            atlas.charts.len(),
            atlas.index.lists()
        );
    }
}

/// A saved atlas, loaded again, has the identical index, read from the file.
#[test]
fn loaded_atlas_has_the_same_index() {
    let atlas = three_rooms();
    let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("atlas-index-three-rooms.json");
    atlas.save(&path).expect("save");
    let loaded =
        Atlas::load(&path, &samples::three_rooms(), 0.2, &AtlasParams::default()).expect("load");
    assert!(
        loaded.index == atlas.index,
        "the loaded index differs ({} lists, built {})",
        loaded.index.lists(),
        atlas.index.lists()
    );
    assert_eq!(loaded.index.evaluations, 0, "the index was built, not read");
    let points: Vec<C64> = random_points(atlas, 5_000, 4)
        .into_iter()
        .chain(border_points(atlas, 50, 5))
        .collect();
    for &z in &points {
        assert_eq!(
            loaded.index.candidates(z),
            atlas.index.candidates(z),
            "candidates at {z}"
        );
    }
    check(&loaded, &points, "three rooms, loaded");
}

/// The saved atlas's JSON, edited by `edit`, loaded for the three rooms.
fn reload(edit: impl FnOnce(&mut serde_json::Value)) -> Result<Atlas, String> {
    let mut value: serde_json::Value =
        serde_json::from_str(&three_rooms().to_json().expect("to_json")).expect("JSON");
    edit(&mut value);
    Atlas::from_json(
        &value.to_string(),
        &samples::three_rooms(),
        0.2,
        &AtlasParams::default(),
    )
    .map_err(|e| e.to_string())
}

/// The decomposition stamp versions 2 and 3 saved: pieces, doors and an FNV-1a hash of every
/// label (as a little-endian u64, u64::MAX for no piece).
fn stamp(d: &conav::atlas::Decomposition) -> serde_json::Value {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for label in &d.labels {
        for byte in label.map_or(u64::MAX, u64::from).to_le_bytes() {
            hash ^= u64::from(byte);
            hash = hash.wrapping_mul(0x0100_0000_01b3);
        }
    }
    serde_json::json!({
        "pieces": d.pieces.len(),
        "doors": d.doors.len(),
        "labels": format!("fnv1a64:{hash:016x}"),
    })
}

/// A version-2 file has no index: the load builds it, identical to the build's.
#[test]
fn version_2_atlas_builds_the_same_index() {
    let atlas = three_rooms();
    let loaded = reload(|v| {
        v.as_object_mut().expect("object").remove("index");
        v["version"] = serde_json::json!(2);
        v["decomposition"] = stamp(&atlas.decomposition);
    })
    .expect("a version-2 atlas loads");
    assert!(loaded.index.evaluations > 0, "the index was not built");
    assert!(
        loaded.index == atlas.index,
        "the index built at load differs ({} lists, built {})",
        loaded.index.lists(),
        atlas.index.lists()
    );
    // Versions 3 and 4 need their index; version 2 has none.
    let err = reload(|v| {
        v.as_object_mut().expect("object").remove("index");
    })
    .expect_err("version 4 without an index");
    assert!(err.contains("version 4 without an \"index\""), "{err}");
    let err = reload(|v| v["version"] = serde_json::json!(2)).expect_err("version 2, index");
    assert!(err.contains("version 2 with an \"index\""), "{err}");
}

/// An index that does not fit the atlas — a chart that is not there, charts out of order,
/// runs that miss cells or run past the grid, a list that is not there, a chart missing from
/// the cell of its centre — is refused, naming the index and what is wrong.
#[test]
fn tampered_index_is_refused_by_name() {
    let charts = three_rooms().charts.len();
    let runs = |v: &serde_json::Value| v["index"]["cells"].as_array().expect("runs").len();
    type Edit = Box<dyn Fn(&mut serde_json::Value)>;
    let cases: Vec<(&str, Edit, String)> = vec![
        (
            "chart out of range",
            Box::new(move |v| v["index"]["lists"][1][0][0] = serde_json::json!(charts)),
            format!("names chart {charts}, and the atlas has {charts} charts"),
        ),
        (
            "charts out of order",
            Box::new(|v| {
                let lists = v["index"]["lists"].as_array_mut().expect("lists");
                let list = lists
                    .iter_mut()
                    .find(|l| l.as_array().expect("list").len() >= 2)
                    .expect("a list of two charts");
                list.as_array_mut().expect("list").reverse();
            }),
            "not in increasing order".to_string(),
        ),
        (
            "list 0 not empty",
            Box::new(|v| v["index"]["lists"][0] = serde_json::json!([[0, "whole"]])),
            "must begin with the empty list".to_string(),
        ),
        (
            "a run too few",
            Box::new(|v| {
                let cells = v["index"]["cells"].as_array_mut().expect("runs");
                cells.truncate(cells.len() - 2);
            }),
            "the runs cover".to_string(),
        ),
        (
            "a run too long",
            Box::new(|v| {
                let cells = v["index"]["cells"].as_array_mut().expect("runs");
                let n = cells[1].as_u64().expect("count");
                cells[1] = serde_json::json!(n + 1);
            }),
            "the runs cover more cells than the".to_string(),
        ),
        (
            "half a run",
            Box::new(|v| {
                v["index"]["cells"]
                    .as_array_mut()
                    .expect("runs")
                    .push(serde_json::json!(0))
            }),
            "not pairs".to_string(),
        ),
        (
            "a list that is not there",
            Box::new(|v| v["index"]["cells"][0] = serde_json::json!(1_000_000)),
            "is on list 1000000".to_string(),
        ),
        (
            "every cell on the empty list",
            Box::new(move |v| {
                let n = runs(v);
                let cells = v["index"]["cells"].as_array_mut().expect("runs");
                let total: u64 = (0..n / 2)
                    .map(|k| cells[2 * k + 1].as_u64().expect("count"))
                    .sum();
                *cells = vec![serde_json::json!(0), serde_json::json!(total)];
            }),
            "does not list chart 0".to_string(),
        ),
    ];
    for (what, edit, expected) in cases {
        let err = reload(edit).expect_err(what);
        assert!(
            err.contains("saved chart index") && err.contains(&expected),
            "{what}: {err}"
        );
    }
}
