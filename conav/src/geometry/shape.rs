//! [`Shape`]: the closed curves a scene can name, as one enum dispatching [`Curve`].

use super::{Circle, Curve, Ellipse, Fourier, InvertedEllipse, LetterC, Polar, SmoothCurve};
use crate::C64;

/// Any of the built-in shapes.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    Circle(Circle),
    Ellipse(Ellipse),
    Polar(Polar),
    Fourier(Fourier),
    InvertedEllipse(InvertedEllipse),
    LetterC(LetterC),
    /// A rounded polygon, SVG path, grid contour or offset curve (its kind says which).
    Smooth(SmoothCurve),
}

/// Fewest polyline points used to sample a boundary for validation and point location.
pub const MIN_SAMPLES: usize = 2048;

/// Most polyline points used to sample a boundary.
pub const MAX_SAMPLES: usize = 1 << 16;

impl Shape {
    /// The scene-file name of the shape: `circle`, `ellipse`, `polar`, `fourier`,
    /// `inverted_ellipse`, `letter_c`, or for smooth curves the kind they came from
    /// (`polygon`, `svg`, `occupancy contour`, or the kind of a curve that was offset).
    pub fn kind(&self) -> &'static str {
        match self {
            Shape::Circle(_) => "circle",
            Shape::Ellipse(_) => "ellipse",
            Shape::Polar(_) => "polar",
            Shape::Fourier(_) => "fourier",
            Shape::InvertedEllipse(_) => "inverted_ellipse",
            Shape::LetterC(_) => "letter_c",
            Shape::Smooth(c) => c.kind(),
        }
    }

    /// The number of equispaced parameter samples that resolve the shape as a polyline (a power
    /// of two, at least [`MIN_SAMPLES`]): 32 per wave of the highest frequency of Fourier and
    /// polar curves, 64 per half-width along the centre line of a letter C, more for inverted
    /// ellipses with a/b > 4 (whose parametric speed varies like (a/b)³).
    pub fn sample_count(&self) -> usize {
        let wanted = match self {
            Shape::Circle(_) | Shape::Ellipse(_) => 0.0,
            Shape::Polar(p) => 32.0 * f64::from(p.max_frequency()),
            Shape::Fourier(f) => 32.0 * f64::from(f.max_frequency()),
            Shape::Smooth(c) => 32.0 * c.max_frequency() as f64,
            Shape::InvertedEllipse(e) => {
                let [a, b] = e.semi_axes();
                MIN_SAMPLES as f64 * (a / b).max(b / a) / 4.0
            }
            Shape::LetterC(c) => 64.0 * std::f64::consts::TAU * c.radius() / c.half_width(),
        };
        let wanted = wanted.min(MAX_SAMPLES as f64) as usize;
        wanted.next_power_of_two().clamp(MIN_SAMPLES, MAX_SAMPLES)
    }
}

/// Calls `$body` with `$c` bound to the variant's shape (static dispatch, inlinable).
macro_rules! dispatch {
    ($shape:expr, $c:ident => $body:expr) => {
        match $shape {
            Shape::Circle($c) => $body,
            Shape::Ellipse($c) => $body,
            Shape::Polar($c) => $body,
            Shape::Fourier($c) => $body,
            Shape::InvertedEllipse($c) => $body,
            Shape::LetterC($c) => $body,
            Shape::Smooth($c) => $body,
        }
    };
}

impl Curve for Shape {
    fn point(&self, t: f64) -> C64 {
        dispatch!(self, c => c.point(t))
    }
    fn deriv(&self, t: f64) -> C64 {
        dispatch!(self, c => c.deriv(t))
    }
    fn deriv2(&self, t: f64) -> C64 {
        dispatch!(self, c => c.deriv2(t))
    }
}

impl Shape {
    /// (γ(t), γ′(t)) together, sharing the trigonometry (for sampling).
    pub fn point_and_deriv(&self, t: f64) -> (C64, C64) {
        dispatch!(self, c => c.point_and_deriv(t))
    }
}

macro_rules! impl_from {
    ($($variant:ident),*) => {$(
        impl From<$variant> for Shape {
            fn from(shape: $variant) -> Self {
                Shape::$variant(shape)
            }
        }
    )*};
}
impl_from!(Circle, Ellipse, Polar, Fourier, InvertedEllipse, LetterC);

impl From<SmoothCurve> for Shape {
    fn from(curve: SmoothCurve) -> Self {
        Shape::Smooth(curve)
    }
}
