//! One evaluation of a feedback law: T(x), T′(x), ∇φ(T(x)) and the control input u.
//!
//! This is the hot path of every simulation: one map evaluation plus a few dozen flops.

use super::model::{Dynamic, Kinematic};
use crate::C64;
use crate::navigation::{PulledBack, PulledValue};
use crate::transform::{EvalError, MapValue, Transformation};

/// Everything a controller computes at one point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControlQuery {
    /// T(x) and T′(x).
    pub map: MapValue,
    /// φ(T(x)).
    pub phi: f64,
    /// ∇φ at T(x) (sphere world).
    pub grad_w: C64,
    /// ∇φ̃(x) = conj(T′(x)) ∇φ(T(x)) (workspace).
    pub grad_z: C64,
    /// 1 − φ̃(x): computed without cancellation by the normalised dynamic law (which divides
    /// by it and whose energy is its logarithm), `1.0 - phi` otherwise.
    pub complement: f64,
    /// The control input: the velocity ẋ (kinematic) or the force m ẍ (dynamic).
    pub u: C64,
}

impl Kinematic {
    /// The law at x: one evaluation of T.
    #[inline]
    pub fn query<T: Transformation + ?Sized>(
        &self,
        nav: &PulledBack<'_, T>,
        x: C64,
    ) -> Result<ControlQuery, EvalError> {
        Ok(self.from_pulled(nav, x, nav.eval(x)?))
    }

    /// The law at x from φ̃ already evaluated there (no map evaluation).
    #[inline]
    pub fn from_pulled<T: Transformation + ?Sized>(
        &self,
        nav: &PulledBack<'_, T>,
        x: C64,
        p: PulledValue,
    ) -> ControlQuery {
        let raw = -self.gain() * p.grad_z;
        let u = match self.speed_profile() {
            None => raw,
            Some(profile) => {
                let goal_rate = self.gain() * nav.goal_curvature();
                raw * profile.factor(raw.norm_sqr(), (x - nav.goal()).norm(), goal_rate)
            }
        };
        ControlQuery {
            map: p.map,
            phi: p.phi,
            grad_w: p.grad_w,
            grad_z: p.grad_z,
            complement: 1.0 - p.phi,
            u,
        }
    }
}

impl Dynamic {
    /// The force u at position x, velocity v (u = −K ∇φ̃(x) − λ v for the plain law, see
    /// [`Dynamic::force`]): one evaluation of T. The acceleration is u / m.
    #[inline]
    pub fn query<T: Transformation + ?Sized>(
        &self,
        nav: &PulledBack<'_, T>,
        x: C64,
        v: C64,
    ) -> Result<ControlQuery, EvalError> {
        let (p, complement) = match self.speed_profile() {
            None => {
                let p = nav.eval(x)?;
                (p, 1.0 - p.phi)
            }
            Some(_) => nav.eval_complement(x)?,
        };
        Ok(ControlQuery {
            map: p.map,
            phi: p.phi,
            grad_w: p.grad_w,
            grad_z: p.grad_z,
            complement,
            u: self.force(
                nav.goal_curvature(),
                (x - nav.goal()).norm(),
                complement,
                p.grad_z,
                v,
            ),
        })
    }
}
