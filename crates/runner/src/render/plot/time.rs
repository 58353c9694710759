//! Time plots: panels stacked on one shared time axis.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

mod layout;
mod levels;

pub use levels::XAxis;
use levels::level_range;

use layout::{
    DESC_PX, LEGEND_PX, LEGEND_ROW, Layout, MARGIN, MARKER_PX, MARKER_ROW_H, PANEL_TITLE_PX,
    RIGHT_PAD, SWATCH, SWATCH_GAP, TICK_PX, TITLE_LINE_H, TITLE_PX, X_AREA, Y_AREA, marker_groups,
};

use super::axis::{Axis, padded_range};
use super::decimate::decimate;
use super::figure::{DECIMATE_ABOVE, Marker, Panel, PlotError, backend, check_value};
use super::style::{self, AXIS, GRID, INK, MUTED, bold, clean, colour, fit, text, text_width};

/// Draws `panels` stacked vertically on one shared x (time) axis and returns
/// the SVG text. Same as [`time_plot_with_markers`] without markers.
///
/// # Errors
///
/// See [`time_plot_with_markers`].
pub fn time_plot(
    title: &str,
    x_label: &str,
    panels: &[Panel],
    size: (u32, u32),
) -> Result<String, PlotError> {
    time_plot_with_markers(title, x_label, panels, &[], size)
}

/// Draws `panels` stacked on one shared axis of `levels` (the points of a
/// series at x = 1, 2, …, each tick labelled with its level's name), as
/// [`time_plot`] draws them otherwise.
///
/// # Errors
///
/// See [`time_plot_with_markers`]; also [`PlotError::NotALevel`] for a point
/// whose x is not one of 1, 2, …, `levels.len()`.
pub fn level_plot(
    title: &str,
    x_label: &str,
    levels: &[String],
    panels: &[Panel],
    size: (u32, u32),
) -> Result<String, PlotError> {
    stacked_plot(title, x_label, panels, &[], size, XAxis::Levels(levels))
}

/// Draws `panels` stacked vertically on one shared x (time) axis, labelled
/// `x_label` under the last panel, with `title` on top, and returns the SVG
/// text. Each panel has its own y axis (`Panel::y_label`) and a legend to the
/// right naming its series in palette order. `markers` become dashed vertical
/// lines through every panel, labelled above the first; markers at the same
/// x share one label, and markers outside the data's x range are left out.
/// Series longer than [`DECIMATE_ABOVE`] are decimated (see the module docs).
///
/// # Errors
///
/// [`PlotError::Empty`] for no panels, a panel without series or a series
/// without points; [`PlotError::NonFinite`] / [`PlotError::OutOfRange`] naming
/// the panel, series and point (or the marker); the canvas errors when `size`
/// cannot hold the layout; [`PlotError::Backend`] if plotters fails.
pub fn time_plot_with_markers(
    title: &str,
    x_label: &str,
    panels: &[Panel],
    markers: &[Marker],
    size: (u32, u32),
) -> Result<String, PlotError> {
    stacked_plot(title, x_label, panels, markers, size, XAxis::Continuous)
}

fn stacked_plot(
    title: &str,
    x_label: &str,
    panels: &[Panel],
    markers: &[Marker],
    size: (u32, u32),
    kind: XAxis<'_>,
) -> Result<String, PlotError> {
    validate(panels, markers)?;
    let (x_lo, x_hi) = match kind {
        XAxis::Continuous => {
            let x_values = panels
                .iter()
                .flat_map(|p| p.series.iter().flat_map(|s| s.points.iter().map(|q| q.0)));
            padded_range(x_values, 0.0).ok_or_else(|| PlotError::Empty {
                what: "no points".into(),
            })?
        }
        XAxis::Levels(levels) => level_range(panels, levels)?,
    };
    let groups = marker_groups(markers, (x_lo, x_hi));

    let layout = Layout::new(title, panels, size, &groups, (x_lo, x_hi))?;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        draw(&root, &layout, x_label, panels, &groups, (x_lo, x_hi), kind)?;
        root.present().map_err(backend)?;
    }
    Ok(svg)
}

