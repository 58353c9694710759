//! `hmcvt array`: list and print orthogonal arrays.

use clap::{Args, Subcommand, ValueEnum};
use comfy_table::{Table, presets};
use hmcvt_doe::{catalog, interaction_table};

use super::array_columns;
use crate::error::input;

#[derive(Debug, Args)]
pub struct ArrayArgs {
    #[command(subcommand)]
    pub list: Option<ArrayCommand>,
    /// The array to print, e.g. L9 or "L18(2^1 3^7)".
    #[arg(required = true)]
    pub name: Option<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = ArrayFormat::Table)]
    pub format: ArrayFormat,
}

#[derive(Debug, Subcommand)]
pub enum ArrayCommand {
    /// List every array the tool can build.
    List {
        /// Output format.
        #[arg(long, value_enum, default_value_t = ListFormat::Table)]
        format: ListFormat,
    },
    /// The smallest array that holds the given factors (and interactions),
    /// with the column of each as a design file takes it.
    Choose {
        /// Level count of each factor, e.g. 3,3,3.
        #[arg(long)]
        levels: String,
        /// Factor labels, e.g. A,B,C (default: A, B, C, … in order).
        #[arg(long)]
        labels: Option<String>,
        /// Interactions whose columns are kept free, e.g. "A×B,AxC".
        #[arg(long)]
        interactions: Option<String>,
        /// Blank columns to keep free for the error estimate.
        #[arg(long, default_value_t = 0)]
        blank: usize,
        /// Output format.
        #[arg(long, value_enum, default_value_t = ListFormat::Table)]
        format: ListFormat,
    },
    /// Taguchi's triangular interaction table of a two- or three-level
    /// array: which columns carry the interaction of two columns.
    Interactions {
        /// The array, e.g. L8 or L27.
        name: String,
        /// Output format.
        #[arg(long, value_enum, default_value_t = ListFormat::Table)]
        format: ListFormat,
    },
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ArrayFormat {
    Table,
    Json,
    Csv,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ListFormat {
    Table,
    Json,
}

/// `hmcvt array`: one array, `list` or `choose`.
pub fn command(a: &ArrayArgs) -> anyhow::Result<String> {
    match (&a.list, &a.name) {
        (Some(ArrayCommand::List { format }), _) => list(*format),
        (
            Some(ArrayCommand::Choose {
                levels,
                labels,
                interactions,
                blank,
                format,
            }),
            _,
        ) => choose(
            levels,
            labels.as_deref(),
            interactions.as_deref(),
            *blank,
            *format,
        ),
        (Some(ArrayCommand::Interactions { name, format }), _) => interactions(name, *format),
        (None, Some(name)) => show(name, a.format),
        (None, None) => Err(input("array: name an array, or `hmcvt array list`")),
    }
}

/// The catalog as a table or JSON.
fn list(format: ListFormat) -> anyhow::Result<String> {
    let infos = catalog::catalog();
    Ok(match format {
        ListFormat::Json => serde_json::to_string_pretty(&infos)? + "\n",
        ListFormat::Table => {
            let mut t = Table::new();
            t.load_preset(presets::UTF8_FULL_CONDENSED);
            t.set_header(vec!["Array", "Runs", "Columns", "Levels", "Construction"]);
            for i in &infos {
                t.add_row(vec![
                    i.name.to_string(),
                    i.runs.to_string(),
                    i.columns.to_string(),
                    i.levels.to_string(),
                    i.construction.to_string(),
                ]);
            }
            format!("{t}\n")
        }
    })
}

/// One array, 1-based levels, runs as rows.
fn show(name: &str, format: ArrayFormat) -> anyhow::Result<String> {
    let a = crate::input::array::named(name).map_err(|e| input(format!("array: {e}")))?;
    let rows: Vec<Vec<usize>> = a
        .rows()
        .map(|r| r.iter().map(|&v| v as usize + 1).collect())
        .collect();
    Ok(match format {
        ArrayFormat::Json => {
            let v = serde_json::json!({
                "name": a.name(),
                "runs": a.runs(),
                "columns": a.columns(),
                "levels": a.levels(),
                "rows": rows,
            });
            serde_json::to_string_pretty(&v)? + "\n"
        }
        ArrayFormat::Csv => {
            let mut w = crate::render::export::writer();
            let mut header = vec!["run".to_string()];
            header.extend((1..=a.columns()).map(|c| c.to_string()));
            w.write_record(&header)?;
            for (r, row) in rows.iter().enumerate() {
                let mut rec = vec![(r + 1).to_string()];
                rec.extend(row.iter().map(usize::to_string));
                w.write_record(&rec)?;
            }
            String::from_utf8(w.into_inner()?)?
        }
        ArrayFormat::Table => {
            let mut t = Table::new();
            t.load_preset(presets::UTF8_FULL_CONDENSED);
            let mut header = vec!["Run".to_string()];
            header.extend((1..=a.columns()).map(|c| c.to_string()));
            t.set_header(header);
            for (r, row) in rows.iter().enumerate() {
                let mut cells = vec![(r + 1).to_string()];
                cells.extend(row.iter().map(usize::to_string));
                t.add_row(cells);
            }
            format!("{}\n{t}\n", a.name())
        }
    })
}

/// The smallest catalogued array for factors with the given level counts
/// and interactions, and the assignment a design file takes as it is.
fn choose(
    levels: &str,
    labels: Option<&str>,
    interactions: Option<&str>,
    blank: usize,
    format: ListFormat,
) -> anyhow::Result<String> {
    let request = array_columns::choose_request(levels, labels, interactions)?;
    let c = hmcvt_doe::choose(&request, blank).map_err(|e| input(format!("--levels: {e}")))?;
    Ok(match format {
        ListFormat::Json => serde_json::to_string_pretty(&c)? + "\n",
        ListFormat::Table => array_columns::choice_text(&c),
    })
}

/// The triangular table of `name`: for every pair of columns `i < j`, the
/// columns that carry their interaction (1-based).
pub fn interactions(name: &str, format: ListFormat) -> anyhow::Result<String> {
    let a = catalog::named(name).map_err(|e| input(format!("array: {e}")))?;
    let table = interaction_table(&a).map_err(|e| input(format!("array interactions: {e}")))?;
    let n = a.columns();
    Ok(match format {
        ListFormat::Json => {
            let pairs: Vec<serde_json::Value> = table
                .iter()
                .enumerate()
                .flat_map(|(i, row)| {
                    row.iter().enumerate().map(move |(k, cols)| {
                        serde_json::json!({
                            "a": i + 1,
                            "b": i + k + 2,
                            "columns": cols.iter().map(|c| c + 1).collect::<Vec<_>>(),
                        })
                    })
                })
                .collect();
            let v = serde_json::json!({
                "name": a.name(),
                "columns": n,
                "pairs": pairs,
            });
            serde_json::to_string_pretty(&v)? + "\n"
        }
        ListFormat::Table => {
            let mut t = Table::new();
            t.load_preset(presets::UTF8_FULL_CONDENSED);
            let mut header = vec!["column".to_string()];
            header.extend((2..=n).map(|c| c.to_string()));
            t.set_header(header);
            for (i, row) in table.iter().enumerate().take(n.saturating_sub(1)) {
                let mut cells = vec![format!("({})", i + 1)];
                cells.extend((2..=n).map(|j| {
                    if j <= i + 1 {
                        String::new()
                    } else {
                        row[j - i - 2]
                            .iter()
                            .map(|c| (c + 1).to_string())
                            .collect::<Vec<_>>()
                            .join(",")
                    }
                }));
                t.add_row(cells);
            }
            format!(
                "{}: the interaction of columns (i) and j is carried by the columns in row i, \
                 column j\n{t}\n",
                a.name()
            )
        }
    })
}
