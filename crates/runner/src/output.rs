//! Files written by the runner: reports, traces and plots.

use std::path::Path;

use hmcvt_sim::{Outcome, Trace};

use crate::design::Loaded;
use crate::error::input;
use crate::plot::{Marker, Panel, Series, time_plot_with_markers};
use crate::run::DesignRun;

/// Trace sampling rate for `--trace` and the reports' plots, Hz.
pub const TRACE_RATE_HZ: f64 = 1000.0;

/// Writes `bytes` to `path` through a temporary file and a rename, so a
/// reader never sees half a file.
pub fn write_file(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    use std::io::Write;
    let mut tmp = temp_file_for(path)?;
    tmp.write_all(bytes)
        .and_then(|()| tmp.flush())
        .map_err(|e| input(format!("{}: cannot write: {e}", path.display())))?;
    tmp.persist(path)
        .map_err(|e| input(format!("{}: cannot write: {}", path.display(), e.error)))?;
    Ok(())
}

/// A new temporary file beside `path` (its directory is created): a fresh
/// random name opened with `O_EXCL`, so it never follows a planted symlink
/// or clobbers a file, removed if it is not persisted.
pub fn temp_file_for(path: &Path) -> anyhow::Result<tempfile::NamedTempFile> {
    let dir = match path.parent().filter(|d| !d.as_os_str().is_empty()) {
        Some(dir) => {
            std::fs::create_dir_all(dir)
                .map_err(|e| input(format!("{}: cannot create: {e}", dir.display())))?;
            dir
        }
        None => Path::new("."),
    };
    let stem = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mut b = tempfile::Builder::new();
    let prefix = format!(".{stem}.");
    b.prefix(&prefix).suffix(".tmp");
    // Reports are shared files: rw-r--r-- less the umask, as `File::create`
    // gives, not the 0600 of a temporary file.
    #[cfg(unix)]
    b.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o644));
    b.tempfile_in(dir)
        .map_err(|e| input(format!("{}: cannot write: {e}", dir.display())))
}

/// A trace as CSV: time, the three measured shaft speeds, output torque,
/// e, Δp, then pressure, slip and torque of every clutch, then (only when
/// the transmission has compliances) twist and torque of every compliance.
pub fn trace_csv(trace: &Trace) -> String {
    let mut s = String::from(
        "t_s,input_rpm,hm_output_rpm,output_rpm,output_torque_nm,engine_torque_nm,e,delta_p_bar",
    );
    for c in &trace.clutch_names {
        s.push_str(&format!(",{c}_pressure_bar,{c}_slip_rad_s,{c}_torque_nm"));
    }
    for c in &trace.compliance_names {
        s.push_str(&format!(",{c}_twist_rad,{c}_torque_nm"));
    }
    s.push('\n');
    for r in &trace.rows {
        s.push_str(&format!(
            "{:.4},{:.3},{:.3},{:.3},{:.3},{:.3},{:.5},{:.3}",
            r.t_s,
            r.input_rpm,
            r.hm_output_rpm,
            r.output_rpm,
            r.output_torque_nm,
            r.engine_torque_nm,
            r.e,
            r.delta_p_bar
        ));
        for k in 0..trace.clutch_names.len() {
            s.push_str(&format!(
                ",{:.3},{:.4},{:.3}",
                r.clutch_pressure_bar.get(k).copied().unwrap_or(f64::NAN),
                r.clutch_slip_rad_s.get(k).copied().unwrap_or(f64::NAN),
                r.clutch_torque_nm.get(k).copied().unwrap_or(f64::NAN)
            ));
        }
        for k in 0..trace.compliance_names.len() {
            s.push_str(&format!(
                ",{:.6},{:.3}",
                r.compliance_twist_rad.get(k).copied().unwrap_or(f64::NAN),
                r.compliance_torque_nm.get(k).copied().unwrap_or(f64::NAN)
            ));
        }
        s.push('\n');
    }
    s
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
    // rad/s³ → m/s³ as index IV converts it (wheel radius / axle ratio).
    let ix = &outcome.indices;
    let to_m = if ix.output_impact_rad_s3 > 0.0 {
        ix.output_impact_m_s3 / ix.output_impact_rad_s3
    } else {
        1.0
    };
    let impact: Vec<(f64, f64)> = trace
        .rows
        .iter()
        .zip(trace.output_impact(impact_span_s))
        .filter_map(|(r, j)| j.map(|j| (r.t_s, j * to_m)))
        .collect();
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

/// Writes `run-NN.csv` and `run-NN.svg` of every successful run into `dir`,
/// and `effects.svg`, the main effects, when the design was analysed.
pub fn write_traces(dir: &Path, loaded: &Loaded, done: &DesignRun) -> anyhow::Result<()> {
    if let Some(a) = &done.report.analysis {
        let svg = crate::reproduce::effects_svg(loaded, a)?;
        write_file(&dir.join("effects.svg"), svg.as_bytes())?;
    }
    for (plan, o) in loaded.runs.iter().zip(&done.outcomes) {
        let Ok(o) = o else { continue };
        let stem = format!("run-{:02}", plan.run);
        if let Some(t) = &o.trace {
            write_file(&dir.join(format!("{stem}.csv")), trace_csv(t).as_bytes())?;
        }
        let title = format!("{} — run {}", loaded.design.name, plan.run);
        let span = hmcvt_sim::SimOptions::for_transmission(&loaded.transmission).impact_span_s;
        if let Some(svg) = shift_svg(&title, o, &plan.commands, span)? {
            write_file(&dir.join(format!("{stem}.svg")), svg.as_bytes())?;
        }
    }
    Ok(())
}
