//! The calibration report: the contract (JSON, schema in
//! `docs/schema/calibration-report.json`), its Markdown and the loss plot.

use std::fmt::Write as _;

use schemars::JsonSchema;
use serde::Serialize;
use serde_json::Value;

use super::file::Target;
use super::loss::{self, LossWeights, Terms};
use super::optimize::HistoryPoint;
use super::params::{Mode, Scale};
use crate::run_report::RunReport;

/// `hmcvt calibrate`'s report.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct CalibrationReport {
    /// Version of this contract.
    pub schema_version: u32,
    /// Always `calibration`.
    pub kind: String,
    /// The calibration's name.
    pub name: String,
    /// Its description.
    pub description: String,
    /// The calibration file, as named on the command line.
    pub calibration_file: String,
    /// FNV-1a hash of its bytes.
    pub calibration_hash: String,
    /// The base transmission's name.
    pub base_transmission: String,
    /// The loss: weights, before, after, history.
    pub loss: LossSummary,
    /// Every parameter: bounds, values, sensitivity, identifiability.
    pub parameters: Vec<ParameterRow>,
    /// The designs fitted.
    pub targets: Vec<TargetSummary>,
    /// The designs held out (evaluated, never fitted).
    pub validation: Vec<TargetSummary>,
}

/// The loss of a calibration.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct LossSummary {
    /// The term weights.
    pub weights: LossWeights,
    /// On the base transmission.
    pub before: f64,
    /// On the calibrated one.
    pub after: f64,
    /// Of the held-out designs, on the base transmission (same weights).
    pub validation_before: Option<f64>,
    /// Of the held-out designs, calibrated.
    pub validation_after: Option<f64>,
    /// Objective evaluations.
    pub evaluations: usize,
    /// Of them, taken from the checkpoint of an earlier, interrupted run.
    pub replayed: usize,
    /// Evaluations whose transmission had failed runs or was invalid.
    pub failed_evaluations: usize,
    /// Why the search stopped.
    pub stopped: String,
    /// Best loss per generation.
    pub history: Vec<HistoryPoint>,
}

/// One identified parameter.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct ParameterRow {
    /// Name in tables.
    pub label: String,
    /// Path into the transmission.
    pub path: String,
    /// Search scale.
    pub scale: Scale,
    /// `set` or `scale`.
    pub mode: Mode,
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
    /// The base transmission's value (1 for `scale`; `None` when the key is new).
    pub before: Option<f64>,
    /// The calibrated value.
    pub after: f64,
    /// Within 1 % of the range from a bound.
    pub at_bound: bool,
    /// dLoss/du at the optimum, u the unit-range coordinate (central difference).
    pub loss_slope: f64,
    /// d²Loss/du² at the optimum.
    pub loss_curvature: f64,
    /// RMS change of the log model figures per unit u (the figure Jacobian's column norm).
    pub figure_sensitivity: f64,
    /// Whether the figures respond to it (sensitivity above 1 % of the largest).
    pub identifiable: bool,
    /// Parameters whose effect on the figures it cannot be told apart from
    /// (|correlation| ≥ 0.9 of the linearised estimate), with the correlation.
    pub correlated_with: Vec<Correlation>,
}

impl ParameterRow {
    /// What a reader should know of this parameter: at a bound, not
    /// identifiable, correlated with another (`ρ +0.93 with vehicle mass`).
    pub fn flags(&self) -> Vec<String> {
        let mut flags = Vec::new();
        if self.at_bound {
            flags.push("at a bound".to_string());
        }
        if !self.identifiable {
            flags.push("not identifiable".to_string());
        }
        for c in &self.correlated_with {
            flags.push(format!("ρ {:+.2} with {}", c.correlation, c.label));
        }
        flags
    }
}

/// A correlation with another parameter.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct Correlation {
    /// The other parameter's label.
    pub label: String,
    /// The correlation of the two estimates.
    pub correlation: f64,
}

