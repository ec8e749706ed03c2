//! Radiance RGBE (`.hdr`): our own reader (flat, old-style and adaptive run-length scanlines,
//! all eight orientations) and a writer that uses the image crate's encoder for the pixels and
//! splices our `GONIO_*` header lines in after `FORMAT=`.

use super::{KEY_FLUX, KEY_LAYOUT, KEY_SCALE, KEY_SOURCE, MetaBuilder, one_line};
use crate::{Error, LAYOUT, Ldt, check_dimensions};

const FORMAT: &str = "hdr";
/// A header longer than this is not a header: refuse instead of scanning a whole file.
const MAX_HEADER: usize = 64 * 1024;

fn header_err(line: usize, message: impl Into<String>) -> Error {
    Error::Header {
        format: FORMAT,
        line,
        message: message.into(),
    }
}

/// One axis of the resolution line, e.g. `-Y 512`.
#[derive(Clone, Copy)]
struct Axis {
    negative: bool,
    is_y: bool,
    len: u64,
}

/// Splits off the next `\n`-terminated line (without the terminator, or a trailing `\r`).
fn next_line<'a>(bytes: &'a [u8], pos: &mut usize, line: usize) -> Result<&'a str, Error> {
    let rest = &bytes[*pos..];
    let Some(end) = rest.iter().position(|&b| b == b'\n') else {
        return Err(Error::Truncated {
            format: FORMAT,
            what: format!("the header stops at line {line} without a resolution line"),
        });
    };
    *pos += end + 1;
    let raw = &rest[..end];
    let raw = raw.strip_suffix(b"\r").unwrap_or(raw);
    std::str::from_utf8(raw).map_err(|_| header_err(line, "the line is not text (UTF-8)"))
}

fn parse_axis(sign_axis: &str, len: &str, line: usize) -> Result<Axis, Error> {
    let expected = "a resolution line such as \"-Y 512 +X 512\"";
    let (negative, is_y) = match sign_axis {
        "-Y" => (true, true),
        "+Y" => (false, true),
        "-X" => (true, false),
        "+X" => (false, false),
        other => {
            return Err(header_err(
                line,
                format!("found {other:?}, expected {expected}"),
            ));
        }
    };
    let len = len.parse::<u64>().map_err(|_| {
        header_err(
            line,
            format!("{len:?} is not a pixel count; expected {expected}"),
        )
    })?;
    Ok(Axis {
        negative,
        is_y,
        len,
    })
}

