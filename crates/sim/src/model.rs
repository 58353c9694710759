//! A checked transmission in SI units, with names resolved to indices.

use crate::clutch::ClutchModel;
use crate::compliance::ComplianceModel;
use crate::engine::EngineModel;
use crate::error::{Result, SimError, check};
use crate::hydrostatic::HydroModel;
use crate::load::LoadModel;
use crate::pressure::ActuatorModel;
use crate::ratio;
use crate::transmission::{ClutchGroup, Side, Transmission};
use std::collections::BTreeSet;

/// A permanent velocity constraint `Σ c_j·ω_j = 0`, sparse.
#[derive(Debug, Clone, PartialEq)]
pub struct Coupling {
    /// What it is (gear pair or planetary set name).
    pub name: String,
    /// `(body, coefficient)`.
    pub terms: Vec<(usize, f64)>,
}

/// A compiled sleeve: rigid when engaged.
#[derive(Debug, Clone, PartialEq)]
pub struct SleeveModel {
    /// Name.
    pub name: String,
    /// Side A body and `1/ratio`.
    pub a: (usize, f64),
    /// Side B body and `1/ratio`.
    pub b: (usize, f64),
}

/// A range: engaged friction clutches and sleeves as bit masks.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RangeModel {
    /// Name.
    pub name: String,
    /// Bit `i` set: clutch `i` engaged.
    pub clutches: u64,
    /// Bit `i` set: sleeve `i` engaged.
    pub sleeves: u64,
}

/// Where the output torque (index II) is measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Transducer {
    /// Between the output body and the load rigidly fixed to it
    /// (`load.body == shafts.output`): `T_o = d·T_load + J_load·dω_o/dt`.
    Load,
    /// In the compliance joining the output body to the load body: the
    /// torque the output body delivers into it.
    Compliance(usize),
    /// Any other layout (the load body rigidly geared to the output, or
    /// several elements between them): the torque delivered into the load
    /// body, `d·T_load + J_body·dω_load/dt` with the load body's whole
    /// inertia.
    LoadBody,
}

/// The whole model.
#[derive(Debug, Clone)]
pub struct Model {
    /// Body names.
    pub body_names: Vec<String>,
    /// Inertia per body incl. engine and load, kg·m².
    pub inertia: Vec<f64>,
    /// Permanent couplings.
    pub couplings: Vec<Coupling>,
    /// Friction clutches.
    pub clutches: Vec<ClutchModel>,
    /// Sleeves.
    pub sleeves: Vec<SleeveModel>,
    /// Torsional compliances (force elements; each adds a twist state).
    pub compliances: Vec<ComplianceModel>,
    /// Where the output torque is measured.
    pub transducer: Transducer,
    /// Hydrostatic unit.
    pub hydro: HydroModel,
    /// Engine.
    pub engine: EngineModel,
    /// Load.
    pub load: LoadModel,
    /// Input, HM output and output body.
    pub input: usize,
    /// HM power output shaft.
    pub hm_output: usize,
    /// Output shaft.
    pub output: usize,
    /// Ranges.
    pub ranges: Vec<RangeModel>,
    /// Clutch groups (clutch indices).
    pub groups: Vec<(ClutchGroup, Vec<usize>)>,
}

