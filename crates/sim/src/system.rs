//! The smooth ODE of one phase of the hybrid automaton.
//!
//! State layout (see [`Layout`]): body speeds ω (rad/s), loop pressure Δp
//! (bar, so one absolute tolerance suits every component), displacement
//! ratio e, governor integrator x (N·m), then the energy quadratures in kJ:
//! engine work, load work, leakage loss, and friction work per clutch; last,
//! only when the transmission has compliances, the twist φ of each (rad)
//! and the damping loss of each (kJ). Without compliances the layout is the
//! rigid model's, bit for bit.
//!
//! Within a phase the locked set, the slip directions and the governor
//! branch are fixed, the clamping pressures and the e command are linear in
//! time, so the right-hand side is smooth. Its events are the slip zero
//! crossings, the locked clutches reaching their static capacity, the
//! governor reaching or leaving its torque curves, and an engine stall.

use crate::engine::GovernorState;
use crate::integrate::{Direction, LowRank, OdeSystem};
use crate::mode::Mode;
use crate::model::{Model, Transducer};

/// Most bodies a transmission may have (stack scratch in the rhs).
pub const MAX_BODIES: usize = 32;

/// Index map of the state vector.
#[derive(Debug, Clone, Copy)]
pub struct Layout {
    /// Bodies.
    pub n: usize,
    /// Clutches.
    pub nc: usize,
    /// Compliances.
    pub nk: usize,
}

impl Layout {
    /// The layout of `model`'s state.
    pub fn of(model: &Model) -> Self {
        Self {
            n: model.n_bodies(),
            nc: model.clutches.len(),
            nk: model.n_compliances(),
        }
    }
    /// Δp, bar.
    pub fn dp(&self) -> usize {
        self.n
    }
    /// e.
    pub fn e(&self) -> usize {
        self.n + 1
    }
    /// Governor integrator, N·m.
    pub fn x(&self) -> usize {
        self.n + 2
    }
    /// Engine work, kJ.
    pub fn w_engine(&self) -> usize {
        self.n + 3
    }
    /// Load work, kJ.
    pub fn w_load(&self) -> usize {
        self.n + 4
    }
    /// Leakage loss, kJ.
    pub fn w_leak(&self) -> usize {
        self.n + 5
    }
    /// Friction work of clutch `i`, kJ.
    pub fn w_friction(&self, i: usize) -> usize {
        self.n + 6 + i
    }
    /// Twist of compliance `i`, rad.
    pub fn twist(&self, i: usize) -> usize {
        self.n + 6 + self.nc + i
    }
    /// Damping loss of compliance `i`, kJ.
    pub fn w_damping(&self, i: usize) -> usize {
        self.n + 6 + self.nc + self.nk + i
    }
    /// State length.
    pub fn dim(&self) -> usize {
        self.n + 6 + self.nc + 2 * self.nk
    }
}

/// What an event function watches.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Watch {
    /// Slip of a slipping clutch reaching zero.
    Slip(usize),
    /// Torque of the `li`-th locked clutch reaching `sign`·capacity.
    Capacity { clutch: usize, li: usize, sign: f64 },
    /// Governor demand reaching the full-load curve.
    FullLoad,
    /// Governor demand reaching the motoring curve.
    Motoring,
    /// Engine speed reaching the stall speed.
    Stall,
    /// The moving output coming to rest (the load then may hold it).
    LoadStop,
    /// The held output's torque reaching `sign`·the load's holding torque.
    LoadBreakaway { sign: f64 },
}

/// Everything fixed during a phase.
pub struct PhaseSystem<'a> {
    /// The model.
    pub model: &'a Model,
    /// The mode's matrices.
    pub mode: &'a Mode,
    /// Bit `i`: clutch `i` locked.
    pub locked: u64,
    /// Bit `i`: clutch `i` slipping but held at zero slip by the locked
    /// ones (a redundant constraint): it carries no friction torque.
    pub pinned: u64,
    /// Slip direction per clutch (±1), used while slipping.
    pub dir: Vec<f64>,
    /// Clamping pressure per clutch as `a + b·t`, Pa.
    pub clamp: Vec<(f64, f64)>,
    /// e command as `a + b·t`.
    pub e_cmd: (f64, f64),
    /// Governor branch.
    pub governor: GovernorState,
    /// Governor set speed, rad/s.
    pub w_set: f64,
    /// Load torque, N·m.
    pub t_load: f64,
    /// Direction of travel.
    pub travel: f64,
    /// Whether the load holds the output at rest.
    pub load_held: bool,
    /// Event functions.
    pub watches: Vec<Watch>,
}

