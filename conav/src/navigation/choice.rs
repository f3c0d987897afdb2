//! The navigation function in use: Koditschek–Rimon or harmonic, behind one enum
//! ([`SphereFunction`]) that the pull-back, the controllers, the critical-point check, the
//! Lyapunov check, the figures and the summaries all go through, and the [`SphereField`] trait
//! the critical-point search needs.

use super::error::NavigationError;
use super::function::{NavJet, NavValue, NavigationFunction};
use super::harmonic::HarmonicFunction;
use crate::C64;
use crate::transform::{BoundaryRole, SphereWorld};

/// Which navigation function a scene asks for (`[navigation] function = …`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum FunctionKind {
    /// φ = γ/(γᵏ + β)^{1/k} (the reference paper's; the default).
    #[default]
    KoditschekRimon,
    /// φ_H = exp(−2g), g the Green's function with its pole at the goal (no parameter).
    Harmonic,
}

impl FunctionKind {
    /// The scene-file name: `"koditschek-rimon"` or `"harmonic"`.
    pub fn name(self) -> &'static str {
        match self {
            FunctionKind::KoditschekRimon => "koditschek-rimon",
            FunctionKind::Harmonic => "harmonic",
        }
    }

    /// The kind named `name` (see [`Self::name`]).
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "koditschek-rimon" => Some(FunctionKind::KoditschekRimon),
            "harmonic" => Some(FunctionKind::Harmonic),
            _ => None,
        }
    }
}

impl std::fmt::Display for FunctionKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// What the critical-point search needs of a sphere-world navigation function.
pub trait SphereField {
    /// φ and ∇φ.
    fn eval(&self, q: C64) -> NavValue;
    /// φ, ∇φ and the Hessian.
    fn jet(&self, q: C64) -> NavJet;
    /// The goal (the minimum).
    fn goal(&self) -> C64;
    /// The smallest signed clearance from a boundary, and that boundary.
    fn min_clearance(&self, q: C64) -> (BoundaryRole, f64);
    /// Number of obstacles M.
    fn obstacle_count(&self) -> usize;
    /// The Koditschek–Rimon exponent k, 0 for a function without one.
    fn exponent(&self) -> u32;
}

impl SphereField for NavigationFunction {
    fn eval(&self, q: C64) -> NavValue {
        NavigationFunction::eval(self, q)
    }
    fn jet(&self, q: C64) -> NavJet {
        NavigationFunction::jet(self, q)
    }
    fn goal(&self) -> C64 {
        NavigationFunction::goal(self)
    }
    fn min_clearance(&self, q: C64) -> (BoundaryRole, f64) {
        NavigationFunction::min_clearance(self, q)
    }
    fn obstacle_count(&self) -> usize {
        NavigationFunction::obstacle_count(self)
    }
    fn exponent(&self) -> u32 {
        NavigationFunction::exponent(self)
    }
}

impl SphereField for HarmonicFunction {
    fn eval(&self, q: C64) -> NavValue {
        HarmonicFunction::eval(self, q)
    }
    fn jet(&self, q: C64) -> NavJet {
        HarmonicFunction::jet(self, q)
    }
    fn goal(&self) -> C64 {
        HarmonicFunction::goal(self)
    }
    fn min_clearance(&self, q: C64) -> (BoundaryRole, f64) {
        HarmonicFunction::min_clearance(self, q)
    }
    fn obstacle_count(&self) -> usize {
        HarmonicFunction::obstacle_count(self)
    }
    fn exponent(&self) -> u32 {
        0
    }
}

/// The sphere-world navigation function in use.
#[derive(Clone, Debug)]
pub enum SphereFunction {
    KoditschekRimon(NavigationFunction),
    Harmonic(HarmonicFunction),
}

macro_rules! both {
    ($self:ident, $f:ident => $e:expr) => {
        match $self {
            SphereFunction::KoditschekRimon($f) => $e,
            SphereFunction::Harmonic($f) => $e,
        }
    };
}

