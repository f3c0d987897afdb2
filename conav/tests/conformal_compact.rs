//! The compact evaluator (one Cauchy sum over all boundary nodes) against exact maps and the
//! reference composition, on domains where T does not extend into the obstacles.

#[path = "support/regions.rs"]
mod regions;

use conav::C64;
use conav::conformal::{AgreementParams, ConformalMap, KoebeParams, Resampling};
use regions::{ExactMap, ExactRegion, grid_holes, holes};

fn pole_sum(m: usize) -> ExactRegion {
    let eps = [
        C64::new(0.3, 0.1),
        C64::new(-0.2, 0.2),
        C64::new(0.25, 0.0),
        C64::new(0.1, -0.3),
        C64::new(-0.15, -0.1),
        C64::new(0.2, 0.2),
    ];
    let h = holes(m);
    ExactRegion::new(ExactMap::pole_sum(&h, &eps[..m]), h)
}

fn build(ex: &ExactRegion) -> ConformalMap {
    ConformalMap::compute(
        &ex.region,
        Some(ex.phi.center()),
        &KoebeParams::default(),
        &mut |_| {},
    )
    .expect("exact region maps")
}

#[test]
fn unequal_node_counts_on_a_domain_without_extension() {
    // Regression: the compact sum once used η′ without the spacing 2π/n_b, which is harmless
    // only when T extends holomorphically into every obstacle (as on w + a w² images).
    let ex = pole_sum(4);
    let map = build(&ex);
    let nodes = &map.report().nodes;
    assert!(
        nodes.iter().any(|&n| n != nodes[0]),
        "the test needs unequal node counts, got {nodes:?}"
    );
    let (mut err, mut err_d, mut diff) = (0.0f64, 0.0f64, 0.0f64);
    for w in ex.sample(300, &[1e-2, 1e-4, 1e-6, 1e-9], 50) {
        let z = ex.phi.f(w);
        let (t, dt) = map.composed().eval(z);
        let (tc, _) = map.composed().eval_composed(z);
        let exact_d = 1.0 / ex.phi.df(w);
        err = err.max((t - w).norm());
        err_d = err_d.max((dt - exact_d).norm() / exact_d.norm());
        diff = diff.max((t - tc).norm());
    }
    println!("nodes {nodes:?}: T err {err:.2e}, T' rel err {err_d:.2e}, vs composed {diff:.2e}");
    assert!(err < 1e-12, "compact T err {err:.2e} (nodes {nodes:?})");
    assert!(
        err_d < 1e-9,
        "compact T' rel err {err_d:.2e} (nodes {nodes:?})"
    );
    assert!(
        diff < 1e-12,
        "compact vs composed {diff:.2e} (nodes {nodes:?})"
    );
}

fn letter_c_scene() -> conav::geometry::Region {
    use conav::geometry::{Region, Shape, ellipse::Ellipse, letter_c::LetterC, polar};
    let outer = Shape::Ellipse(Ellipse::new(C64::new(0.0, 0.0), [1.6, 1.35], 0.0).unwrap());
    let obstacles = vec![
        Shape::Ellipse(Ellipse::new(C64::new(0.6, 0.35), [0.25, 0.12], 0.5).unwrap()),
        Shape::Polar(
            polar::Polar::new(
                C64::new(0.55, -0.45),
                &[
                    polar::RadiusTerm {
                        k: 0,
                        a: 0.2,
                        b: 0.0,
                    },
                    polar::RadiusTerm {
                        k: 5,
                        a: 0.03,
                        b: 0.0,
                    },
                ],
            )
            .unwrap(),
        ),
        Shape::LetterC(LetterC::new(C64::new(-0.45, -0.45), 0.35, 0.08, 1.0, 0.3).unwrap()),
    ];
    Region::new(outer, obstacles).expect("valid scene")
}

/// A denser sample than the build's own check, with more distances.
fn dense() -> AgreementParams {
    AgreementParams {
        interior: 1000,
        per_boundary: 64,
        distances: vec![1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-8],
    }
}

