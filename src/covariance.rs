//! Covariance estimators (placeholder until the covariance work lands).
