//! Design files (`designs/*.json`): load, validate, expand into runs.
//!
//! A design says which shift is studied under which operating condition,
//! which clutches switch together as one factor and at which level times,
//! which clutches are commanded at fixed times, which runs are made (an
//! orthogonal array by name, or explicit runs), which shift-quality indices
//! are analysed with which goal and weight, and optionally what the study
//! published for it. The format is documented in `docs/design.md` and its
//! JSON Schema is printed by `hmcvt schema`.
//!
//! Every error names the file and the place in it, as a JSON path:
//! `designs/x.json: factors[2].clutches[0]: unknown clutch "C9"`.

use std::collections::BTreeMap;
use std::path::Path;

use hmcvt_doe::{Column, OrthogonalArray};
use hmcvt_sim::{Transmission, domain};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::error::{InputError, input};
use crate::json_input::{is_file_name, num, one_line};
use crate::published::Published;
use crate::responses::Responses;

/// A design file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Design {
    /// Short name, used for report file names (`reports/<name>.json`).
    pub name: String,
    /// One-line title.
    pub title: String,
    /// Longer description.
    #[serde(default)]
    pub description: String,
    /// The shift studied.
    pub shift: ShiftSpec,
    /// Operating condition of every run.
    pub condition: Condition,
    /// The transmission: the embedded reference (default) or a file.
    #[serde(default)]
    pub transmission: TransmissionRef,
    /// Which runs are made.
    pub experiment: Experiment,
    /// The factors, in array column order.
    pub factors: Vec<FactorSpec>,
    /// Labels of blank columns, after the factors.
    #[serde(default)]
    pub blank_columns: Vec<String>,
    /// Clutches commanded at the same time in every run.
    #[serde(default)]
    pub fixed: Vec<FixedCommand>,
    /// The indices analysed, in report order.
    pub indices: Vec<IndexSpec>,
    /// A run ends at the latest this long after its last command, s (it
    /// ends earlier once settled). Default: the simulator's.
    #[serde(default)]
    pub horizon_after_last_command_s: Option<f64>,
    /// Solver settings that differ from the simulator's defaults.
    #[serde(default)]
    pub solver: Option<SolverSpec>,
    /// What the study published for this design.
    #[serde(default)]
    pub published: Option<PublishedFigures>,
}

/// Solver settings of a design; each one left out keeps the simulator's
/// default (docs/model.md).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SolverSpec {
    /// Relative tolerance of the step-size control.
    #[serde(default)]
    pub rtol: Option<f64>,
    /// Absolute tolerance of the step-size control.
    #[serde(default)]
    pub atol: Option<f64>,
    /// Largest step, s.
    #[serde(default)]
    pub h_max_s: Option<f64>,
    /// Most accepted steps in one phase (between two events) before the run
    /// is given up as failed.
    #[serde(default)]
    pub max_steps_per_phase: Option<usize>,
}

/// A shift: from one range of the transmission to another.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ShiftSpec {
    /// Range before the shift, e.g. `F2(N)`.
    pub from: String,
    /// Range after the shift, e.g. `F3(P)`.
    pub to: String,
}

/// Operating condition, in the study's units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Condition {
    /// Engine governor set speed, r/min.
    #[schemars(range(min = domain::SET_SPEED.min, max = domain::SET_SPEED.max))]
    pub engine_speed_rpm: f64,
    /// Load torque at the output shaft, N·m (at least 1: the load
    /// coefficient γ divides by it).
    #[schemars(range(
        min = domain::LOAD_TORQUE_FOR_INDICES.min,
        max = domain::LOAD_TORQUE_FOR_INDICES.max
    ))]
    pub load_torque_nm: f64,
    /// Main circuit pressure (the clutches' maximum pressure), bar.
    #[schemars(range(min = domain::MAIN_PRESSURE.min, max = domain::MAIN_PRESSURE.max))]
    pub main_pressure_bar: f64,
    /// Speed-valve flow that fills the clutches, L/min.
    #[schemars(range(min = domain::VALVE_FLOW.min, max = domain::VALVE_FLOW.max))]
    pub speed_valve_flow_l_min: f64,
}

impl From<Condition> for hmcvt_sim::OperatingCondition {
    fn from(c: Condition) -> Self {
        Self {
            engine_speed_rpm: c.engine_speed_rpm,
            load_torque_nm: c.load_torque_nm,
            main_pressure_bar: c.main_pressure_bar,
            speed_valve_flow_l_min: c.speed_valve_flow_l_min,
        }
    }
}

