//! Map images (PGM P2/P5 or PNG, 8-bit) decoded and classified into cells as ROS map_server
//! does.
//!
//! Per pixel, with channel values 0–255:
//!
//! ```text
//! v = mean of the channels: gray, gray+alpha, RGB or RGBA; alpha is left out of the mean
//!     except in trinary mode (map_server's quirk, kept for identical maps)
//! trinary, scale:  p = (255 − v)/255, or v/255 if negate
//!                  occupied if p > occupied_thresh, free if p < free_thresh, else unknown;
//!                  scale: a pixel with alpha < 255 is unknown
//! raw:             r = round(v) (negate ignored, as in nav2's map_io);
//!                  r ∈ 0..=100 → p = r/100 classified by the thresholds, else unknown
//! ```
//!
//! The image's first row is the top of the map: it becomes the grid's last row. Scale mode's
//! partial occupancies (between the thresholds) are unknown here: a 3-state grid has no
//! "partly occupied", and both are blocked for a robot.

use super::pgm;
use crate::occupancy::Cell;
use std::path::Path;

/// The largest image side accepted, in pixels.
pub const MAX_IMAGE_SIDE: u32 = 16384;
/// The largest image accepted, in pixels: 64 Mi cells, 410 m square at 5 cm, for which free
/// space extraction peaks at about 1 GiB (an f64 clearance field, a u32 distance transform and
/// byte-sized cells and masks).
pub const MAX_IMAGE_CELLS: u64 = 1 << 26;

/// How pixel values become occupancy (map_server's `mode`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MapMode {
    /// Free, occupied or unknown by the thresholds (map_server's default).
    Trinary,
    /// As trinary, but transparent pixels are unknown (and partial occupancy is unknown).
    Scale,
    /// Pixel values are occupancy percentages 0–100; anything else is unknown.
    Raw,
}

/// The map_server classification parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Classification {
    pub mode: MapMode,
    /// Dark pixels are free, light ones occupied.
    pub negate: bool,
    pub occupied_thresh: f64,
    pub free_thresh: f64,
}

impl Classification {
    /// The cell of a pixel with channel values `channels` (1–4 of them; the second of two and
    /// the fourth of four are alpha).
    pub fn classify(&self, channels: &[u8]) -> Cell {
        let has_alpha = channels.len() == 2 || channels.len() == 4;
        let alpha = if has_alpha {
            channels[channels.len() - 1]
        } else {
            255
        };
        let averaged = if has_alpha && self.mode != MapMode::Trinary {
            &channels[..channels.len() - 1]
        } else {
            channels
        };
        let v = averaged.iter().map(|&c| f64::from(c)).sum::<f64>() / averaged.len() as f64;
        let p = match self.mode {
            MapMode::Raw => {
                let r = v.round();
                if r > 100.0 {
                    return Cell::Unknown;
                }
                r / 100.0
            }
            MapMode::Scale if alpha < 255 => return Cell::Unknown,
            _ if self.negate => v / 255.0,
            _ => (255.0 - v) / 255.0,
        };
        if p > self.occupied_thresh {
            Cell::Occupied
        } else if p < self.free_thresh {
            Cell::Free
        } else {
            Cell::Unknown
        }
    }
}

/// Why an image cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum ImageProblem {
    #[error("cannot read it: {0}")]
    Unreadable(#[source] std::io::Error),
    #[error("is not a PNG or PGM image (the only formats map images may have)")]
    Format,
    #[error("cannot be decoded: {0}")]
    Undecodable(String),
    #[error("is empty ({width}×{height} pixels)")]
    Empty { width: u32, height: u32 },
    #[error(
        "is {width}×{height} pixels; at most {MAX_IMAGE_SIDE} on a side and {MAX_IMAGE_CELLS} \
         pixels are supported"
    )]
    TooLarge { width: u32, height: u32 },
    #[error("has {color} pixels; map images must be 8-bit gray, gray+alpha, RGB or RGBA")]
    Color { color: String },
}

