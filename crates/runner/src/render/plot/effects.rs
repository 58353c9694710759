//! Main-effects plots: K per level per factor, one panel per index.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axis::{Axis, padded_range, significant};
use super::figure::{MainEffects, PlotError, backend, check_canvas, check_value};
use super::style::{
    AXIS, GRID, INK, MUTED, bold, clean, colour, fit, text, text_width, title_lines, wrap,
};

const MARGIN: u32 = 12;
const TITLE_H: u32 = 34;
/// Height of each further line of a wrapped title.
const TITLE_LINE_H: u32 = 20;
/// Gaps between grid cells.
const GAP_X: u32 = 24;
const GAP_Y: u32 = 14;
/// Heading strip of a cell: index name and the grand-mean key.
const HEAD_H: u32 = 22;
const Y_AREA: u32 = 64;
/// Level numbers, then one line of factor labels; each further line of a
/// wrapped label adds [`LABEL_LINE`].
const X_AREA: u32 = 44;
/// Height of a factor label's line, px.
const LABEL_LINE: u32 = 15;
/// Most lines of a factor label (a longer one is cut at the last).
const LABEL_LINES: usize = 3;
const RIGHT_PAD: u32 = 8;
const MIN_PLOT_W: u32 = 80;
const MIN_PLOT_H: u32 = 60;
/// Smallest width of one x unit (one level step), in pixels.
const MIN_UNIT_PX: f64 = 12.0;
/// Empty x units between two factors.
const FACTOR_GAP: f64 = 1.0;
/// Empty space at both ends of the x axis, in x units.
const END_PAD: f64 = 0.6;
const TITLE_PX: f64 = 16.0;
const HEAD_PX: f64 = 13.0;
const TICK_PX: f64 = 11.0;
const DESC_PX: f64 = 12.0;
const FACTOR_PX: f64 = 12.0;
const MEAN_PX: f64 = 11.0;

/// Draws the main effects of every factor on each of `indices`, one panel per
/// index in a grid (two columns for two to four indices, three for five to
/// nine, …), and returns the SVG text. In each panel the level means K of a
/// factor are joined by a line with a dot per level; factors stand side by
/// side, left to right in input order, their levels numbered on the x axis
/// and the factor label beneath; the grand mean is a dashed horizontal line
/// whose value is given in the panel heading.
///
/// # Errors
///
/// [`PlotError::Empty`] for no indices, an index without factors or a factor
/// without levels; [`PlotError::NonFinite`] / [`PlotError::OutOfRange`]
/// naming the index, factor and level (or the grand mean); the canvas errors
/// when `size` cannot hold the grid; [`PlotError::Backend`] if plotters fails.
pub fn main_effects_plot(
    title: &str,
    indices: &[MainEffects],
    size: (u32, u32),
) -> Result<String, PlotError> {
    validate(indices)?;
    let n = indices.len() as u32;
    let cols = (f64::from(n).sqrt().ceil() as u32).max(1);
    let rows = n.div_ceil(cols);
    // A long title wraps instead of running off both sides.
    let title_lines = title_lines(title, TITLE_PX, size.0, MARGIN);
    let title_h = match title_lines.len() {
        0 => MARGIN,
        k => TITLE_H + (k as u32 - 1) * TITLE_LINE_H,
    };
    let units = indices
        .iter()
        .map(|ix| positions(ix).1)
        .fold(0.0f64, f64::max);
    let min_plot_w = MIN_PLOT_W.max((units * MIN_UNIT_PX).ceil().min(1e6) as u32);
    let cell_fixed_w = Y_AREA + RIGHT_PAD;
    // Factor labels wrap onto more lines where a factor's room is narrow
    // (many factors, long names): the x area grows to hold them.
    let width_guess = size.0.saturating_sub(2 * MARGIN + (cols - 1) * GAP_X) / cols;
    let lines = indices
        .iter()
        .flat_map(|ix| labels(ix, width_guess))
        .map(|l| l.len())
        .max()
        .unwrap_or(1) as u32;
    let x_area = X_AREA + LABEL_LINE * (lines.max(1) - 1);
    let cell_fixed_h = HEAD_H + x_area;
    let min_w = 2 * MARGIN + cols * (cell_fixed_w + min_plot_w) + (cols - 1) * GAP_X;
    let min_h = title_h + MARGIN + rows * (cell_fixed_h + MIN_PLOT_H) + (rows - 1) * GAP_Y;
    check_canvas(size, (min_w, min_h))?;
    let (w, h) = size;
    let cell_w = (w - 2 * MARGIN - (cols - 1) * GAP_X) / cols;
    let cell_h = (h - title_h - MARGIN - (rows - 1) * GAP_Y) / rows;

    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(backend)?;
        let style = bold(TITLE_PX)
            .color(&INK)
            .pos(Pos::new(HPos::Center, VPos::Top));
        for (k, line) in title_lines.iter().enumerate() {
            let y = 10 + (k as u32 * TITLE_LINE_H) as i32;
            root.draw(&Text::new(line.clone(), ((w / 2) as i32, y), style.clone()))
                .map_err(backend)?;
        }
        for (i, index) in indices.iter().enumerate() {
            let (r, c) = (i as u32 / cols, i as u32 % cols);
            let origin = (
                MARGIN + c * (cell_w + GAP_X),
                title_h + r * (cell_h + GAP_Y),
            );
            draw_cell(&root, index, origin, (cell_w, cell_h), x_area)?;
        }
        root.present().map_err(backend)?;
    }
    Ok(svg)
}

