//! The inverse map T⁻¹ against exact maps (T⁻¹ = φ on images of circle domains), round trips
//! near every boundary, the derivative, and the errors for points outside the sphere world.

#[path = "support/regions.rs"]
mod regions;

use conav::C64;
use conav::conformal::{ConformalMap, InverseError, InverseParams, KoebeParams};
use conav::geometry::{Region, Shape, ellipse::Ellipse, letter_c::LetterC};
use conav::transform::{BoundaryRole, EvalError, Location, Transformation};
use regions::{ExactMap, ExactRegion, grid_holes, holes};

fn build(ex: &ExactRegion) -> ConformalMap {
    ConformalMap::compute(
        &ex.region,
        Some(ex.phi.center()),
        &KoebeParams::default(),
        &mut |_| {},
    )
    .expect("exact region maps")
}

fn exact_domains() -> Vec<(&'static str, ExactRegion)> {
    let h4 = holes(4);
    let eps = [
        C64::new(0.3, 0.1),
        C64::new(-0.2, 0.2),
        C64::new(0.25, 0.0),
        C64::new(0.1, -0.3),
    ];
    vec![
        (
            "quadratic, 4 holes",
            ExactRegion::new(ExactMap::Quadratic(C64::new(0.25, 0.1)), holes(4)),
        ),
        (
            "pole sum, 4 holes",
            ExactRegion::new(ExactMap::pole_sum(&h4, &eps), h4),
        ),
        (
            "quadratic, 12 holes",
            ExactRegion::new(ExactMap::Quadratic(C64::new(0.2, 0.1)), grid_holes(12)),
        ),
    ]
}

/// Points of the circle domain: random interior ones, ones at 1e-2 … 1e-9 from every circle
/// and ones exactly on the circles.
fn sphere_world_points(ex: &ExactRegion) -> Vec<C64> {
    let mut pts = ex.sample(300, &[1e-2, 1e-4, 1e-6, 1e-9, 0.0], 40);
    // On the circles exactly (to rounding): also through the pole side of φ's holes.
    for k in 0..16 {
        let e = C64::from_polar(1.0, 0.39 * k as f64);
        pts.push(e);
        for &(c, r) in &ex.holes {
            pts.push(c + r * e);
        }
    }
    pts
}

#[test]
fn inverse_matches_the_exact_map_up_to_the_circles() {
    for (label, ex) in exact_domains() {
        let map = build(&ex);
        let (mut err, mut err_d, mut worst) = (0.0f64, 0.0f64, C64::new(0.0, 0.0));
        let mut iterations = 0;
        let pts = sphere_world_points(&ex);
        for &w in &pts {
            let v = map
                .eval_inverse(w)
                .unwrap_or_else(|e| panic!("{label}: inverse at {w} failed: {e}"));
            let z = ex.phi.f(w);
            let dz = ex.phi.df(w);
            if (v.z - z).norm() > err {
                err = (v.z - z).norm();
                worst = w;
            }
            err_d = err_d.max((v.dz - dz).norm() / dz.norm());
            iterations = iterations.max(v.iterations);
        }
        println!(
            "{label}: {} points, z err {err:.2e} (worst at w = {worst:.4}), dz rel err {err_d:.2e}, at most {iterations} Newton steps",
            pts.len()
        );
        assert!(err < 1e-10, "{label}: T⁻¹ err {err:.2e} at w = {worst}");
        assert!(err_d < 1e-8, "{label}: (T⁻¹)′ rel err {err_d:.2e}");
    }
}

