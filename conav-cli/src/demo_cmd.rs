//! `conav demo`: the paper's simulations from the shipped scenes — figures, trajectories,
//! summaries and `report.md` comparing with the paper's numbers.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result};
use conav::conformal::ConformalMap;
use conav::scene::Scene;

use crate::failures::Status;
use crate::map_cmd::build_map;
use crate::output::Staged;
use crate::simulate_cmd::{Outcome, robot_label, simulate, summary_json, trajectories_csv};

#[derive(clap::Args, Debug)]
pub struct DemoArgs {
    /// Output directory (written whenever every scene could be run; exit status 3 if some
    /// robot did not arrive).
    #[arg(long, default_value = "out/demo")]
    pub out: PathBuf,
}

/// A shipped scene, embedded so the demo runs from any directory.
struct Shipped {
    name: &'static str,
    text: &'static str,
    /// The paper's sweeps and final change for this simulation, if it reports them.
    paper: Option<(usize, f64)>,
}

const FIG1: Shipped = Shipped {
    name: "scenes/paper-fig1.toml",
    text: include_str!("../../scenes/paper-fig1.toml"),
    paper: None,
};
const FIG2: Shipped = Shipped {
    name: "scenes/paper-fig2.toml",
    text: include_str!("../../scenes/paper-fig2.toml"),
    paper: Some((7, 5.4675e-14)),
};
const FIG4: Shipped = Shipped {
    name: "scenes/paper-fig4.toml",
    text: include_str!("../../scenes/paper-fig4.toml"),
    paper: Some((7, 3.0234e-14)),
};

/// The office floor plan on its grid map (`scenes/office`), with the map files it names.
const OFFICE: Shipped = Shipped {
    name: "scenes/office/office.toml",
    text: include_str!("../../scenes/office/office.toml"),
    paper: None,
};
const OFFICE_FILES: [(&str, &[u8]); 2] = [
    (
        "office.yaml",
        include_bytes!("../../scenes/office/office.yaml"),
    ),
    (
        "office.pgm",
        include_bytes!("../../scenes/office/office.pgm"),
    ),
];

/// A building covered by an atlas of charts (`scenes/three-rooms`), with its map files.
const BUILDING: Shipped = Shipped {
    name: "scenes/three-rooms/three-rooms.toml",
    text: include_str!("../../scenes/three-rooms/three-rooms.toml"),
    paper: None,
};
const BUILDING_FILES: [(&str, &[u8]); 2] = [
    (
        "three-rooms.yaml",
        include_bytes!("../../scenes/three-rooms/three-rooms.yaml"),
    ),
    (
        "three-rooms.pgm",
        include_bytes!("../../scenes/three-rooms/three-rooms.pgm"),
    ),
];

