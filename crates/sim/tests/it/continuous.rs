//! The study's continuous shifting run (Figure 11).

use hmcvt_sim::*;

#[test]
fn figure_11_runs_through_all_ranges() {
    let t = Transmission::reference();
    let run = ContinuousRun::figure_11();
    let opt = SimOptions {
        trace_rate_hz: Some(20.0),
        ..SimOptions::default()
    };
    let o = simulate_continuous(&t, &run, &opt).unwrap();
    assert_eq!(o.shifts.len(), 6);
    assert!(o.energy.relative_residual() < 1e-3, "{:?}", o.energy);
    let tr = o.trace.unwrap();
    assert_eq!(tr.rows.len(), 70 * 20 + 1);
    // At the end of each shift's hold the output runs at the next range's
    // stable speed, and those rise through the sequence.
    let mut last = 0.0;
    for s in &o.shifts {
        let at = tr
            .rows
            .iter()
            .find(|r| r.t_s >= s.at_s + run.stages.hold_s - 1e-9)
            .unwrap();
        let nbar = s.indices.stable_output_speed_rpm;
        assert!(
            (at.output_rpm / nbar - 1.0).abs() < 0.02,
            "{}: {} vs {nbar}",
            s.shift,
            at.output_rpm
        );
        assert!(nbar > last);
        last = nbar;
    }
    // The engine is held near 1500 r/min throughout.
    assert!(tr.rows.iter().all(|r| (r.input_rpm - 1500.0).abs() < 200.0));
}
