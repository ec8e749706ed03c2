//! Where a glTF buffer or image lives when it is not in the GLB: a `data:` URI (base64) or a
//! file beside the model (its URI percent-decoded), read through the scene's `AssetReader`.

use std::path::Path;

use crate::assets::{AssetReader, sibling};
use crate::error::Error;

/// The bytes `uri` names, relative to the model at `path`; errors name `at` (`buffers[0].uri`).
pub(super) fn read(
    uri: &str,
    path: &Path,
    assets: &dyn AssetReader,
    at: &str,
    bad: &dyn Fn(String, String) -> Error,
) -> Result<Vec<u8>, Error> {
    if let Some(data) = uri.strip_prefix("data:") {
        let (_, payload) = data
            .split_once(";base64,")
            .ok_or_else(|| bad(at.to_string(), "a data: URI that is not base64".into()))?;
        base64(payload).ok_or_else(|| bad(at.to_string(), "the base64 data does not decode".into()))
    } else {
        let file = sibling(path, Path::new(&percent_decoded(uri)));
        assets.read(&file).map_err(|e| {
            bad(
                at.to_string(),
                format!("cannot read {}: {e}", assets.display(&file)),
            )
        })
    }
}

/// A URI's percent-escapes decoded (`My%20Room.bin`), for a file name.
fn percent_decoded(uri: &str) -> String {
    let bytes = uri.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut k = 0;
    while k < bytes.len() {
        let hex = |c: u8| (c as char).to_digit(16);
        if bytes[k] == b'%'
            && let (Some(h), Some(l)) = (
                bytes.get(k + 1).copied().and_then(hex),
                bytes.get(k + 2).copied().and_then(hex),
            )
        {
            out.push((h * 16 + l) as u8);
            k += 3;
        } else {
            out.push(bytes[k]);
            k += 1;
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// Standard base64 (padding optional, whitespace skipped); `None` for anything else.
fn base64(text: &str) -> Option<Vec<u8>> {
    let value = |c: u8| match c {
        b'A'..=b'Z' => Some(c - b'A'),
        b'a'..=b'z' => Some(c - b'a' + 26),
        b'0'..=b'9' => Some(c - b'0' + 52),
        b'+' => Some(62),
        b'/' => Some(63),
        _ => None,
    };
    let mut out = Vec::with_capacity(text.len() * 3 / 4);
    let (mut acc, mut bits) = (0u32, 0u32);
    for c in text.bytes().filter(|c| !c.is_ascii_whitespace()) {
        if c == b'=' {
            break;
        }
        acc = (acc << 6) | u32::from(value(c)?);
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
            acc &= (1 << bits) - 1;
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_and_percent_escapes_decode_as_the_rfcs_say() {
        // RFC 4648's test vectors.
        for (plain, coded) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(coded).unwrap(), plain.as_bytes(), "{coded}");
        }
        assert_eq!(base64("Zm9v!"), None);
        assert_eq!(percent_decoded("My%20Room.bin"), "My Room.bin");
        assert_eq!(percent_decoded("100%"), "100%");
    }
}
