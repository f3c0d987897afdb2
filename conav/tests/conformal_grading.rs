//! Graded node placement (`conformal::grading`): maps of reparametrised boundaries against
//! exact maps and against the equispaced map, and the automatic plan on the shipped scenes.

use conav::C64;
use conav::conformal::grading::{self, Graded, Reparametrisation};
use conav::conformal::nodes::{self, Grading, NodeCount};
use conav::conformal::{ComposedMap, Domain, KoebeParams};
use conav::geometry::{Circle, Curve, Direction, Oriented, rounded_polygon};
use conav::scene::Scene;

fn root() -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// A strong grading: τ′ between about 0.4 and 1.6.
fn strong_grading() -> Reparametrisation {
    Reparametrisation::from_coefficients(0.1, vec![0.3, 0.1], vec![0.2, -0.05]).expect("monotone")
}

fn fixed(n: usize) -> KoebeParams {
    KoebeParams {
        nodes: NodeCount::Fixed(n),
        ..KoebeParams::default()
    }
}

#[test]
fn graded_eccentric_annulus_is_exact() {
    // {|z| < 1, |z − 0.3| > 0.4} with z_c = λ, the Möbius map's zero in the domain... here
    // z_c = −0.5 as in conformal_koebe: T = B∘M (MATH-NOTES), both circles graded.
    let (c, r) = (0.3f64, 0.4f64);
    let s = 1.0 + c * c - r * r;
    let lambda = (s - (s * s - 4.0 * c * c).sqrt()) / (2.0 * c);
    let mobius = |z: C64| (z - lambda) / (1.0 - lambda * z);
    let zc = C64::new(-0.5, 0.0);
    let a = mobius(zc).re;
    let b = |w: C64| (w - a) / (1.0 - a * w);
    let outer = Circle::new(C64::new(0.0, 0.0), 1.0).unwrap();
    let hole = Oriented::new(
        Circle::new(C64::new(c, 0.0), r).unwrap(),
        Direction::Reversed,
    );
    let tau = strong_grading();
    let (g_outer, g_hole) = (
        Graded {
            curve: &outer,
            tau: &tau,
        },
        Graded {
            curve: &hole,
            tau: &tau,
        },
    );
    let domain = Domain {
        outer: &g_outer,
        obstacles: vec![&g_hole],
        obstacle_points: vec![C64::new(c, 0.0)],
        center: zc,
    };
    let map = ComposedMap::compute(&domain, &fixed(256), &mut |_| {}).expect("converges");
    let (mut err, mut err_d) = (0.0f64, 0.0f64);
    for k in 0..200 {
        let z = C64::from_polar(0.05 + 0.9 * ((k % 11) as f64 / 10.0), 0.7 + 0.1 * k as f64);
        if (z - c).norm() <= r + 0.02 {
            continue;
        }
        let (w, dw) = map.eval(z);
        let m = mobius(z);
        let dm = (1.0 - lambda * lambda) / ((1.0 - lambda * z) * (1.0 - lambda * z));
        let exact_d = (1.0 - a * a) / ((1.0 - a * m) * (1.0 - a * m)) * dm;
        err = err.max((w - b(m)).norm());
        err_d = err_d.max((dw - exact_d).norm() / exact_d.norm());
    }
    assert!(err < 1e-13, "T err {err:.2e} at n=256");
    assert!(err_d < 1e-12, "T′ rel err {err_d:.2e} at n=256");
}

#[test]
fn graded_rounded_polygon_gives_the_equispaced_map() {
    // An L-shaped room with rounded corners and a round pillar: the map on nodes graded by the
    // automatic density equals the map on equispaced nodes at the same count.
    let l_shape: Vec<C64> = [
        [0., 0.],
        [4., 0.],
        [4., 1.5],
        [1.5, 1.5],
        [1.5, 3.],
        [0., 3.],
    ]
    .iter()
    .map(|&[x, y]| C64::new(x, y))
    .collect();
    let outer = rounded_polygon(&l_shape, 0.15).unwrap();
    let pillar = Oriented::new(
        Circle::new(C64::new(0.75, 0.75), 0.3).unwrap(),
        Direction::Reversed,
    );
    let n = 1024;
    let gaps = vec![f64::INFINITY; n];
    let bandwidth = n as f64 / grading::BANDWIDTH_DIVISOR;
    let rho = grading::density(&outer, n, &gaps, bandwidth, grading::EXPONENT);
    let tau = Reparametrisation::from_density(&rho, bandwidth).expect("monotone");
    assert!(
        tau.min_slope() < 0.7,
        "the density grades: min τ′ {:.2}",
        tau.min_slope()
    );
    let graded = Graded {
        curve: &outer,
        tau: &tau,
    };
    let center = C64::new(0.75, 2.2);
    let build = |curve: &dyn Curve| {
        let domain = Domain {
            outer: curve,
            obstacles: vec![&pillar],
            obstacle_points: vec![C64::new(0.75, 0.75)],
            center,
        };
        ComposedMap::compute(&domain, &fixed(n), &mut |_| {}).expect("converges")
    };
    let (plain, graded) = (build(&outer), build(&graded));
    let mut diff = 0.0f64;
    for k in 0..400 {
        let z = C64::new(
            0.1 + 3.8 * ((k * 37) % 100) as f64 / 100.0,
            0.1 + 2.8 * ((k * 61) % 100) as f64 / 100.0,
        );
        let inside = (z.re < 3.8 && z.im < 1.3) || (z.re < 1.3 && z.im < 2.8);
        if !inside || (z - C64::new(0.75, 0.75)).norm() < 0.4 {
            continue;
        }
        diff = diff.max((plain.eval(z).0 - graded.eval(z).0).norm());
    }
    assert!(
        diff < 1e-12,
        "graded vs equispaced T differ by {diff:.2e} at n={n}"
    );
}

#[test]
fn formula_scenes_keep_equispaced_nodes() {
    // The paper's scenes (formula curves) get exactly the equispaced node counts and no
    // grading, even when grading is on.
    for file in [
        "scenes/paper-fig1.toml",
        "scenes/paper-fig2.toml",
        "scenes/paper-fig4.toml",
        "scenes/twelve-ellipses.toml",
    ] {
        let scene = Scene::load(root().join(file)).unwrap();
        let curves: Vec<&dyn Curve> = scene.region.boundaries().collect();
        let off = nodes::auto_plan_with(&curves, Grading::Off);
        let on = nodes::auto_plan_with(&curves, Grading::GRADED);
        assert_eq!(on.counts, off.counts, "{file}: counts");
        assert!(on.gradings.iter().all(Option::is_none), "{file}: graded");
    }
}

#[test]
#[ignore = "diagnostic: prints automatic node counts with and without grading"]
fn print_graded_counts() {
    for file in [
        "scenes/office/office.toml",
        "scenes/paper-fig2-polygons.toml",
    ] {
        let scene = Scene::load(root().join(file)).unwrap();
        let curves: Vec<&dyn Curve> = scene.region.boundaries().collect();
        let off = nodes::auto_plan_with(&curves, Grading::Off).counts;
        for divisor in [16.0, 32.0, 64.0, 128.0] {
            for exponent in [0.0, 0.25, 0.5, 1.0] {
                let on = nodes::auto_plan_with(&curves, Grading::Where { divisor, exponent });
                println!(
                    "{file}: equispaced {off:?}, divisor {divisor} exponent {exponent}: {:?}",
                    on.counts
                );
            }
        }
    }
}
