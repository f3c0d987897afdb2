//! The compact evaluator (one Cauchy sum over all boundary nodes) against exact maps and the
//! reference composition, on domains where T does not extend into the obstacles.

#[path = "support/regions.rs"]
mod regions;

use conav::C64;
use conav::conformal::{ConformalMap, KoebeParams};
use regions::{ExactMap, ExactRegion, holes};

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
    assert!(err_d < 1e-9, "compact T' rel err {err_d:.2e} (nodes {nodes:?})");
    assert!(diff < 1e-12, "compact vs composed {diff:.2e} (nodes {nodes:?})");
}
