//! Region: validation errors, orientation, point location near boundaries, distances,
//! interior points and the default centre.

use conav::C64;
use conav::geometry::*;
use conav::transform::{BoundaryRole, Location};
use std::f64::consts::{PI, TAU};

fn c(x: f64, y: f64) -> C64 {
    C64::new(x, y)
}

fn circle(x: f64, y: f64, r: f64) -> Shape {
    Circle::new(c(x, y), r).unwrap().into()
}

/// A workspace like the paper's first example: an ellipse with an ellipse, an inverted ellipse,
/// a plum and a letter C inside.
fn paper_like() -> Region {
    let outer = Ellipse::new(c(0.0, 0.0), [1.6, 1.35], 0.0).unwrap().into();
    let plum = Polar::new(
        c(0.62, -0.37),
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
    .unwrap();
    let obstacles = vec![
        Ellipse::new(c(0.55, 0.33), [0.28, 0.12], 2.11)
            .unwrap()
            .into(),
        InvertedEllipse::new(c(-0.55, 0.33), [0.3, 0.12], 1.03)
            .unwrap()
            .into(),
        plum.into(),
        LetterC::new(c(0.0, -0.55), 0.2, 0.07, 1.6, -2.4)
            .unwrap()
            .into(),
    ];
    Region::new(outer, obstacles).unwrap()
}

/// The unit normal pointing to the workspace side (the left of the oriented boundary).
fn left_normal(curve: &dyn Curve, t: f64) -> C64 {
    let d = curve.deriv(t);
    C64::i() * d / d.norm()
}

#[test]
fn boundaries_are_oriented_with_the_workspace_on_the_left() {
    let region = paper_like();
    assert_eq!(region.obstacle_count(), 4);
    for (role, curve) in region.roles().zip(region.boundaries()) {
        let area = signed_area(curve, AREA_NODES);
        match role {
            BoundaryRole::Outer => assert!(area > 0.0, "outer area {area}"),
            BoundaryRole::Obstacle(_) => assert!(area < 0.0, "{role} area {area}"),
        }
    }
    // The inverted ellipse is clockwise as given, the others counter-clockwise.
    assert_eq!(
        region.oriented(BoundaryRole::Obstacle(1)).direction(),
        Direction::Forward
    );
    assert_eq!(
        region.oriented(BoundaryRole::Obstacle(0)).direction(),
        Direction::Reversed
    );
    assert_eq!(region.shape(BoundaryRole::Obstacle(3)).kind(), "letter_c");
}

/// Thin and pinched shapes: a letter C with a narrow opening and thin arms, a strongly
/// pinched inverted ellipse, and a wobbly Fourier curve.
fn hard_shapes() -> Region {
    let outer = Polar::new(
        c(0.0, 0.0),
        &[
            RadiusTerm {
                k: 0,
                a: 1.5,
                b: 0.0,
            },
            RadiusTerm {
                k: 3,
                a: 0.1,
                b: 0.05,
            },
        ],
    )
    .unwrap();
    let wobbly = Fourier::new(&[
        FourierTerm {
            k: 0,
            c: c(0.0, -0.8),
        },
        FourierTerm {
            k: -1,
            c: c(0.2, 0.0),
        },
        FourierTerm {
            k: 4,
            c: c(0.02, 0.01),
        },
    ])
    .unwrap();
    let obstacles = vec![
        LetterC::new(c(-0.5, 0.2), 0.3, 0.03, 0.4, 0.5)
            .unwrap()
            .into(),
        InvertedEllipse::new(c(0.6, 0.3), [0.5, 0.1], -0.4)
            .unwrap()
            .into(),
        wobbly.into(),
    ];
    Region::new(outer.into(), obstacles).unwrap()
}

#[test]
fn locate_is_correct_1e9_from_every_boundary() {
    for region in [paper_like(), hard_shapes()] {
        check_locate_near_boundaries(&region);
    }
}

fn check_locate_near_boundaries(region: &Region) {
    let eps = 1e-9 * region.diameter();
    for role in region.roles() {
        let curve = region.boundary(role);
        for j in 0..257 {
            let t = 0.001 + j as f64 * TAU / 257.0;
            let z = curve.point(t);
            let n = left_normal(curve, t);
            assert_eq!(
                region.locate(z),
                Location::OnBoundary(role),
                "{role} at t={t}: on"
            );
            assert_eq!(
                region.locate(z + eps * n),
                Location::Inside,
                "{role} at t={t}: inside"
            );
            assert_eq!(
                region.locate(z - eps * n),
                Location::Outside(role),
                "{role} at t={t}: outside"
            );
        }
    }
}

#[test]
fn locate_far_points() {
    let region = paper_like();
    let cases = [
        (c(0.0, 0.0), Location::Inside),
        (c(3.0, 0.2), Location::Outside(BoundaryRole::Outer)),
        (c(1.55, 1.3), Location::Outside(BoundaryRole::Outer)),
        (c(0.55, 0.33), Location::Outside(BoundaryRole::Obstacle(0))),
        (c(0.62, -0.37), Location::Outside(BoundaryRole::Obstacle(2))),
        // The cavity of the C (its centre) is workspace, its arm is not.
        (c(0.0, -0.55), Location::Inside),
        (
            c(0.0, -0.55) + 0.2 * C64::cis(-2.4 + PI),
            Location::Outside(BoundaryRole::Obstacle(3)),
        ),
        (c(f64::NAN, 0.0), Location::Outside(BoundaryRole::Outer)),
    ];
    for (z, expected) in cases {
        assert_eq!(region.locate(z), expected, "at {z}");
    }
}

#[test]
fn clearances_are_exact_for_circles() {
    let (centre, r) = (c(0.5, 0.2), 0.5);
    let region = Region::new(circle(0.0, 0.0, 2.0), vec![circle(centre.re, centre.im, r)]).unwrap();
    let mut out = Vec::new();
    for j in 0..200 {
        let z = 1.9 * (j as f64 / 200.0).sqrt() * C64::cis(j as f64 * 2.4);
        region.clearances(z, &mut out);
        let exact = [2.0 - z.norm(), ((z - centre).norm() - r).abs()];
        for (k, (&got, want)) in out.iter().zip(exact).enumerate() {
            assert!(
                (got - want).abs() < 1e-14,
                "boundary {k} at {z}: {got} vs {want}"
            );
        }
        let d = region.distance(BoundaryRole::Obstacle(0), z);
        assert_eq!(d, out[1], "distance() vs clearances() at {z}");
    }
}

#[test]
fn clearances_are_exact_along_normals_of_ellipses() {
    // Points on a normal of a convex curve at distance d (outwards any d, inwards below the
    // smallest radius of curvature b²/a) have that curve point as the nearest one.
    let outer = Ellipse::new(c(0.1, 0.0), [2.0, 1.2], 0.3).unwrap();
    let inner = Ellipse::new(c(-0.3, 0.2), [0.6, 0.25], -0.7).unwrap();
    let region = Region::new(outer.into(), vec![inner.into()]).unwrap();
    for role in region.roles() {
        let curve = region.boundary(role);
        let d = match role {
            BoundaryRole::Outer => 0.5 * 1.2 * 1.2 / 2.0,
            BoundaryRole::Obstacle(_) => 0.3,
        };
        for j in 0..300 {
            let t = j as f64 * TAU / 300.0;
            let z = curve.point(t) + d * left_normal(curve, t);
            let got = region.distance(role, z);
            assert!((got - d).abs() < 1e-14, "{role} at t={t}: {got} vs {d}");
            let foot = region.nearest(role, z);
            assert!(
                (foot.point - curve.point(t)).norm() < 1e-7,
                "{role} foot at t={t}"
            );
        }
    }
}

#[test]
fn interior_points_are_deep_inside_obstacles() {
    let region = paper_like();
    for i in 0..region.obstacle_count() {
        let role = BoundaryRole::Obstacle(i);
        let z = region.interior_point(i);
        assert_eq!(
            region.locate(z),
            Location::Outside(role),
            "interior point {z} of {role}"
        );
        let depth = region.distance(role, z);
        let kind = region.shape(role).kind();
        // Inscribed radii: ellipse 0.12, inverted ellipse ~0.12, plum ≥ 0.17, C arm 0.07.
        let want = match kind {
            "letter_c" => 0.069,
            "polar" => 0.1699,
            _ => 0.1,
        };
        assert!(
            depth > want,
            "{role} ({kind}): interior point {z} only {depth} deep"
        );
    }
    // The letter C's centroid region is its cavity: the interior point is on the arm.
    let z = region.interior_point(3);
    let r = (z - c(0.0, -0.55)).norm();
    assert!(
        (r - 0.2).abs() < 1e-3,
        "C interior point at radius {r}, centre line 0.2"
    );
}

#[test]
fn default_center_maximises_the_smallest_clearance() {
    let region = paper_like();
    let z = region.default_center();
    assert_eq!(region.locate(z), Location::Inside, "default centre {z}");
    let mut out = Vec::new();
    let min_clear = |z: C64, out: &mut Vec<f64>| {
        region.clearances(z, out);
        out.iter().copied().fold(f64::INFINITY, f64::min)
    };
    let best = min_clear(z, &mut out);
    // No point of a fine grid does better.
    let mut grid_best = 0.0_f64;
    for iy in 0..100 {
        for ix in 0..100 {
            let w = c(
                -1.6 + 3.2 * ix as f64 / 99.0,
                -1.35 + 2.7 * iy as f64 / 99.0,
            );
            if region.locate(w) == Location::Inside {
                grid_best = grid_best.max(min_clear(w, &mut out));
            }
        }
    }
    assert!(
        best >= grid_best - 1e-6,
        "default centre clearance {best} < grid best {grid_best}"
    );
}

#[test]
fn gaps_are_exact_for_circles() {
    let region = Region::new(
        circle(0.0, 0.0, 3.0),
        vec![
            circle(-1.0, 0.0, 0.5),
            circle(0.7, 0.0, 1.0),
            circle(0.0, 2.0, 0.3),
        ],
    )
    .unwrap();
    let gaps = region.gaps();
    let exact = [
        (0.7, BoundaryRole::Obstacle(2)),
        (0.2, BoundaryRole::Obstacle(1)),
        (0.2, BoundaryRole::Obstacle(0)),
        (0.7, BoundaryRole::Outer),
    ];
    for (gap, (want, neighbour)) in gaps.iter().zip(exact) {
        assert!(
            (gap.distance - want).abs() < 1e-12,
            "{:?}: {} vs {want}",
            gap.between,
            gap.distance
        );
        assert_eq!(gap.between[1], neighbour, "neighbour of {}", gap.between[0]);
    }
    let min = region.min_gap().expect("obstacles");
    assert!(
        (min.distance - 0.2).abs() < 1e-12,
        "min gap {}",
        min.distance
    );
}

/// The error message of an invalid region, checked to contain every fragment.
fn expect_error(outer: Shape, obstacles: Vec<Shape>, fragments: &[&str]) -> GeometryError {
    let err = Region::new(outer, obstacles).expect_err("invalid region accepted");
    let message = err.to_string();
    for fragment in fragments {
        assert!(
            message.contains(fragment),
            "message {message:?} lacks {fragment:?}"
        );
    }
    err
}

fn fourier(terms: &[(i32, f64, f64)]) -> Shape {
    let terms: Vec<FourierTerm> = terms
        .iter()
        .map(|&(k, re, im)| FourierTerm { k, c: c(re, im) })
        .collect();
    Fourier::new(&terms).unwrap().into()
}

#[test]
fn self_intersecting_curves_are_rejected() {
    // e^{it} + 0.8 e^{−2it}: a three-looped curve.
    let looped = fourier(&[(1, 0.3, 0.0), (-2, 0.24, 0.0)]);
    let err = expect_error(
        circle(0.0, 0.0, 2.0),
        vec![looped],
        &[
            "obstacles[0] (fourier) intersects itself near (",
            "simple closed curve",
        ],
    );
    assert!(
        matches!(err, GeometryError::SelfIntersection { .. }),
        "{err:?}"
    );
    // A figure eight as the outer boundary: cos t + (i/2) sin 2t.
    let eight = fourier(&[
        (1, 0.5, 0.0),
        (-1, 0.5, 0.0),
        (2, 0.25, 0.0),
        (-2, -0.25, 0.0),
    ]);
    let err = expect_error(
        eight,
        vec![],
        &["the outer boundary (fourier) intersects itself"],
    );
    let GeometryError::SelfIntersection { point, .. } = err else {
        panic!("{err:?}")
    };
    assert!(
        point.norm() < 1e-3,
        "figure eight crosses at 0, reported {point}"
    );
}

#[test]
fn degenerate_and_non_finite_curves_are_rejected() {
    // The deltoid e^{it} + ½e^{−2it} has cusps (γ′ = 0) at t = 0, 2π/3, 4π/3.
    let deltoid = fourier(&[(1, 1.0, 0.0), (-2, 0.5, 0.0)]);
    let err = expect_error(
        deltoid,
        vec![],
        &["degenerate parametrisation", "at t = 0.000000"],
    );
    assert!(
        matches!(err, GeometryError::DegenerateDerivative { .. }),
        "{err:?}"
    );
    let huge = fourier(&[(1, 1e308, 0.0), (2, 1e308, 0.0)]);
    let err = expect_error(
        circle(0.0, 0.0, 1.0),
        vec![huge],
        &[
            "obstacles[0] (fourier)",
            "absurd scale",
            "more than 1e12 from the origin",
        ],
    );
    assert!(matches!(err, GeometryError::AbsurdScale { .. }), "{err:?}");
    let tiny = circle(0.0, 0.0, 1e-9);
    expect_error(
        circle(0.0, 0.0, 1.0),
        vec![tiny],
        &["obstacles[0] (circle) is too small"],
    );
}

#[test]
fn misplaced_obstacles_are_rejected() {
    let outer = || -> Shape { Ellipse::new(c(0.0, 0.0), [2.0, 1.0], 0.0).unwrap().into() };
    let err = expect_error(
        outer(),
        vec![circle(0.0, 0.0, 0.3), circle(1.9, 0.0, 0.3)],
        &["obstacles[1] (circle) crosses the outer boundary near (1.9"],
    );
    assert!(matches!(err, GeometryError::CrossesOuter { .. }), "{err:?}");
    let err = expect_error(
        outer(),
        vec![circle(5.0, 0.0, 0.3)],
        &["obstacles[0] (circle) lies outside the outer boundary (ellipse): its point (5.3"],
    );
    assert!(matches!(err, GeometryError::OutsideOuter { .. }), "{err:?}");
    let err = expect_error(
        outer(),
        vec![
            circle(-1.0, 0.0, 0.3),
            circle(0.5, 0.0, 0.4),
            circle(0.7, 0.1, 0.3),
        ],
        &["obstacles[1] (circle) and obstacles[2] (circle) overlap"],
    );
    assert!(
        matches!(err, GeometryError::ObstaclesOverlap { .. }),
        "{err:?}"
    );
    let err = expect_error(
        outer(),
        vec![circle(0.5, 0.0, 0.1), circle(0.5, 0.0, 0.4)],
        &["obstacles[0] (circle) lies inside obstacles[1] (circle)"],
    );
    assert!(
        matches!(err, GeometryError::NestedObstacles { .. }),
        "{err:?}"
    );
}

#[test]
fn touching_boundaries_are_rejected_with_the_gap() {
    let outer = || circle(0.0, 0.0, 2.0);
    // Two circles 1e-8 apart.
    let err = expect_error(
        outer(),
        vec![circle(-0.5, 0.0, 0.5), circle(0.5 + 1e-8, 0.0, 0.5)],
        &[
            "obstacles[0] (circle) and obstacles[1] (circle) touch: the gap between them is 1.000e-8",
        ],
    );
    let GeometryError::TooClose { gap, points, .. } = err else {
        panic!("{err:?}")
    };
    assert!((gap - 1e-8).abs() < 1e-15, "gap {gap:e}");
    assert!(
        (points[0] - c(0.0, 0.0)).norm() < 1e-6,
        "touching point {}",
        points[0]
    );
    // An obstacle 1e-9 inside the outer circle.
    let err = expect_error(
        outer(),
        vec![circle(1.5 - 1e-9, 0.0, 0.5)],
        &[
            "obstacles[0] (circle) and the outer boundary (circle) touch",
            "1.000e-9",
        ],
    );
    assert!(matches!(err, GeometryError::TooClose { .. }), "{err:?}");
    // Clear gaps are fine, down to 1e-4 of the diameter.
    Region::new(
        outer(),
        vec![circle(-0.5, 0.0, 0.5), circle(0.5 + 4e-4, 0.0, 0.5)],
    )
    .unwrap();
}

#[test]
fn distances_are_global_minima_against_brute_force() {
    for region in [paper_like(), hard_shapes()] {
        check_distances_brute_force(&region);
    }
}

fn check_distances_brute_force(region: &Region) {
    let n = 200_000;
    for role in region.roles() {
        let curve = region.boundary(role);
        let dense: Vec<C64> = (0..n)
            .map(|j| curve.point(j as f64 * TAU / n as f64))
            .collect();
        let spacing = dense
            .windows(2)
            .map(|w| (w[1] - w[0]).norm())
            .fold(0.0, f64::max);
        let bbox = region.boundary_box(role).expanded(0.2);
        for k in 0..60 {
            // A deterministic scatter over the box (golden-ratio sequence).
            let (u, v) = (
                (k as f64 * 0.618_034) % 1.0,
                (k as f64 * 0.754_878 + 0.1) % 1.0,
            );
            let z = bbox.min + C64::new(u * bbox.size().re, v * bbox.size().im);
            let brute = dense
                .iter()
                .map(|p| (p - z).norm())
                .fold(f64::INFINITY, f64::min);
            let got = region.distance(role, z);
            // The dense samples miss the nearest point by at most s = spacing/2 along the curve,
            // which costs about s²(1/d + κ)/2 in distance (κ ≤ 100 for these shapes).
            let slack = spacing * spacing / 8.0 * (1.0 / brute.max(spacing) + 100.0) + 1e-14;
            assert!(
                got <= brute + 1e-15 && brute - got < slack,
                "{role} at {z}: distance {got} vs brute force {brute}"
            );
        }
    }
}

#[test]
fn a_region_without_obstacles() {
    let region = Region::new(circle(1.0, 2.0, 0.5), vec![]).unwrap();
    assert!(region.gaps().is_empty() && region.min_gap().is_none());
    let z = region.default_center();
    assert!(
        (z - c(1.0, 2.0)).norm() < 1e-6,
        "default centre of a disk at {z}"
    );
    assert!(
        (region.diameter() - 2.0_f64.sqrt()).abs() < 1e-6,
        "diameter {}",
        region.diameter()
    );
}

#[test]
fn interior_point_of_a_thin_tilted_ellipse() {
    let thin = Ellipse::new(c(0.2, 0.1), [0.5, 0.003], 0.7).unwrap();
    let region = Region::new(circle(0.0, 0.0, 2.0), vec![thin.into()]).unwrap();
    let z = region.interior_point(0);
    let role = BoundaryRole::Obstacle(0);
    assert_eq!(
        region.locate(z),
        Location::Outside(role),
        "interior point {z}"
    );
    let depth = region.distance(role, z);
    assert!(
        depth > 0.0029,
        "interior point {z} only {depth:e} deep (semi-minor axis 0.003)"
    );
}
