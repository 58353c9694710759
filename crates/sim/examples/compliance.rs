//! The compliant transmission against the rigid reference: the driveline's
//! first mode and damping ratio, and the solver work and time per shift.
//!
//! `cargo run --release -p hmcvt-sim --example compliance [FILE.json] [REPEATS] [ONLY]`
//! (default `designs/hmcvt-compliant.json`, 5 repeats; `ONLY` such as
//! `F2(N)->F3(P)/rigid` runs just that shift and model, e.g. under
//! `valgrind --tool=callgrind --toggle-collect='hmcvt_sim::shift::simulate_with_solver*'`
//! to count instructions on a busy machine).

use hmcvt_sim::{
    OperatingCondition, Shift, Transmission, simulate, steady_state, synchronous_ratio,
};
use std::time::Instant;

/// Inertia reflected to the output shaft by the steady motion of `range`
/// (`2·E_kin/ω_o²` over the bodies other than `skip`, engine included).
fn reflected(t: &Transmission, range: &str, e: f64, skip: &str) -> f64 {
    let c = OperatingCondition::shift_study();
    let s = steady_state(t, range, e, &c).expect("steady state");
    let out = t
        .bodies
        .iter()
        .position(|b| b.name == t.shafts.output)
        .expect("output");
    let wo = s.speeds_rad_s[out];
    let mut j = 0.0;
    for (b, w) in t.bodies.iter().zip(&s.speeds_rad_s) {
        if b.name == skip {
            continue;
        }
        let mut jb = b.inertia_kg_m2;
        if b.name == t.engine.body {
            jb += t.engine.inertia_kg_m2;
        }
        j += jb * (w / wo).powi(2);
    }
    j
}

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

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let path = args
        .get(1)
        .map_or("designs/hmcvt-compliant.json", String::as_str);
    let repeats: usize = args.get(2).and_then(|r| r.parse().ok()).unwrap_or(5);
    let only = args.get(3);
    let json = std::fs::read_to_string(path).expect("read the transmission file");
    let compliant = Transmission::from_json(&json).expect("parse");
    let rigid = Transmission::reference();
    let c = OperatingCondition::shift_study();

    // The driveline mode in the to-ranges of the two shifts.
    if let Some(d) = compliant
        .compliances
        .iter()
        .find(|k| k.b.body == compliant.load.body || k.a.body == compliant.load.body)
    {
        let load = compliant.load.dynamometer_inertia_kg_m2
            + compliant.load.vehicle.as_ref().map_or(0.0, |v| {
                v.mass_kg
                    * (compliant.load.final_drive.wheel_radius_m
                        / compliant.load.final_drive.axle_ratio)
                        .powi(2)
            });
        let wheels = compliant
            .bodies
            .iter()
            .find(|b| b.name == compliant.load.body)
            .map_or(0.0, |b| b.inertia_kg_m2);
        let j2 = load + wheels;
        let (k, dmp) = (d.stiffness_nm_per_rad, d.damping_nm_s_per_rad);
        let two_pi = 2.0 * std::f64::consts::PI;
        println!(
            "driveline {}: k = {k} N·m/rad, d = {dmp} N·m·s/rad, vehicle side J2 = {j2:.3} kg·m²",
            d.name
        );
        println!(
            "  against a held transmission: f = {:.2} Hz, ζ = {:.3}",
            (k / j2).sqrt() / two_pi,
            dmp / (2.0 * (k * j2).sqrt())
        );
        for (from, to) in [("F2(N)", "F3(P)"), ("F(H)", "F1(P)")] {
            let e = synchronous_ratio(&compliant, from, to, &c).expect("synchronous e");
            let j1 = reflected(&compliant, to, e, &compliant.load.body);
            let jr = j1 * j2 / (j1 + j2);
            println!(
                "  in {to} (engine and gearbox reflected, J1 = {j1:.3} kg·m²): f = {:.2} Hz, ζ = {:.3}",
                (k / jr).sqrt() / two_pi,
                dmp / (2.0 * (k * jr).sqrt())
            );
        }
    }

    println!("shift           model      steps  rejected  rhs evals  phases  ms/shift");
    for (name, shift) in shifts() {
        for (label, t) in [("rigid", &rigid), ("compliant", &compliant)] {
            if only.is_some_and(|o| *o != format!("{name}/{label}")) {
                continue;
            }
            let o = simulate(t, &shift).expect("the shift runs");
            let start = Instant::now();
            for _ in 0..repeats {
                simulate(t, &shift).expect("the shift runs");
            }
            let ms = start.elapsed().as_secs_f64() * 1e3 / repeats as f64;
            println!(
                "{name:15} {label:9} {:7} {:9} {:10} {:7} {ms:9.1}",
                o.stats.steps, o.stats.rejected, o.stats.rhs_evals, o.stats.phases
            );
            let i = &o.indices;
            println!(
                "    I {:.2} %  II {:.2}  III {:.1} m/s³  IV {:.2} m/s³  energy residual {:.1e}",
                i.speed_drop_percent,
                i.load_coefficient,
                i.hm_impact_m_s3,
                i.output_impact_m_s3,
                o.energy.relative_residual()
            );
        }
    }
}
