//! Whether one chart serves a whole free space: the crowding of its conformal map estimated
//! from the grid, by the harmonic measure of a disc about the map's centre with every
//! obstacle a floating conductor.
//!
//! For the map T of Ω onto a circle domain with T(z_c) = 0, g = −log|T| is harmonic with a
//! logarithmic pole at z_c, zero on the outer boundary and of *zero net flux* through every
//! obstacle (T winds 0 times round an obstacle's image). Its model on the grid is the
//! harmonic measure u of the disc D = B(z_c, ρ) in Ω ∖ D: u = 1 on D, 0 on the blocked
//! cells connected to the grid's border (outer walls and everything attached to them), and
//! on each other blocked component (a free-standing obstacle: pillar, desk, shelf) one
//! unknown constant with no net flux — a floating conductor ([`Obstacles::Floating`]). Then
//! g ≈ G·u with G = 2π/F (F the flux of u out of D, so that g has the pole's flux 2π), and
//! the conformal radius is R = 1/|T′(z_c)| ≈ ρ·e^G (g = G on ∂D).
//!
//! Along a channel of half-width c both g and |T′| fall like e^{−π∫ds/(2c)} (Ahlfors), and
//! |T′| at the walls is the normal derivative of g ≈ g_mid·π/(2c). The estimate of
//! min |T′| / |T′(z_c)| over the *core* cells (clearance at least half the peak clearance of
//! the piece of the decomposition they lie in) is therefore
//!
//! ```text
//! (π/2) · R · min over the core of G·u / c        (c the clearance of the chart's domain)
//! ```
//!
//! Dividing by c removes what made u alone pessimistic (it falls to 0 at every wall though
//! |T′| does not), and the floating obstacles what made it absurd among pillars: with u = 0
//! on them ([`Obstacles::Absorbing`]) u decays exponentially through any array of obstacles,
//! like a screened potential (3e-7 across the TurtleBot3 arena), while T maps the pillars to
//! circles and does not crowd there. Aisles between free-standing obstacles, open at both
//! ends, do not crowd exponentially either (their image is the gap between two circles);
//! dead ends — rooms behind doors, channels closed by walls — do, and so does u in them.
//! Not seen: pockets inside one free-standing obstacle (u is constant there).
//!
//! Checked against built single maps ([`super::decompose`]'s `min_single_crowding` has the
//! table): within a factor 3 of the measured min |T′| / |T′(z_c)| on Ω_L (L = 3…8, where it
//! spans 1e-3…1e-12), the TurtleBot3 world (6.7e-2 against 3.2e-2 at the same cell) and the
//! office (2.8e-2 against 3.2e-2).
//!
//! Computed on a coarsened copy of the feasible cells (a coarse cell is free when at least
//! half its cells are; about [`TARGET_CELLS`] cells), by red-black successive over-relaxation
//! of the 5-point Laplacian, each floating obstacle set to the mean of u across its edges
//! after every sweep (its zero-flux condition), to [`TOLERANCE`].

/// Coarse cells at most about this many (the solve is O(cells^1.5)).
pub const TARGET_CELLS: usize = 40_000;
/// Stop the relaxation when no update exceeds this.
pub const TOLERANCE: f64 = 1e-13;

/// How the obstacles (blocked components not connected to the grid's border) enter the
/// harmonic measure.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Obstacles {
    /// u = 0 on them, like on the outer walls.
    Absorbing,
    /// Each a floating conductor: one unknown value of u on it, with no net flux (see the
    /// module doc).
    Floating,
}

/// The harmonic measure u of a disc about a map's centre, solved on a coarsened grid: the
/// data both crowding estimates are read from.
#[derive(Clone, Debug)]
pub struct HarmonicMeasure {
    /// Fine cells per coarse cell side.
    factor: usize,
    /// The fine grid's width.
    width: usize,
    /// The coarse grid's width and height.
    cw: usize,
    ch: usize,
    /// Coarse cells that are free, and those inside the disc (u = 1).
    open: Vec<bool>,
    fixed: Vec<bool>,
    u: Vec<f64>,
    /// The floating obstacle of every coarse cell ([`NO_HOLE`] if none).
    hole: Vec<u32>,
    /// The disc's radius in coarse cells.
    rho: f64,
}

/// [`HarmonicMeasure`]'s mark of a coarse cell on no floating obstacle.
const NO_HOLE: u32 = u32::MAX;

