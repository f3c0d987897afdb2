//! Letter C: a smooth (real-analytic), non-star-shaped bent thick arc with round tips.
//!
//! Construction, in a straight frame (x along the arm, y across it), then bent:
//!
//! ```text
//! e(t) = ℓ cos t + i δ sin t                 thin ellipse, δ = h/3, ℓ = Rψ − 2h/3
//! p(t) = e(t) − i (2h/3) e′(t)/|e′(t)|        its outward parallel curve at distance 2h/3
//! γ(t) = center + e^{i·angle} (R + y) e^{i(π − x/R)},   x + i y = p(t)
//! ```
//!
//! The parallel curve of a convex analytic curve is analytic (p′ = (1 + (2h/3)κ) e′ ≠ 0), and
//! looks like a stadium: |y| ≤ h, |x| ≤ Rψ, arm thickness between 2h (middle) and ~4h/3
//! (near the tips), tips nearly semicircular. δ = h/3 balances uniform thickness (small δ)
//! against uniform parametric speed (at the tips |p′| ≈ 2ℓ, in the middle ≈ ℓ).
//! The bending map is injective for |x| < πR, |y| < R, so the C is simple when h < R and
//! 0 < opening < 2π: its centre line is the arc of radius R from angle `angle` + opening/2 to
//! `angle` + 2π − opening/2, the inner edge has radius R − h and the outer edge R + h.

use super::Curve;
use super::error::{ShapeError, check_finite, check_point, check_positive};
use crate::C64;
use std::f64::consts::{PI, TAU};

/// A letter C (see the module documentation for the construction).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LetterC {
    center: C64,
    radius: f64,
    half_width: f64,
    opening: f64,
    angle: f64,
    rotation: C64,
    /// Semi-axes ℓ, δ of the straight frame's ellipse and the offset distance.
    ell: f64,
    delta: f64,
    offset: f64,
}

impl LetterC {
    /// A letter C.
    ///
    /// * `center` — the centre of the C's circular centre line, a finite point (it lies outside
    ///   the C, in its cavity).
    /// * `radius` — R, the radius of the centre line, positive.
    /// * `half_width` — h, half the thickness of the arms, 0 < h < R.
    /// * `opening` — the angular gap between the two tips as seen from `center`, measured on
    ///   the centre line, in radians, 0 < opening < 2π, and such that R(π − opening/2) > h.
    /// * `angle` — the direction the opening faces, in radians from the x-axis (0: a "C" open
    ///   to the right, like the letter).
    pub fn new(
        center: C64,
        radius: f64,
        half_width: f64,
        opening: f64,
        angle: f64,
    ) -> Result<Self, ShapeError> {
        let center = check_point("letter_c", "center", center)?;
        let radius = check_positive("letter_c", "radius", radius)?;
        let half_width = check_positive("letter_c", "half_width", half_width)?;
        check_finite("letter_c", "opening", opening)?;
        check_finite("letter_c", "angle", angle)?;
        if half_width >= radius {
            return Err(ShapeError::HalfWidthTooLarge { half_width, radius });
        }
        if !(opening > 0.0 && opening < TAU) {
            return Err(ShapeError::OpeningOutOfRange { opening });
        }
        let arc_half_length = radius * (PI - opening / 2.0);
        if arc_half_length <= half_width {
            return Err(ShapeError::ArmsTooShort {
                arc_half_length,
                half_width,
            });
        }
        let offset = 2.0 * half_width / 3.0;
        Ok(Self {
            center,
            radius,
            half_width,
            opening,
            angle,
            rotation: C64::cis(angle),
            ell: arc_half_length - offset,
            delta: half_width / 3.0,
            offset,
        })
    }

    /// The centre of the centre line.
    pub fn center(&self) -> C64 {
        self.center
    }

    /// R, the radius of the centre line.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// h, half the arm thickness.
    pub fn half_width(&self) -> f64 {
        self.half_width
    }

    /// The angular gap between the tips, in radians.
    pub fn opening(&self) -> f64 {
        self.opening
    }

    /// The direction the opening faces, in radians.
    pub fn angle(&self) -> f64 {
        self.angle
    }

    /// p, p′, p″ of the straight-frame parallel curve.
    fn straight(&self, t: f64) -> [C64; 3] {
        let (sin, cos) = t.sin_cos();
        let e = C64::new(self.ell * cos, self.delta * sin);
        let e1 = C64::new(-self.ell * sin, self.delta * cos);
        let (e2, e3) = (-e, -e1);
        // s = |e′| and its derivatives; u = e′/s the unit tangent.
        let s = e1.norm_sqr().sqrt();
        let s1 = (e1.conj() * e2).re / s;
        let s2 = (e2.norm_sqr() + (e1.conj() * e3).re - s1 * s1) / s;
        let u = e1 / s;
        let u1 = e2 / s - e1 * s1 / (s * s);
        let u2 =
            e3 / s - 2.0 * e2 * s1 / (s * s) - e1 * s2 / (s * s) + 2.0 * e1 * s1 * s1 / (s * s * s);
        // The outward normal of a counter-clockwise curve is −i·u.
        let normal = C64::new(0.0, -self.offset);
        [e + normal * u, e1 + normal * u1, e2 + normal * u2]
    }
}

impl LetterC {
    /// (γ(t), γ′(t)).
    pub fn point_and_deriv(&self, t: f64) -> (C64, C64) {
        let [p, p1, _] = self.straight(t);
        let r = self.radius;
        let bend = self.rotation * C64::cis(PI - p.re / r);
        (
            self.center + (r + p.im) * bend,
            bend * C64::new(p1.im, -(r + p.im) * p1.re / r),
        )
    }
}

impl Curve for LetterC {
    fn point(&self, t: f64) -> C64 {
        let [p, _, _] = self.straight(t);
        let bend = C64::cis(PI - p.re / self.radius);
        self.center + self.rotation * (self.radius + p.im) * bend
    }
    fn deriv(&self, t: f64) -> C64 {
        let [p, p1, _] = self.straight(t);
        let r = self.radius;
        let bend = C64::cis(PI - p.re / r);
        // d/dt (R + y) e^{i(π − x/R)} = e^{…} (y′ − i (R + y) x′/R)
        self.rotation * bend * C64::new(p1.im, -(r + p.im) * p1.re / r)
    }
    fn deriv2(&self, t: f64) -> C64 {
        let [p, p1, p2] = self.straight(t);
        let r = self.radius;
        let rho = r + p.im;
        let bend = C64::cis(PI - p.re / r);
        let (x1, y1) = (p1.re, p1.im);
        // e^{…} [y″ − ρ x′²/R² − i (2 x′ y′ + ρ x″)/R]
        self.rotation
            * bend
            * C64::new(
                p2.im - rho * x1 * x1 / (r * r),
                -(2.0 * x1 * y1 + rho * p2.re) / r,
            )
    }
}
