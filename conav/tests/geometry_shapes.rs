//! Shapes: exact derivatives against finite differences, parameter validation, orientation.

use conav::C64;
use conav::geometry::*;
use std::f64::consts::{PI, TAU};

fn c(x: f64, y: f64) -> C64 {
    C64::new(x, y)
}

fn plum() -> Polar {
    Polar::new(
        c(0.3, -0.2),
        &[
            RadiusTerm {
                k: 0,
                a: 0.2,
                b: 0.0,
            },
            RadiusTerm {
                k: 5,
                a: 0.03,
                b: 0.0,
            },
        ],
    )
    .unwrap()
}

/// One shape of every kind, with non-trivial parameters.
fn all_shapes() -> Vec<Shape> {
    vec![
        Circle::new(c(0.1, -0.3), 0.7).unwrap().into(),
        Ellipse::new(c(-0.2, 0.4), [1.6, 0.5], 0.3).unwrap().into(),
        plum().into(),
        Polar::new(
            c(0.0, 0.0),
            &[
                RadiusTerm {
                    k: 0,
                    a: 1.0,
                    b: 0.0,
                },
                RadiusTerm {
                    k: 2,
                    a: 0.1,
                    b: -0.05,
                },
                RadiusTerm {
                    k: 3,
                    a: 0.0,
                    b: 0.07,
                },
            ],
        )
        .unwrap()
        .into(),
        Fourier::new(&[
            FourierTerm {
                k: 0,
                c: c(0.2, 0.1),
            },
            FourierTerm {
                k: 1,
                c: c(1.0, 0.0),
            },
            FourierTerm {
                k: -2,
                c: c(0.1, 0.05),
            },
            FourierTerm {
                k: 3,
                c: c(0.0, 0.04),
            },
        ])
        .unwrap()
        .into(),
        InvertedEllipse::new(c(0.5, 0.5), [0.3, 0.12], 1.1)
            .unwrap()
            .into(),
        LetterC::new(c(-0.4, -0.5), 0.25, 0.07, 1.4, 0.4)
            .unwrap()
            .into(),
    ]
}

/// Largest error of γ′ and γ″ against fourth-order central differences, relative to the
/// curve's size.
fn derivative_errors(curve: &dyn Curve) -> (f64, f64) {
    let h = 1e-5;
    let fd = |f: &dyn Fn(f64) -> C64, t: f64| {
        (f(t - 2.0 * h) - 8.0 * f(t - h) + 8.0 * f(t + h) - f(t + 2.0 * h)) / (12.0 * h)
    };
    let scale = (0..64)
        .map(|j| curve.deriv(j as f64 * TAU / 64.0).norm())
        .fold(0.0, f64::max);
    let (mut e1, mut e2) = (0.0_f64, 0.0_f64);
    for j in 0..97 {
        let t = 0.013 + j as f64 * TAU / 97.0;
        let fd1 = fd(&|t| curve.point(t), t);
        let fd2 = fd(&|t| curve.deriv(t), t);
        e1 = e1.max((fd1 - curve.deriv(t)).norm() / scale);
        e2 = e2.max((fd2 - curve.deriv2(t)).norm() / scale);
    }
    (e1, e2)
}

#[test]
fn derivatives_match_finite_differences() {
    for shape in all_shapes() {
        for curve in [
            Oriented::new(shape.clone(), Direction::Forward),
            Oriented::new(shape.clone(), Direction::Reversed),
        ] {
            let (e1, e2) = derivative_errors(&curve);
            let dir = curve.direction();
            assert!(e1 < 1e-9, "{} {dir:?}: γ′ error {e1:.2e}", shape.kind());
            assert!(e2 < 1e-9, "{} {dir:?}: γ″ error {e2:.2e}", shape.kind());
        }
    }
}

#[test]
fn thin_letter_c_derivatives_match_finite_differences() {
    for (h, opening) in [(0.02, 0.3), (0.2, 5.0), (0.1, 0.05)] {
        let shape = LetterC::new(c(0.0, 0.0), 1.0, h, opening, -2.0).unwrap();
        let (e1, e2) = derivative_errors(&shape);
        assert!(
            e1 < 1e-9,
            "letter_c h={h} opening={opening}: γ′ error {e1:.2e}"
        );
        assert!(
            e2 < 1e-8,
            "letter_c h={h} opening={opening}: γ″ error {e2:.2e}"
        );
    }
}

