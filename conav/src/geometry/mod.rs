//! Closed curves with exact derivatives, and the workspace regions they bound.
//!
//! A curve is a 2π-periodic map γ(t) with γ′(t) ≠ 0. Shapes are given in either orientation;
//! [`Oriented`] fixes the orientation the numerics need (outer boundary counter-clockwise,
//! obstacles clockwise, so that the workspace lies on the left).
//!
//! * [`circle`], [`ellipse`], [`polar`], [`fourier`], [`inverted_ellipse`], [`letter_c`] —
//!   the shapes, each validating its parameters.
//! * [`smooth`] — [`SmoothCurve`], a dense trigonometric polynomial: Gaussian-smoothed
//!   polylines and interpolated samples, the form of every boundary not given by a formula.
//! * [`polygon`] — rounded polygons (corner radius → smoothing width).
//! * [`mod@offset`] — curves moved along their normal (robot radius); too-tight bends trimmed
//!   (`loops`, private: loop removal from closed polylines) and rounded on the safe side.
//!   (`loops`, private: loop removal from closed polylines) and rounded on the safe side.
//! * [`sampling`] — curve length and certified lower bounds of distances from dense samples.
//! * [`shape`] — [`Shape`], the enum over all shapes.
//! * [`mod@orientation`] — signed area, [`Orientation`], and [`Oriented`] (a curve, maybe reversed).
//! * [`bounding_box`] — axis-aligned boxes.
//! * [`ring`] — closed polylines: signed area, containment, orientation.
//! * [`region`] — [`Region`]: a validated, oriented workspace.
//! * [`locate`] — point location and distances in a region.
//! * [`interior`] — points deep inside obstacles and a default workspace centre.
//! * [`error`] — [`ShapeError`] and [`GeometryError`].
//! * `polyline`, `nearest`, `validate` (private) — sampled polylines with sag bounds, exact
//!   nearest points, and the validation checks.

use crate::C64;

pub mod bounding_box;
pub mod circle;
pub mod ellipse;
pub mod error;
pub mod fourier;
pub mod interior;
pub mod inverted_ellipse;
pub mod letter_c;
pub mod locate;
mod loops;
mod nearest;
pub mod offset;
pub mod orientation;
pub mod polar;
pub mod polygon;
mod polyline;
pub mod region;
pub mod ring;
pub mod sampling;
pub mod shape;
pub mod smooth;
mod validate;

pub use bounding_box::BoundingBox;
pub use circle::Circle;
pub use ellipse::Ellipse;
pub use error::{
    BoundaryName, DEGENERATE_SPEED_RELATIVE, GeometryError, MAX_COORDINATE, MAX_EXTENT,
    MAX_OFFSET_RELATIVE, MIN_EXTENT, MIN_GAP_RELATIVE, MIN_SIZE_RELATIVE, ShapeError,
};
pub use fourier::{Fourier, FourierTerm};
pub use inverted_ellipse::InvertedEllipse;
pub use letter_c::LetterC;
pub use locate::{NEAR_SEGMENTS, ON_BOUNDARY_TOL};
pub use nearest::Foot;
pub use offset::offset;
pub use orientation::{AREA_NODES, Direction, Orientation, Oriented, orientation, signed_area};
pub use polar::{Polar, RadiusTerm};
pub use polygon::rounded_polygon;
pub use region::{Gap, Region};
pub use shape::{MAX_SAMPLES, MIN_SAMPLES, Shape};
pub use smooth::SmoothCurve;

/// A smooth closed curve γ: [0, 2π) → ℂ with exact first and second derivatives.
pub trait Curve: Send + Sync + std::fmt::Debug {
    /// γ(t).
    fn point(&self, t: f64) -> C64;
    /// γ′(t).
    fn deriv(&self, t: f64) -> C64;
    /// γ″(t).
    fn deriv2(&self, t: f64) -> C64;
}
