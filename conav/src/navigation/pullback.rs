//! The navigation function pulled back to the workspace through a conformal map: φ̃ = φ ∘ T.
//!
//! ```text
//! φ̃(z) = φ(T(z)),   ∇φ̃(z) = J_T(z)ᵀ ∇φ(T(z)) = conj(T′(z)) · ∇φ(T(z))   (complex notation)
//! ```
//!
//! By Proposition 3 of the reference paper φ̃ is a navigation function on the workspace with the
//! same critical points (mapped by T⁻¹) and Morse indices. The goal x_d is a workspace point;
//! only T(x_d) is needed, so moving the goal costs one map evaluation and never rebuilds T.

use super::choice::{FunctionKind, SphereFunction};
use super::error::NavigationError;
use super::function::NavValue;
use crate::C64;
use crate::transform::{EvalError, Location, MapValue, Transformation};

/// φ̃ and its ingredients at one workspace point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PulledValue {
    /// T(z) and T′(z).
    pub map: MapValue,
    /// φ(T(z)) = φ̃(z).
    pub phi: f64,
    /// ∇φ at T(z) (sphere-world gradient).
    pub grad_w: C64,
    /// ∇φ̃(z) = conj(T′(z)) ∇φ(T(z)) (workspace gradient).
    pub grad_z: C64,
}

/// A navigation function on the sphere world of `map`, pulled back to the workspace.
///
/// Holds a reference to the map (solved once elsewhere) and the sphere-world function for the
/// current goal image T(x_d).
#[derive(Debug)]
pub struct PulledBack<'a, T: Transformation + ?Sized> {
    map: &'a T,
    nav: SphereFunction,
    goal: C64,
    goal_map: MapValue,
}

impl<T: Transformation + ?Sized> Clone for PulledBack<'_, T> {
    fn clone(&self) -> Self {
        PulledBack {
            map: self.map,
            nav: self.nav.clone(),
            goal: self.goal,
            goal_map: self.goal_map,
        }
    }
}

impl<'a, T: Transformation + ?Sized> PulledBack<'a, T> {
    /// φ ∘ T for the workspace goal `goal` and exponent `k`: one evaluation of T (at the goal).
    pub fn new(map: &'a T, goal: C64, k: u32) -> Result<Self, NavigationError> {
        Self::with_function(map, goal, FunctionKind::KoditschekRimon, k)
    }

    /// The navigation function of `kind` pulled back (`k` is used by Koditschek–Rimon only):
    /// one evaluation of T at the goal, plus the Green's function solve for the harmonic one.
    pub fn with_function(
        map: &'a T,
        goal: C64,
        kind: FunctionKind,
        k: u32,
    ) -> Result<Self, NavigationError> {
        let goal_map = eval_goal(map, goal)?;
        let nav = SphereFunction::new(kind, map.sphere_world(), goal_map.w, k)?;
        Ok(PulledBack {
            map,
            nav,
            goal,
            goal_map,
        })
    }

    /// Moves the goal: one evaluation of T at the new goal, nothing else is recomputed (for the
    /// harmonic function, one solve with the factored Green's-function system).
    /// On error the previous goal is kept.
    pub fn set_goal(&mut self, goal: C64) -> Result<(), NavigationError> {
        let goal_map = eval_goal(self.map, goal)?;
        self.nav.set_goal(goal_map.w)?;
        self.goal = goal;
        self.goal_map = goal_map;
        Ok(())
    }

    /// Changes the exponent k (no map evaluation).
    pub fn set_exponent(&mut self, k: u32) -> Result<(), NavigationError> {
        self.nav.set_exponent(k)
    }

    /// The map T.
    pub fn map(&self) -> &'a T {
        self.map
    }

    /// The sphere-world navigation function φ.
    pub fn sphere_function(&self) -> &SphereFunction {
        &self.nav
    }

    /// The workspace goal x_d.
    pub fn goal(&self) -> C64 {
        self.goal
    }

    /// T(x_d) and T′(x_d).
    pub fn goal_image(&self) -> MapValue {
        self.goal_map
    }

    /// The Hessian of φ̃ at the goal is this number times the identity: |T′(x_d)|² times the
    /// sphere-world one (2/β(T(x_d))^{1/k} for Koditschek–Rimon, 2e^{−2H(T(x_d))} for harmonic).
    /// Near the goal ∇φ̃(z) ≈ goal_curvature · (z − x_d).
    pub fn goal_curvature(&self) -> f64 {
        self.goal_map.dw.norm_sqr() * self.nav.goal_curvature()
    }

    /// φ̃(z), ∇φ̃(z) and the map values: one evaluation of T.
    #[inline]
    pub fn eval(&self, z: C64) -> Result<PulledValue, EvalError> {
        let map = self.map.eval(z)?;
        Ok(self.from_map_value(map))
    }

    /// φ̃ and ∇φ̃ from a map value already computed at z.
    #[inline]
    pub fn from_map_value(&self, map: MapValue) -> PulledValue {
        let NavValue { phi, grad } = self.nav.eval(map.w);
        PulledValue {
            map,
            phi,
            grad_w: grad,
            grad_z: map.dw.conj() * grad,
        }
    }

    /// [`Self::eval`] and 1 − φ̃(z) computed without cancellation (for laws that divide by it).
    #[inline]
    pub fn eval_complement(&self, z: C64) -> Result<(PulledValue, f64), EvalError> {
        let map = self.map.eval(z)?;
        let (NavValue { phi, grad }, complement) = self.nav.eval_complement(map.w);
        let value = PulledValue {
            map,
            phi,
            grad_w: grad,
            grad_z: map.dw.conj() * grad,
        };
        Ok((value, complement))
    }

    /// φ̃(z) alone.
    pub fn value(&self, z: C64) -> Result<f64, EvalError> {
        Ok(self.nav.value(self.map.eval(z)?.w))
    }
}

fn eval_goal<T: Transformation + ?Sized>(map: &T, goal: C64) -> Result<MapValue, NavigationError> {
    match map.locate(goal) {
        Location::Inside => Ok(map.eval(goal)?),
        location => Err(NavigationError::GoalNotInWorkspace { goal, location }),
    }
}
