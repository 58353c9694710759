//! `hmcvt run --trace DIR`: every run's trace and plot, and the main
//! effects.

use std::path::Path;

use super::design::DesignRun;
use crate::input::design::Loaded;
use crate::output::write_file;
use crate::render::csv::trace_csv;
use crate::render::svg::{effects_svg, shift_svg};

/// Writes `run-NN.csv` and `run-NN.svg` of every successful run into `dir`
/// (with noise: the run under noise condition 1; `sn-effects.svg` too),
/// and `effects.svg`, the main effects, when the design was analysed.
pub fn write_traces(dir: &Path, loaded: &Loaded, done: &DesignRun) -> anyhow::Result<()> {
    if let Some(a) = &done.report.analysis {
        let svg = effects_svg(loaded, a)?;
        write_file(&dir.join("effects.svg"), svg.as_bytes())?;
        if let Some(svg) = crate::render::plot::taguchi::interactions_svg(&loaded.design.title, a)?
        {
            write_file(&dir.join("interactions.svg"), svg.as_bytes())?;
        }
        if let Some(svg) = crate::render::plot::taguchi::sn_effects_svg(&loaded.design.title, a)? {
            write_file(&dir.join("sn-effects.svg"), svg.as_bytes())?;
        }
    }
    for (plan, o) in loaded.runs.iter().zip(&done.outcomes) {
        let Ok(o) = o else { continue };
        let stem = format!("run-{:02}", plan.run);
        if let Some(t) = &o.trace {
            write_file(&dir.join(format!("{stem}.csv")), trace_csv(t).as_bytes())?;
        }
        let title = match &loaded.design.noise {
            None => format!("{} — run {}", loaded.design.name, plan.run),
            Some(_) => format!(
                "{} — run {} under noise condition 1",
                loaded.design.name, plan.run
            ),
        };
        let span = hmcvt_sim::SimOptions::for_transmission(&loaded.transmission).impact_span_s;
        if let Some(svg) = shift_svg(&title, o, &plan.commands, span)? {
            write_file(&dir.join(format!("{stem}.svg")), svg.as_bytes())?;
        }
    }
    Ok(())
}
