//! The shared style: sizes, fonts, and colours per mineral and per contact or crack class.

use plotters::style::RGBColor;

/// Font family of every text element.
pub const FONT: &str = "sans-serif";
/// Title font size [px].
pub const TITLE_SIZE: u32 = 18;
/// Axis label font size [px].
pub const LABEL_SIZE: u32 = 14;
/// Panel width of map figures [px].
pub const PANEL_WIDTH: u32 = 360;

/// Colour of mineral `k` (alkali feldspar, plagioclase, quartz, biotite, then a fallback cycle).
pub fn mineral_colour(k: usize) -> RGBColor {
    const C: [RGBColor; 8] = [
        RGBColor(236, 164, 150), // alkali feldspar: salmon
        RGBColor(160, 190, 225), // plagioclase: blue-grey
        RGBColor(225, 225, 215), // quartz: pale grey
        RGBColor(90, 60, 40),    // biotite: dark brown
        RGBColor(150, 200, 150),
        RGBColor(200, 170, 220),
        RGBColor(240, 210, 120),
        RGBColor(120, 120, 120),
    ];
    C[k % C.len()]
}

/// Flat-joint (intra-granular) contacts and cracks.
pub const INTRA: RGBColor = RGBColor(60, 60, 60);
/// Smooth-joint (inter-granular) contacts and cracks.
pub const INTER: RGBColor = RGBColor(200, 30, 30);
/// Grain-boundary lines.
pub const BOUNDARY: RGBColor = RGBColor(40, 40, 40);
