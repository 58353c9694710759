//! Self-contained HTML pages of the reports: `hmcvt run --html`, a sweep's and a calibration's
//! `report.html`, and the building blocks of `reports/index.html`
//! (`crate::commands::reproduce::page`).
//!
//! A page is rendered from the same report types as the JSON and the
//! Markdown ([`crate::contract::run`], [`crate::contract::analyze`], the sweep's and the
//! calibration's reports): it never computes a figure of its own, it only
//! lays them out. Its plots are the same plotters SVG as the `.svg` files,
//! inlined; the CSS is inlined from `style.css`; there is no script, no
//! font and no request, so the file opens offline, from disk, and prints.
//! Light and dark follow `prefers-color-scheme`; the plots keep their white
//! card in both.
//!
//! The writer is small and hand-written rather than a template crate: the
//! pages are headings, paragraphs, tables and figures built from the report
//! types in Rust loops, so a template language would add a build-time
//! dependency and a second syntax without removing any code. Every text
//! goes through [`esc`]; only the SVG from [`crate::render::plot`] (which escapes its
//! own text) and the fixed markup of this module are written raw. The output
//! depends only on the reports, so it is byte-identical for any `--jobs`.

mod analysis;
pub mod calibrate;
pub mod continuous;
pub mod run;
pub mod sweep;
pub mod taguchi;
mod verdict;

use std::fmt::Write as _;

const CSS: &str = include_str!("style.css");

/// `s` with `&`, `<`, `>`, `"` and `'` escaped, for text and attributes.
pub fn esc(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&#39;"),
            c if c.is_control() && c != '\n' => o.push(' '),
            c => o.push(c),
        }
    }
    o
}

/// A number with `d` decimals, negative zero printed as 0.
pub fn num(x: f64, d: usize) -> String {
    let x = if x == 0.0 { 0.0 } else { x };
    format!("{x:.d$}")
}

/// [`num`] or a dash.
pub fn opt(x: Option<f64>, d: usize) -> String {
    x.map_or_else(|| "—".into(), |v| num(v, d))
}

/// A fragment identifier from a name: letters and digits, the rest `-`.
pub fn anchor(s: &str) -> String {
    let mut o = String::new();
    for c in s.chars() {
        if c.is_ascii_alphanumeric() {
            o.push(c.to_ascii_lowercase());
        } else if !o.ends_with('-') {
            o.push('-');
        }
    }
    o.trim_matches('-').to_string()
}

/// One table cell.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// Text, left-aligned.
    Text(String),
    /// A number, right-aligned.
    Num(String),
    /// Code-like text (schemes, sequences).
    Code(String),
    /// Agree (true) or differ (false), in words and colour.
    Verdict(bool),
    /// A row heading (K1, R, total).
    Stat(String),
    /// Short texts, one per line.
    Lines(Vec<String>),
}

impl Cell {
    /// Text cell.
    pub fn text(s: impl Into<String>) -> Self {
        Self::Text(s.into())
    }
    /// Number cell.
    pub fn num(s: impl Into<String>) -> Self {
        Self::Num(s.into())
    }
    /// Code cell.
    pub fn code(s: impl Into<String>) -> Self {
        Self::Code(s.into())
    }
}

/// A table: caption, header (each with its unit where it has one), rows
/// and notes printed under it.
#[derive(Debug, Clone, Default)]
pub struct Table {
    /// Shown above the table.
    pub caption: String,
    /// Column headings.
    pub head: Vec<String>,
    /// Rows.
    pub rows: Vec<Vec<Cell>>,
    /// Lines under the table.
    pub notes: Vec<String>,
}

impl Table {
    /// An empty table.
    pub fn new(caption: impl Into<String>, head: Vec<String>) -> Self {
        Self {
            caption: caption.into(),
            head,
            ..Self::default()
        }
    }
}

/// A verdict as inline HTML.
pub fn verdict(agree: bool) -> String {
    if agree {
        r#"<span class="verdict agree">✓ agree</span>"#.into()
    } else {
        r#"<span class="verdict differ">✗ differ</span>"#.into()
    }
}

/// A page being written.
#[derive(Debug, Default)]
pub struct Page {
    body: String,
    toc: Vec<(String, String)>,
    tables: usize,
}

impl Page {
    /// An empty page.
    pub fn new() -> Self {
        Self::default()
    }

    /// Markup written as it is (fixed markup of this module only).
    pub fn raw(&mut self, s: &str) {
        self.body.push_str(s);
    }

    /// A section heading (`h2`) listed in the table of contents.
    pub fn section(&mut self, title: &str) {
        let id = self.unique(anchor(title));
        let _ = writeln!(self.body, "<h2 id=\"{id}\">{}</h2>", esc(title));
        self.toc.push((id, title.to_string()));
    }

    fn unique(&self, id: String) -> String {
        let id = if id.is_empty() { "s".to_string() } else { id };
        let mut k = 1;
        let mut out = id.clone();
        while self.toc.iter().any(|(i, _)| *i == out) {
            k += 1;
            out = format!("{id}-{k}");
        }
        out
    }

    /// A heading: level 2 is a [`Page::section`], 3–6 are sub-headings.
    pub fn heading(&mut self, level: u8, title: &str) {
        if level <= 2 {
            return self.section(title);
        }
        let level = level.min(6);
        let _ = writeln!(self.body, "<h{level}>{}</h{level}>", esc(title));
    }

    /// A paragraph of plain text.
    pub fn para(&mut self, text: &str) {
        let _ = writeln!(self.body, "<p>{}</p>", esc(text));
    }

