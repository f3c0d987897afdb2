//! Writes the shipped office map: `office.pgm` (binary PGM, map_saver's values: 254 free,
//! 0 occupied, 205 unknown) and `office.yaml` (map_server metadata) into the given folder.
//!
//! The floor plan is `conav::occupancy::samples::office` (deterministic), so the files are
//! byte-identical on every run and the tests check the committed ones against it.
//!
//! ```text
//! cargo run --release -p conav --example make_office_map -- scenes/office
//! ```
//!
//! A second argument writes one of the synthetic buildings of `conav::atlas::samples`
//! instead (`three-rooms`, `hospital-wing`, `dumbbell`) as `<name>.pgm` and `<name>.yaml`:
//!
//! ```text
//! cargo run --release -p conav --example make_office_map -- scenes/three-rooms three-rooms
//! ```

use conav::occupancy::{Cell, CellIndex, OccupancyGrid, samples};
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = PathBuf::from(std::env::args().nth(1).ok_or(
        "usage: make_office_map <output folder> [office|three-rooms|hospital-wing|dumbbell]",
    )?);
    std::fs::create_dir_all(&dir)?;
    let (name, grid, about) = match std::env::args().nth(2).as_deref() {
        None | Some("office") => (
            "office",
            samples::office(),
            "# The conav office floor plan (conav/examples/make_office_map.rs): a 10 m × 7 m\n\
             # building with a meeting room, a C-shaped reception counter and furniture.\n",
        ),
        Some("three-rooms") => (
            "three-rooms",
            conav::atlas::samples::three_rooms(),
            "# A 15 m × 10 m plan (conav/examples/make_office_map.rs): a corridor with three\n\
             # rooms above it behind 0.9 m doors, a table, a shelf and a pillar.\n",
        ),
        Some("hospital-wing") => (
            "hospital-wing",
            conav::atlas::samples::hospital_wing(),
            "# A hospital wing (conav/examples/make_office_map.rs): a 2 m × 26 m corridor with\n\
             # eight rooms off it behind 1.0 m doors.\n",
        ),
        Some("dumbbell") => (
            "dumbbell",
            conav::atlas::samples::dumbbell(),
            "# Two rooms joined by one door (conav/examples/make_office_map.rs).\n",
        ),
        Some(other) => {
            return Err(format!(
                "unknown map {other:?}: office, three-rooms, hospital-wing or dumbbell"
            )
            .into());
        }
    };
    let (image, meta) = (format!("{name}.pgm"), format!("{name}.yaml"));
    std::fs::write(dir.join(&image), pgm(&grid))?;
    std::fs::write(dir.join(&meta), yaml(&grid, &image, about))?;
    println!(
        "wrote {} and {} ({}×{} cells at {} m)",
        dir.join(&image).display(),
        dir.join(&meta).display(),
        grid.width(),
        grid.height(),
        grid.resolution()
    );
    Ok(())
}

/// The grid as a binary PGM, top row first (the grid's last row).
fn pgm(grid: &OccupancyGrid) -> Vec<u8> {
    let mut bytes = format!("P5\n{} {}\n255\n", grid.width(), grid.height()).into_bytes();
    for row in (0..grid.height()).rev() {
        for col in 0..grid.width() {
            bytes.push(match grid.cell(CellIndex::new(row, col)) {
                Cell::Free => 254,
                Cell::Occupied => 0,
                Cell::Unknown => 205,
            });
        }
    }
    bytes
}

/// map_server metadata with the default thresholds written out, as map_saver does.
fn yaml(grid: &OccupancyGrid, image: &str, about: &str) -> String {
    let o = grid.origin();
    format!(
        "{about}\
         image: {image}\n\
         resolution: {}\n\
         origin: [{:?}, {:?}, {:?}]\n\
         negate: 0\n\
         occupied_thresh: {}\n\
         free_thresh: {}\n\
         mode: trinary\n",
        grid.resolution(),
        o.re,
        o.im,
        grid.yaw(),
        conav::scene::DEFAULT_OCCUPIED_THRESH,
        conav::scene::DEFAULT_FREE_THRESH,
    )
}
