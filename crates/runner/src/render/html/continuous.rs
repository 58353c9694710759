//! A continuous run's report as HTML: in `reports/index.html` and the page
//! of `hmcvt run CONTINUOUS-DESIGN --html FILE`.

use super::run::Plot;
use super::{Cell, Page, Table, num, opt};
use crate::contract::continuous::ContinuousReport;

/// The report into `p`.
pub fn render(p: &mut Page, r: &ContinuousReport, plot: Option<&Plot>) {
    let d = &r.design;
    let c = &d.condition;
    let mut t = Table::new(
        "Operating condition",
        [
            "Ranges",
            "Stage (s)",
            "Engine (r/min)",
            "Load (N·m)",
            "Main pressure (bar)",
            "Valve flow (L/min)",
        ]
        .map(String::from)
        .to_vec(),
    );
    t.rows.push(vec![
        Cell::text(d.continuous.ranges.join(" → ")),
        Cell::num(d.continuous.stage_s.to_string()),
        Cell::num(c.engine_speed_rpm.to_string()),
        Cell::num(c.load_torque_nm.to_string()),
        Cell::num(c.main_pressure_bar.to_string()),
        Cell::num(c.speed_valve_flow_l_min.to_string()),
    ]);
    p.table(&t);
    if let Some(e) = &r.error {
        p.para_class("warn", &format!("The run failed: {e}"));
        return;
    }
    let mut t = Table::new(
        format!(
            "Range changes, each judged over the {} s hold after it",
            d.continuous.hold_s
        ),
        [
            "Shift",
            "At (s)",
            "e (–)",
            "Stable speed (r/min)",
            "I δ (%)",
            "II γ (–)",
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
        t.rows.push(vec![
            Cell::text(&s.shift),
            Cell::num(num(s.at_s, 2)),
            Cell::num(num(f.e, 4)),
            Cell::num(num(f.indices.stable_output_speed_rpm, 1)),
            Cell::num(num(f.indices.speed_drop_percent, 2)),
            Cell::num(num(f.indices.load_coefficient, 3)),
            Cell::num(opt(f.indices.hm_shaft_impact_m_s3, 2)),
            Cell::num(num(f.indices.output_impact_m_s3, 2)),
            Cell::num(opt(f.indices.shift_time_s, 3)),
            Cell::num(num(f.indices.min_output_speed_rpm, 1)),
            Cell::num(num(f.indices.max_output_torque_nm, 1)),
        ]);
    }
    p.table(&t);
    if let Some(plot) = plot {
        p.figure(&plot.svg, &plot.caption, &plot.alt);
    }
    if let Some(pb) = &d.published {
        p.list(
            &pb.notes
                .iter()
                .map(|n| format!("The study ({}): {n}", pb.source))
                .collect::<Vec<_>>(),
        );
    }
}

/// The page of `hmcvt run --html` for a continuous design.
pub fn page(r: &ContinuousReport, plot: Option<&Plot>) -> String {
    let mut p = Page::new();
    render(&mut p, r, plot);
    p.finish(
        &r.design.title,
        &format!(
            "hmcvt run: continuous design {}, {} range changes.",
            r.design.name,
            r.range_changes.len()
        ),
    )
}