/// Decodes a Radiance HDR file into an LDT.
pub(crate) fn decode(bytes: &[u8]) -> Result<Ldt, Error> {
    let mut pos = 0;
    let mut line = 1;
    let magic = next_line(bytes, &mut pos, line)?;
    if !(magic.starts_with("#?RADIANCE") || magic.starts_with("#?RGBE")) {
        return Err(header_err(
            1,
            format!("found {magic:?}, expected \"#?RADIANCE\" (a Radiance HDR file)"),
        ));
    }
    let mut meta = MetaBuilder::default();
    let mut exposure = 1.0f64;
    let mut saw_format = false;
    loop {
        line += 1;
        if pos > MAX_HEADER {
            return Err(header_err(
                line,
                "no blank line ends the header in the first 64 KiB",
            ));
        }
        let text = next_line(bytes, &mut pos, line)?;
        if text.is_empty() {
            break;
        }
        if text.starts_with('#') {
            continue;
        }
        let Some((name, value)) = text.split_once('=') else {
            return Err(header_err(
                line,
                format!("found {text:?}, expected NAME=value"),
            ));
        };
        match name {
            "FORMAT" => {
                if value.trim() != "32-bit_rle_rgbe" {
                    return Err(header_err(
                        line,
                        format!("FORMAT={value} is not supported; expected 32-bit_rle_rgbe"),
                    ));
                }
                saw_format = true;
            }
            // Radiance multiplies pixels by EXPOSURE when it adjusts a picture; undo it so the
            // values stay those the picture was made with.
            "EXPOSURE" => match value.trim().parse::<f64>() {
                Ok(e) if e.is_finite() && e > 0.0 => exposure *= e,
                _ => {
                    return Err(header_err(
                        line,
                        format!("EXPOSURE={value} is not a positive number"),
                    ));
                }
            },
            _ => meta.entry(name, value).map_err(|e| match e {
                Error::Metadata { .. } | Error::Layout(_) => header_err(line, e.to_string()),
                other => other,
            })?,
        }
    }
    if !saw_format {
        return Err(header_err(
            line,
            "the header has no FORMAT=32-bit_rle_rgbe line",
        ));
    }
    line += 1;
    let res = next_line(bytes, &mut pos, line)?;
    let parts: Vec<&str> = res.split_whitespace().collect();
    if parts.len() != 4 {
        return Err(header_err(
            line,
            format!("found {res:?}, expected a resolution line such as \"-Y 512 +X 512\""),
        ));
    }
    let major = parse_axis(parts[0], parts[1], line)?;
    let minor = parse_axis(parts[2], parts[3], line)?;
    if major.is_y == minor.is_y {
        return Err(header_err(
            line,
            format!("{res:?} names the same axis twice"),
        ));
    }
    let (width, height) = if major.is_y {
        (minor.len, major.len)
    } else {
        (major.len, minor.len)
    };
    let n = check_dimensions(FORMAT, width, height)?;
    let data = &bytes[pos..];
    let scan_len = minor.len as usize;
    let scans = major.len as usize;
    // The least bytes a scanline can take: 4 per pixel flat, or a 4-byte marker and two bytes
    // per run of up to 127 in each of 4 channels when run-length encoded.
    let rle_ok = (8..=0x7fff).contains(&scan_len);
    let min_scan = if rle_ok {
        (4 * scan_len).min(4 + 8 * scan_len.div_ceil(127))
    } else {
        4 * scan_len
    };
    if data.len() < min_scan * scans {
        return Err(Error::Truncated {
            format: FORMAT,
            what: format!(
                "{} bytes of pixel data cannot hold {scans} scanlines of {scan_len} pixels",
                data.len()
            ),
        });
    }
    let scale = (1.0 / exposure) as f32;
    let mut texels = vec![[0.0f32; 3]; n as usize * n as usize];
    let mut reader = Scanlines {
        data,
        pos: 0,
        scan_len,
        rle_ok,
    };
    let mut scan = vec![[0u8; 4]; scan_len];
    for k in 0..scans {
        reader.read(k, &mut scan)?;
        for (m, px) in scan.iter().enumerate() {
            // Radiance names the axes as seen on screen: -Y runs down the picture, +X to the
            // right. The first axis is the slow one, so scanlines are rows or columns.
            let (x, y) = if major.is_y {
                let row = if major.negative { k } else { scans - 1 - k };
                let col = if minor.negative { scan_len - 1 - m } else { m };
                (col, row)
            } else {
                let col = if major.negative { scans - 1 - k } else { k };
                let row = if minor.negative { m } else { scan_len - 1 - m };
                (col, row)
            };
            let rgb = rgbe_to_f32(*px);
            texels[y * n as usize + x] = [rgb[0] * scale, rgb[1] * scale, rgb[2] * scale];
        }
    }
    meta.into_ldt(n, texels)
}

/// Decodes one RGBE pixel as the image crate does: mantissa · 2^(e − 136), so that values the
/// encoder wrote exactly (1.0 among them) come back exactly.
fn rgbe_to_f32(px: [u8; 4]) -> [f32; 3] {
    if px[3] == 0 {
        return [0.0; 3];
    }
    let f = 2.0f32.powi(i32::from(px[3]) - 136);
    [
        f32::from(px[0]) * f,
        f32::from(px[1]) * f,
        f32::from(px[2]) * f,
    ]
}

/// Reads scanlines of RGBE pixels, in whichever of the three encodings each one uses.
struct Scanlines<'a> {
    data: &'a [u8],
    pos: usize,
    scan_len: usize,
    rle_ok: bool,
}

