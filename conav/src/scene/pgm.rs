//! Netpbm gray maps (PGM, `P2` ASCII and `P5` binary), the format map_server writes.
//!
//! ```text
//! header:  P2|P5  width  height  maxval      (tokens separated by whitespace; `#` starts a
//!                                              comment that runs to the end of the line)
//! P5:      one whitespace byte, then width·height samples of 1 byte (maxval < 256)
//! P2:      width·height decimal samples separated by whitespace
//! ```
//!
//! Samples are scaled to 0–255 (`round(255 v / maxval)`), as image decoders do, so a map with
//! maxval 100 classifies the same as one with maxval 255. maxval ≥ 256 (two bytes per sample)
//! is refused as 16-bit gray: map images are 8-bit.

use super::occupancy_image::{ImageProblem, Pixels, check_size};

/// Whether `bytes` start like a PGM file.
pub(crate) fn is_pgm(bytes: &[u8]) -> bool {
    matches!(bytes, [b'P', b'2' | b'5', ..])
}

/// Decodes a PGM file's contents (header checked before any pixel is read).
pub(crate) fn decode(bytes: &[u8]) -> Result<Pixels, ImageProblem> {
    let ascii = bytes.get(1) == Some(&b'2');
    let mut header = Tokens { bytes, at: 2 };
    let width = header.number("width")?;
    let height = header.number("height")?;
    let maxval = header.number("maxval")?;
    let (width, height) = (to_u32(width, "width")?, to_u32(height, "height")?);
    check_size(width, height)?;
    if maxval == 0 {
        return Err(undecodable("maxval is 0"));
    }
    if maxval > 255 {
        return Err(ImageProblem::Color {
            color: "16-bit gray".to_string(),
        });
    }
    let count = width as usize * height as usize;
    let mut data = Vec::with_capacity(count);
    if ascii {
        for k in 0..count {
            let v = header.number("sample").map_err(|_| {
                undecodable(&format!("the pixel data ends after {k} of {count} samples"))
            })?;
            if v > maxval {
                return Err(undecodable(&format!(
                    "sample {k} is {v}, above maxval {maxval}"
                )));
            }
            data.push(scale(v, maxval));
        }
    } else {
        // Exactly one whitespace byte separates maxval from the samples.
        let start = header.at + 1;
        let samples = bytes.get(start..).unwrap_or(&[]);
        if samples.len() < count {
            return Err(undecodable(&format!(
                "the pixel data ends after {} of {count} bytes",
                samples.len()
            )));
        }
        data.extend(
            samples[..count]
                .iter()
                .map(|&v| scale(u64::from(v), maxval)),
        );
    }
    Ok(Pixels {
        width: width as usize,
        height: height as usize,
        channels: 1,
        data,
    })
}

fn scale(v: u64, maxval: u64) -> u8 {
    if maxval == 255 {
        v as u8
    } else {
        ((255 * v + maxval / 2) / maxval) as u8
    }
}

fn to_u32(v: u64, what: &str) -> Result<u32, ImageProblem> {
    u32::try_from(v).map_err(|_| undecodable(&format!("the {what} {v} is too large")))
}

fn undecodable(why: &str) -> ImageProblem {
    ImageProblem::Undecodable(format!("PGM: {why}"))
}

/// Whitespace-separated decimal tokens of a PGM header (and of P2 data), skipping comments.
struct Tokens<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Tokens<'_> {
    fn number(&mut self, what: &str) -> Result<u64, ImageProblem> {
        loop {
            match self.bytes.get(self.at) {
                Some(b'#') => {
                    while !matches!(self.bytes.get(self.at), None | Some(b'\n' | b'\r')) {
                        self.at += 1;
                    }
                }
                Some(c) if c.is_ascii_whitespace() => self.at += 1,
                _ => break,
            }
        }
        let start = self.at;
        while self.bytes.get(self.at).is_some_and(u8::is_ascii_digit) {
            self.at += 1;
        }
        let token = &self.bytes[start..self.at];
        let text = std::str::from_utf8(token).unwrap_or("");
        let ends_well = self
            .bytes
            .get(self.at)
            .is_none_or(|c| c.is_ascii_whitespace() || *c == b'#');
        match text.parse::<u64>() {
            Ok(v) if ends_well => Ok(v),
            _ => {
                let found = self.bytes.get(start..(start + 12).min(self.bytes.len()));
                let found = String::from_utf8_lossy(found.unwrap_or(&[]));
                Err(undecodable(&format!(
                    "expected the {what} (a decimal number) at byte {start}, found {found:?}"
                )))
            }
        }
    }
}