/// Where the transmission description comes from.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum TransmissionRef {
    /// The reference layout compiled into the tool (`designs/hmcvt-reference.json`).
    #[default]
    Embedded,
    /// A transmission file, relative to the design file.
    Path(String),
}

impl TransmissionRef {
    /// The transmission it names; `read(place, rel)` reads a file relative
    /// to the design.
    pub fn load(
        &self,
        read: &impl Fn(&str, &str) -> anyhow::Result<(String, String)>,
    ) -> anyhow::Result<Transmission> {
        match self {
            TransmissionRef::Embedded => Ok(Transmission::reference()),
            TransmissionRef::Path(p) => {
                let (name, t) = read("transmission.path", p)?;
                Transmission::from_json(&t).map_err(|e| input(format!("{name}: {e}")))
            }
        }
    }
}

/// Reads and checks a transmission file named on the command line.
pub fn load_transmission(path: &Path) -> anyhow::Result<Transmission> {
    let name = path.display().to_string();
    let text =
        std::fs::read_to_string(path).map_err(|e| input(format!("{name}: cannot read: {e}")))?;
    Transmission::from_json(&text).map_err(|e| input(one_line(&format!("{name}: {e}"))))
}

/// The runs of an experiment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Experiment {
    /// An orthogonal array by name (`L9`); factors and blank columns take its
    /// columns in order.
    Array(String),
    /// Explicit runs: the 1-based level of every factor in each run.
    Runs(Vec<Vec<usize>>),
}

/// A factor: clutches that switch together, and the time of each level.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FactorSpec {
    /// Label in schemes, a run of letters (`A`).
    pub label: String,
    /// Name in sequences (`group 1`).
    pub name: String,
    /// The clutches commanded at this factor's time.
    pub clutches: Vec<String>,
    /// Command time of each level, s on the study's clock.
    pub level_times_s: Vec<f64>,
}

/// Clutches commanded at one fixed time in every run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FixedCommand {
    /// The clutches.
    pub clutches: Vec<String>,
    /// Command time, s on the study's clock.
    pub time_s: f64,
}

/// A shift-quality index to analyse.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct IndexSpec {
    /// Name in tables (`I`).
    pub name: String,
    /// What is measured.
    pub quantity: Quantity,
    /// What is best.
    #[serde(default)]
    pub goal: GoalSpec,
    /// Weight in the comprehensive balance.
    #[serde(default = "one")]
    pub weight: f64,
}

fn one() -> f64 {
    1.0
}

/// A measured quantity of a shift.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// Index I: output speed drop δ, % (signed: negative when the speed rises).
    SpeedDropPercent,
    /// Index II: dynamic load coefficient γ = T_max / T_stable.
    LoadCoefficient,
    /// Index III: maximum impact of the HM power output shaft.
    HmShaftImpact,
    /// Index IV: maximum impact of the output shaft.
    OutputImpact,
    /// Shift time, s.
    ShiftTimeS,
    /// Lowest output speed, r/min.
    MinOutputSpeedRpm,
    /// Highest output torque, N·m.
    MaxOutputTorqueNm,
    /// Friction work of all clutches, J.
    FrictionWorkJ,
}

/// Goal of an index.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum GoalSpec {
    /// Smaller is better (the default, and the study's for every index).
    #[default]
    Smaller,
    /// Larger is better.
    Larger,
    /// Nominal is best, with its target.
    Nominal(f64),
}

impl From<GoalSpec> for hmcvt_doe::Goal {
    fn from(g: GoalSpec) -> Self {
        match g {
            GoalSpec::Smaller => Self::SmallerIsBetter,
            GoalSpec::Larger => Self::LargerIsBetter,
            GoalSpec::Nominal(target) => Self::NominalIsBest { target },
        }
    }
}

