//! Inverted ellipse: the image of an ellipse under the reciprocal z ↦ 1/z, scaled so that its
//! extents along its axes are a and b:
//!
//! ```text
//! γ(t) = center + e^{i·angle} · a b / D(t),   D(t) = b cos t + i a sin t.
//! ```
//!
//! γ(0) − center = a·e^{i·angle} and γ(π/2) − center = −i b·e^{i·angle}. The reciprocal of the
//! ellipse D is a simple closed curve around 0 for any a, b > 0; for a/b > √2 it is a
//! non-convex "peanut" pinched across the first axis. Traversed clockwise (1/D reverses D).
//! Derivatives: D″ = −D, so γ′ = −e^{i·angle} a b D′/D² and γ″ = e^{i·angle} a b (2D′²/D³ + 1/D).

use super::Curve;
use super::error::{ShapeError, check_finite, check_point, check_positive};
use crate::C64;

/// The reciprocal image of an ellipse, γ(t) = center + e^{i·angle}·a b/(b cos t + i a sin t).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InvertedEllipse {
    center: C64,
    semi_axes: [f64; 2],
    rotation: C64,
    angle: f64,
}

impl InvertedEllipse {
    /// An inverted ellipse.
    ///
    /// * `center` — the centre (the image of ∞ under the reciprocal), a finite point.
    /// * `semi_axes` — `[a, b]`, finite and positive: the extents from the centre along the
    ///   direction `angle` and perpendicular to it. For a > b the curve is pinched across the
    ///   first axis (a peanut lying along `angle`).
    /// * `angle` — rotation of the first axis from the x-axis, in radians, finite.
    pub fn new(center: C64, semi_axes: [f64; 2], angle: f64) -> Result<Self, ShapeError> {
        Ok(Self {
            center: check_point("inverted_ellipse", "center", center)?,
            semi_axes: [
                check_positive("inverted_ellipse", "semi_axes[0]", semi_axes[0])?,
                check_positive("inverted_ellipse", "semi_axes[1]", semi_axes[1])?,
            ],
            rotation: C64::cis(check_finite("inverted_ellipse", "angle", angle)?),
            angle,
        })
    }

    /// The centre.
    pub fn center(&self) -> C64 {
        self.center
    }

    /// The extents `[a, b]` along the axes.
    pub fn semi_axes(&self) -> [f64; 2] {
        self.semi_axes
    }

    /// The rotation of the first axis, in radians.
    pub fn angle(&self) -> f64 {
        self.angle
    }

    /// D(t) and D′(t).
    fn denominator(&self, t: f64) -> (C64, C64) {
        let [a, b] = self.semi_axes;
        let (s, c) = t.sin_cos();
        (C64::new(b * c, a * s), C64::new(-b * s, a * c))
    }

    fn scale(&self) -> C64 {
        self.rotation * (self.semi_axes[0] * self.semi_axes[1])
    }
}

impl InvertedEllipse {
    /// (γ(t), γ′(t)).
    pub fn point_and_deriv(&self, t: f64) -> (C64, C64) {
        let (d, dd) = self.denominator(t);
        let w = self.scale() / d;
        (self.center + w, -w * dd / d)
    }
}

impl Curve for InvertedEllipse {
    fn point(&self, t: f64) -> C64 {
        let (d, _) = self.denominator(t);
        self.center + self.scale() / d
    }
    fn deriv(&self, t: f64) -> C64 {
        let (d, dd) = self.denominator(t);
        -self.scale() * dd / (d * d)
    }
    fn deriv2(&self, t: f64) -> C64 {
        let (d, dd) = self.denominator(t);
        let inv = 1.0 / d;
        self.scale() * inv * (2.0 * dd * dd * inv * inv + 1.0)
    }
}
