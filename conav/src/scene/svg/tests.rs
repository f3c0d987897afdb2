//! Path data flattening against exact answers: a square's corners, the unit circle (radius and
//! area bound), cubics against the Bézier formula, relative against absolute commands, and one
//! case per problem.

use super::path_data::Piece;
use super::*;

fn outline_of(d: &str, tolerance: f64) -> Vec<C64> {
    path_outline(d, tolerance).unwrap_or_else(|e| panic!("{d}: {e}"))
}

fn problem(d: &str, tolerance: f64) -> SvgProblem {
    match path_outline(d, tolerance) {
        Ok(points) => panic!("{d} gave {} points, expected a problem", points.len()),
        Err(problem) => problem,
    }
}

fn area(points: &[C64]) -> f64 {
    let p: Vec<Point> = points.iter().map(|z| Point::new(z.re, z.im)).collect();
    shoelace_area(&p)
}

fn segment_distance(z: C64, a: C64, b: C64) -> f64 {
    let ab = b - a;
    let t = ((z - a) * ab.conj()).re / ab.norm_sqr();
    (z - (a + ab * t.clamp(0.0, 1.0))).norm()
}

fn polygon_distance(z: C64, points: &[C64]) -> f64 {
    let edges = points.iter().zip(points.iter().cycle().skip(1));
    edges
        .map(|(&a, &b)| segment_distance(z, a, b))
        .fold(f64::INFINITY, f64::min)
}

fn assert_same(a: &[C64], b: &[C64], what: &str) {
    assert_eq!(
        a.len(),
        b.len(),
        "{what}: {} vs {} points",
        a.len(),
        b.len()
    );
    for (k, (p, q)) in a.iter().zip(b).enumerate() {
        assert!((p - q).norm() < 1e-12, "{what}: point {k} is {p} vs {q}");
    }
}

#[test]
fn square_gives_exactly_its_four_corners() {
    let want = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)].map(|(x, y)| C64::new(x, y));
    for d in [
        "M0 0 H1 V1 H0 Z",
        "M0 0 H1 V1 H0 V0 Z",
        "M0 0 H1 V1 H0 L0 0",
        "M0,0 1,0 1,1 0,1z",
    ] {
        assert_eq!(outline_of(d, 1e-3), want, "{d}");
    }
}

#[test]
fn circle_of_arcs_is_within_tolerance() {
    let tol = 1e-6;
    let two = "M1 0 A1 1 0 0 1 -1 0 A1 1 0 0 1 1 0 Z";
    let four = "M1 0 A1 1 0 0 1 0 1 A1 1 0 0 1 -1 0 A1 1 0 0 1 0 -1 A1 1 0 0 1 1 0 Z";
    for d in [two, four] {
        let points = outline_of(d, tol);
        let off = points
            .iter()
            .map(|z| (z.norm() - 1.0).abs())
            .fold(0.0, f64::max);
        assert!(
            off <= tol + 1e-12,
            "{d}: a vertex is {off:.2e} off the circle"
        );
        // The chord error: a chord's midpoint is its point farthest from the circle.
        let edges = points.iter().zip(points.iter().cycle().skip(1));
        let sag = edges
            .map(|(a, b)| 1.0 - (0.5 * (a + b)).norm())
            .fold(0.0, f64::max);
        assert!(
            sag <= tol * (1.0 + 1e-9),
            "{d}: chord error {sag:.3e} > {tol:e}"
        );
        // An inscribed polygon of chord error ≤ tol misses at most perimeter·tol of the area.
        let (a, pi) = (area(&points), std::f64::consts::PI);
        let low = pi - 2.0 * pi * tol;
        assert!(low <= a && a <= pi, "{d}: area {a} not in [{low}, π]");
        assert!(points.len() < 5000, "{d}: {} points", points.len());
    }
    let coarse = outline_of(two, DEFAULT_TOLERANCE);
    assert!(
        coarse.len() < 300,
        "{} points at the default tolerance",
        coarse.len()
    );
}

/// The cubic Bézier with control points `c` at `t`, and its first two derivatives.
fn bezier(c: &[C64; 4], t: f64) -> [C64; 3] {
    let s = 1.0 - t;
    let b = c[0] * (s * s * s) + c[1] * (3.0 * s * s * t) + c[2] * (3.0 * s * t * t);
    let d1 = (c[1] - c[0]) * (3.0 * s * s) + (c[2] - c[1]) * (6.0 * s * t);
    let d2 = (c[2] - c[1] * 2.0 + c[0]) * (6.0 * s) + (c[3] - c[2] * 2.0 + c[1]) * (6.0 * t);
    [
        b + c[3] * (t * t * t),
        d1 + (c[3] - c[2]) * (3.0 * t * t),
        d2,
    ]
}

