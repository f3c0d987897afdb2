//! Large inputs: 10 trajectories of 10⁴ points and a 400×400 contour grid. The test checks
//! that lines are simplified to pixel size and prints the time taken (speed targets belong in
//! benchmarks; run with `--nocapture` to see the timings).

use conav::C64;
use conav::plot::*;
use std::time::Instant;

/// The SVG's polyline vertex count.
fn vertices(svg: &str) -> usize {
    svg.split("points=\"")
        .skip(1)
        .map(|s| s.split('"').next().unwrap().split_whitespace().count())
        .sum()
}

#[test]
fn ten_long_trajectories_and_a_big_grid_render_quickly() {
    let bounds = Bounds::square(C64::new(0.0, 0.0), 1.05).unwrap();
    let t0 = Instant::now();
    let field = ScalarGrid::sample(&bounds, 400, 400, |z| {
        if z.norm() < 1.0 {
            (z.re * 3.0).sin() * (z.im * 2.0).cos() + z.norm_sqr()
        } else {
            f64::NAN
        }
    });
    let sampled = t0.elapsed();

    let t1 = Instant::now();
    let mut fig = Figure::new(bounds, 800).title("10 × 10⁴-point trajectories");
    let circle: Vec<C64> = (0..2000)
        .map(|k| C64::from_polar(1.0, k as f64 * std::f64::consts::TAU / 2000.0))
        .collect();
    fig.fill_outside(&circle, Fill::EXTERIOR);
    let levels: Vec<f64> = (0..20).map(|k| -0.8 + 0.1 * k as f64).collect();
    fig.contours(&field, &levels, ContourStyle::default());
    let mut input_points = 0;
    for i in 0..10 {
        // A decaying spiral with a small wiggle: 10⁴ points, smooth at pixel scale.
        let path: Vec<C64> = (0..10_000)
            .map(|k| {
                let t = k as f64 / 10_000.0;
                let r = 0.9 * (1.0 - t) + 0.01 * (40.0 * t).sin();
                C64::from_polar(r, 6.0 * t + i as f64 * 0.6)
            })
            .collect();
        input_points += path.len();
        fig.polyline(&path, Stroke::trajectory(i));
    }
    let built = t1.elapsed();

    let t2 = Instant::now();
    let svg = fig.to_svg_string().unwrap();
    let drawn = t2.elapsed();
    let t3 = Instant::now();
    let png = fig.to_png_bytes().unwrap();
    let rastered = t3.elapsed();

    let v = vertices(&svg);
    println!(
        "sample 400×400: {sampled:.1?}; contours + items: {built:.1?}; SVG: {drawn:.1?} \
         ({} KiB, {v} vertices for {input_points} trajectory points); PNG: {rastered:.1?} \
         ({} KiB); total {:.1?}",
        svg.len() / 1024,
        png.len() / 1024,
        built + drawn + rastered
    );
    // Simplification: far fewer vertices than input points, and the SVG stays small.
    assert!(
        v < input_points / 4,
        "{v} vertices for {input_points} input points"
    );
    assert!(svg.len() < 4 << 20, "SVG of {} bytes", svg.len());
    let dir = std::env::temp_dir().join("conav-plot-demo");
    std::fs::create_dir_all(&dir).unwrap();
    fig.save(&dir, "large").unwrap();
}
