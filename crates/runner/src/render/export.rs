//! CSV exports of the report tables (RFC 4180 with CRLF line ends, like
//! every CSV the tool writes: [`writer`]; one header row whose cells
//! carry the units): the runs of `hmcvt run --format csv` and the response
//! tables of `hmcvt analyze --format csv` (docs/commands.md). Numbers are
//! written unrounded (Rust's shortest exact form); an absent value is an
//! empty cell.

use crate::contract::analyze::AnalyzeReport;
use crate::contract::run::{RunReport, RunStatus};

/// The CSV writer of every export: RFC 4180, CRLF line ends.
pub fn writer() -> csv::Writer<Vec<u8>> {
    csv::WriterBuilder::new()
        .terminator(csv::Terminator::CRLF)
        .from_writer(Vec::new())
}

fn csv_of(rows: Vec<Vec<String>>) -> anyhow::Result<String> {
    let mut w = writer();
    for r in rows {
        w.write_record(&r)?;
    }
    Ok(String::from_utf8(w.into_inner()?)?)
}

fn cell(x: Option<f64>) -> String {
    x.map_or_else(String::new, |v| v.to_string())
}

/// The runs of a design: per run its factors' command times, its indices,
/// the shift's figures, its score and status (and error).
pub fn runs_csv(r: &RunReport) -> anyhow::Result<String> {
    let d = &r.design;
    let mut header = vec!["run".to_string()];
    header.extend(
        d.factors
            .iter()
            .map(|f| format!("{} {} (s)", f.label, f.name)),
    );
    header.extend(
        d.indices
            .iter()
            .map(|i| format!("{}{}", i.name, crate::render::units::unit(i.quantity))),
    );
    header.extend(
        [
            "shift time (s)",
            "min output speed (r/min)",
            "max output torque (N·m)",
            "score",
            "status",
            "error",
        ]
        .map(String::from),
    );
    let mut rows = vec![header];
    for (k, run) in r.runs.iter().enumerate() {
        let mut row = vec![run.run.to_string()];
        // A factor's command time is that of its clutches in this run.
        for f in &d.factors {
            let t = run
                .commands
                .iter()
                .find(|c| f.clutches.contains(&c.clutch))
                .map(|c| c.time_s);
            row.push(cell(t));
        }
        row.extend(run.responses.iter().map(|v| cell(*v)));
        let f = run.figures.as_ref();
        row.push(cell(f.and_then(|f| f.indices.shift_time_s)));
        row.push(cell(f.map(|f| f.indices.min_output_speed_rpm)));
        row.push(cell(f.map(|f| f.indices.max_output_torque_nm)));
        row.push(cell(r.ranking.score[k]));
        row.push(match run.status {
            RunStatus::Ok => "ok".to_string(),
            RunStatus::Failed => "failed".to_string(),
        });
        row.push(run.error.clone().unwrap_or_default());
        rows.push(row);
    }
    csv_of(rows)
}

/// The response tables of an analysis, Minitab's layout stacked by index:
/// per index one row per level (its mean K per column), then `delta` (R)
/// and `rank` (1 for the largest R; equal R share a rank).
pub fn responses_csv(a: &AnalyzeReport) -> anyhow::Result<String> {
    let mut header = vec!["index".to_string(), "row".to_string()];
    header.extend(a.columns.iter().map(|c| match c.role.as_str() {
        "blank" => format!("{} (blank)", c.label),
        _ if c.name != c.label => format!("{} {}", c.label, c.name),
        _ => c.label.clone(),
    }));
    let mut rows = vec![header];
    for ix in &a.indices {
        let levels = ix.columns.iter().map(|c| c.k.len()).max().unwrap_or(0);
        for l in 0..levels {
            let mut row = vec![ix.name.clone(), format!("level {}", l + 1)];
            row.extend(ix.columns.iter().map(|c| cell(c.k.get(l).copied())));
            rows.push(row);
        }
        let mut delta = vec![ix.name.clone(), "delta".to_string()];
        delta.extend(ix.columns.iter().map(|c| c.r.to_string()));
        rows.push(delta);
        let mut rank = vec![ix.name.clone(), "rank".to_string()];
        rank.extend(
            ix.columns
                .iter()
                .map(|c| (1 + ix.columns.iter().filter(|o| o.r > c.r).count()).to_string()),
        );
        rows.push(rank);
    }
    csv_of(rows)
}