/// Torques and powers at one instant.
pub struct Forces {
    /// Body torques, N·m.
    pub tau: [f64; MAX_BODIES],
    /// Engine torque, N·m.
    pub engine_torque: f64,
}

impl PhaseSystem<'_> {
    /// State layout.
    pub fn layout(&self) -> Layout {
        Layout::of(self.model)
    }

    /// Clamping pressure of clutch `i` at `t`, Pa.
    #[inline]
    pub fn clamping(&self, i: usize, t: f64) -> f64 {
        let (a, b) = self.clamp[i];
        (a + b * t).max(0.0)
    }

    /// Applied body torques at `(t, y)`; friction powers (W) into `fric` if
    /// given.
    pub fn forces(&self, t: f64, y: &[f64], fric: Option<&mut [f64]>) -> Forces {
        let mut tau = [0.0; MAX_BODIES];
        let te = self.forces_into(t, y, fric, 1.0, &mut tau);
        Forces {
            tau,
            engine_torque: te,
        }
    }

    /// [`PhaseSystem::forces`] into `tau` (zeroed, length ≥ n), friction
    /// powers times `fric_scale` into `fric`; returns the engine torque.
    /// The right-hand side's hot path: no copy of the torque array.
    #[inline]
    pub fn forces_into(
        &self,
        t: f64,
        y: &[f64],
        fric: Option<&mut [f64]>,
        fric_scale: f64,
        tau: &mut [f64],
    ) -> f64 {
        let m = self.model;
        let lay = self.layout();
        let w = &y[..lay.n];
        let x = y[lay.x()];
        let te = m
            .engine
            .torque(self.governor, self.w_set, w[m.engine.body], x);
        tau[m.engine.body] += te;
        let h = &m.hydro;
        let dp = y[lay.dp()] * 1e5;
        let e = y[lay.e()];
        tau[h.pump] += h.pump_torque(e, dp);
        tau[h.motor] += h.motor_torque(dp);
        if !self.load_held {
            tau[m.load.body] += m.load.torque(self.travel, self.t_load);
        }
        // The same torques in the same order either way; the friction
        // powers only when asked for (two loops, no test per clutch).
        match fric {
            Some(f) => {
                let f = &mut f[..m.clutches.len()];
                for (i, (c, fi)) in m.clutches.iter().zip(f.iter_mut()).enumerate() {
                    *fi = match self.clutch_torque(i, c, t, w) {
                        Some((tc, slip)) => {
                            c.apply(tc, tau);
                            -tc * slip * fric_scale
                        }
                        None => 0.0,
                    };
                }
            }
            None => {
                for (i, c) in m.clutches.iter().enumerate() {
                    if let Some((tc, _)) = self.clutch_torque(i, c, t, w) {
                        c.apply(tc, tau);
                    }
                }
            }
        }
        for (i, c) in m.compliances.iter().enumerate() {
            c.apply(c.torque(y[lay.twist(i)], w), tau);
        }
        te
    }

    /// What a sample of the index grid needs at `(t, y)`: the clutches'
    /// slip powers (W) into `fric` and the transducer's torque, N·m — the
    /// values of [`PhaseSystem::forces_into`] and
    /// [`PhaseSystem::measured_torque_at`], bit for bit. With the
    /// transducer in a compliance the torque is that element's alone, so
    /// only the clutches' torques are computed (no engine, pump, motor,
    /// load or compliance torques: the sampling hot path).
    #[inline]
    pub fn sample_into(&self, t: f64, y: &[f64], fric: &mut [f64]) -> f64 {
        let m = self.model;
        let n = m.n_bodies();
        if let Transducer::Compliance(_) = m.transducer {
            let w = &y[..n];
            for (i, (c, fi)) in m.clutches.iter().zip(fric.iter_mut()).enumerate() {
                *fi = match self.clutch_torque(i, c, t, w) {
                    Some((tc, slip)) => -tc * slip,
                    None => 0.0,
                };
            }
            return self.measured_torque_at(y, &[]);
        }
        let mut tau = [0.0; MAX_BODIES];
        self.forces_into(t, y, Some(fric), 1.0, &mut tau[..n]);
        self.measured_torque_at(y, &tau[..n])
    }

    /// Torque on member A of clutch `i` (`c`) and its slip, `None` when
    /// locked (its torque is a constraint torque).
    #[inline(always)]
    fn clutch_torque(
        &self,
        i: usize,
        c: &crate::clutch::ClutchModel,
        t: f64,
        w: &[f64],
    ) -> Option<(f64, f64)> {
        if self.locked >> i & 1 == 1 {
            return None;
        }
        let slip = c.slip(w);
        let tc = if self.pinned >> i & 1 == 1 {
            -c.drag * slip
        } else {
            c.slipping_torque(self.dir[i], slip, self.clamping(i, t))
        };
        Some((tc, slip))
    }

    /// Accelerations `P·τ` into `out` (length n).
    #[inline]
    pub fn accelerations(&self, f: &Forces, out: &mut [f64]) {
        self.mode
            .accelerations(&f.tau[..self.model.n_bodies()], out);
    }

    /// Shaft torque at the transducer at state `y`, N·m, with the
    /// accelerations `acc` already computed.
    pub fn measured_torque(&self, y: &[f64], f: &Forces, acc: &[f64]) -> f64 {
        let m = self.model;
        match m.transducer {
            Transducer::Load if !self.load_held => {
                m.load
                    .measured_torque(self.travel, self.t_load, acc[m.load.body])
            }
            _ => self.measured_torque_at(y, &f.tau[..m.n_bodies()]),
        }
    }

    /// Shaft torque at the transducer at state `y`, N·m, from the body
    /// torques `tau` (computing at most the load body's acceleration: the
    /// sampling hot path). See [`Transducer`].
    #[inline]
    pub fn measured_torque_at(&self, y: &[f64], tau: &[f64]) -> f64 {
        let m = self.model;
        match m.transducer {
            Transducer::Compliance(i) => {
                let c = &m.compliances[i];
                let t = c.torque(y[self.layout().twist(i)], &y[..m.n_bodies()]);
                -c.torque_on(m.output, t)
            }
            _ if self.load_held => -self.mode.load_reaction(tau),
            Transducer::Load => {
                let acc = self.mode.acceleration_of(m.load.body, tau);
                m.load.measured_torque(self.travel, self.t_load, acc)
            }
            Transducer::LoadBody => {
                let acc = self.mode.acceleration_of(m.load.body, tau);
                m.load.measured_torque(self.travel, self.t_load, 0.0) + m.inertia[m.load.body] * acc
            }
        }
    }

    /// Torque of locked clutch number `li` (position in the mode's key).
    #[inline]
    pub fn reaction(&self, li: usize, f: &Forces) -> f64 {
        self.mode.reaction(li, &f.tau[..self.model.n_bodies()])
    }
}

