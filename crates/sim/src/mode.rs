//! The constrained dynamics of one clutch mode.
//!
//! Bodies have speeds `ω` (n) and inertias `J` (diagonal). A mode's
//! constraints are the permanent couplings, the engaged sleeves and the
//! locked clutches, each a row `c` with `c·ω = 0`. With `N` an orthonormal
//! basis of their null space, `M = NᵀJN` and `P = N·M⁻¹·Nᵀ`:
//!
//! - accelerations `dω/dt = P·τ` for the applied body torques `τ`;
//! - constraint torques `λ = (C Cᵀ)⁻¹·C·(J·P − I)·τ` (the torque each
//!   locked clutch carries, on its member A);
//! - at a lock-up the speeds are projected with `ω⁺ = P·J·ω⁻`, which keeps
//!   the generalised momentum (a perfectly plastic impact).
//!
//! Rows are taken in a fixed order (couplings, sleeves, then locked clutches
//! in the order they locked) and eliminated by Gram–Schmidt with
//! re-orthogonalisation: a row that depends on earlier ones (two clutches
//! locking the same relative motion, a tie-up) is *dropped*, carries no
//! torque, and is reported; no singular matrix is ever inverted. So the 37
//! clutch conditions of the study are just locked sets fed to this code.

use crate::error::{Result, SimError};
use crate::model::Model;
use nalgebra::{DMatrix, DVector};
use std::collections::HashMap;

/// Relative residual below which a row counts as dependent.
const RANK_TOL: f64 = 1e-9;

/// Which constraints a mode has.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct ModeKey {
    /// Engaged sleeves (bit mask).
    pub sleeves: u64,
    /// Locked friction clutches in elimination order.
    pub locked: Vec<usize>,
    /// The load (a brake-type dynamometer or the tractor's rolling
    /// resistance) holds the output at rest.
    pub load_held: bool,
}

/// The matrices of one mode.
#[derive(Debug, Clone)]
pub struct Mode {
    /// Its constraints.
    pub key: ModeKey,
    /// Degrees of freedom.
    pub dof: usize,
    /// `P`, n×n row-major.
    pub projection: Vec<f64>,
    /// `P·J`, n×n row-major (momentum-keeping projection of speeds).
    pub impact: Vec<f64>,
    /// For each locked clutch, in `key.locked` order: the row of
    /// `(C Cᵀ)⁻¹ C (J P − I)` giving its torque, or `None` when its
    /// constraint was dependent (dropped, zero torque).
    pub reactions: Vec<Option<Vec<f64>>>,
    /// The same for the held load (torque from ground on the load body).
    pub load_reaction: Option<Vec<f64>>,
    /// Only in a [`Mode::rigid`] mode: for each compliance, the row giving
    /// the torque `T` it carries as a rigid joint (`None` when its row was
    /// dependent); empty otherwise.
    pub compliance_reactions: Vec<Option<Vec<f64>>>,
    /// Orthonormal basis of the null space (the free motions), `dof`
    /// vectors of length n.
    pub null: Vec<Vec<f64>>,
    /// `projection` rearranged for [`Mode::accelerations`]: for each block of
    /// [`LANES`] rows, column by column, the block's entries (rows past `n`
    /// zero). Built once with the mode (it copies `projection`, which must
    /// not be changed after construction).
    blocks: Vec<[f64; LANES]>,
    /// Bit `i`: whether clutch `i`'s row lies in the span of the mode's
    /// constraints (computed once).
    spans_clutch: u64,
    n: usize,
}

/// Rows of `P` accumulated together in [`Mode::accelerations`].
const LANES: usize = 4;

