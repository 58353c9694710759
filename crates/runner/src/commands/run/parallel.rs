//! Simulating the runs of a design in parallel.
//!
//! Each run is a pure function of the design and its plan (hmcvt-sim has no
//! global state), so the runs fan out over a rayon pool of `--jobs` threads
//! and are collected back in run order: the output is byte-for-byte the same
//! for any number of jobs. A run that fails returns its error; it is never
//! dropped.

use std::io::IsTerminal;

use hmcvt_sim::{ClutchCommand, Outcome, Shift, SimOptions, Simulator};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;

use crate::input::design::{Loaded, RunPlan};

/// The simulator's input for one run of a design.
pub fn shift_of(loaded: &Loaded, plan: &RunPlan) -> Shift {
    Shift {
        from: loaded.design.shift.from.clone(),
        to: loaded.design.shift.to.clone(),
        commands: plan
            .commands
            .iter()
            .map(|(clutch, time_s)| ClutchCommand {
                clutch: clutch.clone(),
                time_s: *time_s,
            })
            .collect(),
        condition: loaded.design.condition,
        e: None,
    }
}

/// Simulator options for a design: the defaults, the design's horizon and
/// solver settings, and a trace when asked for.
pub fn options_of(loaded: &Loaded, trace_rate_hz: Option<f64>) -> SimOptions {
    let mut o = SimOptions::for_transmission(&loaded.transmission);
    if let Some(h) = loaded.design.horizon_after_last_command_s {
        o.horizon_s = h;
    }
    if let Some(sv) = &loaded.design.solver {
        let s = &mut o.solver;
        s.rtol = sv.rtol.unwrap_or(s.rtol);
        s.atol = sv.atol.unwrap_or(s.atol);
        s.h_max_s = sv.h_max_s.unwrap_or(s.h_max_s);
        s.max_steps = sv.max_steps_per_phase.unwrap_or(s.max_steps);
    }
    o.trace_rate_hz = trace_rate_hz;
    o
}

/// Simulates `plans` on `jobs` threads (0: one per core), in run order.
/// A progress bar is drawn on stderr when it is a terminal.
pub fn simulate_all(
    loaded: &Loaded,
    plans: &[RunPlan],
    options: &SimOptions,
    jobs: usize,
) -> anyhow::Result<Vec<Result<Outcome, String>>> {
    let bar = progress(plans.len() as u64, &loaded.design.name);
    // Each worker prepares the transmission once (model and clutch modes,
    // `hmcvt_sim::Simulator`) and runs its share of the plans on it: the
    // outcomes are those of `simulate_with`, bit for bit.
    let prepare = || Simulator::new(&loaded.transmission).map_err(|e| e.to_string());
    let one = |sim: &mut Result<Simulator, String>, plan: &RunPlan| {
        let r = match sim {
            Ok(sim) => sim
                .simulate(&shift_of(loaded, plan), options)
                .map_err(|e| e.to_string()),
            Err(e) => Err(e.clone()),
        };
        bar.inc(1);
        r
    };
    // One job runs in the caller's thread (a calibration fans designs out
    // itself and must not start a pool per evaluation).
    let results = if jobs == 1 {
        let mut sim = prepare();
        plans.iter().map(|plan| one(&mut sim, plan)).collect()
    } else {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs).build()?;
        pool.install(|| plans.par_iter().map_init(prepare, one).collect())
    };
    bar.finish_and_clear();
    Ok(results)
}

/// A progress bar of `len` runs on stderr, hidden when stderr is not a
/// terminal.
pub fn progress(len: u64, name: &str) -> ProgressBar {
    progress_of(len, name, "runs")
}

/// A progress bar of `len` items called `unit` (`runs`, `evaluations`) on
/// stderr with a message after it, hidden when stderr is not a terminal.
pub fn progress_of(len: u64, name: &str, unit: &str) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::hidden());
    }
    let bar = ProgressBar::new(len);
    // No colour codes in the template, so NO_COLOR needs no special case.
    if let Ok(style) = ProgressStyle::with_template(&format!(
        "{{prefix}} [{{bar:30}}] {{pos}}/{{len}} {unit} {{elapsed}} {{msg}}"
    )) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_prefix(name.to_string());
    bar
}
