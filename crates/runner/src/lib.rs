//! # hmcvt-runner
//!
//! The `hmcvt` command: the only crate of the workspace that does IO. It
//! reads design and response files, calls `hmcvt-doe` (and, for simulated
//! designs, `hmcvt-sim`), and prints tables (comfy-table) and JSON reports
//! (serde_json). Data goes to stdout, diagnostics to stderr.
//!
//! `main.rs` only parses the command line and maps errors to exit statuses:
//! [`error::InputError`] (anything the user can fix) is status 2.

pub mod analyze;
pub mod array_cmd;
pub mod calibrate;
pub mod cli;
pub mod continuous_design;
pub mod continuous_table;
pub mod design;
pub mod embedded;
pub mod error;
pub mod execute;
pub mod indices_cmd;
pub mod indices_csv;
pub mod indices_report;
pub mod indices_trace;
pub mod input_file;
pub mod json_input;
pub mod output;
pub mod plot;
pub mod published;
pub mod render;
pub mod report;
pub mod reproduce;
pub mod reproduce_readme;
pub mod responses;
pub mod run;
pub mod run_report;
pub mod run_table;
pub mod schema;
pub mod sequence_match;
pub mod side_by_side;
pub mod simulate_at;
pub mod simulate_cmd;
pub mod sweep;
pub mod table;

use cli::{Command, ReportFormat};

/// Runs one command and returns what it prints on stdout.
pub fn execute(command: &Command) -> anyhow::Result<String> {
    match command {
        Command::Array(a) => match (&a.list, &a.name) {
            (Some(cli::ArrayCommand::List { format }), _) => array_cmd::list(*format),
            (
                Some(cli::ArrayCommand::Choose {
                    levels,
                    blank,
                    format,
                }),
                _,
            ) => array_cmd::choose(levels, *blank, *format),
            (None, Some(name)) => array_cmd::show(name, a.format),
            (None, None) => Err(error::input("array: name an array, or `hmcvt array list`")),
        },
        Command::Analyze(args) => {
            let req = analyze::Request::from_args(args)?;
            let report = analyze::run_from(&req, Some(&args.responses.display().to_string()))?;
            Ok(match args.format {
                ReportFormat::Json => serde_json::to_string_pretty(&report)? + "\n",
                ReportFormat::Table => table::render(&report, table::Style::Terminal),
            })
        }
        Command::Run(args) => run_command(args),
        Command::Check { designs } => {
            let mut out = String::new();
            for path in designs {
                match design::load_any(path)? {
                    design::AnyDesign::Runs(d) => out.push_str(&format!(
                        "{}: ok: {} ({} → {}), {} runs{}\n",
                        d.origin,
                        d.design.name,
                        d.design.shift.from,
                        d.design.shift.to,
                        d.runs.len(),
                        if d.orthogonal { "" } else { ", not orthogonal" }
                    )),
                    design::AnyDesign::Continuous(d) => out.push_str(&format!(
                        "{}: ok: {} (continuous, {}), {} range changes\n",
                        d.origin,
                        d.design.name,
                        d.design.continuous.ranges.join(" → "),
                        d.design.continuous.ranges.len() - 1
                    )),
                }
            }
            Ok(out)
        }
        Command::Schema { what } => Ok(schema::render(*what)),
        Command::Reproduce(args) => reproduce_command(args),
        Command::Simulate(args) => simulate_cmd::run(args),
        Command::Indices(args) => indices_cmd::run(args),
        Command::Plan(args) => sweep::plan_command(args),
        Command::Sweep(args) => sweep::sweep_command(args),
        Command::Merge(args) => sweep::merge_command(args),
        Command::Calibrate(args) => calibrate::command(args),
    }
}

