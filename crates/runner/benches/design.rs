//! Whole-design cost in-process, what a calibration loop pays per design:
//! `run::run_design` of the F2(N) → F3(P) L9 (9 runs, analysis, confirmation
//! run) on the calibrated model, on 1 and 2 threads; and the same design on
//! an L27 (27 runs) to show the cost is linear in the runs (L27 ≈ 3 × L9).
//!
//! ```sh
//! cargo bench -p hmcvt-runner --bench design
//! ```

use criterion::{Criterion, criterion_group, criterion_main};
use hmcvt_runner::commands::run::{Missing, RunConfig, run_design};
use hmcvt_runner::input::design::{self, Loaded};
use hmcvt_runner::input::embedded;
use std::hint::black_box;

const L9: &str = "designs/f2n-f3p-groups-l9.json";

/// The embedded L9 design, or the same factors on `array`, on the
/// calibrated model. The published responses belong to the L9's nine runs,
/// so the L27 variant drops them.
fn load(array: &str) -> Loaded {
    let text = embedded::text(L9).expect("the L9 design is embedded");
    let mut v: serde_json::Value = serde_json::from_str(text).expect("the L9 design is JSON");
    if array != "L9" {
        v["experiment"]["array"] = array.into();
        if let Some(o) = v.as_object_mut() {
            o.remove("published");
            o.remove("responses");
        }
    }
    let text = serde_json::to_string(&v).expect("serialises");
    let mut loaded = design::parse(&text, L9, |place, rel| embedded::resolve(L9, place, rel))
        .expect("the design parses");
    let calibrated = embedded::text(embedded::CALIBRATED).expect("embedded");
    loaded.transmission =
        hmcvt_sim::Transmission::from_json(calibrated).expect("the calibrated model parses");
    loaded
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("design");
    g.sample_size(20);
    for array in ["L9", "L27"] {
        let loaded = load(array);
        for jobs in [1usize, 2] {
            let cfg = RunConfig {
                jobs,
                trace_rate_hz: None,
                missing: Missing::Skip,
                pooling: None,
            };
            let r = run_design(&loaded, &cfg).expect("the design runs");
            let all = || r.outcomes.iter().chain(r.confirmation.iter()).flatten();
            eprintln!(
                "{array}: {} runs + confirmation: {} shifts, {} steps, {} rhs evaluations",
                loaded.runs.len(),
                all().count(),
                all().map(|o| o.stats.steps).sum::<usize>(),
                all().map(|o| o.stats.rhs_evals).sum::<usize>(),
            );
            g.bench_function(
                format!("{array} {jobs} thread{}", if jobs == 1 { "" } else { "s" }),
                |b| b.iter(|| run_design(black_box(&loaded), &cfg).expect("the design runs")),
            );
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
