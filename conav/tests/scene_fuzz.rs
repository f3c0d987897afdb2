//! Property tests of hostile input: the scene parser and the geometry validation must answer
//! every input with a scene or an error — never a panic, a hang or a NaN let through.

use conav::C64;
use conav::scene::Scene;
use conav::transform::Location;
use proptest::prelude::*;
use proptest::strategy::ValueTree;

const VALID: &str = include_str!("../../scenes/paper-fig2.toml");

/// A random single-character edit of a valid scene (deletion, insertion or replacement).
fn mutated() -> impl Strategy<Value = String> {
    let len = VALID.len();
    (0..len, 0u8..3, proptest::char::range(' ', '~')).prop_map(move |(at, kind, c)| {
        let mut s: Vec<char> = VALID.chars().collect();
        let at = at.min(s.len() - 1);
        match kind {
            0 => {
                s.remove(at);
            }
            1 => s.insert(at, c),
            _ => s[at] = c,
        }
        s.into_iter().collect()
    })
}

/// Hostile numbers: non-finite, zero, huge, tiny.
fn hostile() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("0".to_string()),
        Just("1e308".to_string()),
        Just("-1e-300".to_string()),
        (-3.0f64..3.0).prop_map(|x| format!("{x}")),
    ]
}

/// Mostly plausible values in `range`, sometimes hostile ones.
fn value(range: std::ops::Range<f64>) -> impl Strategy<Value = String> {
    prop_oneof![9 => range.prop_map(|x| format!("{x}")), 1 => hostile()]
}

/// A scene with random obstacles (often overlapping, outside, degenerate or non-finite).
fn random_scene() -> impl Strategy<Value = String> {
    let obstacle = (0u8..6, value(-1.0..1.0), value(-0.8..0.8), value(0.05..0.4), value(0.02..0.3), value(0.5..3.0))
        .prop_map(|(kind, a, b, c, d, e)| match kind {
            // Polygons and SVG paths from the same numbers: often self-intersecting or degenerate.
            4 => format!("[[obstacles]]\nshape = \"polygon\"\nvertices = [[{a}, {b}], [{c}, {b}], [{c}, {d}], [{a}, {e}]]\ncorner_radius = {d}\n"),
            5 => format!("[[obstacles]]\nshape = \"svg\"\npath = \"M {a} {b} l {c} 0 q {d} {e} {a} {c} Z\"\n"),
            0 => format!("[[obstacles]]\nshape = \"circle\"\ncenter = [{a}, {b}]\nradius = {c}\n"),
            1 => format!("[[obstacles]]\nshape = \"ellipse\"\ncenter = [{a}, {b}]\nsemi_axes = [{c}, {d}]\nangle = {e}\n"),
            2 => format!("[[obstacles]]\nshape = \"letter_c\"\ncenter = [{a}, {b}]\nradius = {c}\nhalf_width = {d}\nopening = {e}\n"),
            _ => format!("[[obstacles]]\nshape = \"fourier\"\ncoefficients = [[0, {a}, {b}], [1, {c}, 0], [-1, {d}, 0], [3, 0.01, 0]]\n"),
        });
    let goal = prop_oneof![3 => Just(("0.0".to_string(), "1.2".to_string())), 1 => (value(-2.0..2.0), value(-2.0..2.0))];
    let radius = prop_oneof![3 => Just(String::new()), 1 => value(0.01..0.1).prop_map(|r| format!("robot_radius = {r}\n"))];
    (value(1.5..3.0), value(1.5..3.0), proptest::collection::vec(obstacle, 0..4), goal, radius).prop_map(|(a, b, obstacles, (gx, gy), radius)| {
        format!(
            "[workspace]\n{radius}boundary = {{ shape = \"ellipse\", center = [0, 0], semi_axes = [{a}, {b}] }}\n{}[navigation]\ngoal = [{gx}, {gy}]\n",
            obstacles.concat()
        )
    })
}

fn check(text: &str) {
    if let Ok(scene) = Scene::from_toml_str(text, "fuzz.toml") {
        // A scene that validates must behave: point location answers finitely everywhere.
        for z in [
            C64::new(0.0, 0.0),
            C64::new(0.7, -0.3),
            C64::new(f64::NAN, 0.0),
            C64::new(1e300, 0.0),
        ] {
            let loc = scene.region.locate(z);
            if !(z.re.is_finite()) {
                assert!(
                    matches!(loc, Location::Outside(_)),
                    "non-finite point located as {loc:?}"
                );
            }
        }
        let d = scene.region.diameter();
        assert!(d.is_finite() && d > 0.0, "diameter {d}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn mutated_scene_never_panics(text in mutated()) {
        check(&text);
    }

    #[test]
    fn random_geometry_never_panics(text in random_scene()) {
        check(&text);
    }

    #[test]
    fn arbitrary_text_never_panics(text in "\\PC{0,200}") {
        check(&text);
    }
}

/// Not a property: makes sure the generators reach the geometry checks at all (a fuzz test
/// whose inputs all fail to parse would test nothing).
#[test]
fn generated_scenes_reach_geometry_validation() {
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let mut validated = 0;
    let mut geometry_errors = 0;
    for _ in 0..400 {
        let text = random_scene().new_tree(&mut runner).unwrap().current();
        match Scene::from_toml_str(&text, "fuzz.toml") {
            Ok(_) => validated += 1,
            Err(e) if e.to_string().contains("obstacles[") => geometry_errors += 1,
            Err(_) => {}
        }
        check(&text);
    }
    assert!(
        validated > 0 && geometry_errors > 0,
        "validated {validated}, obstacle errors {geometry_errors} of 400"
    );
}
