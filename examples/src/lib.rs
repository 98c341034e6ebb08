//! Support shared by the examples of the `granular` workspace: command-line options
//! (clap), the closing block of `name: value` lines, progress bars, SVG plots and PNG images.

pub mod cli;
pub mod png;
pub mod progress;
pub mod report;
pub mod scenes;
pub mod svg;

pub use cli::Output;
pub use report::Report;
