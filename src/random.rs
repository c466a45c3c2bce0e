//! Counter-based random streams: every draw of a run is addressed by the run's seed and by what
//! it is for, never by the order in which threads or chunks happen to ask for it.
//!
//! A [`Domain`] and the seed give a ChaCha8 key; the ChaCha nonce is the control step s; the
//! position inside that stream is (ℓ, k): AIS iteration ℓ gets 2^24 samples of 2^28 words each.
//! So the noise of sample k in iteration ℓ of step s is the same whichever thread draws it, in
//! whatever chunk, natively or in wasm. The planner's limits (K ≤ 100 000, L ≤ 1000,
//! mT ≤ 12 000) sit far inside these ranges.

use core::convert::Infallible;
use rand::rand_core::TryRng;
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
    /// The ChaCha key as eight little-endian words (for [`NoiseStream`]).
    key: [u32; 8],
}

impl Streams {
    /// The streams of `domain` under `seed`.
    pub fn new(seed: u64, domain: Domain) -> Streams {
        let mut key = [0u8; 32];
        let mut state = seed ^ domain.tag();
        for chunk in key.chunks_exact_mut(8) {
            chunk.copy_from_slice(&splitmix64(&mut state).to_le_bytes());
        }
        let words = core::array::from_fn(|i| u32::from_le_bytes(key[4 * i..4 * i + 4].try_into().expect("4 bytes")));
        Streams { base: ChaCha8Rng::from_seed(key), key: words }
    }

    /// The stream of (control step `step`, AIS iteration `iteration`, sample `sample`).
    pub fn at(&self, step: u64, iteration: usize, sample: usize) -> ChaCha8Rng {
        let mut rng = self.base.clone();
        rng.set_stream(step);
        rng.set_word_pos(word_pos(iteration, sample));
        rng
    }
}

/// Where (ℓ, k)'s stream starts inside its step's ChaCha stream, in 32-bit words (a multiple of
/// 2^28, so a block boundary).
fn word_pos(iteration: usize, sample: usize) -> u128 {
    debug_assert!(iteration < 1 << 16 && sample < 1 << 24, "stream index out of range");
    ((iteration as u128) << ITERATION_SHIFT) | ((sample as u128) << SAMPLE_SHIFT)
}

impl Streams {
    /// The same stream as [`Streams::at`], from the faster generator of this target: in wasm the
    /// simd128 [`NoiseStream`] (rand_chacha has no SIMD there), natively rand_chacha's own.
    #[inline]
    pub fn noise_at(&self, step: u64, iteration: usize, sample: usize) -> NoiseRng {
        #[cfg(target_arch = "wasm32")]
        return self.lanes_at(step, iteration, sample);
        #[cfg(not(target_arch = "wasm32"))]
        return self.at(step, iteration, sample);
    }

    /// The same stream as [`Streams::at`], as a [`NoiseStream`] (on every target, for tests).
    pub fn lanes_at(&self, step: u64, iteration: usize, sample: usize) -> NoiseStream {
        let block = (word_pos(iteration, sample) / 16) as u64;
        NoiseStream { key: self.key, nonce: step, block, buf: [0; BUF_WORDS], index: BUF_WORDS }
    }
}

/// The generator of [`Streams::noise_at`] on this target (both give the same words).
#[cfg(target_arch = "wasm32")]
pub type NoiseRng = NoiseStream;
/// The generator of [`Streams::noise_at`] on this target (both give the same words).
#[cfg(not(target_arch = "wasm32"))]
pub type NoiseRng = ChaCha8Rng;

/// Words of keystream one refill of a [`NoiseStream`] makes: four ChaCha blocks, as rand_chacha.
const BUF_WORDS: usize = 64;

