//! Names of the files exported per UCS case into `figures/<study>/` (`label`: the case label,
//! e.g. `R2.00-th000`), defined once: the figures stage writes them, the report links them.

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
