//! The physical domain of a transmission and of an operating condition.
//!
//! The component checks ([`crate::model::Model::new`]) reject what the
//! equations cannot take (a zero inertia, an inner radius above the outer
//! one). The bounds here reject what they can take but what no tractor
//! HMCVT has: a 10⁹ cm³/rev motor, a friction coefficient of 10, a 10⁶ m
//! wheel. Such numbers do not fail; they make the solver crawl or give
//! indices that mean nothing (a speed drop of 400 %), so they are refused
//! at load time with the place and the allowed range. The bounds are wide
//! (one to three orders of magnitude around real machines) and listed in
//! docs/model.md ("Domain"); a value on a bound is allowed.

use crate::condition::OperatingCondition;
use crate::error::{Result, SimError};
use crate::transmission::{FrictionTable, TorqueCurve, Transmission};

/// One bound: a field's allowed closed interval and its unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bound {
    /// Smallest allowed value.
    pub min: f64,
    /// Largest allowed value.
    pub max: f64,
    /// Unit as docs/model.md writes it.
    pub unit: &'static str,
}

const fn b(min: f64, max: f64, unit: &'static str) -> Bound {
    Bound { min, max, unit }
}

/// Moment of inertia of a body, kg·m².
pub const INERTIA: Bound = b(1e-5, 1e3, "kg·m²");
/// Magnitude of a named gear ratio (speed ratio of one gearing).
pub const GEAR_RATIO: Bound = b(0.01, 100.0, "");
/// Teeth of a planetary sun or ring.
pub const TEETH: Bound = b(5.0, 500.0, "");
/// Static friction coefficient.
pub const MU_STATIC: Bound = b(0.01, 1.0, "");
/// Kinetic friction coefficient (every entry of the table).
pub const MU_KINETIC: Bound = b(0.005, 1.0, "");
/// Slip speed of a friction table entry, rad/s.
pub const SLIP_SPEED: Bound = b(0.0, 5e3, "rad/s");
/// Most the kinetic coefficient may fall over its table, relative to its
/// largest entry: a coefficient that falls with slip is negative damping
/// (stick-slip judder), a little is real (the reference falls 4 % above
/// 100 rad/s), a lot makes the solver chatter.
pub const MU_FALL: f64 = 0.2;
/// Clutch outer radius, m.
pub const CLUTCH_RADIUS: Bound = b(0.01, 1.0, "m");
/// Friction surfaces of a clutch.
pub const SURFACES: Bound = b(1.0, 32.0, "");
/// Viscous drag of an open clutch, N·m·s/rad.
pub const DRAG: Bound = b(0.0, 10.0, "N·m·s/rad");
/// Actuator delay, s.
pub const DELAY: Bound = b(0.0, 1.0, "s");
/// Actuator fill volume, L.
pub const FILL_VOLUME: Bound = b(0.0, 1.0, "L");
/// Actuator compliance, L/bar.
pub const COMPLIANCE: Bound = b(1e-6, 0.1, "L/bar");
/// Actuator release rate, bar/s.
pub const RELEASE_RATE: Bound = b(1.0, 1e5, "bar/s");
/// Actuator kiss pressure, bar.
pub const KISS: Bound = b(0.0, 50.0, "bar");
/// Hydrostatic displacement, cm³/rev.
pub const DISPLACEMENT: Bound = b(1.0, 1000.0, "cm³/rev");
/// Largest displacement ratio |e|.
pub const E_MAX: Bound = b(0.1, 1.5, "");
/// Loop volume, L.
pub const LOOP_VOLUME: Bound = b(0.01, 50.0, "L");
/// Effective bulk modulus, bar.
pub const BULK_MODULUS: Bound = b(100.0, 25_000.0, "bar");
/// Leakage coefficient, L/min per bar.
pub const LEAKAGE: Bound = b(0.0, 1.0, "L/min/bar");
/// Swash-plate time constant, s.
pub const LAG: Bound = b(1e-3, 5.0, "s");
/// Governor proportional gain, N·m·s/rad.
pub const KP: Bound = b(0.0, 1e4, "N·m·s/rad");
/// Governor integral gain, N·m/rad.
pub const KI: Bound = b(0.0, 1e5, "N·m/rad");
/// Engine speed of a curve point or the stall speed, r/min.
pub const ENGINE_RPM: Bound = b(0.0, 10_000.0, "r/min");
/// Engine torque of a curve point, N·m.
pub const ENGINE_TORQUE: Bound = b(-1e4, 1e4, "N·m");
/// Dynamometer inertia, kg·m².
pub const DYNO_INERTIA: Bound = b(0.0, 1e3, "kg·m²");
/// Magnitude of the axle ratio.
pub const AXLE_RATIO: Bound = b(1.0, 200.0, "");
/// Wheel radius, m.
pub const WHEEL_RADIUS: Bound = b(0.1, 3.0, "m");
/// Vehicle mass, kg.
pub const MASS: Bound = b(0.0, 1e5, "kg");
/// Rolling resistance coefficient.
pub const ROLLING: Bound = b(0.0, 0.5, "");
/// Engine set speed of a run, r/min.
pub const SET_SPEED: Bound = b(500.0, 3000.0, "r/min");
/// Load torque at the output of a run, N·m.
pub const LOAD_TORQUE: Bound = b(0.0, 1e4, "N·m");
/// Load torque of a run whose indices are used (designs, sweeps, `hmcvt
/// simulate`), N·m: the load coefficient γ = T_max/T̄ divides by it, so a
/// load near 0 makes γ infinite or 10³⁰².
pub const LOAD_TORQUE_FOR_INDICES: Bound = b(1.0, 1e4, "N·m");
/// Main pressure of a run, bar.
pub const MAIN_PRESSURE: Bound = b(1.0, 500.0, "bar");
/// Speed-valve flow of a run, L/min.
pub const VALVE_FLOW: Bound = b(0.01, 500.0, "L/min");