/// What the study published for a design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PublishedFigures {
    /// Where the figures come from (`Tables 3-6`).
    pub source: String,
    /// The study's responses: a response CSV (as `hmcvt analyze` reads),
    /// relative to the design file, one row per run.
    #[serde(default)]
    pub responses_file: Option<String>,
    /// The study's range analysis (K, R, schemes, intervals): a
    /// published-figures file (docs/analyze.md), relative to the design file.
    #[serde(default)]
    pub analysis_file: Option<String>,
    /// Other printed figures per run (`min_output_speed_rpm`, …), run order.
    #[serde(default)]
    pub run_figures: Vec<BTreeMap<String, f64>>,
    /// The study's conclusion as a switching sequence (`C2, C8 → C4 → C5`).
    #[serde(default)]
    pub sequence: Option<String>,
    /// The run the study found best (1-based).
    #[serde(default)]
    pub best_run: Option<usize>,
    /// Anything else worth saying beside the figures.
    #[serde(default)]
    pub notes: Vec<String>,
    /// Inconsistencies in the study's own figures for this design
    /// (`paper.md` §6), for the list of the study's errors.
    #[serde(default)]
    pub inconsistencies: Vec<String>,
}

/// One run of a design, ready to simulate.
#[derive(Debug, Clone, PartialEq)]
pub struct RunPlan {
    /// 1-based run number.
    pub run: usize,
    /// 1-based level of every factor.
    pub levels: Vec<usize>,
    /// Command time of every switching clutch, s on the study's clock,
    /// in the transmission's clutch order.
    pub commands: Vec<(String, f64)>,
}

/// A loaded, validated design with its array and runs.
#[derive(Debug, Clone)]
pub struct Loaded {
    /// The design as written.
    pub design: Design,
    /// The file it came from, as given.
    pub origin: String,
    /// The transmission it runs on.
    pub transmission: Transmission,
    /// The array of its runs (for explicit runs: the runs as an array).
    pub array: OrthogonalArray,
    /// Factor and blank columns of the array.
    pub columns: Vec<Column>,
    /// Whether the array is orthogonal (explicit runs may not be).
    pub orthogonal: bool,
    /// Every run.
    pub runs: Vec<RunPlan>,
    /// The study's responses, when the design names them.
    pub published_responses: Option<Responses>,
    /// The study's range analysis, when the design names it.
    pub published_analysis: Option<Published>,
}

/// Reads and validates a design file. Files it names (a transmission, the
/// study's responses and analysis) are read relative to it.
pub fn load(path: &Path) -> anyhow::Result<Loaded> {
    let (origin, text) = read_design(path)?;
    parse(&text, &origin, reader(path, &origin))
}

/// A design file of either kind.
pub enum AnyDesign {
    /// Runs of an array or explicit runs.
    Runs(Box<Loaded>),
    /// One continuous run ([`crate::continuous_design`]).
    Continuous(Box<crate::continuous_design::LoadedContinuous>),
}

/// Reads and validates a design file of either kind.
pub fn load_any(path: &Path) -> anyhow::Result<AnyDesign> {
    let (origin, text) = read_design(path)?;
    if crate::continuous_design::is_continuous(&text) {
        crate::continuous_design::parse(&text, &origin, reader(path, &origin))
            .map(|l| AnyDesign::Continuous(Box::new(l)))
    } else {
        parse(&text, &origin, reader(path, &origin)).map(|l| AnyDesign::Runs(Box::new(l)))
    }
}

fn read_design(path: &Path) -> anyhow::Result<(String, String)> {
    let origin = path.display().to_string();
    let text = crate::input_file::read_text(path, &origin)?;
    Ok((origin, text))
}

/// Reads the files a design (or any input file) at `path` refers to,
/// relative to it: `read(place, relative_path)` gives the file's name and
/// text, or the input error `{origin}: {place}: cannot read …`.
pub fn reader(
    path: &Path,
    origin: &str,
) -> impl Fn(&str, &str) -> anyhow::Result<(String, String)> + use<> {
    let base = path.parent().unwrap_or(Path::new(".")).to_path_buf();
    let origin = origin.to_string();
    move |place, rel| {
        let p = base.join(rel);
        crate::input_file::read_limited(&p, crate::input_file::MAX_INPUT_BYTES)
            .map(|t| (p.display().to_string(), t))
            .map_err(|e| {
                input(format!(
                    "{origin}: {place}: cannot read {}: {e}",
                    p.display()
                ))
            })
    }
}

/// Parses and validates design text; `origin` names it in errors and
/// `read(place, relative_path)` returns the name and text of a file the
/// design refers to.
///
/// Every error is one line: control characters of names quoted from the
/// file (`"C\n9"`) are escaped.
pub fn parse(
    text: &str,
    origin: &str,
    read: impl Fn(&str, &str) -> anyhow::Result<(String, String)>,
) -> anyhow::Result<Loaded> {
    parse_inner(text, origin, read).map_err(|e| match e.downcast_ref::<InputError>() {
        Some(InputError(m)) if m.contains(char::is_control) => input(one_line(m)),
        _ => e,
    })
}

