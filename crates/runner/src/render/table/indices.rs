//! The tables of `hmcvt simulate` and `hmcvt indices`: the heading lines,
//! then the one table of a shift's figures ([`IndexFigures`]).

use crate::contract::indices::{IndexFigures, IndicesReport};
use crate::contract::simulate::SimulateReport;
use comfy_table::{Cell, CellAlignment};

use super::{maybe, num};
use crate::render::table::Style;

fn right(s: String) -> Cell {
    Cell::new(s).set_alignment(CellAlignment::Right)
}

fn at(t: Option<f64>) -> Cell {
    right(t.map_or_else(String::new, |t| format!("{t:.3}")))
}

/// Why the shift time is missing, in words.
fn shift_time_cell(f: &IndexFigures) -> Cell {
    match f.shift_time_s {
        Some(s) => num(s, 3),
        None if !f.left_band => right("never left the band".into()),
        None => right("not back in the band".into()),
    }
}

/// The indices table, then the per-clutch table when there are clutches.
pub fn render(f: &IndexFigures, st: Style) -> String {
    let mut t = st.table(vec![
        "Index".into(),
        "Value".into(),
        "Unit".into(),
        "At (s)".into(),
    ]);
    let rows: Vec<(&str, Cell, &str, Cell)> = vec![
        (
            "I speed drop δ",
            num(f.speed_drop_percent, 2),
            "%",
            // The sample farthest from n̄ is the lowest for a dip (δ ≥ 0),
            // the highest when the speed rises instead.
            at(if f.speed_drop_percent >= 0.0 {
                f.min_output_speed_at_s
            } else {
                f.max_output_speed_at_s
            }),
        ),
        (
            "II load coefficient γ",
            num(f.load_coefficient, 2),
            "",
            at(f.max_output_torque_at_s),
        ),
        (
            "III HM shaft impact",
            maybe(f.hm_shaft_impact_m_s3, 2),
            "m/s³",
            at(f.hm_shaft_impact_at_s),
        ),
        (
            "III as shaft jerk",
            maybe(f.hm_shaft_impact_rad_s3, 1),
            "rad/s³",
            at(f.hm_shaft_impact_at_s),
        ),
        (
            "IV output impact",
            num(f.output_impact_m_s3, 2),
            "m/s³",
            at(f.output_impact_at_s),
        ),
        (
            "IV as shaft jerk",
            num(f.output_impact_rad_s3, 1),
            "rad/s³",
            at(f.output_impact_at_s),
        ),
        ("shift time (99 % band)", shift_time_cell(f), "s", at(None)),
        (
            "stable output speed n̄",
            num(f.stable_output_speed_rpm, 2),
            "r/min",
            at(None),
        ),
        (
            "stable output torque T̄",
            num(f.stable_output_torque_nm, 2),
            "N·m",
            at(None),
        ),
        (
            "min output speed",
            num(f.min_output_speed_rpm, 2),
            "r/min",
            at(f.min_output_speed_at_s),
        ),
        (
            "max output speed",
            num(f.max_output_speed_rpm, 2),
            "r/min",
            at(f.max_output_speed_at_s),
        ),
        (
            "max output torque",
            num(f.max_output_torque_nm, 2),
            "N·m",
            at(f.max_output_torque_at_s),
        ),
        (
            "friction work, all clutches",
            maybe(f.friction_work_j, 1),
            "J",
            at(None),
        ),
    ];
    for (name, value, unit, when) in rows {
        t.add_row(vec![Cell::new(name), value, Cell::new(unit), when]);
    }
    let mut out = st.table_with_notes(&t, &[]);
    if !f.clutches.is_empty() {
        let mut c = st.table(vec![
            "Clutch".into(),
            "Friction work (J)".into(),
            "Peak slip power (W)".into(),
            "At (s)".into(),
        ]);
        for k in &f.clutches {
            c.add_row(vec![
                Cell::new(&k.name),
                num(k.friction_work_j, 1),
                num(k.peak_slip_power_w, 1),
                at(k.peak_slip_power_at_s),
            ]);
        }
        if st == Style::Markdown {
            out.push('\n');
        }
        out.push_str(&st.table_with_notes(&c, &[]));
    }
    out
}

/// The heading lines, then the indices.
pub fn simulate(r: &SimulateReport, st: Style) -> String {
    let c = &r.condition;
    // Commands grouped by time, earliest first, as a schedule reads.
    let mut times: Vec<f64> = r.commands.iter().map(|c| c.time_s).collect();
    times.sort_by(f64::total_cmp);
    times.dedup();
    let schedule: Vec<String> = times
        .iter()
        .map(|&t| {
            let names: Vec<&str> = r
                .commands
                .iter()
                .filter(|c| c.time_s == t)
                .map(|c| c.clutch.as_str())
                .collect();
            format!("{} at {t:.2} s", names.join(", "))
        })
        .collect();
    let mut out = st.heading(&format!(
        "{} → {} on {}: {} r/min, {} N·m, {} bar, {} L/min; e = {:.4} (synchronous)",
        r.from,
        r.to,
        r.transmission,
        c.engine_speed_rpm,
        c.load_torque_nm,
        c.main_pressure_bar,
        c.speed_valve_flow_l_min,
        r.e
    ));
    out.push_str(&st.heading(&format!("Commands: {}", schedule.join("; "))));
    out.push_str(&st.heading(&format!(
        "Simulated {:.3}–{:.3} s, {}",
        r.start_s,
        r.end_s,
        if r.settled {
            "settled"
        } else {
            "stopped at the horizon before settling"
        }
    )));
    out.push_str(&render(&r.indices, st));
    out
}

/// The heading lines, then the indices.
pub fn indices(r: &IndicesReport, st: Style) -> String {
    let grid = if r.resampled {
        format!(
            "not uniformly sampled: interpolated onto the simulator's {} ms grid",
            r.dt_s * 1e3
        )
    } else {
        format!("uniformly sampled every {:.4} ms", r.dt_s * 1e3)
    };
    let mut out = st.heading(&format!(
        "{}: {} rows, {}; {} samples; window from {:.3} s",
        r.trace, r.rows, grid, r.samples, r.window_start_s
    ));
    let rd = &r.reading;
    out.push_str(&st.heading(&format!(
        "read: delimiter {} ({}), decimal {} ({}), {}, time in {} ({})",
        rd.delimiter,
        rd.delimiter_source.words(),
        if rd.decimal_comma { "comma" } else { "point" },
        rd.decimal_comma_source.words(),
        if rd.units_row {
            "units row skipped"
        } else {
            "no units row"
        },
        rd.time_unit.symbol(),
        rd.time_unit_source.words()
    )));
    out.push_str(&st.heading(&format!(
        "n̄: {}; T̄: {}; output/HM shaft ratio {}",
        r.stable_speed_source,
        r.stable_torque_source,
        r.hm_ratio.map_or_else(
            || "— (no HM shaft column: no Index III)".to_string(),
            |x| format!("{x:.5}")
        )
    )));
    out.push_str(&render(&r.indices, st));
    out
}
