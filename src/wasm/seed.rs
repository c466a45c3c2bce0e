//! A fresh seed from the platform's randomness, for the page's "New seed" button.
//!
//! Everything else in the crate is seeded and reproducible; this is the one place that reads
//! entropy: `getrandom` with its `wasm_js` backend, i.e. the browser's (or node's)
//! `crypto.getRandomValues`. The seed it returns then makes the run reproducible again (it goes
//! into the link and the `mpopi run --seed` command).

use wasm_bindgen::prelude::*;

/// Largest seed [`random_seed`] draws: six digits, short enough to read out in a lecture and type
/// on the command line (the core accepts any u64).
pub const MAX_RANDOM_SEED: u32 = 999_999;

/// A seed drawn uniformly from 1 ..= [`MAX_RANDOM_SEED`] with the platform's randomness
/// (rejection sampling, so no value is more likely than another). Throws when the platform
/// offers no randomness.
#[wasm_bindgen]
pub fn random_seed() -> Result<u32, JsError> {
    // The largest multiple of MAX_RANDOM_SEED that fits in u32: draws at or above it are redrawn.
    let zone = u32::MAX - u32::MAX % MAX_RANDOM_SEED;
    loop {
        let x = getrandom::u32().map_err(|e| JsError::new(&format!("no platform randomness for a new seed: {e}")))?;
        if x < zone {
            return Ok(1 + x % MAX_RANDOM_SEED);
        }
    }
}