fn parse_inner(
    text: &str,
    origin: &str,
    read: impl Fn(&str, &str) -> anyhow::Result<(String, String)>,
) -> anyhow::Result<Loaded> {
    let design: Design = crate::json_input::deserialize(text, origin)?;
    let transmission = design.transmission.load(&read)?;
    let mut loaded = validate(design, origin, transmission)?;
    if let Some(p) = loaded.design.published.clone() {
        if let Some(f) = &p.responses_file {
            let (name, t) = read("published.responses_file", f)?;
            let r = loaded
                .responses(&t, &name)?
                .map_err(|e| input(format!("{origin}: published.responses_file: {e}")))?;
            loaded.published_responses = Some(r);
        }
        if let Some(f) = &p.analysis_file {
            let (name, t) = read("published.analysis_file", f)?;
            let a = crate::published::parse(&t, &name)?;
            if let Some((i, ix)) = a
                .indices
                .iter()
                .enumerate()
                .find(|(_, ix)| !loaded.design.indices.iter().any(|d| d.name == ix.name))
            {
                return Err(input(format!(
                    "{origin}: published.analysis_file: indices[{i}].name \"{}\" of {name} is not an index of the design",
                    crate::json_input::cell(&ix.name)
                )));
            }
            loaded.published_analysis = Some(a);
        }
    }
    Ok(loaded)
}

