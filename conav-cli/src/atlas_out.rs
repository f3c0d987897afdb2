//! Scenes on an atlas of charts (grid maps with rooms behind doors, long corridors): building
//! it, reporting its charts (`map`), answering which chart and its T, T′ (`eval`) and running
//! the robots through it (`simulate`, `demo`): `trajectories.csv` with a `chart` column,
//! `summary.json` with each run's route and hand-over times, the atlas figure and one
//! sphere-world figure per chart used.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, Result};
use conav::atlas::saved::is_atlas_text;
use conav::atlas::{Atlas, AtlasRun, AtlasSample, atlas_figure};
use conav::conformal::{ConformalMap, NodeCount};
use conav::figures::{NavigationFigureParams, sphere_world_figure};
use conav::mission::atlas::{AtlasPlan, atlas_source, build_atlas, plan_atlas};
use conav::mission::{AtlasMission, ChartedRun, Verdict};
use conav::scene::Scene;
use conav::transform::{EvalError, MapValue, Transformation};
use serde_json::{Value, json};

use crate::failures::{EXIT_NOT_ARRIVED, Status};
use crate::output::Staged;
use crate::simulate_cmd::robot_label;

/// What a scene navigates on: one conformal map, or an atlas of charts.
pub enum World {
    Map(Box<ConformalMap>),
    Atlas(Box<Atlas>),
}

/// The scene's map or atlas: an atlas when the scene is on a grid map whose free space has
/// narrow places or long channels (`workspace.atlas = "auto"`, the default), else one map
/// (loaded from `saved`, or built).
pub fn obtain_world(
    scene: &Scene,
    path: &Path,
    saved: Option<&Path>,
    nodes: Option<usize>,
) -> Result<World> {
    // A saved atlas is loaded for the scene's grid without deciding first whether the scene
    // needs an atlas (that decision is the decomposition, which a version-4 file carries).
    if let Some(file) = saved
        && let Some(source) = atlas_source(scene)
    {
        let text = std::fs::read_to_string(file)
            .with_context(|| format!("reading the saved map {}", file.display()))?;
        if is_atlas_text(&text) {
            let atlas = source.load_text(&text).with_context(|| {
                format!(
                    "loading the atlas {} for {}",
                    file.display(),
                    path.display()
                )
            })?;
            return Ok(World::Atlas(Box::new(atlas)));
        }
    }
    let Some(plan) = plan_atlas(scene) else {
        return crate::map_cmd::obtain_map(scene, path, saved, nodes)
            .map(|m| World::Map(Box::new(m)));
    };
    obtain_atlas(plan, path, saved, nodes).map(|a| World::Atlas(Box::new(a)))
}

/// The atlas of `plan` (the scene at `path`'s): loaded from `saved`, or built.
pub fn obtain_atlas(
    mut plan: AtlasPlan,
    path: &Path,
    saved: Option<&Path>,
    nodes: Option<usize>,
) -> Result<Atlas> {
    if let Some(file) = saved {
        return plan.load(file).with_context(|| {
            format!(
                "loading the atlas {} for {}",
                file.display(),
                path.display()
            )
        });
    }
    if let Some(n) = nodes {
        plan.params.charts.koebe.nodes = NodeCount::Fixed(n);
    }
    let atlas =
        build_atlas(&plan).with_context(|| format!("building the atlas of {}", path.display()))?;
    for failure in &atlas.failed {
        eprintln!(
            "warning: {}: {failure}; routes avoid that piece",
            path.display()
        );
    }
    Ok(atlas)
}

/// The one-line-per-chart report of `conav map`.
pub fn print_atlas(scene: &Scene, atlas: &Atlas) {
    println!(
        "atlas built in {:.3} s: {} charts over {} pieces of the free space, {} doors (robot radius {})",
        atlas.build_seconds,
        atlas.charts.len(),
        atlas.decomposition.pieces.len(),
        atlas.decomposition.doors.len(),
        scene.robot_radius.unwrap_or(0.0)
    );
    println!(
        "each chart is mapped on its own; crowding = min |T′| over the chart's own piece / |T′| at its centre"
    );
    for (i, c) in atlas.charts.iter().enumerate() {
        let r = &c.report;
        println!(
            "  chart {i:>2} (piece {:>2}) at ({:.2}, {:.2}): {:>2} sweeps, change {:.1e} ({:?}), {} obstacles, nodes outer {}, aspect {:.2}, crowding {:.1e}, {:.2} s",
            c.piece,
            c.center.re,
            c.center.im,
            r.sweeps,
            r.best_change,
            r.termination,
            r.nodes.len().saturating_sub(1),
            r.nodes.first().copied().unwrap_or(0),
            r.aspect,
            r.crowding,
            r.build_seconds
        );
    }
    for failure in &atlas.failed {
        println!("  not built: {failure}");
    }
    for (i, d) in atlas.decomposition.doors.iter().enumerate() {
        println!(
            "  door {i}: pieces {} and {} at ({:.2}, {:.2}), clearance {:.3}",
            d.a, d.b, d.midpoint.re, d.midpoint.im, d.clearance
        );
    }
}

