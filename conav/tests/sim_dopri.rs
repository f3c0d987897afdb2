//! The Dormand–Prince step on y′ = λy with an exact solution: fifth-order global convergence and
//! a fifth-order local error estimate (4th-order embedded solution).

use conav::C64;
use conav::sim::dopri::{Tolerance, step};

fn integrate(lambda: C64, n: usize, t_end: f64) -> (C64, f64) {
    let h = t_end / n as f64;
    let mut f = |y: &[C64; 1]| -> Result<([C64; 1], ()), ()> { Ok(([lambda * y[0]], ())) };
    let tol = Tolerance {
        rtol: 0.0,
        atol: 1.0,
        origin: C64::new(0.0, 0.0),
    };
    let mut y = [C64::new(1.0, 0.0)];
    let mut fy = [lambda];
    let mut max_est = 0.0f64;
    for _ in 0..n {
        let trial = step(&mut f, &y, &fy, h, tol).unwrap();
        y = trial.y;
        fy = trial.f;
        max_est = max_est.max(trial.error);
    }
    (y[0], max_est)
}

#[test]
fn fifth_order_convergence() {
    let lambda = C64::new(-0.5, 2.0);
    let exact = (lambda * 2.0).exp();
    let mut last: Option<(f64, f64)> = None;
    for n in [8, 16, 32, 64, 128] {
        let (y, est) = integrate(lambda, n, 2.0);
        let err = (y - exact).norm();
        // f is linear so FSAL f equals λ·y exactly.
        if let Some((prev_err, prev_est)) = last {
            let order = (prev_err / err).log2();
            let est_order = (prev_est / est).log2();
            assert!(
                (4.7..5.6).contains(&order),
                "n={n}: error {err:.3e}, observed order {order:.2}"
            );
            // Local error estimate ∝ h⁵ (difference of the 5th- and embedded 4th-order solutions).
            assert!(
                (4.6..5.4).contains(&est_order),
                "n={n}: local estimate {est:.3e}, observed order {est_order:.2}"
            );
            println!(
                "n={n}: global error {err:.3e} (order {order:.2}), local estimate {est:.3e} (order {est_order:.2})"
            );
        }
        last = Some((err, est));
    }
}

#[test]
fn a_failing_stage_aborts_the_step() {
    let mut calls = 0;
    let mut f = |y: &[C64; 1]| -> Result<([C64; 1], ()), &'static str> {
        calls += 1;
        if y[0].re > 1.05 {
            Err("outside")
        } else {
            Ok(([C64::new(1.0, 0.0)], ()))
        }
    };
    let tol = Tolerance {
        rtol: 1e-6,
        atol: 1e-9,
        origin: C64::new(0.0, 0.0),
    };
    let r = step(
        &mut f,
        &[C64::new(1.0, 0.0)],
        &[C64::new(1.0, 0.0)],
        0.1,
        tol,
    );
    assert_eq!(r.err(), Some("outside"));
    // Stage 2 at y + h/5 = 1.02 passes, stage 3 at 1.03 passes, stage 4 at 1.08 fails.
    assert_eq!(calls, 3, "stages evaluated before the failure");
}
