//! map_server files: YAML keys and defaults, PGM/PNG decoding, map_server's classification
//! (negate, thresholds, trinary/scale/raw, RGB(A) averaging), row order, and every error
//! with the message a user sees.

use conav::C64;
use conav::occupancy::{Cell, CellIndex};
use conav::scene::{
    Classification, ImageProblem, MapMode, OccupancyFileProblem, load_occupancy_map,
};
use std::path::{Path, PathBuf};

/// A scratch folder removed at the end of the test.
struct Dir(PathBuf);

impl Dir {
    fn new(tag: &str) -> Dir {
        let d = std::env::temp_dir().join(format!("conav-occ-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&d).expect("temp dir");
        Dir(d)
    }
    fn write(&self, name: &str, bytes: &[u8]) -> PathBuf {
        let p = self.0.join(name);
        std::fs::write(&p, bytes).expect("write");
        p
    }
    fn yaml(&self, name: &str, text: &str) -> PathBuf {
        self.write(name, text.as_bytes())
    }
    fn png(&self, name: &str, w: u32, h: u32, data: &[u8], color: Color) -> PathBuf {
        let p = self.0.join(name);
        let file = std::io::BufWriter::new(std::fs::File::create(&p).expect("png file"));
        let mut encoder = png::Encoder::new(file, w, h);
        let (color, depth) = match color {
            Color::L8 => (png::ColorType::Grayscale, png::BitDepth::Eight),
            Color::La8 => (png::ColorType::GrayscaleAlpha, png::BitDepth::Eight),
            Color::Rgb8 => (png::ColorType::Rgb, png::BitDepth::Eight),
            Color::Rgba8 => (png::ColorType::Rgba, png::BitDepth::Eight),
            Color::L16 => (png::ColorType::Grayscale, png::BitDepth::Sixteen),
        };
        encoder.set_color(color);
        encoder.set_depth(depth);
        let mut writer = encoder.write_header().expect("png header");
        writer.write_image_data(data).expect("png data");
        writer.finish().expect("png end");
        p
    }
}

impl Drop for Dir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Pixel layouts of the test PNGs.
#[derive(Clone, Copy)]
enum Color {
    L8,
    La8,
    Rgb8,
    Rgba8,
    L16,
}

/// A binary PGM of `w × h` pixels, rows top first.
fn pgm(w: usize, h: usize, data: &[u8]) -> Vec<u8> {
    let mut bytes = format!("P5\n{w} {h}\n255\n").into_bytes();
    bytes.extend_from_slice(data);
    bytes
}

const BASIC: &str = "image: map.pgm\nresolution: 0.05\norigin: [-1.0, 2.0, 0.0]\n";

/// The cells of a loaded map as rows top first, for comparison with an image.
fn rows_top_first(path: &Path) -> Vec<Vec<Cell>> {
    let g = load_occupancy_map(path).unwrap_or_else(|e| panic!("{e}"));
    (0..g.height())
        .rev()
        .map(|r| {
            (0..g.width())
                .map(|c| g.cell(CellIndex::new(r, c)))
                .collect()
        })
        .collect()
}

use Cell::{Free as F, Occupied as O, Unknown as U};

#[test]
fn a_pgm_loads_with_map_server_geometry_and_defaults() {
    let d = Dir::new("basic");
    // Top row: black, map_saver's unknown 205, white; bottom row: 254 (free), 0, 100.
    d.write("map.pgm", &pgm(3, 2, &[0, 205, 255, 254, 0, 100]));
    let yaml = d.yaml("map.yaml", BASIC);
    let g = load_occupancy_map(&yaml).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((g.width(), g.height(), g.resolution()), (3, 2, 0.05));
    assert_eq!((g.origin(), g.yaw()), (C64::new(-1.0, 2.0), 0.0));
    // Row 0 is the image's last row; 100 → p = 0.608 < 0.65: unknown with the defaults.
    assert_eq!(rows_top_first(&yaml), vec![vec![O, U, F], vec![F, O, U]]);
    // The cell at the world origin + (0.5, 0.5) cells is the bottom-left pixel.
    let p = C64::new(-1.0 + 0.025, 2.0 + 0.025);
    assert_eq!(g.cell_at(p), Some(CellIndex::new(0, 0)));
    // An ASCII PGM (P2) and an absolute image path give the same map.
    let ascii = d.write(
        "ascii.pgm",
        b"P2\n# comment\n3 2\n255\n0 205 255\n254 0 100\n",
    );
    let yaml2 = d.yaml(
        "ascii.yaml",
        &format!(
            "image: {}\nresolution: 0.05\norigin: [-1.0, 2.0, 0.0]\n",
            ascii.display()
        ),
    );
    assert_eq!(rows_top_first(&yaml2), rows_top_first(&yaml));
}

#[test]
fn thresholds_negate_and_yaw() {
    let d = Dir::new("negate");
    d.write("map.pgm", &pgm(4, 1, &[0, 60, 200, 255]));
    // p = (255 − v)/255 = 1, 0.765, 0.216, 0; thresholds 0.7 / 0.3.
    let base = "image: map.pgm\nresolution: 1\norigin: [0, 0, 0.5]\noccupied_thresh: 0.7\nfree_thresh: 0.3\n";
    assert_eq!(
        rows_top_first(&d.yaml("a.yaml", base)),
        vec![vec![O, O, F, F]]
    );
    // negate: p = v/255 = 0, 0.235, 0.784, 1.
    let neg = format!("{base}negate: 1\n");
    assert_eq!(
        rows_top_first(&d.yaml("b.yaml", &neg)),
        vec![vec![F, F, O, O]]
    );
    let g = load_occupancy_map(&d.0.join("b.yaml")).unwrap();
    assert_eq!(g.yaw(), 0.5);
    // The map_server rule is strict on both sides: p exactly at a threshold is unknown.
    d.write("edge.pgm", &pgm(2, 1, &[51, 204]));
    let edge = "image: edge.pgm\nresolution: 1\norigin: [0, 0, 0]\noccupied_thresh: 0.8\nfree_thresh: 0.2\n";
    assert_eq!(rows_top_first(&d.yaml("c.yaml", edge)), vec![vec![U, U]]);
}

#[test]
fn classification_of_each_mode() {
    let c = |mode, negate| Classification {
        mode,
        negate,
        occupied_thresh: 0.65,
        free_thresh: 0.196,
    };
    let tri = c(MapMode::Trinary, false);
    assert_eq!(tri.classify(&[254]), F);
    assert_eq!(tri.classify(&[205]), U);
    assert_eq!(tri.classify(&[0]), O);
    // RGB is averaged: (255 + 255 + 0)/3 = 170 → p = 0.333, unknown.
    assert_eq!(tri.classify(&[255, 255, 0]), U);
    // Trinary keeps alpha in the mean (map_server): a transparent white pixel averages to
    // 191.25 → p = 0.25, unknown; scale drops alpha from the mean and calls it unknown.
    assert_eq!(tri.classify(&[255, 255, 255, 0]), U);
    assert_eq!(tri.classify(&[255, 255, 255, 255]), F);
    let scale = c(MapMode::Scale, false);
    assert_eq!(scale.classify(&[255, 255, 255, 254]), U);
    assert_eq!(scale.classify(&[255, 255, 255, 255]), F);
    assert_eq!(scale.classify(&[0, 255]), O, "gray + opaque alpha");
    assert_eq!(scale.classify(&[0, 10]), U, "gray + transparent alpha");
    assert_eq!(scale.classify(&[128]), U, "between the thresholds");
    // Raw: the value is the occupancy percentage; negate does not apply.
    for negate in [false, true] {
        let raw = c(MapMode::Raw, negate);
        assert_eq!(raw.classify(&[0]), F, "negate {negate}");
        assert_eq!(raw.classify(&[19]), F);
        assert_eq!(raw.classify(&[20]), U);
        assert_eq!(raw.classify(&[65]), U);
        assert_eq!(raw.classify(&[66]), O);
        assert_eq!(raw.classify(&[100]), O);
        assert_eq!(raw.classify(&[101]), U);
        assert_eq!(raw.classify(&[255]), U);
    }
    assert_eq!(c(MapMode::Trinary, true).classify(&[254]), O);
}

#[test]
fn png_images_of_every_8_bit_layout() {
    let d = Dir::new("png");
    let head = "resolution: 0.1\norigin: [0, 0, 0]\n";
    d.png("gray.png", 2, 2, &[0, 255, 205, 254], Color::L8);
    let y = d.yaml("gray.yaml", &format!("image: gray.png\n{head}"));
    assert_eq!(rows_top_first(&y), vec![vec![O, F], vec![U, F]]);
    d.png("rgb.png", 2, 1, &[255, 255, 0, 10, 20, 0], Color::Rgb8);
    let y = d.yaml("rgb.yaml", &format!("image: rgb.png\n{head}"));
    assert_eq!(rows_top_first(&y), vec![vec![U, O]]);
    let rgba = [255, 255, 255, 255, 255, 255, 255, 100];
    d.png("rgba.png", 2, 1, &rgba, Color::Rgba8);
    let y = d.yaml(
        "rgba.yaml",
        &format!("image: rgba.png\n{head}mode: scale\n"),
    );
    assert_eq!(rows_top_first(&y), vec![vec![F, U]]);
    d.png("la.png", 2, 1, &[0, 255, 0, 0], Color::La8);
    let y = d.yaml("la.yaml", &format!("image: la.png\n{head}mode: scale\n"));
    assert_eq!(rows_top_first(&y), vec![vec![O, U]]);
    d.write("raw.pgm", &pgm(3, 1, &[0, 100, 255]));
    let y = d.yaml("raw.yaml", &format!("image: raw.pgm\n{head}mode: raw\n"));
    assert_eq!(rows_top_first(&y), vec![vec![F, O, U]]);
}

/// The message of a failed load, after checking it names the YAML file.
fn message(path: &Path) -> (String, OccupancyFileProblem) {
    match load_occupancy_map(path) {
        Ok(_) => panic!("{} loaded", path.display()),
        Err(e) => {
            let text = e.to_string();
            let prefix = format!("{}: ", path.display());
            assert!(text.starts_with(&prefix), "no file name in {text:?}");
            (text[prefix.len()..].to_string(), *e.problem)
        }
    }
}

#[test]
fn every_yaml_error_names_the_key() {
    let d = Dir::new("yaml-errors");
    d.write("map.pgm", &pgm(1, 1, &[255]));
    let ok = "image: map.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n";
    let cases: &[(&str, &str)] = &[
        (
            "resolution: 0.05\norigin: [0, 0, 0]\n",
            "missing key `image` (the map image, a PGM or PNG file relative to this file)",
        ),
        (
            "image: map.pgm\norigin: [0, 0, 0]\n",
            "missing key `resolution` (metres per cell)",
        ),
        (
            "image: map.pgm\nresolution: 0.05\n",
            "missing key `origin` ([x, y, yaw] of the lower-left corner of the image)",
        ),
        (
            "image: map.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nfree_tresh: 0.1\n",
            "unknown field `free_tresh`, expected one of `image`, `resolution`, `origin`, `negate`, \
          `occupied_thresh`, `free_thresh`, `mode` at line 4, column 1",
        ),
        (
            "image: map.pgm\nresolution: abc\norigin: [0, 0, 0]\n",
            "resolution: invalid floating point at line 2, column 13",
        ),
        (
            "image: map.pgm\nresolution: 0.05\norigin: [0, 0, 0\n",
            "origin: unclosed bracket '[' at line 3, column 9",
        ),
        (
            "image: map.pgm\nresolution: 0\norigin: [0, 0, 0]\n",
            "resolution = 0 must be positive",
        ),
        (
            "image: map.pgm\nresolution: -0.05\norigin: [0, 0, 0]\n",
            "resolution = -0.05 must be positive",
        ),
        (
            "image: map.pgm\nresolution: .nan\norigin: [0, 0, 0]\n",
            "resolution = NaN is not a finite number",
        ),
        (
            "image: map.pgm\nresolution: .inf\norigin: [0, 0, 0]\n",
            "resolution = inf is not a finite number",
        ),
        (
            "image: map.pgm\nresolution: 1\norigin: [0, 0]\n",
            "origin must be [x, y, yaw], got 2 numbers",
        ),
        (
            "image: map.pgm\nresolution: 1\norigin: [.nan, 0, 0]\n",
            "origin[0] (x) = NaN is not a finite number",
        ),
        (
            "image: map.pgm\nresolution: 1\norigin: [0, -.inf, 0]\n",
            "origin[1] (y) = -inf is not a finite number",
        ),
        (
            "image: map.pgm\nresolution: 1\norigin: [0, 0, .inf]\n",
            "origin[2] (yaw) = inf is not a finite number",
        ),
        (
            "image: map.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 2\n",
            "negate = 2 must be 0 or 1",
        ),
        (
            "image: map.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: true\n",
            "negate: invalid i64 at line 4, column 9",
        ),
        (
            "image: map.pgm\nresolution: 1\norigin: [0, 0, 0]\noccupied_thresh: 1.5\n",
            "occupied_thresh = 1.5 must be between 0 and 1",
        ),
        (
            "image: map.pgm\nresolution: 1\norigin: [0, 0, 0]\nfree_thresh: -0.1\n",
            "free_thresh = -0.1 must be between 0 and 1",
        ),
        (
            "image: map.pgm\nresolution: 1\norigin: [0, 0, 0]\nfree_thresh: .nan\n",
            "free_thresh = NaN is not a finite number",
        ),
        (
            "image: map.pgm\nresolution: 1\norigin: [0, 0, 0]\nfree_thresh: 0.7\n",
            "free_thresh = 0.7 must be below occupied_thresh = 0.65",
        ),
        (
            "image: map.pgm\nresolution: 1\norigin: [0, 0, 0]\nmode: fancy\n",
            "mode = \"fancy\" must be trinary, scale or raw",
        ),
        (
            "image: ''\nresolution: 1\norigin: [0, 0, 0]\n",
            "image = \"\" must name the map image file",
        ),
        ("- 1\n- 2\n", "expected mapping start at line 1, column 1"),
    ];
    for (k, (text, expected)) in cases.iter().enumerate() {
        let path = d.yaml(&format!("case{k}.yaml"), text);
        let (msg, _) = message(&path);
        assert_eq!(&msg, expected, "case {k}: {text:?}");
    }
    assert!(load_occupancy_map(&d.yaml("ok.yaml", ok)).is_ok());
    let (msg, problem) = message(&d.0.join("absent.yaml"));
    assert!(
        matches!(problem, OccupancyFileProblem::Io(_)),
        "{problem:?}"
    );
    assert!(msg.starts_with("cannot read the file: "), "{msg}");
}

#[test]
fn every_image_error_names_the_image() {
    let d = Dir::new("image-errors");
    let yaml = |name: &str| {
        d.yaml(
            &format!("{name}.yaml"),
            &format!("image: {name}\nresolution: 1\norigin: [0, 0, 0]\n"),
        )
    };
    let dir = d.0.display().to_string();
    let cases: Vec<(&str, Option<&[u8]>, String)> = vec![
        (
            "absent.pgm",
            None,
            "cannot read it: No such file or directory (os error 2)".into(),
        ),
        (
            "text.pgm",
            Some(b"hello, map"),
            "is not a PNG or PGM image (the only formats map images may have)".into(),
        ),
        (
            "jpeg.jpg",
            Some(b"\xff\xd8\xff\xe0\x00\x10JFIF\x00"),
            "is not a PNG or PGM image (the only formats map images may have)".into(),
        ),
        (
            "short.pgm",
            Some(b"P5 4 4 255\n\x00\x01"),
            "cannot be decoded: PGM: the pixel data ends after 2 of 16 bytes".into(),
        ),
        ("badhead.pgm", Some(b"P5 4 x 255\n"), String::new()),
        (
            "empty.pgm",
            Some(b"P5 0 0 255\n"),
            "is empty (0×0 pixels)".into(),
        ),
        (
            "wide.pgm",
            Some(b"P5 20000 3 255\n"),
            "is 20000×3 pixels; at most 16384 on a side and 67108864 pixels are supported".into(),
        ),
        (
            "huge.pgm",
            Some(b"P5 9000 9000 255\n"),
            "is 9000×9000 pixels; at most 16384 on a side and 67108864 pixels are supported".into(),
        ),
        (
            "deep.pgm",
            Some(b"P5 1 1 65535\n\x00\x01"),
            "has 16-bit gray pixels; map images must be 8-bit gray, gray+alpha, RGB or RGBA".into(),
        ),
    ];
    for (name, bytes, expected) in cases {
        if let Some(bytes) = bytes {
            d.write(name, bytes);
        }
        let (msg, problem) = message(&yaml(name));
        let lead = format!("image = \"{name}\" ({dir}/{name}) ");
        assert!(
            msg.starts_with(&lead),
            "{name}: {msg:?} does not start with {lead:?}"
        );
        let rest = &msg[lead.len()..];
        if expected.is_empty() {
            assert!(rest.starts_with("cannot be decoded: "), "{name}: {rest}");
        } else {
            assert_eq!(rest, expected, "{name}");
        }
        assert!(
            matches!(problem, OccupancyFileProblem::Image { .. }),
            "{problem:?}"
        );
    }
    // 16-bit PNG too.
    d.png("deep.png", 1, 1, &[0, 1], Color::L16);
    match message(&yaml("deep.png")).1 {
        OccupancyFileProblem::Image {
            problem: ImageProblem::Color { color },
            ..
        } => assert_eq!(color, "16-bit gray"),
        other => panic!("{other:?}"),
    }
}
