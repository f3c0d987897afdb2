//! The exact crowding family Ω_L (T(z) = tanh z / tanh L): one chart's error against the exact
//! map as L grows (NAVIGATION-NOTES.md §1).

use conav::C64;
use conav::atlas::{stadium, stadium_map};
use conav::conformal::{ConformalMap, KoebeParams};
use conav::transform::Transformation;

/// Max |T − T_exact| and max |T′ − T′_exact| / |T′_exact| on the axis x ∈ [−(L−1), L−1] and
/// half-way to the walls.
fn errors(map: &ConformalMap, l: f64) -> (f64, f64) {
    let (mut e, mut d) = (0.0f64, 0.0f64);
    let n = 64;
    for j in 0..=n {
        let x = -(l - 1.0) + 2.0 * (l - 1.0) * j as f64 / n as f64;
        for y in [0.0, 0.35] {
            let z = C64::new(x, y);
            let v = map.eval(z).expect("inside");
            let (w, dw) = stadium_map(l, z);
            e = e.max((v.w - w).norm());
            d = d.max((v.dw - dw).norm() / dw.norm());
        }
    }
    (e, d)
}

#[test]
fn one_chart_on_the_crowding_family() {
    for l in [2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0] {
        let region = stadium(l).unwrap();
        let t0 = std::time::Instant::now();
        let built = ConformalMap::compute(
            &region,
            Some(C64::new(0.0, 0.0)),
            &KoebeParams::default(),
            &mut |_| {},
        );
        let map = built.unwrap_or_else(|e| panic!("L = {l}: {e}"));
        let (e, d) = errors(&map, l);
        let r = map.report();
        let far = stadium_map(l, C64::new(l - 1.0, 0.0)).1.norm();
        eprintln!(
            "L={l}: {:?}, {} sweeps, nodes {:?}, max |T − T_exact| {e:.2e}, max rel. T′ error {d:.2e}, |T′(L−1)| {far:.2e}, {:.2}s",
            r.termination,
            r.sweeps,
            r.nodes,
            t0.elapsed().as_secs_f64()
        );
        // T itself is exact to rounding for every L; T′ is exact to rounding in absolute
        // terms, so its relative error grows like ε/|T′| ∝ e^{2L} (the crowding).
        assert!(e < 1e-13, "L = {l}: |T − T_exact| = {e:.2e}");
        assert!(
            d * far < 1e-14,
            "L = {l}: relative T′ error {d:.2e} at |T′| = {far:.2e}"
        );
    }
}
