//! Renderers of the report types. The terminal and Markdown tables still
//! live in `table.rs`, `run_table.rs` and `continuous_table.rs`; the HTML
//! pages are here.

pub mod html;
