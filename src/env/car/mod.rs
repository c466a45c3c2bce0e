//! Car racing (placeholder until the car work lands).
