//! T⁻¹: the sphere world back to the workspace, with (T⁻¹)′ = 1/T′.
//!
//! ```text
//! z₀ = Σ v_j η_j/(T_j − w) / Σ v_j/(T_j − w)          (Cauchy formula in the w-plane, see compact)
//! z_{k+1} = z_k − λ_k (T(z_k) − w)/T′(z_k)             (Newton, λ_k = 1, ½, ¼, … until |T − w| falls)
//! ```
//!
//! T is the compact evaluator, so the answer satisfies the forward map to its own rounding:
//! stop when |T(z) − w| ≤ tolerance, or — once a full step no longer reduces the residual, the
//! rounding floor of T — when the residual is below [`ACCEPT_FACTOR`] × tolerance. The answer
//! is then checked to lie in the closed workspace: certified for free by the Cauchy sum's
//! winding number more than a node spacing from the boundary
//! ([`super::cauchy::CERTIFY_SPACINGS`]), by exact point location nearer to it. Since T is
//! univalent on the workspace, a point of the workspace with T(z) = w is *the* preimage;
//! anything else is an error, never an answer.
//!
//! Accuracy: the error in z is about |T(z) − w|/|T′(z)| plus the error of T itself divided by
//! |T′|, so it grows where the map crushes the workspace (|T′| ≈ 1e-2 in a letter C's cavity).

use super::compact::CompactMap;
use crate::C64;
use crate::geometry::Region;
use crate::transform::{BoundaryRole, Location, SphereWorld};

/// Default target residual |T(z) − w|.
pub const DEFAULT_INVERSE_TOLERANCE: f64 = 1e-14;
/// Default cap on Newton steps (from a guess accurate to ~1e-12, one or two are needed).
pub const DEFAULT_INVERSE_ITERATIONS: usize = 12;
/// Points this far outside the sphere world (in w units) are still mapped (to the boundary);
/// beyond it they are errors. Why: the circles are fitted to ~1e-15 and callers pass points
/// computed in floating point.
pub const SPHERE_WORLD_TOL: f64 = 1e-12;
/// A residual that stopped falling is accepted below this multiple of the tolerance.
pub const ACCEPT_FACTOR: f64 = 100.0;
/// Step halvings tried before a Newton step counts as failed.
const MAX_HALVINGS: usize = 10;

/// Parameters of the inverse.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InverseParams {
    /// Target residual |T(z) − w|.
    pub tolerance: f64,
    /// Most Newton steps.
    pub max_iterations: usize,
}

impl Default for InverseParams {
    fn default() -> Self {
        InverseParams {
            tolerance: DEFAULT_INVERSE_TOLERANCE,
            max_iterations: DEFAULT_INVERSE_ITERATIONS,
        }
    }
}

/// T⁻¹(w) and its derivative.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InverseValue {
    /// z = T⁻¹(w), a point of the closed workspace.
    pub z: C64,
    /// (T⁻¹)′(w) = 1/T′(z).
    pub dz: C64,
    /// |T(z) − w| with the compact T.
    pub residual: f64,
    /// Newton steps taken.
    pub iterations: usize,
}

/// Failure of the inverse at a point.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum InverseError {
    #[error("point ({x}, {y}) is not a finite number", x = .point.re, y = .point.im)]
    NotFinite { point: C64 },
    #[error("point ({x}, {y}) is outside the sphere world: {side} by {excess:.3e}", x = .point.re, y = .point.im, side = describe(*.boundary))]
    OutsideSphereWorld {
        point: C64,
        boundary: BoundaryRole,
        /// How far beyond the boundary circle (w units).
        excess: f64,
    },
    #[error("the inverse map did not converge at ({x}, {y}): residual {residual:.3e} after {iterations} Newton steps", x = .point.re, y = .point.im)]
    NoConvergence {
        point: C64,
        iterations: usize,
        residual: f64,
    },
    #[error("the inverse map at ({x}, {y}) left the workspace (ended at ({zx}, {zy}), {side}); the map may be inaccurate there", x = .point.re, y = .point.im, zx = .z.re, zy = .z.im, side = describe_workspace(*.boundary))]
    LeftWorkspace {
        point: C64,
        z: C64,
        boundary: BoundaryRole,
    },
}

fn describe(b: BoundaryRole) -> String {
    match b {
        BoundaryRole::Outer => "beyond the unit circle".to_string(),
        BoundaryRole::Obstacle(i) => format!("inside the disk of obstacles[{i}]"),
    }
}

fn describe_workspace(b: BoundaryRole) -> String {
    match b {
        BoundaryRole::Outer => "beyond the outer boundary".to_string(),
        BoundaryRole::Obstacle(i) => format!("inside obstacles[{i}]"),
    }
}

/// Checks that w is in the closed sphere world (to [`SPHERE_WORLD_TOL`]).
pub fn check_sphere_world(world: &SphereWorld, w: C64) -> Result<(), InverseError> {
    if !(w.re.is_finite() && w.im.is_finite()) {
        return Err(InverseError::NotFinite { point: w });
    }
    for (boundary, clearance) in world.clearances(w) {
        if clearance < -SPHERE_WORLD_TOL {
            return Err(InverseError::OutsideSphereWorld {
                point: w,
                boundary,
                excess: -clearance,
            });
        }
    }
    Ok(())
}

/// T⁻¹(w) by Newton's method on the compact T from the w-plane Cauchy guess.
pub fn invert(
    compact: &CompactMap,
    world: &SphereWorld,
    region: &Region,
    w: C64,
    params: &InverseParams,
) -> Result<InverseValue, InverseError> {
    check_sphere_world(world, w)?;
    let no_convergence = |iterations, residual| InverseError::NoConvergence {
        point: w,
        iterations,
        residual,
    };
    let (mut z, _) = compact.guess_inverse(w);
    let mut at = compact.eval_located(z);
    let mut residual = (at.value - w).norm();
    let mut iterations = 0;
    while residual > params.tolerance {
        if iterations == params.max_iterations || !residual.is_finite() {
            return Err(no_convergence(iterations, residual));
        }
        iterations += 1;
        let step = (at.value - w) / at.deriv;
        if !(step.re.is_finite() && step.im.is_finite()) {
            return Err(no_convergence(iterations, residual));
        }
        // Near the rounding floor a full step is all that is worth trying.
        let halvings = if residual <= ACCEPT_FACTOR * params.tolerance {
            0
        } else {
            MAX_HALVINGS
        };
        let mut lambda = 1.0;
        let mut improved = false;
        for _ in 0..=halvings {
            let trial = z - lambda * step;
            let trial_at = compact.eval_located(trial);
            let trial_residual = (trial_at.value - w).norm();
            if trial_residual < residual {
                (z, at, residual, improved) = (trial, trial_at, trial_residual, true);
                break;
            }
            lambda *= 0.5;
        }
        if !improved {
            if residual <= ACCEPT_FACTOR * params.tolerance {
                break;
            }
            return Err(no_convergence(iterations, residual));
        }
    }
    if !at.certainly_inside()
        && let Location::Outside(boundary) = region.locate(z)
    {
        return Err(InverseError::LeftWorkspace {
            point: w,
            z,
            boundary,
        });
    }
    Ok(InverseValue {
        z,
        dz: at.deriv.inv(),
        residual,
        iterations,
    })
}
