//! Writes a scene whose boundaries are the given scene's boundaries sampled as rounded
//! polygons: every boundary at `vertices` points of equal arc length (160 by default), as a `polygon` with corners rounded to 0.4 × its shortest edge (the largest radius
//! a polygon allows is half its shortest edge). The shipped `scenes/paper-fig2-polygons.toml`
//! (the letter-C workspace of the paper's Fig. 2 as 160-gons) is
//!
//! ```text
//! cargo run --release -p conav --example make_polygon_scene -- scenes/paper-fig2.toml 160 > scenes/paper-fig2-polygons.toml
//! ```

use conav::geometry::Curve;
use conav::scene::Scene;
use conav::transform::BoundaryRole;
use std::fmt::Write;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args()
        .nth(1)
        .ok_or("usage: make_polygon_scene <scene.toml> [vertices]")?;
    let vertices: usize = std::env::args().nth(2).map_or(Ok(160), |v| v.parse())?;
    let scene = Scene::load(&path)?;
    let region = &scene.region;
    let polygon = |role: BoundaryRole| {
        let shape = region.shape(role);
        // Equal arc length between vertices, from a dense polyline of the curve.
        let dense = 64 * vertices;
        let fine: Vec<_> = (0..=dense)
            .map(|j| shape.point(std::f64::consts::TAU * j as f64 / dense as f64))
            .collect();
        let mut length = vec![0.0];
        for w in fine.windows(2) {
            length.push(length[length.len() - 1] + (w[1] - w[0]).norm());
        }
        let total = length[dense];
        let mut k = 0;
        let points: Vec<_> = (0..vertices)
            .map(|j| {
                let s = total * j as f64 / vertices as f64;
                while length[k + 1] < s {
                    k += 1;
                }
                let f = (s - length[k]) / (length[k + 1] - length[k]);
                fine[k] + (fine[k + 1] - fine[k]) * f
            })
            .collect();
        let shortest = (0..vertices)
            .map(|j| (points[(j + 1) % vertices] - points[j]).norm())
            .fold(f64::INFINITY, f64::min);
        let mut text = String::from("shape = \"polygon\"\ncorner_radius = ");
        write!(text, "{:.6e}\nvertices = [", 0.4 * shortest).expect("to a string");
        for (j, p) in points.iter().enumerate() {
            let sep = if j % 4 == 0 { "\n  " } else { " " };
            write!(text, "{sep}[{:.12}, {:.12}],", p.re, p.im).expect("to a string");
        }
        text.push_str("\n]\n");
        text
    };
    let center = region.default_center();
    let center = scene.center.unwrap_or(center);
    let mut out = format!(
        "# {path} with every boundary sampled at {vertices} points of equal arc length\n\
         # as a rounded polygon (corner radius 0.4 × its shortest edge), written by\n\
         # `cargo run --release -p conav --example make_polygon_scene -- {path} {vertices}`:\n\
         # a benchmark of node counts for polygonal boundaries.\n\n[workspace]\ncenter = [{}, {}]\n\n[workspace.boundary]\n",
        center.re, center.im
    );
    out.push_str(&polygon(BoundaryRole::Outer));
    for i in 0..region.obstacle_count() {
        out.push_str("\n[[obstacles]]\n");
        out.push_str(&polygon(BoundaryRole::Obstacle(i)));
    }
    if let Some(nav) = &scene.navigation {
        let goal = nav.goal;
        write!(out, "\n[navigation]\ngoal = [{}, {}]\n", goal.re, goal.im)?;
    }
    print!("{out}");
    Ok(())
}
