//! Orientation of closed curves: the signed area by the trapezoidal rule (spectrally accurate
//! for smooth periodic curves), and [`Oriented`], a curve traversed forwards or backwards.
//!
//! ```text
//! A = ½ ∮ (x dy − y dx) = ½ ∫₀^{2π} Im( conj(γ(t)) γ′(t) ) dt      A > 0: counter-clockwise
//! reversed: γ̃(t) = γ(2π − t),  γ̃′(t) = −γ′(2π − t),  γ̃″(t) = γ″(2π − t)
//! ```

use super::Curve;
use crate::C64;
use std::f64::consts::TAU;

/// The sense in which a closed curve is traversed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Orientation {
    /// Positive signed area: the enclosed region lies on the left.
    CounterClockwise,
    /// Negative signed area: the enclosed region lies on the right.
    Clockwise,
}

impl Orientation {
    /// The opposite orientation.
    pub fn reversed(self) -> Self {
        match self {
            Orientation::CounterClockwise => Orientation::Clockwise,
            Orientation::Clockwise => Orientation::CounterClockwise,
        }
    }
}

/// Default number of trapezoidal nodes for [`signed_area`]: exact to rounding for curves whose
/// Fourier content decays well below this frequency.
pub const AREA_NODES: usize = 4096;

/// The signed area enclosed by a closed curve, by the `n`-point trapezoidal rule
/// (positive for counter-clockwise curves). Use [`AREA_NODES`] unless the curve has
/// higher-frequency content.
pub fn signed_area(curve: &dyn Curve, n: usize) -> f64 {
    assert!(n >= 3, "signed_area needs at least 3 nodes, got {n}");
    let h = TAU / n as f64;
    // Centre on the first point so the sum does not cancel for curves far from the origin.
    let origin = curve.point(0.0);
    let sum: f64 = (0..n)
        .map(|j| {
            let t = j as f64 * h;
            ((curve.point(t) - origin).conj() * curve.deriv(t)).im
        })
        .sum();
    0.5 * h * sum
}

/// The orientation of a closed simple curve, from the sign of its signed area.
pub fn orientation(curve: &dyn Curve) -> Orientation {
    if signed_area(curve, AREA_NODES) >= 0.0 {
        Orientation::CounterClockwise
    } else {
        Orientation::Clockwise
    }
}

/// Whether a curve is traversed as given or backwards.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Direction {
    /// t ↦ γ(t).
    Forward,
    /// t ↦ γ(2π − t).
    Reversed,
}

/// A curve traversed forwards or backwards (t ↦ γ(2π − t)); the same point set.
#[derive(Clone, Debug, PartialEq)]
pub struct Oriented<C: Curve> {
    curve: C,
    direction: Direction,
}

impl<C: Curve> Oriented<C> {
    /// `curve` traversed in `direction`.
    pub fn new(curve: C, direction: Direction) -> Self {
        Self { curve, direction }
    }

    /// `curve`, reversed if needed so that it has `orientation` (decided by [`orientation`]).
    pub fn with_orientation(curve: C, orientation: Orientation) -> Self {
        let direction = if self::orientation(&curve) == orientation {
            Direction::Forward
        } else {
            Direction::Reversed
        };
        Self { curve, direction }
    }

    /// The underlying curve, in its own parametrisation.
    pub fn inner(&self) -> &C {
        &self.curve
    }

    /// Whether the underlying curve is reversed.
    pub fn direction(&self) -> Direction {
        self.direction
    }

    /// The underlying curve's parameter at parameter `t` of this one.
    pub fn inner_parameter(&self, t: f64) -> f64 {
        match self.direction {
            Direction::Forward => t,
            Direction::Reversed => TAU - t,
        }
    }
}

impl<C: Curve> Curve for Oriented<C> {
    fn point(&self, t: f64) -> C64 {
        self.curve.point(self.inner_parameter(t))
    }
    fn deriv(&self, t: f64) -> C64 {
        match self.direction {
            Direction::Forward => self.curve.deriv(t),
            Direction::Reversed => -self.curve.deriv(TAU - t),
        }
    }
    fn deriv2(&self, t: f64) -> C64 {
        self.curve.deriv2(self.inner_parameter(t))
    }
}