pub fn run(args: &DemoArgs) -> Result<Status> {
    let started = Instant::now();
    let mut status = Status::Done;
    let mut progress = crate::progress::StepProgress::new(5, true);
    let mut staged = Staged::default();
    let mut report = String::new();
    writeln!(report, "# conav demo report\n").unwrap();
    writeln!(
        report,
        "Reproduces the simulations of Fan et al., \"Conformal Navigation Transformations with \
         Application to Robot Navigation in Complex Workspaces\", from the shipped scenes. Written \
         by `conav demo` ({}).\n",
        env!("CARGO_PKG_VERSION")
    )
    .unwrap();

    // Fig. 1: the first sweep of the iteration, and a polar grid and its image.
    progress.step("Fig. 1: first sweep and polar grid");
    let scene1 = load(&FIG1)?;
    let t = Instant::now();
    let map1 = crate::figures_out::add_sweep_figures(
        &mut staged,
        &scene1,
        &crate::map_cmd::params(&scene1, None),
        "fig1",
    )
    .with_context(|| format!("building the map of {}", FIG1.name))?;
    let t1 = t.elapsed().as_secs_f64();
    section_map(
        &mut report,
        "Fig. 1 scene (three obstacles)",
        &FIG1,
        &scene1,
        &map1,
        t1,
    );

    // Figs. 2 and 3: four kinematic robots; Fig. 4: dynamic robots with two dampings.
    // Beyond the paper: the office grid map with a robot radius.
    for (shipped, prefix, title) in [
        (
            &FIG2,
            "fig2",
            "First simulation (Figs. 2 and 3): kinematic robots",
        ),
        (&FIG4, "fig4", "Second simulation (Fig. 4): dynamic robots"),
        (
            &OFFICE,
            "office",
            "Beyond the paper: an office occupancy-grid map, robot radius 0.15 m",
        ),
    ] {
        progress.step(title);
        let scene = if prefix == "office" {
            load_with_files(shipped, &OFFICE_FILES)?
        } else {
            load(shipped)?
        };
        let (map, seconds) = timed_map(&scene, shipped.name)?;
        let outcome = simulate(&scene, &map, std::path::Path::new(shipped.name))?;
        status = status.and(crate::failures::tell(shipped.name, &scene, &outcome));
        staged.add(
            format!("{prefix}-trajectories.csv"),
            trajectories_csv(&outcome.runs),
        );
        staged.add(
            format!("{prefix}-summary.json"),
            format!("{:#}\n", summary_json(&scene, &map, &outcome)),
        );
        let figures_started = Instant::now();
        crate::figures_out::add_mission_figures(
            &mut staged,
            &outcome.mission,
            &outcome.runs,
            &scene,
            prefix,
        )?;
        let figure_seconds = figures_started.elapsed().as_secs_f64();
        section_map(&mut report, title, shipped, &scene, &map, seconds);
        section_runs(&mut report, &outcome, figure_seconds);
        section_grid(&mut report, &scene, &outcome);
    }
    let title =
        "Beyond the paper: a building with rooms behind doors, covered by an atlas of charts";
    progress.step(title);
    status = status.and(building(&mut staged, &mut report, title)?);
    writeln!(
        report,
        "Total wall time of the demo: {:.2} s.",
        started.elapsed().as_secs_f64()
    )
    .unwrap();
    progress.finish();
    staged.add("report.md", report);
    let written = staged.commit(&args.out)?;
    println!(
        "wrote {} files to {} (see report.md)",
        written.len(),
        args.out.display()
    );
    Ok(status)
}

/// The building scene: its atlas, the runs through it, their figures and the report section.
fn building(staged: &mut Staged, report: &mut String, title: &str) -> Result<Status> {
    let scene = load_with_files(&BUILDING, &BUILDING_FILES)?;
    let path = std::path::Path::new(BUILDING.name);
    let crate::atlas_out::World::Atlas(atlas) =
        crate::atlas_out::obtain_world(&scene, path, None, None)?
    else {
        anyhow::bail!("{}: expected an atlas of charts", BUILDING.name);
    };
    let outcome = crate::atlas_out::run(&scene, &atlas, path)?;
    let status = crate::atlas_out::tell(BUILDING.name, &outcome);
    crate::atlas_out::add_outputs(staged, &scene, &outcome, "building")?;
    writeln!(report, "## {title}\n").unwrap();
    writeln!(
        report,
        "Scene `{}`: a 15 m × 10 m plan, a corridor with three rooms behind 0.9 m doors, robot \
         radius {} m. One conformal map of it crowds exponentially behind the doors; the free \
         space is cut at its narrow places into {} pieces, each mapped on its own chart (the \
         piece dilated through its doors), built in {:.2} s in all. Figures: `building-atlas.png` \
         (charts, doors, switching balls, runs) and `building-sphere-world-chart*.png`.\n",
        BUILDING.name,
        scene.robot_radius.unwrap_or(0.0),
        atlas.decomposition.pieces.len(),
        atlas.build_seconds
    )
    .unwrap();
    writeln!(
        report,
        "| chart | sweeps | final change | nodes (outer first) | crowding min \\|T′\\| / \\|T′(centre)\\| |\n|---|---|---|---|---|"
    )
    .unwrap();
    for (i, c) in atlas.charts.iter().enumerate() {
        let r = &c.report;
        writeln!(
            report,
            "| {i} | {} | {:.2e} | {:?} | {:.1e} |",
            r.sweeps, r.best_change, r.nodes, r.crowding
        )
        .unwrap();
    }
    writeln!(
        report,
        "\n| robot | outcome | time | route (charts) | hand-over times | closest approach to an occupied cell (m) |\n|---|---|---|---|---|---|"
    )
    .unwrap();
    for r in &outcome.runs {
        let times: Vec<String> = r.handovers.iter().map(|h| format!("{:.2}", h.t)).collect();
        writeln!(
            report,
            "| {} | {:?} | {:.2} | {:?} | {} | {:.4} |",
            robot_label(&r.run.robot),
            r.run.summary.stop,
            r.run.summary.time,
            r.route.charts(),
            times.join(", "),
            r.closest_to_blocked
        )
        .unwrap();
    }
    writeln!(
        report,
        "\nSimulation wall time {:.3} s (all robots, in parallel).\n",
        outcome.seconds
    )
    .unwrap();
    Ok(status)
}

