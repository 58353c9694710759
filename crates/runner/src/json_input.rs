//! Reading a JSON input file into a typed value with one-line errors that
//! name the file, the JSON path and the position, and the helpers that keep
//! such messages on one line.

use serde::de::DeserializeOwned;

use crate::error::input;

/// `s` without serde_json's trailing " at line L column C".
pub fn strip_position(s: &str) -> &str {
    s.rfind(" at line ").map_or(s, |i| &s[..i])
}

/// Deserializes `text` (the content of `origin`) into `T`; nothing but white
/// space may follow the value.
pub fn deserialize<T: DeserializeOwned>(text: &str, origin: &str) -> anyhow::Result<T> {
    let mut de = serde_json::Deserializer::from_str(text);
    let value: T = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        let place = if path == "." || path.is_empty() {
            String::new()
        } else {
            // The path's keys come from the file: cut, like a quoted cell.
            let mut p: String = path.chars().take(2 * QUOTE_CHARS).collect();
            if path.chars().count() > 2 * QUOTE_CHARS {
                p.push('…');
            }
            format!("{p}: ")
        };
        input(one_line(&format!(
            "{origin}: {place}{} (line {}, column {})",
            strip_position(&inner.to_string()),
            inner.line(),
            inner.column()
        )))
    })?;
    de.end().map_err(|e| {
        input(format!(
            "{origin}: {} (line {}, column {})",
            strip_position(&e.to_string()),
            e.line(),
            e.column()
        ))
    })?;
    Ok(value)
}

/// `s` with its control characters escaped as in Rust and JSON strings, so a
/// message quoting a name from the file stays one line (`"C\n9"`); the
/// bidirectional overrides too, which would reorder the rest of the line on
/// a terminal.
pub fn one_line(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_control()
                || matches!(c, '\u{200e}' | '\u{200f}' | '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}')
            {
                c.escape_default().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

/// A number as a message shows it: `1e300`, not 301 digits.
pub fn num(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-6..1e15).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// Whether `name` can name report files: letters, digits, `-` and `_`.
pub fn is_file_name(name: &str) -> bool {
    !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
}

/// How many characters of a cell a message quotes.
pub const CELL_CHARS: usize = 32;

/// A cell (or name) from an input file as a message quotes it: control
/// characters escaped and at most [`CELL_CHARS`] characters, so a message
/// never echoes more of a file than the offending cell (an unclosed CSV
/// quote makes the rest of the file one cell).
pub fn cell(s: &str) -> String {
    let mut chars = s.chars();
    let head: String = chars.by_ref().take(CELL_CHARS).collect();
    let more = chars.next().is_some();
    let mut out = one_line(&head);
    if more {
        out.push('…');
    }
    out
}

/// How many characters of a quoted string a printed message keeps.
pub const QUOTE_CHARS: usize = 64;

/// A message as the binary prints it: one line ([`one_line`]) and every
/// quoted stretch (`"…"` or `` `…` ``) cut to [`QUOTE_CHARS`] characters,
/// so no error — serde's `invalid type: string "…"` included — echoes
/// more than a bounded piece of its input.
pub fn printable(msg: &str) -> String {
    let mut out = String::with_capacity(msg.len().min(4096));
    let mut quote: Option<char> = None;
    let mut inside = 0usize;
    for c in one_line(msg).chars() {
        match quote {
            Some(q) if c == q => {
                quote = None;
                out.push(c);
            }
            Some(_) => {
                inside += 1;
                if inside <= QUOTE_CHARS {
                    out.push(c);
                } else if inside == QUOTE_CHARS + 1 {
                    out.push('…');
                }
            }
            None => {
                if c == '"' || c == '`' {
                    quote = Some(c);
                    inside = 0;
                }
                out.push(c);
            }
        }
    }
    out
}
