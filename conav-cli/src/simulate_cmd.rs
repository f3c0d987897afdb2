//! `conav simulate`: every robot of a scene driven to the goal on the scene's map; writes
//! `trajectories.csv`, `summary.json` and the figures into the output directory.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use conav::conformal::ConformalMap;
use conav::mission::{Ending, Mission, RobotRun, Verdict, passing_exponent};
use conav::navigation::{CriticalPointParams, CriticalPointReport};
use conav::scene::Scene;
use conav::transform::BoundaryRole;
use serde_json::{Value, json};

use crate::failures::Status;
use crate::map_cmd::load_scene;
use crate::output::Staged;

#[derive(clap::Args, Debug)]
pub struct SimulateArgs {
    /// Scene file (TOML) with `[navigation]` and `[[robots]]`.
    pub scene: PathBuf,
    /// Output directory (created; written whenever the robots could be run, also when some
    /// did not arrive: then the exit status is 3).
    #[arg(long, default_value = "out/simulate")]
    pub out: PathBuf,
    /// Expert override: nodes per boundary, a power of two from 16 to 4096 (as `nodes` in a
    /// scene).
    #[arg(long, value_parser = crate::map_cmd::parse_nodes)]
    pub nodes: Option<usize>,
    /// Use a map saved by `conav map --save` instead of building it.
    #[arg(long)]
    pub map: Option<PathBuf>,
}

pub fn run(args: &SimulateArgs) -> Result<Status> {
    let scene = load_scene(&args.scene)?;
    if scene.robots.is_empty() {
        bail!(
            "{}: the scene has no [[robots]] to simulate",
            args.scene.display()
        );
    }
    let mut progress = crate::progress::StepProgress::new(3, false);
    progress.step("building the map");
    let world =
        crate::atlas_out::obtain_world(&scene, &args.scene, args.map.as_deref(), args.nodes)?;
    let map = match world {
        crate::atlas_out::World::Map(map) => map,
        crate::atlas_out::World::Atlas(atlas) => {
            return crate::atlas_out::simulate(
                &scene,
                &atlas,
                &args.scene,
                &args.out,
                &mut progress,
            );
        }
    };
    progress.step(&format!("running {} robots", scene.robots.len()));
    let outcome = simulate(&scene, &map, &args.scene)?;
    progress.step("drawing the figures");
    let mut staged = Staged::default();
    staged.add("trajectories.csv", trajectories_csv(&outcome.runs));
    staged.add(
        "summary.json",
        format!("{:#}\n", summary_json(&scene, &map, &outcome)),
    );
    crate::figures_out::add_mission_figures(
        &mut staged,
        &outcome.mission,
        &outcome.runs,
        &scene,
        "",
    )?;
    progress.finish();
    let written = staged.commit(&args.out)?;
    print_outcome(&scene, &outcome.runs);
    println!("wrote {} files to {}", written.len(), args.out.display());
    Ok(crate::failures::tell(
        &args.scene.display().to_string(),
        &scene,
        &outcome,
    ))
}

/// A scene's mission and its runs.
pub struct Outcome<'m> {
    pub mission: Mission<'m>,
    pub runs: Vec<RobotRun>,
    pub critical: Value,
    /// The critical-point check of φ for the mission's goal and k.
    pub report: CriticalPointReport,
    /// How each run ended, in scene order.
    pub verdicts: Vec<Verdict>,
    /// The smallest larger k that passes the check, searched when the check failed or a robot
    /// stopped at a spurious minimum.
    pub passing_k: Option<u32>,
    pub seconds: f64,
}

/// Runs every robot of `scene` on `map`.
pub fn simulate<'m>(scene: &Scene, map: &'m ConformalMap, path: &Path) -> Result<Outcome<'m>> {
    let mission =
        Mission::from_scene(map, scene).with_context(|| format!("in {}", path.display()))?;
    let started = std::time::Instant::now();
    let runs = mission
        .run()
        .with_context(|| format!("simulating {}", path.display()))?;
    let seconds = started.elapsed().as_secs_f64();
    let report = mission.check_critical_points(&CriticalPointParams::default());
    let critical = json!({
        "summary": format!(
            "{} minimum, {} saddles, {} maxima, {} degenerate: {}",
            report.minima.len(),
            report.saddles.len(),
            report.maxima.len(),
            report.degenerate.len(),
            if report.ok { "no spurious minimum" } else { "CHECK FAILED" }
        ),
        "exponent": report.exponent,
        "ok": report.ok,
        "minima": report.minima.len(),
        "saddles": report.saddles.len(),
        "maxima": report.maxima.len(),
        "degenerate": report.degenerate.len(),
        "spurious_minima": report.spurious_minima().map(|p| json!([p.w.re, p.w.im])).collect::<Vec<_>>(),
    });
    let verdicts: Vec<Verdict> = runs
        .iter()
        .map(|r| Verdict::of(r, mission.navigation(), &report, mission.sim_params()))
        .collect();
    let at_minimum = verdicts
        .iter()
        .any(|v| matches!(v.ending, Ending::SpuriousMinimum { .. }));
    let passing_k = if !report.ok || at_minimum {
        passing_exponent(mission.navigation(), &CriticalPointParams::default())
    } else {
        None
    };
    Ok(Outcome {
        mission,
        runs,
        critical,
        report,
        verdicts,
        passing_k,
        seconds,
    })
}

