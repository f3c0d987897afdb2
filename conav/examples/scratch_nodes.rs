use conav::C64;
use conav::conformal::{ConformalMap, KoebeParams, NodeCount};
use conav::scene::Scene;
use conav::transform::{BoundaryRole, Location};
fn main() {
    let scene = Scene::load("scenes/paper-fig2.toml").unwrap();
    let maps: Vec<ConformalMap> = [256usize, 512, 1024]
        .iter()
        .map(|&c| {
            let params = KoebeParams {
                nodes: NodeCount::PerBoundary(vec![256, 256, 256, 256, c]),
                ..Default::default()
            };
            ConformalMap::compute(
                &scene.region,
                Some(C64::new(0.0, 0.0)),
                &params,
                &mut |_| {},
            )
            .unwrap()
        })
        .collect();
    let cc = C64::new(0.0, -0.55);
    for k in 0..200 {
        let p = cc + C64::from_polar(0.3, 0.0314 * k as f64);
        let f = scene.region.nearest(BoundaryRole::Obstacle(3), p);
        let z = f.point + (p - f.point) * 0.01;
        if scene.region.locate(z) != Location::Inside {
            continue;
        }
        let vals: Vec<(C64, C64)> = maps
            .iter()
            .map(|m| (m.composed().eval(z).0, m.composed().eval_composed(z).0))
            .collect();
        let worst = vals.iter().map(|(a, b)| (a - b).norm()).fold(0.0, f64::max);
        if worst > 1e-8 {
            println!("k={k} z={z:.4} dist={:.2e}", (z - f.point).norm());
            for (i, (a, b)) in vals.iter().enumerate() {
                println!("   map{i}: compact {a:.10} composed {b:.10}");
            }
        }
    }
}
