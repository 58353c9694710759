//! A prepared [`Simulator`] keeps the model and the clutch modes from one
//! shift to the next; every outcome must equal a fresh `simulate_with`'s,
//! bit for bit, whatever ran on it before (other shifts, other ranges, a
//! failed shift), and `RunStats::modes` must still count each shift's own
//! modes.

use crate::common::{f2n_f3p, fh_f1p, study};
use hmcvt_sim::*;

const CALIBRATED: &str = include_str!("../../../../designs/hmcvt-calibrated.json");

#[test]
fn a_prepared_simulator_gives_every_shift_its_fresh_outcome() {
    let calibrated = Transmission::from_json(CALIBRATED).unwrap();
    for t in [Transmission::reference(), calibrated] {
        let opt = SimOptions::for_transmission(&t);
        let mut sim = Simulator::new(&t).unwrap();
        // Shifts through different ranges, one repeated after the others
        // have filled the cache, and one that fails in between.
        let late = Shift::new("F2(N)", "F3(P)", study())
            .at(&["C6", "C7"], 9.5)
            .at(&["C1", "C3", "C2", "C4"], 10.5);
        let bad = Shift::new("F2(N)", "F3(P)", study()).at(&["C5"], 9.5);
        for shift in [f2n_f3p(), fh_f1p(), late, bad, f2n_f3p()] {
            let fresh = simulate_with(&t, &shift, &opt);
            let prepared = sim.simulate(&shift, &opt);
            match (fresh, prepared) {
                (Ok(a), Ok(b)) => {
                    assert_eq!(a, b, "{} on {}", a.shift, t.name);
                    assert!(b.stats.modes > 0);
                }
                (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string()),
                (a, b) => panic!("fresh {a:?} but prepared {b:?}"),
            }
        }
    }
}