/// One design before and after.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct TargetSummary {
    /// Design name.
    pub design: String,
    /// Its title.
    pub title: String,
    /// Where its figures come from.
    pub source: String,
    /// Weight in the loss.
    pub weight: f64,
    /// Loss terms on the base transmission.
    pub terms_before: Terms,
    /// Loss terms calibrated.
    pub terms_after: Terms,
    /// Design loss before (weighted terms, before the target weight).
    pub loss_before: f64,
    /// Design loss after.
    pub loss_after: f64,
    /// Per index: rank correlations, means and schemes.
    pub indices: Vec<IndexSummary>,
    /// The switching sequence.
    pub sequence: Option<Conclusion>,
    /// The best run.
    pub best_run: Option<Conclusion>,
    /// Every per-run figure: target, before, after.
    pub figures: Vec<FigureRow>,
    /// Failed runs before / after.
    pub failed_runs: [usize; 2],
}

/// One index of a design.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct IndexSummary {
    /// Index name.
    pub name: String,
    /// Spearman ρ of the per-run responses against the target's, before / after.
    pub spearman: [Option<f64>; 2],
    /// Spearman ρ of R per factor against the published R, before / after.
    pub r_spearman: [Option<f64>; 2],
    /// The target's grand mean (K̄), and the model's before / after.
    pub mean: Option<[Option<f64>; 3]>,
    /// Reduced scheme: the target's, before, after.
    pub reduced_scheme: Option<[String; 3]>,
    /// Whether the reduced scheme is the target's set of factor levels, before / after.
    pub scheme_match: Option<[bool; 2]>,
}

/// A conclusion before and after.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct Conclusion {
    /// The target's.
    pub study: String,
    /// The model's on the base transmission.
    pub before: String,
    /// The calibrated model's.
    pub after: String,
    /// Agreement before / after.
    pub agree: [bool; 2],
}

/// One per-run figure.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct FigureRow {
    /// Run.
    pub run: Option<usize>,
    /// Index, for responses.
    pub index: Option<String>,
    /// Figure key.
    pub figure: String,
    /// Target.
    pub study: Option<f64>,
    /// Before.
    pub before: Option<f64>,
    /// After.
    pub after: Option<f64>,
}

fn find<'a>(r: &'a RunReport, figure: &str, index: &str) -> Option<&'a crate::run_report::Pair> {
    r.published
        .as_ref()?
        .analysis
        .iter()
        .find(|p| p.figure == figure && p.index.as_deref() == Some(index))
}

fn responses_of(r: &RunReport, index: &str) -> (Vec<f64>, Vec<Option<f64>>) {
    let mut s = Vec::new();
    let mut m = Vec::new();
    if let Some(p) = &r.published {
        for pair in p
            .responses
            .iter()
            .filter(|p| p.index.as_deref() == Some(index))
        {
            if let Some(v) = pair.study.as_f64() {
                s.push(v);
                m.push(pair.model.as_f64());
            }
        }
    }
    (s, m)
}

fn rho(study: &[f64], model: &[Option<f64>], badness: impl Fn(f64) -> f64) -> Option<f64> {
    let m: Option<Vec<f64>> = model.iter().map(|v| v.map(&badness)).collect();
    let s: Vec<f64> = study.iter().map(|&v| badness(v)).collect();
    loss::spearman(&m?, &s)
}

fn r_rho(r: &RunReport, index: &str) -> Option<f64> {
    let pairs: Vec<_> = r
        .published
        .as_ref()?
        .analysis
        .iter()
        .filter(|p| p.figure.starts_with("r.") && p.index.as_deref() == Some(index))
        .collect();
    let s: Vec<f64> = pairs.iter().filter_map(|p| p.study.as_f64()).collect();
    let m: Option<Vec<f64>> = pairs.iter().map(|p| p.model.as_f64()).collect();
    loss::spearman(&m?, &s)
}