#[test]
fn signed_area_is_exact_for_ellipse_and_circle() {
    let e = Ellipse::new(c(3.0, -2.0), [1.6, 0.5], 0.7).unwrap();
    let area = signed_area(&e, AREA_NODES);
    let exact = PI * 1.6 * 0.5;
    assert!(
        (area - exact).abs() < 1e-13,
        "ellipse area {area} vs {exact}"
    );
    let reversed = Oriented::new(e, Direction::Reversed);
    let area = signed_area(&reversed, AREA_NODES);
    assert!(
        (area + exact).abs() < 1e-13,
        "reversed ellipse area {area} vs {}",
        -exact
    );
    // The plum: area = ½∫r² dt = π(a0² + a5²/2).
    let area = signed_area(&plum(), AREA_NODES);
    let exact = PI * (0.2f64.powi(2) + 0.03f64.powi(2) / 2.0);
    assert!((area - exact).abs() < 1e-14, "plum area {area} vs {exact}");
}

#[test]
fn orientation_is_detected_and_fixed() {
    let cases: Vec<(Shape, Orientation)> = vec![
        (
            Circle::new(c(0.0, 0.0), 1.0).unwrap().into(),
            Orientation::CounterClockwise,
        ),
        (plum().into(), Orientation::CounterClockwise),
        (
            InvertedEllipse::new(c(0.0, 0.0), [0.3, 0.1], 0.0)
                .unwrap()
                .into(),
            Orientation::Clockwise,
        ),
        (
            Fourier::new(&[FourierTerm {
                k: -1,
                c: c(2.0, 0.0),
            }])
            .unwrap()
            .into(),
            Orientation::Clockwise,
        ),
        (
            LetterC::new(c(0.0, 0.0), 1.0, 0.2, 1.0, 0.0)
                .unwrap()
                .into(),
            Orientation::CounterClockwise,
        ),
    ];
    for (shape, expected) in cases {
        let found = orientation(&shape);
        assert_eq!(found, expected, "{}: orientation", shape.kind());
        for want in [Orientation::CounterClockwise, Orientation::Clockwise] {
            let oriented = Oriented::with_orientation(shape.clone(), want);
            assert_eq!(
                orientation(&oriented),
                want,
                "{} oriented {want:?}",
                shape.kind()
            );
            let expect_dir = if want == expected {
                Direction::Forward
            } else {
                Direction::Reversed
            };
            assert_eq!(oriented.direction(), expect_dir, "{}", shape.kind());
            // Same point set: γ̃(t) = γ(2π − t).
            let t = 0.9;
            let d = (oriented.point(t) - shape.point(oriented.inner_parameter(t))).norm();
            assert!(
                d == 0.0,
                "{}: reversed point differs by {d:e}",
                shape.kind()
            );
        }
    }
}

#[test]
fn inverted_ellipse_has_its_extents_along_its_axes() {
    let (a, b, angle) = (0.4, 0.15, 0.6);
    let centre = c(1.0, 2.0);
    let e = InvertedEllipse::new(centre, [a, b], angle).unwrap();
    let along = (e.point(0.0) - centre) / C64::cis(angle);
    let across = (e.point(PI / 2.0) - centre) / C64::cis(angle);
    assert!(
        (along - c(a, 0.0)).norm() < 1e-15,
        "γ(0) − centre = {along} (rotated back)"
    );
    assert!(
        (across - c(0.0, -b)).norm() < 1e-15,
        "γ(π/2) − centre = {across} (rotated back)"
    );
    // Non-convex (a peanut) for a/b = 8/3: the curvature changes sign.
    let signs: Vec<f64> = (0..400)
        .map(|j| {
            let t = j as f64 * TAU / 400.0;
            let (d1, d2) = (e.deriv(t), e.deriv2(t));
            (d1.conj() * d2).im
        })
        .collect();
    let (pos, neg) = (
        signs.iter().filter(|&&s| s > 0.0).count(),
        signs.iter().filter(|&&s| s < 0.0).count(),
    );
    assert!(
        pos > 0 && neg > 0,
        "curvature signs: {pos} positive, {neg} negative"
    );
}

