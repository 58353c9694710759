//! The layout of a time plot: its fixed sizes, the panels' places, the
//! rows of the marker labels.

use super::super::figure::{Marker, Panel, PlotError, check_canvas};
use super::super::style::{clean, text_width, title_lines};

/// Outer margin.
pub(super) const MARGIN: u32 = 12;
/// Height of the title strip.
pub(super) const TITLE_H: u32 = 34;
/// Height of each further line of a wrapped title.
pub(super) const TITLE_LINE_H: u32 = 20;
/// Height of one row of marker labels.
pub(super) const MARKER_ROW_H: u32 = 15;
/// At most this many rows of marker labels.
pub(super) const MARKER_ROWS: usize = 3;
/// Height of a panel's heading above its plotting area.
pub(super) const PANEL_TITLE_H: u32 = 20;
/// Vertical gap between panels.
pub(super) const PANEL_GAP: u32 = 12;
/// Width of the y label area: tick labels and the rotated axis label.
pub(super) const Y_AREA: u32 = 70;
/// Height of the x label area below the last panel.
pub(super) const X_AREA: u32 = 46;
/// Space right of the plotting area, before the legend column.
pub(super) const RIGHT_PAD: u32 = 10;
/// Smallest plotting-area width and height.
pub(super) const MIN_PLOT_W: u32 = 100;
pub(super) const MIN_PLOT_H: u32 = 40;
/// Legend column: swatch length, gap to text, text size, row height, and
/// width limits (at most a quarter of the canvas).
pub(super) const SWATCH: i32 = 22;
pub(super) const SWATCH_GAP: i32 = 8;
pub(super) const LEGEND_PX: f64 = 12.0;
pub(super) const LEGEND_ROW: u32 = 18;
pub(super) const LEGEND_MIN_W: u32 = 60;
pub(super) const LEGEND_MAX_W: u32 = 200;
/// Font sizes (CSS px).
pub(super) const TITLE_PX: f64 = 16.0;
pub(super) const PANEL_TITLE_PX: f64 = 13.0;
pub(super) const TICK_PX: f64 = 11.0;
pub(super) const DESC_PX: f64 = 12.0;
pub(super) const MARKER_PX: f64 = 11.0;

/// Markers inside `range`, ordered by x (then input order), those at the same
/// x merged into one label.
pub(super) fn marker_groups(markers: &[Marker], range: (f64, f64)) -> Vec<(f64, String)> {
    let mut inside: Vec<&Marker> = markers
        .iter()
        .filter(|m| m.x >= range.0 && m.x <= range.1)
        .collect();
    inside.sort_by(|a, b| a.x.total_cmp(&b.x));
    let mut groups: Vec<(f64, String)> = Vec::new();
    for m in inside {
        let label = clean(m.label.trim());
        match groups.last_mut() {
            Some((x, l)) if *x == m.x => {
                if !label.is_empty() {
                    if !l.is_empty() {
                        l.push_str(", ");
                    }
                    l.push_str(&label);
                }
            }
            _ => groups.push((m.x, label)),
        }
    }
    groups
}

/// Pixel geometry of the whole figure.
pub(super) struct Layout {
    /// The title's lines (none without a title).
    pub(super) title_lines: Vec<String>,
    /// Height of the title strip.
    pub(super) title_h: u32,
    /// Height of the marker-label strip between the first panel's heading
    /// and its plotting area (0 without labels).
    pub(super) marker_h: u32,
    /// Row of each marker label (row 0 is nearest the plot).
    pub(super) marker_rows: Vec<usize>,
    /// Width of the panel column (y label area + plot + right pad).
    pub(super) panel_w: u32,
    /// Height of each plotting area.
    pub(super) plot_h: u32,
    /// Width of the legend column.
    pub(super) legend_w: u32,
}

