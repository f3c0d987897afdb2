//! Errors of the geometry module: invalid shape parameters ([`ShapeError`]) and invalid
//! workspaces ([`GeometryError`]), each naming the offending parameter or boundary with the
//! numbers needed to fix it.

use crate::C64;
use crate::transform::BoundaryRole;

/// Two regions closer than this fraction of the region's diameter count as touching.
///
/// Why so small: the polyline used for validation is within ~1e-6 of the curve only after
/// Newton refinement, and validation judges geometry, not solvability. A conformal solver needs
/// far more (node spacing below the gap); it can read the gaps from [`crate::geometry::Region::gaps`].
pub const MIN_GAP_RELATIVE: f64 = 1e-6;

/// An obstacle smaller than this fraction of the region's diameter is rejected as a unit mistake.
pub const MIN_SIZE_RELATIVE: f64 = 1e-6;

/// Largest accepted |x| or |y| of any boundary point (far beyond any unit system's workspace;
/// squares of larger numbers approach overflow in the numerics).
pub const MAX_COORDINATE: f64 = 1e12;
/// Smallest accepted size (bounding-box diagonal) of a workspace.
pub const MIN_EXTENT: f64 = 1e-6;
/// Largest accepted size of a workspace.
pub const MAX_EXTENT: f64 = 1e9;
/// Largest accepted distance from the origin, in workspace sizes: beyond it rounding of the
/// coordinates (1e-16 × distance) exceeds 1e-10 of the size.
pub const MAX_OFFSET_RELATIVE: f64 = 1e6;

/// |γ′(t)| below this fraction of the mean speed counts as a degenerate parametrisation.
pub const DEGENERATE_SPEED_RELATIVE: f64 = 1e-8;

/// Invalid parameters given to a shape constructor.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ShapeError {
    #[error("{shape}: `{parameter}` = {value} is not a finite number")]
    NotFinite {
        shape: &'static str,
        parameter: String,
        value: f64,
    },
    #[error("{shape}: `{parameter}` = {value} must be positive")]
    NotPositive {
        shape: &'static str,
        parameter: String,
        value: f64,
    },
    #[error(
        "polar: the radius r(t) must be positive for every t, but r({t:.6}) = {min_radius:.6e}; \
         increase the k = 0 term or reduce the others"
    )]
    RadiusNotPositive { min_radius: f64, t: f64 },
    #[error("{shape}: frequency k = {k} appears more than once; give each k once")]
    DuplicateFrequency { shape: &'static str, k: i64 },
    #[error(
        "polar: the k = 0 term has a sine coefficient b = {b}, which multiplies sin(0·t) = 0; \
         set it to 0"
    )]
    SineAtFrequencyZero { b: f64 },
    #[error("fourier: no coefficient with k ≠ 0 is non-zero, so the curve is a single point")]
    ConstantCurve,
    #[error(
        "letter_c: half_width = {half_width} must be smaller than radius = {radius}, \
         or the inner edge of the C passes through its centre"
    )]
    HalfWidthTooLarge { half_width: f64, radius: f64 },
    #[error("letter_c: opening = {opening} must lie strictly between 0 and 2π (radians)")]
    OpeningOutOfRange { opening: f64 },
    #[error(
        "letter_c: the arms are too short: radius·(π − opening/2) = {arc_half_length:.6} must \
         exceed half_width = {half_width}; reduce the opening or the half width"
    )]
    ArmsTooShort {
        arc_half_length: f64,
        half_width: f64,
    },
    #[error("{shape}: {count} distinct vertices; a closed curve needs at least 3")]
    TooFewVertices { shape: &'static str, count: usize },
    #[error(
        "{shape}: needs Fourier frequencies up to {needed}, more than the {max} the conformal \
         engine resolves; the rounding is too small for the size of the curve: {remedy}",
        remedy = rounding_remedy(shape)
    )]
    TooManyFrequencies {
        shape: &'static str,
        needed: usize,
        max: usize,
    },
    #[error(
        "{shape}: {samples} samples do not resolve the curve (spectral tail {tail:.1e}); it is \
         too rough or nearly singular"
    )]
    Unresolved {
        shape: &'static str,
        samples: usize,
        tail: f64,
    },
    #[error(
        "polygon: edge {from} → {to} crosses edge {other_from} → {other_to} near ({x:.6}, {y:.6}); \
         the vertices must trace a simple polygon",
        x = .point.re, y = .point.im
    )]
    PolygonSelfIntersection {
        from: usize,
        to: usize,
        other_from: usize,
        other_to: usize,
        point: C64,
    },
    #[error("polygon: vertices[{index}] repeats vertices[{previous}] ({x}, {y})", x = .point.re, y = .point.im)]
    RepeatedVertex {
        index: usize,
        previous: usize,
        point: C64,
    },
    #[error("{shape}: the vertices enclose no area (they are collinear)")]
    ZeroArea { shape: &'static str },
    #[error(
        "{shape}: cannot be offset by {distance}: its radius of curvature is only \
         {radius_of_curvature:.4} near ({x:.6}, {y:.6}), so the offset curve would have a cusp; \
         reduce robot_radius or round that bend more",
        x = .point.re, y = .point.im
    )]
    OffsetCusp {
        shape: &'static str,
        distance: f64,
        radius_of_curvature: f64,
        point: C64,
    },
    #[error(
        "{shape}: corner_radius = {corner_radius} is more than half the shortest edge \
         ({edge_length:.6}, from vertex {from}); the roundings of neighbouring corners would overlap"
    )]
    CornerRadiusTooLarge {
        shape: &'static str,
        corner_radius: f64,
        edge_length: f64,
        from: usize,
    },
}

