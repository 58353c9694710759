//! Sampling: the fixed 1 kHz (by default) index grid and the optional trace
//! grid, read from each accepted step's dense output, so the indices do not
//! depend on the solver's steps.
//!
//! A sample at `t_k = k·dt` needs the speeds, Δp, e and x (`y[..x + 1]`, for
//! the forces) and the twists; the friction work only at a window's first
//! and last sample, so it is read from the dense output just there. A
//! sample is in window `k` when `start − 1e-9 ≤ t_k ≤ t_end + 1e-9`; torque
//! and slip powers count only inside a window (before it the meters keep
//! just the speeds, for the jerk's span).

use super::{RPM, WindowSpec};
use crate::indices::{IndexMeter, Sample, ShiftIndices};
use crate::integrate::DenseStep;
use crate::model::Model;
use crate::options::SimOptions;
use crate::pressure::PressureProfile;
use crate::system::{Layout, PhaseSystem};
use crate::trace::{Trace, TraceRow};
use std::ops::Range;

/// The trace grid and what it has recorded.
struct Tracer {
    dt: f64,
    next: i64,
    trace: Trace,
}

/// The index meters of every window, the settling band, the trace.
pub(super) struct Sampler<'a> {
    model: &'a Model,
    windows: &'a [WindowSpec],
    profiles: &'a [PressureProfile],
    lay: Layout,
    dt: f64,
    /// Index of the next sample on the grid.
    next_k: i64,
    meters: Vec<IndexMeter>,
    /// Friction work (kJ per clutch) at each window's first sample...
    fw_start: Vec<Option<Vec<f64>>>,
    /// ... and at its last one so far.
    fw_end: Vec<Vec<f64>>,
    /// A window's last sample in the current step, its friction work still
    /// to be read.
    fw_pending: Vec<Option<f64>>,
    /// Friction powers of the last sample inside a window, W.
    fric: Vec<f64>,
    /// The sampled state (scratch).
    ys: Vec<f64>,
    /// Friction work (scratch).
    fw_buf: Vec<f64>,
    /// The stable speed and band of the settling test.
    stable: Option<f64>,
    settle_band: f64,
    /// Since when the output has been inside the band.
    pub in_band_since: Option<f64>,
    tracer: Option<Tracer>,
}

impl<'a> Sampler<'a> {
    pub(super) fn new(
        model: &'a Model,
        windows: &'a [WindowSpec],
        profiles: &'a [PressureProfile],
        opt: &SimOptions,
        t0: f64,
        stable: Option<f64>,
    ) -> Self {
        let lay = Layout::of(model);
        let nc = lay.nc;
        let dt = 1.0 / opt.sample_rate_hz;
        let tracer = opt.trace_rate_hz.map(|r| {
            let d = 1.0 / r;
            Tracer {
                dt: d,
                next: (t0 / d - 1e-9).ceil() as i64,
                trace: Trace {
                    dt_s: d,
                    body_names: model.body_names.clone(),
                    clutch_names: model.clutches.iter().map(|c| c.name.clone()).collect(),
                    compliance_names: model.compliances.iter().map(|c| c.name.clone()).collect(),
                    rows: Vec::new(),
                },
            }
        });
        Self {
            model,
            windows,
            profiles,
            lay,
            dt,
            next_k: (t0 / dt - 1e-9).ceil() as i64,
            meters: windows
                .iter()
                .map(|w| IndexMeter::new(w.settings.clone()))
                .collect(),
            fw_start: vec![None; windows.len()],
            fw_end: vec![vec![0.0; nc]; windows.len()],
            fw_pending: vec![None; windows.len()],
            fric: vec![0.0; nc],
            ys: vec![0.0; lay.dim()],
            fw_buf: vec![0.0; nc],
            stable,
            settle_band: opt.settle_band,
            in_band_since: None,
            tracer,
        }
    }

