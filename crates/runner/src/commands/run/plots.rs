//! The plots of a design run as its pages show them: the main effects, the
//! confirmation run, every run of an explicit-run design.

use super::design::DesignRun;
use crate::input::design::Loaded;
use crate::render::html::run::{Plot, Plots};
use crate::render::plot::taguchi::{interactions_svg, sn_effects_svg};
use crate::render::svg::{effects_svg, shift_svg};

/// The plots of a design (`<name>-effects.svg`, `<name>-confirmation.svg`,
/// `<name>-run-NN.svg` of an explicit-run design) and the files they are
/// written to, in writing order.
pub(crate) fn plots_and_files(
    loaded: &Loaded,
    run: &DesignRun,
) -> anyhow::Result<(Plots, Vec<(String, String)>)> {
    let name = &loaded.design.name;
    let r = &run.report;
    let span = hmcvt_sim::SimOptions::for_transmission(&loaded.transmission).impact_span_s;
    let mut plots = Plots::default();
    let mut files = Vec::new();
    if let Some(a) = &r.analysis {
        let svg = effects_svg(loaded, a)?;
        files.push((format!("{name}-effects.svg"), svg.clone()));
        plots.effects = Some(svg);
        if let Some(svg) = interactions_svg(&loaded.design.title, a)? {
            files.push((format!("{name}-interactions.svg"), svg));
        }
        if let Some(svg) = sn_effects_svg(&loaded.design.title, a)? {
            files.push((format!("{name}-sn-effects.svg"), svg.clone()));
            plots.sn_effects = Some(svg);
        }
    }
    if let (Some(c), Some(Ok(o))) = (&r.confirmation, &run.confirmation) {
        let commands = c.schedule();
        let title = match &loaded.design.noise {
            None => format!("{name}: confirmation run {}", c.levels),
            Some(_) => format!(
                "{name}: confirmation run {} under noise condition 1",
                c.levels
            ),
        };
        if let Some(svg) = shift_svg(&title, o, &commands, span)? {
            let file = format!("{name}-confirmation.svg");
            files.push((file.clone(), svg.clone()));
            plots.confirmation = Some(shift_plot(
                &format!("the confirmation run {}", c.levels),
                &file,
                svg,
            ));
        }
    }
    if !loaded.orthogonal {
        for (plan, o) in loaded.runs.iter().zip(&run.outcomes) {
            let Ok(o) = o else { continue };
            let title = format!("{name}: run {}", plan.run);
            if let Some(svg) = shift_svg(&title, o, &plan.commands, span)? {
                let file = format!("{name}-run-{:02}.svg", plan.run);
                files.push((file.clone(), svg.clone()));
                plots
                    .runs
                    .push(shift_plot(&format!("run {}", plan.run), &file, svg));
            }
        }
    }
    Ok((plots, files))
}

/// The plots of a design run for its HTML page (`hmcvt run --html`), whose
/// captions name no file (none is written beside it).
pub fn plots(loaded: &Loaded, run: &DesignRun) -> anyhow::Result<Plots> {
    let (mut plots, files) = plots_and_files(loaded, run)?;
    let unname = |p: &mut Plot| {
        if let Some((_, rest)) = p.caption.split_once(".svg: ") {
            p.caption = format!("{}{}", rest[..1].to_uppercase(), &rest[1..]);
        }
    };
    plots.confirmation.iter_mut().for_each(unname);
    plots.runs.iter_mut().for_each(unname);
    drop(files);
    Ok(plots)
}

/// A shift plot of `what` (e.g. "run 2"), as the page shows it.
pub fn shift_plot(what: &str, file: &str, svg: String) -> Plot {
    Plot {
        caption: format!(
            "{file}: {what} against time (s): shaft speeds (r/min), output torque (N·m), output impact (m/s³) and the pressures (bar) of the commanded clutches; the vertical lines mark the clutch command times."
        ),
        alt: format!(
            "Shift plot of {what}: input, HM output and output shaft speeds, output torque, output impact and clutch pressures against time, with the clutch command times marked"
        ),
        svg,
    }
}
