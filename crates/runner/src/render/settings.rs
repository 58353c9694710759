//! The header of every analysis — terminal, Markdown and HTML print the
//! same lines: the array and K's rounding, the reduction rule, every goal
//! and weight and who set them. No default is hidden.

use crate::contract::analyze::{AnalyzeReport, SettingSource};

/// The header lines of an analysis.
pub fn header_lines(a: &AnalyzeReport) -> Vec<String> {
    let goals: Vec<String> = a
        .indices
        .iter()
        .map(|i| match i.target {
            Some(t) => format!("{} {} {t}", i.name, i.goal),
            None => format!("{} {}", i.name, i.goal),
        })
        .collect();
    let weights: Vec<String> = a
        .indices
        .iter()
        .map(|i| format!("{}={}", i.name, i.weight))
        .collect();
    let sn: Vec<String> = a
        .indices
        .iter()
        .filter_map(|i| {
            i.replicated
                .as_ref()
                .map(|r| format!("{} {}", i.name, r.sn))
        })
        .collect();
    let mut lines = vec![
        format!(
            "{} — {} runs; K {}; reduced schemes: {}",
            a.array.name,
            a.array.runs,
            match a.options.round_k {
                Some(n) => format!("rounded to {n} decimals before R and the intervals"),
                None => "exact".into(),
            },
            match a.options.reduction.as_str() {
                "above_blank" => "drop factors whose R does not exceed the blank column's R",
                _ => "drop factors whose R is below half of the largest R",
            }
        ),
        format!(
            "goals ({}): {}",
            match a.options.goals_from {
                SettingSource::CommandLine =>
                    "--goals; indices it does not name: smaller-is-better",
                SettingSource::Design => "from the design",
                SettingSource::Default => "the default, smaller-is-better; --goals sets them",
            },
            goals.join(", ")
        ),
        format!(
            "weights ({}): {}",
            match a.options.weights_from {
                SettingSource::CommandLine => "--weights",
                SettingSource::Design => "from the design",
                SettingSource::Default => "the default, equal; --weights sets them",
            },
            weights.join(", ")
        ),
        format!(
            "ANOVA pooling ({}): {}",
            match a.options.pooling_from {
                SettingSource::CommandLine => "--pooling",
                SettingSource::Design => "from the design",
                SettingSource::Default =>
                    "the default, none; \"pooling\" in a design or --pooling sets it",
            },
            match a.options.pooling.as_str() {
                "below_error_mean_square" =>
                    "below_error_mean_square, a factor whose mean square is below the error's joins the error (Taguchi's rule)",
                "smallest_until_half" =>
                    "smallest_until_half, the smallest factors join the error while it has at most half the degrees of freedom (Roy's rule)",
                _ => "none, the error is the blank and unassigned columns",
            }
        ),
    ];
    if !sn.is_empty() {
        lines.push(format!(
            "S/N ratios (of each replicated index, by its goal unless analyze --sn sets it): {}",
            sn.join(", ")
        ));
    }
    lines
}
