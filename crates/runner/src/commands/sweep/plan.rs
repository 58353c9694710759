//! A loaded sweep: its runs, their ids and the manifest hash.
//!
//! Run ids count conditions (grid order, the first axis slowest), within a
//! condition the noise replicates, within a replicate the design's runs:
//! `id = (condition · replicates + replicate) · design_runs + (run − 1)`.
//! So one condition's runs are contiguous and every analysis can stream.
//!
//! The manifest hash is FNV-1a 64 of a canonical serialization: serde_json
//! (`ryu` floats, fields in declaration order, maps sorted) of the sweep, the
//! base design and the transmission, then every run's [`RunSpec`] line, after
//! the format version and hmcvt's version. It is the same on every platform;
//! a change to any input, or to how runs are expanded or noise is drawn,
//! changes it. (Builds of one version with different simulator code are not
//! told apart: run a sweep's shards with one build.)

use std::collections::BTreeMap;
use std::path::Path;

use hmcvt_sim::{OperatingCondition, Transmission};
use serde::{Deserialize, Serialize};

pub use crate::commands::noise::Point;
use crate::commands::noise::draws;
use crate::error::input;
use crate::input::design::{self, Design, Loaded, TransmissionRef};
use crate::input::fnv::Fnv;
use crate::input::sweep::{self as file, SweepFile};

/// Version of the manifest and record formats.
pub const FORMAT_VERSION: u32 = 1;

/// A sweep, loaded and expanded.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The sweep as written.
    pub file: SweepFile,
    /// The base design, as a sweep runs it (no published figures).
    pub loaded: Loaded,
    /// Number of conditions (grid points).
    pub conditions: usize,
    /// Replicates per condition (1 without noise).
    pub replicates: usize,
    /// Runs of the base design.
    pub design_runs: usize,
    /// `noise[replicate][factor]`: the drawn noise values.
    pub noise: Vec<Vec<f64>>,
    /// The manifest hash, 16 hex digits.
    pub hash: String,
}

/// The manifest of a sweep's output directory: everything `hmcvt merge`
/// needs, so it reads no other file.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// [`FORMAT_VERSION`].
    pub format_version: u32,
    /// Always `"hmcvt-sweep-manifest"`.
    pub kind: String,
    /// The manifest hash.
    pub hash: String,
    /// Total runs.
    pub runs: u64,
    /// The sweep.
    pub sweep: SweepFile,
    /// The base design.
    pub design: Design,
    /// The transmission the design runs on.
    pub transmission: Transmission,
}

/// One run, as `hmcvt plan` lists it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunSpec {
    /// Run id.
    pub id: u64,
    /// Condition (0-based, grid order).
    pub condition: usize,
    /// Noise replicate (0-based).
    pub replicate: usize,
    /// Run of the base design (1-based).
    pub run: usize,
    /// 1-based level of every factor.
    pub levels: Vec<usize>,
    /// The operating condition.
    pub operating: OperatingCondition,
    /// κ factor per clutch, where not 1.
    pub kappa_scale: BTreeMap<String, f64>,
    /// μ factor per clutch, where not 1.
    pub mu_scale: BTreeMap<String, f64>,
    /// Inertia factor per body, where not 1.
    pub inertia_scale: BTreeMap<String, f64>,
}

impl Sweep {
    /// Reads a sweep file and its base design (relative to it).
    pub fn load(path: &Path) -> anyhow::Result<Self> {
        let (file, origin) = file::read(path)?;
        let base = path.parent().unwrap_or(Path::new("."));
        let design_path = base.join(&file.design);
        if !design_path.is_file() {
            return Err(input(format!(
                "{origin}: design: cannot read {}: no such file",
                design_path.display()
            )));
        }
        let loaded = design::load(&design_path)?;
        let mut d = loaded.design.clone();
        d.published = None;
        Self::build(file, &origin, d, loaded.transmission)
    }

    /// The sweep a manifest describes; `origin` names the manifest in errors.
    pub fn from_manifest(m: Manifest, origin: &str) -> anyhow::Result<Self> {
        if m.format_version != FORMAT_VERSION {
            return Err(input(format!(
                "{origin}: format_version: {}, this hmcvt reads {FORMAT_VERSION}",
                m.format_version
            )));
        }
        let s = Self::build(m.sweep, origin, m.design, m.transmission)?;
        if s.hash != m.hash {
            return Err(input(format!(
                "{origin}: hash: {} does not match the manifest's content ({}): the file was edited, or it was written by another version of hmcvt",
                m.hash, s.hash
            )));
        }
        Ok(s)
    }

    fn build(
        file: SweepFile,
        origin: &str,
        mut design: Design,
        transmission: Transmission,
    ) -> anyhow::Result<Self> {
        if design.noise.is_some() {
            return Err(input(format!(
                "{origin}: design: {} declares noise; a sweep's noise replicates go in the sweep file's \"noise\"",
                file.design
            )));
        }
        // Rebuild the design from its canonical form, so that `sweep` and
        // `merge` analyse exactly the same thing.
        design.transmission = TransmissionRef::Path("manifest:transmission".into());
        let text = serde_json::to_string(&design)?;
        let t_text = serde_json::to_string(&transmission)?;
        let design_origin = format!("{origin}: design {}", file.design);
        let loaded = design::parse(&text, &design_origin, |_, _| {
            Ok((format!("{origin}: transmission"), t_text.clone()))
        })?;
        if !loaded.orthogonal {
            return Err(input(format!(
                "{origin}: design: the runs of {} are not an orthogonal array; a sweep analyses each condition's array",
                file.design
            )));
        }
        file::validate(&file, origin, &loaded.transmission, loaded.runs.len())?;
        let conditions = file.grid.iter().map(|a| a.values.len()).product::<usize>();
        let (replicates, noise) = match &file.noise {
            None => (1, vec![Vec::new()]),
            Some(n) => (n.replicates, draws(n)),
        };
        let design_runs = loaded.runs.len();
        let mut sweep = Self {
            file,
            loaded,
            conditions,
            replicates,
            design_runs,
            noise,
            hash: String::new(),
        };
        sweep.hash = sweep.compute_hash()?;
        Ok(sweep)
    }

