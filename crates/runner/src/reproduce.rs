//! `hmcvt reproduce`: every shipped design, from the embedded files, to
//! `reports/`.
//!
//! Writes per design `<name>.json` (the run report), `<name>.md` (its tables)
//! and SVG plots — the main effects of an orthogonal design
//! (`<name>-effects.svg`), the shift of its confirmation run
//! (`<name>-confirmation.svg`), every run of an explicit-run design
//! (`<name>-run-NN.svg`, the study's bench and scheme figures), the whole
//! continuous run (`<name>.svg`) — and `README.md`, which sets everything
//! beside the study ([`crate::reproduce_readme`]). Every file is written
//! whole through a temporary file and a rename, and the same inputs give the
//! same bytes, whatever the thread count.

use std::path::Path;

use crate::continuous_design::{self, ContinuousDone, LoadedContinuous};
use crate::design::Loaded;
use crate::embedded;
use crate::output::{self, write_file};
use crate::plot::{FactorEffect, MainEffects, main_effects_plot};
use crate::render::html::run::{Plot, Plots};
use crate::report::AnalyzeReport;
use crate::run::{self, DesignRun, Missing, RunConfig};
use crate::run_report::RunReport;
use crate::run_table;
use crate::table::Style;
use hmcvt_sim::Transmission;

/// One design's results.
pub enum Done {
    /// An array or explicit-run design: on the calibrated model, and its
    /// reports on the other models.
    Runs(Box<Loaded>, Box<DesignRun>, Box<Beside>),
    /// A continuous run (calibrated model).
    Continuous(Box<LoadedContinuous>, Box<ContinuousDone>),
}

/// A design's reports on the models shown beside the calibrated one.
pub struct Beside {
    /// On the uncalibrated reference (`designs/hmcvt-reference.json`).
    pub reference: RunReport,
    /// On the first calibration's model, fitted to Tables 3–7 only
    /// (`designs/calibration/f2n-f3p.transmission.json`): the held-out figures.
    pub fit: RunReport,
}

/// The models `hmcvt reproduce` compares, from the embedded files.
pub struct Models {
    /// "This model": the final calibration (`designs/hmcvt-calibrated.json`).
    pub calibrated: Transmission,
    /// The uncalibrated reference.
    pub reference: Transmission,
    /// Calibrated on the F2(N) → F3(P) simulations only (validation).
    pub fit: Transmission,
}

impl Models {
    /// The embedded models.
    pub fn embedded() -> anyhow::Result<Self> {
        let t = |path: &str| -> anyhow::Result<Transmission> {
            let text =
                embedded::text(path).ok_or_else(|| anyhow::anyhow!("{path} is not embedded"))?;
            Transmission::from_json(text).map_err(|e| anyhow::anyhow!("{path}: {e}"))
        };
        Ok(Self {
            calibrated: t(embedded::CALIBRATED)?,
            reference: Transmission::reference(),
            fit: t(embedded::FIT)?,
        })
    }
}

/// Runs every embedded design with `jobs` threads (0: one per core).
pub fn run_all(jobs: usize, progress: &dyn Fn(&str)) -> anyhow::Result<Vec<Done>> {
    let models = Models::embedded()?;
    let mut out = Vec::new();
    for path in embedded::DESIGNS {
        progress(path);
        let text = embedded::text(path).expect("DESIGNS lists embedded files");
        if continuous_design::is_continuous(text) {
            let mut loaded =
                continuous_design::parse(text, path, |p, r| embedded::resolve(path, p, r))?;
            loaded.transmission = models.calibrated.clone();
            let done = continuous_design::run(&loaded);
            out.push(Done::Continuous(Box::new(loaded), Box::new(done)));
        } else {
            let mut loaded = embedded::load(path)?;
            let on = |loaded: &mut Loaded, t: &Transmission, trace: bool| {
                loaded.transmission = t.clone();
                let cfg = RunConfig {
                    jobs,
                    trace_rate_hz: trace.then_some(output::TRACE_RATE_HZ),
                    missing: Missing::Skip,
                };
                run::run_design(loaded, &cfg)
            };
            let reference = on(&mut loaded, &models.reference, false)?.report;
            let fit = on(&mut loaded, &models.fit, false)?.report;
            let done = on(&mut loaded, &models.calibrated, true)?;
            out.push(Done::Runs(
                Box::new(loaded),
                Box::new(done),
                Box::new(Beside { reference, fit }),
            ));
        }
    }
    Ok(out)
}

