//! Names of the data files exported into `figures/<study>/`, defined once: the figures stage
//! writes them, the report links them. Per UCS case they take the case label (`label`, e.g.
//! `R2.00-th000`); the figures and tables are named by their stems in `plot::figures`.

/// The sweep table (one row per UCS test), as CSV.
pub const SWEEP_CSV: &str = "table_sweep.csv";
/// The same, as Parquet.
pub const SWEEP_PARQUET: &str = "table_sweep.parquet";
/// The chosen calibration evaluation's load histories: UCS and Brazilian, CSV and Parquet.
pub const CALIBRATION_HISTORIES: [&str; 4] = [
    "history_calibration_ucs.csv",
    "history_calibration_ucs.parquet",
    "history_calibration_brazilian.csv",
    "history_calibration_brazilian.parquet",
];
/// The integer codes of the VTK files' categorical arrays, with the mineral names.
pub const VTK_CODES: &str = "vtk_codes.json";
/// A UCS test's ParaView time series (balls and joints, cracks, platens), as named in
/// [`ucs_file`].
pub const SERIES_PVDS: [&str; 3] = ["series.pvd", "cracks_series.pvd", "platens_series.pvd"];

/// A biaxial test's load history at the confining stress labelled `sigma3` (e.g. `s5.0MPa`),
/// `ext` `csv` or `parquet`.
pub fn biaxial_history(sigma3: &str, ext: &str) -> String {
    format!("history_biaxial_{sigma3}.{ext}")
}

/// The assembled specimen's VTK file.
pub fn specimen_vtp(label: &str) -> String {
    format!("specimen_{label}.vtp")
}

/// The grains holding balls, as text.
pub fn grains_txt(label: &str) -> String {
    format!("grains_{label}.txt")
}

/// The grains holding balls, as DXF.
pub fn grains_dxf(label: &str) -> String {
    format!("grains_{label}.dxf")
}

/// A file of the case's UCS test (`file`: its name in the ucs stage's entry, e.g. `peak.vtp`).
pub fn ucs_file(label: &str, file: &str) -> String {
    format!("ucs_{label}_{file}")
}

/// The UCS test's load history, as CSV.
pub fn history_csv(label: &str) -> String {
    format!("history_ucs_{label}.csv")
}

/// The UCS test's load history, as Parquet.
pub fn history_parquet(label: &str) -> String {
    format!("history_ucs_{label}.parquet")
}

/// The case label of a [`history_csv`] name.
pub fn label_of_history_csv(name: &str) -> Option<&str> {
    name.strip_prefix("history_ucs_")?.strip_suffix(".csv")
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_history_name_gives_back_its_label() {
        let name = super::history_csv("R2.00-th015");
        assert_eq!(super::label_of_history_csv(&name), Some("R2.00-th015"));
        assert_eq!(
            super::label_of_history_csv("history_biaxial_s5.0MPa.csv"),
            None
        );
    }
}