impl Model {
    /// Checks `t` and compiles it.
    pub fn new(t: &Transmission) -> Result<Self> {
        crate::domain::check_transmission(t)?;
        let mut names = BTreeSet::new();
        let mut inertia = Vec::new();
        for b in &t.bodies {
            if !names.insert(b.name.as_str()) {
                return Err(SimError::Duplicate {
                    kind: "body",
                    name: b.name.clone(),
                });
            }
            inertia.push(check(
                || format!("body {}: inertia_kg_m2", b.name),
                b.inertia_kg_m2,
                |v| v > 0.0,
                "an inertia must be > 0",
            )?);
        }
        if let Some(span) = t.measurement.as_ref().and_then(|m| m.impact_span_s) {
            check(
                || "measurement: impact_span_s".to_string(),
                span,
                |v| (1e-3..=1.0).contains(&v),
                "an impact span must be within 0.001–1 s",
            )?;
        }
        if inertia.len() > crate::system::MAX_BODIES {
            return Err(SimError::OutOfRange {
                what: "number of bodies".into(),
                value: inertia.len() as f64,
                why: format!("at most {}", crate::system::MAX_BODIES),
            });
        }
        for (k, v) in &t.gear_ratios {
            check(
                || format!("gear ratio {k}"),
                *v,
                |v| v != 0.0,
                "must not be 0",
            )?;
        }
        let body_names: Vec<String> = t.bodies.iter().map(|b| b.name.clone()).collect();
        let body = |name: &str, ctx: &str| -> Result<usize> {
            body_names
                .iter()
                .position(|n| n == name)
                .ok_or_else(|| SimError::Unknown {
                    kind: "body",
                    name: name.to_string(),
                    context: format!(" in {ctx}"),
                })
        };
        let side = |s: &Side, ctx: &str| -> Result<(usize, f64)> {
            let i = body(&s.body, ctx)?;
            let r = ratio::eval(&s.ratio, &t.gear_ratios, ctx)?;
            Ok((i, 1.0 / r))
        };

        let mut couplings = Vec::new();
        for g in &t.gear_pairs {
            let ctx = format!("gear pair {}", g.name);
            let a = body(&g.a, &ctx)?;
            let b = body(&g.b, &ctx)?;
            if a == b {
                return Err(SimError::InconsistentCouplings(format!(
                    "{ctx} meshes {} with itself",
                    g.a
                )));
            }
            let r = ratio::eval(&g.ratio, &t.gear_ratios, &ctx)?;
            couplings.push(Coupling {
                name: g.name.clone(),
                terms: vec![(a, 1.0), (b, -r)],
            });
        }
        for p in &t.planetary_sets {
            let ctx = format!("planetary set {}", p.name);
            let (s, r, c) = (
                body(&p.sun, &ctx)?,
                body(&p.ring, &ctx)?,
                body(&p.carrier, &ctx)?,
            );
            if s == r || r == c || s == c {
                return Err(SimError::InconsistentCouplings(format!(
                    "{ctx}: sun, ring and carrier must be three bodies"
                )));
            }
            if p.sun_teeth == 0 || p.ring_teeth <= p.sun_teeth {
                return Err(SimError::OutOfRange {
                    what: format!("{ctx}: ring_teeth"),
                    value: f64::from(p.ring_teeth),
                    why: format!("must exceed sun_teeth = {} > 0", p.sun_teeth),
                });
            }
            let k = f64::from(p.ring_teeth) / f64::from(p.sun_teeth);
            couplings.push(Coupling {
                name: p.name.clone(),
                terms: vec![(s, 1.0), (r, k), (c, -(k + 1.0))],
            });
        }

        let mut clutch_names = BTreeSet::new();
        let mut clutches = Vec::new();
        for c in &t.clutches {
            if !clutch_names.insert(c.name.as_str()) {
                return Err(SimError::Duplicate {
                    kind: "clutch",
                    name: c.name.clone(),
                });
            }
            let ctx = format!("clutch {}", c.name);
            let a = side(&c.a, &ctx)?;
            let b = side(&c.b, &ctx)?;
            if a.0 == b.0 {
                return Err(SimError::InconsistentCouplings(format!(
                    "{ctx} joins body {} to itself",
                    c.a.body
                )));
            }
            let mat = t
                .friction_materials
                .get(&c.material)
                .ok_or_else(|| SimError::Unknown {
                    kind: "friction material",
                    name: c.material.clone(),
                    context: format!(" in {ctx}"),
                })?;
            let act = t
                .actuators
                .get(&c.actuator)
                .ok_or_else(|| SimError::Unknown {
                    kind: "actuator",
                    name: c.actuator.clone(),
                    context: format!(" in {ctx}"),
                })?;
            let act = ActuatorModel::compile(&c.actuator, act)?;
            clutches.push(ClutchModel::compile(c, a, b, mat, act)?);
        }
        if clutches.len() > 64 {
            return Err(SimError::OutOfRange {
                what: "number of clutches".into(),
                value: clutches.len() as f64,
                why: "at most 64".into(),
            });
        }
        let mut sleeves = Vec::new();
        for s in &t.sleeves {
            if !clutch_names.insert(s.name.as_str()) {
                return Err(SimError::Duplicate {
                    kind: "clutch or sleeve",
                    name: s.name.clone(),
                });
            }
            let ctx = format!("sleeve {}", s.name);
            sleeves.push(SleeveModel {
                name: s.name.clone(),
                a: side(&s.a, &ctx)?,
                b: side(&s.b, &ctx)?,
            });
        }

        let mut compliances: Vec<ComplianceModel> = Vec::new();
        for c in &t.compliances {
            if compliances.iter().any(|x| x.name == c.name) {
                return Err(SimError::Duplicate {
                    kind: "compliance",
                    name: c.name.clone(),
                });
            }
            let ctx = format!("compliance {}", c.name);
            compliances.push(ComplianceModel::compile(
                c,
                side(&c.a, &ctx)?,
                side(&c.b, &ctx)?,
            )?);
        }

        let h = &t.hydrostatic_unit;
        let pump = body(&h.pump, "hydrostatic_unit.pump")?;
        let motor = body(&h.motor, "hydrostatic_unit.motor")?;
        let hydro = HydroModel::compile(h, pump, motor)?;
        let engine = EngineModel::compile(&t.engine, body(&t.engine.body, "engine")?)?;
        let load = LoadModel::compile(&t.load, body(&t.load.body, "load")?)?;
        inertia[engine.body] += engine.inertia;
        inertia[load.body] += load.inertia;

        let mut ranges = Vec::new();
        for r in &t.ranges {
            if ranges.iter().any(|x: &RangeModel| x.name == r.name) {
                return Err(SimError::Duplicate {
                    kind: "range",
                    name: r.name.clone(),
                });
            }
            let (mut cm, mut sm) = (0u64, 0u64);
            for e in &r.engaged {
                if let Some(i) = clutches.iter().position(|c| &c.name == e) {
                    cm |= 1 << i;
                } else if let Some(i) = sleeves.iter().position(|s| &s.name == e) {
                    sm |= 1 << i;
                } else {
                    return Err(SimError::Unknown {
                        kind: "clutch",
                        name: e.clone(),
                        context: format!(" in range {}", r.name),
                    });
                }
            }
            ranges.push(RangeModel {
                name: r.name.clone(),
                clutches: cm,
                sleeves: sm,
            });
        }
        let mut groups = Vec::new();
        for g in &t.clutch_groups {
            let mut idx = Vec::new();
            for c in &g.clutches {
                idx.push(clutches.iter().position(|x| &x.name == c).ok_or_else(|| {
                    SimError::Unknown {
                        kind: "clutch",
                        name: c.clone(),
                        context: format!(" in clutch group {}", g.name),
                    }
                })?);
            }
            groups.push((g.clone(), idx));
        }

        let output = body(&t.shafts.output, "shafts.output")?;
        let transducer = if load.body == output {
            Transducer::Load
        } else {
            compliances
                .iter()
                .position(|c| {
                    (c.a.0 == output && c.b.0 == load.body)
                        || (c.b.0 == output && c.a.0 == load.body)
                })
                .map_or(Transducer::LoadBody, Transducer::Compliance)
        };
        let model = Self {
            input: body(&t.shafts.input, "shafts.input")?,
            hm_output: body(&t.shafts.hm_output, "shafts.hm_output")?,
            output,
            compliances,
            transducer,
            body_names,
            inertia,
            couplings,
            clutches,
            sleeves,
            hydro,
            engine,
            load,
            ranges,
            groups,
        };
        crate::mode::check_couplings(&model)?;
        Ok(model)
    }

