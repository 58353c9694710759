//! The tables of a continuous run (the study's Figure 11), terminal or
//! Markdown.

use comfy_table::Cell;

use super::num;
use crate::contract::continuous::ContinuousReport;
use crate::render::table::Style;

/// The report as tables.
pub fn render(r: &ContinuousReport, st: Style) -> String {
    let d = &r.design;
    let c = &d.condition;
    let mut out = match st {
        Style::Markdown => format!("### {}\n\n", d.title),
        Style::Terminal => format!("{}\n", d.title),
    };
    let mut t = st.table(
        [
            "Ranges",
            "Stage",
            "Engine",
            "Load",
            "Main pressure",
            "Valve flow",
        ]
        .map(String::from)
        .to_vec(),
    );
    t.add_row(vec![
        d.continuous.ranges.join(" → "),
        format!("{} s", d.continuous.stage_s),
        format!("{} r/min", c.engine_speed_rpm),
        format!("{} N·m", c.load_torque_nm),
        format!("{} bar", c.main_pressure_bar),
        format!("{} L/min", c.speed_valve_flow_l_min),
    ]);
    out.push_str(&st.table_with_notes(&t, &[]));
    out.push('\n');
    if let Some(e) = &r.error {
        out.push_str(&format!("the run failed: {e}\n"));
        return out;
    }
    out.push_str(&st.heading(&format!(
        "Range changes (each judged over the {} s hold after it)",
        d.continuous.hold_s
    )));
    let mut t = st.table(
        [
            "Shift",
            "At (s)",
            "e",
            "Stable speed (r/min)",
            "I δ (%)",
            "II γ",
            "III (m/s³)",
            "IV (m/s³)",
            "Shift time (s)",
            "Min speed (r/min)",
            "Max torque (N·m)",
        ]
        .map(String::from)
        .to_vec(),
    );
    for s in &r.range_changes {
        let f = &s.figures;
        t.add_row(vec![
            Cell::new(&s.shift),
            num(s.at_s, 2),
            num(f.e, 4),
            num(f.indices.stable_output_speed_rpm, 1),
            num(f.indices.speed_drop_percent, 2),
            num(f.indices.load_coefficient, 3),
            f.indices
                .hm_shaft_impact_m_s3
                .map_or_else(|| Cell::new("—"), |x| num(x, 2)),
            num(f.indices.output_impact_m_s3, 2),
            f.indices
                .shift_time_s
                .map_or_else(|| Cell::new("—"), |x| num(x, 3)),
            num(f.indices.min_output_speed_rpm, 1),
            num(f.indices.max_output_torque_nm, 1),
        ]);
    }
    out.push_str(&st.table_with_notes(&t, &[]));
    if let (Some(e), Some(s)) = (&r.energy, &r.solver) {
        out.push_str(&format!(
            "\nenergy: engine {:.1} kJ, load {:.1} kJ, clutch friction {:.2} kJ, leakage {:.2} kJ, residual {:.2e} of the engine work; solver: {} steps ({} rejected), {} rhs evaluations, {} phases\n",
            e.engine_work_j / 1e3,
            e.load_work_j / 1e3,
            e.friction_work_j / 1e3,
            e.leakage_loss_j / 1e3,
            e.relative_residual,
            s.steps,
            s.rejected,
            s.rhs_evals,
            s.phases
        ));
    }
    if let Some(p) = &d.published {
        out.push('\n');
        out.push_str(&st.heading(&format!("The study ({})", p.source)));
        for n in &p.notes {
            out.push_str(&format!("- {n}\n"));
        }
    }
    out
}
