//! Renderers of the report types ([`crate::contract`]): text tables for a
//! terminal and Markdown (`table`), self-contained HTML pages (`html`),
//! SVG plots ([`plot`], `svg`) and trace CSV (`csv`). A renderer lays
//! out figures; it never computes one of its own.

pub(crate) mod csv;
pub(crate) mod export;
pub(crate) mod html;
pub(crate) mod markdown;
pub mod plot;
pub(crate) mod settings;
pub(crate) mod svg;
pub(crate) mod table;
pub(crate) mod units;

pub use units::unit;
