//! One F2(N)→F3(P) and one F(H)→F1(P) shift of the reference transmission
//! and of `designs/hmcvt-compliant.json` (release build, one core): time per
//! shift, and the solver work.

use criterion::{Criterion, criterion_group, criterion_main};
use hmcvt_sim::{OperatingCondition, Shift, Transmission, simulate};
use std::hint::black_box;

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

fn bench(c: &mut Criterion) {
    let compliant = Transmission::from_json(include_str!("../../../designs/hmcvt-compliant.json"))
        .expect("the compliant transmission parses");
    for (model, t) in [("", Transmission::reference()), (" compliant", compliant)] {
        bench_one(c, model, &t);
    }
}

fn bench_one(c: &mut Criterion, model: &str, t: &Transmission) {
    for (name, shift) in shifts() {
        let name = format!("{name}{model}");
        let o = simulate(t, &shift).expect("the benchmark shift runs");
        eprintln!(
            "{name}: {:.2} s simulated, {} phases, {} steps ({} rejected), {} rhs evaluations, {} events",
            o.end_s - o.start_s,
            o.stats.phases,
            o.stats.steps,
            o.stats.rejected,
            o.stats.rhs_evals,
            o.stats.events
        );
        c.bench_function(&name, |b| {
            b.iter(|| simulate(black_box(t), black_box(&shift)).unwrap())
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
