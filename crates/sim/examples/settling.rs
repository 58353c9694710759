//! Why the calibrated F2(N) → F3(P) bench shift runs to the horizon, and what
//! an earlier end or a longer step would do to its indices: the figures
//! behind docs/model.md §13 ("Settling and the tail of the run").
//!
//! `cargo run --release -p hmcvt-sim --example settling` prints, for the two
//! bench shifts of `designs/hmcvt-calibrated.json`: the mode changes, the
//! output speed's band per 100 ms (relative to n̄) with the engine speed, and
//! every index of the run cut at `horizon_s` = 0.6 … 4 s relative to the full
//! run (the speed drop, load coefficient, impacts, shift time, total and
//! per-clutch friction work). `… settling hmax` instead runs each shift at
//! `h_max` = 10 ms … 1 s: steps, evaluations and the deviation of the
//! indices from Dormand–Prince at rtol = atol = 1e-10.

use hmcvt_sim::integrate::Dopri5;
use hmcvt_sim::{
    OperatingCondition, Shift, ShiftIndices, SimOptions, Transmission, simulate_with,
    simulate_with_solver,
};

fn shifts() -> [Shift; 2] {
    let c = OperatingCondition::shift_study();
    [
        Shift::new("F2(N)", "F3(P)", c)
            .at(&["C6", "C7"], 9.5)
            .at(&["C1", "C3", "C2", "C4"], 10.0),
        Shift::new("F(H)", "F1(P)", c)
            .at(&["C2", "C8"], 9.5)
            .at(&["C4"], 10.0)
            .at(&["C5"], 10.5),
    ]
}

fn total_work(x: &ShiftIndices) -> f64 {
    x.clutches.iter().map(|c| c.friction_work_j).sum()
}

/// `(a − b)/b`.
fn rel(a: f64, b: f64) -> f64 {
    (a - b) / b
}

fn h_max_sweep(t: &Transmission) -> hmcvt_sim::Result<()> {
    for sh in &shifts() {
        let mut tight = SimOptions::for_transmission(t);
        (tight.solver.rtol, tight.solver.atol) = (1e-10, 1e-10);
        let r = simulate_with_solver(t, sh, &tight, &mut Dopri5::new(tight.solver.tolerances()))?;
        for h_max in [0.01, 0.02, 0.05, 0.1, 1.0] {
            let mut o = SimOptions::for_transmission(t);
            o.solver.h_max_s = h_max;
            let x = simulate_with(t, sh, &o)?;
            let (a, b) = (&x.indices, &r.indices);
            let worst = |f: &dyn Fn(&hmcvt_sim::indices::ClutchFigures) -> f64, floor: f64| {
                a.clutches
                    .iter()
                    .zip(&b.clutches)
                    .map(|(p, q)| ((f(p) - f(q)) / f(q).abs().max(floor)).abs())
                    .fold(0.0, f64::max)
            };
            println!(
                "{} h_max {h_max}: {} steps ({} rejected), {} evaluations; |dev| I {:.1e} II {:.1e} III {:.1e} IV {:.1e}, shift time {:?} (reference {:?}), friction work {:.1e}, peak slip power {:.1e}",
                x.shift,
                x.stats.steps,
                x.stats.rejected,
                x.stats.rhs_evals,
                rel(a.speed_drop_percent, b.speed_drop_percent).abs(),
                rel(a.load_coefficient, b.load_coefficient).abs(),
                rel(a.hm_impact_m_s3, b.hm_impact_m_s3).abs(),
                rel(a.output_impact_m_s3, b.output_impact_m_s3).abs(),
                a.shift_time_s,
                b.shift_time_s,
                worst(&|c| c.friction_work_j, 1.0),
                worst(&|c| c.peak_slip_power_w, 1.0),
            );
        }
    }
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let t = Transmission::from_json(include_str!("../../../designs/hmcvt-calibrated.json"))?;
    if std::env::args().nth(1).as_deref() == Some("hmax") {
        return Ok(h_max_sweep(&t)?);
    }
    for sh in &shifts() {
        let mut opt = SimOptions::for_transmission(&t);
        opt.trace_rate_hz = Some(1000.0);
        let o = simulate_with(&t, sh, &opt)?;
        let tr = o.trace.as_ref().expect("a trace was asked for");
        let nbar = o.indices.stable_output_speed_rpm;
        println!(
            "{}: settled {}, end {:.3} s, {} steps, n̄ {nbar:.4} r/min",
            o.shift, o.settled, o.end_s, o.stats.steps
        );
        for ch in &o.mode_changes {
            println!(
                "  {:.4} s {} {}",
                ch.t_s,
                ch.clutch,
                if ch.locked { "locks" } else { "slips" }
            );
        }
        for chunk in tr.rows.chunks(100) {
            let (lo, hi) = chunk
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), r| {
                    (l.min(r.output_rpm), h.max(r.output_rpm))
                });
            println!(
                "  from {:.2} s: output {:+.4} … {:+.4} % of n̄, engine {:.1} r/min, output torque {:.1} N·m",
                chunk[0].t_s,
                100.0 * (lo - nbar) / nbar,
                100.0 * (hi - nbar) / nbar,
                chunk[0].input_rpm,
                chunk[0].output_torque_nm
            );
        }
        let last = tr.rows.last().expect("rows");
        println!("  bodies {:?}", tr.body_names);
        println!(
            "  r/min at the end {:?}",
            last.body_rpm
                .iter()
                .map(|x| (x * 10.0).round() / 10.0)
                .collect::<Vec<_>>()
        );
        let full = &o.indices;
        println!(
            "  friction work {:.1} J in all, per clutch {:?}",
            total_work(full),
            full.clutches
                .iter()
                .map(|c| (c.friction_work_j * 10.0).round() / 10.0)
                .collect::<Vec<_>>()
        );
        for h in [0.6, 0.8, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0] {
            let mut o2 = SimOptions::for_transmission(&t);
            o2.horizon_s = h;
            let r = simulate_with(&t, sh, &o2)?;
            let x = &r.indices;
            let per_clutch: Vec<String> = x
                .clutches
                .iter()
                .zip(&full.clutches)
                .map(|(a, b)| format!("{:+.1e}", rel(a.friction_work_j, b.friction_work_j)))
                .collect();
            println!(
                "  horizon {h} s: {} steps; relative to the full run: I {:+.1e} II {:+.1e} III {:+.1e} IV {:+.1e}, shift time {:?} s (full {:?}), friction work {:+.1e}, per clutch {per_clutch:?}",
                r.stats.steps,
                rel(x.speed_drop_percent, full.speed_drop_percent),
                rel(x.load_coefficient, full.load_coefficient),
                rel(x.hm_impact_m_s3, full.hm_impact_m_s3),
                rel(x.output_impact_m_s3, full.output_impact_m_s3),
                x.shift_time_s,
                full.shift_time_s,
                rel(total_work(x), total_work(full)),
            );
        }
    }
    Ok(())
}
