//! The parts of the figures: legend texts, contour levels, Hermite densification, the NaN
//! policy of mapped trajectories, and the first-sweep recorder on synthetic progress.

use conav::C64;
use conav::conformal::Progress;
use conav::figures::*;
use conav::navigation::testing::IdentityMap;
use conav::scene::{RobotModel, RobotSpec, Scene};
use conav::sim::Sample;
use conav::transform::BoundaryRole;

fn robot(model: RobotModel) -> RobotSpec {
    RobotSpec {
        model,
        start: C64::new(1.0, -0.6),
        gain: 1.0,
        mass: 1.0,
        damping: 3.2,
        speed: None,
        unicycle: None,
    }
}

#[test]
fn robot_labels_name_model_parameters_and_start() {
    let k = robot(RobotModel::Kinematic);
    assert_eq!(robot_label(&k, true), "kinematic from (1, −0.6)");
    assert_eq!(robot_label(&k, false), "kinematic");
    let fast = RobotSpec {
        speed: Some(0.5),
        gain: 2.0,
        ..k
    };
    assert_eq!(robot_label(&fast, false), "kinematic, speed 0.5, K = 2");
    let d = robot(RobotModel::Dynamic);
    assert_eq!(robot_label(&d, false), "dynamic λ = 3.2");
    let heavy = RobotSpec { mass: 2.5, ..d };
    assert_eq!(
        robot_label(&heavy, true),
        "dynamic λ = 3.2, m = 2.5 from (1, −0.6)"
    );
    // A computed start (an atlas stage's hand-over point) is shown to three decimals.
    let handed_over = RobotSpec {
        start: C64::new(-4.15893167712214, -0.0000298),
        ..k
    };
    assert_eq!(
        robot_label(&handed_over, true),
        "kinematic from (−4.159, 0)"
    );
}

#[test]
fn levels_are_quadratic_then_close_to_one() {
    let levels = navigation_levels(10);
    assert_eq!(levels.len(), 9 + 2, "{levels:?}");
    assert!((levels[0] - 0.01).abs() < 1e-15 && (levels[8] - 0.81).abs() < 1e-15);
    assert_eq!(&levels[9..], &[0.95, 0.99]);
    assert!(
        levels.windows(2).all(|w| w[0] < w[1]),
        "increasing: {levels:?}"
    );
    // With many levels the quadratic ones reach past 0.95: only 0.99 is added.
    let dense = navigation_levels(40);
    assert_eq!(*dense.last().unwrap(), 0.99);
    assert!(dense.windows(2).all(|w| w[0] < w[1]));
}

#[test]
fn hermite_densification_follows_a_circle() {
    // Uniform motion on the unit circle, x = e^{it}, ẋ = i e^{it}, sampled every 0.5.
    let samples: Vec<Sample> = (0..=12)
        .map(|j| {
            let t = 0.5 * j as f64;
            let x = C64::from_polar(1.0, t);
            Sample {
                t,
                x,
                v: C64::new(0.0, 1.0) * x,
                phi: 0.0,
                lyapunov: 0.0,
            }
        })
        .collect();
    let dense = densify(&samples, 0.01);
    assert!(dense.len() > 500, "{} points", dense.len());
    assert_eq!(dense[0], samples[0].x);
    assert_eq!(*dense.last().unwrap(), samples[12].x);
    let err = dense
        .iter()
        .map(|z| (z.norm() - 1.0).abs())
        .fold(0.0, f64::max);
    // Cubic Hermite error h⁴/384 · |x⁗| with h = 0.5: 1.6e-4.
    assert!(err < 2e-4, "radial error {err:.2e}");
}

#[test]
fn mapped_trajectories_break_outside_the_workspace() {
    let map = IdentityMap::new(&[]);
    let points = [C64::new(0.2, 0.0), C64::new(1.5, 0.0), C64::new(-0.3, 0.1)];
    let image = mapped_trajectory(&map, &points);
    assert_eq!(image[0], points[0]);
    assert!(
        image[1].re.is_nan() && image[1].im.is_nan(),
        "{:?}",
        image[1]
    );
    assert_eq!(image[2], points[2]);
}

#[test]
fn the_recorder_keeps_the_last_build_of_sweep_one() {
    let boundaries = vec![vec![C64::new(1.0, 0.0); 8], vec![C64::new(0.1, 0.0); 8]];
    let mut rec = FirstSweep::new();
    let step = |sweep, mapped| Progress::Step {
        sweep,
        mapped,
        boundaries: &boundaries,
    };
    rec.observe(&step(1, BoundaryRole::Obstacle(0)));
    rec.observe(&step(1, BoundaryRole::Outer));
    rec.observe(&step(2, BoundaryRole::Obstacle(0)));
    rec.observe(&Progress::Sweep {
        sweep: 2,
        change: 1e-3,
    });
    assert_eq!(rec.steps().len(), 2);
    // A rebuild after a node refinement starts sweep 1 again.
    rec.observe(&step(1, BoundaryRole::Obstacle(0)));
    assert_eq!(rec.steps().len(), 1);
    assert_eq!(rec.steps()[0].mapped, BoundaryRole::Obstacle(0));

    let scene = Scene::from_toml_str(
        r#"
        [workspace]
        boundary = { shape = "circle", center = [0.0, 0.0], radius = 1.0 }
        [[obstacles]]
        shape = "circle"
        center = [0.4, 0.0]
        radius = 0.2
        "#,
        "test",
    )
    .unwrap();
    let err = FirstSweep::new()
        .figures(&scene.region, &SweepParams::default())
        .unwrap_err();
    assert!(matches!(err, FigureError::NoSweep), "{err}");
}
