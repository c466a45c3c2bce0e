//! Car racing on the MPOPIS track (the environment itself lands in a later commit).

pub mod model;
pub mod tire;

pub use model::{CarState, X1Params};
pub use tire::fiala;