/// Writes every report of `done` into `dir`; returns the files written,
/// relative to `dir`, in writing order.
pub fn write_all(dir: &Path, done: &[Done]) -> anyhow::Result<Vec<String>> {
    for d in [dir.to_path_buf(), dir.join("reference")] {
        std::fs::create_dir_all(&d)
            .map_err(|e| crate::error::input(format!("{}: cannot create: {e}", d.display())))?;
    }
    let mut written = Vec::new();
    let mut all_plots = Vec::new();
    let mut put = |name: String, bytes: &[u8]| put_file(dir, &mut written, name, bytes);
    for d in done {
        let mut plots = Plots::default();
        match d {
            Done::Runs(loaded, run, beside) => {
                let name = &loaded.design.name;
                let r = &run.report;
                put(
                    format!("reference/{name}.json"),
                    (serde_json::to_string_pretty(&beside.reference)? + "\n").as_bytes(),
                )?;
                put(
                    format!("reference/{name}.md"),
                    run_table::render(&beside.reference, Style::Markdown).as_bytes(),
                )?;
                put(
                    format!("{name}.json"),
                    (serde_json::to_string_pretty(r)? + "\n").as_bytes(),
                )?;
                put(
                    format!("{name}.md"),
                    run_table::render(r, Style::Markdown).as_bytes(),
                )?;
                let (plots_of, files) = plots_and_files(loaded, run)?;
                for (file, svg) in files {
                    put(file, svg.as_bytes())?;
                }
                plots = plots_of;
            }
            Done::Continuous(loaded, c) => {
                let name = &loaded.design.name;
                put(
                    format!("{name}.json"),
                    (serde_json::to_string_pretty(&c.report)? + "\n").as_bytes(),
                )?;
                put(
                    format!("{name}.md"),
                    crate::continuous_table::render(&c.report, Style::Markdown).as_bytes(),
                )?;
                if let Ok(o) = &c.outcome {
                    let svg = crate::continuous_table::svg(&loaded.design.title, o)?;
                    put(format!("{name}.svg"), svg.as_bytes())?;
                    plots.runs.push(Plot {
                        caption: format!(
                            "{name}.svg: the whole continuous run against time (s): shaft speeds (r/min), output torque (N·m) and the displacement ratio e (–); the vertical lines mark the range changes."
                        ),
                        alt: format!("Time plot of the continuous run {}", loaded.design.title),
                        svg,
                    });
                }
            }
        }
        all_plots.push(plots);
    }
    let readme = crate::reproduce_readme::render(done, &written)?;
    put_file(dir, &mut written, "README.md".into(), readme.as_bytes())?;
    let html = crate::render::html::reproduce::page(
        done,
        &all_plots,
        &crate::reproduce_readme::conclusions(done)?,
        &crate::reproduce_readme::standings(done),
    );
    put_file(dir, &mut written, "index.html".into(), html.as_bytes())?;
    Ok(written)
}

/// The plots of a design (`<name>-effects.svg`, `<name>-confirmation.svg`,
/// `<name>-run-NN.svg` of an explicit-run design) and the files they are
/// written to, in writing order.
fn plots_and_files(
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
    }
    if let (Some(c), Some(Ok(o))) = (&r.confirmation, &run.confirmation) {
        let commands = c.schedule();
        let title = format!("{name}: confirmation run {}", c.levels);
        if let Some(svg) = output::shift_svg(&title, o, &commands, span)? {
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
            if let Some(svg) = output::shift_svg(&title, o, &plan.commands, span)? {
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

/// The terminal summary of `hmcvt reproduce`: the conclusions and where
/// the report is.
pub fn summary(done: &[Done], dir: &Path, files: usize) -> anyhow::Result<String> {
    let c = crate::reproduce_readme::conclusions(done)?;
    let st = Style::Terminal;
    let plain = |s: &str| s.replace('`', "");
    let word = |a: bool| if a { "agree" } else { "differ" };
    // A schedule's steps one per line.
    let steps = |s: &str| plain(s).replace(" → ", " →\n");
    let mut t = st.table(
        [
            "Question",
            "Study",
            "This model (calibrated)",
            "Reference (uncalibrated)",
        ]
        .map(String::from)
        .to_vec(),
    );
    for (m, r) in c.model.iter().zip(&c.reference) {
        t.add_row(vec![
            m.question.clone(),
            plain(&m.study),
            format!("{}\n{}", word(m.agree), steps(&m.model)),
            format!("{}\n{}", word(r.agree), steps(&r.model)),
        ]);
    }
    let agree = c.model.iter().filter(|x| x.agree).count();
    let ref_agree = c.reference.iter().filter(|x| x.agree).count();
    Ok(format!(
        "{t}\n{agree} of {} conclusions agree with the study on this model (calibrated), {ref_agree} of {} on the reference (uncalibrated).\nReport: {} (open it in a browser); {files} files in {}, tables in {}\n",
        c.model.len(),
        c.reference.len(),
        dir.join("index.html").display(),
        dir.display(),
        dir.join("README.md").display(),
    ))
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

fn put_file(
    dir: &Path,
    written: &mut Vec<String>,
    name: String,
    bytes: &[u8],
) -> anyhow::Result<()> {
    write_file(&dir.join(&name), bytes)?;
    written.push(name);
    Ok(())
}

/// The main-effects plot of an analysed design: one panel per index (its
/// title gives the index's unit), K per level of every factor.
pub fn effects_svg(loaded: &Loaded, a: &AnalyzeReport) -> anyhow::Result<String> {
    let title = &loaded.design.title;
    let unit = |name: &str| {
        loaded
            .design
            .indices
            .iter()
            .find(|i| i.name == name)
            .map_or("", |i| crate::render::html::run::unit(i.quantity))
    };
    let panels: Vec<MainEffects> = a
        .indices
        .iter()
        .map(|ix| MainEffects {
            index: format!("index {}{}", ix.name, unit(&ix.name)),
            mean: ix.mean,
            factors: ix
                .columns
                .iter()
                .filter(|c| c.role == "factor")
                .map(|c| FactorEffect {
                    label: format!("{} ({})", c.label, c.name),
                    k: c.k.clone(),
                })
                .collect(),
        })
        .collect();
    main_effects_plot(&format!("{title}: main effects"), &panels, (1000, 760))
        .map_err(|e| anyhow::anyhow!("main-effects plot of {title}: {e}"))
}
