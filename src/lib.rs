//! mpopi: MPPI and MPOPI (Model Predictive Optimized Path Integral) control, after Asmar et al.,
//! "Model Predictive Optimized Path Integral Strategies", ICRA 2023.
//!
//! Crate map, from the top layer down: a module uses only the modules listed below it. The
//! worlds sit between the registry above them ([`world`]) and the types they fill in to join
//! it ([`env::registry`]).
//! - `wasm` (wasm32 only): the wasm-bindgen facade the page's workers use.
//! - [`report`] (native only): tables, CSV and SVG plots from a sweep's trial lines.
//! - [`sweep`] (native only): resumable, shardable sweeps of many cells × trials into JSON lines.
//! - [`lens`]: a recorded control step projected onto a plane of sequence space, the grid of
//!   costs under it, and the proposal's correlations across time (the page's inspector views).
//! - [`experiment`]: seeded trials and summaries with confidence intervals (CLI and page).
//! - [`episode`]: one episode's control-step loop, shared by the CLI's trials and the page,
//!   its digest and its world's log.
//! - [`world`]: the registry of worlds and [`world::World`], the one type that runs any of them.
//! - [`pool`]: rollouts away from the planner (the page's rollout workers): a world's replica
//!   that replays an episode's log, and the pieces a batch is split into.
//! - [`planner`]: the loop shared by MPPI and MPOPI (sampling, rollouts, weights, shift).
//! - [`ais`]: one type per AIS strategy (μ, μΣ, PMC, CE, CMA-ES) behind one trait.
//! - [`disturb`]: scheduled pushes (kicks) applied to a run at given control steps.
//! - [`budget`]: memory and time estimates of a planner, and the guard that refuses too much.
//! - [`env`](mod@env): the `Environment` trait and the worlds (MountainCar, car racing, the Table II
//!   robots, the 2-D lesson's valley, CartPole); knows nothing of planners, only of the
//!   settings a world gives as its defaults.
//! - [`settings`]: planner parameters with the reference's defaults and their validation.
//! - [`covariance`]: the covariance estimators CE can use.
//! - [`random`]: counter-based random streams keyed by seed, step, iteration and sample.
//! - [`lanes`]: f64 lanes with lane-wise IEEE arithmetic and a portable sin/cos (SIMD batches).
//! - [`message`]: message text (a learner's input echoed back, cut short).
#![warn(missing_docs)]

pub mod ais;
pub mod budget;
pub mod covariance;
pub mod disturb;
pub mod env;
pub mod episode;
pub mod experiment;
pub mod lanes;
pub mod lens;
pub mod message;
pub mod planner;
pub mod pool;
pub mod random;
#[cfg(not(target_arch = "wasm32"))]
pub mod report;
pub mod settings;
#[cfg(not(target_arch = "wasm32"))]
pub mod sweep;
#[cfg(target_arch = "wasm32")]
pub mod wasm;
pub mod world;

pub use env::Environment;
pub use planner::Planner;
pub use settings::{Method, PlannerSettings, SettingsError};
