//! How closely the compact evaluator agrees with the reference composition: the a-posteriori
//! check a build reports about itself.
//!
//! Sample (deterministic): quasi-random interior points (Halton 2, 3 in the bounding box,
//! kept where the region locates them inside), and for each distance d (relative to the
//! region's diameter) points d inside every boundary along its inward normal, at parameters
//! halfway between the compact evaluator's kept nodes (where a Cauchy sum is least accurate).
//! The composition is evaluated at every point, so this costs about as many simply connected
//! map evaluations as sweeps × boundaries per point (run in parallel).
//!
//! T′ is compared on the scale of the whole sample: |T′_compact − T′_composed| over the largest
//! |T′_composed| of the sample. A pointwise relative error is meaningless where |T′| is tiny
//! (deep in a channel |T′| may be 1e-6 of its largest value, and both evaluators then carry
//! absolute rounding errors of 1e-16 that are large relative to it), while an absolute error on
//! the sample's own scale is what the navigation sees: ∇φ̃ = conj(T′)·∇φ(T).

use rayon::prelude::*;

use super::compact::{BoundaryCompaction, Resampling};
use super::koebe::ComposedMap;
use crate::C64;
use crate::geometry::Region;
use crate::transform::{BoundaryRole, Location};

/// Default distances from the boundaries, relative to the region's diameter.
pub const DEFAULT_DISTANCES: [f64; 3] = [1e-2, 1e-4, 1e-6];

/// Which points to compare at.
#[derive(Clone, Debug, PartialEq)]
pub struct AgreementParams {
    /// Interior points.
    pub interior: usize,
    /// Points per boundary and distance.
    pub per_boundary: usize,
    /// Distances from the boundaries, relative to the region's diameter.
    pub distances: Vec<f64>,
}

impl Default for AgreementParams {
    fn default() -> Self {
        AgreementParams {
            interior: 256,
            per_boundary: 32,
            distances: DEFAULT_DISTANCES.to_vec(),
        }
    }
}

/// Where a band of sample points lies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Band {
    Interior,
    /// At this distance (relative to the diameter) inside a boundary.
    Near(BoundaryRole, f64),
}

/// The agreement on one band.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BandAgreement {
    pub band: Band,
    pub points: usize,
    /// max |T_compact − T_composed|.
    pub value: f64,
    /// max |T′_compact − T′_composed| over the band, divided by the largest |T′_composed| of
    /// the whole sample (see the module doc).
    pub deriv: f64,
}

/// The agreement of the compact evaluator with the composition.
#[derive(Clone, Debug, PartialEq)]
pub struct Agreement {
    pub bands: Vec<BandAgreement>,
    /// The point of the largest value difference.
    pub worst_point: C64,
}

impl Agreement {
    /// max |T_compact − T_composed| over all points.
    pub fn value(&self) -> f64 {
        self.bands.iter().map(|b| b.value).fold(0.0, f64::max)
    }
    /// max T′ difference over all points, relative to the largest |T′| of the sample.
    pub fn deriv(&self) -> f64 {
        self.bands.iter().map(|b| b.deriv).fold(0.0, f64::max)
    }
    /// Number of points compared.
    pub fn points(&self) -> usize {
        self.bands.iter().map(|b| b.points).sum()
    }
}

/// The deterministic sample of the module documentation for `map` on `region`, by band.
pub fn sample(
    region: &Region,
    map: &ComposedMap,
    params: &AgreementParams,
) -> Vec<(Band, Vec<C64>)> {
    let mut out = Vec::new();
    let bbox = region.bounding_box();
    // Candidates in rounds of twice the missing count (point location is the cost here).
    let mut interior: Vec<C64> = Vec::with_capacity(params.interior);
    let mut next = 1;
    while interior.len() < params.interior && next <= 64 * params.interior {
        let round = 2 * (params.interior - interior.len());
        let found: Vec<C64> = (next..next + round)
            .into_par_iter()
            .map(|k| {
                C64::new(
                    bbox.min.re + halton(k, 2) * (bbox.max.re - bbox.min.re),
                    bbox.min.im + halton(k, 3) * (bbox.max.im - bbox.min.im),
                )
            })
            .filter(|&z| region.locate(z) == Location::Inside)
            .collect();
        next += round;
        interior.extend(found.into_iter().take(params.interior - interior.len()));
    }
    out.push((Band::Interior, interior));
    let strides = map.compact().strides();
    for (b, (role, curve)) in region.roles().zip(region.boundaries()).enumerate() {
        let kept = map.boundary_nodes()[b].len() / strides[b];
        for &d in &params.distances {
            let offset = d * region.diameter();
            let pts: Vec<C64> = (0..params.per_boundary)
                .into_par_iter()
                .filter_map(|i| {
                    let j = (i * kept) / params.per_boundary.max(1);
                    // Midway between kept nodes in the node parameter u (graded or not).
                    let u = std::f64::consts::TAU * (j as f64 + 0.5) / kept as f64;
                    let t = map.boundary_parameter(b, u);
                    let tangent = curve.deriv(t);
                    // The workspace is on the left of every boundary: inward normal i·η′/|η′|.
                    let z = curve.point(t) + C64::new(0.0, offset) * tangent / tangent.norm();
                    (region.locate(z) == Location::Inside).then_some(z)
                })
                .collect();
            out.push((Band::Near(role, d), pts));
        }
    }
    out
}

