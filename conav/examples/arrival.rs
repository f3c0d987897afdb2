//! Measures whether robots given only `model` and `start` arrive: every robot of every shipped
//! scene and of a 12 m × 10 m grid map, and each kinematic start again as a dynamic robot, with
//! both navigation functions, under the default laws (on the grid maps also the dynamic
//! robots of the paper's plain law, for comparison; the medians are of the default laws).
//! Prints one row per run (function, law, outcome, time, path length vs shortest, closest
//! approach), the medians, the harmonic set-up time per goal on paper-fig2, and writes
//! `paper-fig2-levels.png`: Koditschek–Rimon (k = 6) and harmonic level sets side by side.
//!
//! ```text
//! cargo run --release -p conav --example arrival -- out/arrival
//! ```

use conav::C64;
use conav::conformal::{ConformalMap, KoebeParams};
use conav::figures::{FigureSet, NavigationFigureParams, workspace_figure};
use conav::mission::Mission;
use conav::navigation::{FunctionKind, PulledBack};
use conav::occupancy::paint::Canvas;
use conav::occupancy::{Cell, CellIndex, OccupancyGrid};
use conav::scene::{
    DEFAULT_DAMPING, DEFAULT_GAIN, DEFAULT_MASS, DEFAULT_SPEED, RobotModel, RobotSpec, Scene,
};
use conav::transform::Transformation;
use std::path::{Path, PathBuf};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "out/arrival".into()),
    );
    std::fs::create_dir_all(&out)?;
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes");
    let mut scenes: Vec<(String, Scene)> = Vec::new();
    for name in ["paper-fig2.toml", "paper-fig4.toml", "office/office.toml"] {
        scenes.push((name.to_string(), Scene::load(root.join(name))?));
    }
    scenes.push(("grid-12x10".to_string(), grid_scene(&out)?));

    println!(
        "| scene | robot | model | function | law | outcome | time | ideal | time/ideal | length | shortest | ratio | closest |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    let mut ratios: Vec<(FunctionKind, f64, f64)> = Vec::new();
    let mut failures = 0;
    for (name, scene) in &scenes {
        let started = Instant::now();
        let map = ConformalMap::compute(
            &scene.region,
            scene.center,
            &KoebeParams::default(),
            &mut |_| {},
        )?;
        eprintln!("{name}: map in {:.1} s", started.elapsed().as_secs_f64());
        // Every robot as the scene gives it, but with only `model` and `start`; then each
        // kinematic start once more as a dynamic robot (default law), and on the grid maps once
        // as a dynamic robot on the paper's plain law (the old default) for comparison.
        let mut robots: Vec<RobotSpec> = scene
            .robots
            .iter()
            .map(|r| defaults(r.model, r.start))
            .collect();
        let kinematic: Vec<C64> = scene
            .robots
            .iter()
            .filter(|r| r.model == RobotModel::Kinematic)
            .map(|r| r.start)
            .collect();
        robots.extend(kinematic.iter().map(|&x| defaults(RobotModel::Dynamic, x)));
        if scene.occupancy.is_some() {
            robots.extend(kinematic.iter().map(|&x| RobotSpec {
                speed: None,
                damping: DEFAULT_DAMPING,
                ..defaults(RobotModel::Dynamic, x)
            }));
        }
        for function in [FunctionKind::KoditschekRimon, FunctionKind::Harmonic] {
            let mut nav = scene.navigation.ok_or("no [navigation]")?;
            nav.function = function;
            let started = Instant::now();
            if std::env::var_os("ARRIVAL_DUMP").is_some() {
                eprintln!(
                    "{:?} goal image {:?}",
                    map.sphere_world(),
                    map.eval(nav.goal)?.w
                );
            }
            let mission = Mission::new(&map, &nav, &robots, &scene.simulation)?;
            if let Some(h) = mission.navigation().sphere_function().harmonic() {
                eprintln!(
                    "{name}: harmonic set-up {:.1} ms, N = {}, residual {:.1e}, measures {:?}",
                    started.elapsed().as_secs_f64() * 1e3,
                    h.terms(),
                    h.residual(),
                    h.harmonic_measures()
                );
            }
            for run in mission.run()? {
                let s = &run.summary;
                let p = mission.path_report(&run);
                let f = |x: Option<f64>| x.map_or("—".to_string(), |v| format!("{v:.3}"));
                println!(
                    "| {name} | {} | {} | {} | {} | {:?} | {:.2} | {} | {} | {:.3} | {} | {} | {:.4} |",
                    run.index,
                    run.robot.model.name(),
                    function,
                    if run.robot.speed.is_some() {
                        "normalised"
                    } else {
                        "gradient"
                    },
                    s.stop,
                    s.time,
                    f(p.ideal_time),
                    f(p.time_ratio),
                    p.path_length,
                    f(p.shortest),
                    f(p.length_ratio),
                    s.min_clearance
                );
                if !s.verified() && run.robot.speed.is_some() {
                    eprintln!(
                        "{name}: robots[{}] ({}, {function}) not verified: reached {}, clearance {:.3e}, V {:?}",
                        run.index,
                        run.robot.model.name(),
                        s.reached_goal,
                        s.min_clearance,
                        s.lyapunov
                    );
                    failures += 1;
                }
                if let (Some(t), Some(l)) = (p.time_ratio, p.length_ratio)
                    && run.robot.speed.is_some()
                {
                    ratios.push((function, t, l));
                }
            }
        }
    }
    for function in [FunctionKind::KoditschekRimon, FunctionKind::Harmonic] {
        let mut t: Vec<f64> = ratios
            .iter()
            .filter(|r| r.0 == function)
            .map(|r| r.1)
            .collect();
        let mut l: Vec<f64> = ratios
            .iter()
            .filter(|r| r.0 == function)
            .map(|r| r.2)
            .collect();
        println!(
            "{function}, default laws: {} arrived runs, median time/ideal {:.3} (max {:.3}), median length/shortest {:.3} (max {:.3})",
            t.len(),
            median(&mut t),
            t.last().copied().unwrap_or(f64::NAN),
            median(&mut l),
            l.last().copied().unwrap_or(f64::NAN)
        );
    }
    println!("default-law runs not verified (arrived, clear, V non-increasing): {failures}");

    // Harmonic set-up per goal on paper-fig2 and the level-set figure.
    let (_, fig2) = &scenes[0];
    let map = ConformalMap::compute(
        &fig2.region,
        fig2.center,
        &KoebeParams::default(),
        &mut |_| {},
    )?;
    let goal = fig2.navigation.as_ref().ok_or("no goal")?.goal;
    let started = Instant::now();
    let mut nav = PulledBack::with_function(&map, goal, FunctionKind::Harmonic, 6)?;
    let first = started.elapsed().as_secs_f64();
    let goals = [
        C64::new(-0.9, 0.2),
        C64::new(0.9, -0.1),
        C64::new(0.2, 0.8),
        goal,
    ];
    let started = Instant::now();
    let reps = 20;
    for _ in 0..reps {
        for &g in &goals {
            nav.set_goal(g)?;
        }
    }
    let per_goal = started.elapsed().as_secs_f64() / (reps * goals.len()) as f64;
    let h = nav.sphere_function().harmonic().ok_or("not harmonic")?;
    println!(
        "paper-fig2 harmonic: first build (factor + solve) {:.2} ms, per goal change {:.3} ms, N = {} terms per circle, {} series terms kept (the most a query sums), residual {:.1e}, harmonic measures {:?}",
        first * 1e3,
        per_goal * 1e3,
        h.terms(),
        h.term_count(),
        h.residual(),
        h.harmonic_measures()
    );
    let kr = PulledBack::with_function(&map, goal, FunctionKind::KoditschekRimon, 6)?;
    let harmonic = PulledBack::with_function(&map, goal, FunctionKind::Harmonic, 6)?;
    let params = |title: &str| NavigationFigureParams {
        title: Some(title.to_string()),
        ..NavigationFigureParams::default()
    };
    let set = FigureSet {
        figures: vec![
            workspace_figure(&kr, &[], &params("Koditschek–Rimon, k = 6"))?,
            workspace_figure(&harmonic, &[], &params("harmonic φ_H = exp(−2g)"))?,
        ],
        columns: 2,
        title: Some("paper-fig2: level sets of φ ∘ T".to_string()),
    };
    set.save(&out, "paper-fig2-levels")?;
    println!("wrote {}", out.join("paper-fig2-levels.png").display());
    Ok(())
}

