//! Counter-based random streams: every draw of a run is addressed by the run's seed and by what
//! it is for, never by the order in which threads or chunks happen to ask for it.
//!
//! A [`Domain`] and the seed give a ChaCha8 key; the ChaCha nonce is the control step s; the
//! position inside that stream is (ℓ, k): AIS iteration ℓ gets 2^24 samples of 2^28 words each.
//! So the noise of sample k in iteration ℓ of step s is the same whichever thread draws it, in
//! whatever chunk, natively or in wasm. The planner's limits (K ≤ 100 000, L ≤ 1000,
//! mT ≤ 12 000) sit far inside these ranges.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// What a stream is for; each domain has its own key, so streams of different domains never meet.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Domain {
    /// Standard normals z of one sampled control sequence (keyed by step, iteration, sample).
    Noise,
    /// The AIS step's own draws between batches (PMC's resampling), keyed by step and iteration.
    Ais,
    /// An environment's random start state (MountainCar's x₀), keyed by the seed alone.
    Start,
}

impl Domain {
    fn tag(self) -> u64 {
        match self {
            Domain::Noise => 0x6e6f_6973_6500_0001,
            Domain::Ais => 0x6169_7300_0000_0002,
            Domain::Start => 0x7374_6172_7400_0003,
        }
    }
}

/// Words of stream space per sample (2^28) and samples per iteration (2^24).
const SAMPLE_SHIFT: u32 = 28;
const ITERATION_SHIFT: u32 = 52;

/// The keyed generator of one domain of one seed; cheap to clone and to position.
#[derive(Clone, Debug)]
pub struct Streams {
    base: ChaCha8Rng,
}

impl Streams {
    /// The streams of `domain` under `seed`.
    pub fn new(seed: u64, domain: Domain) -> Streams {
        let mut key = [0u8; 32];
        let mut state = seed ^ domain.tag();
        for chunk in key.chunks_exact_mut(8) {
            chunk.copy_from_slice(&splitmix64(&mut state).to_le_bytes());
        }
        Streams { base: ChaCha8Rng::from_seed(key) }
    }

    /// The stream of (control step `step`, AIS iteration `iteration`, sample `sample`).
    pub fn at(&self, step: u64, iteration: usize, sample: usize) -> ChaCha8Rng {
        debug_assert!(iteration < 1 << 16 && sample < 1 << 24, "stream index out of range");
        let mut rng = self.base.clone();
        rng.set_stream(step);
        rng.set_word_pos(((iteration as u128) << ITERATION_SHIFT) | ((sample as u128) << SAMPLE_SHIFT));
        rng
    }
}

/// The one stream of `domain` that depends on the seed alone (e.g. a start state).
pub fn stream(seed: u64, domain: Domain) -> ChaCha8Rng {
    Streams::new(seed, domain).at(0, 0, 0)
}

/// SplitMix64 (Steele, Lea, Flood 2014): spreads a 64-bit seed over the 256-bit ChaCha key.
fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}