impl HarmonicMeasure {
    /// Solves for u (see the module doc); `None` if the disc holds no free coarse cell.
    ///
    /// `free`: feasible cells; `width`, `height`: the grid; `center`: the cell of the map's
    /// centre; `radius`: ρ in cells.
    pub fn solve(
        free: &[bool],
        width: usize,
        height: usize,
        center: usize,
        radius: f64,
        obstacles: Obstacles,
    ) -> Option<HarmonicMeasure> {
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
            return None;
        }
        let hole = match obstacles {
            Obstacles::Absorbing => vec![NO_HOLE; cw * ch],
            Obstacles::Floating => holes(&open, cw, ch),
        };
        // Per obstacle: the free cells across its edges (its value is their mean: no net
        // flux), and its own cells on those edges (where the relaxation reads its value).
        let count_holes = hole
            .iter()
            .filter(|&&x| x != NO_HOLE)
            .max()
            .map_or(0, |&x| x + 1);
        let mut across: Vec<Vec<usize>> = vec![Vec::new(); count_holes as usize];
        let mut rim: Vec<Vec<usize>> = vec![Vec::new(); count_holes as usize];
        for r in 1..ch.saturating_sub(1) {
            for c in 1..cw.saturating_sub(1) {
                let k = r * cw + c;
                if hole[k] == NO_HOLE {
                    continue;
                }
                let before = across[hole[k] as usize].len();
                for n in [k - 1, k + 1, k - cw, k + cw] {
                    if open[n] {
                        across[hole[k] as usize].push(n);
                    }
                }
                if across[hole[k] as usize].len() > before {
                    rim[hole[k] as usize].push(k);
                }
            }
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
            for (cells, edges) in rim.iter().zip(&across) {
                if edges.is_empty() {
                    continue;
                }
                let mean = edges.iter().map(|&n| u[n]).sum::<f64>() / edges.len() as f64;
                biggest = biggest.max((mean - u[cells[0]]).abs());
                for &k in cells {
                    u[k] = mean;
                }
            }
            if biggest < TOLERANCE {
                break;
            }
        }
        Some(HarmonicMeasure {
            factor: f,
            width,
            cw,
            ch,
            open,
            fixed,
            u,
            hole,
            rho,
        })
    }

    /// u at fine cell `k` (the value of its coarse cell), if that coarse cell is free.
    pub fn at(&self, k: usize) -> Option<f64> {
        let (r, c) = (k / self.width, k % self.width);
        let j = (r / self.factor) * self.cw + c / self.factor;
        self.open[j].then(|| self.u[j].max(0.0))
    }

    /// The smallest u over the `core` cells (`min_single_crowding`'s first measure).
    pub fn min_over(&self, core: &[bool]) -> f64 {
        core.iter()
            .enumerate()
            .filter(|&(_, &c)| c)
            .filter_map(|(k, _)| self.at(k))
            .fold(f64::INFINITY, f64::min)
    }

    /// The flux of u out of the disc, Σ (1 − u) over the edges from a disc cell to a free
    /// cell outside it (the 5-point Laplacian's exact discrete flux; dimensionless).
    pub fn flux(&self) -> f64 {
        let mut flux = 0.0;
        for r in 0..self.ch {
            for c in 0..self.cw {
                let k = r * self.cw + c;
                if !self.fixed[k] {
                    continue;
                }
                let mut side = |n: usize| {
                    if (self.open[n] && !self.fixed[n]) || self.hole[n] != NO_HOLE {
                        flux += 1.0 - self.u[n];
                    }
                };
                if c > 0 {
                    side(k - 1);
                }
                if c + 1 < self.cw {
                    side(k + 1);
                }
                if r > 0 {
                    side(k - self.cw);
                }
                if r + 1 < self.ch {
                    side(k + self.cw);
                }
            }
        }
        flux
    }

    /// The estimate of min |T′| / |T′(z_c)| over the `core` cells, from u and the clearance
    /// (see the module doc): `clearance(k)` is the half-width c of the map's domain at fine
    /// cell `k` and `resolution` the fine cell side, both in world units.
    pub fn derivative_estimate(
        &self,
        core: &[bool],
        clearance: &dyn Fn(usize) -> f64,
        resolution: f64,
    ) -> f64 {
        let flux = self.flux();
        if flux <= 0.0 {
            return 0.0;
        }
        // g = G·u is the Green's function with its pole at the centre (flux 2π), and
        // g = G = log(R/ρ) on the disc: R = ρ·e^G is the conformal radius 1/|T′(z_c)|.
        let big_g = std::f64::consts::TAU / flux;
        let rho = self.rho * self.factor as f64 * resolution;
        let conformal_radius = rho * big_g.exp();
        core.iter()
            .enumerate()
            .filter(|&(_, &c)| c)
            .filter_map(|(k, _)| Some(self.at(k)? * big_g / clearance(k)))
            .fold(f64::INFINITY, f64::min)
            * std::f64::consts::FRAC_PI_2
            * conformal_radius
    }
}