/// A robot as the scene parser makes it from `model` and `start` alone.
fn defaults(model: RobotModel, start: C64) -> RobotSpec {
    RobotSpec {
        model,
        start,
        gain: DEFAULT_GAIN,
        mass: DEFAULT_MASS,
        // The normalised dynamic law damps by itself (scene default damping 0).
        damping: if model == RobotModel::Dynamic {
            0.0
        } else {
            DEFAULT_DAMPING
        },
        speed: matches!(model, RobotModel::Kinematic | RobotModel::Dynamic)
            .then_some(DEFAULT_SPEED),
        unicycle: None,
    }
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        f64::NAN
    } else {
        v[v.len() / 2]
    }
}

/// A 12 m × 10 m map_server map (walls, a disk, a box, an L, a letter C; 5 cm cells) written
/// to `dir/grid-12x10.{pgm,yaml,toml}` with four robots given only `model` and `start`.
fn grid_scene(dir: &Path) -> Result<Scene, Box<dyn std::error::Error>> {
    let p = C64::new;
    let mut c = Canvas::new(p(-0.5, -0.5), p(12.5, 10.5), 0.05, Cell::Unknown);
    c.rect(p(0.0, 0.0), p(12.0, 10.0), Cell::Free)
        .frame(p(0.0, 0.0), p(12.0, 10.0), 0.15, Cell::Occupied)
        .disk(p(3.0, 7.0), 0.8, Cell::Occupied)
        .rect(p(7.5, 6.5), p(9.5, 8.0), Cell::Occupied)
        .rect(p(2.0, 1.5), p(2.3, 4.5), Cell::Occupied)
        .rect(p(2.0, 1.5), p(5.0, 1.8), Cell::Occupied)
        .letter_c(p(8.5, 3.0), 1.2, 0.3, 1.0, 0.0, Cell::Occupied);
    let grid = c.into_grid();
    std::fs::write(dir.join("grid-12x10.pgm"), pgm(&grid))?;
    std::fs::write(
        dir.join("grid-12x10.yaml"),
        format!(
            "image: grid-12x10.pgm\nresolution: {}\norigin: [{:?}, {:?}, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n",
            grid.resolution(),
            grid.origin().re,
            grid.origin().im
        ),
    )?;
    let toml = "[workspace]\noccupancy_map = \"grid-12x10.yaml\"\nrobot_radius = 0.15\ncenter = [6.0, 5.0]\n\n\
                [navigation]\ngoal = [6.0, 5.0]\n\n\
                [[robots]]\nmodel = \"kinematic\"\nstart = [8.3, 3.0]\n\n\
                [[robots]]\nmodel = \"kinematic\"\nstart = [1.0, 9.0]\n\n\
                [[robots]]\nmodel = \"kinematic\"\nstart = [3.5, 3.0]\n\n\
                [[robots]]\nmodel = \"kinematic\"\nstart = [11.0, 1.0]\n";
    let path = dir.join("grid-12x10.toml");
    std::fs::write(&path, toml)?;
    Ok(Scene::load(&path)?)
}

/// The grid as a binary PGM, top row first.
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