/// `P` rearranged into blocks of [`LANES`] rows, column-major inside a block.
fn row_blocks(projection: &[f64], n: usize) -> Vec<[f64; LANES]> {
    let nb = n.div_ceil(LANES);
    let mut blocks = vec![[0.0; LANES]; nb * n];
    for (k, lanes) in blocks.iter_mut().enumerate() {
        let (b, c) = (k / n, k % n);
        for (j, v) in lanes.iter_mut().enumerate() {
            let r = b * LANES + j;
            if r < n {
                *v = projection[r * n + c];
            }
        }
    }
    blocks
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Orthogonalises `v` against `basis` (twice, for accuracy); returns the
/// residual norm relative to the original.
fn reduce(v: &mut [f64], basis: &[Vec<f64>]) -> f64 {
    let n0 = dot(v, v).sqrt();
    for _ in 0..2 {
        for q in basis {
            let c = dot(q, v);
            v.iter_mut().zip(q).for_each(|(x, y)| *x -= c * y);
        }
    }
    if n0 == 0.0 {
        0.0
    } else {
        dot(v, v).sqrt() / n0
    }
}

fn coupling_rows(model: &Model) -> Vec<Vec<f64>> {
    let n = model.n_bodies();
    model
        .couplings
        .iter()
        .map(|c| {
            let mut r = vec![0.0; n];
            for &(i, k) in &c.terms {
                r[i] += k;
            }
            r
        })
        .collect()
}

/// Fails if a permanent coupling is implied by the others or the couplings
/// leave nothing free to move.
pub fn check_couplings(model: &Model) -> Result<()> {
    let mut basis: Vec<Vec<f64>> = Vec::new();
    for (row, c) in coupling_rows(model).into_iter().zip(&model.couplings) {
        let mut v = row;
        if reduce(&mut v, &basis) < RANK_TOL {
            return Err(SimError::InconsistentCouplings(format!(
                "{} is implied by (or contradicts) the couplings before it",
                c.name
            )));
        }
        let nv = dot(&v, &v).sqrt();
        basis.push(v.into_iter().map(|x| x / nv).collect());
    }
    if basis.len() >= model.n_bodies() {
        return Err(SimError::InconsistentCouplings(
            "the couplings leave no body free to move".into(),
        ));
    }
    Ok(())
}

impl Mode {
    /// Builds the mode `key` of `model`. Compliances are force elements: the
    /// bodies they join stay separate degrees of freedom.
    pub fn new(model: &Model, key: ModeKey) -> Result<Self> {
        Self::build(model, key, false)
    }

    /// The mode `key` with every compliance as a rigid joint (rows after the
    /// sleeves): the kinematics of a steady state, where no compliance
    /// twists. The same as [`Mode::new`] for a transmission without
    /// compliances.
    pub fn rigid(model: &Model, key: ModeKey) -> Result<Self> {
        Self::build(model, key, true)
    }

    fn build(model: &Model, key: ModeKey, rigid: bool) -> Result<Self> {
        let n = model.n_bodies();
        let mut rows = coupling_rows(model);
        for (i, s) in model.sleeves.iter().enumerate() {
            if key.sleeves >> i & 1 == 1 {
                let mut r = vec![0.0; n];
                r[s.a.0] += s.a.1;
                r[s.b.0] -= s.b.1;
                rows.push(r);
            }
        }
        let first_compliance = rows.len();
        if rigid {
            rows.extend(model.compliances.iter().map(|c| c.row(n)));
        }
        let fixed = rows.len();
        for &c in &key.locked {
            rows.push(model.clutches[c].row(n));
        }
        if key.load_held {
            let mut r = vec![0.0; n];
            r[model.load.body] = 1.0;
            rows.push(r);
        }
        // Gram–Schmidt in order; keep the independent rows.
        let mut basis: Vec<Vec<f64>> = Vec::new();
        let mut kept: Vec<usize> = Vec::new();
        for (k, r) in rows.iter().enumerate() {
            let mut v = r.clone();
            if reduce(&mut v, &basis) > RANK_TOL {
                let nv = dot(&v, &v).sqrt();
                basis.push(v.into_iter().map(|x| x / nv).collect());
                kept.push(k);
            }
        }
        // Null space: complete the basis with the unit vectors that leave
        // the largest residual (pivoted, deterministic).
        let mut all = basis.clone();
        let mut null: Vec<Vec<f64>> = Vec::new();
        while all.len() < n {
            let mut best: Option<(f64, Vec<f64>)> = None;
            for j in 0..n {
                let mut v = vec![0.0; n];
                v[j] = 1.0;
                let r = reduce(&mut v, &all);
                if best.as_ref().is_none_or(|(b, _)| r > *b) {
                    best = Some((r, v));
                }
            }
            let (_, v) = best.expect("n > 0");
            let nv = dot(&v, &v).sqrt();
            let v: Vec<f64> = v.into_iter().map(|x| x / nv).collect();
            all.push(v.clone());
            null.push(v);
        }
        let dof = null.len();
        let j = &model.inertia;
        let nmat = DMatrix::from_fn(n, dof, |r, c| null[c][r]);
        let jd = DMatrix::from_diagonal(&DVector::from_column_slice(j));
        let mut projection = vec![0.0; n * n];
        let mut pm = DMatrix::zeros(n, n);
        if dof > 0 {
            let m = nmat.transpose() * &jd * &nmat;
            let chol = m.cholesky().ok_or_else(|| SimError::ModeResolution {
                t_s: f64::NAN,
                why: "reduced inertia matrix is not positive definite".into(),
            })?;
            pm = &nmat * chol.inverse() * nmat.transpose();
            for r in 0..n {
                for c in 0..n {
                    projection[r * n + c] = pm[(r, c)];
                }
            }
        }
        let pj = &pm * &jd;
        let impact: Vec<f64> = (0..n * n).map(|k| pj[(k / n, k % n)]).collect();
        // Constraint torques of the kept rows.
        let ck = DMatrix::from_fn(kept.len(), n, |r, c| rows[kept[r]][c]);
        let gram = &ck * ck.transpose();
        let ginv =
            gram.cholesky()
                .map(|c| c.inverse())
                .ok_or_else(|| SimError::ModeResolution {
                    t_s: f64::NAN,
                    why: "constraint Gram matrix is singular".into(),
                })?;
        // Cᵀλ = J·dω/dt − τ = (J·P − I)·τ. (Not P·J: C·P = 0, so that
        // would drop the inertial part and give the static split only.)
        let jp = &jd * &pm;
        let lmat = ginv * &ck * (jp - DMatrix::identity(n, n));
        let mut reactions = Vec::with_capacity(key.locked.len());
        for (li, _) in key.locked.iter().enumerate() {
            let row_index = fixed + li;
            reactions.push(
                kept.iter()
                    .position(|&k| k == row_index)
                    .map(|r| (0..n).map(|c| lmat[(r, c)]).collect()),
            );
        }
        let load_row = fixed + key.locked.len();
        let load_reaction = if key.load_held {
            kept.iter()
                .position(|&k| k == load_row)
                .map(|r| (0..n).map(|c| lmat[(r, c)]).collect())
        } else {
            None
        };
        // A rigid compliance row carries λ on the bodies as λ/ratio_A and
        // −λ/ratio_B; the element's torque T acts −T/ratio_A, +T/ratio_B.
        let compliance_reactions = if rigid {
            (0..model.compliances.len())
                .map(|ci| {
                    kept.iter()
                        .position(|&k| k == first_compliance + ci)
                        .map(|r| (0..n).map(|c| -lmat[(r, c)]).collect())
                })
                .collect()
        } else {
            Vec::new()
        };
        let blocks = row_blocks(&projection, n);
        let spans_clutch = model
            .clutches
            .iter()
            .enumerate()
            .filter(|(_, c)| {
                let mut v = c.row(n);
                reduce(&mut v, &basis) < RANK_TOL
            })
            .fold(0u64, |m, (i, _)| m | 1 << i);
        Ok(Self {
            key,
            dof,
            blocks,
            spans_clutch,
            projection,
            impact,
            reactions,
            load_reaction,
            compliance_reactions,
            null,
            n,
        })
    }

    /// `dω/dt = P·τ` into `out`.
    #[inline]
    pub fn accelerations(&self, tau: &[f64], out: &mut [f64]) {
        // Row r is `Σ_c P[r][c]·τ[c]` summed in column order from −0.0,
        // exactly as `dot` (the f64 `Sum`) does, but [`LANES`] rows at a
        // time, so the independent sums run side by side.
        let n = self.n;
        let rows = out.len().min(n);
        let tau = &tau[..tau.len().min(n)];
        for (b, chunk) in out[..rows].chunks_mut(LANES).enumerate() {
            let block = &self.blocks[b * n..(b + 1) * n];
            let mut acc = [-0.0f64; LANES];
            for (p, &t) in block.iter().zip(tau) {
                for j in 0..LANES {
                    acc[j] += p[j] * t;
                }
            }
            chunk.copy_from_slice(&acc[..chunk.len()]);
        }
    }

    /// `dω_body/dt` alone: one row of `P·τ`.
    #[inline]
    pub fn acceleration_of(&self, body: usize, tau: &[f64]) -> f64 {
        let n = self.n;
        dot(&self.projection[body * n..(body + 1) * n], tau)
    }

    /// Torque on member A of the `li`-th locked clutch (0 when dropped).
    #[inline]
    pub fn reaction(&self, li: usize, tau: &[f64]) -> f64 {
        self.reactions[li].as_ref().map_or(0.0, |r| dot(r, tau))
    }

    /// Torque `T` of compliance `i` as a rigid joint of a [`Mode::rigid`]
    /// mode (0 when its row was dependent or the mode is not rigid).
    pub fn compliance_torque(&self, i: usize, tau: &[f64]) -> f64 {
        self.compliance_reactions
            .get(i)
            .and_then(|r| r.as_ref())
            .map_or(0.0, |r| dot(r, tau))
    }

    /// Torque from ground on the held load body (0 when not held).
    #[inline]
    pub fn load_reaction(&self, tau: &[f64]) -> f64 {
        self.load_reaction.as_ref().map_or(0.0, |r| dot(r, tau))
    }

    /// Momentum-keeping projection of `w` onto this mode's constraints.
    pub fn project(&self, w: &mut [f64]) {
        let n = self.n;
        let old = w[..n].to_vec();
        for (r, x) in w.iter_mut().enumerate().take(n) {
            *x = dot(&self.impact[r * n..(r + 1) * n], &old);
        }
    }

    /// Whether the row of clutch `i` of the model the mode was built for
    /// lies in the span of this mode's constraints (a clutch whose slip the
    /// others already hold at zero).
    #[inline]
    pub fn spans_clutch(&self, i: usize) -> bool {
        i < 64 && self.spans_clutch >> i & 1 == 1
    }
}

/// Modes built so far, in one run or (held by a [`crate::Simulator`])
/// in every run on the same model: a mode is a function of the model and
/// its key alone, so a mode built once serves every later run bit for bit.
#[derive(Debug, Default)]
pub struct ModeCache {
    index: HashMap<ModeKey, usize>,
    modes: Vec<Mode>,
    /// Per range: its rigid mode, the steady kinematics
    /// ([`crate::steady`]), once built.
    ranges: Vec<Option<Mode>>,
    /// Per slot: asked for since [`ModeCache::begin_run`].
    used: Vec<bool>,
    /// How many slots are `used`.
    n_used: usize,
}

impl ModeCache {
    /// The mode `key`, built on first use; returns its slot.
    pub fn get(&mut self, model: &Model, key: ModeKey) -> Result<usize> {
        let slot = match self.index.get(&key) {
            Some(&i) => i,
            None => {
                let m = Mode::new(model, key.clone())?;
                self.modes.push(m);
                self.used.push(false);
                self.index.insert(key, self.modes.len() - 1);
                self.modes.len() - 1
            }
        };
        if !self.used[slot] {
            self.used[slot] = true;
            self.n_used += 1;
        }
        Ok(slot)
    }

    /// Builds the rigid mode of range `range` (the steady kinematics,
    /// `steady::range_mode`) unless it is there.
    pub(crate) fn ensure_range(&mut self, model: &Model, range: usize) -> Result<()> {
        if self.ranges.len() <= range {
            self.ranges.resize_with(range + 1, || None);
        }
        if self.ranges[range].is_none() {
            self.ranges[range] = Some(crate::steady::range_mode(model, range)?);
        }
        Ok(())
    }

    /// The rigid mode of range `range`, built by
    /// [`ModeCache::ensure_range`].
    pub(crate) fn range(&self, range: usize) -> &Mode {
        self.ranges[range]
            .as_ref()
            .expect("the range's mode is built first (ensure_range)")
    }

    /// Starts a run: no mode counts as used (they all stay built).
    pub fn begin_run(&mut self) {
        self.used.fill(false);
        self.n_used = 0;
    }

    /// How many distinct modes the run since [`ModeCache::begin_run`] asked
    /// for — the modes it would have built with a cache of its own.
    pub fn used(&self) -> usize {
        self.n_used
    }

    /// The mode in slot `i`.
    pub fn mode(&self, i: usize) -> &Mode {
        &self.modes[i]
    }
}

#[cfg(test)]
mod tests;
