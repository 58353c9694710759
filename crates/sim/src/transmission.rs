//! The transmission as data: bodies, permanent couplings, clutches, the
//! hydrostatic unit, the engine, the load and the ranges.
//!
//! This is the serde description an engineer writes (units in the field
//! names, engineering units: r/min, bar, litres, cm³). [`crate::model::Model`]
//! checks it and compiles it to SI numbers.
//!
//! Ratios are *speed* ratios written as expressions over the named
//! [`Transmission::gear_ratios`] (`"i7*i8*i9"`, `"1/i6"`, `"1"`): a gear pair
//! `{a, b, ratio}` means `ω_a = ratio · ω_b`; a clutch side `{body, ratio}`
//! means `ω_body = ratio · ω_member`, where the member is the clutch half on
//! that side (so the clutch's own torque and slip speed are those of where
//! it physically sits). A ratio is negative when the gearing reverses the
//! direction of rotation.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// A whole transmission with its engine and load.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Transmission {
    /// Name of the layout.
    pub name: String,
    /// Free text: where the numbers come from.
    #[serde(default)]
    pub description: String,
    /// Named speed ratios (`i1`, `i2`, ...), signed, dimensionless.
    pub gear_ratios: BTreeMap<String, f64>,
    /// Rigid rotating bodies (shafts with everything fixed to them).
    pub bodies: Vec<Body>,
    /// Permanent gear meshes between two bodies.
    #[serde(default)]
    pub gear_pairs: Vec<GearPair>,
    /// Simple planetary gear sets.
    #[serde(default)]
    pub planetary_sets: Vec<PlanetarySet>,
    /// Friction materials, by name.
    pub friction_materials: BTreeMap<String, FrictionMaterial>,
    /// Clutch pressure control modules (eq. 10), by name.
    pub actuators: BTreeMap<String, Actuator>,
    /// Wet multi-plate friction clutches.
    pub clutches: Vec<Clutch>,
    /// Dog-clutch engagement sleeves (never slip; changed only in neutral).
    #[serde(default)]
    pub sleeves: Vec<Sleeve>,
    /// Elastic couplings (torsional spring and damper in parallel) between
    /// two bodies; none in a rigid drivetrain.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub compliances: Vec<Compliance>,
    /// The pump-controlled motor.
    pub hydrostatic_unit: HydrostaticUnit,
    /// The engine and its governor.
    pub engine: Engine,
    /// The load at the output shaft.
    pub load: Load,
    /// Which bodies the shift-quality indices look at.
    pub shafts: MeasuredShafts,
    /// The ranges: each a set of engaged clutches and sleeves.
    pub ranges: Vec<Range>,
    /// The study's clutch groups (for its 37 clutch conditions).
    #[serde(default)]
    pub clutch_groups: Vec<ClutchGroup>,
    /// How the indices are measured on this transmission, where it differs
    /// from the simulator's defaults (a calibrated model carries the
    /// definition it was fitted with).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub measurement: Option<Measurement>,
    /// Where the values come from when a calibration wrote this file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub provenance: Option<Provenance>,
}

/// The measuring definitions that go with a transmission (see
/// [`crate::indices`]); each one left out keeps the simulator's default.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Measurement {
    /// Span h of the impact (jerk) difference, s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub impact_span_s: Option<f64>,
}

/// What a calibration (`hmcvt calibrate`) did to a transmission.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Provenance {
    /// The calibration file, as named on the command line.
    pub calibration: String,
    /// FNV-1a hash (hex) of the calibration file's bytes.
    pub calibration_hash: String,
    /// The base transmission's name.
    pub base: String,
    /// Loss of the base and of this transmission on the calibration's targets.
    pub loss_before: f64,
    /// Loss after calibration.
    pub loss_after: f64,
    /// Objective evaluations the optimizer made.
    pub evaluations: usize,
    /// Every identified parameter: its path, the base value and this file's.
    pub parameters: Vec<ProvenanceParameter>,
}

/// One identified parameter of a [`Provenance`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProvenanceParameter {
    /// Path into the transmission (`load.vehicle.mass_kg`).
    pub path: String,
    /// The base transmission's value (the first one for a `[*]` path; 1
    /// for a `scale` parameter; `None` where the base has no such key and
    /// the simulator's default applied).
    pub before: Option<f64>,
    /// The calibrated value (for `scale` parameters: the factor).
    pub after: f64,
}

