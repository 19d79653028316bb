//! Fig 22: the Mohr–Coulomb failure plane under uniaxial compression.

use super::{Files, Inputs};
use crate::error::Result;
use crate::plot::curves::{Chart, Series, figure, palette};

/// Fig 22: Mohr circle and envelope for the model's φ, and the failure plane in the specimen.
pub fn fig22_mohr_coulomb(inp: &Inputs, out: &mut Files) -> Result<()> {
    let fit = &inp.fit;
    // Fig 22: Mohr–Coulomb schematic with the failure plane at 45° − φ/2 from σ1.
    // The model's own φ from its biaxial envelope; the middle of the paper's 40–50° otherwise.
    let (phi_deg, source) = match fit.friction_angle_deg {
        Some(p) => (p, "model's φ (biaxial tests)"),
        None => (45.0, "φ = 45°, the paper's 40–50° (no biaxial tests)"),
    };
    let mc = mohr_panel(phi_deg, source);
    let sketch = plane_panel(phi_deg);
    out.insert(
        "fig22_mohr_coulomb.svg".into(),
        figure(
            "Fig 22: Mohr–Coulomb failure plane under uniaxial compression",
            &[mc, sketch],
            2,
            600,
            460,
        )?
        .into_bytes(),
    );
    Ok(())
}

/// (a) The Mohr circle of uniaxial compression (σ1 = 1, σ3 = 0), the envelope of friction angle
/// `phi_deg` [deg] tangent to it, and the failure point.
fn mohr_panel(phi_deg: f64, source: &str) -> Chart {
    let phi = phi_deg.to_radians();
    let (s1, s3) = (1.0, 0.0);
    let (c0, r0) = (0.5 * (s1 + s3), 0.5 * (s1 - s3));
    let circle: Vec<(f64, f64)> = (0..=90)
        .map(|k| {
            let a = std::f64::consts::PI * k as f64 / 90.0;
            (c0 + r0 * a.cos(), r0 * a.sin())
        })
        .collect();
    let tangent = (c0 - r0 * phi.sin(), r0 * phi.cos());
    let cohesion = tangent.1 - tangent.0 * phi.tan();
    let envelope = vec![
        (-0.2, cohesion - 0.2 * phi.tan()),
        (1.1, cohesion + 1.1 * phi.tan()),
    ];
    Chart {
        title: format!("(a) {source}: φ = {phi_deg:.1}°"),
        x_label: "normal stress σ / σ1 (-)".into(),
        y_label: "shear stress τ / σ1 (-)".into(),
        band: None,
        equal_axes: true,
        series: vec![
            Series::line("Mohr circle, uniaxial compression", circle, palette(0)),
            Series::line(
                "Mohr–Coulomb envelope τ = c + σ tan φ",
                envelope,
                palette(1),
            ),
            Series::marked("failure point: 2α = 90° + φ", vec![tangent], palette(6)),
        ],
        ..Chart::default()
    }
}

/// (b) The specimen (width 1, height 2) under σ1 with the failure plane through its centre, at
/// α = 45° − φ/2 from the σ1 axis.
fn plane_panel(phi_deg: f64) -> Chart {
    let alpha = (45.0 - 0.5 * phi_deg).to_radians();
    let (px, py) = (0.9 * alpha.sin(), 0.9 * alpha.cos());
    let arrow = |y0: f64, dir: f64| {
        vec![
            (0.0, y0 + 0.45 * dir),
            (0.0, y0),
            (-0.08, y0 + 0.12 * dir),
            (0.0, y0),
            (0.08, y0 + 0.12 * dir),
        ]
    };
    Chart {
        title: format!(
            "(b) failure plane at 45° − φ/2 = {:.1}° from σ1",
            45.0 - 0.5 * phi_deg
        ),
        x_label: "x / width (-)".into(),
        y_label: "y / width (-)".into(),
        series: vec![
            Series::line(
                "specimen",
                vec![
                    (-0.5, -1.0),
                    (0.5, -1.0),
                    (0.5, 1.0),
                    (-0.5, 1.0),
                    (-0.5, -1.0),
                ],
                palette(6),
            ),
            Series::line("failure plane", vec![(-px, -py), (px, py)], palette(1)),
            Series::line("σ1", arrow(1.0, 1.0), palette(0)),
            Series::line("", arrow(-1.0, -1.0), palette(0)),
        ],
        equal_axes: true,
        ..Chart::default()
    }
}
