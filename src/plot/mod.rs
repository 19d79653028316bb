//! Figures: one shared style and one file per figure family. Everything is drawn with plotters'
//! SVG backend (text stays `<text>`, no fonts needed); no plotters element that iterates a hash map
//! is used, so the bytes are deterministic.

pub mod curves;
pub mod figures;
pub mod maps;
pub mod rose;
pub mod style;
pub mod table;
