//! The critical-point check: passes on benign worlds, fails for a small k on crafted worlds, and
//! `choose_exponent` picks the smallest passing k.

use conav::C64;
use conav::navigation::{
    CriticalPointParams, CriticalPointReport, NavigationFunction, check_critical_points,
    choose_exponent,
};
use conav::transform::{Disk, SphereWorld};

fn world(disks: &[(f64, f64, f64)]) -> SphereWorld {
    SphereWorld {
        obstacles: disks
            .iter()
            .map(|&(x, y, r)| Disk {
                center: C64::new(x, y),
                radius: r,
            })
            .collect(),
    }
}

fn three_disks() -> SphereWorld {
    world(&[(0.5, 0.0, 0.2), (-0.4, 0.3, 0.15), (-0.1, -0.55, 0.2)])
}

/// Two disks symmetric about the real axis, goal near the outer circle on the right: small k
/// leaves a spurious minimum on the left of the axis.
fn two_disks() -> SphereWorld {
    world(&[(0.0, 0.5, 0.3), (0.0, -0.5, 0.3)])
}

/// Four disks of radii 0.11–0.26 (like the letter-C sphere world of MATH-NOTES).
fn four_disks() -> SphereWorld {
    world(&[
        (-0.35, 0.35, 0.26),
        (0.3, 0.45, 0.15),
        (0.35, -0.35, 0.2),
        (-0.3, -0.45, 0.11),
    ])
}

fn check(w: &SphereWorld, goal: C64, k: u32) -> CriticalPointReport {
    let nav = NavigationFunction::new(w, goal, k).unwrap();
    check_critical_points(&nav, &CriticalPointParams::default())
}

fn summary(r: &CriticalPointReport) -> String {
    format!(
        "k={} ok={} minima={} saddles={} maxima={} degenerate={} morse={} descent={:?} spurious={:?}",
        r.exponent,
        r.ok,
        r.minima.len(),
        r.saddles.len(),
        r.maxima.len(),
        r.degenerate.len(),
        r.morse_consistent,
        r.descent,
        r.spurious_minima()
            .map(|p| (p.w, p.phi))
            .collect::<Vec<_>>()
    )
}

fn assert_passes(w: &SphereWorld, goal: C64, k: u32) {
    let r = check(w, goal, k);
    let m = w.obstacles.len();
    assert!(r.ok, "expected a pass: {}", summary(&r));
    assert_eq!(r.minima.len(), 1, "{}", summary(&r));
    assert!(
        (r.minima[0].w - goal).norm() < 1e-12,
        "minimum not at goal: {}",
        summary(&r)
    );
    assert_eq!(
        r.saddles.len(),
        m,
        "expected one saddle per obstacle: {}",
        summary(&r)
    );
    assert!(
        r.maxima.is_empty() && r.degenerate.is_empty(),
        "{}",
        summary(&r)
    );
    assert_eq!(
        r.descent.to_goal + r.descent.to_saddle,
        r.descent.starts,
        "{}",
        summary(&r)
    );
}

#[test]
fn benign_worlds_pass_with_k6() {
    assert_passes(&three_disks(), C64::new(0.1, 0.4), 6);
    assert_passes(&two_disks(), C64::new(0.9, 0.0), 6);
    assert_passes(&four_disks(), C64::new(0.6, 0.0), 6);
    assert_passes(&world(&[(0.0, 0.0, 0.5)]), C64::new(0.75, 0.0), 6);
}

#[test]
fn small_k_fails_on_crafted_worlds() {
    for (w, goal, k_bad) in [
        (two_disks(), C64::new(0.9, 0.0), 2),
        (four_disks(), C64::new(0.6, 0.0), 4),
        (three_disks(), C64::new(0.1, 0.4), 1),
    ] {
        let r = check(&w, goal, k_bad);
        assert!(!r.ok, "expected a failure: {}", summary(&r));
        let spurious: Vec<_> = r.spurious_minima().collect();
        assert!(
            !spurious.is_empty(),
            "failure without a spurious minimum: {}",
            summary(&r)
        );
        assert!(r.descent.to_spurious_minimum > 0, "{}", summary(&r));
        // The spurious minimum is a genuine one: positive-definite Hessian, zero gradient.
        let nav = NavigationFunction::new(&w, goal, k_bad).unwrap();
        for p in spurious {
            let g = nav.eval(p.w).grad.norm();
            assert!(
                p.eigenvalues[0] > 0.0 && g < 1e-12,
                "spurious minimum {p:?} has |grad| {g:.2e}"
            );
        }
        // The Morse relation still holds: each spurious minimum comes with an extra saddle.
        assert!(r.morse_consistent, "{}", summary(&r));
    }
}

#[test]
fn four_disks_off_centre_goal_needs_more_than_k6() {
    // With the goal low between the disks even k = 6 leaves a (shallow) spurious minimum.
    let goal = C64::new(-0.1, -0.7);
    let r6 = check(&four_disks(), goal, 6);
    assert!(!r6.ok, "{}", summary(&r6));
    assert_passes(&four_disks(), goal, 10);
}

#[test]
fn choose_exponent_picks_the_smallest_passing_k() {
    let cp = CriticalPointParams::default();
    let choice = choose_exponent(&two_disks(), C64::new(0.9, 0.0), &[6, 1, 2, 3, 4], &cp).unwrap();
    let tried: Vec<_> = choice.reports.iter().map(|r| (r.exponent, r.ok)).collect();
    assert_eq!(choice.exponent, Some(3), "tried {tried:?}");
    assert_eq!(
        tried,
        vec![(1, false), (2, false), (3, true)],
        "tried {tried:?}"
    );

    let choice = choose_exponent(&four_disks(), C64::new(-0.1, -0.7), &[4, 6], &cp).unwrap();
    assert_eq!(
        choice.exponent,
        None,
        "{:?}",
        choice.reports.iter().map(summary).collect::<Vec<_>>()
    );
    assert_eq!(choice.reports.len(), 2);
}
