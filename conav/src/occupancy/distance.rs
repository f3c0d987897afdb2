//! The exact Euclidean distance transform of a grid map, its conservative clearance field,
//! and exact distances from world points to the blocked cells.
//!
//! The transform gives, for every cell centre, the squared distance (in cells²) to the nearest
//! blocked cell centre, with the image embedded in a ring of blocked cells (outside is
//! blocked). It is separable: a pass along each column finds the nearest blocked cell in the
//! column, then a pass along each row takes the lower envelope of the parabolas
//! f(j′) + (j − j′)², each 1-D pass linear in the line length. All values are integers held
//! exactly in `f64`, so the result equals brute force exactly.
//!
//! ```text
//! d(c)   = |c − s|, s the nearest blocked cell centre            (the transform)
//! D(p)   = distance from p to the union of blocked squares       (distance_to_blocked)
//! c(c)   = d(c) − res/√2 ≤ D(c)                                  (the clearance field)
//! ```
//!
//! The clearance field is conservative because a blocked square reaches at most half a
//! diagonal, res/√2, from its centre. `distance_to_blocked` is exact: the transform at the
//! point's cell bounds where the nearest square can be (an annulus of width ≈ 2.1 cells around
//! the cell centre at radius d), and only the blocked cells there are measured.
//!
//! Reference: P. F. Felzenszwalb and D. P. Huttenlocher, "Distance transforms of sampled
//! functions", Theory of Computing 8 (2012).

use super::{CellIndex, OccupancyGrid};
use crate::C64;
use std::f64::consts::FRAC_1_SQRT_2;

/// Squared distances from every cell to the nearest site, on a `width × height` grid stored
/// row by row (`sites[row·width + col]`), in cells². A grid without sites gives `u32::MAX`
/// everywhere.
///
/// # Panics
/// If `sites.len() != width·height`, or if a squared distance could exceed `u32::MAX`
/// (grids over 46 000 cells on a side).
pub fn squared_distance_transform(sites: &[bool], width: usize, height: usize) -> Vec<u32> {
    assert_eq!(
        sites.len(),
        width * height,
        "a {width}×{height} grid needs {} sites flags, got {}",
        width * height,
        sites.len()
    );
    assert!(
        (width as f64).powi(2) + (height as f64).powi(2) < u32::MAX as f64,
        "a {width}×{height} grid is too large for u32 squared distances"
    );
    let n = width.max(height);
    let mut line = vec![0.0; n];
    let mut out = vec![0.0; n];
    let mut envelope = Envelope::new(n);
    // Kept as u32 between the passes (u32::MAX = no site): a quarter of the memory of f64.
    let to_u32 = |v: f64| if v.is_finite() { v as u32 } else { u32::MAX };
    let to_f64 = |v: u32| {
        if v == u32::MAX {
            f64::INFINITY
        } else {
            f64::from(v)
        }
    };
    let mut f = vec![u32::MAX; width * height];
    // Columns: distance to the nearest site in the same column.
    for col in 0..width {
        for row in 0..height {
            line[row] = if sites[row * width + col] {
                0.0
            } else {
                f64::INFINITY
            };
        }
        envelope.transform(&line[..height], &mut out[..height]);
        for row in 0..height {
            f[row * width + col] = to_u32(out[row]);
        }
    }
    // Rows: the lower envelope of the column results.
    for row in 0..height {
        let r = &mut f[row * width..(row + 1) * width];
        for (l, &v) in line.iter_mut().zip(r.iter()) {
            *l = to_f64(v);
        }
        envelope.transform(&line[..width], &mut out[..width]);
        for (v, &o) in r.iter_mut().zip(&out[..width]) {
            *v = to_u32(o);
        }
    }
    f
}

/// Work space of the 1-D lower-envelope pass.
struct Envelope {
    /// Positions of the parabolas in the envelope.
    v: Vec<usize>,
    /// z[k]..z[k+1] is where parabola v[k] is lowest.
    z: Vec<f64>,
}