#[test]
fn compact_agrees_with_the_composition_everywhere() {
    let mut maps: Vec<(String, ConformalMap)> = vec![
        (
            "quadratic, 4 grid holes".into(),
            build(&ExactRegion::new(
                ExactMap::Quadratic(C64::new(0.2, 0.1)),
                grid_holes(4),
            )),
        ),
        ("pole sum, 4 holes".into(), build(&pole_sum(4))),
        ("pole sum, 6 holes".into(), build(&pole_sum(6))),
    ];
    let region = letter_c_scene();
    maps.push((
        "letter C scene".into(),
        ConformalMap::compute(
            &region,
            Some(C64::new(0.3, 0.6)),
            &KoebeParams::default(),
            &mut |_| {},
        )
        .expect("scene maps"),
    ));
    for (label, map) in &maps {
        let report = map.compact_report();
        let own = report
            .agreement
            .as_ref()
            .expect("a built map measures itself");
        let dense = map
            .compact_agreement(&dense())
            .expect("composition available");
        let kept: Vec<(usize, usize)> = report
            .boundaries
            .iter()
            .map(|b| (b.built, b.kept))
            .collect();
        println!(
            "{label}: nodes (built, kept) {kept:?}, fallback {}; own check {} points: T {:.2e}, T' {:.2e}; dense {} points: T {:.2e}, T' {:.2e}",
            report.fallback.is_some(),
            own.points(),
            own.value(),
            own.deriv(),
            dense.points(),
            dense.value(),
            dense.deriv()
        );
        for band in &dense.bands {
            assert!(band.points > 0, "{label}: empty band {:?}", band.band);
        }
        // What was checked is the quadtree evaluator (near nodes directly, the rest by series).
        let (forward, inverse) = map.composed().compact().cells();
        for cells in [forward, inverse] {
            let cells = cells.expect("a built map's compact sums have quadtrees");
            assert!(
                cells.leaf_count() > 16,
                "{label}: {} cells",
                cells.leaf_count()
            );
            assert!(cells.max_near_nodes() <= 64, "{label}");
        }
        assert!(
            own.value() < 1e-12,
            "{label}: own check T {:.2e}",
            own.value()
        );
        assert!(
            dense.value() < 1e-10,
            "{label}: dense T {:.2e} at {}",
            dense.value(),
            dense.worst_point
        );
        assert!(
            dense.deriv() < 1e-8,
            "{label}: dense T' rel {:.2e}",
            dense.deriv()
        );
        if let Some(f) = &report.fallback {
            assert!(
                f.value() > 1e-12 || f.deriv() > 1e-10,
                "{label}: fell back although the resampled sum agreed ({:.2e}, {:.2e})",
                f.value(),
                f.deriv()
            );
        }
    }
}

#[test]
fn resampling_drops_over_resolved_nodes_and_keeps_accuracy() {
    let ex = ExactRegion::new(ExactMap::Quadratic(C64::new(0.2, 0.1)), grid_holes(12));
    let map = build(&ex);
    let report = map.compact_report();
    assert!(report.fallback.is_none(), "no fallback expected");
    assert!(
        report.kept_nodes() < report.built_nodes(),
        "kept {} of {} nodes",
        report.kept_nodes(),
        report.built_nodes()
    );
    assert_eq!(map.composed().compact().len(), report.kept_nodes());
    let (mut err, mut err_d) = (0.0f64, 0.0f64);
    for w in ex.sample(400, &[1e-2, 1e-4, 1e-6, 1e-9], 40) {
        let (t, dt) = map.composed().eval(ex.phi.f(w));
        let exact_d = 1.0 / ex.phi.df(w);
        err = err.max((t - w).norm());
        err_d = err_d.max((dt - exact_d).norm() / exact_d.norm());
    }
    println!(
        "12 holes: kept {} of {} nodes, T err {err:.2e}, T' rel err {err_d:.2e}",
        report.kept_nodes(),
        report.built_nodes()
    );
    assert!(err < 1e-12, "resampled T err {err:.2e}");
    assert!(err_d < 1e-9, "resampled T' rel err {err_d:.2e}");

    // Resampling off keeps every node.
    let mut composed = map.composed().clone();
    let plan = composed.resample(Resampling::Off);
    assert!(plan.iter().all(|b| b.kept == b.built), "{plan:?}");
    assert!(composed.compact().strides().iter().all(|&s| s == 1));
}

