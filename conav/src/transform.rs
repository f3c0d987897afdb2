//! The interface between a workspace → sphere-world map and its users (navigation, control,
//! simulation, plotting): values T(z), T′(z), the sphere world, and where a point is.

use crate::C64;

/// Which boundary of a workspace: the outer one, or obstacle `i` (0-based, in scene order).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BoundaryRole {
    Outer,
    Obstacle(usize),
}

impl std::fmt::Display for BoundaryRole {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BoundaryRole::Outer => write!(f, "the outer boundary"),
            BoundaryRole::Obstacle(i) => write!(f, "obstacles[{i}]"),
        }
    }
}

/// A closed disk {w : |w − center| ≤ radius}.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disk {
    pub center: C64,
    pub radius: f64,
}

/// The unit disk minus the open disks `obstacles` (in scene order).
#[derive(Clone, Debug, PartialEq)]
pub struct SphereWorld {
    pub obstacles: Vec<Disk>,
}

impl SphereWorld {
    /// Signed clearance of `w` from each sphere-world boundary (outer first); negative outside.
    pub fn clearances(&self, w: C64) -> impl Iterator<Item = (BoundaryRole, f64)> + '_ {
        std::iter::once((BoundaryRole::Outer, 1.0 - w.norm())).chain(
            self.obstacles
                .iter()
                .enumerate()
                .map(move |(i, d)| (BoundaryRole::Obstacle(i), (w - d.center).norm() - d.radius)),
        )
    }
}

/// T(z) and T′(z) at one point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapValue {
    /// T(z), a point of the sphere world.
    pub w: C64,
    /// T′(z), the complex derivative (J_T acts on a tangent vector v as T′·v).
    pub dw: C64,
}

/// T(z), T′(z) and T″(z) at one point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapJet {
    /// T(z).
    pub w: C64,
    /// T′(z).
    pub dw: C64,
    /// T″(z).
    pub d2w: C64,
}

impl MapJet {
    /// T and T′ alone.
    pub fn value(&self) -> MapValue {
        MapValue {
            w: self.w,
            dw: self.dw,
        }
    }
}

/// Where a point lies relative to a workspace.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Location {
    /// In the open workspace.
    Inside,
    /// On a boundary, within the location tolerance.
    OnBoundary(BoundaryRole),
    /// Outside the closed workspace: beyond the outer boundary or inside an obstacle.
    Outside(BoundaryRole),
}

/// Failure to evaluate a map at a point.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum EvalError {
    #[error("point ({x}, {y}) is outside the workspace: {side}", x = .point.re, y = .point.im, side = describe_outside(*.boundary))]
    OutsideWorkspace { point: C64, boundary: BoundaryRole },
    #[error("point ({x}, {y}) is not a finite number", x = .point.re, y = .point.im)]
    NotFinite { point: C64 },
}

fn describe_outside(b: BoundaryRole) -> String {
    match b {
        BoundaryRole::Outer => "beyond the outer boundary".to_string(),
        BoundaryRole::Obstacle(i) => format!("inside obstacles[{i}]"),
    }
}

/// A conformal map T from a workspace onto a sphere world.
///
/// Implemented by the numerically built [`crate::conformal::ConformalMap`] and by exact maps in
/// tests. `Send + Sync` so one map serves many threads.
pub trait Transformation: Send + Sync {
    /// T(z) and T′(z) for z in the closed workspace; an error for any other point.
    fn eval(&self, z: C64) -> Result<MapValue, EvalError>;
    /// T(z), T′(z) and T″(z) for z in the closed workspace; an error for any other point.
    ///
    /// [`crate::conformal::ConformalMap`] and the exact test maps compute T″ exactly (to
    /// rounding); this default takes central differences of T′ with step 1e-5·max(1, |z|)
    /// (relative error ~1e-9), along x or, where that leaves the workspace, along y.
    fn eval2(&self, z: C64) -> Result<MapJet, EvalError> {
        let at = self.eval(z)?;
        let h = 1e-5 * z.norm().max(1.0);
        for dir in [C64::new(1.0, 0.0), C64::new(0.0, 1.0)] {
            let step = dir * h;
            if let (Ok(a), Ok(b)) = (self.eval(z + step), self.eval(z - step)) {
                return Ok(MapJet {
                    w: at.w,
                    dw: at.dw,
                    d2w: (a.dw - b.dw) / (2.0 * step),
                });
            }
        }
        // One-sided, towards whichever side can be evaluated.
        for step in [h, -h].map(|s| C64::new(s, 0.0)) {
            if let Ok(a) = self.eval(z + step) {
                return Ok(MapJet {
                    w: at.w,
                    dw: at.dw,
                    d2w: (a.dw - at.dw) / step,
                });
            }
        }
        Err(EvalError::OutsideWorkspace {
            point: z,
            boundary: BoundaryRole::Outer,
        })
    }
    /// The image sphere world.
    fn sphere_world(&self) -> &SphereWorld;
    /// Where `z` lies relative to the workspace.
    fn locate(&self, z: C64) -> Location;
    /// Distance from `z` to each workspace boundary (outer first, then obstacles in order),
    /// written into `out` (cleared first). Positive in the workspace.
    fn clearances(&self, z: C64, out: &mut Vec<f64>);
}