/// The smallest harmonic measure over the core cells (see the module doc); NaN if the disc
/// holds no free coarse cell.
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
    match HarmonicMeasure::solve(free, width, height, center, radius, Obstacles::Absorbing) {
        Some(u) => u.min_over(core).max(0.0),
        None => f64::NAN,
    }
}

/// The boundary length of the `free` cells in cell sides: the edges between a free cell and a
/// blocked one (or the grid's edge). A proxy, up to the staircase's 4/π, for the length of
/// the traced boundary, and so for the node count of the map (about 1.5 nodes per cell side
/// with the default smoothing).
pub fn boundary_length(free: &[bool], width: usize, height: usize) -> usize {
    let mut edges = 0;
    for r in 0..height {
        for c in 0..width {
            let k = r * width + c;
            if !free[k] {
                continue;
            }
            edges += usize::from(c == 0 || !free[k - 1])
                + usize::from(c + 1 == width || !free[k + 1])
                + usize::from(r == 0 || !free[k - width])
                + usize::from(r + 1 == height || !free[k + width]);
        }
    }
    edges
}

/// The floating obstacle of every coarse cell: the 8-connected components of the closed
/// cells that do not reach the grid's border, numbered from 0 ([`NO_HOLE`] elsewhere).
fn holes(open: &[bool], cw: usize, ch: usize) -> Vec<u32> {
    let mut hole = vec![NO_HOLE; cw * ch];
    let mut seen = vec![false; cw * ch];
    let mut next = 0u32;
    let mut stack = Vec::new();
    for s in 0..cw * ch {
        if open[s] || seen[s] {
            continue;
        }
        seen[s] = true;
        stack.push(s);
        let mut cells = Vec::new();
        let mut outer = false;
        while let Some(k) = stack.pop() {
            cells.push(k);
            let (r, c) = (k / cw, k % cw);
            outer |= r == 0 || c == 0 || r + 1 == ch || c + 1 == cw;
            for n in super::decompose::neighbours(k, cw, ch) {
                if !open[n] && !seen[n] {
                    seen[n] = true;
                    stack.push(n);
                }
            }
        }
        if !outer {
            for k in cells {
                hole[k] = next;
            }
            next += 1;
        }
    }
    hole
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

    /// A disc |z| < R with a blocked ring a₁ ≤ |z| ≤ a₂ around the centre's disc of radius ρ.
    /// Floating, the ring carries the potential U = log(R/a₂) / (log(a₁/ρ) + log(R/a₂)) out
    /// (equal fluxes in and out), u = U·log(R/r)/log(R/a₂) beyond it; absorbing, u = 0 there.
    #[test]
    fn a_floating_ring_passes_the_potential_on() {
        let (n, centre) = (201usize, 100.0);
        let (big_r, a1, a2, rho) = (90.0f64, 40.0f64, 50.0f64, 10.0f64);
        let r_of = |k: usize| ((k / n) as f64 - centre).hypot((k % n) as f64 - centre);
        let free: Vec<bool> = (0..n * n)
            .map(|k| {
                let r = r_of(k);
                r < big_r && !(a1..=a2).contains(&r)
            })
            .collect();
        let c = 100 * n + 100;
        let probe = 100 * n + 170; // r = 70
        let floating = HarmonicMeasure::solve(&free, n, n, c, rho, Obstacles::Floating).unwrap();
        let absorbing = HarmonicMeasure::solve(&free, n, n, c, rho, Obstacles::Absorbing).unwrap();
        let u_ring = (big_r / a2).ln() / ((a1 / rho).ln() + (big_r / a2).ln());
        let exact = u_ring * (big_r / 70.0).ln() / (big_r / a2).ln();
        let got = floating.at(probe).unwrap();
        eprintln!(
            "u(70): floating {got:.4} exact {exact:.4}, absorbing {:.1e}",
            absorbing.at(probe).unwrap()
        );
        assert!(
            (got / exact - 1.0).abs() < 0.1,
            "u(70) {got:.4}, exact {exact:.4}"
        );
        assert_eq!(absorbing.at(probe), Some(0.0), "absorbing ring");
        // The flux out of the disc: 2π (1 − U) / log(a₁/ρ) in the continuum.
        let flux = std::f64::consts::TAU * (1.0 - u_ring) / (a1 / rho).ln();
        assert!(
            (floating.flux() / flux - 1.0).abs() < 0.1,
            "flux {:.4}, exact {flux:.4}",
            floating.flux()
        );
    }

    #[test]
    fn boundary_length_of_a_rectangle() {
        let (w, h) = (10, 6);
        let free: Vec<bool> = (0..w * h)
            .map(|k| (1..9).contains(&(k % w)) && (1..5).contains(&(k / w)))
            .collect();
        assert_eq!(boundary_length(&free, w, h), 2 * (8 + 4));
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
