//! One chart where one would do: the decomposition's single-chart decision against the single
//! map itself. The ignored test `single_chart_table` measures, per case, the estimates the
//! decomposition computes and what the single map does (build, crowding, arrival); the other
//! tests pin the calibrated decision on each side of its threshold.

use conav::C64;
use conav::atlas::decompose::{DEFAULT_MAX_SINGLE_BOUNDARY, DEFAULT_MIN_SINGLE_CROWDING};
use conav::atlas::{Atlas, AtlasParams, AtlasRunParams, DecomposeParams, decompose, samples};
use conav::occupancy::Cell;
use conav::occupancy::paint::Canvas;
use conav::occupancy::{DistanceField, OccupancyGrid, rasterize, remove_specks};
use conav::scene::load_occupancy_map;
use conav::transform::Transformation;
use std::path::PathBuf;
use std::time::Instant;

fn scene_map(dir: &str) -> Option<OccupancyGrid> {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../scenes")
        .join(dir);
    let mut yaml: Vec<PathBuf> = std::fs::read_dir(here)
        .ok()?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .collect();
    yaml.sort();
    Some(load_occupancy_map(yaml.first()?).unwrap())
}

/// One row of the table: the default decision, then the single chart built and run.
fn measure(name: &str, grid: &OccupancyGrid, radius: f64, goal: C64, starts: &[C64]) {
    let params = AtlasParams::default();
    let mut cleaned = grid.clone();
    remove_specks(&mut cleaned, params.charts.grid.free_space.min_speck_cells);
    let field = DistanceField::compute(&cleaned);
    let t0 = Instant::now();
    let dec = decompose(&field, radius, &params.decompose).unwrap();
    let t_dec = t0.elapsed().as_secs_f64();
    let mut forced = params.clone();
    forced.decompose.min_single_crowding = 0.0;
    let skip = std::env::var_os("ONECHART_ESTIMATE_ONLY").is_some();
    let built = if skip {
        Err(conav::atlas::AtlasError::NoFreeSpace { robot_radius: -1.0 })
    } else {
        Atlas::build(grid, radius, &forced)
    };
    let line = match built {
        Err(e) => format!("single chart failed: {e}"),
        Ok(atlas) => {
            let c = &atlas.charts[0];
            let r = &c.report;
            let t_c = c
                .map
                .eval(c.center)
                .map(|v| v.dw.norm())
                .unwrap_or(f64::NAN);
            let rel = |z: C64| c.map.eval(z).map(|v| v.dw.norm() / t_c).unwrap_or(f64::NAN);
            let at_ends = starts
                .iter()
                .chain([&goal])
                .map(|&z| rel(z))
                .fold(f64::INFINITY, f64::min);
            let mut arrived = 0;
            for &s in starts {
                if let Ok(route) = atlas.route(s, goal)
                    && let Ok(run) = atlas.run_kinematic(&route, &AtlasRunParams::default())
                {
                    arrived += usize::from(run.reached_goal);
                }
            }
            format!(
                "single: {} charts, {:?} sweeps {} best {:.1e} nodes {:?}, min|T′|/|T′(c)| {:.1e} (ends {:.1e}), build {:.2}s, arrived {arrived}/{}",
                atlas.charts.len(),
                r.termination,
                r.sweeps,
                r.best_change,
                r.nodes.iter().sum::<usize>(),
                r.crowding,
                at_ends,
                r.build_seconds,
                starts.len()
            )
        }
    };
    let (holes, perimeter) = holes_and_perimeter(&field, radius);
    eprintln!(
        "{name}: {holes} obstacles, perimeter {perimeter:.0} m; default {} pieces, costs {:.2?}, estimate {:.1e}, boundary {} (decompose {t_dec:.2}s); {line}",
        dec.pieces.len(),
        dec.pieces
            .iter()
            .map(|p| p.crowding_cost)
            .collect::<Vec<_>>(),
        dec.single_chart_crowding,
        dec.single_chart_boundary,
    );
}

