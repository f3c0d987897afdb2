//! Colours, line and fill styles, markers and text styles: the look of figure items.
//!
//! All sizes are in output pixels of the figure (the SVG user unit; the PNG pixel at scale 1).
//! The defaults aim at a clean paper figure: thin dark outlines, light grey obstacles, a
//! lighter grey exterior, and a colour-blind-aware palette for trajectories.

/// An sRGB colour with opacity `alpha` ∈ [0, 1].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Color {
    pub r: u8,
    pub g: u8,
    pub b: u8,
    pub alpha: f64,
}

impl Color {
    /// An opaque colour.
    pub const fn rgb(r: u8, g: u8, b: u8) -> Color {
        Color {
            r,
            g,
            b,
            alpha: 1.0,
        }
    }

    /// The same colour with opacity `alpha` (clamped to [0, 1] when drawn).
    pub const fn with_alpha(self, alpha: f64) -> Color {
        Color { alpha, ..self }
    }

    pub const BLACK: Color = Color::rgb(0, 0, 0);
    pub const WHITE: Color = Color::rgb(255, 255, 255);
    /// Dark grey for outlines and axes.
    pub const DARK_GREY: Color = Color::rgb(0x33, 0x33, 0x33);
    /// Grey for filled obstacles.
    pub const OBSTACLE_GREY: Color = Color::rgb(0xbd, 0xbd, 0xbd);
    /// Light grey for the region outside the workspace.
    pub const EXTERIOR_GREY: Color = Color::rgb(0xe4, 0xe4, 0xe4);
}

/// Distinguishable colours for several trajectories, in order of use: the Tableau-10 hues
/// without its grey and olive, which would vanish against grey obstacles.
pub const PALETTE: [Color; 8] = [
    Color::rgb(0x1f, 0x77, 0xb4), // blue
    Color::rgb(0xd6, 0x27, 0x28), // red
    Color::rgb(0x2c, 0xa0, 0x2c), // green
    Color::rgb(0xff, 0x7f, 0x0e), // orange
    Color::rgb(0x94, 0x67, 0xbd), // purple
    Color::rgb(0x17, 0xbe, 0xcf), // cyan
    Color::rgb(0xe3, 0x77, 0xc2), // pink
    Color::rgb(0x8c, 0x56, 0x4b), // brown
];

/// The `i`-th palette colour, cycling after [`PALETTE`]`.len()`.
pub fn palette(i: usize) -> Color {
    PALETTE[i % PALETTE.len()]
}

/// How a line is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stroke {
    pub color: Color,
    /// Line width in output pixels.
    pub width: f64,
}

impl Stroke {
    pub const fn new(color: Color, width: f64) -> Stroke {
        Stroke { color, width }
    }

    /// A trajectory line in the `i`-th palette colour.
    pub fn trajectory(i: usize) -> Stroke {
        Stroke::new(palette(i), 1.3)
    }

    /// A thin dark outline (boundaries).
    pub const OUTLINE: Stroke = Stroke::new(Color::DARK_GREY, 0.9);
}

/// How an area is drawn: a fill colour and an optional edge.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fill {
    pub color: Color,
    pub edge: Option<Stroke>,
}

impl Fill {
    /// A fill without an edge.
    pub const fn solid(color: Color) -> Fill {
        Fill { color, edge: None }
    }

    /// The same fill with an edge.
    pub const fn with_edge(self, edge: Stroke) -> Fill {
        Fill {
            edge: Some(edge),
            ..self
        }
    }

    /// Grey obstacles with a thin dark edge.
    pub const OBSTACLE: Fill = Fill::solid(Color::OBSTACLE_GREY).with_edge(Stroke::OUTLINE);
    /// The region outside the workspace: light grey, edged by the outer boundary.
    pub const EXTERIOR: Fill = Fill::solid(Color::EXTERIOR_GREY).with_edge(Stroke::OUTLINE);
}

/// The shape of a point marker.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Marker {
    /// A ring (conventionally: a start point).
    Circle,
    /// A filled disk.
    Disk,
    /// A filled five-pointed star (conventionally: a goal).
    Star,
    /// A diagonal cross ×.
    Cross,
    /// An upright cross +.
    Plus,
    /// A filled square.
    Square,
}

/// Colour and size of a marker.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MarkerStyle {
    pub color: Color,
    /// Outer diameter in output pixels.
    pub size: f64,
    /// Line width of the outlined shapes (circle, crosses) in output pixels.
    pub line_width: f64,
}

