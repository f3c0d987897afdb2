//! [`ConformalMap`]: the conformal navigation transformation of a validated [`Region`] — the
//! Koebe iteration's result plus the geometry that tells where a point is, behind the
//! [`Transformation`] interface.

use super::agreement::{self, Agreement, AgreementParams, CompactReport};
use super::compact::Resampling;
use super::inverse::{self, InverseError, InverseParams, InverseValue};
use super::koebe::{ComposedMap, Domain, KoebeError, KoebeParams, KoebeReport, Progress};
use crate::C64;
use crate::geometry::{Curve, Region};
use crate::transform::{Disk, EvalError, Location, MapJet, MapValue, SphereWorld, Transformation};

/// Failure to build a map.
#[derive(Debug, thiserror::Error)]
pub enum MapError {
    #[error("the map centre ({x}, {y}) is not inside the workspace ({location:?})", x = .center.re, y = .center.im)]
    CenterOutside { center: C64, location: Location },
    #[error(transparent)]
    Koebe(#[from] KoebeError),
    #[error(
        "the compact evaluator disagrees with the composition by {value:.3e} (T′ by {deriv:.3e} of its largest value) near ({x}, {y}): the boundary data are under-resolved there at the node counts the build reached",
        value = .agreement.value(), deriv = .agreement.deriv(), x = .agreement.worst_point.re, y = .agreement.worst_point.im
    )]
    CompactMismatch { agreement: Box<Agreement> },
}

/// Points per parallel task of the batch evaluations. Why: one evaluation is ~0.3 µs, so a
/// task of 256 points (~0.1 ms) outweighs rayon's scheduling.
const BATCH_CHUNK: usize = 256;

/// T: workspace → sphere world, with T(z_c) = 0 and T′(z_c) > 0.
#[derive(Clone, Debug)]
pub struct ConformalMap {
    region: Region,
    composed: ComposedMap,
    sphere_world: SphereWorld,
    compact_report: CompactReport,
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
        let mut composed = ComposedMap::compute(&domain, params, observer)?;
        // Resample the compact evaluator and check it against the composition (falling back
        // to every node if resampling lost accuracy).
        let compact_report = agreement::resample_checked(
            region,
            &mut composed,
            Resampling::default(),
            &AgreementParams::default(),
        )
        .map_err(|agreement| MapError::CompactMismatch { agreement })?;
        Ok(ConformalMap::from_parts(
            region.clone(),
            composed,
            compact_report,
        ))
    }

    /// A map from its parts (the region must be the one `composed` was built for).
    pub(super) fn from_parts(
        region: Region,
        composed: ComposedMap,
        compact_report: CompactReport,
    ) -> ConformalMap {
        let sphere_world = SphereWorld {
            obstacles: composed.report().circles.clone(),
        };
        ConformalMap {
            region,
            composed,
            sphere_world,
            compact_report,
        }
    }

    /// What the build found about its compact evaluator: nodes kept per boundary and the
    /// agreement with the composition.
    pub fn compact_report(&self) -> &CompactReport {
        &self.compact_report
    }

    /// Measures the agreement of the compact evaluator with the composition on the sample of
    /// `params` (see [`super::agreement`]); `None` for a map without its composition (loaded).
    pub fn compact_agreement(&self, params: &AgreementParams) -> Option<Agreement> {
        self.composed.has_composition().then(|| {
            agreement::measure(
                &self.composed,
                &agreement::sample(&self.region, &self.composed, params),
            )
        })
    }

    /// T⁻¹(w) and (T⁻¹)′(w) for w in the closed sphere world, accurate to about
    /// 1e-14/|T′(z)| (see [`super::inverse`]); an error for any other point, and never a
    /// point outside the workspace.
    pub fn eval_inverse(&self, w: C64) -> Result<InverseValue, InverseError> {
        self.eval_inverse_with(w, &InverseParams::default())
    }

    /// [`ConformalMap::eval_inverse`] with explicit parameters.
    pub fn eval_inverse_with(
        &self,
        w: C64,
        params: &InverseParams,
    ) -> Result<InverseValue, InverseError> {
        inverse::invert(
            self.composed.compact(),
            &self.sphere_world,
            &self.region,
            w,
            params,
        )
    }

    /// [`ConformalMap::eval_inverse`] at many points, in parallel; `out[i]` answers `ws[i]`.
    pub fn eval_inverse_batch(&self, ws: &[C64]) -> Vec<Result<InverseValue, InverseError>> {
        use rayon::prelude::*;
        ws.par_iter()
            .with_min_len(BATCH_CHUNK)
            .map(|&w| self.eval_inverse(w))
            .collect()
    }

    /// [`ConformalMap::eval_inverse_batch`] into the caller's memory. Panics if the lengths
    /// differ.
    pub fn eval_inverse_into(&self, ws: &[C64], out: &mut [Result<InverseValue, InverseError>]) {
        use rayon::prelude::*;
        assert_eq!(
            ws.len(),
            out.len(),
            "points {} but answers {}",
            ws.len(),
            out.len()
        );
        out.par_iter_mut()
            .zip(ws.par_iter())
            .with_min_len(BATCH_CHUNK)
            .for_each(|(o, &w)| *o = self.eval_inverse(w));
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
            .with_min_len(BATCH_CHUNK)
            .map(|&z| self.eval(z))
            .collect()
    }

    /// [`ConformalMap::eval_batch`] into the caller's memory (for grids evaluated again and
    /// again). Panics if the lengths differ.
    pub fn eval_into(&self, zs: &[C64], out: &mut [Result<MapValue, EvalError>]) {
        use rayon::prelude::*;
        assert_eq!(
            zs.len(),
            out.len(),
            "points {} but answers {}",
            zs.len(),
            out.len()
        );
        out.par_iter_mut()
            .zip(zs.par_iter())
            .with_min_len(BATCH_CHUNK)
            .for_each(|(o, &z)| *o = self.eval(z));
    }

    /// Builds the T″ evaluator now instead of on the first [`Transformation::eval2`] (a few
    /// tens of milliseconds; see [`super::second`]).
    pub fn prepare_second_derivative(&self) {
        self.composed.compact().prepare_second();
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
        // The Cauchy sum proves most points inside for free (see cauchy::CERTIFY_SPACINGS);
        // only points near a boundary, or outside, need the exact point location.
        let at = self.composed.compact().eval_located(z);
        if at.certainly_inside() {
            return Ok(MapValue {
                w: at.value,
                dw: at.deriv,
            });
        }
        match self.region.locate(z) {
            Location::Outside(boundary) => Err(EvalError::OutsideWorkspace { point: z, boundary }),
            _ => Ok(MapValue {
                w: at.value,
                dw: at.deriv,
            }),
        }
    }

    fn eval2(&self, z: C64) -> Result<MapJet, EvalError> {
        if !(z.re.is_finite() && z.im.is_finite()) {
            return Err(EvalError::NotFinite { point: z });
        }
        let (at, d2w) = self.composed.compact().eval2_located(z);
        let jet = MapJet {
            w: at.value,
            dw: at.deriv,
            d2w,
        };
        if at.certainly_inside() {
            return Ok(jet);
        }
        match self.region.locate(z) {
            Location::Outside(boundary) => Err(EvalError::OutsideWorkspace { point: z, boundary }),
            _ => Ok(jet),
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
