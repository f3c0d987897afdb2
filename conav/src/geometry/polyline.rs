//! The polyline of a curve sampled at equispaced parameters, with per-segment bounds on how far
//! the curve strays from each chord and bounding boxes of chunks of segments, so that distance,
//! winding and intersection queries can skip most of it.
//!
//! The sag bound of segment j (how far its arc strays from the chord c = p_{j+1} − p_j) is
//! 1.5 × ¼ × max over both ends of |c × γ′|/|γ′| (= ¼|c|·sin of the tangent–chord angle), plus
//! rounding. For a resolved arc this is exact for a parabola (κ|c|²/8) and 2.6× the deviation
//! of a cubic with an inflection; the factor 1.5 covers the variation of curvature. Every point
//! of the arc then lies within the sag bound of the chord, so `dist(z, chord) − sag` is a lower
//! bound for the distance from z to that arc.

use super::BoundingBox;
use crate::C64;
use std::f64::consts::TAU;

/// Segments per chunk.
const CHUNK: usize = 32;

/// A group of consecutive segments with the box of their points and their largest sag.
#[derive(Clone, Debug)]
pub(crate) struct Chunk {
    /// Segments `first..end`.
    pub first: usize,
    pub end: usize,
    pub bbox: BoundingBox,
    pub sag: f64,
}

/// A closed polyline through γ(t_j), t_j = 2πj/n, j = 0..n (the last point repeats the first).
#[derive(Clone, Debug)]
pub(crate) struct Polyline {
    /// n + 1 parameters, t[n] = 2π.
    pub t: Vec<f64>,
    /// n + 1 points, p[n] = p[0].
    pub p: Vec<C64>,
    /// n sag bounds.
    pub sag: Vec<f64>,
    pub chunks: Vec<Chunk>,
    pub bbox: BoundingBox,
    /// The longest segment.
    pub max_segment: f64,
}

/// The raw samples of a curve: parameters, points, first derivatives and sag bounds.
pub(crate) struct Samples {
    pub t: Vec<f64>,
    pub p: Vec<C64>,
    pub d: Vec<C64>,
    pub sag: Vec<f64>,
}

impl Samples {
    /// Samples a curve, given as t ↦ (γ(t), γ′(t)), at n equispaced parameters.
    pub fn of_fn(n: usize, eval: impl Fn(f64) -> (C64, C64)) -> Self {
        assert!(n >= 4, "a polyline needs at least 4 points, got {n}");
        let h = TAU / n as f64;
        let t: Vec<f64> = (0..=n)
            .map(|j| if j == n { TAU } else { j as f64 * h })
            .collect();
        let (mut p, mut d): (Vec<C64>, Vec<C64>) = t[..n].iter().map(|&t| eval(t)).unzip();
        p.push(p[0]);
        d.push(d[0]);
        let sag = (0..n)
            .map(|j| {
                let chord = p[j + 1] - p[j];
                let off = |d: C64| cross(chord, d).abs() / abs(d);
                // Rounding: a few ulps of the coordinates.
                let rounding = 8.0 * f64::EPSILON * (p[j].re.abs() + p[j].im.abs());
                0.375 * off(d[j]).max(off(d[j + 1])) + rounding
            })
            .collect();
        d.pop();
        Self { t, p, d, sag }
    }

    /// The number of segments.
    pub fn len(&self) -> usize {
        self.sag.len()
    }
}

impl Polyline {
    /// The polyline of the samples, traversed forwards.
    pub fn new(samples: &Samples) -> Self {
        Self::build(samples.t.clone(), samples.p.clone(), samples.sag.clone())
    }

    /// The polyline of the samples traversed backwards, parametrised like the reversed curve
    /// t ↦ γ(2π − t): point j is γ(2π − t_j) = p[n − j].
    pub fn new_reversed(samples: &Samples) -> Self {
        let mut p = samples.p.clone();
        p.reverse();
        let mut sag = samples.sag.clone();
        sag.reverse();
        Self::build(samples.t.clone(), p, sag)
    }

    fn build(t: Vec<f64>, p: Vec<C64>, sag: Vec<f64>) -> Self {
        let n = sag.len();
        let chunks: Vec<Chunk> = (0..n)
            .step_by(CHUNK)
            .map(|first| {
                let end = (first + CHUNK).min(n);
                let bbox = BoundingBox::of_points(&p[first..=end]);
                let sag = sag[first..end].iter().copied().fold(0.0, f64::max);
                Chunk {
                    first,
                    end,
                    bbox,
                    sag,
                }
            })
            .collect();
        let bbox = chunks
            .iter()
            .map(|c| c.bbox)
            .reduce(BoundingBox::union)
            .expect("polyline without chunks");
        let max_segment = p.windows(2).map(|w| abs(w[1] - w[0])).fold(0.0, f64::max);
        Self {
            t,
            p,
            sag,
            chunks,
            bbox,
            max_segment,
        }
    }

    /// The largest sag bound of any segment.
    pub fn max_sag(&self) -> f64 {
        self.chunks.iter().map(|c| c.sag).fold(0.0, f64::max)
    }

    /// Segment j as its two end points.
    pub fn segment(&self, j: usize) -> (C64, C64) {
        (self.p[j], self.p[j + 1])
    }