/// The decomposition of `grid` (specks removed as [`Atlas::build`] does).
fn decomposed(grid: &OccupancyGrid, radius: f64) -> conav::atlas::Decomposition {
    let mut cleaned = grid.clone();
    remove_specks(
        &mut cleaned,
        AtlasParams::default()
            .charts
            .grid
            .free_space
            .min_speck_cells,
    );
    decompose(
        &DistanceField::compute(&cleaned),
        radius,
        &DecomposeParams::default(),
    )
    .unwrap()
}

/// An 8 m × 5 m room with six pillars and a desk, and optionally a 3 m × 5 m side room east of
/// it behind a door `door` wide in the wall at x = 8.
fn room(door: Option<f64>) -> OccupancyGrid {
    let p = C64::new;
    let east = if door.is_some() { 11.0 } else { 8.0 };
    let mut c = Canvas::new(p(-0.5, -0.5), p(east + 0.5, 5.5), 0.05, Cell::Unknown);
    c.rect(p(0.0, 0.0), p(east, 5.0), Cell::Free).frame(
        p(0.0, 0.0),
        p(east, 5.0),
        0.1,
        Cell::Occupied,
    );
    for x in [2.0, 4.0, 6.0] {
        for y in [1.6, 3.4] {
            c.disk(p(x, y), 0.2, Cell::Occupied);
        }
    }
    c.rect(p(2.6, 2.2), p(3.4, 2.8), Cell::Occupied);
    if let Some(door) = door {
        let (lo, hi) = (2.5 - 0.5 * door, 2.5 + 0.5 * door);
        c.rect(p(7.95, 0.0), p(8.05, lo), Cell::Occupied).rect(
            p(7.95, hi),
            p(8.05, 5.0),
            Cell::Occupied,
        );
    }
    c.into_grid()
}

/// The open room with pillars: the pieces of steps 1–3 rejoin (estimate above the threshold),
/// its one map builds to 1e-13 and robots from its corners arrive.
#[test]
fn an_open_room_with_pillars_is_one_chart() {
    let p = C64::new;
    let grid = room(None);
    let dec = decomposed(&grid, 0.15);
    assert_eq!(dec.pieces.len(), 1, "pieces {:?}", dec.pieces);
    let est = dec.single_chart_crowding;
    assert!(
        est >= DEFAULT_MIN_SINGLE_CROWDING
            && dec.single_chart_boundary <= DEFAULT_MAX_SINGLE_BOUNDARY,
        "estimate {est:.2e} (steps 1–3 must give several pieces for step 4 to decide), boundary {}",
        dec.single_chart_boundary
    );
    let atlas = Atlas::build(&grid, 0.15, &AtlasParams::default()).unwrap();
    assert!(atlas.is_single());
    let chart = &atlas.charts[0];
    assert!(
        chart.report.best_change < 1e-13,
        "reached {:.2e}",
        chart.report.best_change
    );
    // The estimate against the built map: min |T′| / |T′(z_c)| over the room's cells.
    let measured = chart.report.crowding;
    eprintln!("room: estimate {est:.2e}, measured {measured:.2e}");
    assert!(measured > 1e-3, "measured crowding {measured:.2e}");
    let goal = p(4.0, 2.5);
    for start in [p(0.5, 0.5), p(7.5, 4.5), p(7.5, 0.5), p(0.5, 4.5)] {
        let route = atlas.route(start, goal).unwrap();
        let run = atlas
            .run_kinematic(&route, &AtlasRunParams::default())
            .unwrap();
        assert!(
            run.reached_goal,
            "start {start}: {:.2e} from the goal",
            run.final_distance
        );
    }
}

/// The same room with a side room behind a 0.8 m door: two charts (the estimate below the
/// threshold), each built to 1e-13.
#[test]
fn a_room_behind_a_narrow_door_is_split() {
    let grid = room(Some(0.8));
    let dec = decomposed(&grid, 0.15);
    let est = dec.single_chart_crowding;
    assert!(
        est < DEFAULT_MIN_SINGLE_CROWDING,
        "estimate {est:.2e}, pieces {:?}",
        dec.pieces
    );
    let atlas = Atlas::build(&grid, 0.15, &AtlasParams::default()).unwrap();
    assert!(atlas.charts.len() >= 2, "{} charts", atlas.charts.len());
    assert!(atlas.failed.is_empty(), "{:?}", atlas.failed);
    for c in &atlas.charts {
        assert!(
            c.report.best_change < 1e-13,
            "chart {} reached {:.2e}",
            c.piece,
            c.report.best_change
        );
    }
    // The door is where the side room's piece meets the rest.
    assert!(
        dec.doors
            .iter()
            .any(|d| (d.midpoint - C64::new(8.0, 2.5)).norm() < 0.2),
        "doors {:?}",
        dec.doors
    );
}

