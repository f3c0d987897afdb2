//! Letter C: a smooth (entire in t), non-star-shaped bent thick arc with rounded tips.
//!
//! Construction, in a straight frame (x along the arm, y across it), then bent:
//!
//! ```text
//! x(t) = L cos t,  y(t) = h (sin t + a sin 3t)/(1 − a),  a = 1/9,  L = R(π − opening/2)
//! γ(t) = center + e^{i·angle} (R + y(t)) e^{i(π − x(t)/R)}
//! ```
//!
//! The straight shape is an ellipse whose half-thickness profile y = h·s(3 − s²)/2 (s = sin t)
//! is flattened (a = 1/9 is the largest value keeping its maximum, h, at the middle): the arms
//! are 2h thick in the middle and still 1.4h at 80 % of the way to a tip, which is rounded.
//! Every factor is a trigonometric polynomial or the exponential of one, so γ is entire in t
//! and its Fourier coefficients fall like J_k(π − opening/2): 64–128 nodes resolve the curve
//! to rounding. (An earlier construction as a parallel curve of a thin ellipse had complex
//! singularities near the real axis and needed 2048 nodes.) The bending map is injective for
//! |x| < πR, |y| < R, so the C is simple when h < R and 0 < opening < 2π: its centre line is the
//! arc of radius R from angle `angle` + opening/2 to `angle` + 2π − opening/2, the inner edge
//! has radius R − h and the outer edge R + h (reached at the back of the C).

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
    /// L, the half-length of the straight frame's arm (x ∈ [−L, L]).
    ell: f64,
}

/// The flattening coefficient a of the thickness profile (see the module documentation).
const FLATTEN: f64 = 1.0 / 9.0;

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
        Ok(Self {
            center,
            radius,
            half_width,
            opening,
            angle,
            rotation: C64::cis(angle),
            ell: arc_half_length,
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

    /// p, p′, p″ of the straight-frame curve p = x + i y.
    fn straight(&self, t: f64) -> [C64; 3] {
        let (sin, cos) = t.sin_cos();
        let (sin3, cos3) = (3.0 * t).sin_cos();
        let (l, k) = (self.ell, self.half_width / (1.0 - FLATTEN));
        [
            C64::new(l * cos, k * (sin + FLATTEN * sin3)),
            C64::new(-l * sin, k * (cos + 3.0 * FLATTEN * cos3)),
            C64::new(-l * cos, -k * (sin + 9.0 * FLATTEN * sin3)),
        ]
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
