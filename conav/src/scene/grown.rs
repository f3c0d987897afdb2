//! `[workspace] robot_radius`: the region of a disk robot's centre — every obstacle grown and
//! the outer boundary shrunk by the radius ([`crate::geometry::offset`]). Where grown
//! boundaries meet (obstacles merging, or closing on the outer boundary), the original region
//! is rasterised ([`crate::occupancy::rasterize`], cells of ≤ r/3) and its free space around
//! the goal, the starts and the centre traced at the robot radius
//! ([`crate::occupancy::grid_workspace`]): merged obstacles become one boundary, and passages
//! too narrow for the robot close.

use super::error::SceneProblem;
use crate::C64;
use crate::geometry::{GeometryError, Region, Shape, offset};
use crate::occupancy::{FreeSpaceParams, GridParams, GridWorkspace, grid_workspace, rasterize};

/// Cells per region diameter at least, when merging (finer cells cost nodes: σ is 4 cells).
const MERGE_CELLS_PER_DIAMETER: f64 = 400.0;

/// The region for a robot of radius `r` among `outer` and `obstacles`, with the grid it was
/// traced on when grown boundaries had to be merged.
pub(crate) fn grown_region(
    outer: Shape,
    obstacles: Vec<Shape>,
    r: f64,
    seeds: &[(String, C64)],
) -> Result<(Region, Option<Box<GridWorkspace>>), SceneProblem> {
    let grow = |shape: &Shape, field: String, distance: f64| -> Result<Shape, SceneProblem> {
        offset(shape, shape.kind(), distance)
            .map(Shape::from)
            .map_err(|error| SceneProblem::Shape { field, error })
    };
    let grown_outer = grow(&outer, "workspace.boundary".to_string(), -r)?;
    let grown = obstacles
        .iter()
        .enumerate()
        .map(|(i, o)| grow(o, format!("obstacles[{i}]"), r))
        .collect::<Result<Vec<_>, _>>()?;
    let error = match Region::new(grown_outer, grown) {
        Ok(region) => return Ok((region, None)),
        Err(error) => error,
    };
    let meet = matches!(
        error,
        GeometryError::ObstaclesOverlap { .. }
            | GeometryError::TooClose { .. }
            | GeometryError::NestedObstacles { .. }
            | GeometryError::CrossesOuter { .. }
            | GeometryError::OutsideOuter { .. }
    );
    if !meet || seeds.is_empty() {
        return Err(SceneProblem::Grown {
            robot_radius: r,
            error,
        });
    }
    // The original shapes must form a valid region themselves.
    let original = Region::new(outer, obstacles).map_err(SceneProblem::Geometry)?;
    let resolution = (r / 3.0).min(original.diameter() / MERGE_CELLS_PER_DIAMETER);
    let grid = rasterize(&original, resolution);
    let params = GridParams {
        smoothing: None,
        // Every rasterised cell is a real obstacle: no speck removal.
        free_space: FreeSpaceParams {
            min_speck_cells: 0,
            ..FreeSpaceParams::default()
        },
    };
    let space = grid_workspace(&grid, r, seeds, &params).map_err(|merge| SceneProblem::Merged {
        robot_radius: r,
        grown: Box::new(error),
        merge: Box::new(merge),
    })?;
    let region = space.region("merged").map_err(SceneProblem::Geometry)?;
    Ok((region, Some(Box::new(space))))
}