/// One ChaCha8 stream, the same words as [`ChaCha8Rng`] at the same key, nonce and position (so
/// every draw keeps its bits; tested), computed four blocks at a time with each state word in
/// one lane per block: simd128 registers in wasm (where rand_chacha has no SIMD), plain
/// `[u32; 4]` arrays elsewhere (natively only tests use it; rand_chacha is faster there). It
/// starts at a block boundary, as every stream of [`Streams::noise_at`] does.
#[derive(Clone, Debug)]
pub struct NoiseStream {
    key: [u32; 8],
    nonce: u64,
    /// The 64-bit block counter of the next refill.
    block: u64,
    buf: [u32; BUF_WORDS],
    /// Next unread word of `buf` (`BUF_WORDS`: empty).
    index: usize,
}

/// "expand 32-byte k": ChaCha's first four state words.
const SIGMA: [u32; 4] = [0x6170_7865, 0x3320_646e, 0x7962_2d32, 0x6b20_6574];

#[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
type Quad = [u32; 4];

#[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
#[inline(always)]
fn add(a: Quad, b: Quad) -> Quad {
    core::array::from_fn(|i| a[i].wrapping_add(b[i]))
}

#[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
#[inline(always)]
fn xor_rotl(a: Quad, b: Quad, n: u32) -> Quad {
    core::array::from_fn(|i| (a[i] ^ b[i]).rotate_left(n))
}

#[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
#[inline(always)]
fn quarter(x: &mut [Quad; 16], a: usize, b: usize, c: usize, d: usize) {
    x[a] = add(x[a], x[b]);
    x[d] = xor_rotl(x[d], x[a], 16);
    x[c] = add(x[c], x[d]);
    x[b] = xor_rotl(x[b], x[c], 12);
    x[a] = add(x[a], x[b]);
    x[d] = xor_rotl(x[d], x[a], 8);
    x[c] = add(x[c], x[d]);
    x[b] = xor_rotl(x[b], x[c], 7);
}

/// ChaCha8's four double rounds (columns, then diagonals) with the given quarter round.
#[inline(always)]
fn double_rounds<V>(x: &mut [V; 16], quarter: fn(&mut [V; 16], usize, usize, usize, usize)) {
    for _ in 0..4 {
        quarter(x, 0, 4, 8, 12);
        quarter(x, 1, 5, 9, 13);
        quarter(x, 2, 6, 10, 14);
        quarter(x, 3, 7, 11, 15);
        quarter(x, 0, 5, 10, 15);
        quarter(x, 1, 6, 11, 12);
        quarter(x, 2, 7, 8, 13);
        quarter(x, 3, 4, 9, 14);
    }
}

impl NoiseStream {
    /// The input state of the next four blocks, word by word, one lane per block: constants,
    /// key, the 64-bit counter (`block` + lane) and the nonce (the control step).
    #[inline(always)]
    fn input(&self) -> [[u32; 4]; 16] {
        let counter: [u64; 4] = core::array::from_fn(|i| self.block.wrapping_add(i as u64));
        core::array::from_fn(|w| match w {
            0..4 => [SIGMA[w]; 4],
            4..12 => [self.key[w - 4]; 4],
            12 => counter.map(|c| c as u32),
            13 => counter.map(|c| (c >> 32) as u32),
            14 => [self.nonce as u32; 4],
            _ => [(self.nonce >> 32) as u32; 4],
        })
    }