fn validate(design: Design, origin: &str, transmission: Transmission) -> anyhow::Result<Loaded> {
    let bad = |place: &str, msg: String| input(format!("{origin}: {place}: {msg}"));
    if !is_file_name(&design.name) {
        return Err(bad(
            "name",
            format!(
                "\"{}\" must be letters, digits, '-' or '_' (it names report files)",
                design.name
            ),
        ));
    }
    check_positive(&design, origin)?;
    let range = |place: &str, name: &str| {
        transmission
            .ranges
            .iter()
            .find(|r| r.name == name)
            .ok_or_else(|| {
                let known: Vec<&str> = transmission
                    .ranges
                    .iter()
                    .map(|r| r.name.as_str())
                    .collect();
                bad(
                    place,
                    format!("unknown range \"{name}\" (known: {})", known.join(", ")),
                )
            })
    };
    let from = range("shift.from", &design.shift.from)?;
    let to = range("shift.to", &design.shift.to)?;
    if from.name == to.name {
        return Err(bad("shift.to", "is the same range as shift.from".into()));
    }
    // The clutches whose state differs between the ranges: each needs one
    // command time, and only they may be commanded.
    let switching: Vec<&str> = transmission
        .clutches
        .iter()
        .map(|c| c.name.as_str())
        .filter(|c| from.engaged.iter().any(|e| e == c) != to.engaged.iter().any(|e| e == c))
        .collect();
    let mut commanded: BTreeMap<String, String> = BTreeMap::new();
    let mut claim = |place: String, clutch: &str| -> anyhow::Result<()> {
        if !transmission.clutches.iter().any(|c| c.name == clutch) {
            let known: Vec<&str> = transmission
                .clutches
                .iter()
                .map(|c| c.name.as_str())
                .collect();
            return Err(bad(
                &place,
                format!("unknown clutch \"{clutch}\" (known: {})", known.join(", ")),
            ));
        }
        if !switching.contains(&clutch) {
            return Err(bad(
                &place,
                format!(
                    "clutch {clutch} does not switch in {} → {}",
                    design.shift.from, design.shift.to
                ),
            ));
        }
        if let Some(prev) = commanded.insert(clutch.to_string(), place.clone()) {
            return Err(bad(
                &place,
                format!("clutch {clutch} is already commanded by {prev}"),
            ));
        }
        Ok(())
    };
    for (i, f) in design.factors.iter().enumerate() {
        if f.clutches.is_empty() {
            return Err(bad(
                &format!("factors[{i}].clutches"),
                "names no clutch".into(),
            ));
        }
        for (j, c) in f.clutches.iter().enumerate() {
            claim(format!("factors[{i}].clutches[{j}]"), c)?;
        }
    }
    for (i, f) in design.fixed.iter().enumerate() {
        for (j, c) in f.clutches.iter().enumerate() {
            claim(format!("fixed[{i}].clutches[{j}]"), c)?;
        }
    }
    if let Some(missing) = switching.iter().find(|c| !commanded.contains_key(**c)) {
        return Err(bad(
            "factors",
            format!(
                "clutch {missing} switches in {} → {} but has no command time (add it to a factor or to fixed)",
                design.shift.from, design.shift.to
            ),
        ));
    }
    if design.factors.is_empty() {
        return Err(bad("factors", "a design needs at least one factor".into()));
    }
    let mut labels: Vec<&str> = Vec::new();
    for (i, f) in design.factors.iter().enumerate() {
        if f.label.is_empty() || !f.label.chars().all(char::is_alphabetic) {
            return Err(bad(
                &format!("factors[{i}].label"),
                format!("\"{}\" must be a run of letters", f.label),
            ));
        }
        if labels.contains(&f.label.as_str()) {
            return Err(bad(
                &format!("factors[{i}].label"),
                format!("\"{}\" is used twice", f.label),
            ));
        }
        labels.push(&f.label);
        if !is_name(&f.name) {
            return Err(bad(
                &format!("factors[{i}].name"),
                format!("\"{}\" {NAME_RULE}", f.name),
            ));
        }
        if f.level_times_s.len() < 2 {
            return Err(bad(
                &format!("factors[{i}].level_times_s"),
                "needs at least 2 levels".into(),
            ));
        }
        // Levels are stored as u8 in the array: more would wrap around.
        if f.level_times_s.len() > usize::from(u8::MAX) {
            return Err(bad(
                &format!("factors[{i}].level_times_s"),
                format!("{} levels, at most 255", f.level_times_s.len()),
            ));
        }
    }
    for (i, b) in design.blank_columns.iter().enumerate() {
        if b.is_empty() || !b.chars().all(char::is_alphabetic) || labels.contains(&b.as_str()) {
            return Err(bad(
                &format!("blank_columns[{i}]"),
                format!("\"{b}\" must be a new run of letters"),
            ));
        }
        labels.push(b);
    }
    if design.indices.is_empty() {
        return Err(bad("indices", "a design needs at least one index".into()));
    }
    for (i, ix) in design.indices.iter().enumerate() {
        if !is_name(&ix.name) {
            return Err(bad(
                &format!("indices[{i}].name"),
                format!("\"{}\" {NAME_RULE}", ix.name),
            ));
        }
        if design.indices[..i].iter().any(|o| o.name == ix.name) {
            return Err(bad(
                &format!("indices[{i}].name"),
                format!("\"{}\" is used twice", ix.name),
            ));
        }
    }

    let (array, orthogonal) = match &design.experiment {
        Experiment::Array(name) => {
            let a = hmcvt_doe::named(name).map_err(|e| bad("experiment.array", e.to_string()))?;
            let wanted = design.factors.len() + design.blank_columns.len();
            if wanted > a.columns() {
                return Err(bad(
                    "factors",
                    format!(
                        "{} factors and {} blank columns, but {} has only {} columns",
                        design.factors.len(),
                        design.blank_columns.len(),
                        a.name(),
                        a.columns()
                    ),
                ));
            }
            for (i, f) in design.factors.iter().enumerate() {
                if f.level_times_s.len() != a.level_count(i) {
                    return Err(bad(
                        &format!("factors[{i}].level_times_s"),
                        format!(
                            "{} times, but column {} of {} has {} levels",
                            f.level_times_s.len(),
                            i + 1,
                            a.name(),
                            a.level_count(i)
                        ),
                    ));
                }
            }
            let cols: Vec<usize> = (0..wanted).collect();
            let a = a
                .select_columns(&cols)
                .map_err(|e| bad("experiment.array", e.to_string()))?;
            (a, true)
        }
        Experiment::Runs(runs) => {
            if !design.blank_columns.is_empty() {
                return Err(bad(
                    "blank_columns",
                    "explicit runs have no blank columns".into(),
                ));
            }
            if runs.is_empty() {
                return Err(bad("experiment.runs", "no runs".into()));
            }
            let mut rows = Vec::with_capacity(runs.len());
            for (r, run) in runs.iter().enumerate() {
                if run.len() != design.factors.len() {
                    return Err(bad(
                        &format!("experiment.runs[{r}]"),
                        format!("{} levels for {} factors", run.len(), design.factors.len()),
                    ));
                }
                let mut row = Vec::with_capacity(run.len());
                for (i, (&l, f)) in run.iter().zip(&design.factors).enumerate() {
                    if l == 0 || l > f.level_times_s.len() {
                        return Err(bad(
                            &format!("experiment.runs[{r}][{i}]"),
                            format!(
                                "level {l}, but factor {} has levels 1 to {}",
                                f.label,
                                f.level_times_s.len()
                            ),
                        ));
                    }
                    row.push((l - 1) as u8);
                }
                rows.push(row);
            }
            let levels: Vec<u8> = design
                .factors
                .iter()
                .map(|f| f.level_times_s.len().min(255) as u8)
                .collect();
            let a = OrthogonalArray::from_rows(format!("{} runs", runs.len()), levels, &rows)
                .map_err(|e| bad("experiment.runs", e.to_string()))?;
            let orthogonal = a.verify_strength2().is_ok();
            (a, orthogonal)
        }
    };
    let factors: Vec<(String, String)> = design
        .factors
        .iter()
        .map(|f| (f.label.clone(), f.name.clone()))
        .collect();
    let columns = hmcvt_doe::assign::assign_in_order(&array, &factors, &design.blank_columns)
        .map_err(|e| bad("factors", e.to_string()))?;
    let runs: Vec<RunPlan> = (0..array.runs())
        .map(|r| {
            let levels: Vec<usize> = (0..design.factors.len())
                .map(|c| array.level(r, c) + 1)
                .collect();
            plan(&design, &transmission, r + 1, levels)
        })
        .collect();
    if let Some(p) = &design.published {
        check_published(p, array.runs(), origin)?;
    }
    Ok(Loaded {
        design,
        origin: origin.to_string(),
        transmission,
        array,
        columns,
        orthogonal,
        runs,
        published_responses: None,
        published_analysis: None,
    })
}

