//! [`ConformalMap`]: the conformal navigation transformation of a validated [`Region`] — the
//! Koebe iteration's result plus the geometry that tells where a point is, behind the
//! [`Transformation`] interface.

use super::koebe::{ComposedMap, Domain, KoebeError, KoebeParams, KoebeReport, Progress};
use crate::C64;
use crate::geometry::{Curve, Region};
use crate::transform::{Disk, EvalError, Location, MapValue, SphereWorld, Transformation};

/// Failure to build a map.
#[derive(Debug, thiserror::Error)]
pub enum MapError {
    #[error("the map centre ({x}, {y}) is not inside the workspace ({location:?})", x = .center.re, y = .center.im)]
    CenterOutside { center: C64, location: Location },
    #[error(transparent)]
    Koebe(#[from] KoebeError),
}

/// T: workspace → sphere world, with T(z_c) = 0 and T′(z_c) > 0.
#[derive(Clone, Debug)]
pub struct ConformalMap {
    region: Region,
    composed: ComposedMap,
    sphere_world: SphereWorld,
}

impl ConformalMap {
    /// Builds the map of `region` normalised at `center` (the region's
    /// [`Region::default_center`] when `None`; the report says which point was used).
    pub fn compute(
        region: &Region,
        center: Option<C64>,
        params: &KoebeParams,
        observer: &mut dyn FnMut(Progress<'_>),
    ) -> Result<ConformalMap, MapError> {
        let center = center.unwrap_or_else(|| region.default_center());
        match region.locate(center) {
            Location::Inside => {}
            location => return Err(MapError::CenterOutside { center, location }),
        }
        let m = region.obstacle_count();
        let domain = Domain {
            outer: region.outer(),
            obstacles: (0..m).map(|i| region.obstacle(i) as &dyn Curve).collect(),
            obstacle_points: (0..m).map(|i| region.interior_point(i)).collect(),
            center,
        };
        let composed = ComposedMap::compute(&domain, params, observer)?;
        let sphere_world = SphereWorld {
            obstacles: composed.report().circles.clone(),
        };
        Ok(ConformalMap {
            region: region.clone(),
            composed,
            sphere_world,
        })
    }

    pub fn report(&self) -> &KoebeReport {
        &self.composed.report
    }

    pub fn region(&self) -> &Region {
        &self.region
    }

    /// The underlying composition (for reference evaluation and figures).
    pub fn composed(&self) -> &ComposedMap {
        &self.composed
    }

    /// The sphere-world disks in obstacle order.
    pub fn circles(&self) -> &[Disk] {
        &self.sphere_world.obstacles
    }

    /// [`Transformation::eval`] at many points, in parallel across cores; `out[i]` answers
    /// `zs[i]`.
    pub fn eval_batch(&self, zs: &[C64]) -> Vec<Result<MapValue, EvalError>> {
        use rayon::prelude::*;
        zs.par_iter()
            .with_min_len(256)
            .map(|&z| self.eval(z))
            .collect()
    }

    /// (T(z), T′(z)) without checking that z is in the workspace: for callers that already
    /// know (the simulator checks every trial point).
    #[inline]
    pub fn eval_unchecked(&self, z: C64) -> MapValue {
        let (w, dw) = self.composed.eval(z);
        MapValue { w, dw }
    }
}

impl Transformation for ConformalMap {
    fn eval(&self, z: C64) -> Result<MapValue, EvalError> {
        if !(z.re.is_finite() && z.im.is_finite()) {
            return Err(EvalError::NotFinite { point: z });
        }
        match self.region.locate(z) {
            Location::Outside(boundary) => Err(EvalError::OutsideWorkspace { point: z, boundary }),
            _ => Ok(self.eval_unchecked(z)),
        }
    }

    fn sphere_world(&self) -> &SphereWorld {
        &self.sphere_world
    }

    fn locate(&self, z: C64) -> Location {
        self.region.locate(z)
    }

    fn clearances(&self, z: C64, out: &mut Vec<f64>) {
        self.region.clearances(z, out)
    }
}
