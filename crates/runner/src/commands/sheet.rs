//! `hmcvt sheet DESIGN`: the bench run sheet of a design, CSV — per run the
//! level of every factor and the command time of every switching clutch,
//! with its direction, for a TCU table or a bench operator
//! (docs/commands.md, `hmcvt sheet`).

use std::path::PathBuf;

use clap::Args;

use crate::commands::ranges::Switch;
use crate::input::design::{self, AnyDesign};

/// Arguments of `hmcvt sheet`.
#[derive(Debug, Args)]
pub struct SheetArgs {
    /// The design file.
    pub design: PathBuf,
    /// Run on this transmission file instead of the design's (its ranges
    /// decide engage / release).
    #[arg(long)]
    pub transmission: Option<PathBuf>,
}

/// Runs `hmcvt sheet`: the CSV.
pub fn command(a: &SheetArgs) -> anyhow::Result<String> {
    let mut loaded = match design::load_any(&a.design)? {
        AnyDesign::Runs(l) => *l,
        AnyDesign::Continuous(l) => {
            return Err(crate::error::input(format!(
                "{}: a continuous-run design has no runs to put on a sheet (its range changes follow the ratio: `hmcvt run {}`)",
                l.origin, l.origin
            )));
        }
    };
    if let Some(p) = &a.transmission {
        loaded.transmission = design::load_transmission(p)?;
    }
    sheet(&loaded)
}

/// The run sheet of a loaded design.
pub fn sheet(l: &design::Loaded) -> anyhow::Result<String> {
    let d = &l.design;
    let (from, to) = (&d.shift.from, &d.shift.to);
    let clutches: Vec<String> = l
        .runs
        .first()
        .map(|r| r.commands.iter().map(|(c, _)| c.clone()).collect())
        .unwrap_or_default();
    let mut w = crate::render::export::writer();
    let mut header = vec!["run".to_string()];
    header.extend(d.factors.iter().map(|f| format!("{} level", f.label)));
    for c in &clutches {
        let how = Switch::of(&l.transmission, from, to, c).map_or("command", Switch::word);
        header.push(format!("{c} {how} (s)"));
    }
    w.write_record(&header)?;
    for r in &l.runs {
        let mut rec = vec![r.run.to_string()];
        rec.extend(r.levels.iter().map(usize::to_string));
        rec.extend(r.commands.iter().map(|(_, t)| format!("{t:.3}")));
        w.write_record(&rec)?;
    }
    Ok(String::from_utf8(w.into_inner()?)?)
}