const NAME_RULE: &str = "must be a non-empty name without control characters";

/// A factor or index name: it appears in tables, sequences and CSV headers.
fn is_name(s: &str) -> bool {
    !s.trim().is_empty() && !s.contains(char::is_control)
}

fn check_positive(design: &Design, origin: &str) -> anyhow::Result<()> {
    let c = &design.condition;
    let checks = [
        ("condition.engine_speed_rpm", c.engine_speed_rpm, true),
        ("condition.load_torque_nm", c.load_torque_nm, false),
        ("condition.main_pressure_bar", c.main_pressure_bar, true),
        (
            "condition.speed_valve_flow_l_min",
            c.speed_valve_flow_l_min,
            true,
        ),
    ];
    for (place, v, strictly) in checks {
        if !v.is_finite() || v < 0.0 || (strictly && v == 0.0) {
            let want = if strictly {
                "a finite number > 0"
            } else {
                "a finite number ≥ 0"
            };
            return Err(input(format!(
                "{origin}: {place}: {} is not {want}",
                num(v)
            )));
        }
    }
    hmcvt_sim::domain::check_condition_for_indices(&(*c).into()).map_err(|e| {
        input(format!(
            "{origin}: condition.{}",
            crate::error::sim_place(&e)
        ))
    })?;
    let time = |place: String, t: f64| {
        if t.is_finite() && (0.0..=1e4).contains(&t) {
            Ok(())
        } else {
            Err(input(format!(
                "{origin}: {place}: {} is not a time between 0 and 10000 s",
                num(t)
            )))
        }
    };
    for (i, f) in design.factors.iter().enumerate() {
        for (j, &t) in f.level_times_s.iter().enumerate() {
            time(format!("factors[{i}].level_times_s[{j}]"), t)?;
        }
    }
    for (i, f) in design.fixed.iter().enumerate() {
        time(format!("fixed[{i}].time_s"), f.time_s)?;
    }
    if let Some(h) = design.horizon_after_last_command_s
        && !(h.is_finite() && h > 0.0 && h <= 600.0)
    {
        return Err(input(format!(
            "{origin}: horizon_after_last_command_s: {} is not a duration between 0 and 600 s",
            num(h)
        )));
    }
    if let Some(sv) = &design.solver {
        for (place, v, lo, hi) in [
            ("solver.rtol", sv.rtol, 1e-14, 0.1),
            ("solver.atol", sv.atol, 1e-14, 1.0),
            ("solver.h_max_s", sv.h_max_s, 1e-9, 1.0),
        ] {
            if let Some(v) = v
                && !(v.is_finite() && (lo..=hi).contains(&v))
            {
                return Err(input(format!(
                    "{origin}: {place}: {} is not between {} and {}",
                    num(v),
                    num(lo),
                    num(hi)
                )));
            }
        }
        if sv.max_steps_per_phase == Some(0) {
            return Err(input(format!(
                "{origin}: solver.max_steps_per_phase: must be at least 1"
            )));
        }
    }
    for (i, ix) in design.indices.iter().enumerate() {
        if !ix.weight.is_finite() || ix.weight < 0.0 {
            return Err(input(format!(
                "{origin}: indices[{i}].weight: {} is not a weight ≥ 0",
                num(ix.weight)
            )));
        }
        if let GoalSpec::Nominal(t) = ix.goal
            && !t.is_finite()
        {
            return Err(input(format!(
                "{origin}: indices[{i}].goal.nominal: {} is not finite",
                num(t)
            )));
        }
    }
    Ok(())
}