/// `eval` on an atlas: per point the chart that holds it deepest (largest clearance from the
/// chart's boundaries) and that chart's (T, T′); `None` outside every chart.
pub fn eval_atlas(
    atlas: &Atlas,
    zs: &[conav::C64],
) -> Vec<Option<(usize, Result<MapValue, EvalError>)>> {
    zs.iter()
        .map(|&z| {
            let best = atlas
                .charts_at(z)
                .into_iter()
                .max_by(|a, b| a.1.total_cmp(&b.1))?;
            Some((best.0, atlas.charts[best.0].map.eval(z)))
        })
        .collect()
}

/// `simulate` on an atlas: runs, writes the outputs, tells who did not arrive.
pub fn simulate(
    scene: &Scene,
    atlas: &Atlas,
    path: &Path,
    out: &Path,
    progress: &mut crate::progress::StepProgress,
) -> Result<Status> {
    let mut staged = Staged::default();
    progress.step(&format!(
        "running {} robots through {} charts",
        scene.robots.len(),
        atlas.charts.len()
    ));
    let outcome = run(scene, atlas, path)?;
    progress.step("drawing the figures");
    add_outputs(&mut staged, scene, &outcome, "")?;
    progress.finish();
    let written = staged.commit(out)?;
    print_runs(&outcome);
    println!("wrote {} files to {}", written.len(), out.display());
    Ok(tell(&path.display().to_string(), &outcome))
}

/// A scene's robots run through an atlas.
pub struct AtlasOutcome<'a> {
    pub mission: AtlasMission<'a>,
    pub runs: Vec<ChartedRun>,
    /// How each run ended, judged on its last stage.
    pub verdicts: Vec<Verdict>,
    pub seconds: f64,
}

pub fn run<'a>(scene: &Scene, atlas: &'a Atlas, path: &Path) -> Result<AtlasOutcome<'a>> {
    let mission =
        AtlasMission::from_scene(atlas, scene).with_context(|| format!("in {}", path.display()))?;
    let started = std::time::Instant::now();
    let runs = mission
        .run()
        .with_context(|| format!("simulating {}", path.display()))?;
    let seconds = started.elapsed().as_secs_f64();
    let verdicts = runs.iter().map(|r| mission.verdict(r)).collect();
    Ok(AtlasOutcome {
        mission,
        runs,
        verdicts,
        seconds,
    })
}

/// trajectories.csv, summary.json and the figures of an atlas run, file names prefixed by
/// `prefix` (the demo's scene name) if not empty.
pub fn add_outputs(
    staged: &mut Staged,
    scene: &Scene,
    outcome: &AtlasOutcome<'_>,
    prefix: &str,
) -> Result<()> {
    let name = |stem: &str| {
        if prefix.is_empty() {
            stem.to_string()
        } else {
            format!("{prefix}-{stem}")
        }
    };
    staged.add(name("trajectories.csv"), trajectories_csv(&outcome.runs));
    staged.add(
        name("summary.json"),
        format!("{:#}\n", summary_json(scene, outcome)),
    );
    let atlas = outcome.mission.atlas();
    let (routes, runs): (Vec<_>, Vec<_>) = outcome
        .runs
        .iter()
        .map(|r| (r.route.clone(), as_atlas_run(r)))
        .unzip();
    let pairs: Vec<_> = routes.iter().zip(&runs).collect();
    let figure = atlas_figure(atlas, &pairs, 900).context("drawing the atlas")?;
    crate::figures_out::add_figure(staged, &name("atlas"), &figure)?;
    // One sphere world per chart used, with the stages run on it.
    let mut used: Vec<usize> = outcome
        .runs
        .iter()
        .flat_map(|r| r.stages.iter().map(|s| s.chart))
        .collect();
    used.sort_unstable();
    used.dedup();
    let params = NavigationFigureParams::default();
    for chart in used {
        let stages: Vec<_> = outcome
            .runs
            .iter()
            .flat_map(|r| r.stages.iter().filter(|s| s.chart == chart))
            .collect();
        let nav = outcome
            .mission
            .stage_navigation(chart, stages[0].goal)
            .expect("the stage's navigation");
        let stage_runs: Vec<_> = stages
            .iter()
            .filter(|s| s.goal == stages[0].goal)
            .map(|s| s.run.clone())
            .collect();
        let figure = sphere_world_figure(&nav.nav, &stage_runs, &params)
            .with_context(|| format!("drawing chart {chart}'s sphere world"))?;
        crate::figures_out::add_figure(
            staged,
            &name(&format!("sphere-world-chart{chart}")),
            &figure,
        )?;
    }
    Ok(())
}

