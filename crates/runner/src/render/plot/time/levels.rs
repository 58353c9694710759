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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::plot::Series;

    fn panel(points: Vec<(f64, f64)>) -> Panel {
        Panel {
            title: "p".into(),
            y_label: "y".into(),
            series: vec![Series {
                name: "s".into(),
                points,
            }],
        }
    }

    #[test]
    fn a_level_axis_holds_points_at_its_levels_only() {
        let levels: Vec<String> = ["1", "2", "3"].map(String::from).to_vec();
        let ok = panel(vec![(1.0, 0.0), (2.0, 1.0), (3.0, 0.5)]);
        assert_eq!(level_range(&[ok], &levels), Ok((0.5, 3.5)));
        for x in [1.5, 0.0, 4.0] {
            let bad = panel(vec![(1.0, 0.0), (x, 1.0)]);
            assert!(
                matches!(
                    level_range(&[bad], &levels),
                    Err(PlotError::NotALevel { levels: 3, .. })
                ),
                "x = {x}"
            );
        }
        assert!(level_range(&[panel(vec![(1.0, 0.0)])], &[]).is_err());
    }
}