#[test]
fn round_trip_near_every_workspace_boundary() {
    for (label, ex) in exact_domains() {
        let map = build(&ex);
        let region = &ex.region;
        let (mut err, mut err_d, mut count) = (0.0f64, 0.0f64, 0);
        for (b, curve) in region.boundaries().enumerate() {
            for &d in &[1e-2, 1e-4, 1e-6] {
                for k in 0..50 {
                    let t = (k as f64 + 0.3) * std::f64::consts::TAU / 50.0;
                    let tangent = curve.deriv(t);
                    let z = curve.point(t) + C64::new(0.0, d) * tangent / tangent.norm();
                    assert_eq!(
                        region.locate(z),
                        Location::Inside,
                        "{label}: test point {z} at {d:.0e} from boundary {b}"
                    );
                    let fwd = map.eval(z).expect("inside");
                    let inv = map
                        .eval_inverse(fwd.w)
                        .unwrap_or_else(|e| panic!("{label}: inverse of T({z}) failed: {e}"));
                    err = err.max((inv.z - z).norm());
                    err_d = err_d.max((inv.dz * fwd.dw - 1.0).norm());
                    count += 1;
                }
            }
        }
        println!(
            "{label}: {count} round trips within 1e-2…1e-6 of the boundaries: err {err:.2e}, |dz·T′ − 1| {err_d:.2e}"
        );
        assert!(err < 1e-10, "{label}: round-trip err {err:.2e}");
        assert!(err_d < 1e-10, "{label}: |dz·T′ − 1| = {err_d:.2e}");
    }
}

/// A scene with a letter C, whose cavity the map crushes (|T′| small): the hard case for the
/// w-plane guess.
fn letter_c_scene() -> Region {
    let outer = Shape::Ellipse(Ellipse::new(C64::new(0.0, 0.0), [1.6, 1.35], 0.0).unwrap());
    let obstacles = vec![
        Shape::Ellipse(Ellipse::new(C64::new(0.6, 0.35), [0.25, 0.12], 0.5).unwrap()),
        Shape::LetterC(LetterC::new(C64::new(-0.45, -0.45), 0.35, 0.08, 1.0, 0.3).unwrap()),
    ];
    Region::new(outer, obstacles).expect("valid scene")
}

#[test]
fn round_trip_in_a_letter_c_scene() {
    let region = letter_c_scene();
    let map = ConformalMap::compute(
        &region,
        Some(C64::new(0.3, 0.6)),
        &KoebeParams::default(),
        &mut |_| {},
    )
    .expect("scene maps");
    let bbox = region.bounding_box();
    let mut pts = Vec::new();
    let mut k = 0u32;
    while pts.len() < 400 {
        k += 1;
        let (u, v) = (
            (f64::from(k) * 0.618_033_988_7).fract(),
            (f64::from(k) * 0.754_877_666_2).fract(),
        );
        let z = C64::new(
            bbox.min.re + u * (bbox.max.re - bbox.min.re),
            bbox.min.im + v * (bbox.max.im - bbox.min.im),
        );
        if region.locate(z) == Location::Inside {
            pts.push(z);
        }
    }
    // In the cavity of the C, and close to every boundary.
    for j in 0..40 {
        pts.push(
            C64::new(-0.45, -0.45)
                + C64::from_polar(0.2 * (j as f64 / 40.0), 0.3 + 0.05 * j as f64),
        );
    }
    for curve in region.boundaries() {
        for k in 0..100 {
            let t = (k as f64 + 0.5) * std::f64::consts::TAU / 100.0;
            let tangent = curve.deriv(t);
            pts.push(curve.point(t) + C64::new(0.0, 1e-6) * tangent / tangent.norm());
        }
    }
    let (mut err, mut min_deriv, mut worst) = (0.0f64, f64::INFINITY, C64::new(0.0, 0.0));
    for &z in &pts {
        let fwd = map.eval(z).expect("inside");
        min_deriv = min_deriv.min(fwd.dw.norm());
        let inv = map
            .eval_inverse(fwd.w)
            .unwrap_or_else(|e| panic!("inverse of T({z}) failed: {e}"));
        if (inv.z - z).norm() > err {
            err = (inv.z - z).norm();
            worst = z;
        }
    }
    println!(
        "letter C: {} round trips, err {err:.2e} (worst at {worst:.4}), min |T′| {min_deriv:.2e}",
        pts.len()
    );
    assert!(err < 1e-10, "letter C round-trip err {err:.2e} at {worst}");
}

