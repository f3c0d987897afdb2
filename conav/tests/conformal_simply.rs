//! Simply connected maps against closed forms: ellipse exterior and interior, polynomial images.

mod support;

use conav::C64;
use conav::conformal::nodes::sample;
use conav::conformal::simply::SimpleMap;
use conav::conformal::spectral::Spectral;
use conav::geometry::Curve;
use support::{ImageCircle, TestEllipse, Univalent};

fn ellipse_exterior_exact(z: C64, a: f64, b: f64) -> (C64, C64) {
    let c = (a * a - b * b).sqrt();
    let s = (z - c).sqrt() * (z + c).sqrt();
    ((z + s) / (a + b), (1.0 + z / s) / (a + b))
}

#[test]
fn ellipse_exterior_matches_closed_form() {
    let (a, b) = (2.0, 1.0);
    let curve = TestEllipse { a, b, sense: -1.0 };
    for n in [64, 128, 256] {
        let (eta, deta) = sample(&curve, n);
        let map =
            SimpleMap::exterior(&eta, &deta, C64::new(0.0, 0.0), &Spectral::new(n)).expect("solve");
        // Boundary correspondence: T(a cos t + i b sin t) = e^{it}.
        let mut err_bd: f64 = 0.0;
        for (j, w) in map.boundary_values().iter().enumerate() {
            let (exact, _) = ellipse_exterior_exact(eta[j], a, b);
            err_bd = err_bd.max((w - exact).norm());
        }
        let mut err: f64 = 0.0;
        let mut err_d: f64 = 0.0;
        for &d in &[1e-6, 1e-3, 0.05, 0.5, 3.0] {
            for k in 0..37 {
                let t = 0.17 * k as f64;
                let p = C64::new(a * t.cos(), b * t.sin());
                let normal = C64::new(b * t.cos(), a * t.sin())
                    .unscale(C64::new(b * t.cos(), a * t.sin()).norm());
                let z = p + d * normal;
                let (w, dw) = map.eval(z);
                let (we, dwe) = ellipse_exterior_exact(z, a, b);
                err = err.max((w - we).norm());
                err_d = err_d.max((dw - dwe).norm() / dwe.norm());
            }
        }
        let scale_err = (map.scale() - 2.0 / (a + b)).abs();
        println!(
            "n={n}: boundary {err_bd:.2e}, values {err:.2e}, derivs {err_d:.2e}, T'(inf) {scale_err:.2e}"
        );
        if n >= 128 {
            assert!(err_bd < 1e-13, "boundary err {err_bd:.2e} at n={n}");
            assert!(err < 1e-12, "value err {err:.2e} at n={n}");
            assert!(err_d < 1e-10, "derivative err {err_d:.2e} at n={n}");
            assert!(scale_err < 1e-13, "T'(inf) err {scale_err:.2e} at n={n}");
        }
    }
}

#[test]
fn ellipse_interior_derivative_at_center() {
    let curve = TestEllipse {
        a: 2.0,
        b: 1.0,
        sense: 1.0,
    };
    let n = 256;
    let (eta, deta) = sample(&curve, n);
    let map =
        SimpleMap::interior(&eta, &deta, C64::new(0.0, 0.0), &Spectral::new(n)).expect("solve");
    let err = (map.scale() - 0.825081524015791).abs();
    assert!(err < 1e-13, "T'(0) err {err:.2e}");
    let (w0, dw0) = map.eval(C64::new(0.0, 0.0));
    assert!(w0.norm() < 1e-14, "T(0) = {w0}");
    assert!(
        (dw0 - 0.825081524015791).norm() < 1e-12,
        "T'(0) by Cauchy = {dw0}"
    );
}

