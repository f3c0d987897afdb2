//! `conav map`: build a scene's conformal map and report on it (human summary or JSON).

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use conav::conformal::{ConformalMap, KoebeError, KoebeParams, KoebeReport, MapError, NodeCount};
use conav::mission::Timing;
use conav::mission::atlas::AtlasPlan;
use conav::scene::Scene;
use conav::transform::BoundaryRole;
use serde_json::{Value, json};

use crate::progress::BuildProgress;

#[derive(clap::Args, Debug)]
pub struct MapArgs {
    /// Scene file (TOML).
    pub scene: PathBuf,
    /// Print the report as one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Expert override: nodes per boundary, a power of two from 16 to 4096 (as `nodes` in a
    /// scene); disables automatic refinement.
    #[arg(long, value_parser = parse_nodes)]
    pub nodes: Option<usize>,
    /// Also measure evaluation times on this machine (T and T′, the inside check, a control
    /// query, the inverse; medians of repeated runs, about a second); with `--json` as
    /// `eval_ns`, `checked_eval_ns`, `query_ns` and `inverse_ns`.
    #[arg(long)]
    pub timing: bool,
    /// Save the built map to this file (versioned JSON with the geometry's fingerprint), for
    /// `--map` on `eval` and `simulate`.
    #[arg(long)]
    pub save: Option<PathBuf>,
    /// Also draw the boundaries after each step of the first sweep (the paper's Fig. 1) and a
    /// polar grid with its image into this directory (SVG and PNG).
    #[arg(long)]
    pub figure: Option<PathBuf>,
}

pub fn run(args: &MapArgs) -> Result<()> {
    let scene = load_scene(&args.scene)?;
    if let Some(plan) = conav::mission::atlas::plan_atlas(&scene) {
        return run_atlas(args, &scene, plan);
    }
    if let Some(dir) = &args.figure {
        let mut staged = crate::output::Staged::default();
        let map = crate::figures_out::add_sweep_figures(
            &mut staged,
            &scene,
            &params(&scene, args.nodes),
            "",
        )
        .with_context(|| format!("building the map of {}", args.scene.display()))?;
        let written = staged.commit(dir)?;
        if args.json {
            println!("{}", report_json(map.report()));
        } else {
            print_summary(&scene, map.report());
            println!("wrote {} figure files to {}", written.len(), dir.display());
        }
        return Ok(());
    }
    let built = build_map(&scene, args.nodes);
    match built {
        Ok(map) => {
            if let Some(file) = &args.save {
                map.save(file)
                    .with_context(|| format!("saving the map to {}", file.display()))?;
            }
            let timing = if args.timing {
                Some(measure(&scene, &map)?)
            } else {
                None
            };
            if args.json {
                let mut v = report_json(map.report());
                if let Some(timing) = &timing {
                    v["eval_ns"] = json!(timing.eval_ns);
                    v["checked_eval_ns"] = json!(timing.checked_eval_ns);
                    v["query_ns"] = json!(timing.query_ns);
                    v["inverse_ns"] = json!(timing.inverse_ns);
                }
                v["compact"] = conav::report::compact_json(&map);
                if let Some(grid) = conav::report::grid_json(&scene) {
                    v["occupancy"] = grid;
                }
                println!("{v}");
            } else {
                print_summary(&scene, map.report());
                print_compact(&map);
                if let Some(timing) = &timing {
                    println!(
                        "on this machine: (T, T′) {:.0} ns, with the inside check {:.0} ns, control query {:.0} ns, inverse {:.0} ns (medians)",
                        timing.eval_ns, timing.checked_eval_ns, timing.query_ns, timing.inverse_ns
                    );
                }
                if let Some(file) = &args.save {
                    println!("saved the map to {}", file.display());
                }
            }
            Ok(())
        }
        Err(MapError::Koebe(KoebeError::NoConvergence { report, tolerance })) => {
            if args.json {
                println!("{}", report_json(&report));
            }
            Err(KoebeError::NoConvergence { report, tolerance }.into())
        }
        Err(e) => Err(e.into()),
    }
}

/// `conav map` on a scene covered by an atlas: every chart built and reported.
fn run_atlas(args: &MapArgs, scene: &Scene, plan: AtlasPlan) -> Result<()> {
    for (flag, given) in [
        ("--figure", args.figure.is_some()),
        ("--timing", args.timing),
    ] {
        if given {
            anyhow::bail!(
                "{}: this scene is covered by an atlas of charts, and {flag} works on one map \
                 (set workspace.atlas = \"off\" for one map; `conav simulate` draws the atlas)",
                args.scene.display()
            );
        }
    }
    let atlas = crate::atlas_out::obtain_atlas(plan, &args.scene, None, args.nodes)?;
    if let Some(file) = &args.save {
        atlas
            .save(file)
            .with_context(|| format!("saving the atlas to {}", file.display()))?;
    }
    if args.json {
        let mut v = conav::report::atlas_json(&atlas);
        if let Some(grid) = conav::report::grid_json(scene) {
            v["occupancy"] = grid;
        }
        println!("{v}");
    } else {
        crate::atlas_out::print_atlas(scene, &atlas);
        if let Some(file) = &args.save {
            println!(
                "saved the atlas ({} charts) to {}",
                atlas.charts.len(),
                file.display()
            );
        }
    }
    Ok(())
}