impl Scanlines<'_> {
    fn byte(&mut self, k: usize) -> Result<u8, Error> {
        let b = *self.data.get(self.pos).ok_or_else(|| Error::Truncated {
            format: FORMAT,
            what: format!("in scanline {k} of the pixel data"),
        })?;
        self.pos += 1;
        Ok(b)
    }

    fn pixel(&mut self, k: usize) -> Result<[u8; 4], Error> {
        Ok([self.byte(k)?, self.byte(k)?, self.byte(k)?, self.byte(k)?])
    }

    fn read(&mut self, k: usize, out: &mut [[u8; 4]]) -> Result<(), Error> {
        let first = self.pixel(k)?;
        if self.rle_ok && first[0] == 2 && first[1] == 2 && first[2] & 0x80 == 0 {
            let len = usize::from(first[2]) << 8 | usize::from(first[3]);
            if len != self.scan_len {
                return Err(Error::Corrupt {
                    format: FORMAT,
                    what: format!(
                        "scanline {k} says it is {len} pixels long; the header says {}",
                        self.scan_len
                    ),
                });
            }
            self.read_adaptive(k, out)
        } else {
            self.read_flat(k, first, out)
        }
    }

    /// The "new" encoding: each of the four components run-length encoded separately.
    fn read_adaptive(&mut self, k: usize, out: &mut [[u8; 4]]) -> Result<(), Error> {
        for c in 0..4 {
            let mut i = 0;
            while i < self.scan_len {
                let code = usize::from(self.byte(k)?);
                if code > 128 {
                    let run = code - 128;
                    let v = self.byte(k)?;
                    if i + run > self.scan_len {
                        return Err(overrun(k));
                    }
                    for px in &mut out[i..i + run] {
                        px[c] = v;
                    }
                    i += run;
                } else {
                    if code == 0 || i + code > self.scan_len {
                        return Err(overrun(k));
                    }
                    for px in &mut out[i..i + code] {
                        px[c] = self.byte(k)?;
                    }
                    i += code;
                }
            }
        }
        Ok(())
    }

    /// Flat pixels, possibly with the old encoding's repeat markers (1, 1, 1, count), whose
    /// counts grow by 8 bits for each marker in a row.
    fn read_flat(&mut self, k: usize, first: [u8; 4], out: &mut [[u8; 4]]) -> Result<(), Error> {
        let mut i = 0;
        let mut shift = 0u32;
        let mut px = first;
        loop {
            if px[0] == 1 && px[1] == 1 && px[2] == 1 {
                if i == 0 {
                    return Err(Error::Corrupt {
                        format: FORMAT,
                        what: format!("scanline {k} starts with a repeat marker"),
                    });
                }
                let count = usize::from(px[3]).checked_shl(shift).unwrap_or(usize::MAX);
                if count > self.scan_len - i {
                    return Err(overrun(k));
                }
                let prev = out[i - 1];
                for p in &mut out[i..i + count] {
                    *p = prev;
                }
                i += count;
                shift += 8;
            } else {
                out[i] = px;
                i += 1;
                shift = 0;
            }
            if i >= self.scan_len {
                return Ok(());
            }
            px = self.pixel(k)?;
        }
    }
}

fn overrun(k: usize) -> Error {
    Error::Corrupt {
        format: FORMAT,
        what: format!("a run in scanline {k} runs past the end of the line"),
    }
}

/// Encodes an LDT as Radiance HDR: pixels by the image crate's encoder (run-length encoded),
/// our metadata as header lines after `FORMAT=`.
pub(crate) fn encode(ldt: &Ldt) -> Result<Vec<u8>, Error> {
    let n = ldt.size() as usize;
    // The encoder truncates mantissas; adding half a unit of each pixel's shared exponent first
    // turns that into round-to-nearest, halving the worst error to 1/512 of the largest channel.
    let pixels: Vec<image::Rgb<f32>> = ldt
        .texels()
        .iter()
        .map(|&rgb| {
            let mx = rgb[0].max(rgb[1]).max(rgb[2]);
            if mx <= 0.0 {
                return image::Rgb([0.0; 3]);
            }
            let exp = mx.log2().floor() as i32 + 1;
            let half_unit = 2.0f32.powi(exp - 9);
            image::Rgb(rgb.map(|c| c + half_unit))
        })
        .collect();
    let mut body = Vec::with_capacity(n * n * 4 + 256);
    image::codecs::hdr::HdrEncoder::new(&mut body)
        .encode(&pixels, n, n)
        .map_err(|e| Error::HdrEncode(e.to_string()))?;
    let marker = b"FORMAT=32-bit_rle_rgbe\n";
    let at = body
        .windows(marker.len())
        .position(|w| w == marker)
        .ok_or_else(|| Error::HdrEncode("the encoder wrote no FORMAT line".into()))?
        + marker.len();
    let mut ours = format!(
        "{KEY_LAYOUT}={LAYOUT}\n{KEY_SCALE}={}\n",
        ldt.meta.candela_scale
    );
    if let Some(src) = &ldt.meta.source {
        ours.push_str(&format!("{KEY_SOURCE}={}\n", one_line(src)));
    }
    if let Some(flux) = ldt.meta.flux_lm {
        ours.push_str(&format!("{KEY_FLUX}={flux}\n"));
    }
    let mut out = Vec::with_capacity(body.len() + ours.len());
    out.extend_from_slice(&body[..at]);
    out.extend_from_slice(ours.as_bytes());
    out.extend_from_slice(&body[at..]);
    Ok(out)
}
