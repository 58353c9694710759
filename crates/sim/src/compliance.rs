//! Torsional compliance: a spring and a damper in parallel between two
//! members (Modelica / SimulationX `SpringDamper`).
//!
//! Sign convention: twist `φ` of member A relative to member B,
//! `dφ/dt = ω_A,member − ω_B,member` (member speeds as for clutches:
//! `ω_member = ω_body / ratio`), torque `T = k·φ + d·dφ/dt`; it acts `−T`
//! on member A and `+T` on member B, so on the bodies `−T/ratio_A` and
//! `+T/ratio_B`. A positive twist is wound up by A running ahead of B and
//! pulls A back. Power into the element `T·dφ/dt = d/dt(½kφ²) + d·(dφ/dt)²`:
//! the spring stores `½kφ²`, the damper dissipates `d·(dφ/dt)²`.
//!
//! A compliance is a force element, never a constraint: the bodies it joins
//! are separate degrees of freedom of every clutch mode, its torque is an
//! applied torque (seen by the capacity and lock-up tests like any other),
//! and a lock-up's momentum-keeping projection leaves its twist unchanged.
//! Only in a steady state (`steady.rs`) does it act as if rigid: there its
//! twist rate is zero and the torque it carries, `T = k·φ0`, is the
//! constraint torque of its rigid row.

use crate::error::{Result, SimError, check};
use crate::transmission::Compliance;

/// A compiled compliance, SI.
#[derive(Debug, Clone, PartialEq)]
pub struct ComplianceModel {
    /// Name.
    pub name: String,
    /// Body of side A and `1/ratio_A` (member speed per body speed).
    pub a: (usize, f64),
    /// Body of side B and `1/ratio_B`.
    pub b: (usize, f64),
    /// Stiffness k, N·m/rad.
    pub stiffness: f64,
    /// Damping d, N·m·s/rad.
    pub damping: f64,
}

impl ComplianceModel {
    /// Checks `c` with its resolved sides.
    pub fn compile(c: &Compliance, a: (usize, f64), b: (usize, f64)) -> Result<Self> {
        let what = |f: &'static str| move || format!("compliance {}: {f}", c.name);
        if a.0 == b.0 {
            return Err(SimError::InconsistentCouplings(format!(
                "compliance {} joins body {} to itself",
                c.name, c.a.body
            )));
        }
        let stiffness = check(
            what("stiffness_nm_per_rad"),
            c.stiffness_nm_per_rad,
            |v| v > 0.0,
            "must be > 0",
        )?;
        let damping = check(
            what("damping_nm_s_per_rad"),
            c.damping_nm_s_per_rad,
            |v| v >= 0.0,
            "must be >= 0",
        )?;
        Ok(Self {
            name: c.name.clone(),
            a,
            b,
            stiffness,
            damping,
        })
    }

    /// Twist rate `dφ/dt` of the members, rad/s.
    #[inline]
    pub fn twist_rate(&self, w: &[f64]) -> f64 {
        w[self.a.0] * self.a.1 - w[self.b.0] * self.b.1
    }

    /// Torque `T = k·φ + d·dφ/dt` at twist `phi` and body speeds `w`, N·m.
    #[inline]
    pub fn torque(&self, phi: f64, w: &[f64]) -> f64 {
        self.stiffness * phi + self.damping * self.twist_rate(w)
    }

    /// Adds the element torque `t`: `−t` on member A, `+t` on member B.
    #[inline]
    pub fn apply(&self, t: f64, tau: &mut [f64]) {
        tau[self.a.0] -= t * self.a.1;
        tau[self.b.0] += t * self.b.1;
    }

    /// Torque the element puts on `body`, N·m (0 if it is neither side).
    pub fn torque_on(&self, body: usize, t: f64) -> f64 {
        let mut on = 0.0;
        if self.a.0 == body {
            on -= t * self.a.1;
        }
        if self.b.0 == body {
            on += t * self.b.1;
        }
        on
    }

    /// The row `c` with `c·ω = dφ/dt`, dense over `n` bodies (its rigid
    /// constraint in a steady state).
    pub fn row(&self, n: usize) -> Vec<f64> {
        let mut r = vec![0.0; n];
        r[self.a.0] += self.a.1;
        r[self.b.0] -= self.b.1;
        r
    }

    /// Energy stored in the spring at twist `phi`, J.
    #[inline]
    pub fn stored_energy(&self, phi: f64) -> f64 {
        0.5 * self.stiffness * phi * phi
    }

    /// Power dissipated by the damper at body speeds `w`, W.
    #[inline]
    pub fn damping_power(&self, w: &[f64]) -> f64 {
        let r = self.twist_rate(w);
        self.damping * r * r
    }

    /// Twist that carries torque `t` at rest, rad.
    pub fn twist_for(&self, t: f64) -> f64 {
        t / self.stiffness
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::transmission::Side;

    fn spring(k: f64, d: f64) -> ComplianceModel {
        let c = Compliance {
            name: "s".into(),
            a: Side {
                body: "a".into(),
                ratio: "1".into(),
            },
            b: Side {
                body: "b".into(),
                ratio: "2".into(),
            },
            stiffness_nm_per_rad: k,
            damping_nm_s_per_rad: d,
            note: String::new(),
        };
        ComplianceModel::compile(&c, (0, 1.0), (1, 0.5)).unwrap()
    }

    #[test]
    fn torques_on_the_bodies_do_no_work_beyond_the_element_power() {
        // Power into the bodies = −T·dφ/dt (what the element takes out).
        let s = spring(1000.0, 3.0);
        let w = [10.0, 14.0];
        let t = s.torque(0.02, &w);
        let mut tau = [0.0; 2];
        s.apply(t, &mut tau);
        let power: f64 = tau.iter().zip(&w).map(|(t, w)| t * w).sum();
        assert!((power + t * s.twist_rate(&w)).abs() < 1e-12);
        assert_eq!(s.twist_rate(&w), 10.0 - 7.0);
        assert!((s.torque_on(1, t) - tau[1]).abs() < 1e-15);
    }

    #[test]
    fn a_wound_up_spring_pulls_a_back() {
        let s = spring(1000.0, 0.0);
        let mut tau = [0.0; 2];
        s.apply(s.torque(0.1, &[0.0, 0.0]), &mut tau);
        assert!(tau[0] < 0.0 && tau[1] > 0.0);
        assert!((s.twist_for(100.0) - 0.1).abs() < 1e-15);
        assert!((s.stored_energy(0.1) - 5.0).abs() < 1e-12);
    }
}