fn print_compact(map: &ConformalMap) {
    let report = map.compact_report();
    let (forward, inverse) = map.composed().compact().cells();
    let agreement = report.agreement.as_ref().map_or(String::new(), |a| {
        format!(", within {:.1e} of the composition", a.value())
    });
    println!(
        "fast evaluator: {} of {} nodes{agreement}",
        report.kept_nodes(),
        report.built_nodes()
    );
    for (what, cells) in [("workspace", forward), ("sphere world", inverse)] {
        if let Some(c) = cells {
            println!(
                "  quadtree over the {what}: {} cells, ≤ {} nodes summed directly per point, the rest by one series; {:.1} MB",
                c.leaf_count(),
                c.max_near_nodes(),
                c.bytes() as f64 / 1e6
            );
        }
    }
}

/// `--nodes`: the rule of `nodes` in a scene file (a power of two from 16 to 4096).
pub fn parse_nodes(text: &str) -> Result<usize, String> {
    let (lo, hi) = (conav::scene::MIN_NODES, conav::scene::MAX_NODES);
    text.parse::<usize>()
        .ok()
        .filter(|n| n.is_power_of_two() && (lo..=hi).contains(n))
        .ok_or_else(|| format!("{text:?} is not a power of two from {lo} to {hi}"))
}

pub fn load_scene(path: &Path) -> Result<Scene> {
    Scene::load(path).map_err(anyhow::Error::from)
}

/// Median evaluation times of `map` on this machine; the control query at the scene's goal,
/// else at z_c.
pub fn measure(scene: &Scene, map: &ConformalMap) -> Result<Timing> {
    let goal = scene
        .navigation
        .map(|n| n.goal)
        .unwrap_or(map.report().center);
    let k = scene
        .navigation
        .map(|n| n.k)
        .unwrap_or(conav::scene::DEFAULT_K);
    let k = conav::mission::exponent_from_spec(k)?;
    conav::mission::timing::measure(map, goal, k).context("measuring evaluation time")
}

/// The scene's map: loaded from `saved` (checked against the scene's geometry) or built.
pub fn obtain_map(
    scene: &Scene,
    path: &Path,
    saved: Option<&Path>,
    nodes: Option<usize>,
) -> Result<ConformalMap> {
    match saved {
        Some(file) => ConformalMap::load(file, &scene.region)
            .with_context(|| format!("loading the map {} for {}", file.display(), path.display())),
        None => build_map_for(scene, path, nodes),
    }
}

/// Iteration parameters from the scene, with an optional command-line node override.
pub fn params(scene: &Scene, nodes: Option<usize>) -> KoebeParams {
    let mut params = KoebeParams::default();
    if let Some(tol) = scene.tolerance {
        params.tolerance = tol;
    }
    if let Some(n) = nodes.or(scene.nodes) {
        params.nodes = NodeCount::Fixed(n);
    }
    params
}

/// Builds the map with a progress spinner on a terminal.
pub fn build_map(scene: &Scene, nodes: Option<usize>) -> Result<ConformalMap, MapError> {
    let mut progress = BuildProgress::new();
    let result = ConformalMap::compute(
        &scene.region,
        scene.center,
        &params(scene, nodes),
        &mut |e| progress.observe(e),
    );
    progress.finish();
    result
}

/// Builds the map, turning failures into errors that name the scene.
pub fn build_map_for(scene: &Scene, path: &Path, nodes: Option<usize>) -> Result<ConformalMap> {
    build_map(scene, nodes).with_context(|| format!("building the map of {}", path.display()))
}

pub fn report_json(r: &KoebeReport) -> Value {
    conav::report::koebe_json(r)
}

fn print_summary(scene: &Scene, r: &KoebeReport) {
    println!(
        "map built in {:.3} s: {} sweeps, final change {:.3e} ({:?})",
        r.build_seconds,
        r.sweeps,
        r.change(),
        r.termination
    );
    println!("centre z_c = ({}, {})", r.center.re, r.center.im);
    println!(
        "accuracy: boundary images within {:.2e} of their circles; Riemann–Hilbert constant spread {:.1e}",
        r.max_circularity(),
        r.c_spread
    );
    let change_list: Vec<String> = r.history.iter().map(|c| format!("{c:.2e}")).collect();
    println!("change per sweep: {}", change_list.join(", "));
    if let Some(grid) = &scene.occupancy {
        let g = grid.free_space.field.grid();
        println!(
            "grid {}×{} cells of {}: free space traced at {:.3} from the blocked cells, smoothed \
             with σ = {:.3}; the boundaries keep ≥ {:.4} from every blocked cell (robot radius {})",
            g.width(),
            g.height(),
            g.resolution(),
            grid.free_space.clearance,
            grid.smoothing,
            grid.clearance,
            scene.robot_radius.unwrap_or(0.0)
        );
    }
    println!("nodes: outer {}", r.nodes[0]);
    let names: Vec<String> = (0..r.circles.len())
        .map(|i| scene.boundary_name(BoundaryRole::Obstacle(i)).to_string())
        .collect();
    // Columns stay aligned however long the shape names are.
    let width = names.iter().map(|n| n.chars().count()).max().unwrap_or(0);
    for (i, d) in r.circles.iter().enumerate() {
        println!(
            "  {:<width$} nodes {:>5}  circle centre ({:+.12}, {:+.12}) radius {:.12}",
            names[i],
            r.nodes[i + 1],
            d.center.re,
            d.center.im,
            d.radius
        );
    }
}