impl SphereFunction {
    /// The function of `kind` on `world` for `goal`; `k` is used by Koditschek–Rimon only.
    pub fn new(
        kind: FunctionKind,
        world: &SphereWorld,
        goal: C64,
        k: u32,
    ) -> Result<Self, NavigationError> {
        Ok(match kind {
            FunctionKind::KoditschekRimon => {
                SphereFunction::KoditschekRimon(NavigationFunction::new(world, goal, k)?)
            }
            FunctionKind::Harmonic => SphereFunction::Harmonic(HarmonicFunction::new(world, goal)?),
        })
    }

    /// Which function this is.
    pub fn kind(&self) -> FunctionKind {
        match self {
            SphereFunction::KoditschekRimon(_) => FunctionKind::KoditschekRimon,
            SphereFunction::Harmonic(_) => FunctionKind::Harmonic,
        }
    }

    /// The harmonic function, if this is one.
    pub fn harmonic(&self) -> Option<&HarmonicFunction> {
        match self {
            SphereFunction::Harmonic(h) => Some(h),
            SphereFunction::KoditschekRimon(_) => None,
        }
    }

    /// The Koditschek–Rimon exponent k (`None` for the harmonic function).
    pub fn exponent(&self) -> Option<u32> {
        match self {
            SphereFunction::KoditschekRimon(f) => Some(f.exponent()),
            SphereFunction::Harmonic(_) => None,
        }
    }

    /// Moves the goal (a sphere-world point in the open free space).
    pub fn set_goal(&mut self, goal: C64) -> Result<(), NavigationError> {
        both!(self, f => f.set_goal(goal))
    }

    /// Changes the Koditschek–Rimon exponent (no effect on the harmonic function).
    pub fn set_exponent(&mut self, k: u32) -> Result<(), NavigationError> {
        match self {
            SphereFunction::KoditschekRimon(f) => f.set_exponent(k),
            SphereFunction::Harmonic(_) => Ok(()),
        }
    }

    /// The goal.
    pub fn goal(&self) -> C64 {
        both!(self, f => f.goal())
    }

    /// Number of obstacles M.
    pub fn obstacle_count(&self) -> usize {
        both!(self, f => f.obstacle_count())
    }

    /// The Hessian at the goal is this number times the identity.
    pub fn goal_curvature(&self) -> f64 {
        both!(self, f => f.goal_curvature())
    }

    /// The smallest signed clearance of `q` from a boundary, and that boundary.
    pub fn min_clearance(&self, q: C64) -> (BoundaryRole, f64) {
        both!(self, f => f.min_clearance(q))
    }

    /// φ(q) alone (1 on and outside the boundaries).
    pub fn value(&self, q: C64) -> f64 {
        both!(self, f => f.value(q))
    }

    /// φ(q) and ∇φ(q).
    #[inline]
    pub fn eval(&self, q: C64) -> NavValue {
        both!(self, f => f.eval(q))
    }

    /// φ, ∇φ and 1 − φ computed without cancellation (where φ is within ulps of 1).
    #[inline]
    pub fn eval_complement(&self, q: C64) -> (NavValue, f64) {
        both!(self, f => f.eval_complement(q))
    }

    /// φ, ∇φ and the Hessian.
    pub fn jet(&self, q: C64) -> NavJet {
        both!(self, f => f.jet(q))
    }
}

impl SphereField for SphereFunction {
    fn eval(&self, q: C64) -> NavValue {
        SphereFunction::eval(self, q)
    }
    fn jet(&self, q: C64) -> NavJet {
        SphereFunction::jet(self, q)
    }
    fn goal(&self) -> C64 {
        SphereFunction::goal(self)
    }
    fn min_clearance(&self, q: C64) -> (BoundaryRole, f64) {
        SphereFunction::min_clearance(self, q)
    }
    fn obstacle_count(&self) -> usize {
        SphereFunction::obstacle_count(self)
    }
    fn exponent(&self) -> u32 {
        SphereFunction::exponent(self).unwrap_or(0)
    }
}
