//! Reading and writing LDT image files. Each format lives in its own module; the metadata names
//! and their parsing are shared here so `.hdr` and `.exr` agree.

pub(crate) mod hdr;
pub(crate) mod openexr;
pub(crate) mod png;

use crate::{Error, LAYOUT, Ldt, Metadata};

/// Metadata key for the layout name.
pub(crate) const KEY_LAYOUT: &str = "GONIO_LAYOUT";
/// Metadata key for the candela of Y = 1.0.
pub(crate) const KEY_SCALE: &str = "GONIO_CANDELA_SCALE";
/// Metadata key for the original file name.
pub(crate) const KEY_SOURCE: &str = "GONIO_SOURCE";
/// Metadata key for the flux in lumens.
pub(crate) const KEY_FLUX: &str = "GONIO_FLUX_LM";
/// Metadata key for the lumens the texels are scaled to, instead of a candela scale.
pub(crate) const KEY_LUMENS: &str = "GONIO_LUMENS";

/// What a file that gives both a candela scale and lumens is told.
const ONE_SCALE: &str = "either GONIO_CANDELA_SCALE or GONIO_LUMENS, not both";

/// Collects `GONIO_*` entries as they are found in a file and checks their values.
#[derive(Default)]
pub(crate) struct MetaBuilder {
    meta: Option<Metadata>,
    /// `GONIO_CANDELA_SCALE` was given.
    scale_seen: bool,
    /// `GONIO_LUMENS`, applied once the texels are known.
    lumens: Option<f64>,
}

impl MetaBuilder {
    fn meta(&mut self) -> &mut Metadata {
        self.meta.get_or_insert_with(Metadata::default)
    }

    /// Takes one `name = value` entry; names that are not ours are ignored.
    pub(crate) fn entry(&mut self, name: &str, value: &str) -> Result<(), Error> {
        let value = value.trim();
        match name {
            KEY_LAYOUT if value != LAYOUT => return Err(Error::Layout(value.to_owned())),
            KEY_SCALE if self.lumens.is_some() => return Err(bad(name, value, ONE_SCALE)),
            KEY_LUMENS if self.scale_seen => return Err(bad(name, value, ONE_SCALE)),
            KEY_LUMENS => {
                let v = parse_number(name, value, "a finite positive number of lumens")?;
                if v <= 0.0 {
                    return Err(bad(name, value, "a finite positive number of lumens"));
                }
                self.lumens = Some(v);
            }
            KEY_SCALE => {
                self.scale_seen = true;
                let v = parse_number(name, value, "a finite positive number of candela")?;
                if v <= 0.0 {
                    return Err(bad(name, value, "a finite positive number of candela"));
                }
                self.meta().candela_scale = v;
            }
            KEY_SOURCE => self.meta().source = Some(value.to_owned()),
            KEY_FLUX => {
                let v = parse_number(name, value, "a finite non-negative number of lumens")?;
                if v < 0.0 {
                    return Err(bad(name, value, "a finite non-negative number of lumens"));
                }
                self.meta().flux_lm = Some(v);
            }
            _ => {}
        }
        Ok(())
    }

    /// The LDT of these texels with the metadata found; with `GONIO_LUMENS`, its candela scale
    /// is set so that its flux is those lumens (an LDT without light cannot be: an error).
    pub(crate) fn into_ldt(self, n: u32, texels: Vec<[f32; 3]>) -> Result<Ldt, Error> {
        let mut ldt = Ldt::new(n, texels, self.meta.unwrap_or_default())?;
        if let Some(lm) = self.lumens {
            ldt.meta.candela_scale = ldt.scale_for_lumens(lm).ok_or_else(|| {
                bad(
                    KEY_LUMENS,
                    &lm.to_string(),
                    "an LDT with some light to scale",
                )
            })?;
        }
        Ok(ldt)
    }
}

fn bad(name: &str, value: &str, expected: &'static str) -> Error {
    Error::Metadata {
        name: name.to_owned(),
        value: value.to_owned(),
        expected,
    }
}

fn parse_number(name: &str, value: &str, expected: &'static str) -> Result<f64, Error> {
    match value.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(bad(name, value, expected)),
    }
}

/// A metadata value made safe for a one-line header: control characters become spaces.
pub(crate) fn one_line(value: &str) -> String {
    value
        .chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect::<String>()
        .trim()
        .to_owned()
}
