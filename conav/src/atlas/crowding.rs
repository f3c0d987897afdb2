//! Whether one chart serves a whole free space: the crowding of its conformal map estimated
//! from the grid, by the harmonic measure of a disc about the map's centre.
//!
//! For a conformal map T with T(z_c) = 0, the harmonic measure u of the disc D = B(z_c, ρ) in
//! Ω ∖ D (u = 1 on D, 0 on ∂Ω) is comparable to log(1/|T|)-level sets, and it falls like |T′|
//! along every channel (both decay like e^{−π∫ds/w}, Ahlfors): where u is 1e-3, a room behind a
//! door or the far end of a corridor is crowded by about as much. Unlike a path integral of
//! 1/width, u sees every way round an obstacle, so an arena with pillars or an office with
//! desks is not mistaken for a maze of channels.
//!
//! Computed on a coarsened copy of the feasible cells (a coarse cell is free when at least
//! half its cells are; about [`TARGET_CELLS`] cells), by red-black successive over-relaxation
//! of the 5-point Laplacian with u = 0 on blocked coarse cells, to [`TOLERANCE`]. The
//! estimate is the smallest u over the *core* cells (clearance at least half the peak
//! clearance of the piece of the decomposition they lie in), so the descent from a ridge to a
//! wall — where u falls to 0 though nothing crowds — is left out.

/// Coarse cells at most about this many (the solve is O(cells^1.5)).
pub const TARGET_CELLS: usize = 40_000;
/// Stop the relaxation when no update exceeds this.
pub const TOLERANCE: f64 = 1e-13;

/// The smallest harmonic measure over the core cells (see the module doc).
///
/// `free`: feasible cells; `core`: the core cells; `width`, `height`: the grid; `center`: the
/// cell of the map's centre; `radius`: ρ in cells.
pub fn harmonic_crowding(
    free: &[bool],
    core: &[bool],
    width: usize,
    height: usize,
    center: usize,
    radius: f64,
) -> f64 {
    let count = free.iter().filter(|&&f| f).count().max(1);
    let f = ((count as f64 / TARGET_CELLS as f64).sqrt().ceil() as usize).max(1);
    let (cw, ch) = (width.div_ceil(f), height.div_ceil(f));
    let mut tally = vec![(0u32, 0u32); cw * ch];
    for r in 0..height {
        for c in 0..width {
            let t = &mut tally[(r / f) * cw + c / f];
            t.1 += 1;
            if free[r * width + c] {
                t.0 += 1;
            }
        }
    }
    let open: Vec<bool> = tally.iter().map(|&(a, n)| 2 * a >= n && a > 0).collect();
    let (cr, cc) = ((center / width) / f, (center % width) / f);
    let rho = (radius / f as f64).max(1.0);
    // fixed: 1 inside the disc.
    let mut fixed = vec![false; cw * ch];
    let mut u = vec![0.0f64; cw * ch];
    for r in 0..ch {
        for c in 0..cw {
            let k = r * cw + c;
            let dr = r as f64 - cr as f64;
            let dc = c as f64 - cc as f64;
            if open[k] && dr.hypot(dc) <= rho {
                fixed[k] = true;
                u[k] = 1.0;
            }
        }
    }
    if !fixed.iter().any(|&x| x) {
        return f64::NAN;
    }
    let side = cw.max(ch) as f64;
    let omega = 2.0 / (1.0 + (std::f64::consts::PI / side).sin());
    let max_iter = 40 * (cw.max(ch));
    for _ in 0..max_iter {
        let mut biggest = 0.0f64;
        for colour in 0..2 {
            for r in 1..ch.saturating_sub(1) {
                let start = 1 + (r + colour + 1) % 2;
                let mut c = start;
                while c + 1 < cw {
                    let k = r * cw + c;
                    if open[k] && !fixed[k] {
                        let sum = u[k - 1] + u[k + 1] + u[k - cw] + u[k + cw];
                        let step = omega * (0.25 * sum - u[k]);
                        u[k] += step;
                        biggest = biggest.max(step.abs());
                    }
                    c += 2;
                }
            }
        }
        if biggest < TOLERANCE {
            break;
        }
    }
    let mut worst = f64::INFINITY;
    for r in 0..height {
        for c in 0..width {
            let k = r * width + c;
            if core[k] {
                let v = u[(r / f) * cw + c / f];
                if open[(r / f) * cw + c / f] {
                    worst = worst.min(v);
                }
            }
        }
    }
    worst.max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A w × l channel (cells): u at the far end falls like e^{−π·l/w}.
    fn channel(wd: usize, l: usize) -> f64 {
        let (w, h) = (l + 2, wd + 2);
        let mut free = vec![false; w * h];
        for r in 1..=wd {
            for c in 1..=l {
                free[r * w + c] = true;
            }
        }
        let mut core = vec![false; w * h];
        let r = wd / 2 + 1;
        core[r * w + l - wd / 2] = true;
        let center = r * w + 1 + wd / 2;
        harmonic_crowding(&free, &core, w, h, center, wd as f64 / 4.0)
    }

    #[test]
    fn channel_decay() {
        let a = channel(20, 60);
        let b = channel(20, 100);
        let rate = (a / b).ln() / (40.0 / 20.0);
        eprintln!("u {a:.3e} {b:.3e} rate {rate:.3}");
        assert!((rate - std::f64::consts::PI).abs() < 0.3, "rate {rate}");
    }
}
