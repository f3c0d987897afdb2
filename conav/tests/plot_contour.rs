//! Contour lines against exact level sets: circles of f = x² + y², with and without masks.

use conav::C64;
use conav::plot::*;

fn paraboloid(n: usize, mask: impl Fn(C64) -> bool + Sync) -> ScalarGrid {
    let b = Bounds::square(C64::new(0.0, 0.0), 1.5).unwrap();
    ScalarGrid::sample(&b, n, n, |z| if mask(z) { f64::NAN } else { z.norm_sqr() })
}

fn polygon_area(pts: &[C64]) -> f64 {
    let n = pts.len();
    (0..n)
        .map(|k| pts[k].re * pts[(k + 1) % n].im - pts[(k + 1) % n].re * pts[k].im)
        .sum::<f64>()
        .abs()
        / 2.0
}

/// Largest distance of a contour vertex from the circle of radius r.
fn radial_error(lines: &[ContourLine], r: f64) -> f64 {
    lines
        .iter()
        .flat_map(|l| &l.points)
        .map(|p| (p.norm() - r).abs())
        .fold(0.0, f64::max)
}

#[test]
fn level_sets_of_a_paraboloid_are_circles() {
    for n in [31, 61, 121, 241, 401] {
        let g = paraboloid(n, |_| false);
        let h = g.dx();
        for r in [0.3, 0.7, 1.2] {
            let lines = contour_lines(&g, r * r);
            assert_eq!(lines.len(), 1, "r={r}, n={n}: {} lines", lines.len());
            let line = &lines[0];
            assert_eq!(line.closure, Closure::Closed, "r={r}, n={n}");
            let err = radial_error(&lines, r);
            assert!(
                err < h,
                "radial error {err:.2e} ≥ spacing {h:.2e} at r={r}, n={n}"
            );
            // Linear interpolation of a quadratic along an edge: error ≤ h²/(4r) or so.
            assert!(
                err < h * h / r,
                "radial error {err:.2e} not O(h²) (h={h:.2e}) at r={r}"
            );
            let area = polygon_area(&line.points);
            let exact = std::f64::consts::PI * r * r;
            assert!(
                (area - exact).abs() < 2.0 * std::f64::consts::PI * r * h,
                "area {area:.5} vs πr² = {exact:.5} at r={r}, n={n}"
            );
            // Consecutive vertices are at most a cell diagonal apart: the line is connected.
            let closing = [line.points[line.points.len() - 1], line.points[0]];
            let gap = line
                .points
                .windows(2)
                .chain(std::iter::once(&closing[..]))
                .map(|w| (w[1] - w[0]).norm())
                .fold(0.0, f64::max);
            assert!(
                gap <= h * 2f64.sqrt() + 1e-12,
                "gap {gap:.2e} > cell diagonal at n={n}"
            );
        }
    }
}

#[test]
fn radial_error_falls_as_h_squared() {
    let errs: Vec<f64> = [41, 81, 161, 321]
        .iter()
        .map(|&n| radial_error(&contour_lines(&paraboloid(n, |_| false), 0.49), 0.7))
        .collect();
    for w in errs.windows(2) {
        let ratio = w[0] / w[1];
        assert!(
            ratio > 3.0,
            "error ratio {ratio:.2} on halving h (errors {errs:.2?})"
        );
    }
}

#[test]
fn masked_cells_cut_lines_and_never_hold_a_vertex() {
    let hole = C64::new(0.5, 0.0);
    let masked = move |z: C64| z.norm() > 1.0 || (z - hole).norm() < 0.15;
    let g = paraboloid(301, masked);
    let h = g.dx();

    // Inside the data, away from the hole: a full circle.
    let lines = contour_lines(&g, 0.8 * 0.8);
    assert_eq!(lines.len(), 1);
    assert_eq!(lines[0].closure, Closure::Closed);

    // Beyond the data: nothing, in particular no line along the mask's edge.
    assert!(contour_lines(&g, 1.2 * 1.2).is_empty());
    assert!(contour_lines(&g, f64::NAN).is_empty());

    // Through the hole: one open arc whose ends sit at the hole's edge.
    let lines = contour_lines(&g, 0.5 * 0.5);
    assert_eq!(lines.len(), 1, "{} lines", lines.len());
    let arc = &lines[0];
    assert_eq!(arc.closure, Closure::Open);
    for end in [arc.points[0], arc.points[arc.points.len() - 1]] {
        let d = (end - hole).norm() - 0.15;
        assert!(
            d >= 0.0 && d < 2.0 * h,
            "arc end {end} is {d:.2e} from the hole's edge"
        );
    }
    for p in arc.points.iter() {
        assert!(!masked(*p), "vertex {p} lies in the masked region");
    }
    assert!(radial_error(&lines, 0.5) < h * h);
}

#[test]
fn contour_lines_at_keeps_the_order_of_levels() {
    let g = paraboloid(101, |_| false);
    let levels = [0.64, 0.09, 0.25];
    let lines = contour_lines_at(&g, &levels);
    let got: Vec<f64> = lines.iter().map(|l| l.level).collect();
    assert_eq!(got, levels.to_vec());
}
