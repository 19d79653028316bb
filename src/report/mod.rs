//! The literate report, rendered from one run's results: [`sections`] turns each result into the
//! values of one section of the template, [`tables`] turns a figure table's CSV into a Markdown
//! table, [`render`] renders the template to Markdown and HTML. What it reads from the cache is
//! gathered by the report stage (`pipeline::stages::report`); everything here is pure.

pub mod render;
pub mod sections;
pub mod tables;

pub use render::{html, markdown};

/// The report template, compiled into the binary (its digest enters the report stage's key).
pub const TEMPLATE: &str = include_str!("../../paper/report.md.j2");
