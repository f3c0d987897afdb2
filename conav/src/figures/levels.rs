//! Contour levels for a navigation function φ ∈ [0, 1].
//!
//! φ ≈ |q − q_d|² / β(q_d)^{1/k} near the goal, so levels quadratic in their index, ((i/n)²),
//! are about equally spaced in distance there; near a boundary 1 − φ ≈ β/(k γᵏ) falls linearly
//! with the distance, so a few levels close to 1 (0.95, 0.99) trace the obstacles' outlines and
//! show how φ bends around them.

/// Default number of quadratic levels below 1.
pub const DEFAULT_LEVEL_COUNT: usize = 14;

/// The levels (i/n)² for i = 1..n (excluding 1) followed by 0.95 and 0.99 (when above the last
/// quadratic level), increasing.
pub fn navigation_levels(n: usize) -> Vec<f64> {
    let mut levels: Vec<f64> = (1..n).map(|i| (i as f64 / n as f64).powi(2)).collect();
    let top = levels.last().copied().unwrap_or(0.0);
    levels.extend([0.95, 0.99].into_iter().filter(|&l| l > top + 0.02));
    levels
}
