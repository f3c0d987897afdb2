//! A fingerprint of a region's geometry, so that a saved map is only ever used with the
//! workspace it was built for.
//!
//! The fingerprint is the boundaries sampled at [`FINGERPRINT_SAMPLES`] fixed parameters
//! t_j = 2π(j + 1/π)/N (offset so that symmetric shapes are not sampled at symmetric points),
//! in the orientation the numerics use, and an FNV-1a 64-bit hash of their bit patterns. Equal
//! hashes match at once. Different hashes are compared sample by sample: boundaries within
//! [`FINGERPRINT_TOL`] × diameter are the same geometry (a different libm may round sin and
//! cos differently in the last bit), anything else is another geometry.

use crate::C64;
use crate::geometry::Region;
use crate::transform::BoundaryRole;

/// Samples per boundary.
pub const FINGERPRINT_SAMPLES: usize = 64;

/// Sample deviation, relative to the region's diameter, still counted as the same geometry.
/// Why: last-bit differences of sin/cos are ~1e-16; the map itself is accurate to ~1e-14.
pub const FINGERPRINT_TOL: f64 = 1e-12;

/// The fingerprint of a region.
#[derive(Clone, Debug, PartialEq)]
pub struct Fingerprint {
    /// FNV-1a 64 of the sample bits (and counts).
    pub hash: u64,
    /// Samples per boundary, outer first.
    pub samples: Vec<Vec<C64>>,
}

/// How two fingerprints differ.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum GeometryMismatch {
    #[error("the map was built for a workspace with {saved} obstacles, this one has {region}")]
    ObstacleCount { saved: usize, region: usize },
    #[error(
        "the map was built for another geometry: {boundary} differs by {deviation:.3e} (tolerance {tolerance:.1e})"
    )]
    Boundary {
        boundary: BoundaryRole,
        deviation: f64,
        tolerance: f64,
    },
}

impl Fingerprint {
    /// The fingerprint of `region`.
    pub fn of(region: &Region) -> Fingerprint {
        let n = FINGERPRINT_SAMPLES;
        let samples: Vec<Vec<C64>> = region
            .boundaries()
            .map(|curve| {
                (0..n)
                    .map(|j| {
                        let t = std::f64::consts::TAU * (j as f64 + std::f64::consts::FRAC_1_PI)
                            / n as f64;
                        curve.point(t)
                    })
                    .collect()
            })
            .collect();
        Fingerprint {
            hash: hash_samples(&samples),
            samples,
        }
    }

    /// The hash as text, `fnv1a64:` and 16 hex digits.
    pub fn hash_text(&self) -> String {
        format!("fnv1a64:{:016x}", self.hash)
    }

    /// Whether `self` (saved) and `region`'s fingerprint describe the same geometry.
    pub fn check(&self, region: &Region) -> Result<(), GeometryMismatch> {
        let other = Fingerprint::of(region);
        if self.samples.len() != other.samples.len() {
            return Err(GeometryMismatch::ObstacleCount {
                saved: self.samples.len().saturating_sub(1),
                region: other.samples.len() - 1,
            });
        }
        if self.hash == other.hash && self.samples == other.samples {
            return Ok(());
        }
        let tolerance = FINGERPRINT_TOL * region.diameter();
        for ((a, b), role) in self.samples.iter().zip(&other.samples).zip(region.roles()) {
            let deviation = if a.len() == b.len() {
                a.iter()
                    .zip(b)
                    .map(|(p, q)| (p - q).norm())
                    .fold(0.0, f64::max)
            } else {
                f64::INFINITY
            };
            // NaN (a corrupt sample) is a mismatch too.
            if deviation.is_nan() || deviation > tolerance {
                return Err(GeometryMismatch::Boundary {
                    boundary: role,
                    deviation,
                    tolerance,
                });
            }
        }
        Ok(())
    }
}

/// FNV-1a 64 of the boundary and sample counts and the samples' bit patterns.
pub fn hash_samples(samples: &[Vec<C64>]) -> u64 {
    let mut h = Fnv1a::new();
    h.write(b"conav-region-v1");
    h.write_u64(samples.len() as u64);
    for s in samples {
        h.write_u64(s.len() as u64);
        for p in s {
            h.write_u64(p.re.to_bits());
            h.write_u64(p.im.to_bits());
        }
    }
    h.finish()
}

/// The 64-bit FNV-1a hash (Fowler–Noll–Vo): not cryptographic, but every changed byte changes
/// it, which is what a checksum against corruption needs.
#[derive(Clone, Copy, Debug)]
pub struct Fnv1a(u64);

impl Fnv1a {
    const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;

    pub fn new() -> Self {
        Fnv1a(Self::OFFSET)
    }

    pub fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(Self::PRIME);
        }
    }

    /// Little-endian bytes of `v`.
    pub fn write_u64(&mut self, v: u64) {
        self.write(&v.to_le_bytes());
    }

    pub fn finish(&self) -> u64 {
        self.0
    }
}

impl Default for Fnv1a {
    fn default() -> Self {
        Fnv1a::new()
    }
}

/// FNV-1a 64 of `bytes`.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h = Fnv1a::new();
    h.write(bytes);
    h.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_reference_values() {
        // Published test vectors of FNV-1a 64.
        assert_eq!(fnv1a64(b""), 0xcbf29ce484222325);
        assert_eq!(fnv1a64(b"a"), 0xaf63dc4c8601ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x85944171f73967e8);
    }
}
