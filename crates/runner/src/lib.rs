//! # hmcvt-runner
//!
//! The `hmcvt` command: the only crate of the workspace that does IO. It
//! reads design and response files, calls `hmcvt-doe` (and, for simulated
//! designs, `hmcvt-sim`), and prints tables (comfy-table) and JSON reports
//! (serde_json). Data goes to stdout, diagnostics to stderr.
//!
//! The crate is layered; a module only uses the layers below it:
//!
//! - [`commands`] — one module per subcommand, each with its clap
//!   arguments: it reads its inputs, computes and renders;
//! - `render` — tables (terminal and Markdown), HTML pages, SVG plots and
//!   CSV, from the report types;
//! - `contract` — the report types, the JSON that is the tool's interface;
//! - [`input`] — the files the tool reads (designs, responses, published
//!   figures, the embedded designs), with one-line, place-naming errors;
//! - [`error`] and `output` — the input error, and files written whole.
//!
//! The modules are public for the binary's integration tests, benches and
//! examples (`tests/it`, `benches/`, `examples/accuracy.rs`), which drive
//! the commands' internals; the package is not published and this is not a
//! library API: library users take `hmcvt-doe` and `hmcvt-sim`.
//!
//! `main.rs` only parses the command line ([`cli::Cli`]) and maps errors to
//! exit statuses: [`error::InputError`] (anything the user can fix) is
//! status 2. This file only dispatches.
//!
//! ```
//! use clap::Parser;
//! use hmcvt_runner::{cli::Cli, execute};
//!
//! let cli = Cli::try_parse_from(["hmcvt", "array", "L4"]).unwrap();
//! let table = execute(&cli.command).unwrap();
//! assert!(table.contains("L4"));
//! ```

pub mod cli;
pub mod commands;
pub mod contract;
pub mod error;
pub mod input;
pub(crate) mod output;
pub mod render;

use cli::Command;

/// Runs one command and returns what it prints on stdout.
pub fn execute(command: &Command) -> anyhow::Result<String> {
    match command {
        Command::Array(args) => commands::array::command(args),
        Command::Analyze(args) => commands::analyze::command(args),
        Command::Run(args) => commands::run::command(args),
        Command::Check(args) => commands::check::command(args),
        Command::Sheet(args) => commands::sheet::command(args),
        Command::Ranges(args) => commands::ranges::command(args),
        Command::Schema(args) => Ok(commands::schema::command(args)),
        Command::Reproduce(args) => commands::reproduce::command(args),
        Command::Simulate(args) => commands::simulate::command(args),
        Command::Indices(args) => commands::indices::command(args),
        Command::Plan(args) => commands::sweep::plan_command(args),
        Command::Sweep(args) => commands::sweep::sweep_command(args),
        Command::Merge(args) => commands::sweep::merge_command(args),
        Command::Calibrate(args) => commands::calibrate::command(args),
    }
}
