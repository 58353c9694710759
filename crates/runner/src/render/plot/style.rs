//! Fonts, colours and text helpers shared by the plots.

use plotters::style::{FontDesc, FontStyle, IntoFont, RGBColor, TextStyle};

/// Text colour.
pub(crate) const INK: RGBColor = RGBColor(33, 33, 33);
/// Axis lines and tick marks.
pub(crate) const AXIS: RGBColor = RGBColor(110, 110, 110);
/// Grid lines.
pub(crate) const GRID: RGBColor = RGBColor(228, 228, 228);
/// Markers, the grand-mean line and separators.
pub(crate) const MUTED: RGBColor = RGBColor(120, 120, 120);

/// Series colours, in series order (Okabe–Ito, without the yellow that is
/// unreadable on white); cycled when a panel has more series.
pub(crate) const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
];

/// The colour of series `i`.
pub(crate) fn colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// The generic family: the viewer picks its own sans-serif.
const FAMILY: &str = "sans-serif";

/// plotters' SVG backend writes `font-size = size / 1.24`; this undoes it so
/// that `px` is the CSS font size in the file.
fn plotters_size(px: f64) -> f64 {
    px * 1.24
}

/// A regular font of `px` CSS pixels.
pub(crate) fn font(px: f64) -> FontDesc<'static> {
    (FAMILY, plotters_size(px)).into_font()
}

/// A bold font of `px` CSS pixels.
pub(crate) fn bold(px: f64) -> FontDesc<'static> {
    (FAMILY, plotters_size(px), FontStyle::Bold).into_font()
}

/// A regular text style of `px` CSS pixels in the ink colour.
pub(crate) fn text(px: f64) -> TextStyle<'static> {
    font(px).color(&INK)
}

/// Conservative width estimate of `s` in a `px` sans-serif font: 0.6 em per
/// character (real sans-serif text averages 0.5–0.55 em).
pub(crate) fn text_width(s: &str, px: f64) -> f64 {
    s.chars().count() as f64 * 0.6 * px
}

/// `s` shortened with an ellipsis to fit `width` pixels in a `px` font.
pub(crate) fn fit(s: &str, px: f64, width: f64) -> String {
    if text_width(s, px) <= width {
        return s.to_owned();
    }
    let keep = ((width / (0.6 * px)).floor() as usize).saturating_sub(1);
    let mut out: String = s.chars().take(keep).collect();
    out.push('…');
    out
}

/// `s` broken into lines of at most `width` pixels in a `px` font: at
/// spaces, and inside a word only when the word alone is wider than a line.
/// At most `max_lines` lines; only text beyond them is cut, with an
/// ellipsis on the last line.
pub(crate) fn wrap(s: &str, px: f64, width: f64, max_lines: usize) -> Vec<String> {
    let per_line = ((width / (0.6 * px)).floor() as usize).max(1);
    let mut lines: Vec<String> = Vec::new();
    let mut line = String::new();
    for word in s.split_whitespace() {
        let mut word: Vec<char> = word.chars().collect();
        loop {
            let used = line.chars().count();
            let sep = usize::from(used > 0);
            if used + sep + word.len() <= per_line {
                if sep == 1 {
                    line.push(' ');
                }
                line.extend(word.iter());
                break;
            }
            if used > 0 {
                lines.push(std::mem::take(&mut line));
                continue;
            }
            // A word wider than a line: break it.
            let rest = word.split_off(per_line);
            lines.push(word.iter().collect());
            word = rest;
        }
    }
    if !line.is_empty() || lines.is_empty() {
        lines.push(line);
    }
    if lines.len() > max_lines.max(1) {
        let keep = max_lines.max(1);
        let mut last = lines[keep - 1..].join(" ");
        if last.chars().count() >= per_line {
            last = last.chars().take(per_line.saturating_sub(1)).collect();
        }
        last.push('…');
        lines.truncate(keep - 1);
        lines.push(last);
    }
    lines
}

/// The lines of a figure's title on a canvas `w` pixels wide with `margin`
/// on each side, in a `px` font: the title as it is when it fits, else
/// wrapped onto at most three lines (none for an empty title).
pub(crate) fn title_lines(title: &str, px: f64, w: u32, margin: u32) -> Vec<String> {
    if title.trim().is_empty() {
        return Vec::new();
    }
    let one = clean(title);
    let room = f64::from(w.saturating_sub(2 * margin));
    if text_width(&one, px) <= room {
        vec![one]
    } else {
        wrap(&one, px, room, 3)
    }
}

/// `s` with every character that XML 1.0 forbids, and every other control
/// character, replaced by a space, so labels cannot break the SVG.
pub(crate) fn clean(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_control() || c == '\u{FFFE}' || c == '\u{FFFF}' {
                ' '
            } else {
                c
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fit_truncates_with_an_ellipsis() {
        assert_eq!(fit("short", 10.0, 100.0), "short");
        let long = fit("a rather long series name", 10.0, 60.0);
        assert_eq!(long, "a rather …");
        assert!(text_width(&long, 10.0) <= 60.0);
    }

    #[test]
    fn clean_removes_control_characters() {
        assert_eq!(clean("a\u{0}b\nc\u{FFFF}"), "a b c ");
    }

    /// Width of `n` characters in a 10 px font.
    fn chars(n: usize) -> f64 {
        n as f64 * 6.0
    }

    #[test]
    fn wrap_at_spaces_then_inside_words() {
        assert_eq!(wrap("A (C1, C3)", 10.0, chars(20), 3), vec!["A (C1, C3)"]);
        assert_eq!(
            wrap("A (C1, C3)", 10.0, chars(5), 3),
            vec!["A", "(C1,", "C3)"]
        );
        assert_eq!(
            wrap("A (group 1)", 10.0, chars(8), 3),
            vec!["A (group", "1)"]
        );
        assert_eq!(
            wrap("abcdefgh", 10.0, chars(3), 3),
            vec!["abc", "def", "gh"]
        );
        assert_eq!(wrap("", 10.0, chars(3), 3), vec![""]);
        // Beyond the last line: cut, with an ellipsis.
        assert_eq!(wrap("aa bb cc dd", 10.0, chars(2), 2), vec!["aa", "b…"]);
    }
}