fn load(shipped: &Shipped) -> Result<Scene> {
    Scene::from_toml_str(shipped.text, shipped.name).map_err(anyhow::Error::from)
}

/// A shipped scene whose map files are embedded too: written to a fresh temporary directory,
/// read from there, and removed.
fn load_with_files(shipped: &Shipped, files: &[(&str, &[u8])]) -> Result<Scene> {
    let dir = std::env::temp_dir().join(format!("conav-demo-{}", std::process::id()));
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    let loaded = (|| -> Result<Scene> {
        for (name, bytes) in files {
            std::fs::write(dir.join(name), bytes)
                .with_context(|| format!("writing {}", dir.join(name).display()))?;
        }
        Ok(Scene::from_toml_str_in(shipped.text, shipped.name, &dir)?)
    })();
    std::fs::remove_dir_all(&dir).ok();
    loaded
}

fn timed_map(scene: &Scene, name: &str) -> Result<(ConformalMap, f64)> {
    let t = Instant::now();
    let map = build_map(scene, None).with_context(|| format!("building the map of {name}"))?;
    Ok((map, t.elapsed().as_secs_f64()))
}

fn section_map(
    report: &mut String,
    title: &str,
    shipped: &Shipped,
    scene: &Scene,
    map: &ConformalMap,
    seconds: f64,
) {
    let r = map.report();
    writeln!(report, "## {title}\n").unwrap();
    let kinds: Vec<String> = (0..scene.region.obstacle_count())
        .map(|i| {
            scene
                .boundary_name(conav::transform::BoundaryRole::Obstacle(i))
                .to_string()
        })
        .collect();
    writeln!(report, "Scene `{}`: {}.\n", shipped.name, kinds.join(", ")).unwrap();
    writeln!(report, "| map | conav | paper |\n|---|---|---|").unwrap();
    let (ps, pc) = shipped
        .paper
        .map(|(s, c)| (s.to_string(), format!("{c:.4e}")))
        .unwrap_or(("—".into(), "—".into()));
    writeln!(
        report,
        "| sweeps to ‖T̄ₙ − T̄ₙ₋₁‖ < 1e-13 | {} | {ps} |",
        r.sweeps
    )
    .unwrap();
    writeln!(report, "| final change | {:.4e} | {pc} |", r.change()).unwrap();
    writeln!(
        report,
        "| boundary images off their circles (max) | {:.2e} | — |",
        r.max_circularity()
    )
    .unwrap();
    writeln!(
        report,
        "| nodes per boundary (outer first) | {:?} | — |",
        r.nodes
    )
    .unwrap();
    writeln!(report, "| build time | {:.3} s | — |", seconds).unwrap();
    let compact = map.compact_report();
    if let Some(a) = &compact.agreement {
        writeln!(
            report,
            "| fast evaluator: nodes, max \\|T − composition\\| | {} of {}, {:.1e} | — |",
            compact.kept_nodes(),
            compact.built_nodes(),
            a.value()
        )
        .unwrap();
    }
    match crate::map_cmd::measure(scene, map) {
        Ok(t) => writeln!(
            report,
            "| (T, T′) / control query / inverse per point, this machine | {:.0} ns / {:.0} ns / {:.0} ns | — |",
            t.eval_ns, t.query_ns, t.inverse_ns
        )
        .unwrap(),
        Err(e) => writeln!(report, "| evaluation time | not measured: {e} | — |").unwrap(),
    }
    writeln!(report).unwrap();
    let history: Vec<String> = r.history.iter().map(|c| format!("{c:.2e}")).collect();
    writeln!(report, "Change per sweep: {}.\n", history.join(", ")).unwrap();
    writeln!(report, "Sphere world (disks in obstacle order):\n").unwrap();
    for (k, d) in r.circles.iter().enumerate() {
        writeln!(
            report,
            "* {}: centre ({:+.10}, {:+.10}), radius {:.10}",
            kinds[k], d.center.re, d.center.im, d.radius
        )
        .unwrap();
    }
    writeln!(report).unwrap();
}

