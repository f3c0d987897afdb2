//! Ellipse: γ(t) = center + e^{i·angle}(a cos t + i b sin t), counter-clockwise.

use super::Curve;
use super::error::{ShapeError, check_finite, check_point, check_positive};
use crate::C64;

/// The ellipse γ(t) = center + e^{i·angle}·(a cos t + i b sin t), counter-clockwise.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ellipse {
    center: C64,
    semi_axes: [f64; 2],
    rotation: C64,
    angle: f64,
}

impl Ellipse {
    /// An ellipse.
    ///
    /// * `center` — the centre, any finite point.
    /// * `semi_axes` — `[a, b]`, finite and positive: the semi-axis along the direction `angle`
    ///   and the one perpendicular to it (either may be the larger).
    /// * `angle` — rotation of the first axis from the x-axis, in radians, finite.
    pub fn new(center: C64, semi_axes: [f64; 2], angle: f64) -> Result<Self, ShapeError> {
        Ok(Self {
            center: check_point("ellipse", "center", center)?,
            semi_axes: [
                check_positive("ellipse", "semi_axes[0]", semi_axes[0])?,
                check_positive("ellipse", "semi_axes[1]", semi_axes[1])?,
            ],
            rotation: C64::cis(check_finite("ellipse", "angle", angle)?),
            angle,
        })
    }

    /// The centre.
    pub fn center(&self) -> C64 {
        self.center
    }

    /// The semi-axes `[a, b]`.
    pub fn semi_axes(&self) -> [f64; 2] {
        self.semi_axes
    }

    /// The rotation of the first axis, in radians.
    pub fn angle(&self) -> f64 {
        self.angle
    }
}

impl Ellipse {
    /// (γ(t), γ′(t)).
    pub fn point_and_deriv(&self, t: f64) -> (C64, C64) {
        let [a, b] = self.semi_axes;
        let (s, c) = t.sin_cos();
        (
            self.center + self.rotation * C64::new(a * c, b * s),
            self.rotation * C64::new(-a * s, b * c),
        )
    }
}

impl Curve for Ellipse {
    fn point(&self, t: f64) -> C64 {
        let [a, b] = self.semi_axes;
        let (s, c) = t.sin_cos();
        self.center + self.rotation * C64::new(a * c, b * s)
    }
    fn deriv(&self, t: f64) -> C64 {
        let [a, b] = self.semi_axes;
        let (s, c) = t.sin_cos();
        self.rotation * C64::new(-a * s, b * c)
    }
    fn deriv2(&self, t: f64) -> C64 {
        let [a, b] = self.semi_axes;
        let (s, c) = t.sin_cos();
        self.rotation * C64::new(-a * c, -b * s)
    }
}
