//! What a solved case returns: scalar outputs and chart series.

use super::spec::Text;

/// A named (x, y) series a solver returns for charts, e.g. a force history.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub name: Text,
    pub x_label: Text,
    pub y_label: Text,
    pub points: Vec<(f64, f64)>,
}

/// What a successful case produces.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Outcome {
    /// Aligned with [`Solver::outputs`](super::Solver::outputs); `None` where an output does not apply
    /// to this case (e.g. `F_max` without `q` and `CdS`). SI units.
    pub values: Vec<Option<f64>>,
    pub series: Vec<Series>,
}