/// On the crowding family Ω_L the estimate follows the single map's measured min |T′| /
/// |T′(z_c)| (built to rounding, so exact for this purpose) over three decades, and decides
/// one chart at L = 3, several at L = 4 and 5.
#[test]
fn the_estimate_follows_the_built_map_on_the_crowding_family() {
    for (l, one) in [(3.0, true), (4.0, false), (5.0, false)] {
        let grid = rasterize(&conav::atlas::stadium(l).unwrap(), 0.02);
        let dec = decomposed(&grid, 0.05);
        let est = dec.single_chart_crowding;
        let mut forced = AtlasParams::default();
        forced.decompose.min_single_crowding = 0.0;
        let atlas = Atlas::build(&grid, 0.05, &forced).unwrap();
        let measured = atlas.charts[0].report.crowding;
        eprintln!("Ω_{l}: estimate {est:.2e}, measured {measured:.2e}");
        assert!(
            (0.5..6.0).contains(&(est / measured)),
            "Ω_{l}: estimate {est:.2e}, measured {measured:.2e}"
        );
        assert_eq!(
            dec.pieces.len() == 1,
            one,
            "Ω_{l}: {} pieces",
            dec.pieces.len()
        );
    }
}

/// The TurtleBot3 world (an arena with nine pillars) is one chart: its map builds to 1e-13 and
/// every robot of the shipped scene arrives.
#[test]
fn the_turtlebot3_world_is_one_chart() {
    let p = C64::new;
    let grid = scene_map("maps/turtlebot3-world").unwrap();
    let atlas = Atlas::build(&grid, 0.105, &AtlasParams::default()).unwrap();
    let est = atlas.decomposition.single_chart_crowding;
    assert!(
        atlas.is_single(),
        "{} charts, estimate {est:.2e}",
        atlas.charts.len()
    );
    let r = &atlas.charts[0].report;
    assert!(r.best_change < 1e-13, "reached {:.2e}", r.best_change);
    let goal = p(-2.0, -0.5);
    for start in [p(1.8, 0.5), p(0.55, -0.55), p(-0.5, 1.8), p(0.5, -1.9)] {
        let route = atlas.route(start, goal).unwrap();
        let run = atlas
            .run_kinematic(&route, &AtlasRunParams::default())
            .unwrap();
        assert!(
            run.reached_goal,
            "start {start}: {:.2e} from the goal",
            run.final_distance
        );
    }
}

