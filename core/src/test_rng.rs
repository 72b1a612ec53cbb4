//! The unit tests' random numbers: a small deterministic xorshift64
//! generator, so that every run draws the same cases.

use fixed::types::I32F32;

/// Marsaglia's xorshift64 (shifts 13, 7, 17); the state must not be zero.
pub(crate) struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }

    /// A value in `-1..1` as `I32F32`, times `scale`.
    pub fn unit(&mut self, scale: i64) -> I32F32 {
        I32F32::from_bits(((self.next() as i64) >> 31) * scale)
    }
}