    /// Number of bodies.
    pub fn n_bodies(&self) -> usize {
        self.inertia.len()
    }

    /// Index of the range called `name`.
    pub fn range(&self, name: &str) -> Result<usize> {
        self.ranges
            .iter()
            .position(|r| r.name == name)
            .ok_or_else(|| SimError::Unknown {
                kind: "range",
                name: name.to_string(),
                context: String::new(),
            })
    }

    /// Index of the clutch called `name`.
    pub fn clutch(&self, name: &str, ctx: &str) -> Result<usize> {
        self.clutches
            .iter()
            .position(|c| c.name == name)
            .ok_or_else(|| SimError::Unknown {
                kind: "clutch",
                name: name.to_string(),
                context: ctx.to_string(),
            })
    }

    /// Number of compliances (twist states).
    pub fn n_compliances(&self) -> usize {
        self.compliances.len()
    }

    /// Energy stored in the compliances at twists `phi`, J.
    pub fn spring_energy(&self, phi: &[f64]) -> f64 {
        self.compliances
            .iter()
            .zip(phi)
            .map(|(c, p)| c.stored_energy(*p))
            .sum()
    }

    /// Kinetic energy `½·ωᵀJω`, J.
    pub fn kinetic_energy(&self, w: &[f64]) -> f64 {
        0.5 * self
            .inertia
            .iter()
            .zip(w)
            .map(|(j, w)| j * w * w)
            .sum::<f64>()
    }
}