impl Layout {
    pub(super) fn new(
        title: &str,
        panels: &[Panel],
        (w, h): (u32, u32),
        groups: &[(f64, String)],
        (x_lo, x_hi): (f64, f64),
    ) -> Result<Self, PlotError> {
        let n = u32::try_from(panels.len()).unwrap_or(u32::MAX);
        let title_lines = title_lines(title, TITLE_PX, w, MARGIN);
        let title_h = match title_lines.len() {
            0 => MARGIN,
            k => TITLE_H + (k as u32 - 1) * TITLE_LINE_H,
        };
        let longest = panels
            .iter()
            .flat_map(|p| p.series.iter())
            .map(|s| text_width(&clean(&s.name), LEGEND_PX))
            .fold(0.0f64, f64::max);
        let legend_w = ((longest.ceil() as u32).saturating_add((SWATCH + SWATCH_GAP) as u32 + 4))
            .clamp(LEGEND_MIN_W, LEGEND_MAX_W.min(w / 4).max(LEGEND_MIN_W));
        let fixed_w = 2 * MARGIN + legend_w + Y_AREA + RIGHT_PAD;
        let min_w = fixed_w + MIN_PLOT_W;

        // Marker label rows depend on the plot width; use the width this
        // canvas would give (clamped so a too-narrow canvas still gets a
        // minimum-size error below rather than a nonsense layout).
        let panel_w = w
            .saturating_sub(2 * MARGIN + legend_w)
            .max(Y_AREA + RIGHT_PAD + 1);
        let plot_w = f64::from(panel_w - Y_AREA - RIGHT_PAD);
        let left = f64::from(MARGIN + Y_AREA);
        let px = |x: f64| left + (x - x_lo) / (x_hi - x_lo) * plot_w;
        let marker_rows = assign_rows(groups, px);
        let rows_used = marker_rows.iter().max().map_or(0, |r| r + 1) as u32;
        let marker_h = if rows_used == 0 {
            0
        } else {
            rows_used * MARKER_ROW_H + 4
        };

        // Saturating: an absurd panel count must give an error, not overflow.
        let fixed_h = (title_h + marker_h + MARGIN + X_AREA)
            .saturating_add(n.saturating_mul(PANEL_TITLE_H))
            .saturating_add((n - 1).saturating_mul(PANEL_GAP));
        let min_h = fixed_h.saturating_add(n.saturating_mul(MIN_PLOT_H));
        check_canvas((w, h), (min_w, min_h))?;
        Ok(Layout {
            title_lines,
            title_h,
            marker_h,
            marker_rows,
            panel_w,
            plot_h: (h - fixed_h) / n,
            legend_w,
        })
    }

    /// Top of panel `i`'s plotting area.
    pub(super) fn plot_top(&self, i: u32) -> u32 {
        self.title_h + self.marker_h + PANEL_TITLE_H + i * (PANEL_TITLE_H + self.plot_h + PANEL_GAP)
    }

    /// Top of panel `i`'s heading (above the marker labels for the first).
    pub(super) fn heading_top(&self, i: u32) -> u32 {
        if i == 0 {
            self.title_h
        } else {
            self.plot_top(i) - PANEL_TITLE_H
        }
    }
}

/// Greedy rows for marker labels: each label goes to the first row where it
/// does not touch the previous label; if none is free, to the row whose last
/// label ends first.
pub(super) fn assign_rows(groups: &[(f64, String)], px: impl Fn(f64) -> f64) -> Vec<usize> {
    let mut row_end = [f64::NEG_INFINITY; MARKER_ROWS];
    groups
        .iter()
        .map(|(x, label)| {
            let half = text_width(label, MARKER_PX) / 2.0;
            let (start, end) = (px(*x) - half, px(*x) + half);
            let row = (0..MARKER_ROWS)
                .find(|&r| row_end[r] + 6.0 <= start)
                .unwrap_or_else(|| {
                    (0..MARKER_ROWS)
                        .min_by(|&a, &b| row_end[a].total_cmp(&row_end[b]))
                        .unwrap_or(0)
                });
            row_end[row] = end;
            row
        })
        .collect()
}
