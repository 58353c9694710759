//! Validation of a design against its transmission, one named check after
//! another: its name, the numbers ([`super::numbers`]), the shift, which
//! clutch is commanded where, the factors, the blank columns and the
//! indices; then the runs ([`super::runs`]).

use std::collections::BTreeMap;

use hmcvt_sim::Transmission;
use hmcvt_sim::transmission::Range;

use super::loaded::Loaded;
use super::numbers::{check_numbers, check_published};
use super::runs::{array_of, runs_of};
use super::types::Design;
use crate::error::input;

/// A design error at `place` of the file `origin`.
fn bad(origin: &str, place: &str, msg: String) -> anyhow::Error {
    input(format!("{origin}: {place}: {msg}"))
}

/// Checks `design` against `transmission` and expands it into its runs.
pub(super) fn validate(
    design: Design,
    origin: &str,
    transmission: Transmission,
) -> anyhow::Result<Loaded> {
    check_name(&design, origin)?;
    check_numbers(&design, origin)?;
    let switching = check_shift(&design, origin, &transmission)?;
    check_commands(&design, origin, &transmission, &switching)?;
    check_factors(&design, origin)?;
    check_indices(&design, origin)?;
    let (array, orthogonal) = array_of(&design, origin)?;
    check_noise(&design, origin, &transmission, array.runs())?;
    let (columns, interactions, runs) = runs_of(&design, origin, &transmission, &array)?;
    if let Some(p) = &design.published {
        check_published(p, array.runs(), origin)?;
    }
    Ok(Loaded {
        design,
        origin: origin.to_string(),
        transmission,
        array,
        columns,
        interactions,
        orthogonal,
        runs,
        published_responses: None,
        published_analysis: None,
    })
}

/// The design's name names report files.
fn check_name(design: &Design, origin: &str) -> anyhow::Result<()> {
    if !is_file_name(&design.name) {
        return Err(bad(
            origin,
            "name",
            format!(
                "\"{}\" must be letters, digits, '-' or '_' (it names report files)",
                design.name
            ),
        ));
    }
    Ok(())
}

/// The shift is between two different ranges of the transmission; returns
/// the clutches whose state differs between them: each needs one command
/// time, and only they may be commanded.
fn check_shift<'t>(
    design: &Design,
    origin: &str,
    transmission: &'t Transmission,
) -> anyhow::Result<Vec<&'t str>> {
    let range = |place: &str, name: &str| -> anyhow::Result<&'t Range> {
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
                    origin,
                    place,
                    format!("unknown range \"{name}\" (known: {})", known.join(", ")),
                )
            })
    };
    let from = range("shift.from", &design.shift.from)?;
    let to = range("shift.to", &design.shift.to)?;
    if from.name == to.name {
        return Err(bad(
            origin,
            "shift.to",
            "is the same range as shift.from".into(),
        ));
    }
    Ok(transmission
        .clutches
        .iter()
        .map(|c| c.name.as_str())
        .filter(|c| from.engaged.iter().any(|e| e == c) != to.engaged.iter().any(|e| e == c))
        .collect())
}