fn within(what: impl FnOnce() -> String, v: f64, bound: Bound) -> Result<()> {
    if v.is_finite() && v >= bound.min && v <= bound.max {
        return Ok(());
    }
    if !v.is_finite() {
        return Err(SimError::NonFinite { what: what() });
    }
    let unit = if bound.unit.is_empty() {
        String::new()
    } else {
        format!(" {}", bound.unit)
    };
    Err(SimError::OutOfRange {
        what: what(),
        value: v,
        why: format!(
            "outside the physical domain [{}, {}]{unit} (docs/model.md, Domain)",
            num(bound.min),
            num(bound.max)
        ),
    })
}

fn num(v: f64) -> String {
    if v != 0.0 && !(1e-3..1e5).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

fn magnitude(what: impl FnOnce() -> String, v: f64, bound: Bound) -> Result<()> {
    let w = what();
    within(|| w.clone(), v.abs(), bound).map_err(|e| match e {
        SimError::OutOfRange { why, .. } => SimError::OutOfRange {
            what: w,
            value: v,
            why: format!("its magnitude is {why}"),
        },
        e => e,
    })
}

fn friction_table(name: &str, t: &FrictionTable, mu_s: f64) -> Result<()> {
    for (i, &s) in t.slip_speed_rad_s.iter().enumerate() {
        within(
            || format!("friction material {name}: kinetic.slip_speed_rad_s[{i}]"),
            s,
            SLIP_SPEED,
        )?;
    }
    let mut top = 0.0f64;
    for (i, &m) in t.coefficient.iter().enumerate() {
        let what = || format!("friction material {name}: kinetic.coefficient[{i}]");
        within(what, m, MU_KINETIC)?;
        if m > mu_s {
            return Err(SimError::OutOfRange {
                what: what(),
                value: m,
                why: format!(
                    "above the static coefficient {mu_s} (a clutch must not slip more easily than it sticks)"
                ),
            });
        }
        top = top.max(m);
        if m < (1.0 - MU_FALL) * top {
            return Err(SimError::OutOfRange {
                what: what(),
                value: m,
                why: format!(
                    "the kinetic coefficient falls with slip from {top} by more than {} % (docs/model.md, Domain)",
                    MU_FALL * 100.0
                ),
            });
        }
    }
    Ok(())
}

fn curve(what: &str, c: &TorqueCurve) -> Result<()> {
    for (i, &s) in c.speed_rpm.iter().enumerate() {
        within(|| format!("{what}.speed_rpm[{i}]"), s, ENGINE_RPM)?;
    }
    for (i, &t) in c.torque_nm.iter().enumerate() {
        within(|| format!("{what}.torque_nm[{i}]"), t, ENGINE_TORQUE)?;
    }
    Ok(())
}

/// Checks every parameter of `t` against its physical domain.
pub fn check_transmission(t: &Transmission) -> Result<()> {
    for body in &t.bodies {
        within(
            || format!("body {}: inertia_kg_m2", body.name),
            body.inertia_kg_m2,
            INERTIA,
        )?;
    }
    for (k, &v) in &t.gear_ratios {
        magnitude(|| format!("gear ratio {k}"), v, GEAR_RATIO)?;
    }
    for p in &t.planetary_sets {
        let w = |f: &str| format!("planetary set {}: {f}", p.name);
        within(|| w("sun_teeth"), p.sun_teeth.into(), TEETH)?;
        within(|| w("ring_teeth"), p.ring_teeth.into(), TEETH)?;
    }
    for (name, m) in &t.friction_materials {
        within(
            || format!("friction material {name}: static_coefficient"),
            m.static_coefficient,
            MU_STATIC,
        )?;
        friction_table(name, &m.kinetic, m.static_coefficient)?;
    }
    for (name, a) in &t.actuators {
        let w = |f: &str| format!("actuator {name}: {f}");
        within(|| w("delay_s"), a.delay_s, DELAY)?;
        within(|| w("fill_volume_l"), a.fill_volume_l, FILL_VOLUME)?;
        within(
            || w("compliance_l_per_bar"),
            a.compliance_l_per_bar,
            COMPLIANCE,
        )?;
        within(
            || w("release_rate_bar_s"),
            a.release_rate_bar_s,
            RELEASE_RATE,
        )?;
        within(|| w("kiss_pressure_bar"), a.kiss_pressure_bar, KISS)?;
    }
    for c in &t.clutches {
        let w = |f: &str| format!("clutch {}: {f}", c.name);
        within(|| w("outer_radius_m"), c.outer_radius_m, CLUTCH_RADIUS)?;
        within(
            || w("friction_surfaces"),
            c.friction_surfaces.into(),
            SURFACES,
        )?;
        within(|| w("drag_nm_s_per_rad"), c.drag_nm_s_per_rad, DRAG)?;
    }
    let h = &t.hydrostatic_unit;
    let w = |f: &str| format!("hydrostatic_unit.{f}");
    within(
        || w("displacement_cm3_per_rev"),
        h.displacement_cm3_per_rev,
        DISPLACEMENT,
    )?;
    within(
        || w("max_displacement_ratio"),
        h.max_displacement_ratio,
        E_MAX,
    )?;
    within(|| w("loop_volume_l"), h.loop_volume_l, LOOP_VOLUME)?;
    within(|| w("bulk_modulus_bar"), h.bulk_modulus_bar, BULK_MODULUS)?;
    within(
        || w("leakage_l_per_min_per_bar"),
        h.leakage_l_per_min_per_bar,
        LEAKAGE,
    )?;
    within(|| w("displacement_lag_s"), h.displacement_lag_s, LAG)?;
    let e = &t.engine;
    within(
        || "engine.governor_proportional_nm_s_per_rad".into(),
        e.governor_proportional_nm_s_per_rad,
        KP,
    )?;
    within(
        || "engine.governor_integral_nm_per_rad".into(),
        e.governor_integral_nm_per_rad,
        KI,
    )?;
    within(
        || "engine.stall_speed_rpm".into(),
        e.stall_speed_rpm,
        ENGINE_RPM,
    )?;
    curve("engine.full_load", &e.full_load)?;
    curve("engine.motoring", &e.motoring)?;
    let l = &t.load;
    within(
        || "load.dynamometer_inertia_kg_m2".into(),
        l.dynamometer_inertia_kg_m2,
        DYNO_INERTIA,
    )?;
    magnitude(
        || "load.final_drive.axle_ratio".into(),
        l.final_drive.axle_ratio,
        AXLE_RATIO,
    )?;
    within(
        || "load.final_drive.wheel_radius_m".into(),
        l.final_drive.wheel_radius_m,
        WHEEL_RADIUS,
    )?;
    if let Some(v) = &l.vehicle {
        within(|| "load.vehicle.mass_kg".into(), v.mass_kg, MASS)?;
        within(
            || "load.vehicle.rolling_resistance".into(),
            v.rolling_resistance,
            ROLLING,
        )?;
    }
    Ok(())
}

/// Checks an operating condition against its physical domain.
pub fn check_condition(c: &OperatingCondition) -> Result<()> {
    within(|| "engine_speed_rpm".into(), c.engine_speed_rpm, SET_SPEED)?;
    within(|| "load_torque_nm".into(), c.load_torque_nm, LOAD_TORQUE)?;
    within(
        || "main_pressure_bar".into(),
        c.main_pressure_bar,
        MAIN_PRESSURE,
    )?;
    within(
        || "speed_valve_flow_l_min".into(),
        c.speed_valve_flow_l_min,
        VALVE_FLOW,
    )?;
    Ok(())
}

/// [`check_condition`] for a run whose indices are used: the load is at
/// least [`LOAD_TORQUE_FOR_INDICES`]`.min`.
pub fn check_condition_for_indices(c: &OperatingCondition) -> Result<()> {
    within(
        || "load_torque_nm".into(),
        c.load_torque_nm,
        LOAD_TORQUE_FOR_INDICES,
    )?;
    check_condition(c)
}

/// Command times of a shift, s: the study's clock, 0 to 10⁴ s.
pub const COMMAND_TIME: Bound = b(0.0, 1e4, "s");
/// Longest span from a shift's first to its last command, s.
pub const COMMAND_SPAN_S: f64 = 600.0;

/// Checks a shift's first and last command times: on the study's clock and
/// at most [`COMMAND_SPAN_S`] apart (a 10³⁰⁰ s schedule would otherwise be
/// integrated step by step).
pub fn check_schedule(first_s: f64, last_s: f64) -> Result<()> {
    within(|| "first command time".into(), first_s, COMMAND_TIME)?;
    within(|| "last command time".into(), last_s, COMMAND_TIME)?;
    if last_s - first_s > COMMAND_SPAN_S {
        return Err(SimError::InvalidShift(format!(
            "the commands span {} s (from {first_s} to {last_s} s), at most {COMMAND_SPAN_S} s",
            last_s - first_s
        )));
    }
    Ok(())
}

/// Checks the steady state a shift ends in. The output must deliver power
/// to the load, and turn the way the range's name says (the study's
/// convention: `F…` forward, the engine's way; `R…` reverse); otherwise
/// the signs of the gear ratios contradict the layout and the load
/// coefficient γ and the speed drop δ, which are relative to this state,
/// mean nothing. A gear ratio with a flipped sign shows here.
pub fn check_stable(range: &str, output_rad_s: f64, output_torque_nm: f64) -> Result<()> {
    let rpm = output_rad_s * 30.0 / std::f64::consts::PI;
    let fail = |why: String| {
        Err(SimError::NoSteadyState {
            range: range.to_string(),
            why: format!("{why}; the signs of the gear ratios contradict the layout"),
        })
    };
    // A load of 0 is allowed here (no torque, no power); a torque against
    // the motion is not.
    if !(output_rad_s * output_torque_nm >= 0.0 && output_rad_s.is_finite() && output_rad_s != 0.0)
    {
        return fail(format!(
            "the output does not drive the load (output {rpm:.1} r/min, torque {output_torque_nm:.1} N·m)"
        ));
    }
    let forward = match range.chars().next() {
        Some('F') => Some(true),
        Some('R') => Some(false),
        _ => None,
    };
    if forward.is_some_and(|f| f != (output_rad_s > 0.0)) {
        return fail(format!(
            "the output turns {} ({rpm:.1} r/min) in a {} range",
            if output_rad_s > 0.0 {
                "forward"
            } else {
                "backward"
            },
            if output_rad_s > 0.0 {
                "reverse"
            } else {
                "forward"
            }
        ));
    }
    Ok(())
}