    /// A paragraph of the given class.
    pub fn para_class(&mut self, class: &str, text: &str) {
        let _ = writeln!(self.body, "<p class=\"{class}\">{}</p>", esc(text));
    }

    /// A paragraph: escaped text followed by a verdict.
    pub fn para_verdict(&mut self, text: &str, agree: bool) {
        let _ = writeln!(self.body, "<p>{} {}</p>", esc(text), verdict(agree));
    }

    /// A bulleted list of plain texts.
    pub fn list(&mut self, items: &[String]) {
        if items.is_empty() {
            return;
        }
        self.body.push_str("<ul>\n");
        for i in items {
            let _ = writeln!(self.body, "<li>{}</li>", esc(i));
        }
        self.body.push_str("</ul>\n");
    }

    /// A table (nothing for a table without rows).
    pub fn table(&mut self, t: &Table) {
        if t.rows.is_empty() {
            return;
        }
        self.tables += 1;
        let b = &mut self.body;
        // The caption sits outside the scrolling box, so a wide table never
        // hides it; it names the table for assistive technology.
        let id = format!("table-{}", self.tables);
        if t.caption.is_empty() {
            b.push_str("<div class=\"scroll\"><table>\n");
        } else {
            let _ = writeln!(
                b,
                "<p class=\"caption\" id=\"{id}\">{}</p>\n<div class=\"scroll\"><table aria-labelledby=\"{id}\">",
                esc(&t.caption)
            );
        }
        b.push_str("<thead><tr>");
        for h in &t.head {
            let _ = write!(b, "<th scope=\"col\">{}</th>", esc(h));
        }
        b.push_str("</tr></thead>\n<tbody>\n");
        for row in &t.rows {
            b.push_str("<tr>");
            for c in row {
                match c {
                    Cell::Text(s) => {
                        let _ = write!(b, "<td>{}</td>", esc(s));
                    }
                    Cell::Num(s) => {
                        let _ = write!(b, "<td class=\"num\">{}</td>", esc(s));
                    }
                    Cell::Code(s) => {
                        let _ = write!(b, "<td><code>{}</code></td>", esc(s));
                    }
                    Cell::Verdict(a) => {
                        let _ = write!(b, "<td>{}</td>", verdict(*a));
                    }
                    Cell::Lines(l) => {
                        let l: Vec<String> = l.iter().map(|x| esc(x)).collect();
                        let _ = write!(b, "<td class=\"num\">{}</td>", l.join("<br>"));
                    }
                    Cell::Stat(s) => {
                        let _ = write!(b, "<th scope=\"row\" class=\"stat\">{}</th>", esc(s));
                    }
                }
            }
            b.push_str("</tr>\n");
        }
        b.push_str("</tbody></table></div>\n");
        for n in &t.notes {
            let _ = writeln!(b, "<p class=\"note\">{}</p>", esc(n));
        }
    }

    /// An inline SVG figure with its caption; `alt` is what a screen reader
    /// says of it.
    pub fn figure(&mut self, svg: &str, caption: &str, alt: &str) {
        let svg = svg.trim();
        let svg = svg.strip_prefix("<?xml").map_or(svg, |rest| {
            rest.find("?>").map_or(svg, |i| rest[i + 2..].trim_start())
        });
        let svg = match svg.strip_prefix("<svg") {
            Some(rest) => format!("<svg role=\"img\" aria-label=\"{}\"{rest}", esc(alt)),
            None => return,
        };
        let _ = writeln!(
            self.body,
            "<figure>\n<div class=\"plot\">\n{svg}\n</div>\n<figcaption>{}</figcaption>\n</figure>",
            esc(caption)
        );
    }

    /// The whole document: `title`, a lead paragraph, the table of contents
    /// and the body.
    pub fn finish(self, title: &str, lead: &str) -> String {
        let mut s = String::new();
        s.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
        s.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
        s.push_str("<meta name=\"color-scheme\" content=\"light dark\">\n");
        // No request of any kind: not even a favicon.
        s.push_str("<link rel=\"icon\" href=\"data:,\">\n");
        let _ = writeln!(s, "<title>{}</title>", esc(title));
        let _ = writeln!(s, "<style>\n{CSS}</style>\n</head>\n<body>\n<main>");
        let _ = writeln!(s, "<h1>{}</h1>", esc(title));
        if !lead.is_empty() {
            let _ = writeln!(s, "<p class=\"lead\">{}</p>", esc(lead));
        }
        if self.toc.len() > 1 {
            s.push_str(
                "<nav class=\"toc\" aria-label=\"Contents\"><strong>Contents</strong>\n<ol>\n",
            );
            for (id, t) in &self.toc {
                let _ = writeln!(s, "<li><a href=\"#{id}\">{}</a></li>", esc(t));
            }
            s.push_str("</ol></nav>\n");
        }
        s.push_str(&self.body);
        s.push_str("</main>\n</body>\n</html>\n");
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_is_escaped_and_svg_gets_its_label() {
        assert_eq!(
            esc("a<b & \"c\" 'd'>"),
            "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;"
        );
        let mut p = Page::new();
        p.figure(
            "<svg width=\"1\"><text>x</text></svg>",
            "cap <1>",
            "alt \"x\"",
        );
        let html = p.finish("T & U", "");
        assert!(html.contains("<svg role=\"img\" aria-label=\"alt &quot;x&quot;\" width=\"1\">"));
        assert!(html.contains("<figcaption>cap &lt;1&gt;</figcaption>"));
        assert!(html.contains("<title>T &amp; U</title>"));
        assert_eq!(anchor("Tables 3–6: L9 (F2)"), "tables-3-6-l9-f2");
    }
}