impl Envelope {
    fn new(n: usize) -> Self {
        Envelope {
            v: vec![0; n],
            z: vec![0.0; n + 1],
        }
    }

    /// d(q) = min_{q′} f(q′) + (q − q′)², skipping q′ with infinite f.
    fn transform(&mut self, f: &[f64], d: &mut [f64]) {
        let (v, z) = (&mut self.v, &mut self.z);
        let mut k = 0usize; // number of parabolas in the envelope
        for q in 0..f.len() {
            if !f[q].is_finite() {
                continue;
            }
            let fq = f[q] + (q * q) as f64;
            loop {
                if k == 0 {
                    v[0] = q;
                    z[0] = f64::NEG_INFINITY;
                    z[1] = f64::INFINITY;
                    k = 1;
                    break;
                }
                let p = v[k - 1];
                // Where the parabolas at p and q intersect; q wins to the right of it.
                let s = (fq - (f[p] + (p * p) as f64)) / (2 * (q - p)) as f64;
                if s <= z[k - 1] {
                    k -= 1; // parabola p is nowhere lowest
                } else {
                    v[k] = q;
                    z[k] = s;
                    z[k + 1] = f64::INFINITY;
                    k += 1;
                    break;
                }
            }
        }
        if k == 0 {
            d.fill(f64::INFINITY);
            return;
        }
        let mut j = 0;
        for (q, dq) in d.iter_mut().enumerate() {
            while z[j + 1] < q as f64 {
                j += 1;
            }
            let dx = q as f64 - v[j] as f64;
            *dq = dx * dx + f[v[j]];
        }
    }
}

/// The distance transform of a map, with the image inside a ring of blocked cells, and the
/// geometry needed to answer world-point queries. Compute once, query many.
#[derive(Clone, Debug)]
pub struct DistanceField {
    grid: OccupancyGrid,
    /// Squared centre distances in cells² on the padded (width+2)×(height+2) grid.
    squared: Vec<u32>,
}

impl DistanceField {
    /// The transform of `grid` (blocked = occupied, unknown, or outside the image); keeps a
    /// copy of the grid.
    pub fn compute(grid: &OccupancyGrid) -> Self {
        DistanceField::from_grid(grid.clone())
    }

    /// [`Self::compute`], taking the grid.
    pub fn from_grid(grid: OccupancyGrid) -> Self {
        let (pw, ph) = (grid.width() + 2, grid.height() + 2);
        let sites: Vec<bool> = (0..pw * ph)
            .map(|k| grid.blocked((k / pw) as isize - 1, (k % pw) as isize - 1))
            .collect();
        let squared = squared_distance_transform(&sites, pw, ph);
        DistanceField { grid, squared }
    }

    /// The grid this field was computed from.
    pub fn grid(&self) -> &OccupancyGrid {
        &self.grid
    }

    /// The squared distance in cells² from the centre of cell (`row`, `col`) to the nearest
    /// blocked cell centre; rows and columns −1 and `height`/`width` are the ring outside.
    ///
    /// # Panics
    /// If the cell is neither in the image nor in the ring.
    pub fn squared_cells(&self, row: isize, col: isize) -> u32 {
        let pw = self.grid.width() + 2;
        let (r, c) = ((row + 1) as usize, (col + 1) as usize);
        assert!(
            row >= -1 && col >= -1 && c < pw && r < self.grid.height() + 2,
            "cell (row {row}, column {col}) outside the padded {}×{} grid",
            pw,
            self.grid.height() + 2
        );
        self.squared[r * pw + c]
    }

    /// The distance from the centre of cell `index` to the nearest blocked cell centre.
    pub fn center_distance(&self, index: CellIndex) -> f64 {
        let s = self.squared_cells(index.row as isize, index.col as isize);
        (s as f64).sqrt() * self.grid.resolution()
    }

