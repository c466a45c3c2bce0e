//! mpopi: MPPI and MPOPI (Model Predictive Optimized Path Integral) control.
#![warn(missing_docs)]

pub mod covariance;
pub mod env;
