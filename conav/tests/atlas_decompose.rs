//! The decomposition on the synthetic buildings: rooms stay behind their doors (a room's piece
//! never floods along the walls outside its door), every chart builds, tiny pieces are merged,
//! and a workspace one chart serves stays one piece.

use conav::C64;
use conav::atlas::{Atlas, AtlasParams, samples};

/// The hospital wing: each of its eight rooms is one piece with exactly one door, at the
/// room's door; every chart builds to 1e-13. (Regression: the watershed once labelled cells
/// by the basin of highest peak, so each south room flooded through its door along the
/// corridor's south wall, and its chart — a room with a long sliver — failed in sweep 2.)
#[test]
fn wing_rooms_have_one_door_each_and_every_chart_builds() {
    let grid = samples::hospital_wing();
    let atlas = Atlas::build(&grid, 0.2, &AtlasParams::default()).unwrap();
    assert!(atlas.failed.is_empty(), "not built: {:?}", atlas.failed);
    let dec = &atlas.decomposition;
    let mut rooms = 0;
    for (i, p) in dec.pieces.iter().enumerate() {
        let in_room = p.peak.im < 4.9 || p.peak.im > 7.1;
        if !in_room {
            continue;
        }
        rooms += 1;
        let doors: Vec<C64> = dec
            .doors
            .iter()
            .filter(|d| d.a == i || d.b == i)
            .map(|d| d.midpoint)
            .collect();
        assert_eq!(
            doors.len(),
            1,
            "room piece {i} at {}: doors {doors:?}",
            p.peak
        );
        // Doors centred at x = 3.5 + 7k in the walls y ∈ [4.95, 5.05] and [6.95, 7.05].
        let k = ((doors[0].re - 3.5) / 7.0).round();
        let wall = if p.peak.im < 5.0 { 5.0 } else { 7.0 };
        let off = doors[0] - C64::new(3.5 + 7.0 * k, wall);
        assert!(off.norm() < 0.1, "room piece {i}: door at {}", doors[0]);
    }
    assert_eq!(rooms, 8, "room pieces");
    for c in &atlas.charts {
        assert!(
            c.report.best_change < 1e-13,
            "chart {} reached {:.2e}",
            c.piece,
            c.report.best_change
        );
    }
}
