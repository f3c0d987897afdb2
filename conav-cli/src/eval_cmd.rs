//! `conav eval`: T and T′ at the points of a CSV file, as CSV on stdout.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::PathBuf;

use anyhow::{Result, bail};
use conav::transform::MapValue;

use crate::csv::read_points;
use crate::map_cmd::{build_map_for, load_scene};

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
}

pub fn run(args: &EvalArgs) -> Result<()> {
    let scene = load_scene(&args.scene)?;
    let rows = read_points(&args.points)?;
    let map = build_map_for(&scene, &args.scene, args.nodes)?;
    let zs: Vec<_> = rows.iter().map(|&(_, z)| z).collect();
    let values = map.eval_batch(&zs);
    // Everything is evaluated before anything is written: a bad row leaves no partial output.
    let mut out = String::with_capacity(64 * rows.len() + 32);
    out.push_str("x,y,Tx,Ty,dTx,dTy\n");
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
