//! `conav eval`: T and T′ at the points of a CSV file, as CSV on stdout.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::PathBuf;

use anyhow::{Result, bail};
use conav::transform::MapValue;

use crate::csv::read_points;
use crate::map_cmd::{load_scene, obtain_map};

#[derive(clap::Args, Debug)]
pub struct EvalArgs {
    /// Scene file (TOML).
    pub scene: PathBuf,
    /// CSV file of points: `x,y` rows, an optional header line.
    #[arg(long)]
    pub points: PathBuf,
    /// Expert override: nodes per boundary.
    #[arg(long)]
    pub nodes: Option<usize>,
    /// Use a map saved by `conav map --save` instead of building it.
    #[arg(long)]
    pub map: Option<PathBuf>,
    /// Map back: the points are in the sphere world; print T⁻¹ and its derivative
    /// (columns x,y,Tinvx,Tinvy,dTinvx,dTinvy).
    #[arg(long)]
    pub inverse: bool,
}

pub fn run(args: &EvalArgs) -> Result<()> {
    let scene = load_scene(&args.scene)?;
    let rows = read_points(&args.points)?;
    let map = obtain_map(&scene, &args.scene, args.map.as_deref(), args.nodes)?;
    let zs: Vec<_> = rows.iter().map(|&(_, z)| z).collect();
    let values: Vec<Result<MapValue, String>> = if args.inverse {
        map.eval_inverse_batch(&zs)
            .into_iter()
            .map(|r| {
                r.map(|v| MapValue { w: v.z, dw: v.dz })
                    .map_err(|e| e.to_string())
            })
            .collect()
    } else {
        map.eval_batch(&zs)
            .into_iter()
            .map(|r| r.map_err(|e| e.to_string()))
            .collect()
    };
    // Everything is evaluated before anything is written: a bad row leaves no partial output.
    let mut out = String::with_capacity(64 * rows.len() + 32);
    out.push_str(if args.inverse {
        "x,y,Tinvx,Tinvy,dTinvx,dTinvy\n"
    } else {
        "x,y,Tx,Ty,dTx,dTy\n"
    });
    for ((line, z), value) in rows.iter().zip(values) {
        match value {
            Ok(MapValue { w, dw }) => {
                writeln!(
                    out,
                    "{},{},{},{},{},{}",
                    z.re, z.im, w.re, w.im, dw.re, dw.im
                )
                .expect("write to String");
            }
            Err(e) => bail!("{}, line {line}: {e}", args.points.display()),
        }
    }
    let stdout = std::io::stdout();
    let mut lock = stdout.lock();
    lock.write_all(out.as_bytes())?;
    lock.flush()?;
    Ok(())
}