/// Every clutch a factor or a fixed command names exists and switches in
/// the shift, is commanded once, and every switching clutch is commanded.
fn check_commands(
    design: &Design,
    origin: &str,
    transmission: &Transmission,
    switching: &[&str],
) -> anyhow::Result<()> {
    let mut commanded: BTreeMap<String, String> = BTreeMap::new();
    let mut claim = |place: String, clutch: &str| -> anyhow::Result<()> {
        if !transmission.clutches.iter().any(|c| c.name == clutch) {
            let known: Vec<&str> = transmission
                .clutches
                .iter()
                .map(|c| c.name.as_str())
                .collect();
            return Err(bad(
                origin,
                &place,
                format!("unknown clutch \"{clutch}\" (known: {})", known.join(", ")),
            ));
        }
        if !switching.contains(&clutch) {
            return Err(bad(
                origin,
                &place,
                format!(
                    "clutch {clutch} does not switch in {} → {}",
                    design.shift.from, design.shift.to
                ),
            ));
        }
        if let Some(prev) = commanded.insert(clutch.to_string(), place.clone()) {
            return Err(bad(
                origin,
                &place,
                format!("clutch {clutch} is already commanded by {prev}"),
            ));
        }
        Ok(())
    };
    for (i, f) in design.factors.iter().enumerate() {
        if f.clutches.is_empty() {
            return Err(bad(
                origin,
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
            origin,
            "factors",
            format!(
                "clutch {missing} switches in {} → {} but has no command time (add it to a factor or to fixed)",
                design.shift.from, design.shift.to
            ),
        ));
    }
    Ok(())
}

const NAME_RULE: &str = "must be a non-empty name without control characters";

/// A factor or index name: it appears in tables, sequences and CSV headers.
fn is_name(s: &str) -> bool {
    !s.trim().is_empty() && !s.contains(char::is_control)
}

/// At least one factor; labels are distinct runs of letters (blank columns'
/// too), names are names, and every factor has 2 to 255 levels.
fn check_factors(design: &Design, origin: &str) -> anyhow::Result<()> {
    if design.factors.is_empty() {
        return Err(bad(
            origin,
            "factors",
            "a design needs at least one factor".into(),
        ));
    }
    let mut labels: Vec<&str> = Vec::new();
    for (i, f) in design.factors.iter().enumerate() {
        if f.label.is_empty() || !f.label.chars().all(char::is_alphabetic) {
            return Err(bad(
                origin,
                &format!("factors[{i}].label"),
                format!("\"{}\" must be a run of letters", f.label),
            ));
        }
        if labels.contains(&f.label.as_str()) {
            return Err(bad(
                origin,
                &format!("factors[{i}].label"),
                format!("\"{}\" is used twice", f.label),
            ));
        }
        labels.push(&f.label);
        if !is_name(&f.name) {
            return Err(bad(
                origin,
                &format!("factors[{i}].name"),
                format!("\"{}\" {NAME_RULE}", f.name),
            ));
        }
        if f.level_times_s.len() < 2 {
            return Err(bad(
                origin,
                &format!("factors[{i}].level_times_s"),
                "needs at least 2 levels".into(),
            ));
        }
        // Levels are stored as u8 in the array: more would wrap around.
        if f.level_times_s.len() > usize::from(u8::MAX) {
            return Err(bad(
                origin,
                &format!("factors[{i}].level_times_s"),
                format!("{} levels, at most 255", f.level_times_s.len()),
            ));
        }
    }
    for (i, b) in design.blank_columns.iter().enumerate() {
        if b.is_empty() || !b.chars().all(char::is_alphabetic) || labels.contains(&b.as_str()) {
            return Err(bad(
                origin,
                &format!("blank_columns[{i}]"),
                format!("\"{b}\" must be a new run of letters"),
            ));
        }
        labels.push(b);
    }
    Ok(())
}

/// At least one index, each with a distinct name.
fn check_indices(design: &Design, origin: &str) -> anyhow::Result<()> {
    if design.indices.is_empty() {
        return Err(bad(
            origin,
            "indices",
            "a design needs at least one index".into(),
        ));
    }
    for (i, ix) in design.indices.iter().enumerate() {
        if !is_name(&ix.name) {
            return Err(bad(
                origin,
                &format!("indices[{i}].name"),
                format!("\"{}\" {NAME_RULE}", ix.name),
            ));
        }
        if design.indices[..i].iter().any(|o| o.name == ix.name) {
            return Err(bad(
                origin,
                &format!("indices[{i}].name"),
                format!("\"{}\" is used twice", ix.name),
            ));
        }
    }
    Ok(())
}

/// Whether `name` can name report files: letters, digits, `-` and `_`.
pub(crate) fn is_file_name(name: &str) -> bool {
    !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
}

/// The noise block: the sweep's checks, names known to the transmission,
/// and at most [`crate::input::noise::MAX_SIMULATIONS`] simulations.
fn check_noise(
    design: &Design,
    origin: &str,
    transmission: &Transmission,
    runs: usize,
) -> anyhow::Result<()> {
    use crate::input::noise;
    let Some(n) = &design.noise else {
        if let Some(i) = design.indices.iter().position(|ix| ix.sn.is_some()) {
            return Err(bad(
                origin,
                &format!("indices[{i}].sn"),
                "an S/N ratio needs replicates: declare \"noise\" (the model is deterministic, so runs without noise do not vary)".into(),
            ));
        }
        return Ok(());
    };
    let bad = |place: &str, msg: String| bad(origin, place, msg);
    let conditions = match n {
        super::noise::DesignNoise::Drawn(n) => {
            noise::check(n, "noise", &bad)?;
            n.replicates
        }
        super::noise::DesignNoise::Outer(o) => check_outer(o, &bad)?,
    };
    for (f, (p, clutches, bodies)) in n.selectors().into_iter().enumerate() {
        noise::check_selector(
            &format!("noise.factors[{f}]"),
            p,
            clutches,
            bodies,
            transmission,
            &bad,
        )?;
    }
    let total = (runs as u64).saturating_mul(conditions as u64);
    if total > noise::MAX_SIMULATIONS {
        return Err(bad(
            "noise.replicates",
            format!(
                "{total} simulations (noise conditions × runs), at most {}",
                noise::MAX_SIMULATIONS
            ),
        ));
    }
    Ok(())
}

/// An outer array: a catalogued array, at most one factor per column, as
/// many finite levels as the column has (a scale's above 0), and at least
/// two conditions. Returns the number of conditions (the array's runs).
fn check_outer(
    o: &super::noise::OuterArray,
    bad: &impl Fn(&str, String) -> anyhow::Error,
) -> anyhow::Result<usize> {
    let array = crate::input::array::named(&o.array).map_err(|e| bad("noise.array", e))?;
    if o.factors.is_empty() {
        return Err(bad("noise.factors", "no noise factor".into()));
    }
    if o.factors.len() > array.columns() {
        return Err(bad(
            "noise.factors",
            format!(
                "{} noise factors, but {} has {} columns",
                o.factors.len(),
                array.name(),
                array.columns()
            ),
        ));
    }
    for (k, f) in o.factors.iter().enumerate() {
        let want = array.level_count(k).unwrap_or_default();
        let place = format!("noise.factors[{k}].levels");
        if f.levels.len() != want {
            return Err(bad(
                &place,
                format!(
                    "{} levels, but column {} of {} has {want}",
                    f.levels.len(),
                    k + 1,
                    array.name()
                ),
            ));
        }
        for (j, &v) in f.levels.iter().enumerate() {
            let scale = !f.parameter.is_condition();
            if !v.is_finite() || (scale && v <= 0.0) {
                return Err(bad(
                    &format!("{place}[{j}]"),
                    format!(
                        "{} is not a finite number{}",
                        crate::error::num(v),
                        if scale { " > 0 (a factor)" } else { "" }
                    ),
                ));
            }
        }
    }
    Ok(array.runs())
}