impl OdeSystem for PhaseSystem<'_> {
    fn dim(&self) -> usize {
        self.layout().dim()
    }

    fn rhs(&self, t: f64, y: &[f64], dydt: &mut [f64]) {
        let m = self.model;
        let lay = self.layout();
        let n = lay.n;
        let mut tau = [0.0; MAX_BODIES];
        // Friction powers go straight into their quadratures, in kW.
        let (head, fric) = dydt.split_at_mut(lay.w_friction(0));
        let (fric, tail) = fric.split_at_mut(lay.nc);
        let te = self.forces_into(t, y, Some(fric), 1e-3, &mut tau[..n]);
        self.mode.accelerations(&tau[..n], &mut head[..n]);
        let w = &y[..n];
        let h = &m.hydro;
        let dp = y[lay.dp()] * 1e5;
        let e = y[lay.e()];
        head[lay.dp()] = h.net_flow(e, w[h.pump], w[h.motor], dp) / h.capacitance_m3_pa * 1e-5;
        head[lay.e()] = (self.e_cmd.0 + self.e_cmd.1 * t - e) / h.lag_s;
        head[lay.x()] = m.engine.integrator_rate(
            self.governor,
            self.w_set,
            w[m.engine.body],
            head[m.engine.body],
        );
        head[lay.w_engine()] = te * w[m.engine.body] * 1e-3;
        head[lay.w_load()] = if self.load_held {
            0.0
        } else {
            -m.load.torque(self.travel, self.t_load) * w[m.load.body] * 1e-3
        };
        head[lay.w_leak()] = h.leakage_power(dp) * 1e-3;
        // Twist rates, then damping losses in kW (empty when rigid).
        let (rates, losses) = tail.split_at_mut(lay.nk);
        for ((c, r), l) in m.compliances.iter().zip(rates).zip(losses) {
            *r = c.twist_rate(w);
            *l = c.damping_power(w) * 1e-3;
        }
    }

    /// The energy and work quadratures (engine, load, leakage, friction
    /// per clutch, damping per compliance): no right-hand side or event
    /// function reads them.
    fn is_quadrature(&self, i: usize) -> bool {
        let lay = self.layout();
        (lay.w_engine()..lay.twist(0)).contains(&i) || (lay.w_damping(0)..lay.dim()).contains(&i)
    }

    /// The compliances' damping, `L·y` with `(L·y)_ω = −Σ_i d_i·P·c_i·(c_iᵀ·ω)`
    /// (`c_i` the twist-rate row of compliance `i`, `P` the mode's
    /// accelerations per torque): linear in the speeds and constant within a
    /// phase, it carries the fast real mode of a heavily damped compliance.
    /// One rank per compliance with `d > 0`: `u_i = −d_i·P·c_i` on the
    /// speeds, `v_i = c_i`. `None` when rigid or undamped.
    fn stiff_linear(&self) -> Option<LowRank> {
        let m = self.model;
        let lay = self.layout();
        let (n, dim) = (lay.n, lay.dim());
        let damped = m.compliances.iter().filter(|c| c.damping > 0.0).count();
        if damped == 0 {
            return None;
        }
        let mut lin = LowRank {
            u: vec![0.0; damped * dim],
            v: vec![0.0; damped * dim],
        };
        let mut c = [0.0; MAX_BODIES];
        for (q, comp) in m.compliances.iter().filter(|c| c.damping > 0.0).enumerate() {
            c[..n].iter_mut().for_each(|x| *x = 0.0);
            // The body torques of a unit twist rate, `−d·c` ...
            comp.apply(comp.damping, &mut c[..n]);
            let v = &mut lin.v[q * dim..q * dim + n];
            v[comp.a.0] += comp.a.1;
            v[comp.b.0] -= comp.b.1;
            // ... and their accelerations, `u = P·(−d·c)`.
            self.mode
                .accelerations(&c[..n], &mut lin.u[q * dim..q * dim + n]);
        }
        Some(lin)
    }

    fn event_count(&self) -> usize {
        self.watches.len()
    }

    fn events(&self, t: f64, y: &[f64], g: &mut [f64]) {
        let m = self.model;
        let lay = self.layout();
        let w = &y[..lay.n];
        let on_curve = self.governor != GovernorState::Regulating;
        let needs_forces = on_curve
            || self
                .watches
                .iter()
                .any(|w| matches!(w, Watch::Capacity { .. } | Watch::LoadBreakaway { .. }));
        let mut tau_buf = [0.0; MAX_BODIES];
        let f = needs_forces.then(|| {
            self.forces_into(t, y, None, 1.0, &mut tau_buf[..lay.n]);
            &tau_buf[..lay.n]
        });
        let we = w[m.engine.body];
        let demand = m.engine.demand(self.w_set, we, y[lay.x()]);
        // On a curve the exit is the regulating demand's trend (engine docs).
        let w_dot = match (f, on_curve) {
            (Some(tau), true) => self.mode.acceleration_of(m.engine.body, tau),
            _ => 0.0,
        };
        for (gi, watch) in g.iter_mut().zip(&self.watches) {
            *gi = match *watch {
                Watch::Slip(i) => m.clutches[i].slip(w),
                Watch::Capacity { clutch, li, sign } => {
                    let cap = m.clutches[clutch].static_capacity(self.clamping(clutch, t));
                    let tau = f.expect("forces computed when a capacity is watched");
                    cap - sign * self.mode.reaction(li, tau)
                }
                Watch::FullLoad if on_curve => {
                    -m.engine.trend(&m.engine.full_load, self.w_set, we, w_dot)
                }
                Watch::Motoring if on_curve => {
                    m.engine.trend(&m.engine.motoring, self.w_set, we, w_dot)
                }
                Watch::FullLoad => m.engine.full_load.eval(we) - demand,
                Watch::Motoring => demand - m.engine.motoring.eval(we),
                Watch::Stall => we - m.engine.stall_rad_s,
                Watch::LoadStop => w[m.load.body],
                Watch::LoadBreakaway { sign } => {
                    let tau = f.expect("forces computed when the load is watched");
                    m.load.holding_torque(self.t_load) - sign * self.mode.load_reaction(tau)
                }
            };
        }
    }

    fn event_direction(&self, i: usize) -> Direction {
        match self.watches[i] {
            Watch::Slip(c) => {
                if self.dir[c] > 0.0 {
                    Direction::Falling
                } else {
                    Direction::Rising
                }
            }
            Watch::LoadStop => {
                if self.travel > 0.0 {
                    Direction::Falling
                } else {
                    Direction::Rising
                }
            }
            Watch::Capacity { .. } | Watch::Stall | Watch::LoadBreakaway { .. } => {
                Direction::Falling
            }
            Watch::FullLoad | Watch::Motoring => {
                if self.governor == GovernorState::Regulating {
                    Direction::Falling
                } else {
                    Direction::Rising
                }
            }
        }
    }
}