fn run_command(args: &cli::RunArgs) -> anyhow::Result<String> {
    let override_t = args
        .transmission
        .as_deref()
        .map(design::load_transmission)
        .transpose()?;
    let loaded = match design::load_any(&args.design)? {
        design::AnyDesign::Runs(mut l) => {
            if let Some(t) = override_t {
                l.transmission = t;
            }
            *l
        }
        design::AnyDesign::Continuous(mut l) => {
            if let Some(t) = override_t {
                l.transmission = t;
            }
            return run_continuous(args, &l);
        }
    };
    let cfg = run::RunConfig {
        jobs: args.jobs,
        trace_rate_hz: (args.trace.is_some() || args.html.is_some())
            .then_some(output::TRACE_RATE_HZ),
        missing: match args.missing {
            cli::MissingArg::Skip => run::Missing::Skip,
            cli::MissingArg::Mean => run::Missing::Mean,
        },
    };
    let done = run::run_design(&loaded, &cfg)?;
    if let Some(dir) = &args.trace {
        output::write_traces(dir, &loaded, &done)?;
    }
    if let Some(path) = &args.html {
        let plots = reproduce::plots(&loaded, &done)?;
        let html = render::html::run::page(&done.report, &plots);
        output::write_file(path, html.as_bytes())?;
    }
    let text = match args.format {
        cli::RunFormat::Json => serde_json::to_string_pretty(&done.report)? + "\n",
        cli::RunFormat::Table => run_table::render(&done.report, table::Style::Terminal),
        cli::RunFormat::Markdown => run_table::render(&done.report, table::Style::Markdown),
    };
    emit(args.out.as_deref(), text)
}

fn reproduce_command(args: &cli::ReproduceArgs) -> anyhow::Result<String> {
    let verbose = args.verbose;
    let done = reproduce::run_all(args.jobs, &|path| {
        if verbose {
            eprintln!("running {path}");
        }
    })?;
    let files = reproduce::write_all(&args.out_dir, &done)?;
    if verbose {
        for f in &files {
            eprintln!("wrote {}", args.out_dir.join(f).display());
        }
    }
    reproduce::summary(&done, &args.out_dir, files.len())
}

fn run_continuous(
    args: &cli::RunArgs,
    loaded: &continuous_design::LoadedContinuous,
) -> anyhow::Result<String> {
    let done = continuous_design::run(loaded);
    if let Some(dir) = &args.trace
        && let Ok(o) = &done.outcome
    {
        if let Some(t) = &o.trace {
            output::write_file(&dir.join("continuous.csv"), output::trace_csv(t).as_bytes())?;
        }
        let svg = continuous_table::svg(&loaded.design.title, o)?;
        output::write_file(&dir.join("continuous.svg"), svg.as_bytes())?;
    }
    if let Some(path) = &args.html {
        let plot = match &done.outcome {
            Ok(o) => Some(render::html::run::Plot {
                caption: "The whole continuous run against time (s): shaft speeds (r/min), output torque (N·m) and the displacement ratio e (–); the vertical lines mark the range changes.".into(),
                alt: format!("Time plot of the continuous run {}", loaded.design.title),
                svg: continuous_table::svg(&loaded.design.title, o)?,
            }),
            Err(_) => None,
        };
        let html = render::html::continuous::page(&done.report, plot.as_ref());
        output::write_file(path, html.as_bytes())?;
    }
    let text = match args.format {
        cli::RunFormat::Json => serde_json::to_string_pretty(&done.report)? + "\n",
        cli::RunFormat::Table => continuous_table::render(&done.report, table::Style::Terminal),
        cli::RunFormat::Markdown => continuous_table::render(&done.report, table::Style::Markdown),
    };
    emit(args.out.as_deref(), text)
}

/// `text` for stdout, or written to `out` (then nothing for stdout).
fn emit(out: Option<&std::path::Path>, text: String) -> anyhow::Result<String> {
    match out {
        Some(path) => {
            output::write_file(path, text.as_bytes())?;
            Ok(String::new())
        }
        None => Ok(text),
    }
}
