//! The SVG figures of the reports, drawn with [`crate::render::plot`]: a
//! shift against time, the main effects of an analysed design, a whole
//! continuous run, a calibration's loss history.

use hmcvt_sim::{ContinuousOutcome, Outcome};

use crate::contract::analyze::AnalyzeReport;
use crate::contract::calibration::CalibrationReport;
use crate::input::design::Loaded;
use crate::render::plot::{
    FactorEffect, MainEffects, Marker, Panel, Series, main_effects_plot, time_plot,
    time_plot_with_markers,
};
use hmcvt_doe::Role;

/// The impact panel's curve: the output shaft's jerk over the indices'
/// span, in m/s³ as index IV converts it (wheel radius / axle ratio), so
/// its peak is index IV (the plots once labelled rad/s³ as m/s³).
fn impact_series(
    outcome: &Outcome,
    trace: &hmcvt_sim::Trace,
    impact_span_s: f64,
) -> Vec<(f64, f64)> {
    let ix = &outcome.indices;
    let to_m = if ix.output_impact_rad_s3 > 0.0 {
        ix.output_impact_m_s3 / ix.output_impact_rad_s3
    } else {
        1.0
    };
    trace
        .rows
        .iter()
        .zip(trace.output_impact(impact_span_s))
        .filter_map(|(r, j)| j.map(|j| (r.t_s, j * to_m)))
        .collect()
}

/// Shaft speeds, output torque, output impact and the commanded clutches'
/// pressures against time, with the clutch commands as markers: the study's
/// Figures 12, 15 and 16.
///
/// The impact panel is index IV's curve: the output shaft's jerk over the
/// span the indices used (`impact_span_s`, the transmission's measuring
/// definition), as vehicle jerk in m/s³, so it peaks at index IV.
pub fn shift_svg(
    title: &str,
    outcome: &Outcome,
    commands: &[(String, f64)],
    impact_span_s: f64,
) -> anyhow::Result<Option<String>> {
    let Some(trace) = &outcome.trace else {
        return Ok(None);
    };
    let pts = |f: &dyn Fn(&hmcvt_sim::TraceRow) -> f64| -> Vec<(f64, f64)> {
        trace.rows.iter().map(|r| (r.t_s, f(r))).collect()
    };
    let impact = impact_series(outcome, trace, impact_span_s);
    let panels = vec![
        Panel {
            title: "shaft speeds".into(),
            y_label: "speed (r/min)".into(),
            series: vec![
                Series {
                    name: "input".into(),
                    points: pts(&|r| r.input_rpm),
                },
                Series {
                    name: "HM output".into(),
                    points: pts(&|r| r.hm_output_rpm),
                },
                Series {
                    name: "output".into(),
                    points: pts(&|r| r.output_rpm),
                },
            ],
        },
        Panel {
            title: "output torque".into(),
            y_label: "torque (N·m)".into(),
            series: vec![Series {
                name: "output".into(),
                points: pts(&|r| r.output_torque_nm),
            }],
        },
        Panel {
            title: "output impact".into(),
            y_label: "jerk (m/s³)".into(),
            series: vec![Series {
                name: "output".into(),
                points: impact,
            }],
        },
    ];
    // The pressures of the commanded clutches, in the trace's clutch order.
    let pressures: Vec<Series> = trace
        .clutch_names
        .iter()
        .enumerate()
        .filter(|(_, c)| commands.iter().any(|(x, _)| x == *c))
        .map(|(k, c)| Series {
            name: c.clone(),
            points: trace
                .rows
                .iter()
                .map(|r| (r.t_s, r.clutch_pressure_bar.get(k).copied().unwrap_or(0.0)))
                .collect(),
        })
        .collect();
    let mut panels = panels;
    if !pressures.is_empty() {
        panels.push(Panel {
            title: "clutch pressures".into(),
            y_label: "pressure (bar)".into(),
            series: pressures,
        });
    }
    let markers: Vec<Marker> = commands
        .iter()
        .map(|(c, t)| Marker {
            x: *t,
            label: c.clone(),
        })
        .collect();
    let height = if panels.len() > 3 { 940 } else { 720 };
    let svg = time_plot_with_markers(title, "time (s)", &panels, &markers, (900, height))
        .map_err(|e| anyhow::anyhow!("plot of {title}: {e}"))?;
    Ok(Some(svg))
}

