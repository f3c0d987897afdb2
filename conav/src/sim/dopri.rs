//! One step of the Dormand–Prince 5(4) embedded Runge–Kutta pair, with its error estimate.
//!
//! Seven stages, first-same-as-last: the last stage is f at the new point, reused as the first
//! stage of the next step. The 5th-order solution is propagated (local extrapolation); the
//! difference to the embedded 4th-order solution, scaled component-wise by atol + rtol·|y|, gives
//! the RMS error norm that the driver compares with 1.
//! Reference: J. R. Dormand, P. J. Prince, "A family of embedded Runge–Kutta formulae",
//! J. Comput. Appl. Math. 6 (1980); Hairer, Nørsett, Wanner, *Solving ODEs I*, §II.4–5.

use crate::C64;

const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
// 5th-order weights (= the last row of A: first same as last).
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Error weights b − b̂ (5th minus embedded 4th order).
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// Order of the embedded error estimate plus one: the step-size exponent is 1/5.
pub const ERROR_EXPONENT: f64 = 1.0 / 5.0;

/// Relative and absolute tolerances of the error norm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    pub rtol: f64,
    pub atol: f64,
    /// The first component is measured from this point (the goal) in the relative part:
    /// scale atol + rtol·|y₀ − origin|. Error control then does not depend on where the
    /// coordinate origin is, and tightens as the robot nears the goal (with the origin at 0, a
    /// robot 10 m from it had a tolerance of 1e-5 m and stagnated at the step-size stability
    /// limit 5e-6 m short of a 1e-6 m goal tolerance).
    pub origin: C64,
}

/// A trial step: the new state, f there (FSAL), the caller's data from that evaluation, and the
/// scaled error norm (accept when ≤ 1).
#[derive(Clone, Copy, Debug)]
pub struct Trial<const N: usize, A> {
    pub y: [C64; N],
    pub f: [C64; N],
    pub aux: A,
    pub error: f64,
}

fn comb<const N: usize>(y: &[C64; N], h: f64, terms: &[(f64, &[C64; N])]) -> [C64; N] {
    let mut out = *y;
    for (i, o) in out.iter_mut().enumerate() {
        let mut s = C64::new(0.0, 0.0);
        for (c, k) in terms {
            s += *c * k[i];
        }
        *o += h * s;
    }
    out
}

/// One Dormand–Prince step of size `h` from `y` with `f0 = f(y)`.
///
/// `f` returns the derivative and caller data (for the last stage, at the new point), or an
/// error that aborts the step at the first failing stage (the caller rejects the step).
pub fn step<const N: usize, A, E>(
    f: &mut impl FnMut(&[C64; N]) -> Result<([C64; N], A), E>,
    y: &[C64; N],
    f0: &[C64; N],
    h: f64,
    tol: Tolerance,
) -> Result<Trial<N, A>, E> {
    let k1 = *f0;
    let (k2, _) = f(&comb(y, h, &[(A21, &k1)]))?;
    let (k3, _) = f(&comb(y, h, &[(A31, &k1), (A32, &k2)]))?;
    let (k4, _) = f(&comb(y, h, &[(A41, &k1), (A42, &k2), (A43, &k3)]))?;
    let (k5, _) = f(&comb(
        y,
        h,
        &[(A51, &k1), (A52, &k2), (A53, &k3), (A54, &k4)],
    ))?;
    let (k6, _) = f(&comb(
        y,
        h,
        &[(A61, &k1), (A62, &k2), (A63, &k3), (A64, &k4), (A65, &k5)],
    ))?;
    let y_new = comb(
        y,
        h,
        &[(B1, &k1), (B3, &k3), (B4, &k4), (B5, &k5), (B6, &k6)],
    );
    let (k7, aux) = f(&y_new)?;
    let mut sum = 0.0;
    for i in 0..N {
        let e = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
        let scale = |a: f64, b: f64| tol.atol + tol.rtol * a.abs().max(b.abs());
        let o = if i == 0 {
            tol.origin
        } else {
            C64::new(0.0, 0.0)
        };
        let (a, b) = (y[i] - o, y_new[i] - o);
        let (sr, si) = (scale(a.re, b.re), scale(a.im, b.im));
        sum += (e.re / sr).powi(2) + (e.im / si).powi(2);
    }
    Ok(Trial {
        y: y_new,
        f: k7,
        aux,
        error: (sum / (2 * N) as f64).sqrt(),
    })
}
