//! Car racing on the MPOPIS track (the environment itself lands in a later commit).

pub mod model;
pub mod tire;
pub mod track;

pub use model::{CarState, X1Params};
pub use tire::fiala;
pub use track::{DistanceMode, Nearest, Track, HALF_WIDTH};
