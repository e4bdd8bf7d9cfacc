//! The error of one case.

/// Why one case failed. The row is kept with `status=error` and this message.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct CaseError {
    pub message: String,
}

impl CaseError {
    pub fn new(message: impl Into<String>) -> Self {
        CaseError {
            message: message.into(),
        }
    }

    /// A case error carrying another error's message (a model's typed error,
    /// say): `result.map_err(CaseError::of)`.
    pub fn of(e: impl std::fmt::Display) -> Self {
        CaseError::new(e.to_string())
    }
}