/// Distance from `z` to the cubic: the nearest of a grid, refined by Newton's method on
/// (B(t) − z)·B'(t) = 0 (kept only where it improves, as on a loop it may wander off).
fn curve_distance(z: C64, c: &[C64; 4]) -> f64 {
    let grid = (0..=1000).map(|k| f64::from(k) / 1000.0);
    let distance = |t: f64| (bezier(c, t)[0] - z).norm();
    let start = grid
        .min_by(|&a, &b| distance(a).total_cmp(&distance(b)))
        .expect("grid");
    let mut t = start;
    for _ in 0..8 {
        let [b, d1, d2] = bezier(c, t);
        let g = ((b - z) * d1.conj()).re;
        let dg = d1.norm_sqr() + ((b - z) * d2.conj()).re;
        t = (t - g / dg).clamp(0.0, 1.0);
    }
    distance(t).min(distance(start))
}

#[test]
fn cubics_match_the_bezier_formula() {
    let tol = 1e-3;
    let c = |pts: [(f64, f64); 4]| pts.map(|(x, y)| C64::new(x, y));
    let wave = c([(0.0, 0.0), (1.0, 2.0), (3.0, -1.0), (4.0, 0.0)]);
    let turn = c([(4.0, 0.0), (6.0, 4.0), (-1.0, 3.0), (0.0, 0.0)]);
    let knot = c([(0.0, 0.0), (4.0, 3.0), (-1.0, 3.0), (3.0, 0.0)]);
    let cases = [
        ("M0 0 C1 2 3 -1 4 0 C6 4 -1 3 0 0 Z", vec![wave, turn]),
        ("M0 0 C4 3 -1 3 3 0 Z", vec![knot]),
    ];
    for (d, cubics) in cases {
        let points = outline_of(d, tol);
        for cubic in &cubics {
            assert!(points.contains(&cubic[0]), "{d}: {} is no vertex", cubic[0]);
        }
        let worst_chord = cubics
            .iter()
            .flat_map(|cubic| (0..=4000).map(|k| bezier(cubic, f64::from(k) / 4000.0)[0]))
            .map(|z| polygon_distance(z, &points))
            .fold(0.0, f64::max);
        assert!(
            worst_chord <= tol,
            "{d}: curve {worst_chord:.3e} from the polyline, tol {tol:e}"
        );
        // Vertices on the closing line lie on no cubic; none is added there.
        let worst_vertex = points
            .iter()
            .map(|&z| {
                cubics
                    .iter()
                    .map(|c| curve_distance(z, c))
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(0.0, f64::max);
        assert!(
            worst_vertex <= tol,
            "{d}: a vertex is {worst_vertex:.3e} off the curve"
        );
    }
}

#[test]
fn relative_commands_equal_their_absolute_equivalents() {
    let pairs = [
        ("m0 0 h1 v1 h-1 z", "M0 0 H1 V1 H0 Z"),
        ("m2 3 l1 0 l0 1 l-1 0 z", "M2 3 L3 3 L3 4 L2 4 Z"),
        (
            "M1 1 c1 0 2 1 2 2 s-1 2 -2 2 q-1 0 -1 -1 t0.5 -1 a0.5 0.5 0 0 1 0.5 -0.5 z",
            "M1 1 C2 1 3 2 3 3 S2 5 1 5 Q0 5 0 4 T0.5 3 A0.5 0.5 0 0 1 1 2.5 Z",
        ),
        // S reflects only a C/S, T only a Q/T; otherwise the control point is the current point.
        ("M0 0 Q1 0 1 1 S2 2 0 2 Z", "M0 0 Q1 0 1 1 C1 1 2 2 0 2 Z"),
        ("M0 0 C1 0 2 1 2 2 T0 2 Z", "M0 0 C1 0 2 1 2 2 Q2 2 0 2 Z"),
        (
            "M0 0 C1 -1 2 -1 3 0 S2 2 0 2 Z",
            "M0 0 C1 -1 2 -1 3 0 C4 1 2 2 0 2 Z",
        ),
        ("M0 0 Q1 -1 2 0 T2 2 Z", "M0 0 Q1 -1 2 0 Q3 1 2 2 Z"),
    ];
    for (relative, absolute) in pairs {
        let (r, a) = (outline_of(relative, 1e-4), outline_of(absolute, 1e-4));
        assert_same(&r, &a, relative);
    }
}

#[test]
fn each_problem_is_named() {
    let syntax = problem("M0 0 L1 x Z", 1e-3);
    assert!(
        matches!(&syntax, SvgProblem::Syntax { near: Some(near), .. } if near.starts_with('x')),
        "{syntax:?}"
    );
    assert!(syntax.to_string().contains("position 9"), "{syntax}");
    assert!(matches!(
        problem("L0 0 H1 V1 Z", 1e-3),
        SvgProblem::Syntax { .. }
    ));
    assert!(matches!(
        problem("M0 0 L1", 1e-3),
        SvgProblem::Syntax { near: None, .. }
    ));
    for d in ["", "  ", "M1 1", "M1 1 M2 2"] {
        assert!(matches!(problem(d, 1e-3), SvgProblem::Empty), "{d:?}");
    }
    let two = problem("M0 0 H1 V1 Z M2 2 H3 V3 Z", 1e-3);
    assert_eq!(
        two.to_string(),
        "path data has 2 subpaths; a boundary must be one closed curve"
    );
    // After Z, a drawing command starts a new subpath at the old start.
    let implicit = problem("M0 0 H1 V1 Z L5 5 H6 Z", 1e-3);
    assert!(
        matches!(implicit, SvgProblem::Subpaths { count: 2 }),
        "{implicit:?}"
    );
    let open = problem("M0 0 H1 V1", 1e-3);
    let (start, end) = (C64::new(0.0, 0.0), C64::new(1.0, 1.0));
    assert!(
        matches!(open, SvgProblem::NotClosed { start: s, end: e } if s == start && e == end),
        "{open:?}"
    );
    for d in [
        "M0 0 L1 0 L2 0 Z",
        "M0 0 L1 1 Z",
        "M0 0 L0 0 Z",
        "M0 0 L1 0 L1 1e-14 Z",
    ] {
        assert!(
            matches!(problem(d, 1e-3), SvgProblem::Degenerate { .. }),
            "{d}"
        );
    }
    let huge = problem("M0 0 H2e9 V1 Z", 1e-3);
    assert!(
        matches!(huge, SvgProblem::TooLarge { segment: 2, command: 'H', value } if value == 2e9),
        "{huge:?}"
    );
    for tol in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let bad = problem("M0 0 H1 V1 Z", tol);
        assert!(matches!(bad, SvgProblem::BadTolerance(_)), "{tol}: {bad:?}");
    }
    let fine = problem("M1 0 A1 1 0 0 1 -1 0 A1 1 0 0 1 1 0 Z", 1e-15);
    assert!(
        matches!(fine, SvgProblem::ToleranceTooSmall { .. }),
        "{fine:?}"
    );
    // Fifteen turns around a circle at a tolerance just above the relative limit.
    let turns = "A1 1 0 0 1 -1 0 A1 1 0 0 1 1 0 ".repeat(15);
    let many = problem(&format!("M1 0 {turns}Z"), 5e-10);
    assert!(matches!(many, SvgProblem::TooManyPoints { .. }), "{many:?}");
}

#[test]
fn non_finite_coordinates_are_refused() {
    // svgtypes parses no infinities; one can come from a transform, so the check is on subpaths.
    let subpath = Subpath {
        start: Point::ZERO,
        start_segment: 1,
        pieces: vec![Piece {
            segment: 2,
            command: 'L',
            curve: Curve::Line(Point::new(f64::NAN, 1.0)),
        }],
        closed: true,
    };
    let nan = outline(vec![subpath], 1e-3).expect_err("NaN point");
    assert!(
        matches!(
            nan,
            SvgProblem::NonFinite {
                segment: 2,
                command: 'L'
            }
        ),
        "{nan:?}"
    );
}

#[test]
fn near_duplicates_are_dropped() {
    // 0.1 + 0.2 − 0.3 ≠ 0 in floating point: the relative return lands 5.6e-17 off the start.
    let points = outline_of("M0 0 h0.1 h0.2 v1 h-0.3 v-1 z", 1e-3);
    assert_eq!(points.len(), 5, "{points:?}");
}
