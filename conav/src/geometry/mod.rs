//! Closed curves with exact derivatives, and the workspace regions they bound.
//!
//! A curve is a 2π-periodic map γ(t) with γ′(t) ≠ 0. Shapes are given in either orientation;
//! [`Oriented`] fixes the orientation the numerics need (outer boundary counter-clockwise,
//! obstacles clockwise, so that the workspace lies on the left).

use crate::C64;

/// A smooth closed curve γ: [0, 2π) → ℂ with exact first and second derivatives.
pub trait Curve: Send + Sync + std::fmt::Debug {
    /// γ(t).
    fn point(&self, t: f64) -> C64;
    /// γ′(t).
    fn deriv(&self, t: f64) -> C64;
    /// γ″(t).
    fn deriv2(&self, t: f64) -> C64;
}
