//! OpenEXR (`.exr`) through the exr crate: 32-bit float RGB with `GONIO_*` custom attributes on
//! write; half, float or uint samples, RGB, RGBA or a single Y channel on read.

use std::io::Cursor;

use exr::meta::attribute::{AttributeValue, Text};
use exr::prelude::*;

use super::{KEY_FLUX, KEY_LAYOUT, KEY_SCALE, KEY_SOURCE, MetaBuilder, one_line};
use crate::{Error, LAYOUT, Ldt, check_dimensions};

const FORMAT: &str = "exr";

/// The exr prelude brings its own `Result`; ours is meant here.
type Result<T, E = Error> = std::result::Result<T, E>;

fn exr_err(e: exr::error::Error) -> Error {
    match e {
        exr::error::Error::Io(io) if io.kind() == std::io::ErrorKind::UnexpectedEof => {
            Error::Truncated {
                format: FORMAT,
                what: "the file ends before all pixel blocks are read".into(),
            }
        }
        // The exr crate reports a chunk table pointing past the end of a cut-short file so.
        exr::error::Error::Invalid(msg) if msg.contains("missing bytes") => Error::Truncated {
            format: FORMAT,
            what: "the pixel blocks the header lists are not all in the file".into(),
        },
        other => Error::Exr(other.to_string()),
    }
}

/// The part of a channel name after the last `.`: layers name channels `diffuse.R`.
fn base_name(name: &Text) -> String {
    let s = String::from_utf8_lossy(name.as_slice()).into_owned();
    match s.rsplit_once('.') {
        Some((_, b)) => b.to_owned(),
        None => s,
    }
}

/// Decodes an OpenEXR file into an LDT, checking the header's size before reading pixels.
pub(crate) fn decode(bytes: &[u8]) -> Result<Ldt, Error> {
    let meta =
        exr::meta::MetaData::read_from_buffered(Cursor::new(bytes), false).map_err(exr_err)?;
    let header = meta
        .headers
        .iter()
        .find(|h| !h.deep)
        .ok_or_else(|| Error::Exr("the file holds only deep data".into()))?;
    let size = header.layer_size;
    check_dimensions(FORMAT, size.0 as u64, size.1 as u64)?;
    for ch in &header.channels.list {
        if ch.sampling != Vec2(1, 1) {
            return Err(Error::Exr(format!(
                "channel {} is subsampled; LDT channels must have one sample per pixel",
                String::from_utf8_lossy(ch.name.as_slice())
            )));
        }
    }

    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .first_valid_layer()
        .all_attributes()
        .from_buffered(Cursor::new(bytes))
        .map_err(exr_err)?;
    let layer = &image.layer_data;
    let n = check_dimensions(FORMAT, layer.size.0 as u64, layer.size.1 as u64)?;
    let channels = &layer.channel_data.list;
    let find = |want: &str| channels.iter().find(|c| base_name(&c.name) == want);
    let planes: [&FlatSamples; 3] = match (find("R"), find("G"), find("B"), find("Y")) {
        (Some(r), Some(g), Some(b), _) => [&r.sample_data, &g.sample_data, &b.sample_data],
        (_, _, _, Some(y)) => [&y.sample_data, &y.sample_data, &y.sample_data],
        _ => {
            let found: Vec<String> = channels
                .iter()
                .map(|c| String::from_utf8_lossy(c.name.as_slice()).into_owned())
                .collect();
            return Err(Error::ExrChannels {
                found: found.join(", "),
            });
        }
    };
    let count = n as usize * n as usize;
    if planes.iter().any(|p| p.len() != count) {
        return Err(Error::Truncated {
            format: FORMAT,
            what: "a channel holds fewer samples than the image has pixels".into(),
        });
    }
    let texels = (0..count)
        .map(|i| planes.map(|p| p.value_by_flat_index(i).to_f32()))
        .collect();

    let mut meta = MetaBuilder::default();
    // Image-wide attributes first, so a layer's own attributes win.
    for (name, value) in image
        .attributes
        .other
        .iter()
        .chain(layer.attributes.other.iter())
    {
        let name = String::from_utf8_lossy(name.as_slice()).into_owned();
        if !name.starts_with("GONIO_") {
            continue;
        }
        let text = match value {
            AttributeValue::Text(t) => String::from_utf8_lossy(t.as_slice()).into_owned(),
            AttributeValue::F64(v) => v.to_string(),
            AttributeValue::F32(v) => v.to_string(),
            AttributeValue::I32(v) => v.to_string(),
            _ => {
                return Err(Error::Metadata {
                    name,
                    value: format!("{value:?}"),
                    expected: "a string, double, float or int attribute",
                });
            }
        };
        meta.entry(&name, &text)?;
    }
    meta.into_ldt(n, texels)
}