#[test]
fn points_outside_the_sphere_world_are_errors() {
    let (_, ex) = exact_domains().swap_remove(0);
    let map = build(&ex);
    let outside = |w: C64| match map.eval_inverse(w) {
        Err(InverseError::OutsideSphereWorld {
            boundary, excess, ..
        }) => (boundary, excess),
        other => panic!("w = {w}: expected OutsideSphereWorld, got {other:?}"),
    };
    let (b, excess) = outside(C64::new(0.6, 0.8) * 1.01);
    assert_eq!(b, BoundaryRole::Outer);
    assert!((excess - 0.01).abs() < 1e-12, "excess {excess:.3e}");
    let msg = map
        .eval_inverse(C64::new(0.0, 1.5))
        .unwrap_err()
        .to_string();
    assert!(msg.contains("beyond the unit circle"), "{msg}");
    for (k, disk) in map.circles().iter().enumerate() {
        let (b, _) = outside(disk.center);
        assert_eq!(b, BoundaryRole::Obstacle(k), "centre of disk {k}");
        // Just inside the disk, beyond the tolerance.
        let (b, excess) = outside(disk.center + (disk.radius - 1e-9) * C64::new(0.0, 1.0));
        assert_eq!(b, BoundaryRole::Obstacle(k));
        assert!(excess > 5e-10 && excess < 2e-9, "excess {excess:.3e}");
        let msg = map.eval_inverse(disk.center).unwrap_err().to_string();
        assert!(msg.contains(&format!("obstacles[{k}]")), "{msg}");
    }
    for w in [C64::new(f64::NAN, 0.0), C64::new(0.0, f64::INFINITY)] {
        assert!(
            matches!(map.eval_inverse(w), Err(InverseError::NotFinite { .. })),
            "non-finite {w}"
        );
    }
    // On a circle (within rounding): mapped onto the workspace boundary.
    let disk = map.circles()[1];
    let w = disk.center + disk.radius * C64::from_polar(1.0, 2.0);
    let v = map.eval_inverse(w).expect("on the circle");
    let distance = ex.region.distance(BoundaryRole::Obstacle(1), v.z);
    assert!(
        distance < 1e-10,
        "T⁻¹ of a circle point is {distance:.2e} from the boundary"
    );
}

#[test]
fn no_convergence_is_an_error_with_the_residual() {
    let (_, ex) = exact_domains().swap_remove(0);
    let map = build(&ex);
    let params = InverseParams {
        tolerance: 1e-30,
        max_iterations: 0,
    };
    match map.eval_inverse_with(C64::new(0.1, 0.2), &params) {
        Err(
            e @ InverseError::NoConvergence {
                residual,
                iterations: 0,
                ..
            },
        ) => {
            assert!(
                residual > 0.0 && residual < 1e-10,
                "residual {residual:.2e}"
            );
            assert!(e.to_string().contains("did not converge"), "{e}");
        }
        other => panic!("expected NoConvergence, got {other:?}"),
    }
}

#[test]
fn batch_answers_equal_single_answers() {
    let (_, ex) = exact_domains().swap_remove(1);
    let map = build(&ex);
    let mut ws = sphere_world_points(&ex);
    ws.push(C64::new(2.0, 0.0));
    let batch = map.eval_inverse_batch(&ws);
    assert_eq!(batch.len(), ws.len());
    for (w, b) in ws.iter().zip(&batch) {
        assert_eq!(*b, map.eval_inverse(*w), "batch differs at {w}");
    }
    assert!(batch.last().unwrap().is_err(), "w = 2 must be an error");
    // Into the caller's memory: the same answers, over whatever the slots held.
    let mut out = vec![
        Err(InverseError::NotFinite {
            point: C64::new(0.0, 0.0)
        });
        ws.len()
    ];
    map.eval_inverse_into(&ws, &mut out);
    assert_eq!(out, batch);

    // The forward map likewise, at the preimages and at a point outside the workspace.
    let mut zs: Vec<C64> = batch
        .iter()
        .filter_map(|b| b.as_ref().ok())
        .map(|v| v.z)
        .collect();
    zs.push(C64::new(1e3, 0.0));
    let forward = map.eval_batch(&zs);
    let mut into = vec![
        Err(EvalError::NotFinite {
            point: C64::new(0.0, 0.0)
        });
        zs.len()
    ];
    map.eval_into(&zs, &mut into);
    assert_eq!(into, forward);
    for (z, f) in zs.iter().zip(&forward) {
        assert_eq!(*f, map.eval(*z), "forward batch differs at {z}");
    }
    assert!(
        forward.last().unwrap().is_err(),
        "z = 1000 must be an error"
    );
}