#[test]
fn letter_c_has_documented_extents() {
    let (r, h, opening, angle) = (0.25, 0.07, 1.4, 0.4);
    let centre = c(-0.4, -0.5);
    let shape = LetterC::new(centre, r, h, opening, angle).unwrap();
    let n = 20000;
    let (mut rmin, mut rmax) = (f64::INFINITY, 0.0_f64);
    let mut min_angle = f64::INFINITY;
    for j in 0..n {
        let z = (shape.point(j as f64 * TAU / n as f64) - centre) / C64::cis(angle);
        rmin = rmin.min(z.norm());
        rmax = rmax.max(z.norm());
        // Angle from the opening direction: the C keeps |arg| ≥ opening/2.
        min_angle = min_angle.min(z.arg().abs());
    }
    assert!(
        (rmin - (r - h)).abs() < 1e-6,
        "inner radius {rmin} vs {}",
        r - h
    );
    assert!(
        (rmax - (r + h)).abs() < 1e-6,
        "outer radius {rmax} vs {}",
        r + h
    );
    // The tips sit at angle ±opening/2 on the centre line.
    let tip = (shape.point(0.0) - centre) / C64::cis(angle);
    assert!((tip.norm() - r).abs() < 1e-12, "tip radius {}", tip.norm());
    let tip_angle = tip.arg().abs();
    assert!(
        (tip_angle - opening / 2.0).abs() < 1e-12,
        "tip angle {tip_angle} vs {}",
        opening / 2.0
    );
    assert!(
        (min_angle - opening / 2.0).abs() < 1e-6,
        "smallest |angle| {min_angle} from the opening direction"
    );
}

#[test]
fn constructors_reject_invalid_parameters() {
    let nan = f64::NAN;
    let cases: Vec<(Result<Shape, ShapeError>, &str)> = vec![
        (
            Circle::new(c(0.0, 0.0), -1.0).map(Into::into),
            "`radius` = -1 must be positive",
        ),
        (
            Circle::new(c(nan, 0.0), 1.0).map(Into::into),
            "`center[0]` = NaN is not a finite",
        ),
        (
            Ellipse::new(c(0.0, 0.0), [1.0, 0.0], 0.0).map(Into::into),
            "`semi_axes[1]` = 0 must be positive",
        ),
        (
            Ellipse::new(c(0.0, 0.0), [1.0, 1.0], f64::INFINITY).map(Into::into),
            "`angle` = inf is not a finite",
        ),
        (
            InvertedEllipse::new(c(0.0, 0.0), [-1.0, 1.0], 0.0).map(Into::into),
            "`semi_axes[0]` = -1 must be positive",
        ),
        (
            Polar::new(
                c(0.0, 0.0),
                &[
                    RadiusTerm {
                        k: 0,
                        a: 0.1,
                        b: 0.0,
                    },
                    RadiusTerm {
                        k: 3,
                        a: 0.2,
                        b: 0.0,
                    },
                ],
            )
            .map(Into::into),
            "radius r(t) must be positive",
        ),
        (
            Polar::new(
                c(0.0, 0.0),
                &[RadiusTerm {
                    k: 0,
                    a: 0.1,
                    b: 0.3,
                }],
            )
            .map(Into::into),
            "sine coefficient b = 0.3",
        ),
        (
            Polar::new(
                c(0.0, 0.0),
                &[
                    RadiusTerm {
                        k: 0,
                        a: 1.0,
                        b: 0.0,
                    },
                    RadiusTerm {
                        k: 0,
                        a: 1.0,
                        b: 0.0,
                    },
                ],
            )
            .map(Into::into),
            "k = 0 appears more than once",
        ),
        (
            Fourier::new(&[FourierTerm {
                k: 0,
                c: c(1.0, 0.0),
            }])
            .map(Into::into),
            "single point",
        ),
        (
            Fourier::new(&[FourierTerm {
                k: 1,
                c: c(1.0, nan),
            }])
            .map(Into::into),
            "`coefficients[0] (im)` = NaN",
        ),
        (
            LetterC::new(c(0.0, 0.0), 0.2, 0.2, 1.0, 0.0).map(Into::into),
            "half_width = 0.2 must be smaller than radius = 0.2",
        ),
        (
            LetterC::new(c(0.0, 0.0), 0.2, 0.1, 0.0, 0.0).map(Into::into),
            "opening = 0 must lie strictly between 0 and 2π",
        ),
        (
            LetterC::new(c(0.0, 0.0), 0.2, 0.15, 6.0, 0.0).map(Into::into),
            "arms are too short",
        ),
    ];
    for (result, expected) in cases {
        let err = result.expect_err(expected).to_string();
        assert!(err.contains(expected), "message {err:?} lacks {expected:?}");
    }
}

#[test]
fn point_and_deriv_matches_point_and_deriv() {
    for shape in all_shapes() {
        for j in 0..50 {
            let t = j as f64 * 0.137;
            let (p, d) = shape.point_and_deriv(t);
            let (ep, ed) = ((p - shape.point(t)).norm(), (d - shape.deriv(t)).norm());
            assert!(
                ep < 1e-14 && ed < 1e-13,
                "{} at t={t}: point {ep:e}, deriv {ed:e}",
                shape.kind()
            );
        }
    }
}
