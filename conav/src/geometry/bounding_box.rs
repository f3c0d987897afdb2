//! Axis-aligned bounding boxes, used to prune distance and intersection tests.

use crate::C64;

/// The axis-aligned box [min.re, max.re] × [min.im, max.im].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundingBox {
    /// The lower-left corner.
    pub min: C64,
    /// The upper-right corner.
    pub max: C64,
}

impl BoundingBox {
    /// The smallest box containing all `points` (panics if there are none).
    pub fn of_points<'a>(points: impl IntoIterator<Item = &'a C64>) -> Self {
        let mut points = points.into_iter();
        let first = *points.next().expect("bounding box of no points");
        points.fold(Self::point(first), |b, &z| b.including(z))
    }

    /// The degenerate box {z}.
    pub fn point(z: C64) -> Self {
        Self { min: z, max: z }
    }

    /// The smallest box containing `self` and `z`.
    pub fn including(self, z: C64) -> Self {
        Self {
            min: C64::new(self.min.re.min(z.re), self.min.im.min(z.im)),
            max: C64::new(self.max.re.max(z.re), self.max.im.max(z.im)),
        }
    }

    /// The smallest box containing both boxes.
    pub fn union(self, other: Self) -> Self {
        self.including(other.min).including(other.max)
    }

    /// The box grown by `margin` on every side.
    pub fn expanded(self, margin: f64) -> Self {
        let m = C64::new(margin, margin);
        Self {
            min: self.min - m,
            max: self.max + m,
        }
    }

    /// max − min.
    pub fn size(&self) -> C64 {
        self.max - self.min
    }

    /// The length of the diagonal.
    pub fn diagonal(&self) -> f64 {
        self.size().norm()
    }

    /// The centre.
    pub fn center(&self) -> C64 {
        0.5 * (self.min + self.max)
    }

    /// Whether `z` lies in the closed box.
    pub fn contains(&self, z: C64) -> bool {
        z.re >= self.min.re && z.re <= self.max.re && z.im >= self.min.im && z.im <= self.max.im
    }

    /// Whether `other` lies in the closed box.
    pub fn contains_box(&self, other: &Self) -> bool {
        self.contains(other.min) && self.contains(other.max)
    }

    /// Euclidean distance from `z` to the box (0 inside).
    pub fn distance(&self, z: C64) -> f64 {
        self.distance_sq(z).sqrt()
    }

    /// The squared distance from `z` to the box (0 inside).
    pub fn distance_sq(&self, z: C64) -> f64 {
        let dx = (self.min.re - z.re).max(z.re - self.max.re).max(0.0);
        let dy = (self.min.im - z.im).max(z.im - self.max.im).max(0.0);
        dx * dx + dy * dy
    }

    /// Euclidean distance between two boxes (0 if they overlap).
    pub fn distance_to_box(&self, other: &Self) -> f64 {
        self.distance_to_box_sq(other).sqrt()
    }

    /// The squared distance between two boxes (0 if they overlap).
    pub fn distance_to_box_sq(&self, other: &Self) -> f64 {
        let dx = (self.min.re - other.max.re)
            .max(other.min.re - self.max.re)
            .max(0.0);
        let dy = (self.min.im - other.max.im)
            .max(other.min.im - self.max.im)
            .max(0.0);
        dx * dx + dy * dy
    }
}
