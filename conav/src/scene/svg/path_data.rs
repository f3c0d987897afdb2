//! SVG path data as absolute subpaths: svgtypes' segments resolved by the SVG rules for
//! relative coordinates, H/V, the reflected control points of S/T and the implicit moveto
//! after Z, with arcs in centre form.

use kurbo::{Point, Vec2};

use super::{SvgProblem, ellipse_point};

/// One drawn piece of a subpath, in absolute coordinates, ending at [`Curve::end`].
#[derive(Debug, Clone, Copy)]
pub(super) enum Curve {
    Line(Point),
    Quad(Point, Point),
    Cubic(Point, Point, Point),
    /// An arc in centre form and its exact SVG end point.
    Arc(kurbo::Arc, Point),
}

impl Curve {
    pub(super) fn end(&self) -> Point {
        match *self {
            Curve::Line(p) | Curve::Quad(_, p) | Curve::Cubic(_, _, p) | Curve::Arc(_, p) => p,
        }
    }

    /// Every point that places the piece (an arc's radii as a point), checked for size before
    /// anything is computed.
    pub(super) fn points(&self) -> Vec<Point> {
        match *self {
            Curve::Line(p) => vec![p],
            Curve::Quad(p1, p) => vec![p1, p],
            Curve::Cubic(p1, p2, p) => vec![p1, p2, p],
            Curve::Arc(arc, p) => vec![arc.center, arc.radii.to_point(), p],
        }
    }

    /// Points that, with the start, span about the piece's extent (control points; an arc's
    /// middle), for the size estimate before flattening.
    pub(super) fn hull(&self) -> Vec<Point> {
        match *self {
            Curve::Arc(arc, p) => {
                let middle = arc.start_angle + 0.5 * arc.sweep_angle;
                vec![ellipse_point(&arc, middle), p]
            }
            _ => self.points(),
        }
    }
}

/// A piece with the 1-based number and the letter of the segment it came from, for messages.
#[derive(Debug, Clone, Copy)]
pub(super) struct Piece {
    pub(super) segment: usize,
    pub(super) command: char,
    pub(super) curve: Curve,
}

#[derive(Debug, Clone)]
pub(super) struct Subpath {
    pub(super) start: Point,
    /// The segment that set `start` (a moveto, or the first piece after a Z).
    pub(super) start_segment: usize,
    pub(super) pieces: Vec<Piece>,
    pub(super) closed: bool,
}

/// Collects subpaths by SVG's rules: a piece after Z starts a new subpath at the old start.
#[derive(Debug, Default)]
pub(super) struct Builder {
    pub(super) subpaths: Vec<Subpath>,
    current: Point,
    start: Point,
    open: bool,
}

impl Builder {
    pub(super) fn move_to(&mut self, segment: usize, p: Point) {
        self.subpaths.push(Subpath {
            start: p,
            start_segment: segment,
            pieces: Vec::new(),
            closed: false,
        });
        (self.current, self.start, self.open) = (p, p, true);
    }

    pub(super) fn push(&mut self, segment: usize, command: char, curve: Curve) {
        if !self.open {
            self.move_to(segment, self.start);
        }
        self.current = curve.end();
        let subpath = self.subpaths.last_mut().expect("move_to above made one");
        subpath.pieces.push(Piece {
            segment,
            command,
            curve,
        });
    }

    pub(super) fn close(&mut self) {
        if let Some(subpath) = self.subpaths.last_mut() {
            subpath.closed = true;
        }
        (self.current, self.open) = (self.start, false);
    }
}

/// SVG path data as absolute subpaths.
pub(super) fn parse_path_data(d: &str) -> Result<Vec<Subpath>, SvgProblem> {
    use svgtypes::PathSegment as S;
    let mut b = Builder::default();
    // What the next S (T) reflects: the second control point of a C/S (the control point of a
    // Q/T) right before it; after any other command it uses the current point.
    let mut cubic_control = None;
    let mut quad_control = None;
    for (index, segment) in svgtypes::PathParser::from(d).enumerate() {
        let segment = segment.map_err(|error| syntax_problem(d, &error))?;
        let number = index + 1;
        let c = b.current;
        let abs = segment.is_abs();
        let at = |x: f64, y: f64| {
            if abs {
                Point::new(x, y)
            } else {
                Point::new(c.x + x, c.y + y)
            }
        };
        let reflect = |control: Option<Point>| control.map_or(c, |q: Point| c + (c - q));
        let (mut next_cubic, mut next_quad) = (None, None);
        let curve = match segment {
            S::MoveTo { x, y, .. } => {
                b.move_to(number, at(x, y));
                None
            }
            S::LineTo { x, y, .. } => Some(Curve::Line(at(x, y))),
            S::HorizontalLineTo { x, .. } => Some(Curve::Line(Point::new(at(x, 0.0).x, c.y))),
            S::VerticalLineTo { y, .. } => Some(Curve::Line(Point::new(c.x, at(0.0, y).y))),
            S::CurveTo {
                x1,
                y1,
                x2,
                y2,
                x,
                y,
                ..
            } => {
                next_cubic = Some(at(x2, y2));
                Some(Curve::Cubic(at(x1, y1), at(x2, y2), at(x, y)))
            }
            S::SmoothCurveTo { x2, y2, x, y, .. } => {
                next_cubic = Some(at(x2, y2));
                Some(Curve::Cubic(reflect(cubic_control), at(x2, y2), at(x, y)))
            }
            S::Quadratic { x1, y1, x, y, .. } => {
                next_quad = Some(at(x1, y1));
                Some(Curve::Quad(at(x1, y1), at(x, y)))
            }
            S::SmoothQuadratic { x, y, .. } => {
                let control = reflect(quad_control);
                next_quad = Some(control);
                Some(Curve::Quad(control, at(x, y)))
            }
            S::EllipticalArc {
                rx,
                ry,
                x_axis_rotation,
                large_arc,
                sweep,
                x,
                y,
                ..
            } => {
                let arc = kurbo::SvgArc {
                    from: c,
                    to: at(x, y),
                    radii: Vec2::new(rx, ry),
                    x_rotation: x_axis_rotation.to_radians(),
                    large_arc,
                    sweep,
                };
                // `None`: a zero radius (or coincident ends), which SVG draws as a line.
                Some(match kurbo::Arc::from_svg_arc(&arc) {
                    Some(centre_form) => Curve::Arc(centre_form, arc.to),
                    None => Curve::Line(arc.to),
                })
            }
            S::ClosePath { .. } => {
                b.close();
                None
            }
        };
        if let Some(curve) = curve {
            b.push(number, char::from(segment.command()), curve);
        }
        (cubic_control, quad_control) = (next_cubic, next_quad);
    }
    Ok(b.subpaths)
}

pub(super) fn syntax_problem(d: &str, error: &svgtypes::Error) -> SvgProblem {
    use svgtypes::Error as E;
    // svgtypes counts characters from 1.
    let position = match *error {
        E::UnexpectedData(p) | E::InvalidNumber(p) => Some(p),
        E::InvalidChar(_, p) | E::InvalidString(_, p) => Some(p),
        _ => None,
    };
    let near = position.map(|p| d.chars().skip(p.saturating_sub(1)).take(12).collect());
    SvgProblem::Syntax {
        message: error.to_string(),
        near,
    }
}
