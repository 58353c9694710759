//! The noise conditions of a design with `noise` (docs/taguchi.md): what
//! each condition drew and the operating condition it runs at.

use comfy_table::{Cell, CellAlignment};

use super::Style;
use crate::contract::run::RunReport;
use crate::input::design::DesignNoise;

/// The noise section of a run report, empty without noise.
pub fn noise_table(r: &RunReport, st: Style) -> String {
    let Some(n) = &r.design.noise else {
        return String::new();
    };
    let two = |name: &str, unit: &str| match st {
        Style::Terminal => format!("{name}\n{unit}"),
        Style::Markdown => format!("{name} {unit}"),
    };
    let mut header = vec!["Condition".to_string()];
    header.extend(n.selectors().into_iter().map(|(p, clutches, bodies)| {
        let on = if !clutches.is_empty() {
            format!(" {}", clutches.join(","))
        } else if !bodies.is_empty() {
            format!(" {}", bodies.join(","))
        } else {
            String::new()
        };
        let how = if p.is_condition() { "+" } else { "×" };
        two(p.as_str(), &format!("{how}{on}"))
    }));
    header.extend([
        two("Engine", "(r/min)"),
        two("Load", "(N·m)"),
        two("Pressure", "(bar)"),
        two("Valve flow", "(L/min)"),
    ]);
    let mut t = st.table(header);
    let right = |s: String| Cell::new(s).set_alignment(CellAlignment::Right);
    for c in &r.noise_conditions {
        let mut row = vec![Cell::new(c.condition)];
        row.extend(c.draws.iter().map(|v| right(format!("{v:.4}"))));
        let o = &c.operating;
        row.extend(
            [
                o.engine_speed_rpm,
                o.load_torque_nm,
                o.main_pressure_bar,
                o.speed_valve_flow_l_min,
            ]
            .map(|v| right(format!("{v:.2}"))),
        );
        t.add_row(row);
    }
    let notes = vec![
        summary(n),
        "each run is simulated under every noise condition: its index values in the runs table are their means (shift, speed and torque figures per condition: --format json, runs[].noise); the S/N ratios are taken over them by each index's goal".to_string(),
    ];
    format!(
        "{}{}",
        st.heading("Noise conditions"),
        st.table_with_notes(&t, &notes)
    )
}

/// The noise block in words.
pub fn summary(n: &DesignNoise) -> String {
    let n = match n {
        DesignNoise::Drawn(n) => n,
        DesignNoise::Outer(o) => {
            let factors: Vec<String> = o
                .factors
                .iter()
                .enumerate()
                .map(|(k, f)| {
                    let levels: Vec<String> = f.levels.iter().map(|v| v.to_string()).collect();
                    format!(
                        "{} on column {} at {}",
                        f.parameter.as_str(),
                        k + 1,
                        levels.join(", ")
                    )
                })
                .collect();
            return format!(
                "the {} rows of the outer array {}: {} (+: an offset of the design's condition, ×: a factor)",
                crate::input::array::named(&o.array).map_or(0, |a| a.runs()),
                o.array,
                factors.join("; ")
            );
        }
    };
    use crate::input::noise::Distribution;
    let factors: Vec<String> = n
        .factors
        .iter()
        .map(|f| {
            let d = match f.distribution {
                Distribution::Normal { mean, sd } => format!("normal(mean {mean}, sd {sd})"),
                Distribution::Uniform { low, high } => format!("uniform[{low}, {high})"),
            };
            format!("{} {d}", f.parameter.as_str())
        })
        .collect();
    format!(
        "{} conditions drawn with seed {}: {} (+: an offset of the design's condition, ×: a factor)",
        n.replicates,
        n.seed,
        factors.join("; ")
    )
}