/// `run,t,x,y,vx,vy,phi`, runs numbered from 0 in scene order; with any unicycle robot also
/// `theta,v,omega` (empty for the point robots' rows).
pub fn trajectories_csv(runs: &[RobotRun]) -> String {
    let poses = runs.iter().any(|r| !r.record.poses.is_empty());
    let mut out = String::from("run,t,x,y,vx,vy,phi");
    out += if poses { ",theta,v,omega\n" } else { "\n" };
    for run in runs {
        for (j, s) in run.record.samples.iter().enumerate() {
            write!(
                out,
                "{},{},{},{},{},{},{}",
                run.index, s.t, s.x.re, s.x.im, s.v.re, s.v.im, s.phi
            )
            .expect("write to String");
            if poses {
                match run.record.poses.get(j) {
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

pub fn summary_json(scene: &Scene, map: &ConformalMap, outcome: &Outcome<'_>) -> Value {
    let runs: Vec<Value> = outcome
        .runs
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let s = &r.summary;
            json!({
                "robot": r.index,
                "verdict": crate::failures::verdict_json(outcome, i),
                "model": r.robot.model.name(),
                "path": crate::paths_json::run(&outcome.mission, r),
                "start": [s.start.re, s.start.im],
                "reached_goal": s.reached_goal,
                "stop": format!("{:?}", s.stop),
                "final_distance": s.final_distance,
                "final_speed": s.final_speed,
                "min_clearance": s.min_clearance,
                "clearance": s.clearance.iter().map(|c| json!({
                    "boundary": scene.boundary_name(c.boundary).to_string(),
                    "distance": c.distance,
                })).collect::<Vec<_>>(),
                "time": s.time,
                "steps": s.accepted_steps,
                "rejected_steps": s.rejected_steps,
                "unsafe_steps": s.unsafe_steps,
                "evaluations": s.evaluations,
                "lyapunov": {
                    "samples": s.lyapunov.samples,
                    "initial": s.lyapunov.initial,
                    "final": s.lyapunov.last,
                    "max_increase": s.lyapunov.max_increase,
                    "non_increasing": s.lyapunov.non_increasing,
                },
                "unicycle": conav::report::unicycle_json(r),
            })
        })
        .collect();
    let goal = outcome.mission.goal();
    json!({
        "goal": [goal.re, goal.im],
        "k": outcome.mission.navigation().sphere_function().exponent(),
        "navigation": crate::paths_json::navigation(&outcome.mission),
        "critical_points": outcome.critical,
        "map": crate::map_cmd::report_json(map.report()),
        "simulation_seconds": outcome.seconds,
        "runs": runs,
    })
}

/// The robot as the figures' legends name it ("dynamic λ = 3.2 from (−1, 0.1)").
pub fn robot_label(robot: &conav::scene::RobotSpec) -> String {
    conav::figures::robot_label(robot, true)
}

fn print_outcome(scene: &Scene, runs: &[RobotRun]) {
    for r in runs {
        let s = &r.summary;
        let nearest = s
            .clearance
            .iter()
            .min_by(|a, b| a.distance.total_cmp(&b.distance))
            .map(|c| scene.boundary_name(c.boundary).to_string())
            .unwrap_or_else(|| BoundaryRole::Outer.to_string());
        println!(
            "robots[{}] {}: {:?} at t = {:.3} after {} steps, final distance {:.2e}, min clearance {:.4} (to {nearest})",
            r.index,
            robot_label(&r.robot),
            s.stop,
            s.time,
            s.accepted_steps,
            s.final_distance,
            s.min_clearance
        );
        if let (Some(u), Some(last)) = (r.robot.unicycle, r.record.poses.last()) {
            let max = |f: fn(&conav::sim::PoseSample) -> f64| {
                r.record
                    .poses
                    .iter()
                    .map(|p| f(p).abs())
                    .fold(0.0, f64::max)
            };
            let heading = match u.final_heading {
                Some(h) => format!(
                    ", heading error {:.2e} rad",
                    conav::control::unicycle::wrap(last.theta - h).abs()
                ),
                None => String::new(),
            };
            println!(
                "    max |v| {:.4} (limit {}), max |ω| {:.4} (limit {}){heading}",
                max(|p| p.v),
                u.max_speed,
                max(|p| p.omega),
                u.max_turn_rate
            );
        }
    }
}