    /// Total runs.
    pub fn runs(&self) -> u64 {
        (self.conditions * self.replicates * self.design_runs) as u64
    }

    /// The manifest of this sweep.
    pub fn manifest(&self) -> Manifest {
        Manifest {
            format_version: FORMAT_VERSION,
            kind: "hmcvt-sweep-manifest".into(),
            hash: self.hash.clone(),
            runs: self.runs(),
            sweep: self.file.clone(),
            design: self.loaded.design.clone(),
            transmission: self.loaded.transmission.clone(),
        }
    }

    fn compute_hash(&self) -> anyhow::Result<String> {
        let mut h = Fnv::new();
        h.write(b"hmcvt sweep manifest\n");
        h.write(FORMAT_VERSION.to_string().as_bytes());
        h.write(b"\n");
        // The release: shards of two releases (two simulators) never mix.
        h.write(env!("CARGO_PKG_VERSION").as_bytes());
        h.write(b"\n");
        h.write(serde_json::to_string(&self.file)?.as_bytes());
        h.write(b"\n");
        h.write(serde_json::to_string(&self.loaded.design)?.as_bytes());
        h.write(b"\n");
        h.write(serde_json::to_string(&self.loaded.transmission)?.as_bytes());
        h.write(b"\n");
        // In id order, one point per (condition, replicate).
        let mut id = 0;
        for c in 0..self.conditions {
            for r in 0..self.replicates {
                let p = self.point(c, r);
                for _ in 0..self.design_runs {
                    h.write(serde_json::to_string(&self.spec_with(id, &p))?.as_bytes());
                    h.write(b"\n");
                    id += 1;
                }
            }
        }
        Ok(format!("{:016x}", h.0))
    }

    /// (condition, replicate, 1-based design run) of an id.
    pub fn split(&self, id: u64) -> (usize, usize, usize) {
        let k = (id % self.design_runs as u64) as usize;
        let t = id / self.design_runs as u64;
        let r = (t % self.replicates as u64) as usize;
        let c = (t / self.replicates as u64) as usize;
        (c, r, k + 1)
    }

    /// The index of every axis at a condition.
    pub fn axis_indices(&self, condition: usize) -> Vec<usize> {
        let mut idx = vec![0; self.file.grid.len()];
        let mut rest = condition;
        for (a, axis) in self.file.grid.iter().enumerate().rev() {
            idx[a] = rest % axis.values.len();
            rest /= axis.values.len();
        }
        idx
    }

    /// The value of every axis at a condition.
    pub fn axis_values(&self, condition: usize) -> Vec<f64> {
        self.axis_indices(condition)
            .iter()
            .zip(&self.file.grid)
            .map(|(&i, a)| a.values[i])
            .collect()
    }

    /// The parameters of a (condition, replicate).
    pub fn point(&self, condition: usize, replicate: usize) -> Point {
        let t = &self.loaded.transmission;
        let mut p = Point::new(self.loaded.design.condition, t);
        let grid = self
            .file
            .grid
            .iter()
            .zip(self.axis_values(condition))
            .map(|(a, v)| (a.parameter, &a.clutches, &a.bodies, v, false));
        let noise = self.file.noise.iter().flat_map(|n| {
            n.factors
                .iter()
                .zip(&self.noise[replicate])
                .map(|(f, &v)| (f.parameter, &f.clutches, &f.bodies, v, true))
        });
        for (param, clutches, bodies, v, offset) in grid.chain(noise) {
            p.set(t, param, clutches, bodies, v, offset);
        }
        p
    }

    /// The plan of run `id` (which must be below [`Sweep::runs`]).
    pub fn spec(&self, id: u64) -> RunSpec {
        let (c, r, _) = self.split(id);
        self.spec_with(id, &self.point(c, r))
    }

    /// [`Sweep::spec`] with the point of the run's (condition, replicate).
    fn spec_with(&self, id: u64, p: &Point) -> RunSpec {
        let (c, r, k) = self.split(id);
        let t = &self.loaded.transmission;
        let not_one = |names: &mut dyn Iterator<Item = &String>, f: &[f64]| {
            names
                .zip(f)
                .filter(|(_, v)| **v != 1.0)
                .map(|(n, v)| (n.clone(), *v))
                .collect()
        };
        RunSpec {
            id,
            condition: c,
            replicate: r,
            run: k,
            levels: self.loaded.runs[k - 1].levels.clone(),
            operating: OperatingCondition {
                engine_speed_rpm: p.operating.engine_speed_rpm,
                load_torque_nm: p.operating.load_torque_nm,
                main_pressure_bar: p.operating.main_pressure_bar,
                speed_valve_flow_l_min: p.operating.speed_valve_flow_l_min,
            },
            kappa_scale: not_one(&mut t.clutches.iter().map(|c| &c.name), &p.kappa),
            mu_scale: not_one(&mut t.clutches.iter().map(|c| &c.name), &p.mu),
            inertia_scale: not_one(&mut t.bodies.iter().map(|b| &b.name), &p.inertia),
        }
    }
}
