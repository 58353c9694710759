//! One F2(N)→F3(P) and one F(H)→F1(P) shift of the reference transmission,
//! of `designs/hmcvt-compliant.json` and of the calibrated model
//! `designs/hmcvt-calibrated.json` with its measuring definitions
//! (`SimOptions::for_transmission`, as `hmcvt reproduce` runs it), release
//! build, one core: time per shift, and the solver work. The default solver
//! (`integrate::Auto`: Dormand–Prince on the rigid reference, the IMEX pair
//! on the compliant files), and beside it on the compliant files
//! Dormand–Prince alone (`… dopri5`: the default before issue 13); and
//! every shift again on a prepared [`Simulator`] (`… prepared`: the model
//! compiled and the clutch modes built once, what each run of a design after
//! the first pays; the same outcome bit for bit).
//!
//! `cargo bench -p hmcvt-sim --bench shift`

use criterion::{Criterion, criterion_group, criterion_main};
use hmcvt_sim::integrate::Dopri5;
use hmcvt_sim::{
    OperatingCondition, Outcome, Shift, SimOptions, Simulator, Transmission, simulate_with,
    simulate_with_solver,
};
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
    let calibrated =
        Transmission::from_json(include_str!("../../../designs/hmcvt-calibrated.json"))
            .expect("the calibrated transmission parses");
    for (model, t) in [
        ("", Transmission::reference()),
        (" compliant", compliant),
        (" calibrated", calibrated),
    ] {
        bench_one(c, model, &t);
    }
}

fn work(name: &str, o: &Outcome) {
    eprintln!(
        "{name}: {:.2} s simulated, {} phases, {} steps ({} rejected), {} rhs evaluations, {} events",
        o.end_s - o.start_s,
        o.stats.phases,
        o.stats.steps,
        o.stats.rejected,
        o.stats.rhs_evals,
        o.stats.events
    );
}

fn bench_one(c: &mut Criterion, model: &str, t: &Transmission) {
    let opt = SimOptions::for_transmission(t);
    let dopri5 = || Dopri5::new(opt.solver.tolerances());
    for (name, shift) in shifts() {
        let name = format!("{name}{model}");
        work(
            &name,
            &simulate_with(t, &shift, &opt).expect("the benchmark shift runs"),
        );
        c.bench_function(&name, |b| {
            b.iter(|| simulate_with(black_box(t), black_box(&shift), black_box(&opt)).unwrap())
        });
        let mut sim = Simulator::new(t).expect("the transmission compiles");
        let prepared = sim
            .simulate(&shift, &opt)
            .expect("the benchmark shift runs");
        assert_eq!(
            prepared,
            simulate_with(t, &shift, &opt).expect("it runs"),
            "a prepared simulator gives the same outcome"
        );
        c.bench_function(&format!("{name} prepared"), |b| {
            b.iter(|| sim.simulate(black_box(&shift), black_box(&opt)).unwrap())
        });
        if t.compliances.is_empty() {
            continue;
        }
        let name = format!("{name} dopri5");
        let o = simulate_with_solver(t, &shift, &opt, &mut dopri5()).expect("it runs");
        work(&name, &o);
        c.bench_function(&name, |b| {
            b.iter(|| {
                simulate_with_solver(black_box(t), black_box(&shift), &opt, &mut dopri5()).unwrap()
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