/// A rigid rotating body.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Body {
    /// Name (`input`, `sun`, ...).
    pub name: String,
    /// Moment of inertia about its axis, kg·m², everything rigidly fixed to
    /// it included (gears, clutch halves).
    pub inertia_kg_m2: f64,
    /// Free text.
    #[serde(default)]
    pub note: String,
}

/// A permanent gear mesh: `ω_a = ratio · ω_b`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GearPair {
    /// Name.
    pub name: String,
    /// Driving-side body.
    pub a: String,
    /// Driven-side body.
    pub b: String,
    /// Speed ratio `ω_a / ω_b`, an expression over the named gear ratios.
    pub ratio: String,
}

/// A simple planetary set: `ω_s + k·ω_r − (k+1)·ω_c = 0`, `k` = ring teeth /
/// sun teeth; torques `T_s : T_r : T_c = 1 : k : −(k+1)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanetarySet {
    /// Name.
    pub name: String,
    /// Sun body.
    pub sun: String,
    /// Ring body.
    pub ring: String,
    /// Carrier body.
    pub carrier: String,
    /// Sun teeth.
    pub sun_teeth: u32,
    /// Ring teeth.
    pub ring_teeth: u32,
}

/// One side of a clutch or sleeve: `ω_body = ratio · ω_member`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Side {
    /// The body this half is geared to.
    pub body: String,
    /// Speed ratio body / clutch half; `"1"` when the half sits on the body.
    #[serde(default = "one")]
    pub ratio: String,
}

fn one() -> String {
    "1".to_string()
}

/// Friction coefficient of a clutch lining.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionMaterial {
    /// Static coefficient: the capacity of a locked clutch.
    pub static_coefficient: f64,
    /// Kinetic coefficient against slip speed (monotone cubic interpolation,
    /// constant beyond the ends).
    pub kinetic: FrictionTable,
}

/// μ(|Δω|).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionTable {
    /// Slip speeds, rad/s, increasing, starting at 0.
    pub slip_speed_rad_s: Vec<f64>,
    /// Kinetic friction coefficients at those slip speeds.
    pub coefficient: Vec<f64>,
}

/// A clutch pressure control module (paper eq. 10) with a fill phase.
///
/// After the command is delayed by `delay_s`, an engage command first fills
/// an empty clutch (`fill_volume_l` at the speed-valve flow, no pressure),
/// then raises the pressure at `κ_on = Q_valve / compliance` up to the main
/// circuit pressure; a release command lowers it at `κ_off` to zero. The
/// clutch clamps with `p − kiss_pressure_bar` (the return spring's share).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Actuator {
    /// TCU, bus and valve delay τ, s.
    pub delay_s: f64,
    /// Oil needed to stroke the piston from released to kiss point, L.
    pub fill_volume_l: f64,
    /// Hydraulic compliance of the piston chamber past the kiss point, L/bar.
    pub compliance_l_per_bar: f64,
    /// Pressure fall rate κ_off, bar/s.
    pub release_rate_bar_s: f64,
    /// Return-spring pressure: no clamping force below it, bar.
    pub kiss_pressure_bar: f64,
}

/// A wet multi-plate clutch between two bodies.
///
/// Slipping torque `T = (2/3)·π·(R1³ − R2³)·Z·μ(Δω)·p·sign(Δω)` with the
/// clamping pressure `p`; locked it carries its constraint torque up to the
/// static capacity. An open clutch drags with `drag_nm_s_per_rad · Δω`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Clutch {
    /// Name (`C1`, ...).
    pub name: String,
    /// Side A.
    pub a: Side,
    /// Side B; slip `Δω = ω_A,member − ω_B,member`.
    pub b: Side,
    /// Outer friction radius R1, m.
    pub outer_radius_m: f64,
    /// Inner friction radius R2, m.
    pub inner_radius_m: f64,
    /// Number of friction surfaces Z.
    pub friction_surfaces: u32,
    /// Key into [`Transmission::friction_materials`].
    pub material: String,
    /// Key into [`Transmission::actuators`].
    pub actuator: String,
    /// Viscous drag of the open (or slipping) pack, N·m·s/rad.
    pub drag_nm_s_per_rad: f64,
}

/// A dog-clutch sleeve: when engaged it is a rigid joint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sleeve {
    /// Name (`S1`, `S2`).
    pub name: String,
    /// Side A.
    pub a: Side,
    /// Side B.
    pub b: Side,
}