/// The summary of one design from its report on the base and the
/// calibrated transmission.
pub fn summarise(
    target: &Target,
    before: &RunReport,
    after: &RunReport,
    w: &LossWeights,
) -> TargetSummary {
    let loaded = &target.loaded;
    let terms_before = loss::terms(loaded, before);
    let terms_after = loss::terms(loaded, after);
    let indices = loaded
        .design
        .indices
        .iter()
        .map(|ix| {
            let goal: hmcvt_doe::Goal = ix.goal.into();
            let bad = |v: f64| match goal {
                hmcvt_doe::Goal::LargerIsBetter => -v,
                hmcvt_doe::Goal::NominalIsBest { target } => (v - target).abs(),
                hmcvt_doe::Goal::SmallerIsBetter => v,
            };
            let (s, mb) = responses_of(before, &ix.name);
            let (_, ma) = responses_of(after, &ix.name);
            let mean = find(before, "mean", &ix.name).map(|p| {
                [
                    p.study.as_f64(),
                    p.model.as_f64(),
                    find(after, "mean", &ix.name).and_then(|p| p.model.as_f64()),
                ]
            });
            let scheme = |r: &RunReport| {
                find(r, "reduced_scheme", &ix.name)
                    .and_then(|p| p.model.as_str().map(str::to_string))
                    .unwrap_or_else(|| "(not analysed)".into())
            };
            let study_scheme = find(before, "reduced_scheme", &ix.name)
                .and_then(|p| p.study.as_str().map(str::to_string));
            IndexSummary {
                name: ix.name.clone(),
                spearman: [rho(&s, &mb, bad), rho(&s, &ma, bad)],
                r_spearman: [r_rho(before, &ix.name), r_rho(after, &ix.name)],
                mean,
                scheme_match: study_scheme.as_ref().map(|st| {
                    [
                        loss::scheme_mismatch(st, &scheme(before)) == 0.0,
                        loss::scheme_mismatch(st, &scheme(after)) == 0.0,
                    ]
                }),
                reduced_scheme: study_scheme.map(|st| [st, scheme(before), scheme(after)]),
            }
        })
        .collect();
    let pb = before.published.as_ref();
    let pa = after.published.as_ref();
    let sequence = pb.and_then(|p| p.sequence.as_ref()).map(|s| {
        let a = pa.and_then(|p| p.sequence.as_ref());
        let text = |t: &crate::run_report::TextPair| {
            t.model_schedule.clone().unwrap_or_else(|| t.model.clone())
        };
        Conclusion {
            study: s.study.clone(),
            before: text(s),
            after: a.map(text).unwrap_or_default(),
            agree: [s.agree, a.is_some_and(|a| a.agree)],
        }
    });
    let best_run = pb.and_then(|p| p.best_run.as_ref()).map(|b| {
        let a = pa.and_then(|p| p.best_run.as_ref());
        let run = |m: Option<usize>| m.map_or("—".to_string(), |r| r.to_string());
        Conclusion {
            study: b.study.to_string(),
            before: run(b.model),
            after: run(a.and_then(|a| a.model)),
            agree: [b.agree, a.is_some_and(|a| a.agree)],
        }
    });
    let mut figures = Vec::new();
    if let (Some(pb), Some(pa)) = (pb, pa) {
        for (x, y) in pb
            .responses
            .iter()
            .zip(&pa.responses)
            .chain(pb.run_figures.iter().zip(&pa.run_figures))
        {
            figures.push(FigureRow {
                run: x.run,
                index: x.index.clone(),
                figure: x.figure.clone(),
                study: x.study.as_f64(),
                before: x.model.as_f64(),
                after: y.model.as_f64(),
            });
        }
    }
    let failed = |r: &RunReport| r.runs.iter().filter(|r| r.status != "ok").count();
    TargetSummary {
        design: loaded.design.name.clone(),
        title: loaded.design.title.clone(),
        source: loaded
            .design
            .published
            .as_ref()
            .map(|p| p.source.clone())
            .unwrap_or_default(),
        weight: target.weight,
        loss_before: terms_before.total(w),
        loss_after: terms_after.total(w),
        terms_before,
        terms_after,
        indices,
        sequence,
        best_run,
        figures,
        failed_runs: [failed(before), failed(after)],
    }
}