/// Compares [`ComposedMap::eval`] with [`ComposedMap::eval_composed`] at `bands`.
///
/// Panics if `map` has no composition.
pub fn measure(map: &ComposedMap, bands: &[(Band, Vec<C64>)]) -> Agreement {
    let compared: Vec<(Band, Vec<Comparison>)> = bands
        .iter()
        .map(|(band, pts)| {
            let values = pts
                .par_iter()
                .map(|&z| Comparison {
                    z,
                    compact: map.eval(z),
                    composed: map.eval_composed(z),
                })
                .collect();
            (*band, values)
        })
        .collect();
    summarize(&compared)
}

/// One point of the comparison: (T, T′) from both evaluators.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Comparison {
    pub z: C64,
    pub compact: (C64, C64),
    pub composed: (C64, C64),
}

/// The agreement of the comparisons, by band (T′ on the sample's scale, see the module doc;
/// a NaN anywhere counts as the worst possible disagreement).
pub fn summarize(bands: &[(Band, Vec<Comparison>)]) -> Agreement {
    let scale = bands
        .iter()
        .flat_map(|(_, c)| c.iter().map(|c| c.composed.1.norm()))
        .filter(|v| v.is_finite())
        .fold(0.0f64, f64::max);
    let mut worst = (0.0f64, C64::new(f64::NAN, f64::NAN));
    let bands = bands
        .iter()
        .map(|(band, comparisons)| {
            let mut out = BandAgreement {
                band: *band,
                points: comparisons.len(),
                value: 0.0,
                deriv: 0.0,
            };
            for c in comparisons {
                let value = (c.compact.0 - c.composed.0).norm();
                let deriv = (c.compact.1 - c.composed.1).norm() / scale;
                let value = if value.is_nan() { f64::INFINITY } else { value };
                let deriv = if deriv.is_nan() { f64::INFINITY } else { deriv };
                out.value = out.value.max(value);
                out.deriv = out.deriv.max(deriv);
                if value > worst.0 {
                    worst = (value, c.z);
                }
            }
            out
        })
        .collect();
    Agreement {
        bands,
        worst_point: worst.1,
    }
}

/// The radical inverse of `k` in base `b` (Halton sequence), in [0, 1).
fn halton(mut k: usize, b: usize) -> f64 {
    let (mut f, mut r) = (1.0, 0.0);
    while k > 0 {
        f /= b as f64;
        r += f * (k % b) as f64;
        k /= b;
    }
    r
}

/// Largest |T_compact − T_composed| a resampled compact evaluator may show before the build
/// falls back to every node. Why: the full compact sum agrees to ~1e-14 on every test domain;
/// 1e-12 leaves room for rounding and flags real loss.
pub const RESAMPLED_VALUE_TOL: f64 = 1e-12;
/// The same for the T′ difference (on the sample's scale).
pub const RESAMPLED_DERIV_TOL: f64 = 1e-10;
/// Largest |T_compact − T_composed| a build may show at all (the accuracy the compact
/// evaluator promises).
pub const COMPACT_VALUE_TOL: f64 = 1e-10;
/// The same for the T′ difference (on the sample's scale).
pub const COMPACT_DERIV_TOL: f64 = 1e-8;

/// What a build says about its compact evaluator.
#[derive(Clone, Debug, PartialEq)]
pub struct CompactReport {
    /// Nodes built and kept, per boundary (outer first).
    pub boundaries: Vec<BoundaryCompaction>,
    /// Agreement of the evaluator in use with the composition (None for a loaded map, which
    /// has no composition: see [`CompactReport::saved_agreement`]).
    pub agreement: Option<Agreement>,
    /// The agreement measured when the map was built (for a loaded map, from the file).
    pub saved_agreement: Option<SavedAgreement>,
    /// When resampling disagreed with the composition and the build fell back to every node:
    /// the resampled evaluator's agreement.
    pub fallback: Option<Agreement>,
}

