//! Text tables of the reports, for a terminal or in Markdown (comfy-table).
//!
//! Tables are rendered from the report types, so the tables and the JSON
//! can never disagree. Widths do not depend on the terminal and no colour is
//! used: output is the same on a terminal, in a pipe and in a snapshot.

pub mod analyze;
pub mod calibration;
pub mod continuous;
pub mod indices;
pub mod noise;
pub mod run;
pub mod sweep;
pub mod taguchi;

use comfy_table::{Cell, CellAlignment, Table, presets};

/// A number with `d` decimals, right-aligned; negative zero prints as 0.
fn num(x: f64, d: usize) -> Cell {
    let x = if x == 0.0 { 0.0 } else { x };
    Cell::new(format!("{x:.d$}")).set_alignment(CellAlignment::Right)
}

/// A number, or "—" where there is none (no value, not zero).
fn maybe(x: Option<f64>, d: usize) -> Cell {
    x.map_or_else(
        || Cell::new("—").set_alignment(CellAlignment::Right),
        |v| num(v, d),
    )
}

/// How tables and headings are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// Box-drawing tables for a terminal.
    Terminal,
    /// GitHub-flavoured Markdown tables and headings.
    Markdown,
}

impl Style {
    /// An empty table with this header.
    pub fn table(self, header: Vec<String>) -> Table {
        let mut t = Table::new();
        t.load_preset(match self {
            Style::Terminal => presets::UTF8_FULL_CONDENSED,
            Style::Markdown => presets::ASCII_MARKDOWN,
        });
        t.set_header(header);
        t
    }

    /// A heading line.
    pub fn heading(self, text: &str) -> String {
        match self {
            Style::Terminal => format!("{text}\n"),
            Style::Markdown => format!("#### {text}\n\n"),
        }
    }

    /// A rendered table followed by lines of text.
    pub fn table_with_notes(self, t: &Table, notes: &[String]) -> String {
        let mut s = format!("{t}\n");
        if self == Style::Markdown && !notes.is_empty() {
            s.push('\n');
        }
        for n in notes {
            s.push_str(n);
            s.push_str(if self == Style::Markdown {
                "  \n"
            } else {
                "\n"
            });
        }
        s
    }
}