/// The model figures a sensitivity looks at: every per-run response and
/// figure and every R, as `ln(|v| + 1e-3)` (failed: `None`).
pub fn figure_vector(reports: &[RunReport]) -> Vec<Option<f64>> {
    let mut out = Vec::new();
    for r in reports {
        let Some(p) = &r.published else { continue };
        let pairs = p
            .responses
            .iter()
            .chain(&p.run_figures)
            .chain(p.analysis.iter().filter(|a| a.figure.starts_with("r.")));
        for pair in pairs {
            out.push(match &pair.model {
                Value::Number(n) => n.as_f64().map(|v| (v.abs() + 1e-3).ln()),
                _ => None,
            });
        }
    }
    out
}

fn opt(v: Option<f64>, d: usize) -> String {
    v.map_or("—".into(), |v| format!("{v:.d$}"))
}

fn yes(b: bool) -> &'static str {
    if b { "yes" } else { "no" }
}

/// What was calibrated and how far the loss fell, as one sentence; `quote`
/// marks file and transmission names (Markdown code, or nothing).
pub fn result_sentence(r: &CalibrationReport, quote: &dyn Fn(&str) -> String) -> String {
    format!(
        "Calibration file {} (hash {}), base transmission {}. Loss {:.4} → {:.4} after {} evaluations ({} replayed from a checkpoint, {} with failed runs); stopped by the {}.",
        quote(&r.calibration_file),
        r.calibration_hash,
        quote(&r.base_transmission),
        r.loss.before,
        r.loss.after,
        r.loss.evaluations,
        r.loss.replayed,
        r.loss.failed_evaluations,
        r.loss.stopped
    )
}

/// The held-out designs' loss before and after, when there are any.
pub fn held_out_sentence(r: &CalibrationReport) -> Option<String> {
    match (r.loss.validation_before, r.loss.validation_after) {
        (Some(b), Some(a)) => Some(format!(
            "Held-out designs (never fitted): loss {b:.4} before → {a:.4} after."
        )),
        _ => None,
    }
}

/// The report as Markdown.
pub fn markdown(r: &CalibrationReport) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Calibration `{}`\n", r.name);
    if !r.description.is_empty() {
        let _ = writeln!(s, "{}\n", r.description);
    }
    let _ = writeln!(s, "{}\n", result_sentence(r, &|x| format!("`{x}`")));
    if let Some(h) = held_out_sentence(r) {
        let _ = writeln!(s, "{h}\n");
    }
    let w = &r.loss.weights;
    let _ = writeln!(
        s,
        "Loss weights (docs/calibrate.md): rank {}, magnitude {}, scheme {}, conclusion {}, failure {}.\n",
        w.rank, w.magnitude, w.scheme, w.conclusion, w.failure
    );
    let _ = writeln!(s, "## Parameters\n");
    let _ = writeln!(
        s,
        "| parameter | path | range | before | after | dL/du | d²L/du² | sensitivity | flags |\n|---|---|---|---|---|---|---|---|---|"
    );
    for p in &r.parameters {
        let flags = p.flags();
        let _ = writeln!(
            s,
            "| {} | `{}` | {}–{} ({:?}, {:?}) | {} | {} | {:+.3} | {:.3} | {:.3} | {} |",
            p.label,
            p.path,
            p.min,
            p.max,
            p.scale,
            p.mode,
            opt(p.before, 5),
            fmt_g(p.after),
            p.loss_slope,
            p.loss_curvature,
            p.figure_sensitivity,
            if flags.is_empty() {
                "—".into()
            } else {
                flags.join("; ")
            }
        );
    }
    s.push('\n');
    for (title, list) in [
        ("Targets (fitted)", &r.targets),
        ("Held out (validation)", &r.validation),
    ] {
        if list.is_empty() {
            continue;
        }
        let _ = writeln!(s, "## {title}\n");
        for t in list {
            target_md(&mut s, t);
        }
    }
    s
}