fn check_published(p: &PublishedFigures, runs: usize, origin: &str) -> anyhow::Result<()> {
    let bad = |place: &str, msg: String| input(format!("{origin}: published.{place}: {msg}"));
    if !p.run_figures.is_empty() && p.run_figures.len() != runs {
        return Err(bad(
            "run_figures",
            format!("{} entries for {runs} runs", p.run_figures.len()),
        ));
    }
    for (r, figs) in p.run_figures.iter().enumerate() {
        if let Some((k, v)) = figs.iter().find(|(_, v)| !v.is_finite()) {
            return Err(bad(
                &format!("run_figures[{r}].{k}"),
                format!("{} is not finite", num(*v)),
            ));
        }
    }
    if let Some(b) = p.best_run
        && (b == 0 || b > runs)
    {
        return Err(bad(
            "best_run",
            format!("run {b} does not exist (1 to {runs})"),
        ));
    }
    Ok(())
}

/// The plan of a run at 1-based factor `levels` (which must be in range).
fn plan(design: &Design, transmission: &Transmission, run: usize, levels: Vec<usize>) -> RunPlan {
    let mut times: BTreeMap<&str, f64> = BTreeMap::new();
    for (f, &l) in design.factors.iter().zip(&levels) {
        for c in &f.clutches {
            times.insert(c, f.level_times_s[l - 1]);
        }
    }
    for f in &design.fixed {
        for c in &f.clutches {
            times.insert(c, f.time_s);
        }
    }
    let commands = transmission
        .clutches
        .iter()
        .filter_map(|c| times.get(c.name.as_str()).map(|&t| (c.name.clone(), t)))
        .collect();
    RunPlan {
        run,
        levels,
        commands,
    }
}

impl Loaded {
    /// Parses a response CSV (`name`, text `t`) for this design: one row per
    /// run, every column an index of the design. A CSV error is the input
    /// error of [`crate::responses::parse_csv`]; a mismatch with the design
    /// is the inner `Err`, a message without the place (the caller names it).
    pub fn responses(&self, t: &str, name: &str) -> anyhow::Result<Result<Responses, String>> {
        let r = crate::responses::parse_csv(t, name)?;
        if r.runs() != self.runs.len() {
            return Ok(Err(format!(
                "{name} has {} data rows, but the design has {} runs",
                r.runs(),
                self.runs.len()
            )));
        }
        if let Some(n) = r
            .names
            .iter()
            .find(|n| !self.design.indices.iter().any(|i| &i.name == *n))
        {
            return Ok(Err(format!(
                "index \"{}\" of {name} is not an index of the design",
                crate::json_input::cell(n)
            )));
        }
        Ok(Ok(r))
    }

    /// The plan of an extra run (a confirmation run) at 1-based factor levels.
    pub fn plan_at(&self, run: usize, levels: &[usize]) -> anyhow::Result<RunPlan> {
        if levels.len() != self.design.factors.len() {
            return Err(input(format!(
                "{}: {} levels for {} factors",
                self.origin,
                levels.len(),
                self.design.factors.len()
            )));
        }
        for (f, &l) in self.design.factors.iter().zip(levels) {
            if l == 0 || l > f.level_times_s.len() {
                return Err(input(format!(
                    "{}: factor {} has no level {l}",
                    self.origin, f.label
                )));
            }
        }
        Ok(plan(&self.design, &self.transmission, run, levels.to_vec()))
    }
}
