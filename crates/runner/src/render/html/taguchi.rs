//! The Taguchi tables of a run's page (docs/taguchi.md): the noise
//! conditions of a design with noise, the per-run means and S/N ratios of
//! its replicated indices, their response tables, and the S/N main effects.

use super::{Cell, Page, Table, num};
use crate::contract::analyze::AnalyzeReport;
use crate::contract::run::RunReport;
use crate::contract::taguchi::ResponseTableRef;

/// The noise conditions, when the design has noise.
pub fn noise(p: &mut Page, r: &RunReport) {
    let Some(n) = &r.design.noise else {
        return;
    };
    let mut head = vec!["Condition".to_string()];
    head.extend(n.selectors().into_iter().map(|(p, clutches, bodies)| {
        let how = if p.is_condition() { "+" } else { "×" };
        let on = [clutches.join(", "), bodies.join(", ")].concat();
        let on = if on.is_empty() {
            String::new()
        } else {
            format!(" {on}")
        };
        format!("{} ({how}){on}", p.as_str())
    }));
    head.extend(
        [
            "Engine (r/min)",
            "Load (N·m)",
            "Pressure (bar)",
            "Valve flow (L/min)",
        ]
        .map(String::from),
    );
    let mut t = Table::new(
        format!(
            "Noise conditions: {}; every run is simulated under each, its index values are their means",
            crate::render::table::noise::summary(n)
        ),
        head,
    );
    for c in &r.noise_conditions {
        let mut row = vec![Cell::num(c.condition.to_string())];
        row.extend(c.draws.iter().map(|&v| Cell::num(num(v, 4))));
        let o = &c.operating;
        row.extend(
            [
                o.engine_speed_rpm,
                o.load_torque_nm,
                o.main_pressure_bar,
                o.speed_valve_flow_l_min,
            ]
            .map(|v| Cell::num(num(v, 2))),
        );
        t.rows.push(row);
    }
    t.notes
        .push("+: an offset of the design's condition; ×: a factor.".into());
    p.table(&t);
}

/// The per-run means and S/N ratios and the response tables of the
/// replicated indices, and the S/N main-effects plot (`sn_effects`).
pub fn replicated(p: &mut Page, a: &AnalyzeReport, sn_effects: Option<&str>) {
    let reps: Vec<_> = a
        .indices
        .iter()
        .filter_map(|ix| ix.replicated.as_ref().map(|r| (ix, r)))
        .collect();
    let Some((_, first)) = reps.first() else {
        return;
    };
    let mut head = vec!["Run".to_string()];
    for (ix, r) in &reps {
        head.push(format!("mean {}", ix.name));
        head.push(format!("S/N {} (dB, {})", ix.name, r.sn));
    }
    let mut t = Table::new("Per-run means and S/N ratios", head);
    for run in 0..first.sn_ratios.len() {
        let mut row = vec![Cell::num((run + 1).to_string())];
        for (ix, r) in &reps {
            row.push(Cell::num(
                ix.responses.get(run).map_or("—".into(), |&m| num(m, 4)),
            ));
            row.push(Cell::num(
                r.sn_ratios.get(run).map_or("—".into(), |&x| num(x, 2)),
            ));
        }
        t.rows.push(row);
    }
    p.table(&t);
    p.raw("<div class=\"grid2\">\n");
    for (ix, r) in &reps {
        for (what, table) in [("means", &r.means_table), ("S/N ratios (dB)", &r.sn_table)] {
            p.raw("<div>\n");
            p.table(&response_table(
                &format!("Response table for {what} of {}", ix.name),
                table,
            ));
            p.raw("</div>\n");
        }
    }
    p.raw("</div>\n");
    if let Some(svg) = sn_effects {
        p.figure(
            svg,
            "Main effects of the S/N ratios: the mean S/N ratio (dB) at each factor level; larger is better.",
            "Main-effects plot of the S/N ratios of the replicated indices, one panel per index",
        );
    }
}

/// Minitab's layout: a row per level, then Delta and Rank.
fn response_table(caption: &str, t: &ResponseTableRef) -> Table {
    let mut head = vec!["Level".to_string()];
    head.extend(t.rows.iter().map(|r| r.label.clone()));
    let mut out = Table::new(format!("{caption}, {}", t.goal), head);
    let levels = t
        .rows
        .iter()
        .map(|r| r.level_means.len())
        .max()
        .unwrap_or(0);
    for l in 0..levels {
        let mut row = vec![Cell::Stat((l + 1).to_string())];
        row.extend(
            t.rows
                .iter()
                .map(|r| Cell::num(r.level_means.get(l).map_or(String::new(), |&m| num(m, 4)))),
        );
        out.rows.push(row);
    }
    let mut delta = vec![Cell::Stat("Delta".into())];
    delta.extend(t.rows.iter().map(|r| Cell::num(num(r.delta, 4))));
    out.rows.push(delta);
    let mut rank = vec![Cell::Stat("Rank".into())];
    rank.extend(t.rows.iter().map(|r| Cell::num(r.rank.to_string())));
    out.rows.push(rank);
    out
}
