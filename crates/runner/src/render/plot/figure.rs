//! What a plot shows — series, panels, markers, main effects — its error,
//! and the checks every plot makes of its input.

/// Series longer than this are decimated to at most four points per pixel
/// column of the plotting area (see the module docs).
pub const DECIMATE_ABOVE: usize = 4000;

/// Largest accepted magnitude of a plotted value. Beyond it axis arithmetic
/// and tick labels lose meaning; such values are reported as
/// [`PlotError::OutOfRange`].
pub const MAX_ABS_VALUE: f64 = 1e15;

/// Largest accepted canvas width or height, in pixels.
pub const MAX_CANVAS: u32 = 16_384;

/// One named curve of a panel: `(x, y)` points, x usually time in seconds.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text, e.g. `"input shaft"`.
    pub name: String,
    /// The points, in drawing order (x non-decreasing for a time trace).
    pub points: Vec<(f64, f64)>,
}

/// One panel of a [`super::time_plot`]: its series share the panel's y axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Heading drawn above the panel, e.g. `"Shaft speeds"`.
    pub title: String,
    /// Y-axis label with its unit, e.g. `"speed (r/min)"`.
    pub y_label: String,
    /// The curves, each drawn in its own colour and named in the legend.
    pub series: Vec<Series>,
}

/// A vertical line across every panel of a time plot at `x`, labelled above
/// the first panel (e.g. a clutch command time). Markers at the same `x` share
/// one label; markers outside the plotted x range are not drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    /// Position on the x axis.
    pub x: f64,
    /// Label, e.g. `"C1,C3 on"`.
    pub label: String,
}

/// The level means of one factor for one index.
#[derive(Debug, Clone, PartialEq)]
pub struct FactorEffect {
    /// Factor name, e.g. `"A"` or `"C1,C3"`; written under its levels.
    pub label: String,
    /// K of level 1, 2, … (the mean response at that level).
    pub k: Vec<f64>,
}

/// The main effects of every factor on one index: one panel of a
/// [`super::main_effects_plot`].
#[derive(Debug, Clone, PartialEq)]
pub struct MainEffects {
    /// The index, used as the panel title, e.g. `"impact (m/s³)"`.
    pub index: String,
    /// The grand mean of the index over all runs (the dashed line).
    pub mean: f64,
    /// The y axis' label, e.g. `K (level mean)`.
    pub y_label: String,
    /// The factors, drawn left to right in this order.
    pub factors: Vec<FactorEffect>,
}

/// Why a plot could not be drawn.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlotError {
    /// Nothing to draw: `what` says which part is empty.
    #[error("nothing to plot: {what}")]
    Empty {
        /// E.g. `panel "Shaft speeds": series "input" has no points`.
        what: String,
    },
    /// A NaN or infinite value.
    #[error("non-finite value in {location}")]
    NonFinite {
        /// Panel, series and point, with the offending value.
        location: String,
    },
    /// A finite value too large to plot (beyond [`MAX_ABS_VALUE`]).
    #[error("value out of plottable range (|v| > {max:e}) in {location}")]
    OutOfRange {
        /// Panel, series and point, with the offending value.
        location: String,
        /// The limit, [`MAX_ABS_VALUE`].
        max: f64,
    },
    /// A point of a level axis ([`crate::render::plot::level_plot`]) whose
    /// x is not a level's position 1, 2, …, `levels`.
    #[error("{location}: x is not one of the levels 1 to {levels}")]
    NotALevel {
        /// Panel, series and point, with the offending x.
        location: String,
        /// The number of levels.
        levels: usize,
    },
    /// The canvas cannot hold the layout (zero size included).
    #[error(
        "canvas {width}x{height} px is too small for this plot (needs at least {min_width}x{min_height} px)"
    )]
    CanvasTooSmall {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
        /// Smallest width that fits.
        min_width: u32,
        /// Smallest height that fits.
        min_height: u32,
    },
    /// The canvas is larger than [`MAX_CANVAS`] in a dimension.
    #[error("canvas {width}x{height} px is too large (at most {max} px each way)")]
    CanvasTooLarge {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
        /// The limit, [`MAX_CANVAS`].
        max: u32,
    },
    /// The plotting backend failed.
    #[error("plot backend error: {0}")]
    Backend(String),
}

/// Converts any plotters drawing error.
pub(super) fn backend<E: std::fmt::Display>(e: E) -> PlotError {
    PlotError::Backend(e.to_string())
}

/// Checks one value: finite and within [`MAX_ABS_VALUE`]. `location` is only
/// built on failure.
pub(super) fn check_value(v: f64, location: impl FnOnce() -> String) -> Result<(), PlotError> {
    if !v.is_finite() {
        return Err(PlotError::NonFinite {
            location: location(),
        });
    }
    if v.abs() > MAX_ABS_VALUE {
        return Err(PlotError::OutOfRange {
            location: location(),
            max: MAX_ABS_VALUE,
        });
    }
    Ok(())
}

/// Checks the canvas against the limits and the layout's minimum.
pub(super) fn check_canvas(size: (u32, u32), min: (u32, u32)) -> Result<(), PlotError> {
    let (width, height) = size;
    if width > MAX_CANVAS || height > MAX_CANVAS {
        return Err(PlotError::CanvasTooLarge {
            width,
            height,
            max: MAX_CANVAS,
        });
    }
    if width < min.0 || height < min.1 {
        return Err(PlotError::CanvasTooSmall {
            width,
            height,
            min_width: min.0,
            min_height: min.1,
        });
    }
    Ok(())
}