fn text(s: &str) -> Text {
    // EXR text attributes are byte strings; UTF-8 is what other tools expect in them.
    Text::from_bytes_unchecked(s.as_bytes().into())
}

/// Encodes an LDT as an OpenEXR file: float RGB, ZIP compressed (lossless), metadata as custom
/// attributes (`GONIO_LAYOUT`, `GONIO_SOURCE` strings; `GONIO_CANDELA_SCALE`, `GONIO_FLUX_LM`
/// doubles).
pub(crate) fn encode(ldt: &Ldt) -> Result<Vec<u8>, Error> {
    let n = ldt.size() as usize;
    let texels = ldt.texels();
    let channels = SpecificChannels::rgb(|Vec2(x, y): Vec2<usize>| {
        let [r, g, b] = texels[y * n + x];
        (r, g, b)
    });
    let mut layer = Layer::new(
        (n, n),
        LayerAttributes::default(),
        Encoding::SMALL_LOSSLESS,
        channels,
    );
    let other = &mut layer.attributes.other;
    other.insert(text(KEY_LAYOUT), AttributeValue::Text(text(LAYOUT)));
    other.insert(text(KEY_SCALE), AttributeValue::F64(ldt.meta.candela_scale));
    if let Some(src) = &ldt.meta.source {
        other.insert(text(KEY_SOURCE), AttributeValue::Text(text(&one_line(src))));
    }
    if let Some(flux) = ldt.meta.flux_lm {
        other.insert(text(KEY_FLUX), AttributeValue::F64(flux));
    }
    let image = Image::from_layer(layer);
    let mut out = Cursor::new(Vec::new());
    image
        .write()
        .non_parallel()
        .to_buffered(&mut out)
        .map_err(|e| Error::Exr(e.to_string()))?;
    Ok(sort_header(out.into_inner()))
}

/// Puts the header attributes of a single-part file in name order. The exr crate keeps custom
/// attributes in a `HashMap` and writes them in its (per-process random) order, so the same
/// LDT would give different bytes on every run; sorting makes files reproducible. The header's
/// length does not change, so the chunk offsets that follow it stay valid.
fn sort_header(bytes: Vec<u8>) -> Vec<u8> {
    // Magic (4), version and flags (4); bit 12 of the flags marks a multi-part file.
    if bytes.len() < 9 || bytes[5] & 0x10 != 0 {
        return bytes;
    }
    let mut attrs: Vec<&[u8]> = Vec::new();
    let mut pos = 8;
    let cstr_end = |from: usize| bytes[from..].iter().position(|&b| b == 0).map(|n| from + n);
    while pos < bytes.len() && bytes[pos] != 0 {
        let start = pos;
        let Some(name_end) = cstr_end(pos) else {
            return bytes;
        };
        let Some(type_end) = cstr_end(name_end + 1) else {
            return bytes;
        };
        let size_at = type_end + 1;
        let Some(size) = bytes.get(size_at..size_at + 4) else {
            return bytes;
        };
        let size = i32::from_le_bytes([size[0], size[1], size[2], size[3]]);
        let Ok(size) = usize::try_from(size) else {
            return bytes;
        };
        let end = size_at + 4 + size;
        if end > bytes.len() {
            return bytes;
        }
        attrs.push(&bytes[start..end]);
        pos = end;
    }
    let mut sorted = attrs.clone();
    sorted.sort_by_key(|a| &a[..a.iter().position(|&b| b == 0).unwrap_or(a.len())]);
    let mut out = Vec::with_capacity(bytes.len());
    out.extend_from_slice(&bytes[..8]);
    for a in sorted {
        out.extend_from_slice(a);
    }
    out.extend_from_slice(&bytes[pos..]);
    out
}
