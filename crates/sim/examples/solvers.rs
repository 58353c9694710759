//! Every solver on the bench shifts (those of `benches/shift.rs`) of the
//! reference, compliant and calibrated transmissions: steps, rejections,
//! right-hand-side evaluations, the median time of a shift, and the largest
//! deviation of the indices from a Dormand–Prince solution at rtol = atol =
//! 1e-10. The figures behind docs/model.md §13 ("Solver cost of the
//! calibrated model").
//!
//! `cargo run --release -p hmcvt-sim --example solvers [RUNS] [SOLVER] [MODEL]`
//! (`RUNS` timed repetitions, 21 by default, 0 for profiling: then no
//! reference solution, the deviation is against [`Auto`]; `SOLVER` one of
//! dopri5, imex, auto, rosw and `MODEL` one of reference, compliant,
//! calibrated to run just those, e.g. under `valgrind --tool=callgrind`;
//! a fifth argument sets rtol = atol, a sixth picks the shift by the start
//! of its name, `F2` or `F(`... e.g. `0 imex calibrated - F2`; `-` keeps
//! the tolerances). `… prepared K` (seventh and eighth argument, `auto`
//! only) runs the shift `K` times more on one prepared [`Simulator`], for
//! the per-shift instructions of a design's later runs:
//! (count at `K` − count at `0`) / `K`.

use hmcvt_sim::integrate::{Auto, Dopri5, Imex, Rosw, Solver};
use hmcvt_sim::{
    OperatingCondition, Outcome, Shift, SimOptions, Simulator, Transmission, simulate_with_solver,
};
use std::time::Instant;

fn shifts() -> [(&'static str, Shift); 2] {
    let c = OperatingCondition::shift_study();
    [
        (
            "F2(N)->F3(P)",
            Shift::new("F2(N)", "F3(P)", c)
                .at(&["C6", "C7"], 9.5)
                .at(&["C1", "C3", "C2", "C4"], 10.0),
        ),
        (
            "F(H)->F1(P)",
            Shift::new("F(H)", "F1(P)", c)
                .at(&["C2", "C8"], 9.5)
                .at(&["C4"], 10.0)
                .at(&["C5"], 10.5),
        ),
    ]
}

/// Largest relative deviation of I, II, III, IV, the shift time and the
/// friction work of `a` from `b`.
fn deviation(a: &Outcome, b: &Outcome) -> f64 {
    let (x, y) = (&a.indices, &b.indices);
    let pairs = [
        (x.speed_drop_percent, y.speed_drop_percent, 1.0),
        (x.load_coefficient, y.load_coefficient, 0.1),
        (x.hm_impact_m_s3, y.hm_impact_m_s3, 1.0),
        (x.output_impact_m_s3, y.output_impact_m_s3, 0.1),
        (
            x.shift_time_s.unwrap_or(0.0),
            y.shift_time_s.unwrap_or(0.0),
            0.1,
        ),
    ];
    let work = x
        .clutches
        .iter()
        .zip(&y.clutches)
        .map(|(a, b)| (a.friction_work_j, b.friction_work_j, 1.0));
    pairs
        .into_iter()
        .chain(work)
        .map(|(a, b, floor)| (a - b).abs() / f64::abs(b).max(floor))
        .fold(0.0, f64::max)
}

fn run<S: Solver>(
    t: &Transmission,
    shift: &Shift,
    opt: &SimOptions,
    make: impl Fn() -> S,
    runs: usize,
) -> hmcvt_sim::Result<(Outcome, f64)> {
    let o = simulate_with_solver(t, shift, opt, &mut make())?;
    let mut times = Vec::with_capacity(runs);
    for _ in 0..runs {
        let start = Instant::now();
        std::hint::black_box(simulate_with_solver(t, shift, opt, &mut make())?);
        times.push(start.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    let median = times.get(runs / 2).copied().unwrap_or(f64::NAN);
    Ok((o, median))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let runs: usize = args.get(1).and_then(|r| r.parse().ok()).unwrap_or(21);
    let only = args.get(2).cloned();
    let only_model = args.get(3).cloned();
    let compliant = Transmission::from_json(include_str!("../../../designs/hmcvt-compliant.json"))?;
    let calibrated =
        Transmission::from_json(include_str!("../../../designs/hmcvt-calibrated.json"))?;
    for (model, t) in [
        ("reference", Transmission::reference()),
        ("compliant", compliant),
        ("calibrated", calibrated),
    ] {
        if only_model.as_deref().is_some_and(|m| m != model) {
            continue;
        }
        let mut opt = SimOptions::for_transmission(&t);
        if let Some(r) = args.get(4).and_then(|r| r.parse::<f64>().ok()) {
            (opt.solver.rtol, opt.solver.atol) = (r, r);
        }
        let tol = opt.solver.tolerances();
        let mut tight = opt.clone();
        (tight.solver.rtol, tight.solver.atol) = (1e-10, 1e-10);
        for (name, shift) in shifts() {
            if args
                .get(5)
                .is_some_and(|only| !name.starts_with(only.as_str()))
            {
                continue;
            }
            // RUNS = 0 (profiling): no reference solution.
            let reference = if runs == 0 {
                simulate_with_solver(&t, &shift, &opt, &mut Auto::new(tol))?
            } else {
                simulate_with_solver(
                    &t,
                    &shift,
                    &tight,
                    &mut Dopri5::new(tight.solver.tolerances()),
                )?
            };
            let report = |solver: &str, (o, median): (Outcome, f64)| {
                println!(
                    "{model:10} {name:13} {solver:7} {:5} steps ({:3} rejected) {:6} rhs  {:7.3} ms  dev {:.2e}",
                    o.stats.steps,
                    o.stats.rejected,
                    o.stats.rhs_evals,
                    median * 1e3,
                    deviation(&o, &reference)
                );
            };
            let want = |s: &str| only.as_deref().is_none_or(|o| o == s);
            if want("dopri5") {
                report("dopri5", run(&t, &shift, &opt, || Dopri5::new(tol), runs)?);
            }
            if want("imex") {
                report("imex", run(&t, &shift, &opt, || Imex::new(tol), runs)?);
            }
            if want("auto") {
                report("auto", run(&t, &shift, &opt, || Auto::new(tol), runs)?);
            }
            if args.get(6).is_some_and(|a| a == "prepared") {
                let k: usize = args.get(7).and_then(|k| k.parse().ok()).unwrap_or(1);
                let mut sim = Simulator::new(&t)?;
                for _ in 0..k {
                    std::hint::black_box(sim.simulate_with_solver(
                        &shift,
                        &opt,
                        &mut Auto::new(tol),
                    )?);
                }
            }
            if want("rosw") {
                report("rosw", run(&t, &shift, &opt, || Rosw::new(tol), runs)?);
            }
        }
    }
    Ok(())
}