#[test]
#[ignore]
fn single_chart_table() {
    let p = C64::new;
    let only = std::env::var("ONECHART_CASES").unwrap_or_default();
    let want = |name: &str| only.is_empty() || only.split(',').any(|w| name.contains(w));
    for l in [2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0] {
        let name = format!("stadium L={l}");
        if want(&name) {
            let grid = rasterize(&conav::atlas::stadium(l).unwrap(), 0.02);
            let (s, g) = (p(-(l - 1.0), 0.1), p(l - 1.0, -0.1));
            measure(&name, &grid, 0.05, g, &[s]);
        }
    }
    if want("dumbbell") {
        measure(
            "dumbbell",
            &samples::dumbbell(),
            0.2,
            p(7.5, 3.0),
            &[p(1.5, 1.0)],
        );
    }
    if want("three rooms") {
        let starts = [p(1.0, 8.5), p(13.5, 4.0), p(14.0, 1.2), p(0.6, 0.6)];
        measure(
            "three rooms",
            &samples::three_rooms(),
            0.2,
            p(7.5, 6.0),
            &starts,
        );
    }
    if want("wing") {
        let starts = [
            p(3.5, 10.0),
            p(24.5, 10.0),
            p(27.0, 6.0),
            p(1.0, 6.0),
            p(24.0, 2.0),
        ];
        measure(
            "wing",
            &samples::hospital_wing(),
            0.2,
            p(10.5, 2.5),
            &starts,
        );
    }
    let maps: [(&str, f64, C64, Vec<C64>); 7] = [
        (
            "office",
            0.15,
            p(4.6, 3.4),
            vec![p(2.0, 4.8), p(7.2, 5.9), p(0.8, 0.8), p(9.3, 3.0)],
        ),
        (
            "maps/turtlebot3-world",
            0.105,
            p(-2.0, -0.5),
            vec![p(1.8, 0.5), p(0.55, -0.55), p(-0.5, 1.8), p(0.5, -1.9)],
        ),
        (
            "maps/lse-arena",
            0.15,
            p(1.0, 0.725),
            vec![p(3.0, 1.975), p(0.5, 1.975), p(3.5, 0.725)],
        ),
        (
            "maps/aws-small-house",
            0.15,
            p(1.0, 0.5),
            vec![p(-8.0, -3.0), p(8.0, -1.0), p(-1.5, 4.8), p(-1.0, -4.5)],
        ),
        (
            "maps/aws-small-warehouse",
            0.2,
            p(0.0, 0.0),
            vec![p(3.5, -5.0), p(5.5, -7.0)],
        ),
        (
            "maps/nav2-depot",
            0.2,
            p(4.0, 7.5),
            vec![p(19.7, 3.3), p(22.3, 5.6), p(25.0, 4.4), p(10.0, 13.0)],
        ),
        (
            "maps/nav2-warehouse",
            0.25,
            p(-12.9, 21.6),
            vec![p(-5.4, -12.5), p(2.1, -14.3), p(10.7, -7.1), p(2.8, 14.4)],
        ),
    ];
    for (dir, radius, goal, starts) in maps {
        if want(dir)
            && let Some(grid) = scene_map(dir)
        {
            measure(dir, &grid, radius, goal, &starts);
        }
    }
}

/// Where u / c is smallest (where the estimate is taken), against the single map's |T′| there
/// (`ONECHART_CASES` = office, dumbbell, lse; the TurtleBot3 world otherwise).
#[test]
#[ignore]
fn where_the_estimate_is_smallest() {
    use conav::atlas::crowding::HarmonicMeasure;
    use conav::occupancy::CellIndex;
    let case = std::env::var("ONECHART_CASES").unwrap_or("maps/turtlebot3-world".into());
    let (grid, radius) = match case.as_str() {
        "office" => (scene_map("office").unwrap(), 0.15),
        "dumbbell" => (samples::dumbbell(), 0.2),
        "lse" => (scene_map("maps/lse-arena").unwrap(), 0.15),
        _ => (scene_map("maps/turtlebot3-world").unwrap(), 0.105),
    };
    let params = AtlasParams::default();
    let mut cleaned = grid.clone();
    remove_specks(&mut cleaned, params.charts.grid.free_space.min_speck_cells);
    let field = DistanceField::compute(&cleaned);
    let dec = decompose(&field, radius, &DecomposeParams::default()).unwrap();
    let (w, h, res) = (cleaned.width(), cleaned.height(), cleaned.resolution());
    let d: Vec<f64> = (0..w * h)
        .map(|k| field.center_distance(CellIndex::new(k / w, k % w)))
        .collect();
    let width = |k: usize| (d[k] - radius).max(0.5 * res);
    let feasible: Vec<bool> = d
        .iter()
        .map(|&v| v - std::f64::consts::FRAC_1_SQRT_2 * res > radius)
        .collect();
    let peak = (0..w * h)
        .filter(|&k| feasible[k])
        .max_by(|&a, &b| d[a].total_cmp(&d[b]).then(b.cmp(&a)))
        .unwrap();
    let mut part_peak = vec![0.0f64; dec.pieces.len()];
    for (k, l) in dec.labels.iter().enumerate() {
        if let Some(l) = *l {
            part_peak[l as usize] = part_peak[l as usize].max(width(k));
        }
    }
    let core: Vec<bool> = (0..w * h)
        .map(|k| dec.labels[k].is_some_and(|l| width(k) >= 0.5 * part_peak[l as usize]))
        .collect();
    let u = HarmonicMeasure::solve(
        &feasible,
        w,
        h,
        peak,
        0.5 * width(peak) / res,
        conav::atlas::crowding::Obstacles::Floating,
    )
    .unwrap();
    let at = |k: usize| cleaned.cell_center(CellIndex::new(k / w, k % w));
    eprintln!(
        "{case}: peak {} d {:.3}, flux {:.3}, pieces {}",
        at(peak),
        d[peak],
        u.flux(),
        dec.pieces.len()
    );
    let mut forced = params.clone();
    forced.decompose.min_single_crowding = 0.0;
    let atlas = Atlas::build(&grid, radius, &forced).unwrap();
    let chart = &atlas.charts[0];
    let t_c = chart.map.eval(chart.center).unwrap().dw.norm();
    let mut rows: Vec<(f64, usize)> = (0..w * h)
        .filter(|&k| core[k])
        .filter_map(|k| Some((u.at(k)? / width(k), k)))
        .collect();
    rows.sort_by(|a, b| a.0.total_cmp(&b.0));
    for &(v, k) in rows
        .iter()
        .take(8)
        .chain(rows.iter().step_by(rows.len() / 8 + 1))
    {
        let z = at(k);
        let t = chart
            .map
            .eval(z)
            .map(|x| x.dw.norm() / t_c)
            .unwrap_or(f64::NAN);
        eprintln!(
            "  {z:.2}: u {:.2e}, c {:.3}, u/c {v:.2e}, |T′|/|T′(c)| {t:.2e}, piece {:?}",
            u.at(k).unwrap(),
            width(k),
            dec.labels[k]
        );
    }
}