/// The main-effects plot of an analysed design: one panel per index (its
/// title gives the index's unit), K per level of every factor.
pub fn effects_svg(loaded: &Loaded, a: &AnalyzeReport) -> anyhow::Result<String> {
    let title = &loaded.design.title;
    let unit = |name: &str| {
        loaded
            .design
            .indices
            .iter()
            .find(|i| i.name == name)
            .map_or("", |i| crate::render::html::run::unit(i.quantity))
    };
    let panels: Vec<MainEffects> = a
        .indices
        .iter()
        .map(|ix| MainEffects {
            index: format!("index {}{}", ix.name, unit(&ix.name)),
            mean: ix.mean,
            y_label: "K (level mean)".into(),
            factors: ix
                .columns
                .iter()
                .filter(|c| c.role == Role::Factor)
                .map(|c| FactorEffect {
                    label: format!("{} ({})", c.label, c.name),
                    k: c.k.clone(),
                })
                .collect(),
        })
        .collect();
    main_effects_plot(&format!("{title}: main effects"), &panels, (1000, 760))
        .map_err(|e| anyhow::anyhow!("main-effects plot of {title}: {e}"))
}

/// Shaft speeds, output torque and displacement ratio over the whole run,
/// with the range changes marked: the study's Figure 11.
pub fn continuous_svg(title: &str, o: &ContinuousOutcome) -> anyhow::Result<String> {
    let Some(trace) = &o.trace else {
        anyhow::bail!("continuous run of {title}: no trace was kept");
    };
    let pts = |f: &dyn Fn(&hmcvt_sim::TraceRow) -> f64| -> Vec<(f64, f64)> {
        trace.rows.iter().map(|r| (r.t_s, f(r))).collect()
    };
    let series = |name: &str, f: &dyn Fn(&hmcvt_sim::TraceRow) -> f64| Series {
        name: name.into(),
        points: pts(f),
    };
    let panels = vec![
        Panel {
            title: "shaft speeds".into(),
            y_label: "speed (r/min)".into(),
            series: vec![
                series("input", &|r| r.input_rpm),
                series("HM output", &|r| r.hm_output_rpm),
                series("output", &|r| r.output_rpm),
            ],
        },
        Panel {
            title: "output torque".into(),
            y_label: "torque (N·m)".into(),
            series: vec![series("output", &|r| r.output_torque_nm)],
        },
        Panel {
            title: "displacement ratio".into(),
            y_label: "e".into(),
            series: vec![series("e", &|r| r.e)],
        },
    ];
    let markers: Vec<Marker> = o
        .shifts
        .iter()
        .map(|s| Marker {
            x: s.at_s,
            label: s.shift.split(" -> ").last().unwrap_or(&s.shift).to_string(),
        })
        .collect();
    time_plot_with_markers(title, "time (s)", &panels, &markers, (1100, 760))
        .map_err(|e| anyhow::anyhow!("plot of {title}: {e}"))
}

/// The loss history as an SVG plot (best so far and each generation's best).
pub fn loss_svg(r: &CalibrationReport) -> anyhow::Result<String> {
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

#[cfg(test)]
mod tests {
    use hmcvt_sim::{OperatingCondition, Shift, SimOptions, Transmission};

    /// The impact panel peaks at index IV in m/s³ (not at the shaft's
    /// rad/s³, about 31 times more): the unit on its axis is the plotted one.
    #[test]
    fn the_impact_panel_peaks_at_index_iv_in_m_s3() {
        let t = Transmission::reference();
        let shift = Shift::new("F2(N)", "F3(P)", OperatingCondition::shift_study())
            .at(&["C6", "C7"], 9.5)
            .at(&["C1", "C3"], 10.0)
            .at(&["C2", "C4"], 10.5);
        let options = SimOptions {
            trace_rate_hz: Some(1000.0),
            ..SimOptions::for_transmission(&t)
        };
        let o = hmcvt_sim::simulate_with(&t, &shift, &options).unwrap();
        let trace = o.trace.as_ref().unwrap();
        let peak = super::impact_series(&o, trace, options.impact_span_s)
            .iter()
            .map(|p| p.1.abs())
            .fold(0.0, f64::max);
        let iv = o.indices.output_impact_m_s3;
        assert!(iv > 1.0, "{iv}");
        assert!(
            (peak - iv).abs() <= 0.02 * iv,
            "peak {peak} vs IV {iv} m/s³"
        );
        assert!(
            o.indices.output_impact_rad_s3 > 10.0 * iv,
            "rad/s³ is the larger figure"
        );
    }
}