/// The headline numbers of an [`Agreement`], as saved with a map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SavedAgreement {
    pub points: usize,
    pub value: f64,
    pub deriv: f64,
}

impl From<&Agreement> for SavedAgreement {
    fn from(a: &Agreement) -> Self {
        SavedAgreement {
            points: a.points(),
            value: a.value(),
            deriv: a.deriv(),
        }
    }
}

impl CompactReport {
    /// Nodes in the compact sum.
    pub fn kept_nodes(&self) -> usize {
        self.boundaries.iter().map(|b| b.kept).sum()
    }
    /// Nodes of the build.
    pub fn built_nodes(&self) -> usize {
        self.boundaries.iter().map(|b| b.built).sum()
    }
}

/// Resamples `map`'s compact evaluator with `resampling`, checks it against the composition on
/// the sample of `params`, falls back to every node if the resampled sum disagrees by more
/// than [`RESAMPLED_VALUE_TOL`] / [`RESAMPLED_DERIV_TOL`], and returns the report — or, if
/// even every node disagrees by more than [`COMPACT_VALUE_TOL`] / [`COMPACT_DERIV_TOL`], the
/// agreement as an error.
pub fn resample_checked(
    region: &Region,
    map: &mut ComposedMap,
    resampling: Resampling,
    params: &AgreementParams,
) -> Result<CompactReport, Box<Agreement>> {
    let mut boundaries = map.resample(resampling);
    let resampled = boundaries.iter().any(|b| b.kept < b.built);
    let mut agreement = measure(map, &sample(region, map, params));
    let mut fallback = None;
    if resampled
        && (agreement.value() > RESAMPLED_VALUE_TOL || agreement.deriv() > RESAMPLED_DERIV_TOL)
    {
        boundaries = map.resample(Resampling::Off);
        fallback = Some(std::mem::replace(
            &mut agreement,
            measure(map, &sample(region, map, params)),
        ));
    }
    if agreement.value() > COMPACT_VALUE_TOL || agreement.deriv() > COMPACT_DERIV_TOL {
        return Err(Box::new(agreement));
    }
    Ok(CompactReport {
        boundaries,
        saved_agreement: Some(SavedAgreement::from(&agreement)),
        agreement: Some(agreement),
        fallback,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(z: f64, dw: f64, error: f64) -> Comparison {
        let z = C64::new(z, 0.0);
        Comparison {
            z,
            compact: (z, C64::new(dw + error, 0.0)),
            composed: (z, C64::new(dw, 0.0)),
        }
    }

    /// Rounding-size errors where |T′| is tiny pass; the same relative error where |T′| is
    /// large fails (the old pointwise-relative check failed the first and passed neither more).
    #[test]
    fn t_prime_is_compared_on_the_sample_scale() {
        // |T′| from 1 down to 1e-11, each with an absolute error of 1e-16 (relative 1e-5 at
        // the smallest): the crowded end of a chart, computed to rounding.
        let fine: Vec<Comparison> = (0..12)
            .map(|k| at(k as f64, 10f64.powi(-k), 1e-16))
            .collect();
        let a = summarize(&[(Band::Interior, fine.clone())]);
        assert!(
            a.deriv() <= 1.01e-16 && a.deriv() < COMPACT_DERIV_TOL,
            "deriv {:.2e}",
            a.deriv()
        );
        // A real disagreement: 1e-6 relative where |T′| is largest.
        let mut bad = fine;
        bad[0] = at(0.0, 1.0, 1e-6);
        let a = summarize(&[(Band::Interior, bad)]);
        assert!(
            (a.deriv() - 1e-6).abs() < 1e-12 && a.deriv() > COMPACT_DERIV_TOL,
            "deriv {:.2e}",
            a.deriv()
        );
        // And one where |T′| is a thousandth of the largest: 1e-5 relative there is 1e-8 on
        // the sample's scale, still caught by the resampling check.
        let mut mid: Vec<Comparison> = (0..4).map(|k| at(k as f64, 1.0, 0.0)).collect();
        mid.push(at(5.0, 1e-3, 1e-8));
        let a = summarize(&[(Band::Interior, mid)]);
        assert!(
            a.deriv() > RESAMPLED_DERIV_TOL,
            "deriv {:.2e} not flagged",
            a.deriv()
        );
    }

    #[test]
    fn nan_is_the_worst_disagreement() {
        let mut c = vec![at(0.0, 1.0, 0.0)];
        c.push(Comparison {
            compact: (C64::new(f64::NAN, 0.0), C64::new(f64::NAN, 0.0)),
            ..at(1.0, 1.0, 0.0)
        });
        let a = summarize(&[(Band::Interior, c)]);
        assert!(a.value().is_infinite() && a.deriv().is_infinite());
    }
}
