//! Every embedded design on the models `hmcvt reproduce` compares: the
//! calibrated one ("this model"), the uncalibrated reference and the first
//! calibration (the held-out figures).

use hmcvt_sim::Transmission;

use crate::commands::run::continuous::{self, ContinuousDone};
use crate::commands::run::{DesignRun, Missing, RunConfig, run_design};
use crate::contract::run::RunReport;
use crate::input::design::Loaded;
use crate::input::design::continuous::{
    LoadedContinuous, is_continuous, parse as parse_continuous,
};
use crate::input::embedded;
use crate::output;

/// One design's results.
pub enum Done {
    /// An array or explicit-run design: on the calibrated model, and its
    /// reports on the other models.
    Runs(Box<Loaded>, Box<DesignRun>, Box<Beside>),
    /// A continuous run (calibrated model).
    Continuous(Box<LoadedContinuous>, Box<ContinuousDone>),
}

/// A design's reports on the models shown beside the calibrated one.
pub struct Beside {
    /// On the uncalibrated reference (`designs/hmcvt-reference.json`).
    pub reference: RunReport,
    /// On the first calibration's model, fitted to Tables 3–7 only
    /// (`designs/calibration/f2n-f3p.transmission.json`): the held-out figures.
    pub fit: RunReport,
}

/// The models `hmcvt reproduce` compares, from the embedded files.
pub struct Models {
    /// "This model": the final calibration (`designs/hmcvt-calibrated.json`).
    pub calibrated: Transmission,
    /// The uncalibrated reference.
    pub reference: Transmission,
    /// Calibrated on the F2(N) → F3(P) simulations only (validation).
    pub fit: Transmission,
}

impl Models {
    /// The embedded models.
    pub fn embedded() -> anyhow::Result<Self> {
        let t = |path: &str| -> anyhow::Result<Transmission> {
            let text =
                embedded::text(path).ok_or_else(|| anyhow::anyhow!("{path} is not embedded"))?;
            Transmission::from_json(text).map_err(|e| anyhow::anyhow!("{path}: {e}"))
        };
        Ok(Self {
            calibrated: t(embedded::CALIBRATED)?,
            reference: Transmission::reference(),
            fit: t(embedded::FIT)?,
        })
    }
}

/// Runs every embedded design with `jobs` threads (0: one per core).
pub fn run_all(jobs: usize, progress: &dyn Fn(&str)) -> anyhow::Result<Vec<Done>> {
    let models = Models::embedded()?;
    let mut out = Vec::new();
    for path in embedded::DESIGNS {
        progress(path);
        let text = embedded::text(path).expect("DESIGNS lists embedded files");
        if is_continuous(text) {
            let mut loaded = parse_continuous(text, path, |p, r| embedded::resolve(path, p, r))?;
            loaded.transmission = models.calibrated.clone();
            let done = continuous::run(&loaded);
            out.push(Done::Continuous(Box::new(loaded), Box::new(done)));
        } else {
            let mut loaded = embedded::load(path)?;
            let on = |loaded: &mut Loaded, t: &Transmission, trace: bool| {
                loaded.transmission = t.clone();
                let cfg = RunConfig {
                    jobs,
                    trace_rate_hz: trace.then_some(output::TRACE_RATE_HZ),
                    missing: Missing::Skip,
                    pooling: None,
                };
                run_design(loaded, &cfg)
            };
            let reference = on(&mut loaded, &models.reference, false)?.report;
            let fit = on(&mut loaded, &models.fit, false)?.report;
            let done = on(&mut loaded, &models.calibrated, true)?;
            out.push(Done::Runs(
                Box::new(loaded),
                Box::new(done),
                Box::new(Beside { reference, fit }),
            ));
        }
    }
    Ok(out)
}