fn section_runs(report: &mut String, outcome: &Outcome<'_>, figure_seconds: f64) {
    let goal = outcome.mission.goal();
    writeln!(
        report,
        "Goal ({}, {}), k = {}. Critical points of φ on the sphere world: {} (expect one minimum at the goal and one saddle per obstacle).\n",
        goal.re,
        goal.im,
        outcome
            .mission
            .navigation()
            .sphere_function()
            .exponent()
            .map_or("none (harmonic)".to_string(), |k| k.to_string()),
        outcome.critical["summary"].as_str().unwrap_or("not checked")
    )
    .unwrap();
    writeln!(report, "| robot | outcome | time | steps | final distance | min clearance | Lyapunov non-increasing |").unwrap();
    writeln!(report, "|---|---|---|---|---|---|---|").unwrap();
    for r in &outcome.runs {
        let s = &r.summary;
        writeln!(
            report,
            "| {} | {:?} | {:.3} | {} | {:.2e} | {:.4} | {} |",
            robot_label(&r.robot),
            s.stop,
            s.time,
            s.accepted_steps,
            s.final_distance,
            s.min_clearance,
            s.lyapunov.non_increasing
        )
        .unwrap();
    }
    writeln!(
        report,
        "\nSimulation wall time {:.3} s (all robots, in parallel); figures {:.2} s.\n",
        outcome.seconds, figure_seconds
    )
    .unwrap();
}

/// For grid scenes: how the map became the workspace, and each robot's clearance to the
/// occupied cells measured against the grid.
fn section_grid(report: &mut String, scene: &Scene, outcome: &Outcome<'_>) {
    let (Some(grid), Some(r)) = (&scene.occupancy, scene.robot_radius) else {
        return;
    };
    writeln!(
        report,
        "(\"min clearance\" above is the robot centre's distance to the workspace boundaries, \
         which are the obstacles grown by the robot radius; the table below measures the robot \
         centre against the map's occupied cells themselves.)\n"
    )
    .unwrap();
    let space = &grid.free_space;
    let g = space.field.grid();
    writeln!(
        report,
        "Grid map {}×{} cells of {} m; {} specks of noise removed ({} cells); free space traced \
         at {:.3} m from the occupied cells and smoothed with σ = {:.3} m ({} trace(s)); the \
         smooth boundaries keep at least {:.4} m from every occupied cell (robot radius {r} m).\n",
        g.width(),
        g.height(),
        g.resolution(),
        space.specks.specks.len(),
        space.specks.cells(),
        space.clearance,
        grid.smoothing,
        grid.attempts,
        grid.clearance
    )
    .unwrap();
    writeln!(
        report,
        "| robot | closest approach to an occupied cell (m) |\n|---|---|"
    )
    .unwrap();
    for run in &outcome.runs {
        let closest = run
            .record
            .samples
            .iter()
            .map(|sample| space.field.distance_to_blocked(sample.x))
            .fold(f64::INFINITY, f64::min);
        writeln!(report, "| {} | {closest:.4} |", robot_label(&run.robot)).unwrap();
    }
    writeln!(report).unwrap();
}