/// Rejects empty and non-finite input, naming the place.
fn validate(indices: &[MainEffects]) -> Result<(), PlotError> {
    if indices.is_empty() {
        return Err(PlotError::Empty {
            what: "no indices".into(),
        });
    }
    for (i, ix) in indices.iter().enumerate() {
        let name = || format!("index {} {:?}", i + 1, ix.index);
        if ix.factors.is_empty() {
            return Err(PlotError::Empty {
                what: format!("{} has no factors", name()),
            });
        }
        check_value(ix.mean, || {
            format!("{}, grand mean (= {})", name(), ix.mean)
        })?;
        for f in &ix.factors {
            if f.k.is_empty() {
                return Err(PlotError::Empty {
                    what: format!("{}: factor {:?} has no levels", name(), f.label),
                });
            }
            for (j, &k) in f.k.iter().enumerate() {
                check_value(k, || {
                    format!(
                        "{}, factor {:?}, level {} (K = {k})",
                        name(),
                        f.label,
                        j + 1
                    )
                })?;
            }
        }
    }
    Ok(())
}

/// The x position of each factor's first level, and the last position.
fn positions(index: &MainEffects) -> (Vec<f64>, f64) {
    let mut starts = Vec::with_capacity(index.factors.len());
    let mut next = 0.0;
    for f in &index.factors {
        starts.push(next);
        next += (f.k.len() as f64 - 1.0) + 1.0 + FACTOR_GAP;
    }
    (starts, (next - 1.0 - FACTOR_GAP).max(0.0))
}

type Root<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;

/// The room of each factor's label under its levels, px, in a cell `cw`
/// wide: its levels' span plus the gap to the next factor.
fn label_room(index: &MainEffects, cw: u32) -> Vec<f64> {
    let (_, last) = positions(index);
    let plot_w = f64::from(cw.saturating_sub(Y_AREA + RIGHT_PAD));
    let unit_px = plot_w / (last + 2.0 * END_PAD);
    index
        .factors
        .iter()
        .map(|f| ((f.k.len() as f64 - 1.0 + FACTOR_GAP) * unit_px).max(FACTOR_PX))
        .collect()
}

/// Each factor's label as the lines it is drawn in.
fn labels(index: &MainEffects, cw: u32) -> Vec<Vec<String>> {
    index
        .factors
        .iter()
        .zip(label_room(index, cw))
        .map(|(f, room)| wrap(&clean(&f.label), FACTOR_PX, room, LABEL_LINES))
        .collect()
}

