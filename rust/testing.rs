//! Helpers shared by the unit tests.

/// A small deterministic pseudo-random generator (no dependencies): uniform in [0, 1).
pub struct Lcg(pub u64);

impl Lcg {
    pub fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64) / ((1u64 << 53) as f64)
    }

    /// A vector with components uniform in [−scale/2, scale/2).
    pub fn vec3(&mut self, scale: f64) -> [f64; 3] {
        [scale * (self.next() - 0.5), scale * (self.next() - 0.5), scale * (self.next() - 0.5)]
    }
}