/// A charted run in the form the atlas figure draws.
fn as_atlas_run(r: &ChartedRun) -> AtlasRun {
    AtlasRun {
        samples: r
            .run
            .record
            .samples
            .iter()
            .zip(&r.charts)
            .map(|(s, &chart)| AtlasSample {
                t: s.t,
                z: s.x,
                chart,
            })
            .collect(),
        switches: r.handovers.clone(),
        reached_goal: r.run.summary.reached_goal,
        final_distance: r.run.summary.final_distance,
        exponents: vec![],
    }
}

/// `run,t,x,y,vx,vy,phi,chart` (+ `theta,v,omega` with a unicycle): `phi` is the navigation
/// function of the chart in use (each chart has its own, 1 on its boundary, 0 at its goal);
/// `chart` indexes the charts of `conav map`.
pub fn trajectories_csv(runs: &[ChartedRun]) -> String {
    let poses = runs.iter().any(|r| !r.run.record.poses.is_empty());
    let mut out = String::from("run,t,x,y,vx,vy,phi,chart");
    out += if poses { ",theta,v,omega\n" } else { "\n" };
    for r in runs {
        for (j, (s, chart)) in r.run.record.samples.iter().zip(&r.charts).enumerate() {
            write!(
                out,
                "{},{},{},{},{},{},{},{chart}",
                r.run.index, s.t, s.x.re, s.x.im, s.v.re, s.v.im, s.phi
            )
            .expect("write to String");
            if poses {
                match r.run.record.poses.get(j) {
                    Some(p) => write!(out, ",{},{},{}", p.theta, p.v, p.omega),
                    None => write!(out, ",,,"),
                }
                .expect("write to String");
            }
            out.push('\n');
        }
    }
    out
}

/// summary.json of an atlas run: the atlas, and per robot its route, hand-overs and stages.
pub fn summary_json(scene: &Scene, outcome: &AtlasOutcome<'_>) -> Value {
    let atlas = outcome.mission.atlas();
    let function = scene
        .navigation
        .map(|n| n.function.name())
        .unwrap_or("koditschek-rimon");
    let runs: Vec<Value> = outcome
        .runs
        .iter()
        .map(|r| conav::report::atlas_run_json(&outcome.mission, r))
        .collect();
    let goal = outcome.mission.goal();
    json!({
        "goal": conav::report::point_json(goal),
        "navigation": { "function": function },
        "atlas": conav::report::atlas_json(atlas),
        "simulation_seconds": outcome.seconds,
        "runs": runs,
    })
}

fn print_runs(outcome: &AtlasOutcome<'_>) {
    for r in &outcome.runs {
        let s = &r.run.summary;
        let switches: Vec<String> = r
            .handovers
            .iter()
            .map(|h| format!("{}→{} at t = {:.2}", h.from, h.to, h.t))
            .collect();
        println!(
            "robots[{}] {}: {:?} at t = {:.3} after {} steps, final distance {:.2e}, charts {:?}{}, closest approach to a blocked cell {:.4}",
            r.run.index,
            robot_label(&r.run.robot),
            s.stop,
            s.time,
            s.accepted_steps,
            s.final_distance,
            r.route.charts(),
            if switches.is_empty() {
                String::new()
            } else {
                format!(" ({})", switches.join(", "))
            },
            r.closest_to_blocked
        );
    }
}

/// Per robot that did not arrive, how it ended and on which chart; the exit status.
pub fn tell(name: &str, outcome: &AtlasOutcome<'_>) -> Status {
    let mut missed = 0;
    for (r, verdict) in outcome.runs.iter().zip(&outcome.verdicts) {
        if r.run.summary.reached_goal {
            continue;
        }
        missed += 1;
        let last = r.stages.last().expect("a run has a stage");
        eprintln!(
            "{name}: robots[{}] ({}) did not reach the goal: on chart {} (stage {} of {}) it {verdict}",
            r.run.index,
            robot_label(&r.run.robot),
            last.chart,
            r.stages.len(),
            r.route.stages.len()
        );
        let k = outcome
            .mission
            .stage_navigation(last.chart, last.goal)
            .map_or(conav::scene::DEFAULT_K as u32, |n| n.critical.exponent);
        let advice = verdict.advice(&r.run.robot, k, None);
        if !advice.is_empty() {
            eprintln!("  what to change: {advice}");
        }
    }
    if missed == 0 {
        return Status::Done;
    }
    eprintln!(
        "{name}: {missed} of {} robots did not reach the goal (exit status {EXIT_NOT_ARRIVED}; every output was written)",
        outcome.runs.len()
    );
    Status::NotAllArrived
}
