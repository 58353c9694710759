//! SVG plots of shift runs and of main effects, drawn with `plotters`.
//!
//! Two pure functions return the SVG text; the caller decides where it goes
//! (this module does no file IO):
//!
//! - [`time_plot`] / [`time_plot_with_markers`]: panels stacked vertically on
//!   one shared time axis, one colour per series with a legend beside each
//!   panel, and optional vertical markers (for example the clutch command
//!   times) — the layout of the study's Figures 11, 12, 15 and 16: shaft
//!   speeds, output torque, impact.
//! - [`level_plot`]: the same stacked panels over the levels of a factor
//!   (ticks 1, 2, …, labelled, no fractional ticks): the interaction plot.
//! - [`main_effects_plot`]: one panel per index in a grid, the level means K
//!   of every factor as line-and-point segments side by side (Minitab's
//!   main-effects layout), the grand mean as a dashed horizontal line.
//!
//! # Fonts: none are loaded
//!
//! `plotters` is built with `default-features = false` and only
//! `svg_backend` + `line_series`, so neither its `ttf` feature (font-kit,
//! fontconfig, freetype) nor `ab_glyph` is compiled in. Without them plotters
//! 0.3 falls back to its "naive" font module: text *measurement*
//! (`estimate_layout`, used for legends and label areas) is a fixed
//! per-character estimate, and glyph *drawing* is unavailable — but the SVG
//! backend never draws glyphs: it overrides `draw_text` and writes a
//! `<text font-family="sans-serif">` element that the viewer renders. So the
//! output needs no font on the machine that makes it, and the bytes are the
//! same everywhere (CI without fonts included).
//!
//! Embedding a font for `ab_glyph` was considered and rejected: it would only
//! make the *measurement* exact for that one font, while the viewer still
//! renders `<text>` with its own sans-serif, so it buys nothing for SVG and
//! costs a binary asset. Instead this module never relies on plotters'
//! measurement for anything that matters: all layout (legend column width,
//! label areas, marker-label rows, truncation) uses our own conservative
//! estimate of 0.6 em per character (typical sans-serif text is 0.5–0.55 em),
//! and every text sits in space reserved for it, so a slightly wider or
//! narrower viewer font cannot make text cover data. Legends sit in a column
//! to the right of the panels, never inside the plotting area.
//!
//! # Determinism
//!
//! The same input gives byte-identical SVG: the SVG backend writes integer
//! pixel coordinates, axis ticks and their labels are computed here (a "nice
//! numbers" rule with fixed decimal places, no `{:?}` of floats), colours come
//! from a fixed palette in series order, markers are ordered by a total order
//! on their time and then their input order, and nothing depends on the
//! clock, the environment or hash-map order.
//!
//! # Decimation
//!
//! A series with more than [`DECIMATE_ABOVE`] points is reduced before
//! drawing with the M4 rule: the x range is cut into one bucket per pixel
//! column of the plotting area and each bucket keeps at most four points —
//! its first, last, lowest and highest — in their original order. The drawn
//! line is then indistinguishable at that resolution (every extreme survives,
//! so spikes are not lost), and a series costs at most four points per pixel
//! column: a three-panel shift plot of five 10 s traces at 1 kHz (50 000
//! points) is about 75 kB instead of half a megabyte. See [`decimate`]. Decimation assumes x is non-decreasing
//! (time); an unsorted series that is decimated is drawn in x order.
//!
//! # Robustness
//!
//! No input panics. Empty inputs, NaN or infinite values (the error names the
//! panel, the series and the point), magnitudes beyond [`MAX_ABS_VALUE`] and
//! canvases too small for the layout or larger than [`MAX_CANVAS`] pixels are
//! [`PlotError`]s. A flat series (all values equal, or a single point) gets a
//! padded axis range. Control characters in labels are replaced so the SVG
//! stays well-formed XML.

mod axis;
mod decimate;
mod effects;
mod figure;
pub(crate) mod style;
pub(crate) mod taguchi;
mod time;

pub use decimate::decimate;
pub use effects::main_effects_plot;
pub use figure::{
    DECIMATE_ABOVE, FactorEffect, MAX_ABS_VALUE, MAX_CANVAS, MainEffects, Marker, Panel, PlotError,
    Series,
};
pub use time::{XAxis, level_plot, time_plot, time_plot_with_markers};
