//! The SVG figures of the Taguchi parts of an analysis (from the report's
//! types, drawn with this module's plots): the interaction plot
//! (one panel per index and interaction, one line per level of the first
//! factor over the levels of the second; parallel lines mean no interaction)
//! and the main effects of the S/N ratios of replicated indices.

use super::{FactorEffect, MainEffects, Panel, Series, level_plot, main_effects_plot};
use crate::contract::analyze::AnalyzeReport;

/// The interaction plot of `a`, `None` without interactions.
pub fn interactions_svg(title: &str, a: &AnalyzeReport) -> anyhow::Result<Option<String>> {
    let mut panels = Vec::new();
    for ix in &a.indices {
        for t in &ix.two_way {
            let Some(x) = a.interactions.iter().find(|x| x.label == t.interaction) else {
                continue;
            };
            panels.push(Panel {
                title: format!(
                    "index {}: {} (one line per level of {}, over the levels of {})",
                    ix.name, x.label, x.factors[0], x.factors[1]
                ),
                y_label: format!("mean {}", ix.name),
                series: t
                    .means
                    .iter()
                    .enumerate()
                    .map(|(i, row)| Series {
                        name: format!("{}{}", x.factors[0], i + 1),
                        points: row
                            .iter()
                            .enumerate()
                            .map(|(j, &m)| ((j + 1) as f64, m))
                            .collect(),
                    })
                    .collect(),
            });
        }
    }
    if panels.is_empty() {
        return Ok(None);
    }
    // The levels of the second factors (every interaction of a design is
    // between factors of one array, so of one level count per panel).
    let n = panels
        .iter()
        .flat_map(|p| p.series.iter().map(|s| s.points.len()))
        .max()
        .unwrap_or(0);
    let levels: Vec<String> = (1..=n).map(|l| l.to_string()).collect();
    let h = (180 * panels.len() as u32 + 140).min(4000);
    level_plot(
        &format!("{title}: interactions"),
        "level of the second factor (named in each panel's title)",
        &levels,
        &panels,
        (900, h),
    )
    .map(Some)
    .map_err(|e| anyhow::anyhow!("interaction plot of {title}: {e}"))
}

/// The main effects of the S/N ratios of the replicated indices, `None`
/// without replicates.
pub fn sn_effects_svg(title: &str, a: &AnalyzeReport) -> anyhow::Result<Option<String>> {
    let panels: Vec<MainEffects> = a
        .indices
        .iter()
        .filter_map(|ix| {
            let r = ix.replicated.as_ref()?;
            Some(MainEffects {
                index: format!("S/N ratio of {} (dB)", ix.name),
                mean: r.sn_mean,
                y_label: "mean S/N ratio (dB)".into(),
                factors: r
                    .sn_table
                    .rows
                    .iter()
                    .map(|row| FactorEffect {
                        label: row.label.clone(),
                        k: row.level_means.clone(),
                    })
                    .collect(),
            })
        })
        .collect();
    if panels.is_empty() {
        return Ok(None);
    }
    main_effects_plot(
        &format!("{title}: main effects of the S/N ratios"),
        &panels,
        (1000, 760),
    )
    .map(Some)
    .map_err(|e| anyhow::anyhow!("S/N main-effects plot of {title}: {e}"))
}