    /// The conservative clearance at the centre of cell `index`: d − res/√2, at most the
    /// exact distance from the centre to the blocked squares (negative in a blocked cell).
    pub fn clearance(&self, index: CellIndex) -> f64 {
        self.center_distance(index) - FRAC_1_SQRT_2 * self.grid.resolution()
    }

    /// The exact distance from world point `p` to the union of blocked cell squares (closed
    /// squares, so 0 on their edges and inside them, and 0 outside the image).
    pub fn distance_to_blocked(&self, p: C64) -> f64 {
        self.nearest_blocked(p).0
    }

    /// [`Self::distance_to_blocked`] with the blocked cell attaining it (`None` when it lies
    /// outside the image, or when `p` itself is outside).
    pub fn nearest_blocked(&self, p: C64) -> (f64, Option<CellIndex>) {
        let g = &self.grid;
        let q = g.to_grid(p);
        let (w, h) = (g.width() as f64, g.height() as f64);
        if !(q.re > 0.0 && q.im > 0.0 && q.re < w && q.im < h) {
            return (0.0, None);
        }
        let (col, row) = (q.re.floor() as isize, q.im.floor() as isize);
        if g.blocked(row, col) {
            return (0.0, Some(CellIndex::new(row as usize, col as usize)));
        }
        // Every blocked centre is ≥ d from this cell's centre c; the nearest site's square is
        // within d + 1/√2 of p, so the square attaining D(p) has its centre within
        // d + 1/√2 + 1/√2 of p, i.e. within d + 3/√2 of c (|p − c| ≤ 1/√2), in cells.
        let d2 = self.squared_cells(row, col) as f64;
        let d = d2.sqrt();
        // The 1e-9 only guards the bound against rounding; a larger search is still exact.
        let reach = d + 3.0 * FRAC_1_SQRT_2 + 1e-9;
        let reach2 = reach * reach;
        let span = reach.ceil() as isize;
        let mut best = (f64::INFINITY, None);
        for di in -span..=span {
            let di2 = (di * di) as f64;
            if di2 > reach2 {
                continue;
            }
            let outer = (reach2 - di2).sqrt().floor() as isize;
            // Columns with di² + dj² < d² hold no blocked centre: skip the inner chord.
            let inner = if d2 > di2 {
                ((d2 - di2).sqrt().ceil() as isize - 1).max(-1)
            } else {
                -1
            };
            let r = row + di;
            let mut visit = |dj: isize| {
                let c = col + dj;
                if g.blocked(r, c) {
                    let dist = square_distance(q, r, c);
                    if dist < best.0 {
                        let inside =
                            r >= 0 && c >= 0 && r < g.height() as isize && c < g.width() as isize;
                        best = (dist, inside.then(|| CellIndex::new(r as usize, c as usize)));
                    }
                }
            };
            for dj in (inner + 1)..=outer {
                visit(dj);
                if dj != 0 {
                    visit(-dj);
                }
            }
        }
        (best.0 * g.resolution(), best.1)
    }
}

/// The distance, in cells, from grid point `q` to the square [col, col+1] × [row, row+1].
fn square_distance(q: C64, row: isize, col: isize) -> f64 {
    let (x0, y0) = (col as f64, row as f64);
    let dx = (x0 - q.re).max(q.re - x0 - 1.0).max(0.0);
    let dy = (y0 - q.im).max(q.im - y0 - 1.0).max(0.0);
    dx.hypot(dy)
}

/// The exact distance from world point `p` to the blocked cells of `grid` (0 inside one and
/// outside the image). Computes the whole transform: for many points, use
/// [`DistanceField::compute`] once and [`DistanceField::distance_to_blocked`].
pub fn distance_to_blocked(grid: &OccupancyGrid, p: C64) -> f64 {
    DistanceField::compute(grid).distance_to_blocked(p)
}