/// A decoded 8-bit image: `channels` values per pixel, rows top first.
pub(crate) struct Pixels {
    pub width: usize,
    pub height: usize,
    pub channels: usize,
    pub data: Vec<u8>,
}

/// Decodes a PGM or PNG file, recognised by its content, refusing oversized and non-8-bit
/// images before decoding the pixels.
pub(crate) fn read_pixels(path: &Path) -> Result<Pixels, ImageProblem> {
    let bytes = std::fs::read(path).map_err(ImageProblem::Unreadable)?;
    if bytes.starts_with(PNG_SIGNATURE) {
        decode_png(&bytes)
    } else if pgm::is_pgm(&bytes) {
        pgm::decode(&bytes)
    } else {
        Err(ImageProblem::Format)
    }
}

const PNG_SIGNATURE: &[u8] = b"\x89PNG\r\n\x1a\n";

/// Refuses empty and oversized images (before their pixels are decoded).
pub(crate) fn check_size(width: u32, height: u32) -> Result<(), ImageProblem> {
    if width == 0 || height == 0 {
        return Err(ImageProblem::Empty { width, height });
    }
    if width > MAX_IMAGE_SIDE
        || height > MAX_IMAGE_SIDE
        || u64::from(width) * u64::from(height) > MAX_IMAGE_CELLS
    {
        return Err(ImageProblem::TooLarge { width, height });
    }
    Ok(())
}

/// A PNG with palettes, low bit depths and transparency chunks expanded to 8-bit channels.
fn decode_png(bytes: &[u8]) -> Result<Pixels, ImageProblem> {
    let undecodable = |e: png::DecodingError| ImageProblem::Undecodable(e.to_string());
    // The size is checked below, before any pixel is decoded; the decoder's own 64 MiB cap
    // would refuse RGBA maps that are within MAX_IMAGE_CELLS.
    let limits = png::Limits { bytes: usize::MAX };
    let mut decoder = png::Decoder::new_with_limits(std::io::Cursor::new(bytes), limits);
    decoder.set_transformations(png::Transformations::EXPAND);
    let mut reader = decoder.read_info().map_err(undecodable)?;
    let (width, height) = (reader.info().width, reader.info().height);
    check_size(width, height)?;
    let channels = match reader.output_color_type() {
        (color, png::BitDepth::Eight) => color.samples(),
        (color, depth) => {
            return Err(ImageProblem::Color {
                color: describe(color, depth),
            });
        }
    };
    let size = reader
        .output_buffer_size()
        .ok_or(ImageProblem::TooLarge { width, height })?;
    let mut data = vec![0; size];
    let frame = reader.next_frame(&mut data).map_err(undecodable)?;
    data.truncate(frame.buffer_size());
    Ok(Pixels {
        width: width as usize,
        height: height as usize,
        channels,
        data,
    })
}

fn describe(color: png::ColorType, depth: png::BitDepth) -> String {
    let bits = match depth {
        png::BitDepth::One => 1,
        png::BitDepth::Two => 2,
        png::BitDepth::Four => 4,
        png::BitDepth::Eight => 8,
        png::BitDepth::Sixteen => 16,
    };
    let kind = match color {
        png::ColorType::Grayscale => "gray",
        png::ColorType::GrayscaleAlpha => "gray+alpha",
        png::ColorType::Rgb => "RGB",
        png::ColorType::Rgba => "RGBA",
        png::ColorType::Indexed => "indexed-colour",
    };
    format!("{bits}-bit {kind}")
}

/// The cells of `pixels` classified by `classification`, bottom row first (the image's last
/// row becomes row 0).
pub(crate) fn classify_pixels(pixels: &Pixels, classification: &Classification) -> Vec<Cell> {
    let row_len = pixels.width * pixels.channels;
    pixels
        .data
        .chunks_exact(row_len)
        .rev()
        .flat_map(|row| {
            row.chunks_exact(pixels.channels)
                .map(|px| classification.classify(px))
        })
        .collect()
}