    fn twists(&self) -> Range<usize> {
        self.lay.twist(0)..self.lay.twist(0) + self.lay.nk
    }

    fn fw_range(&self) -> Range<usize> {
        self.lay.w_friction(0)..self.lay.w_friction(0) + self.lay.nc
    }

    /// Whether the sample at `ts` counts for window `k`'s friction work.
    fn in_window(&self, k: usize, ts: f64) -> bool {
        let w = &self.windows[k];
        ts <= w.t_end + 1e-9 && ts >= w.settings.window_start_s - 1e-9
    }

    /// Pushes the sample `(ts, ys)` to every meter whose window has not
    /// ended and updates the settling band; returns whether it is in some
    /// window.
    fn sample(&mut self, ts: f64, ys: &[f64], sys: &PhaseSystem<'_>) -> bool {
        let model = self.model;
        let in_window = self
            .windows
            .iter()
            .any(|w| ts >= w.settings.window_start_s - 1e-9 && ts <= w.t_end + 1e-9);
        let out = ys[model.output];
        let torque = if in_window {
            sys.sample_into(ts, ys, &mut self.fric)
        } else {
            f64::NAN
        };
        let mut inside = false;
        for (meter, wspec) in self.meters.iter_mut().zip(self.windows) {
            if ts > wspec.t_end + 1e-9 {
                continue;
            }
            meter.push(&Sample {
                t_s: ts,
                output_rad_s: out,
                output_torque_nm: torque,
                hm_rad_s: ys[model.hm_output],
                slip_power_w: &self.fric,
            });
            inside |= ts >= wspec.settings.window_start_s - 1e-9;
        }
        if let Some(nbar) = self.stable {
            if (out - nbar).abs() <= self.settle_band * nbar.abs() {
                self.in_band_since.get_or_insert(ts);
            } else {
                self.in_band_since = None;
            }
        }
        inside
    }

    /// The samples on the phase's start `(t, y)`, if it lies on a grid (the
    /// run's first phase only: later phases start where the last ended).
    pub(super) fn at_start(&mut self, t: f64, y: &[f64], sys: &PhaseSystem<'_>) {
        if (self.next_k as f64 * self.dt - t).abs() < 1e-9 {
            let inside = self.sample(t, y, sys);
            let fw = &y[self.fw_range()];
            for k in 0..self.windows.len() {
                if !(inside && self.in_window(k, t)) {
                    continue;
                }
                if self.fw_start[k].is_none() {
                    self.fw_start[k] = Some(fw.to_vec());
                }
                self.fw_end[k].copy_from_slice(fw);
            }
            self.next_k += 1;
        }
        if let Some(tr) = self.tracer.as_mut()
            && (tr.next as f64 * tr.dt - t).abs() < 1e-9
        {
            record(self.model, self.profiles, t, y, sys, &mut tr.trace);
            tr.next += 1;
        }
    }

    /// The samples inside one accepted step (the solver's observer).
    pub(super) fn observe(&mut self, step: &dyn DenseStep, sys: &PhaseSystem<'_>) {
        let t1 = step.t1();
        let twists = self.twists();
        let fw_first = self.fw_range().start;
        let n_sampled = self.lay.x() + 1;
        let mut ys = std::mem::take(&mut self.ys);
        while (self.next_k as f64) * self.dt <= t1 + 1e-12 {
            let ts = self.next_k as f64 * self.dt;
            step.eval_range(ts, 0, &mut ys[..n_sampled]);
            if !twists.is_empty() {
                step.eval_range(ts, twists.start, &mut ys[twists.clone()]);
            }
            let inside = self.sample(ts, &ys, sys);
            for k in 0..self.fw_pending.len() {
                if !(inside && self.in_window(k, ts)) {
                    continue;
                }
                if self.fw_start[k].is_none() {
                    step.eval_range(ts, fw_first, &mut self.fw_buf);
                    self.fw_start[k] = Some(self.fw_buf.clone());
                    self.fw_end[k].copy_from_slice(&self.fw_buf);
                    self.fw_pending[k] = None;
                } else {
                    self.fw_pending[k] = Some(ts);
                }
            }
            self.next_k += 1;
        }
        // The friction work at each window's last sample in this step.
        let mut done = f64::NAN;
        for k in 0..self.fw_pending.len() {
            if let Some(ts) = self.fw_pending[k].take() {
                if ts != done {
                    step.eval_range(ts, fw_first, &mut self.fw_buf);
                    done = ts;
                }
                self.fw_end[k].copy_from_slice(&self.fw_buf);
            }
        }
        if let Some(tr) = self.tracer.as_mut() {
            while (tr.next as f64) * tr.dt <= t1 + 1e-12 {
                let ts = tr.next as f64 * tr.dt;
                step.eval(ts, &mut ys);
                record(self.model, self.profiles, ts, &ys, sys, &mut tr.trace);
                tr.next += 1;
            }
        }
        self.ys = ys;
    }

