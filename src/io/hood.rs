//! The embedded hood: the thesis's case of study (70 via-points on a car hood's sealing bead,
//! one re-orientation zone). Made by the generator in `tests/hood_asset.rs`, which also checks
//! its properties against the thesis.

use crate::io::points_csv::{self, LoadedPoints, PointsError};

/// `assets/hood.csv`, compiled in.
pub const HOOD_CSV: &str = include_str!("../../assets/hood.csv");

/// The label the embedded hood carries in messages.
pub const HOOD_NAME: &str = "hood (embedded)";

/// The embedded hood's via-points.
pub fn hood() -> Result<LoadedPoints, PointsError> {
    points_csv::parse(
        HOOD_NAME,
        HOOD_CSV.as_bytes(),
        points_csv::ToolTip::default(),
    )
}