/// A torsional spring–damper between two members (Modelica / SimulationX
/// `SpringDamper`): twist `φ` of member A relative to member B,
/// `dφ/dt = ω_A,member − ω_B,member`, torque `T = k·φ + d·dφ/dt` acting `−T`
/// on member A and `+T` on member B (see `compliance.rs`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Compliance {
    /// Name (`driveline`, ...).
    pub name: String,
    /// Side A (`ω_body = ratio · ω_member`, as for clutches).
    pub a: Side,
    /// Side B.
    pub b: Side,
    /// Torsional stiffness k between the members, N·m/rad (> 0).
    pub stiffness_nm_per_rad: f64,
    /// Viscous damping d between the members, N·m·s/rad (≥ 0).
    pub damping_nm_s_per_rad: f64,
    /// Free text: where the numbers come from.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub note: String,
}

/// The pump-controlled motor: `(V/βe)·dΔp/dt = e·D·ω_P − D·ω_M − C_l·Δp`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HydrostaticUnit {
    /// Pump body.
    pub pump: String,
    /// Motor body.
    pub motor: String,
    /// Motor displacement = pump's largest displacement D, cm³/rev.
    pub displacement_cm3_per_rev: f64,
    /// Largest |e| the pump reaches.
    pub max_displacement_ratio: f64,
    /// Compressed oil volume of the loop V, L.
    pub loop_volume_l: f64,
    /// Effective bulk modulus βe (oil, hoses, entrained air), bar.
    pub bulk_modulus_bar: f64,
    /// Leakage coefficient C_l (pump + motor, laminar), L/min per bar.
    pub leakage_l_per_min_per_bar: f64,
    /// Time constant of the swash-plate closed loop (first order, no
    /// overshoot), s.
    pub displacement_lag_s: f64,
}

/// A speed-dependent torque limit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TorqueCurve {
    /// Engine speeds, r/min, increasing.
    pub speed_rpm: Vec<f64>,
    /// Torques at those speeds, N·m.
    pub torque_nm: Vec<f64>,
}

/// The engine: inertia, isochronous PI governor, torque curves.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Engine {
    /// The body the crankshaft drives (through a rigid universal joint).
    pub body: String,
    /// Crankshaft, flywheel and damper, kg·m² (added to the body).
    pub inertia_kg_m2: f64,
    /// Governor gain on the speed error, N·m per rad/s.
    pub governor_proportional_nm_s_per_rad: f64,
    /// Governor integral gain, N·m per rad of accumulated speed error.
    pub governor_integral_nm_per_rad: f64,
    /// Full-load torque curve (upper limit).
    pub full_load: TorqueCurve,
    /// Motoring (zero-fuel friction) curve, negative torques (lower limit).
    pub motoring: TorqueCurve,
    /// Below this speed the engine counts as stalled, r/min.
    pub stall_speed_rpm: f64,
}

/// The load at the output.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Load {
    /// The body the load acts on.
    pub body: String,
    /// Dynamometer rotor and coupling inertia, kg·m² (added to the body;
    /// the torque transducer sits between body and rotor).
    pub dynamometer_inertia_kg_m2: f64,
    /// Final drive used to express output motion as ground motion.
    pub final_drive: FinalDrive,
    /// A tractor instead of (in addition to) the bench: its mass reflected
    /// as inertia and its rolling resistance as torque. `None` on the bench.
    #[serde(default)]
    pub vehicle: Option<Vehicle>,
}

/// Output shaft → wheels.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FinalDrive {
    /// Output shaft speed / wheel speed.
    pub axle_ratio: f64,
    /// Rolling radius of the driving wheels, m.
    pub wheel_radius_m: f64,
}

/// A tractor on level ground.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vehicle {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Rolling resistance coefficient f (force = f·m·g).
    pub rolling_resistance: f64,
}

/// The bodies the indices are computed on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeasuredShafts {
    /// Input shaft (engine side).
    pub input: String,
    /// Hydromechanical power output shaft.
    pub hm_output: String,
    /// Output shaft.
    pub output: String,
}

/// A range: what is engaged.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Range {
    /// Name as in the study's Table 1 (`F2(N)`, ...).
    pub name: String,
    /// Engaged clutches and sleeves.
    pub engaged: Vec<String>,
}

/// How the clutches of a group switch, for counting clutch conditions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GroupKind {
    /// All clutches switch together: disengaged, switching or engaged.
    Together,
    /// One of the clutches is engaged, or the group is switching.
    Selector,
    /// Engaged alone, with every other group disengaged.
    Exclusive,
}

/// One of the study's clutch groups.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClutchGroup {
    /// Name (`group 1`, ...).
    pub name: String,
    /// Its clutches.
    pub clutches: Vec<String>,
    /// How they switch.
    pub kind: GroupKind,
}
