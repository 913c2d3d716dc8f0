//! `borelli convert`'s result as tables, JSON and CSV.

use borelli_io::tools::c3d_conversion::C3dConversion;

use crate::output::{num, Cell, CsvTable, Render, Table};

impl Render for C3dConversion {
    fn tables(&self) -> Vec<Table> {
        let mut summary = Table::new(
            format!("{} converted", self.input.display()),
            &["quantity", "value"],
        );
        summary.push(vec!["markers".into(), self.markers.len().to_string()]);
        summary.push(vec!["frames".into(), self.frames.to_string()]);
        summary.push(vec!["frame rate (Hz)".into(), num(self.rate_hz, 2)]);
        summary.push(vec![
            "missing marker positions".into(),
            self.missing_marker_positions.to_string(),
        ]);
        summary.push(vec![
            "force platforms".into(),
            self.force_platforms.to_string(),
        ]);
        let replaced = |path: &std::path::Path| {
            let again = self.files.iter().any(|f| f.path == path && f.replaced);
            format!(
                "{}{}",
                path.display(),
                if again { " (replaced)" } else { "" }
            )
        };
        summary.push(vec!["marker file".into(), replaced(&self.marker_file)]);
        if let Some(grf) = &self.ground_reactions_file {
            summary.push(vec![
                "analog samples".into(),
                self.analog_samples.to_string(),
            ]);
            summary.push(vec!["ground reactions".into(), replaced(grf)]);
        }
        vec![summary]
    }

    fn csv(&self) -> CsvTable {
        let mut t = CsvTable::new([
            "input",
            "markers",
            "frames",
            "rate_hz",
            "missing_marker_positions",
            "force_platforms",
            "analog_samples",
            "marker_file",
            "ground_reactions_file",
        ]);
        t.push(vec![
            self.input.display().to_string().into(),
            self.markers.len().into(),
            self.frames.into(),
            self.rate_hz.into(),
            self.missing_marker_positions.into(),
            self.force_platforms.into(),
            self.analog_samples.into(),
            self.marker_file.display().to_string().into(),
            Cell::Text(
                self.ground_reactions_file
                    .as_ref()
                    .map(|p| p.display().to_string())
                    .unwrap_or_default(),
            ),
        ]);
        t
    }
}
