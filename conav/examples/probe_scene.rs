use conav::C64;
use conav::conformal::{ConformalMap, KoebeParams, Progress};
use conav::geometry::*;
use std::time::Instant;

fn main() {
    let outer =
        Shape::Ellipse(ellipse::Ellipse::new(C64::new(0.0, 0.0), [1.6, 1.35], 0.0).unwrap());
    let obs = vec![
        Shape::Ellipse(ellipse::Ellipse::new(C64::new(0.6, 0.35), [0.25, 0.12], 0.5).unwrap()),
        Shape::InvertedEllipse(
            inverted_ellipse::InvertedEllipse::new(C64::new(-0.6, 0.4), [0.3, 0.15], -0.4).unwrap(),
        ),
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
        Shape::LetterC(
            letter_c::LetterC::new(C64::new(-0.45, -0.55), 0.25, 0.06, 1.2, 0.3).unwrap(),
        ),
    ];
    let t = Instant::now();
    let region = Region::new(outer, obs).unwrap();
    println!("region {:.2} ms", t.elapsed().as_secs_f64() * 1e3);
    let curves: Vec<&dyn Curve> = region.boundaries().collect();
    println!("auto {:?}", conav::conformal::nodes::auto_nodes(&curves));
    for n in [256usize, 512, 1024, 2048] {
        let (z, _) = conav::conformal::nodes::sample(region.obstacle(3), n);
        println!(
            "C curve tail n={n}: {:.2e}",
            conav::conformal::nodes::spectral_tail(&z)
        );
        let params = KoebeParams {
            nodes: conav::conformal::NodeCount::PerBoundary(vec![256, 128, 512, 256, n]),
            ..KoebeParams::default()
        };
        let t = Instant::now();
        match ConformalMap::compute(&region, Some(C64::new(0.0, 0.0)), &params, &mut |_| {}) {
            Ok(map) => {
                let r = map.report();
                println!(
                    "  n={n}: {:.0} ms sweeps {} change {:.1e} circ {:.1e} res {:?}",
                    t.elapsed().as_secs_f64() * 1e3,
                    r.sweeps,
                    r.change(),
                    r.max_circularity(),
                    r.resolution
                );
            }
            Err(e) => println!("  n={n}: {e}"),
        }
    }
    let t = Instant::now();
    let mut obs_log = |p: Progress<'_>| {
        if let Progress::Sweep { sweep, change } = p {
            if sweep == 1 {
                println!("  build start")
            }
            let _ = change;
        }
    };
    match ConformalMap::compute(
        &region,
        Some(C64::new(0.0, 0.0)),
        &KoebeParams::default(),
        &mut obs_log,
    ) {
        Ok(map) => {
            let r = map.report();
            println!(
                "build {:.1} ms; nodes {:?}, sweeps {}, circ {:?}, resolution {:?}, refinements {}, c_spread {:.1e}",
                t.elapsed().as_secs_f64() * 1e3,
                r.nodes,
                r.sweeps,
                r.circularity,
                r.resolution,
                r.refinements,
                r.c_spread
            );
            for c in &r.circles {
                println!("  circle {:.6} r={:.6}", c.center, c.radius);
            }
        }
        Err(e) => println!("error: {e}"),
    }
}
#[allow(dead_code)]
fn dummy() {}