    /// The indices of every window (friction work in J) and the trace.
    pub(super) fn finish(self) -> (Vec<ShiftIndices>, Option<Trace>) {
        let nc = self.lay.nc;
        let windows = self
            .meters
            .iter()
            .enumerate()
            .map(|(k, m)| {
                let start = self.fw_start[k].clone().unwrap_or_else(|| vec![0.0; nc]);
                let work: Vec<f64> = self.fw_end[k]
                    .iter()
                    .zip(&start)
                    .map(|(e, s)| (e - s) * 1e3)
                    .collect();
                m.finish(&work)
            })
            .collect();
        (windows, self.tracer.map(|t| t.trace))
    }
}

/// One trace row at `(ts, ys)`.
fn record(
    model: &Model,
    profiles: &[PressureProfile],
    ts: f64,
    ys: &[f64],
    sys: &PhaseSystem<'_>,
    tr: &mut Trace,
) {
    let lay = Layout::of(model);
    let (n, nc) = (lay.n, lay.nc);
    let twists = lay.twist(0)..lay.twist(0) + lay.nk;
    let f = sys.forces(ts, ys, None);
    let mut acc = vec![0.0; n];
    sys.accelerations(&f, &mut acc);
    let li_of = |c: usize| sys.mode.key.locked.iter().position(|&x| x == c);
    tr.rows.push(TraceRow {
        t_s: ts,
        input_rpm: ys[model.input] * RPM,
        hm_output_rpm: ys[model.hm_output] * RPM,
        output_rpm: ys[model.output] * RPM,
        output_torque_nm: sys.measured_torque(ys, &f, &acc),
        engine_torque_nm: f.engine_torque,
        e: ys[lay.e()],
        delta_p_bar: ys[lay.dp()],
        body_rpm: ys[..n].iter().map(|w| w * RPM).collect(),
        clutch_pressure_bar: profiles.iter().map(|p| p.pressure(ts) * 1e-5).collect(),
        clutch_slip_rad_s: model.clutches.iter().map(|c| c.slip(&ys[..n])).collect(),
        clutch_torque_nm: (0..nc)
            .map(|c| match li_of(c) {
                Some(li) => sys.reaction(li, &f),
                None if sys.pinned >> c & 1 == 1 => {
                    -model.clutches[c].drag * model.clutches[c].slip(&ys[..n])
                }
                None => model.clutches[c].slipping_torque(
                    sys.dir[c],
                    model.clutches[c].slip(&ys[..n]),
                    sys.clamping(c, ts),
                ),
            })
            .collect(),
        clutch_locked: (0..nc).map(|c| li_of(c).is_some()).collect(),
        compliance_twist_rad: ys[twists.clone()].to_vec(),
        compliance_torque_nm: model
            .compliances
            .iter()
            .enumerate()
            .map(|(i, c)| c.torque(ys[lay.twist(i)], &ys[..n]))
            .collect(),
    });
}
