//! Reading a design: the file, the files it names, and the loaded design
//! with its array and runs.

use std::path::Path;

use hmcvt_sim::Transmission;

use super::loaded::Loaded;
use super::types::Design;
use super::validate::validate;
use crate::error::{InputError, input, one_line};

/// Reads and checks a transmission file named on the command line.
pub fn load_transmission(path: &Path) -> anyhow::Result<Transmission> {
    let name = path.display().to_string();
    let text =
        std::fs::read_to_string(path).map_err(|e| input(format!("{name}: cannot read: {e}")))?;
    Transmission::from_json(&text).map_err(|e| input(one_line(&format!("{name}: {e}"))))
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
    /// One continuous run ([`crate::input::design::continuous`]).
    Continuous(Box<crate::input::design::continuous::LoadedContinuous>),
}

/// Reads and validates a design file of either kind.
pub fn load_any(path: &Path) -> anyhow::Result<AnyDesign> {
    let (origin, text) = read_design(path)?;
    if crate::input::design::continuous::is_continuous(&text) {
        crate::input::design::continuous::parse(&text, &origin, reader(path, &origin))
            .map(|l| AnyDesign::Continuous(Box::new(l)))
    } else {
        parse(&text, &origin, reader(path, &origin)).map(|l| AnyDesign::Runs(Box::new(l)))
    }
}

fn read_design(path: &Path) -> anyhow::Result<(String, String)> {
    let origin = path.display().to_string();
    let text = crate::input::file::read_text(path, &origin)?;
    use crate::input::kind::FileKind;
    crate::input::kind::expect(
        &text,
        &origin,
        &[FileKind::Design, FileKind::ContinuousDesign],
        "a design",
    )?;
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
        crate::input::file::read_limited(&p, crate::input::file::MAX_INPUT_BYTES)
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
    refuse_plain_replicates(text, origin)?;
    let design: Design = crate::input::json::deserialize(text, origin)?;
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
            let a = crate::input::published::parse(&t, &name)?;
            if let Some((i, ix)) = a
                .indices
                .iter()
                .enumerate()
                .find(|(_, ix)| !loaded.design.indices.iter().any(|d| d.name == ix.name))
            {
                return Err(input(format!(
                    "{origin}: published.analysis_file: indices[{i}].name \"{}\" of {name} is not an index of the design",
                    crate::error::cell(&ix.name)
                )));
            }
            loaded.published_analysis = Some(a);
        }
    }
    Ok(loaded)
}

/// A top-level `"replicates"`: the model is deterministic, so replicates
/// without noise would be identical simulations; the error says so and
/// names what does make replicates (`noise`).
fn refuse_plain_replicates(text: &str, origin: &str) -> anyhow::Result<()> {
    let Ok(serde_json::Value::Object(m)) = serde_json::from_str::<serde_json::Value>(text) else {
        return Ok(());
    };
    let Some(v) = m.get("replicates") else {
        return Ok(());
    };
    let n = match v.as_u64() {
        Some(n) => format!("{n} replicates"),
        None => "replicates".to_string(),
    };
    Err(input(format!(
        "{origin}: replicates: the model is deterministic, so {n} of a run without noise are the same simulation and give the same result (no spread, no S/N); \
         declare \"noise\" — drawn conditions {{\"seed\", \"replicates\", \"factors\"}} (the sweep's noise factors) or an outer array {{\"array\", \"factors\"}} — to simulate every run under varied conditions (docs/taguchi.md)"
    )))
}