#[test]
fn checked_eval_equals_unchecked_inside_and_errs_outside() {
    use conav::transform::{EvalError, Location, Transformation};
    let ex = pole_sum(4);
    let map = build(&ex);
    // Inside: the fast location path must give exactly the unchecked values.
    for w in ex.sample(300, &[1e-1, 1e-3, 1e-6], 30) {
        let z = ex.phi.f(w);
        let checked = map.eval(z).expect("inside");
        assert_eq!(checked, map.eval_unchecked(z), "at {z}");
    }
    // Outside, at every distance from 1e-1 down to 1e-7 beyond each boundary: errors.
    let mut count = 0;
    for (b, curve) in ex.region.boundaries().enumerate() {
        for &d in &[1e-1, 1e-2, 1e-3, 1e-5, 1e-7] {
            for k in 0..64 {
                let t = (k as f64 + 0.5) * std::f64::consts::TAU / 64.0;
                let tangent = curve.deriv(t);
                let z = curve.point(t) - C64::new(0.0, d) * tangent / tangent.norm();
                if !matches!(ex.region.locate(z), Location::Outside(_)) {
                    continue;
                }
                count += 1;
                assert!(
                    matches!(map.eval(z), Err(EvalError::OutsideWorkspace { .. })),
                    "boundary {b}, {d:.0e} outside at {z}: {:?}",
                    map.eval(z)
                );
            }
        }
    }
    assert!(count > 1000, "only {count} outside points");
}

#[test]
fn checked_eval_agrees_with_point_location_on_a_grid() {
    use conav::transform::{Location, Transformation};
    let ex = pole_sum(4);
    let scene = letter_c_scene();
    let c_map = ConformalMap::compute(
        &scene,
        Some(C64::new(0.3, 0.6)),
        &KoebeParams::default(),
        &mut |_| {},
    )
    .expect("scene maps");
    for (label, map) in [("pole sum", build(&ex)), ("letter C", c_map)] {
        let region = map.region().clone();
        let bbox = region.bounding_box();
        let (w, h) = (bbox.max.re - bbox.min.re, bbox.max.im - bbox.min.im);
        let (mut inside, mut outside) = (0, 0);
        let n = 160;
        for i in 0..=n {
            for j in 0..=n {
                let z = C64::new(
                    bbox.min.re - 0.05 * w + 1.1 * w * i as f64 / n as f64,
                    bbox.min.im - 0.05 * h + 1.1 * h * j as f64 / n as f64,
                );
                match region.locate(z) {
                    Location::Outside(_) => {
                        outside += 1;
                        assert!(
                            map.eval(z).is_err(),
                            "{label}: {z} is outside but evaluates"
                        );
                    }
                    _ => {
                        inside += 1;
                        assert_eq!(map.eval(z), Ok(map.eval_unchecked(z)), "{label}: at {z}");
                    }
                }
            }
        }
        println!(
            "{label}: {inside} grid points inside, {outside} outside: checked eval agrees with point location"
        );
    }
}

#[test]
fn self_measurement_reports_every_operation() {
    use conav::mission::timing;
    let ex = pole_sum(4);
    let map = build(&ex);
    let start = std::time::Instant::now();
    let t = timing::measure(&map, ex.phi.f(C64::new(0.1, -0.2)), 6).expect("measures");
    let seconds = start.elapsed().as_secs_f64();
    println!(
        "pole sum, 4 holes ({} compact nodes): eval {:.0} ns, checked eval {:.0} ns, query {:.0} ns, inverse {:.0} ns over {} points × {} passes, in {seconds:.3} s",
        map.composed().compact().len(),
        t.eval_ns,
        t.checked_eval_ns,
        t.query_ns,
        t.inverse_ns,
        t.points,
        t.passes
    );
    for (name, ns) in [
        ("eval", t.eval_ns),
        ("checked eval", t.checked_eval_ns),
        ("query", t.query_ns),
        ("inverse", t.inverse_ns),
    ] {
        assert!(ns.is_finite() && ns > 0.0, "{name}: {ns} ns");
    }
    assert_eq!(t.points, timing::DEFAULT_TIMING_POINTS);
    // A goal outside the workspace is an error, not a timing.
    assert!(timing::measure(&map, C64::new(10.0, 0.0), 6).is_err());
}
