//! `conav eval`: T and T′ at the points of a CSV file, as CSV on stdout.
//!
//! Numbers are written in Rust's shortest round-trip form, in scientific notation
//! (`-2.606e-16`) below 1e-3 and from 1e7 on in magnitude. With `--outside mark` points outside
//! the workspace (or, for `--inverse`, the sphere world) get a row too: a `location` column says
//! where each point is and the value columns of outside rows are empty.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::PathBuf;

use anyhow::{Result, bail};
use conav::conformal::InverseError;
use conav::transform::{BoundaryRole, EvalError, MapValue};

use crate::csv::read_points;
use crate::map_cmd::load_scene;

#[derive(clap::Args, Debug)]
pub struct EvalArgs {
    /// Scene file (TOML).
    pub scene: PathBuf,
    /// CSV file of points: `x,y` rows, an optional header line.
    #[arg(long)]
    pub points: PathBuf,
    /// Expert override: nodes per boundary, a power of two from 16 to 4096 (as `nodes` in a
    /// scene).
    #[arg(long, value_parser = crate::map_cmd::parse_nodes)]
    pub nodes: Option<usize>,
    /// Use a map saved by `conav map --save` instead of building it.
    #[arg(long)]
    pub map: Option<PathBuf>,
    /// Map back: the points are in the sphere world; print T⁻¹ and its derivative
    /// (columns x,y,Tinvx,Tinvy,dTinvx,dTinvy).
    #[arg(long)]
    pub inverse: bool,
    /// What to do with points outside the workspace (sphere world for `--inverse`): `error`
    /// fails the whole batch naming the first such line; `mark` adds a `location` column
    /// (`inside`, `outside_outer`, `inside_obstacles[i]`) and leaves the value columns of
    /// outside points empty.
    #[arg(long, value_enum, default_value_t = Outside::Error)]
    pub outside: Outside,
}

/// `--outside`: the policy for points outside the domain of the map.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outside {
    Error,
    Mark,
}

/// One point's result: a value, a point outside the map's domain (beyond the outer boundary or
/// in an obstacle), or an error.
enum Row {
    Value(MapValue),
    Outside(BoundaryRole, String),
    Failed(String),
}

/// A number in shortest round-trip form, scientific when tiny or huge.
pub fn number(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || (1e-3..1e7).contains(&a) || !x.is_finite() {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

fn location(role: BoundaryRole) -> String {
    match role {
        BoundaryRole::Outer => "outside_outer".to_string(),
        BoundaryRole::Obstacle(i) => format!("inside_obstacles[{i}]"),
    }
}

pub fn run(args: &EvalArgs) -> Result<()> {
    let scene = load_scene(&args.scene)?;
    let rows = read_points(&args.points)?;
    let world =
        crate::atlas_out::obtain_world(&scene, &args.scene, args.map.as_deref(), args.nodes)?;
    let zs: Vec<_> = rows.iter().map(|&(_, z)| z).collect();
    let map = match world {
        crate::atlas_out::World::Map(map) => map,
        crate::atlas_out::World::Atlas(atlas) => return eval_on_atlas(args, &atlas, &rows, &zs),
    };
    let values: Vec<Row> = if args.inverse {
        map.eval_inverse_batch(&zs)
            .into_iter()
            .map(|r| match r {
                Ok(v) => Row::Value(MapValue { w: v.z, dw: v.dz }),
                Err(e @ InverseError::OutsideSphereWorld { boundary, .. }) => {
                    Row::Outside(boundary, e.to_string())
                }
                Err(e) => Row::Failed(e.to_string()),
            })
            .collect()
    } else {
        map.eval_batch(&zs)
            .into_iter()
            .map(|r| match r {
                Ok(v) => Row::Value(v),
                Err(e @ EvalError::OutsideWorkspace { boundary, .. }) => {
                    Row::Outside(boundary, e.to_string())
                }
                Err(e) => Row::Failed(e.to_string()),
            })
            .collect()
    };
    let mark = args.outside == Outside::Mark;
    // Everything is evaluated before anything is written: a bad row leaves no partial output.
    let mut out = String::with_capacity(64 * rows.len() + 32);
    out.push_str(if args.inverse {
        "x,y,Tinvx,Tinvy,dTinvx,dTinvy"
    } else {
        "x,y,Tx,Ty,dTx,dTy"
    });
    out.push_str(if mark { ",location\n" } else { "\n" });
    let file = args.points.display();
    for ((line, z), value) in rows.iter().zip(values) {
        let (x, y) = (number(z.re), number(z.im));
        match value {
            Row::Value(MapValue { w, dw }) => {
                let values = [w.re, w.im, dw.re, dw.im].map(number).join(",");
                let tail = if mark { ",inside" } else { "" };
                writeln!(out, "{x},{y},{values}{tail}").expect("write to String");
            }
            Row::Outside(role, _) if mark => {
                writeln!(out, "{x},{y},,,,,{}", location(role)).expect("write to String");
            }
            Row::Outside(_, e) => bail!(
                "{file}, line {line}: {e} (`--outside mark` writes such points as marked rows)"
            ),
            Row::Failed(e) => bail!("{file}, line {line}: {e}"),
        }
    }
    let stdout = std::io::stdout();
    let mut lock = stdout.lock();
    lock.write_all(out.as_bytes())?;
    lock.flush()?;
    Ok(())
}

/// `eval` on an atlas: `x,y,chart,Tx,Ty,dTx,dTy` — the chart holding the point deepest and its
/// T, T′ (each chart maps onto its own circle domain). `--inverse` needs one map.
fn eval_on_atlas(
    args: &EvalArgs,
    atlas: &conav::atlas::Atlas,
    rows: &[(usize, conav::C64)],
    zs: &[conav::C64],
) -> Result<()> {
    if args.inverse {
        bail!(
            "{}: --inverse needs one map, and this scene is covered by an atlas of charts (each chart has its own sphere world): set workspace.atlas = \"off\"",
            args.scene.display()
        );
    }
    let mark = args.outside == Outside::Mark;
    let mut out = String::with_capacity(64 * rows.len() + 32);
    out.push_str("x,y,chart,Tx,Ty,dTx,dTy");
    out.push_str(if mark { ",location\n" } else { "\n" });
    let file = args.points.display();
    for ((line, z), value) in rows.iter().zip(crate::atlas_out::eval_atlas(atlas, zs)) {
        let (x, y) = (number(z.re), number(z.im));
        match value {
            Some((chart, Ok(MapValue { w, dw }))) => {
                let values = [w.re, w.im, dw.re, dw.im].map(number).join(",");
                let tail = if mark { ",inside" } else { "" };
                writeln!(out, "{x},{y},{chart},{values}{tail}").expect("write to String");
            }
            Some((chart, Err(e))) => bail!("{file}, line {line}: chart {chart}: {e}"),
            None if mark => {
                writeln!(out, "{x},{y},,,,,,outside_charts").expect("write to String");
            }
            None => bail!(
                "{file}, line {line}: ({x}, {y}) lies in no chart of the atlas (outside the robot's free space, or in a piece whose chart could not be built) (`--outside mark` writes such points as marked rows)"
            ),
        }
    }
    let stdout = std::io::stdout();
    let mut lock = stdout.lock();
    lock.write_all(out.as_bytes())?;
    lock.flush()?;
    Ok(())
}