/// Rejects empty and non-finite input, naming the place.
fn validate(panels: &[Panel], markers: &[Marker]) -> Result<(), PlotError> {
    if panels.is_empty() {
        return Err(PlotError::Empty {
            what: "no panels".into(),
        });
    }
    for (pi, panel) in panels.iter().enumerate() {
        let pname = || format!("panel {} {:?}", pi + 1, panel.title);
        if panel.series.is_empty() {
            return Err(PlotError::Empty {
                what: format!("{} has no series", pname()),
            });
        }
        for series in &panel.series {
            if series.points.is_empty() {
                return Err(PlotError::Empty {
                    what: format!("{}: series {:?} has no points", pname(), series.name),
                });
            }
            for (i, &(x, y)) in series.points.iter().enumerate() {
                let at = || {
                    format!(
                        "{}, series {:?}, point {i} (x = {x}, y = {y})",
                        pname(),
                        series.name
                    )
                };
                check_value(x, at)?;
                check_value(y, at)?;
            }
        }
    }
    for (i, m) in markers.iter().enumerate() {
        check_value(m.x, || format!("marker {i} {:?} (x = {})", m.label, m.x))?;
    }
    Ok(())
}

type Root<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;

fn draw(
    root: &Root<'_>,
    layout: &Layout,
    x_label: &str,
    panels: &[Panel],
    groups: &[(f64, String)],
    (x_lo, x_hi): (f64, f64),
    kind: XAxis<'_>,
) -> Result<(), PlotError> {
    let (w, _) = root.dim_in_pixel();
    root.fill(&WHITE).map_err(backend)?;
    let style = bold(TITLE_PX)
        .color(&INK)
        .pos(Pos::new(HPos::Center, VPos::Top));
    // A long title wraps (the layout made room) instead of running off both
    // sides of the canvas.
    for (k, line) in layout.title_lines.iter().enumerate() {
        let y = 10 + (k as u32 * TITLE_LINE_H) as i32;
        root.draw(&Text::new(line.clone(), ((w / 2) as i32, y), style.clone()))
            .map_err(backend)?;
    }
    let x_axis = match kind {
        XAxis::Continuous => {
            let x_ticks = (layout.panel_w.saturating_sub(Y_AREA + RIGHT_PAD) / 90).clamp(3, 12);
            Axis::nice(x_lo, x_hi, x_ticks as usize)
        }
        XAxis::Levels(levels) => Axis::labelled(
            x_lo,
            x_hi,
            levels
                .iter()
                .enumerate()
                .map(|(i, l)| ((i + 1) as f64, clean(l)))
                .collect(),
        ),
    };
    let last = panels.len() - 1;
    let mut marker_px: Vec<i32> = Vec::new();

    for (i, panel) in panels.iter().enumerate() {
        let top = layout.heading_top(i as u32);
        let is_last = i == last;
        let x_area = if is_last { X_AREA } else { 0 };

        let heading = bold(PANEL_TITLE_PX)
            .color(&INK)
            .pos(Pos::new(HPos::Left, VPos::Top));
        let heading_w = f64::from(layout.panel_w - Y_AREA);
        root.draw(&Text::new(
            fit(&clean(&panel.title), PANEL_TITLE_PX, heading_w),
            ((MARGIN + Y_AREA) as i32, (top + 3) as i32),
            heading,
        ))
        .map_err(backend)?;

        let y_values = panel
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1));
        let (y_lo, y_hi) = padded_range(y_values, 0.05).ok_or_else(|| PlotError::Empty {
            what: format!("panel {:?} has no points", panel.title),
        })?;
        let y_axis = Axis::nice(y_lo, y_hi, (layout.plot_h / 36).clamp(2, 8) as usize);

        let area = root.clone().shrink(
            (MARGIN, layout.plot_top(i as u32)),
            (layout.panel_w, layout.plot_h + x_area),
        );
        let mut chart = ChartBuilder::on(&area)
            .y_label_area_size(Y_AREA)
            .x_label_area_size(x_area)
            .margin_right(RIGHT_PAD)
            .build_cartesian_2d(x_axis.clone(), y_axis)
            .map_err(backend)?;
        let y_desc = fit(
            &clean(&panel.y_label),
            DESC_PX,
            f64::from(layout.plot_h + x_area),
        );
        let mut mesh = chart.configure_mesh();
        mesh.bold_line_style(GRID)
            .axis_style(AXIS)
            .label_style(text(TICK_PX))
            .axis_desc_style(text(DESC_PX))
            .set_all_tick_mark_size(4)
            .y_desc(y_desc);
        if is_last {
            mesh.x_desc(clean(x_label));
        }
        mesh.draw().map_err(backend)?;

        let (px_x, px_y) = chart.plotting_area().get_pixel_range();
        for (x, _) in groups {
            chart
                .draw_series(DashedLineSeries::new(
                    [(*x, y_lo), (*x, y_hi)],
                    5,
                    4,
                    MUTED.stroke_width(1),
                ))
                .map_err(backend)?;
            if i == 0 {
                marker_px.push(chart.backend_coord(&(*x, y_hi)).0);
            }
        }

        let columns = (px_x.end - px_x.start).max(1) as usize;
        for (j, series) in panel.series.iter().enumerate() {
            let style = colour(j).stroke_width(2);
            if series.points.len() > DECIMATE_ABOVE {
                let pts = decimate(&series.points, (x_lo, x_hi), columns);
                chart
                    .draw_series(LineSeries::new(pts, style))
                    .map_err(backend)?;
            } else {
                let lone = series.points.len() == 1;
                if !lone {
                    chart
                        .draw_series(LineSeries::new(series.points.iter().copied(), style))
                        .map_err(backend)?;
                }
                // A lone value is a point; so is each level's value on a
                // level axis, as in a main-effects plot.
                if lone || matches!(kind, XAxis::Levels(_)) {
                    chart
                        .draw_series(
                            series
                                .points
                                .iter()
                                .map(|p| Circle::new(*p, 3, style.filled())),
                        )
                        .map_err(backend)?;
                }
            }
        }

        // A frame round the plotting area (the upper panels have no x axis
        // line of their own).
        root.draw(&Rectangle::new(
            [(px_x.start, px_y.start), (px_x.end, px_y.end)],
            AXIS.stroke_width(1),
        ))
        .map_err(backend)?;

        draw_legend(root, layout, panel, px_y.start)?;
    }

    // Marker labels, bottom row nearest the first plot, each joined to its
    // line by a short dashed stem.
    let label_style = style::font(MARKER_PX)
        .color(&INK)
        .pos(Pos::new(HPos::Center, VPos::Bottom));
    let right = f64::from(w - MARGIN);
    let plot_top = layout.plot_top(0) as i32;
    for (((_, label), row), x) in groups.iter().zip(&layout.marker_rows).zip(marker_px) {
        if label.is_empty() {
            continue;
        }
        let half = text_width(label, MARKER_PX) / 2.0;
        let cx = f64::from(x).min(right - half).max(f64::from(MARGIN) + half);
        let baseline = plot_top - 4 - (*row as u32 * MARKER_ROW_H) as i32;
        root.draw(&plotters::element::DashedPathElement::new(
            [(x, baseline), (x, plot_top)],
            3,
            2,
            MUTED.stroke_width(1),
        ))
        .map_err(backend)?;
        root.draw(&Text::new(
            label.clone(),
            (cx.round() as i32, baseline - 1),
            label_style.clone(),
        ))
        .map_err(backend)?;
    }
    Ok(())
}

