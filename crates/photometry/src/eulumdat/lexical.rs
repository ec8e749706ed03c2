//! The lexical rules: `text_line`, `real_line` (and `real`, which takes "." or "," as the
//! decimal mark), `int_line` and the counts, read line by line with their line and column.

use super::Parser_;
use crate::Error;
use crate::ies::{In, line, number, shorten, text};

/// Where a field starts: line, column and byte offset.
#[derive(Debug, Clone, Copy)]
pub(super) struct At {
    pub(super) line: usize,
    pub(super) column: usize,
}

pub(super) fn is_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\r' | b'\n' | 0x0b | 0x0c)
}

/// Why a token is not a real number.
pub(super) enum Bad {
    NotNumber,
    NotFinite,
}

/// `real = [+-] digits [("." | ",") digits] [e [+-] digits]`: the whole token must be the
/// number. A comma is read as the decimal mark (German and French exports write `0,5`).
pub(super) fn real(token: In) -> Result<f64, Bad> {
    let comma;
    let token = if token.contains(&b',') && !token.contains(&b'.') {
        comma = token
            .iter()
            .map(|&b| if b == b',' { b'.' } else { b })
            .collect::<Vec<u8>>();
        &comma[..]
    } else {
        token
    };
    match number(token) {
        Ok((b"", digits)) => {
            // `number` only accepts ASCII digits, signs, '.', 'e'.
            let s = std::str::from_utf8(digits).map_err(|_| Bad::NotNumber)?;
            let v: f64 = s.parse().map_err(|_| Bad::NotNumber)?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(Bad::NotFinite)
            }
        }
        _ => Err(Bad::NotNumber),
    }
}

/// A line's content without surrounding white space, and the column it starts at.
pub(super) fn trimmed(raw: In) -> (In, usize) {
    let start = raw.iter().position(|&b| !is_space(b)).unwrap_or(raw.len());
    let end = raw
        .iter()
        .rposition(|&b| !is_space(b))
        .map_or(start, |e| e + 1);
    (&raw[start..end], start + 1)
}

impl<'a> Parser_<'a> {
    /// The next line, without its ending, with its line number; an error naming `what` at
    /// the end of the file.
    pub(super) fn next_line(&mut self, what: &str) -> Result<(In<'a>, usize), Error> {
        let rest = &self.src[self.pos..];
        if rest.is_empty() {
            let (line, column) = self.end();
            return Err(Error::UnexpectedEnd {
                line,
                column,
                what: what.to_owned(),
            });
        }
        let (after, raw) = line(rest).map_err(|_| {
            let (line, column) = self.end();
            Error::UnexpectedEnd {
                line,
                column,
                what: what.to_owned(),
            }
        })?;
        self.pos = self.src.len() - after.len();
        let n = self.line;
        self.line += 1;
        Ok((raw, n))
    }

    /// `text_line = (not CR/LF)* EOL`: trimmed, UTF-8 where valid and Latin-1 otherwise.
    pub(super) fn text_line(&mut self, what: &str) -> Result<String, Error> {
        let (raw, _) = self.next_line(what)?;
        Ok(text(trimmed(raw).0))
    }

    /// `real_line = ws* real ws* EOL`
    pub(super) fn real_line(&mut self, what: &str) -> Result<(f64, At), Error> {
        let (raw, line) = self.next_line(what)?;
        let (tok, column) = trimmed(raw);
        let at = At { line, column };
        match real(tok) {
            Ok(v) => Ok((v, at)),
            Err(Bad::NotFinite) => Err(Error::NotFinite {
                line,
                column,
                what: what.to_owned(),
                found: shorten(tok),
            }),
            Err(Bad::NotNumber) => Err(Error::ExpectedNumber {
                line,
                column,
                what: what.to_owned(),
                found: if tok.is_empty() {
                    "an empty line".into()
                } else {
                    shorten(tok)
                },
            }),
        }
    }

    /// `int_line = ws* integer ws* EOL` (`24.0` is accepted as 24; `24.5` is not).
    pub(super) fn int_line(&mut self, what: &str) -> Result<(i64, At), Error> {
        let (v, at) = self.real_line(what)?;
        if v.fract() != 0.0 || v.abs() > 1e15 {
            return Err(Error::NotWholeNumber {
                line: at.line,
                column: at.column,
                what: what.to_owned(),
                value: v,
            });
        }
        Ok((v as i64, at))
    }

    /// A count on its own line that must lie in `1..=max`.
    pub(super) fn count_line(&mut self, what: &str, max: usize) -> Result<(usize, At), Error> {
        let (v, at) = self.int_line(what)?;
        if v < 1 {
            return Err(Error::CountNotPositive {
                line: at.line,
                column: at.column,
                what: what.to_owned(),
                value: v as f64,
            });
        }
        if v as u64 > max as u64 {
            return Err(Error::LimitExceeded {
                line: at.line,
                column: at.column,
                what: what.to_owned(),
                value: v,
                max,
            });
        }
        Ok((v as usize, at))
    }

    /// Lines left from the cursor (a last line without an ending counts).
    pub(super) fn lines_left(&self) -> usize {
        let rest = &self.src[self.pos..];
        let breaks = rest
            .iter()
            .enumerate()
            .filter(|&(i, &b)| b == b'\n' || (b == b'\r' && rest.get(i + 1) != Some(&b'\n')))
            .count();
        breaks + usize::from(!rest.is_empty() && !matches!(rest.last(), Some(b'\n' | b'\r')))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn real_rule_takes_points_and_commas() {
        for (s, v) in [
            ("1.5", 1.5),
            ("0,68625", 0.68625),
            ("-2", -2.0),
            ("1e3", 1000.0),
        ] {
            assert_eq!(real(s.as_bytes()).ok(), Some(v), "{s}");
        }
        assert!(real(b"1,5,5").is_err());
        assert!(real(b"12abc").is_err());
        assert!(real(b"").is_err());
        assert!(matches!(real(b"1e999"), Err(Bad::NotFinite)));
    }

    #[test]
    fn trimmed_gives_the_column() {
        assert_eq!(trimmed(b"  24 \r"), (&b"24"[..], 3));
        assert_eq!(trimmed(b""), (&b""[..], 1));
    }
}