#[test]
fn polynomial_image_interior_is_inverse() {
    let phi = Univalent::Quadratic(C64::new(0.3, 0.1));
    let curve = ImageCircle {
        phi,
        center: C64::new(0.0, 0.0),
        radius: 1.0,
        sense: 1.0,
    };
    let n = 128;
    let (eta, deta) = sample(&curve, n);
    let map =
        SimpleMap::interior(&eta, &deta, C64::new(0.0, 0.0), &Spectral::new(n)).expect("solve");
    let mut err: f64 = 0.0;
    let mut err_d: f64 = 0.0;
    for k in 0..200 {
        let r = 1.0 - 10f64.powf(-(k % 7) as f64) * 0.999;
        let w = C64::from_polar(r, 0.31 * k as f64);
        let z = phi.f(w);
        let (t, dt) = map.eval(z);
        err = err.max((t - w).norm());
        err_d = err_d.max((dt - 1.0 / phi.df(w)).norm() * phi.df(w).norm());
    }
    assert!(err < 1e-13, "value err {err:.2e}");
    assert!(err_d < 1e-11, "derivative err {err_d:.2e}");
}

/// The Cassini oval |z² − 1| = A², z(t) = e^{it}·√(A² + e^{−2it}) (counter-clockwise for
/// sense +1), with exact maps: interior T = A z/√(z² + A⁴ − 1), exterior T = √(z−1)√(z+1)/A.
#[derive(Debug)]
struct Cassini {
    a: f64,
    sense: f64,
}

impl Curve for Cassini {
    fn point(&self, t: f64) -> C64 {
        let e = C64::from_polar(1.0, self.sense * t);
        e * (self.a * self.a + 1.0 / (e * e)).sqrt()
    }
    fn deriv(&self, t: f64) -> C64 {
        let e = C64::from_polar(1.0, self.sense * t);
        let s = (self.a * self.a + 1.0 / (e * e)).sqrt();
        C64::new(0.0, self.sense) * e * (s - 1.0 / (e * e * s))
    }
    fn deriv2(&self, t: f64) -> C64 {
        let h = 1e-5;
        (self.deriv(t + h) - self.deriv(t - h)) / (2.0 * h)
    }
}

#[test]
fn cassini_oval_interior_and_exterior() {
    let a = 1.2f64;
    let interior = |z: C64| {
        let s = (z * z + (a.powi(4) - 1.0)).sqrt();
        (a * z / s, a * (a.powi(4) - 1.0) / (s * s * s))
    };
    let exterior = |z: C64| {
        let s = (z - 1.0).sqrt() * (z + 1.0).sqrt();
        (s / a, z / (s * a))
    };
    // The waist of the oval crowds the interior map: 512 nodes resolve it to rounding.
    let n = 512;
    let sp = Spectral::new(n);
    let (eta, deta) = sample(&Cassini { a, sense: 1.0 }, n);
    let inside = SimpleMap::interior(&eta, &deta, C64::new(0.0, 0.0), &sp).expect("solve");
    let (eta_cw, deta_cw) = sample(&Cassini { a, sense: -1.0 }, n);
    let outside = SimpleMap::exterior(&eta_cw, &deta_cw, C64::new(0.0, 0.0), &sp).expect("solve");
    let (mut e_in, mut e_out, mut d_in, mut d_out) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for k in 0..120 {
        let t = 0.0523 * k as f64;
        let p = Cassini { a, sense: 1.0 }.point(t);
        let tangent = Cassini { a, sense: 1.0 }.deriv(t);
        let normal = C64::new(tangent.im, -tangent.re) / tangent.norm(); // outward
        for d in [1e-6, 1e-3, 0.1] {
            let (w, dw) = inside.eval(p - d * normal);
            let (we, dwe) = interior(p - d * normal);
            e_in = e_in.max((w - we).norm());
            d_in = d_in.max((dw - dwe).norm() / dwe.norm());
            let (w, dw) = outside.eval(p + d * normal);
            let (we, dwe) = exterior(p + d * normal);
            e_out = e_out.max((w - we).norm());
            d_out = d_out.max((dw - dwe).norm() / dwe.norm());
        }
    }
    assert!(
        e_in < 1e-12 && d_in < 1e-9,
        "interior: T err {e_in:.2e}, T' rel err {d_in:.2e}"
    );
    assert!(
        e_out < 1e-12 && d_out < 1e-9,
        "exterior: T err {e_out:.2e}, T' rel err {d_out:.2e}"
    );
}