/// The obstacles (8-connected blocked components off the grid's border) next to the free
/// component around the largest clearance, and that component's perimeter (cell edges).
fn holes_and_perimeter(field: &DistanceField, radius: f64) -> (usize, f64) {
    use conav::occupancy::CellIndex;
    let grid = field.grid();
    let (w, h, res) = (grid.width(), grid.height(), grid.resolution());
    let d: Vec<f64> = (0..w * h)
        .map(|k| field.center_distance(CellIndex::new(k / w, k % w)))
        .collect();
    let feasible: Vec<bool> = d
        .iter()
        .map(|&v| v - std::f64::consts::FRAC_1_SQRT_2 * res > radius)
        .collect();
    let peak = (0..w * h)
        .filter(|&k| feasible[k])
        .max_by(|&a, &b| d[a].total_cmp(&d[b]))
        .unwrap();
    let mut open = vec![false; w * h];
    let mut stack = vec![peak];
    open[peak] = true;
    let four = |k: usize| {
        let (r, c) = (k / w, k % w);
        let mut v = Vec::with_capacity(4);
        if c > 0 {
            v.push(k - 1)
        }
        if c + 1 < w {
            v.push(k + 1)
        }
        if r > 0 {
            v.push(k - w)
        }
        if r + 1 < h {
            v.push(k + w)
        }
        v
    };
    while let Some(k) = stack.pop() {
        for n in four(k) {
            if feasible[n] && !open[n] {
                open[n] = true;
                stack.push(n);
            }
        }
    }
    let mut edges = 0usize;
    for k in 0..w * h {
        if open[k] {
            edges += four(k).into_iter().filter(|&n| !open[n]).count();
        }
    }
    let mut seen = vec![false; w * h];
    let mut holes = 0;
    for s in 0..w * h {
        if open[s] || seen[s] {
            continue;
        }
        seen[s] = true;
        stack.push(s);
        let mut outer = false;
        while let Some(k) = stack.pop() {
            let (r, c) = (k / w, k % w);
            outer |= r == 0 || c == 0 || r + 1 == h || c + 1 == w;
            for dr in -1isize..=1 {
                for dc in -1isize..=1 {
                    let (rr, cc) = (r as isize + dr, c as isize + dc);
                    if rr < 0 || cc < 0 || rr >= h as isize || cc >= w as isize {
                        continue;
                    }
                    let n = rr as usize * w + cc as usize;
                    if !open[n] && !seen[n] {
                        seen[n] = true;
                        stack.push(n);
                    }
                }
            }
        }
        holes += usize::from(!outer);
    }
    (holes, edges as f64 * res)
}