    /// The next four blocks of keystream (counter `block` … `block` + 3) into `buf`.
    #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
    fn refill(&mut self) {
        use core::arch::wasm32::*;
        #[inline(always)]
        fn quarter(x: &mut [v128; 16], a: usize, b: usize, c: usize, d: usize) {
            x[a] = u32x4_add(x[a], x[b]);
            let t = v128_xor(x[d], x[a]);
            x[d] = i8x16_shuffle::<2, 3, 0, 1, 6, 7, 4, 5, 10, 11, 8, 9, 14, 15, 12, 13>(t, t);
            x[c] = u32x4_add(x[c], x[d]);
            let t = v128_xor(x[b], x[c]);
            x[b] = v128_or(u32x4_shl(t, 12), u32x4_shr(t, 20));
            x[a] = u32x4_add(x[a], x[b]);
            let t = v128_xor(x[d], x[a]);
            x[d] = i8x16_shuffle::<3, 0, 1, 2, 7, 4, 5, 6, 11, 8, 9, 10, 15, 12, 13, 14>(t, t);
            x[c] = u32x4_add(x[c], x[d]);
            let t = v128_xor(x[b], x[c]);
            x[b] = v128_or(u32x4_shl(t, 7), u32x4_shr(t, 25));
        }
        let input = self.input().map(|q| u32x4(q[0], q[1], q[2], q[3]));
        let mut x = input;
        double_rounds(&mut x, quarter);
        // Lane b of word w belongs to block b: transpose each group of four words.
        for w in (0..16).step_by(4) {
            let [a, b, c, d] = [0, 1, 2, 3].map(|i| u32x4_add(x[w + i], input[w + i]));
            let (t0, t1) = (u32x4_shuffle::<0, 4, 1, 5>(a, b), u32x4_shuffle::<2, 6, 3, 7>(a, b));
            let (t2, t3) = (u32x4_shuffle::<0, 4, 1, 5>(c, d), u32x4_shuffle::<2, 6, 3, 7>(c, d));
            let rows = [
                u64x2_shuffle::<0, 2>(t0, t2),
                u64x2_shuffle::<1, 3>(t0, t2),
                u64x2_shuffle::<0, 2>(t1, t3),
                u64x2_shuffle::<1, 3>(t1, t3),
            ];
            for (blk, row) in rows.iter().enumerate() {
                let at = 16 * blk + w;
                let out: [u32; 4] = [
                    u32x4_extract_lane::<0>(*row),
                    u32x4_extract_lane::<1>(*row),
                    u32x4_extract_lane::<2>(*row),
                    u32x4_extract_lane::<3>(*row),
                ];
                self.buf[at..at + 4].copy_from_slice(&out);
            }
        }
        self.block = self.block.wrapping_add(4);
        self.index = 0;
    }

    /// The next four blocks of keystream (counter `block` … `block` + 3) into `buf`.
    #[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
    fn refill(&mut self) {
        let input = self.input();
        let mut x = input;
        double_rounds(&mut x, quarter);
        for (w, (xw, iw)) in x.iter().zip(&input).enumerate() {
            for b in 0..4 {
                self.buf[16 * b + w] = xw[b].wrapping_add(iw[b]);
            }
        }
        self.block = self.block.wrapping_add(4);
        self.index = 0;
    }

    #[inline(always)]
    fn word(&mut self) -> u32 {
        if self.index >= BUF_WORDS {
            self.refill();
        }
        let w = self.buf[self.index];
        self.index += 1;
        w
    }
}

impl TryRng for NoiseStream {
    type Error = Infallible;

    #[inline]
    fn try_next_u32(&mut self) -> Result<u32, Infallible> {
        Ok(self.word())
    }

    /// Two consecutive words, the first in the low half (as rand_core's block buffer).
    #[inline]
    fn try_next_u64(&mut self) -> Result<u64, Infallible> {
        if self.index + 1 < BUF_WORDS {
            let (lo, hi) = (self.buf[self.index], self.buf[self.index + 1]);
            self.index += 2;
            return Ok(u64::from(lo) | (u64::from(hi) << 32));
        }
        let lo = self.word();
        let hi = self.word();
        Ok(u64::from(lo) | (u64::from(hi) << 32))
    }

    /// Whole words, little-endian; a partial last word uses up that word (as rand_core).
    fn try_fill_bytes(&mut self, dst: &mut [u8]) -> Result<(), Infallible> {
        for chunk in dst.chunks_mut(4) {
            let w = self.word().to_le_bytes();
            chunk.copy_from_slice(&w[..chunk.len()]);
        }
        Ok(())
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