impl MarkerStyle {
    pub const fn new(color: Color, size: f64) -> MarkerStyle {
        MarkerStyle {
            color,
            size,
            line_width: 1.4,
        }
    }
}

/// Where a label's text goes relative to its anchor point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Placement {
    /// Centred on the point.
    Center,
    /// To the right of the point, vertically centred.
    Right,
    /// To the left of the point, vertically centred.
    Left,
    /// Above the point, horizontally centred.
    Above,
    /// Below the point, horizontally centred.
    Below,
}

/// How a text label is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TextStyle {
    pub color: Color,
    /// Font size (em height) in output pixels.
    pub size: f64,
    pub placement: Placement,
    /// Gap between the point and the text, in output pixels (ignored when centred).
    pub offset: f64,
}

impl TextStyle {
    /// Text `offset` 6 px from its point.
    pub const fn new(color: Color, size: f64, placement: Placement) -> TextStyle {
        TextStyle {
            color,
            size,
            placement,
            offset: 6.0,
        }
    }

    /// The same style with the text `offset` pixels from its point (clear of a marker).
    pub const fn with_offset(self, offset: f64) -> TextStyle {
        TextStyle { offset, ..self }
    }
}

impl Default for TextStyle {
    /// Black 11 px text 6 px to the right of the point.
    fn default() -> TextStyle {
        TextStyle::new(Color::BLACK, 11.0, Placement::Right)
    }
}

/// How the lines of different contour levels are coloured.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LevelColors {
    /// Every level in one colour.
    Uniform(Color),
    /// Levels coloured by value along viridis, from dark violet (lowest) to yellow-green (highest).
    Viridis,
}

/// How contour lines are drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContourStyle {
    /// Line width in output pixels.
    pub width: f64,
    pub colors: LevelColors,
}

impl ContourStyle {
    pub const fn new(width: f64, colors: LevelColors) -> ContourStyle {
        ContourStyle { width, colors }
    }
}

impl Default for ContourStyle {
    /// Thin viridis lines.
    fn default() -> ContourStyle {
        ContourStyle::new(0.7, LevelColors::Viridis)
    }
}

/// Sampled viridis colour map (matplotlib's), at t = 0, 1/8, …, 1.
const VIRIDIS: [(u8, u8, u8); 9] = [
    (0x44, 0x01, 0x54),
    (0x47, 0x2c, 0x7a),
    (0x3b, 0x51, 0x8b),
    (0x2c, 0x71, 0x8e),
    (0x21, 0x90, 0x8d),
    (0x27, 0xad, 0x81),
    (0x5c, 0xc8, 0x63),
    (0xaa, 0xdc, 0x32),
    (0xfd, 0xe7, 0x25),
];

/// The viridis colour at `t` ∈ [0, 1] (clamped), linearly interpolated between samples.
pub fn viridis(t: f64) -> Color {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let s = t * (VIRIDIS.len() - 1) as f64;
    let i = (s.floor() as usize).min(VIRIDIS.len() - 2);
    let f = s - i as f64;
    let lerp = |a: u8, b: u8| (a as f64 + f * (b as f64 - a as f64)).round() as u8;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    Color::rgb(lerp(a.0, b.0), lerp(a.1, b.1), lerp(a.2, b.2))
}

impl LevelColors {
    /// The colour of `level` among levels spanning [`lo`, `hi`].
    pub(crate) fn color(&self, level: f64, lo: f64, hi: f64) -> Color {
        match *self {
            LevelColors::Uniform(c) => c,
            LevelColors::Viridis if hi <= lo => viridis(0.5),
            // Stop at 0.9: the last viridis yellow is hard to see on white.
            LevelColors::Viridis => viridis(0.9 * (level - lo) / (hi - lo)),
        }
    }
}

/// Where the legend box sits: in a corner inside the plot area, or below the plot.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum LegendPosition {
    #[default]
    UpperRight,
    UpperLeft,
    LowerRight,
    LowerLeft,
    /// Under the x-axis label, outside the axes, in as many columns as fit the plot's width:
    /// it covers nothing and leaves the plot's range alone (the figure grows taller).
    Below,
}

/// The symbol drawn before a legend entry's text.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LegendKey {
    /// A short line (trajectories, contours).
    Line(Stroke),
    /// A marker (start, goal).
    Marker(Marker, MarkerStyle),
    /// A small filled square (obstacles, exterior).
    Area(Fill),
}