    /// The winding number of the polyline around `z` (z must not lie on it).
    pub fn winding(&self, z: C64) -> i32 {
        let mut w = 0;
        for chunk in &self.chunks {
            let b = &chunk.bbox;
            // Crossings of the ray from z towards +x: none from chunks left of z or beside it.
            if z.im < b.min.im || z.im > b.max.im || b.max.re < z.re {
                continue;
            }
            for j in chunk.first..chunk.end {
                let (a, c) = self.segment(j);
                if a.im <= z.im {
                    if c.im > z.im && cross(c - a, z - a) > 0.0 {
                        w += 1;
                    }
                } else if c.im <= z.im && cross(c - a, z - a) < 0.0 {
                    w -= 1;
                }
            }
        }
        w
    }

    /// The segment nearest to `z` within the chunk whose box is nearest (a cheap first
    /// candidate): (segment, squared distance, position along the chord in [0, 1]).
    pub fn nearby_segment(&self, z: C64) -> (usize, f64, f64) {
        let mut chunk = &self.chunks[0];
        let mut chunk_d2 = f64::INFINITY;
        for c in &self.chunks {
            let d2 = c.bbox.distance_sq(z);
            if d2 < chunk_d2 {
                (chunk, chunk_d2) = (c, d2);
            }
        }
        let mut best = (chunk.first, f64::INFINITY, 0.0);
        for j in chunk.first..chunk.end {
            let (a, b) = self.segment(j);
            let (d2, lambda) = point_segment_sq(z, a, b);
            if d2 < best.1 {
                best = (j, d2, lambda);
            }
        }
        best
    }

    /// The distance from `z` to the polyline (chunk-pruned exhaustive search, no refinement).
    pub fn distance(&self, z: C64) -> f64 {
        let (_, mut best2, _) = self.nearby_segment(z);
        for chunk in &self.chunks {
            if chunk.bbox.distance_sq(z) >= best2 {
                continue;
            }
            for j in chunk.first..chunk.end {
                let (a, b) = self.segment(j);
                best2 = best2.min(point_segment_sq(z, a, b).0);
            }
        }
        best2.sqrt()
    }
}

/// The cross product Im(conj(a)·b) = a.x b.y − a.y b.x.
pub(crate) fn cross(a: C64, b: C64) -> f64 {
    a.re * b.im - a.im * b.re
}

/// |z| without the overflow protection of `hypot` (several times faster; coordinates here are
/// validated finite and moderate).
pub(crate) fn abs(z: C64) -> f64 {
    z.norm_sqr().sqrt()
}

/// The squared distance from `z` to the segment [a, b] and the position λ ∈ [0, 1] of the
/// nearest point a + λ(b − a).
pub(crate) fn point_segment_sq(z: C64, a: C64, b: C64) -> (f64, f64) {
    let ab = b - a;
    let len2 = ab.norm_sqr();
    let lambda = if len2 > 0.0 {
        (((z - a).conj() * ab).re / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    ((z - (a + lambda * ab)).norm_sqr(), lambda)
}

/// A common point of the closed segments [a, b] and [c, d], if any (for collinear overlaps,
/// one of the overlapping end points).
pub(crate) fn segments_intersection(a: C64, b: C64, c: C64, d: C64) -> Option<C64> {
    let d1 = cross(b - a, c - a);
    let d2 = cross(b - a, d - a);
    let d3 = cross(d - c, a - c);
    let d4 = cross(d - c, b - c);
    let opposite = |u: f64, v: f64| (u > 0.0 && v < 0.0) || (u < 0.0 && v > 0.0);
    if opposite(d1, d2) && opposite(d3, d4) {
        return Some(a + (b - a) * (d3 / (d3 - d4)));
    }
    // Touching or collinear cases: an end point lying on the other segment.
    let on =
        |p: C64, q: C64, r: C64, orient: f64| orient == 0.0 && point_segment_sq(r, p, q).0 == 0.0;
    [(a, b, c, d1), (a, b, d, d2), (c, d, a, d3), (c, d, b, d4)]
        .into_iter()
        .find(|&(p, q, r, o)| on(p, q, r, o))
        .map(|(_, _, r, _)| r)
}

/// The squared distance between segments [a, b] and [c, d] with the nearest points
/// (as positions λ, μ ∈ [0, 1] along each).
pub(crate) fn segment_segment_sq(a: C64, b: C64, c: C64, d: C64) -> (f64, f64, f64) {
    if let Some(x) = segments_intersection(a, b, c, d) {
        return (
            0.0,
            point_segment_sq(x, a, b).1,
            point_segment_sq(x, c, d).1,
        );
    }
    let (d_c, l_c) = point_segment_sq(c, a, b);
    let (d_d, l_d) = point_segment_sq(d, a, b);
    let (d_a, m_a) = point_segment_sq(a, c, d);
    let (d_b, m_b) = point_segment_sq(b, c, d);
    [
        (d_c, l_c, 0.0),
        (d_d, l_d, 1.0),
        (d_a, 0.0, m_a),
        (d_b, 1.0, m_b),
    ]
    .into_iter()
    .min_by(|x, y| x.0.total_cmp(&y.0))
    .expect("four candidates")
}
