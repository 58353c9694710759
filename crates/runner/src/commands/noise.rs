//! Noise conditions: the drawn values of noise factors
//! ([`crate::input::noise`]) as the parameters of a simulation — an
//! operating condition and factors on the clutches' friction and actuator
//! rates and on the bodies' inertias. Shared by sweeps (their outer
//! replicates) and designs with `noise` (`hmcvt run`).

use hmcvt_sim::{OperatingCondition, Transmission};

use crate::commands::sweep::rng::SplitMix64;
use crate::input::design::DesignNoise;
use crate::input::noise::{Noise, Parameter};

/// `draws[replicate][factor]`: the noise values of every replicate, the
/// same bits on every platform (one stream per replicate and factor).
pub fn draws(n: &Noise) -> Vec<Vec<f64>> {
    (0..n.replicates)
        .map(|r| {
            n.factors
                .iter()
                .enumerate()
                .map(|(f, nf)| SplitMix64::stream(n.seed, r, f).draw(&nf.distribution))
                .collect()
        })
        .collect()
}

/// The parameters of one (condition, replicate).
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// Operating condition.
    pub operating: OperatingCondition,
    /// κ factor per clutch, transmission order.
    pub kappa: Vec<f64>,
    /// μ factor per clutch, transmission order.
    pub mu: Vec<f64>,
    /// Inertia factor per body, transmission order.
    pub inertia: Vec<f64>,
}

impl Point {
    /// The point of `operating` on `t` with every factor 1.
    pub fn new(operating: OperatingCondition, t: &Transmission) -> Self {
        Point {
            operating,
            kappa: vec![1.0; t.clutches.len()],
            mu: vec![1.0; t.clutches.len()],
            inertia: vec![1.0; t.bodies.len()],
        }
    }

    /// The points of a noise block's replicates around `operating` on `t`:
    /// a condition value is offset by its draw, a scale multiplied by it.
    pub fn noise_points(n: &Noise, operating: OperatingCondition, t: &Transmission) -> Vec<Self> {
        draws(n)
            .iter()
            .map(|row| {
                let mut p = Self::new(operating, t);
                for (f, &v) in n.factors.iter().zip(row) {
                    p.set(t, f.parameter, &f.clutches, &f.bodies, v, true);
                }
                p
            })
            .collect()
    }

    /// The conditions of a design's noise around `operating` on `t`, each
    /// with its values (a draw or a level per factor): drawn noise as
    /// [`Point::noise_points`], an outer array row by row.
    pub fn design_points(
        n: &DesignNoise,
        operating: OperatingCondition,
        t: &Transmission,
    ) -> anyhow::Result<Vec<(Vec<f64>, Self)>> {
        match n {
            DesignNoise::Drawn(n) => Ok(draws(n)
                .into_iter()
                .zip(Self::noise_points(n, operating, t))
                .collect()),
            DesignNoise::Outer(o) => {
                let array = crate::input::array::named(&o.array)
                    .map_err(|e| anyhow::anyhow!("noise.array: {e}"))?;
                Ok(array
                    .rows()
                    .map(|row| {
                        let values: Vec<f64> = o
                            .factors
                            .iter()
                            .zip(row)
                            .map(|(f, &l)| f.levels[usize::from(l)])
                            .collect();
                        let mut p = Self::new(operating, t);
                        for (f, &v) in o.factors.iter().zip(&values) {
                            p.set(t, f.parameter, &f.clutches, &f.bodies, v, true);
                        }
                        (values, p)
                    })
                    .collect())
            }
        }
    }

    /// Sets `param` to `v` (or offsets it by `v` when `offset`; a scale is
    /// always multiplied) for the named `clutches` or `bodies` of `t` (all
    /// when none is named).
    pub fn set(
        &mut self,
        t: &Transmission,
        param: Parameter,
        clutches: &[String],
        bodies: &[String],
        v: f64,
        offset: bool,
    ) {
        let set = |x: &mut f64| {
            if offset { *x += v } else { *x = v }
        };
        let o = &mut self.operating;
        match param {
            Parameter::EngineSpeedRpm => set(&mut o.engine_speed_rpm),
            Parameter::LoadTorqueNm => set(&mut o.load_torque_nm),
            Parameter::MainPressureBar => set(&mut o.main_pressure_bar),
            Parameter::SpeedValveFlowLMin => set(&mut o.speed_valve_flow_l_min),
            Parameter::KappaScale | Parameter::MuScale => {
                let target = if param == Parameter::KappaScale {
                    &mut self.kappa
                } else {
                    &mut self.mu
                };
                for (i, c) in t.clutches.iter().enumerate() {
                    if clutches.is_empty() || clutches.contains(&c.name) {
                        target[i] *= v;
                    }
                }
            }
            Parameter::InertiaScale => {
                for (i, b) in t.bodies.iter().enumerate() {
                    if bodies.is_empty() || bodies.contains(&b.name) {
                        self.inertia[i] *= v;
                    }
                }
            }
        }
    }

    /// The transmission with this point's factors applied. A clutch whose κ
    /// or μ changes gets its own copy of its actuator or lining (others may
    /// share them): `κ_on = Q / compliance` rises by the factor, as does the
    /// release rate κ_off; both friction coefficients scale by μ's factor.
    pub fn apply(&self, base: &Transmission) -> Transmission {
        let mut t = base.clone();
        for (i, c) in t.clutches.iter_mut().enumerate() {
            if self.mu[i] != 1.0
                && let Some(m) = base.friction_materials.get(&c.material)
            {
                let mut m = m.clone();
                m.static_coefficient *= self.mu[i];
                for k in &mut m.kinetic.coefficient {
                    *k *= self.mu[i];
                }
                let name = format!("{}@{}", c.material, c.name);
                t.friction_materials.insert(name.clone(), m);
                c.material = name;
            }
            if self.kappa[i] != 1.0
                && let Some(a) = base.actuators.get(&c.actuator)
            {
                let mut a = a.clone();
                a.compliance_l_per_bar /= self.kappa[i];
                a.release_rate_bar_s *= self.kappa[i];
                let name = format!("{}@{}", c.actuator, c.name);
                t.actuators.insert(name.clone(), a);
                c.actuator = name;
            }
        }
        for (b, f) in t.bodies.iter_mut().zip(&self.inertia) {
            b.inertia_kg_m2 *= f;
        }
        t
    }
}