fn draw_cell(
    root: &Root<'_>,
    index: &MainEffects,
    (x0, y0): (u32, u32),
    (cw, ch): (u32, u32),
    x_area: u32,
) -> Result<(), PlotError> {
    let (starts, last) = positions(index);
    let (x_lo, x_hi) = (-END_PAD, last + END_PAD);
    let ticks: Vec<(f64, String)> = index
        .factors
        .iter()
        .zip(&starts)
        .flat_map(|(f, s)| (0..f.k.len()).map(move |j| (s + j as f64, (j + 1).to_string())))
        .collect();
    let x_axis = Axis::labelled(x_lo, x_hi, ticks);
    let values = index
        .factors
        .iter()
        .flat_map(|f| f.k.iter().copied())
        .chain([index.mean]);
    let (y_lo, y_hi) = padded_range(values, 0.08).ok_or_else(|| PlotError::Empty {
        what: format!("index {:?} has no values", index.index),
    })?;
    let plot_h = ch - HEAD_H - x_area;
    let y_axis = Axis::nice(y_lo, y_hi, (plot_h / 36).clamp(2, 8) as usize);

    // Heading: index name on the left, the grand-mean key on the right.
    let plot_left = (x0 + Y_AREA) as i32;
    let plot_right = (x0 + cw - RIGHT_PAD) as i32;
    let mean_text = format!("grand mean {}", significant(index.mean, 4));
    let key_w = text_width(&mean_text, MEAN_PX) + 30.0;
    let name_w = f64::from(plot_right - plot_left) - key_w - 10.0;
    let head_y = (y0 + 4) as i32;
    root.draw(&Text::new(
        fit(&clean(&index.index), HEAD_PX, name_w),
        (plot_left, head_y),
        bold(HEAD_PX)
            .color(&INK)
            .pos(Pos::new(HPos::Left, VPos::Top)),
    ))
    .map_err(backend)?;
    let key_x = plot_right - key_w.round() as i32;
    let key_y = head_y + 7;
    root.draw(&plotters::element::DashedPathElement::new(
        [(key_x, key_y), (key_x + 22, key_y)],
        5,
        4,
        MUTED.stroke_width(2),
    ))
    .map_err(backend)?;
    root.draw(&Text::new(
        mean_text,
        (key_x + 28, key_y),
        text(MEAN_PX).pos(Pos::new(HPos::Left, VPos::Center)),
    ))
    .map_err(backend)?;

    let area = root.clone().shrink((x0, y0 + HEAD_H), (cw, ch - HEAD_H));
    let mut chart = ChartBuilder::on(&area)
        .y_label_area_size(Y_AREA)
        .x_label_area_size(x_area)
        .margin_right(RIGHT_PAD)
        .build_cartesian_2d(x_axis, y_axis)
        .map_err(backend)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .bold_line_style(GRID)
        .axis_style(AXIS)
        .label_style(text(TICK_PX))
        .axis_desc_style(text(DESC_PX))
        .set_all_tick_mark_size(4)
        .y_desc(clean(&index.y_label))
        .draw()
        .map_err(backend)?;

    // Separators between factors.
    for s in starts.iter().skip(1) {
        let x = s - 0.5 - FACTOR_GAP / 2.0;
        chart
            .draw_series(LineSeries::new(
                [(x, y_lo), (x, y_hi)],
                GRID.stroke_width(1),
            ))
            .map_err(backend)?;
    }
    chart
        .draw_series(DashedLineSeries::new(
            [(x_lo, index.mean), (x_hi, index.mean)],
            6,
            4,
            MUTED.stroke_width(1),
        ))
        .map_err(backend)?;

    let line = colour(0);
    let (px_x, px_y) = chart.plotting_area().get_pixel_range();
    let wrapped = labels(index, cw);
    for (k, (f, s)) in index.factors.iter().zip(&starts).enumerate() {
        let pts: Vec<(f64, f64)> =
            f.k.iter()
                .enumerate()
                .map(|(j, k)| (s + j as f64, *k))
                .collect();
        chart
            .draw_series(LineSeries::new(pts.iter().copied(), line.stroke_width(2)))
            .map_err(backend)?;
        chart
            .draw_series(pts.iter().map(|p| Circle::new(*p, 4, line.filled())))
            .map_err(backend)?;

        // The factor label, centred under its levels, wrapped to its room.
        let centre = s + (f.k.len() as f64 - 1.0) / 2.0;
        let (cx, _) = chart.backend_coord(&(centre, y_lo));
        for (n, line) in wrapped[k].iter().enumerate() {
            root.draw(&Text::new(
                line.clone(),
                (cx, px_y.end + 22 + (LABEL_LINE as i32) * n as i32),
                bold(FACTOR_PX)
                    .color(&INK)
                    .pos(Pos::new(HPos::Center, VPos::Top)),
            ))
            .map_err(backend)?;
        }
    }
    root.draw(&Rectangle::new(
        [(px_x.start, px_y.start), (px_x.end, px_y.end)],
        AXIS.stroke_width(1),
    ))
    .map_err(backend)?;
    Ok(())
}
