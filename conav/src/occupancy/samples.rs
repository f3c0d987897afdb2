//! Sample grid maps: the shipped office floor plan (`scenes/office/office.pgm` is this map
//! saved) and a room of scattered obstacles of any count for tests and benchmarks.
//!
//! Both are drawn deterministically with [`Canvas`] at 5 cm, in metres, in the map_saver
//! convention: free inside the building, occupied walls and furniture, unknown outside.
//! Every passage is at least 0.8 m wide, and the free space is one connected region.

use super::paint::Canvas;
use super::{Cell, OccupancyGrid};
use crate::C64;

/// The resolution of the sample maps, metres per cell (map_saver's usual 5 cm).
pub const RESOLUTION: f64 = 0.05;

/// The office building's outer wall: from (0, 0) to (10, 7), this thick, inside the map
/// from (−0.5, −0.5) to (10.5, 7.5).
pub const OFFICE_WALL: f64 = 0.15;

/// The middle of the letter C (a reception counter open to the east): a start point with
/// 0.55 m to the counter on every side.
pub const OFFICE_INSIDE_C: C64 = C64::new(2.0, 4.8);

/// A goal on the open floor between the desks.
pub const OFFICE_GOAL: C64 = C64::new(4.6, 3.4);

/// Start points with at least 0.5 m to the nearest wall or furniture: inside the C, in the
/// meeting room, in the south-west corner, in the east corridor.
pub const OFFICE_STARTS: [C64; 4] = [
    OFFICE_INSIDE_C,
    C64::new(7.2, 5.9),
    C64::new(0.8, 0.8),
    C64::new(9.3, 3.0),
];

/// The specks of noise drawn into the office map (1–2 cells each), as cell-centre points.
pub const OFFICE_SPECKS: [C64; 4] = [
    C64::new(3.025, 3.025),
    C64::new(5.025, 6.325),
    C64::new(7.525, 2.625),
    C64::new(0.625, 2.625),
];

/// The office floor plan, 220 × 160 cells at 5 cm:
///
/// ```text
///  y=7 ┌──────────────────────────────┬───────────────┐
///      │   ╭──╮ C (reception,          │ meeting room  │
///      │  (  ○  mouth east)  [desk A]  │     ( ○ )     │
///      │   ╰──╯                        └──────┐  door  │
///      │                 · goal                         │
///      │  ■ pillar       [desk B]    ● pillar  [desk C] │
///  y=0 └────────────────────────────────────────────────┘
///     x=0                                             x=10
/// ```
///
/// * outer wall 0.15 m thick around (0, 0)–(10, 7); unknown outside it;
/// * meeting-room wall from the north wall down x ∈ [6.5, 6.65] to y = 4.5, then east to
///   x = 7.3 (a wide opening, 2.55 m, between x = 7.3 and the east wall: a narrow door would
///   make the room a conformal cavity where |T′| ~ 1e-6);
/// * C: centre (2.0, 4.8), outer radius 0.8, thickness 0.25, mouth 0.8 m wide facing east;
/// * desk A [3.8, 5.4] × [4.6, 5.4], desk B [3.8, 5.4] × [1.4, 2.2], desk C [8.2, 9.0] ×
///   [1.0, 2.4], square pillar [1.0, 1.4] × [1.4, 1.8], round pillar r = 0.25 at (6.8, 1.6),
///   round table r = 0.5 at (8.4, 5.5);
/// * specks of noise ([`OFFICE_SPECKS`]) that speck removal drops.
pub fn office() -> OccupancyGrid {
    let p = C64::new;
    let mut c = Canvas::new(p(-0.5, -0.5), p(10.5, 7.5), RESOLUTION, Cell::Unknown);
    c.rect(p(0.0, 0.0), p(10.0, 7.0), Cell::Free)
        .frame(p(0.0, 0.0), p(10.0, 7.0), OFFICE_WALL, Cell::Occupied)
        // Meeting room: the wall hangs from the north wall.
        .rect(p(6.5, 4.5), p(6.65, 6.9), Cell::Occupied)
        .rect(p(6.5, 4.5), p(7.3, 4.65), Cell::Occupied)
        .letter_c(OFFICE_INSIDE_C, 0.8, 0.25, 0.8, 0.0, Cell::Occupied)
        .rect(p(3.8, 4.6), p(5.4, 5.4), Cell::Occupied)
        .rect(p(3.8, 1.4), p(5.4, 2.2), Cell::Occupied)
        .rect(p(8.2, 1.0), p(9.0, 2.4), Cell::Occupied)
        .rect(p(1.0, 1.4), p(1.4, 1.8), Cell::Occupied)
        .disk(p(6.8, 1.6), 0.25, Cell::Occupied)
        .disk(p(8.4, 5.5), 0.5, Cell::Occupied);
    // Noise: single cells and a diagonal pair, well away from everything else.
    let d = C64::new(RESOLUTION, RESOLUTION);
    for (k, &s) in OFFICE_SPECKS.iter().enumerate() {
        c.rect(s - d / 2.0, s + d / 2.0, Cell::Occupied);
        if k % 2 == 1 {
            c.rect(s + d / 2.0, s + 1.5 * d, Cell::Occupied);
        }
    }
    c.into_grid()
}

/// A room with `count` obstacles (disks and rectangles of different sizes, alternating) on a
/// jittered lattice with 2 m spacing, ⌈√count⌉ columns: at least 0.8 m between obstacles and
/// 0.85 m to the walls. The room's free interior runs from (−0.4, −0.4) to
/// (2·columns + 0.4, 2·rows + 0.4), lattice points at (1 + 2i, 1 + 2j). Deterministic.
pub fn scattered_obstacles(count: usize) -> OccupancyGrid {
    let columns = (count as f64).sqrt().ceil().max(1.0) as usize;
    let rows = count.div_ceil(columns).max(1);
    let p = C64::new;
    let (lo, hi) = (
        p(-0.4, -0.4),
        p(2.0 * columns as f64 + 0.4, 2.0 * rows as f64 + 0.4),
    );
    let wall = C64::new(OFFICE_WALL, OFFICE_WALL);
    let margin = C64::new(0.5, 0.5);
    let mut c = Canvas::new(
        lo - wall - margin,
        hi + wall + margin,
        RESOLUTION,
        Cell::Unknown,
    );
    c.rect(lo - wall, hi + wall, Cell::Free).frame(
        lo - wall,
        hi + wall,
        OFFICE_WALL,
        Cell::Occupied,
    );
    for k in 0..count {
        let (i, j) = (k % columns, k / columns);
        let u = |salt: u64| unit(k as u64 * 4 + salt);
        let center =
            p(1.0 + 2.0 * i as f64, 1.0 + 2.0 * j as f64) + p(0.2 * u(0) - 0.1, 0.2 * u(1) - 0.1);
        if k % 2 == 0 {
            c.disk(center, 0.2 + 0.25 * u(2), Cell::Occupied);
        } else {
            let half = p(0.15 + 0.3 * u(2), 0.15 + 0.3 * u(3));
            c.rect(center - half, center + half, Cell::Occupied);
        }
    }
    c.into_grid()
}

/// A deterministic number in [0, 1) from `k` (splitmix64), so the map needs no RNG crate.
fn unit(k: u64) -> f64 {
    let mut z = k.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64
}