/// A value with five decimals, or in scientific notation when it is very
/// small or large.
pub fn fmt_g(v: f64) -> String {
    if v != 0.0 && (v.abs() < 1e-3 || v.abs() >= 1e5) {
        format!("{v:.4e}")
    } else {
        format!("{v:.5}")
    }
}

fn target_md(s: &mut String, t: &TargetSummary) {
    let _ = writeln!(s, "### {} — {}\n", t.design, t.title);
    let _ = writeln!(
        s,
        "Figures: {}. Weight {}; design loss {:.4} → {:.4}; failed runs {} → {}.\n",
        t.source, t.weight, t.loss_before, t.loss_after, t.failed_runs[0], t.failed_runs[1]
    );
    let _ = writeln!(
        s,
        "| index | Spearman (runs) before → after | Spearman (R) before → after | mean: study / before / after | reduced scheme: study / before / after | same set |\n|---|---|---|---|---|---|"
    );
    for ix in &t.indices {
        let _ = writeln!(
            s,
            "| {} | {} → {} | {} → {} | {} | {} | {} |",
            ix.name,
            opt(ix.spearman[0], 2),
            opt(ix.spearman[1], 2),
            opt(ix.r_spearman[0], 2),
            opt(ix.r_spearman[1], 2),
            ix.mean.map_or("—".into(), |m| format!(
                "{} / {} / {}",
                opt(m[0], 2),
                opt(m[1], 2),
                opt(m[2], 2)
            )),
            ix.reduced_scheme.as_ref().map_or("—".into(), |r| format!(
                "`{}` / `{}` / `{}`",
                r[0], r[1], r[2]
            )),
            ix.scheme_match
                .map_or("—".into(), |m| format!("{} → {}", yes(m[0]), yes(m[1]))),
        );
    }
    s.push('\n');
    for (what, c) in [("Sequence", &t.sequence), ("Best run", &t.best_run)] {
        if let Some(c) = c {
            let _ = writeln!(
                s,
                "{what}: study `{}`; before `{}` ({}); after `{}` (**{}**).\n",
                c.study,
                c.before,
                if c.agree[0] { "agrees" } else { "differs" },
                c.after,
                if c.agree[1] { "agrees" } else { "differs" }
            );
        }
    }
    if !t.figures.is_empty() {
        let _ = writeln!(
            s,
            "| run | figure | study | before | after |\n|---|---|---|---|---|"
        );
        for f in &t.figures {
            let name = match &f.index {
                Some(i) => format!("{i} ({})", f.figure),
                None => f.figure.clone(),
            };
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} |",
                f.run.map_or("—".into(), |r| r.to_string()),
                name,
                opt(f.study, 2),
                opt(f.before, 2),
                opt(f.after, 2)
            );
        }
        s.push('\n');
    }
}

/// The loss history as an SVG plot (best so far and each generation's best).
pub fn loss_svg(r: &CalibrationReport) -> anyhow::Result<String> {
    use crate::plot::{Panel, Series, time_plot};
    let h = &r.loss.history;
    if h.is_empty() {
        anyhow::bail!("no history to plot");
    }
    let cap = |v: f64| if v.is_finite() { v.min(1e6) } else { 1e6 };
    let panel = Panel {
        title: "Loss".into(),
        y_label: "loss (docs/calibrate.md)".into(),
        series: vec![
            Series {
                name: "best so far".into(),
                points: h
                    .iter()
                    .map(|p| (p.evaluations as f64, cap(p.best)))
                    .collect(),
            },
            Series {
                name: "generation best".into(),
                points: h
                    .iter()
                    .map(|p| (p.evaluations as f64, cap(p.generation_best)))
                    .collect(),
            },
        ],
    };
    time_plot(
        &format!("Calibration {}: loss history", r.name),
        "objective evaluations",
        &[panel],
        (900, 420),
    )
    .map_err(|e| anyhow::anyhow!("loss plot: {e}"))
}