/// The legend of one panel, in the column right of it, from the plot's top.
fn draw_legend(root: &Root<'_>, layout: &Layout, panel: &Panel, top: i32) -> Result<(), PlotError> {
    let (w, _) = root.dim_in_pixel();
    let x0 = (w - MARGIN - layout.legend_w) as i32;
    let text_w = f64::from(layout.legend_w) - f64::from(SWATCH + SWATCH_GAP);
    let capacity = (layout.plot_h / LEGEND_ROW).max(1) as usize;
    let n = panel.series.len();
    let shown = if n > capacity { capacity - 1 } else { n };
    let style = text(LEGEND_PX).pos(Pos::new(HPos::Left, VPos::Center));
    for (j, series) in panel.series.iter().take(shown).enumerate() {
        let y = top + 8 + (j as u32 * LEGEND_ROW) as i32;
        root.draw(&PathElement::new(
            vec![(x0, y), (x0 + SWATCH, y)],
            colour(j).stroke_width(3),
        ))
        .map_err(backend)?;
        root.draw(&Text::new(
            fit(&clean(&series.name), LEGEND_PX, text_w),
            (x0 + SWATCH + SWATCH_GAP, y),
            style.clone(),
        ))
        .map_err(backend)?;
    }
    if shown < n {
        let y = top + 8 + (shown as u32 * LEGEND_ROW) as i32;
        root.draw(&Text::new(
            format!("+{} more", n - shown),
            (x0 + SWATCH + SWATCH_GAP, y),
            style.clone(),
        ))
        .map_err(backend)?;
    }
    Ok(())
}
