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
        let p = nav.eval(x)?;
        Ok(ControlQuery {
            map: p.map,
            phi: p.phi,
            grad_w: p.grad_w,
            grad_z: p.grad_z,
            u: self.force(
                nav.goal_curvature(),
                (x - nav.goal()).norm(),
                p.phi,
                p.grad_z,
                v,
            ),
        })
    }
}
