//! `mpopi`: run seeded MPPI/MPOPI trials, sweeps of the paper's experiments, their reports, and
//! benchmarks from the command line. Native only: the page is the wasm front end.

#[cfg(not(target_arch = "wasm32"))]
mod bench;
#[cfg(not(target_arch = "wasm32"))]
mod cli;
#[cfg(not(target_arch = "wasm32"))]
mod output;
#[cfg(not(target_arch = "wasm32"))]
mod rollout;

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    cli::main()
}

/// On wasm the crate's tests still build every target; the CLI itself does nothing there.
#[cfg(target_arch = "wasm32")]
fn main() {}
