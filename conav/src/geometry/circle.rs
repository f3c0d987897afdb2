//! Circle: γ(t) = center + radius·e^{it}, counter-clockwise.

use super::Curve;
use super::error::{ShapeError, check_point, check_positive};
use crate::C64;

/// The circle γ(t) = center + radius·e^{it}, traversed counter-clockwise.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Circle {
    center: C64,
    radius: f64,
}

impl Circle {
    /// A circle.
    ///
    /// * `center` — the centre, any finite point.
    /// * `radius` — the radius, finite and positive.
    pub fn new(center: C64, radius: f64) -> Result<Self, ShapeError> {
        Ok(Self {
            center: check_point("circle", "center", center)?,
            radius: check_positive("circle", "radius", radius)?,
        })
    }

    /// The centre.
    pub fn center(&self) -> C64 {
        self.center
    }

    /// The radius.
    pub fn radius(&self) -> f64 {
        self.radius
    }
}

impl Circle {
    /// (γ(t), γ′(t)).
    pub fn point_and_deriv(&self, t: f64) -> (C64, C64) {
        let e = self.radius * C64::cis(t);
        (self.center + e, C64::i() * e)
    }
}

impl Curve for Circle {
    fn point(&self, t: f64) -> C64 {
        self.center + self.radius * C64::cis(t)
    }
    fn deriv(&self, t: f64) -> C64 {
        C64::i() * self.radius * C64::cis(t)
    }
    fn deriv2(&self, t: f64) -> C64 {
        -self.radius * C64::cis(t)
    }
}
