use conav::conformal::{ConformalMap, KoebeParams, NodeCount};
use conav::scene::Scene;
use std::time::Instant;
fn main() {
    let scene = Scene::load("scenes/paper-fig2.toml").unwrap();
    for nodes in [
        NodeCount::Auto,
        NodeCount::PerBoundary(vec![256, 128, 256, 256, 512]),
    ] {
        let params = KoebeParams {
            nodes: nodes.clone(),
            ..Default::default()
        };
        let mut best = f64::INFINITY;
        for _ in 0..10 {
            let t = Instant::now();
            let m =
                ConformalMap::compute(&scene.region, scene.center, &params, &mut |_| {}).unwrap();
            best = best.min(t.elapsed().as_secs_f64());
            std::hint::black_box(m);
        }
        println!("{nodes:?}: best {:.1} ms", best * 1e3);
    }
    let t = Instant::now();
    for _ in 0..4 {
        std::hint::black_box(scene.region.interior_point(3));
    }
    println!(
        "interior_point x4: {:.1} ms",
        t.elapsed().as_secs_f64() * 1e3
    );
}
