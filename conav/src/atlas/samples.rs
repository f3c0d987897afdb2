//! Synthetic buildings for the atlas's tests and benchmarks: a two-room dumbbell, a corridor
//! with three rooms behind 0.9 m doors and a hospital wing of eight rooms (issue 10's plans).

use crate::C64;
use crate::occupancy::paint::Canvas;
use crate::occupancy::{Cell, OccupancyGrid};

/// Cell side of the samples, metres.
pub const RESOLUTION: f64 = 0.05;
/// Wall thickness, metres.
pub const WALL: f64 = 0.1;
/// Door width, metres.
pub const DOOR: f64 = 0.9;

/// Two 4.45 m × 4 m rooms side by side, [0, 9] × [0, 4], joined by a 0.9 m door in the wall at
/// x = 4.5 (door y ∈ [1.55, 2.45]).
pub fn dumbbell() -> OccupancyGrid {
    let p = C64::new;
    let mut c = Canvas::new(p(-0.5, -0.5), p(9.5, 4.5), RESOLUTION, Cell::Unknown);
    c.rect(p(0.0, 0.0), p(9.0, 4.0), Cell::Free)
        .frame(p(0.0, 0.0), p(9.0, 4.0), WALL, Cell::Occupied)
        .rect(p(4.45, 0.0), p(4.55, 1.55), Cell::Occupied)
        .rect(p(4.45, 2.45), p(4.55, 4.0), Cell::Occupied);
    c.into_grid()
}

/// A 15 m × 10 m floor: a corridor y ∈ [0.1, 2.5] along the south, three 5 m rooms above it
/// behind 0.9 m doors centred at x = 2.5, 7.5, 12.5; a table in the west room, a shelf on the
/// middle room's north wall, a round pillar in the east room.
pub fn three_rooms() -> OccupancyGrid {
    let p = C64::new;
    let mut c = Canvas::new(p(-0.5, -0.5), p(15.5, 10.5), RESOLUTION, Cell::Unknown);
    c.rect(p(0.0, 0.0), p(15.0, 10.0), Cell::Free).frame(
        p(0.0, 0.0),
        p(15.0, 10.0),
        WALL,
        Cell::Occupied,
    );
    let half = DOOR / 2.0;
    let mut x = 0.0;
    for door in [2.5, 7.5, 12.5] {
        c.rect(p(x, 2.5), p(door - half, 2.6), Cell::Occupied);
        x = door + half;
    }
    c.rect(p(x, 2.5), p(15.0, 2.6), Cell::Occupied)
        .rect(p(4.95, 2.5), p(5.05, 10.0), Cell::Occupied)
        .rect(p(9.95, 2.5), p(10.05, 10.0), Cell::Occupied)
        .rect(p(1.5, 6.0), p(3.0, 7.0), Cell::Occupied)
        .rect(p(5.8, 9.3), p(8.8, 9.9), Cell::Occupied)
        .disk(p(11.8, 6.5), 0.3, Cell::Occupied);
    c.into_grid()
}

/// A 28 m × 12 m hospital wing: a 2 m corridor y ∈ [5.05, 6.95] along its length, four 7 m
/// rooms on each side behind 1.0 m doors centred at x = 3.5, 10.5, 17.5, 24.5.
pub fn hospital_wing() -> OccupancyGrid {
    let p = C64::new;
    let mut c = Canvas::new(p(-0.5, -0.5), p(28.5, 12.5), RESOLUTION, Cell::Unknown);
    c.rect(p(0.0, 0.0), p(28.0, 12.0), Cell::Free).frame(
        p(0.0, 0.0),
        p(28.0, 12.0),
        WALL,
        Cell::Occupied,
    );
    let half = 0.5;
    for (lo, hi) in [(4.95, 5.05), (6.95, 7.05)] {
        let mut x = 0.0;
        for door in [3.5, 10.5, 17.5, 24.5] {
            c.rect(p(x, lo), p(door - half, hi), Cell::Occupied);
            x = door + half;
        }
        c.rect(p(x, lo), p(28.0, hi), Cell::Occupied);
    }
    for x in [7.0, 14.0, 21.0] {
        c.rect(p(x - 0.05, 0.0), p(x + 0.05, 5.0), Cell::Occupied)
            .rect(p(x - 0.05, 7.0), p(x + 0.05, 12.0), Cell::Occupied);
    }
    c.into_grid()
}