/// A boundary named by its role and its shape kind, displayed as `obstacles[1] (ellipse)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BoundaryName {
    pub role: BoundaryRole,
    pub kind: &'static str,
}

impl std::fmt::Display for BoundaryName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} ({})", self.role, self.kind)
    }
}

/// A workspace that is not a valid region: boundaries must be finite, regular, simple, and the
/// obstacles disjoint, strictly inside the outer boundary and apart from each other.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GeometryError {
    #[error("{boundary}: γ(t) is not finite at t = {t:.6} (got ({x}, {y}))", x = .point.re, y = .point.im)]
    NotFinite {
        boundary: BoundaryName,
        t: f64,
        point: C64,
    },
    #[error(
        "{boundary}: degenerate parametrisation, |γ′(t)| = {speed:.3e} at t = {t:.6} \
         (point ({x:.6}, {y:.6})) against a mean speed of {mean_speed:.3e}",
        x = .point.re, y = .point.im
    )]
    DegenerateDerivative {
        boundary: BoundaryName,
        t: f64,
        point: C64,
        speed: f64,
        mean_speed: f64,
    },
    #[error(
        "{boundary} intersects itself near ({x:.6}, {y:.6}) (parameters t = {t1:.6} and \
         t = {t2:.6}); a boundary must be a simple closed curve",
        x = .point.re, y = .point.im
    )]
    SelfIntersection {
        boundary: BoundaryName,
        point: C64,
        t1: f64,
        t2: f64,
    },
    #[error(
        "{obstacle} crosses the outer boundary near ({x:.6}, {y:.6}); obstacles must lie \
         strictly inside the workspace",
        x = .point.re, y = .point.im
    )]
    CrossesOuter { obstacle: BoundaryName, point: C64 },
    #[error(
        "{obstacle} lies outside {outer}: its point ({x:.6}, {y:.6}) is beyond it; obstacles \
         must lie strictly inside the workspace",
        x = .point.re, y = .point.im
    )]
    OutsideOuter {
        obstacle: BoundaryName,
        outer: BoundaryName,
        point: C64,
    },
    #[error(
        "{first} and {second} overlap: their boundaries cross near ({x:.6}, {y:.6}); \
         obstacles must be disjoint",
        x = .point.re, y = .point.im
    )]
    ObstaclesOverlap {
        first: BoundaryName,
        second: BoundaryName,
        point: C64,
    },
    #[error(
        "{inner} lies inside {outer} (its point ({x:.6}, {y:.6}) is inside); obstacles must be \
         disjoint: remove the inner one",
        x = .point.re, y = .point.im
    )]
    NestedObstacles {
        inner: BoundaryName,
        outer: BoundaryName,
        point: C64,
    },
    #[error(
        "{first} and {second} touch: the gap between them is {gap:.3e} (between ({x0:.6}, \
         {y0:.6}) and ({x1:.6}, {y1:.6})), below the minimum {min_gap:.3e} \
         (= {MIN_GAP_RELATIVE:e} × region diameter); move them apart",
        x0 = .points[0].re, y0 = .points[0].im, x1 = .points[1].re, y1 = .points[1].im
    )]
    TooClose {
        first: BoundaryName,
        second: BoundaryName,
        gap: f64,
        min_gap: f64,
        points: [C64; 2],
    },
    #[error("{boundary}: absurd scale: {detail}; check the units")]
    AbsurdScale {
        boundary: BoundaryName,
        detail: String,
    },
    #[error(
        "{boundary} is too small: its size {size:.3e} is below {MIN_SIZE_RELATIVE:e} × the \
         region diameter {region_diameter:.3e}; check the units"
    )]
    TooSmall {
        boundary: BoundaryName,
        size: f64,
        region_diameter: f64,
    },
}

