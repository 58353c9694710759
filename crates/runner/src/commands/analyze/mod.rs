//! `hmcvt analyze`: range analysis, ANOVA and balance of a response table.

mod analysis;
pub mod args;
pub mod compare;
mod request;
pub(crate) mod taguchi;
mod taguchi_args;

pub(crate) use analysis::{run, run_from};
pub(crate) use request::{Request, Sources};
pub(crate) use taguchi_args::Replicated;

use args::{AnalyzeArgs, AnalyzeFormat};

use crate::render::table::{self, Style};

/// `hmcvt analyze`: the report of the responses file, as a table or JSON.
pub fn command(args: &AnalyzeArgs) -> anyhow::Result<String> {
    let req = Request::from_args(args)?;
    let report = run_from(&req, Some(&args.responses.display().to_string()))?;
    if let Some(dir) = &args.plots {
        write_plots(dir, &report)?;
    }
    Ok(match args.format {
        AnalyzeFormat::Json => serde_json::to_string_pretty(&report)? + "\n",
        AnalyzeFormat::Table => table::analyze::render(&report, Style::Terminal),
        AnalyzeFormat::Csv => crate::render::export::responses_csv(&report)?,
    })
}

/// The Taguchi plots of an analysis into `dir` (created if missing).
fn write_plots(
    dir: &std::path::Path,
    report: &crate::contract::analyze::AnalyzeReport,
) -> anyhow::Result<()> {
    use crate::render::plot::taguchi::{interactions_svg, sn_effects_svg};
    let title = "hmcvt analyze";
    let files = [
        ("interactions.svg", interactions_svg(title, report)?),
        ("sn-effects.svg", sn_effects_svg(title, report)?),
    ];
    std::fs::create_dir_all(dir)
        .map_err(|e| anyhow::anyhow!("--plots: cannot create {}: {e}", dir.display()))?;
    for (name, svg) in files {
        if let Some(svg) = svg {
            let p = dir.join(name);
            std::fs::write(&p, svg)
                .map_err(|e| anyhow::anyhow!("--plots: cannot write {}: {e}", p.display()))?;
        }
    }
    Ok(())
}
