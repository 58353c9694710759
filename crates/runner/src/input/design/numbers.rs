//! The numbers of a design: the operating condition, the times, the
//! horizon, the solver settings and the weights, each finite and in its
//! domain.

use hmcvt_doe::Goal;

use super::types::{Design, PublishedFigures};
use crate::error::{input, num};

pub(super) fn check_numbers(design: &Design, origin: &str) -> anyhow::Result<()> {
    let c = &design.condition;
    let checks = [
        ("condition.engine_speed_rpm", c.engine_speed_rpm, true),
        ("condition.load_torque_nm", c.load_torque_nm, false),
        ("condition.main_pressure_bar", c.main_pressure_bar, true),
        (
            "condition.speed_valve_flow_l_min",
            c.speed_valve_flow_l_min,
            true,
        ),
    ];
    for (place, v, strictly) in checks {
        if !v.is_finite() || v < 0.0 || (strictly && v == 0.0) {
            let want = if strictly {
                "a finite number > 0"
            } else {
                "a finite number ≥ 0"
            };
            return Err(input(format!(
                "{origin}: {place}: {} is not {want}",
                num(v)
            )));
        }
    }
    hmcvt_sim::domain::check_condition_for_indices(c).map_err(|e| {
        input(format!(
            "{origin}: condition.{}",
            crate::error::sim_place(&e)
        ))
    })?;
    let time = |place: String, t: f64| {
        if t.is_finite() && (0.0..=1e4).contains(&t) {
            Ok(())
        } else {
            Err(input(format!(
                "{origin}: {place}: {} is not a time between 0 and 10000 s",
                num(t)
            )))
        }
    };
    for (i, f) in design.factors.iter().enumerate() {
        for (j, &t) in f.level_times_s.iter().enumerate() {
            time(format!("factors[{i}].level_times_s[{j}]"), t)?;
        }
    }
    for (i, f) in design.fixed.iter().enumerate() {
        time(format!("fixed[{i}].time_s"), f.time_s)?;
    }
    if let Some(t0) = design.first_command_s {
        time("first_command_s".into(), t0)?;
        let all = design
            .factors
            .iter()
            .flat_map(|f| f.level_times_s.iter())
            .chain(design.fixed.iter().map(|f| &f.time_s));
        let (earliest, latest) = all.fold((f64::INFINITY, 0.0f64), |(lo, hi), &t| {
            (lo.min(t), hi.max(t))
        });
        if earliest != 0.0 {
            return Err(input(format!(
                "{origin}: first_command_s: times count from the first command, so the earliest level or fixed time is 0, not {}",
                num(earliest)
            )));
        }
        if t0 + latest > 1e4 {
            return Err(input(format!(
                "{origin}: first_command_s: {} + {} s is beyond 10000 s",
                num(t0),
                num(latest)
            )));
        }
    }
    if let Some(h) = design.horizon_after_last_command_s
        && !(h.is_finite() && h > 0.0 && h <= 600.0)
    {
        return Err(input(format!(
            "{origin}: horizon_after_last_command_s: {} is not a duration between 0 and 600 s",
            num(h)
        )));
    }
    if let Some(sv) = &design.solver {
        for (place, v, lo, hi) in [
            ("solver.rtol", sv.rtol, 1e-14, 0.1),
            ("solver.atol", sv.atol, 1e-14, 1.0),
            ("solver.h_max_s", sv.h_max_s, 1e-9, 1.0),
        ] {
            if let Some(v) = v
                && !(v.is_finite() && (lo..=hi).contains(&v))
            {
                return Err(input(format!(
                    "{origin}: {place}: {} is not between {} and {}",
                    num(v),
                    num(lo),
                    num(hi)
                )));
            }
        }
        if sv.max_steps_per_phase == Some(0) {
            return Err(input(format!(
                "{origin}: solver.max_steps_per_phase: must be at least 1"
            )));
        }
    }
    for (i, ix) in design.indices.iter().enumerate() {
        if !ix.weight.is_finite() || ix.weight < 0.0 {
            return Err(input(format!(
                "{origin}: indices[{i}].weight: {} is not a weight ≥ 0",
                num(ix.weight)
            )));
        }
        if let Goal::NominalIsBest { target: t } = ix.goal
            && !t.is_finite()
        {
            return Err(input(format!(
                "{origin}: indices[{i}].goal.nominal: {} is not finite",
                num(t)
            )));
        }
    }
    Ok(())
}

/// The figures a design's `published.run_figures` may give per run (the
/// study's Table 7), each compared with this model's figure of that name.
pub const RUN_FIGURES: [&str; 11] = [
    "min_output_speed_rpm",
    "min_output_speed_time_s",
    "speed_drop_percent",
    "max_output_torque_nm",
    "max_output_torque_time_s",
    "load_coefficient",
    "hm_shaft_impact",
    "hm_shaft_impact_time_s",
    "output_impact",
    "output_impact_time_s",
    "shift_time_s",
];

pub(super) fn check_published(
    p: &PublishedFigures,
    runs: usize,
    origin: &str,
) -> anyhow::Result<()> {
    let bad = |place: &str, msg: String| input(format!("{origin}: published.{place}: {msg}"));
    if !p.run_figures.is_empty() && p.run_figures.len() != runs {
        return Err(bad(
            "run_figures",
            format!("{} entries for {runs} runs", p.run_figures.len()),
        ));
    }
    for (r, figs) in p.run_figures.iter().enumerate() {
        if let Some(k) = figs.keys().find(|k| !RUN_FIGURES.contains(&k.as_str())) {
            return Err(bad(
                &format!("run_figures[{r}]"),
                format!(
                    "unknown figure \"{}\" (one of {})",
                    crate::error::cell(k),
                    RUN_FIGURES.join(", ")
                ),
            ));
        }
        if let Some((k, v)) = figs.iter().find(|(_, v)| !v.is_finite()) {
            return Err(bad(
                &format!("run_figures[{r}].{k}"),
                format!("{} is not finite", num(*v)),
            ));
        }
    }
    if let Some(b) = p.best_run
        && (b == 0 || b > runs)
    {
        return Err(bad(
            "best_run",
            format!("run {b} does not exist (1 to {runs})"),
        ));
    }
    Ok(())
}
