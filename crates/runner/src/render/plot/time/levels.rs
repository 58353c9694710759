//! The level axis of stacked panels: categories at x = 1, 2, …, n.

use super::super::figure::{Panel, PlotError};

/// How the shared x axis of stacked panels reads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum XAxis<'a> {
    /// A continuous axis with rounded ticks (time).
    Continuous,
    /// Categories at x = 1, 2, …, n, each tick labelled with its name (the
    /// levels of a factor): no fractional ticks, the points at the ticks.
    Levels(&'a [String]),
}

/// The x range of a level axis: half a level beyond the first and the last
/// (a quarter for many levels); every point must sit on a level.
pub(super) fn level_range(panels: &[Panel], levels: &[String]) -> Result<(f64, f64), PlotError> {
    let n = levels.len();
    if n == 0 {
        return Err(PlotError::Empty {
            what: "no levels".into(),
        });
    }
    for (pi, panel) in panels.iter().enumerate() {
        for series in &panel.series {
            for (i, &(x, _)) in series.points.iter().enumerate() {
                if !(x >= 1.0 && x <= n as f64 && x.fract() == 0.0) {
                    return Err(PlotError::NotALevel {
                        location: format!(
                            "panel {} {:?}, series {:?}, point {i} (x = {x})",
                            pi + 1,
                            panel.title,
                            series.name
                        ),
                        levels: n,
                    });
                }
            }
        }
    }
    let pad = if n > 6 { 0.25 } else { 0.5 };
    Ok((1.0 - pad, n as f64 + pad))
}
