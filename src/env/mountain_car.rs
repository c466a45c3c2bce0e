//! MountainCar (placeholder until the core work lands).