impl GeometryError {
    /// The boundary the error is about (the first one, for errors about two boundaries).
    pub fn boundary(&self) -> BoundaryName {
        match self {
            GeometryError::NotFinite { boundary, .. }
            | GeometryError::DegenerateDerivative { boundary, .. }
            | GeometryError::SelfIntersection { boundary, .. }
            | GeometryError::TooSmall { boundary, .. }
            | GeometryError::AbsurdScale { boundary, .. } => *boundary,
            GeometryError::CrossesOuter { obstacle, .. }
            | GeometryError::OutsideOuter { obstacle, .. } => *obstacle,
            GeometryError::ObstaclesOverlap { first, .. }
            | GeometryError::TooClose { first, .. } => *first,
            GeometryError::NestedObstacles { inner, .. } => *inner,
        }
    }
}

/// Checks that a parameter is finite.
pub(crate) fn check_finite(
    shape: &'static str,
    parameter: &str,
    value: f64,
) -> Result<f64, ShapeError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ShapeError::NotFinite {
            shape,
            parameter: parameter.to_string(),
            value,
        })
    }
}

/// Checks that a parameter is finite and positive.
pub(crate) fn check_positive(
    shape: &'static str,
    parameter: &str,
    value: f64,
) -> Result<f64, ShapeError> {
    check_finite(shape, parameter, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(ShapeError::NotPositive {
            shape,
            parameter: parameter.to_string(),
            value,
        })
    }
}

/// Checks that both coordinates of a point are finite.
pub(crate) fn check_point(shape: &'static str, parameter: &str, z: C64) -> Result<C64, ShapeError> {
    check_finite(shape, &format!("{parameter}[0]"), z.re)?;
    check_finite(shape, &format!("{parameter}[1]"), z.im)?;
    Ok(z)
}

/// What to raise when a smoothed curve needs too many frequencies, by the scene kind it came
/// from: the rounding knob that kind has.
fn rounding_remedy(shape: &str) -> &'static str {
    match shape {
        "occupancy contour" => {
            "raise workspace.smoothing (the smoothing width in map units; default 4 cells)"
        }
        "polygon" | "svg" => "raise corner_radius",
        _ => "round its corners more (or offset it by a larger distance)",
    }
}
