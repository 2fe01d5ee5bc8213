//! `pair_style sph/lj`: a Lennard-Jones fluid in reduced units, with the equation of state of
//! F. H. Ree, J. Chem. Phys. 73, 5401 (1980), the temperature T = esph/cv, Monaghan's artificial
//! viscosity α, and the long-range correction of a fluid truncated at h added to P/ρ².
//!
//! `pair_coeff I J alpha h`, both per type pair.

use super::eos::{AtomState, EquationOfState};
use super::force::{ForceStyle, Monaghan};
use crate::args::{Args, Bound, Result};

/// `sph/lj`.
pub type Lj = ForceStyle<LjEos, Monaghan>;

/// Ree's Lennard-Jones equation of state.
pub struct LjEos;

/// Lennard-Jones fluid in reduced units, F. H. Ree, J. Chem. Phys. 73, 5401 (1980):
/// the Helmholtz free energy A/(NkT) as a polynomial in x = ρ β^(1/4), β = 1/T.
/// Returns (pressure, sound speed); the sound speed is 0 where c² ≤ 0 (inside the spinodal).
pub fn lennard_jones_state(rho: f64, temperature: f64) -> (f64, f64) {
    let beta = 1.0 / temperature;
    let sqrt_beta = beta.sqrt();
    let x = rho * sqrt_beta.sqrt();
    let x2 = x * x;
    let x3 = x2 * x;
    let x4 = x2 * x2;
    let x8 = x4 * x4;
    // d(A/NkT)/dx
    let a1 = 3.629 + 7.264 * x
        - beta * (3.492 - 18.698 * x + 35.505 * x2 - 31.816 * x3 + 11.195 * x4)
        - sqrt_beta * (5.369 + 13.16 * x + 18.525 * x2 - 17.076 * x3 + 9.32 * x4)
        + 10.4925 * x2
        + 11.46 * x3
        + 2.176 * x8 * x;
    // d²(A/NkT)/dx²
    let a2 = 7.264 + 20.985 * x + beta * (18.698 - 71.01 * x + 95.448 * x2 - 44.78 * x3)
        - sqrt_beta * (13.16 + 37.05 * x - 51.228 * x2 + 37.28 * x3)
        + 34.38 * x2
        + 19.584 * x8;
    let p = rho * temperature * (1.0 + a1 * x);
    let c2 = temperature * (1.0 + 2.0 * a1 * x + a2 * x2);
    (p, if c2 > 0.0 { c2.sqrt() } else { 0.0 })
}

/// Long-range correction to P/ρ² of a Lennard-Jones fluid truncated at the SPH cutoff h,
/// as `sph/lj` applies it (reduced units).
#[inline(always)]
pub fn lennard_jones_lrc(h: f64) -> f64 {
    let ih = 1.0 / h;
    let ih3 = ih * ih * ih;
    -11.1701 * (ih3 * ih3 * ih3 - 1.5 * ih3)
}

impl EquationOfState for LjEos {
    type Coeffs = ();
    const WORDS: &'static [&'static str] = &["I", "J", "viscosity", "h"];
    const EXAMPLE: &'static [&'static str] = &["*", "*", "0.1", "2.5"];
    const READS_CV: bool = true;
    const LONG_RANGE_CORRECTION: Option<fn(f64) -> f64> = Some(lennard_jones_lrc);

    fn parse(a: &Args) -> Result<(f64, Option<()>)> {
        Ok((a.coefficient(2, "viscosity", Bound::NonNegative)?, None))
    }

    #[inline(always)]
    fn state(_c: &(), a: AtomState) -> [f64; 2] {
        let (pr, c) = lennard_jones_state(a.rho, a.esph / a.cv);
        [pr / (a.rho * a.rho), c]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sph::cloud::*;
    use approx::assert_relative_eq;

    /// The low-density limit is the ideal gas, P → ρT.
    #[test]
    fn lennard_jones_dilute_limit_is_ideal() {
        let (p, c) = lennard_jones_state(1e-6, 2.0);
        assert_relative_eq!(p, 2e-6, max_relative = 1e-5);
        assert_relative_eq!(c, 2.0f64.sqrt(), max_relative = 1e-5);
    }

    /// c² = (∂P/∂ρ) at constant T from the same free energy (the form used by the style).
    #[test]
    fn lennard_jones_sound_speed_is_isothermal_derivative() {
        let (rho, t) = (0.6, 1.8);
        let eps = 1e-6;
        let dp = (lennard_jones_state(rho + eps, t).0 - lennard_jones_state(rho - eps, t).0) / (2.0 * eps);
        let c = lennard_jones_state(rho, t).1;
        assert_relative_eq!(c * c, dp, max_relative = 1e-6);
    }

    #[test]
    fn lennard_jones_lrc_vanishes_where_h6_is_two_thirds() {
        let h = (2.0f64 / 3.0).powf(1.0 / 6.0);
        assert!(lennard_jones_lrc(h).abs() < 1e-13);
        assert_relative_eq!(lennard_jones_lrc(1.0), 11.1701 * 0.5, max_relative = 1e-15);
    }

    #[test]
    fn lj_long_range_correction_is_added_once_per_particle() {
        let c = two_particles(true, false); // receding: no artificial viscosity
        let h: f64 = 1.0;
        let mut p = style(PairKind::Lj, 1, &[&["1", "1", "0.5", "1.0"]], &[]);
        let mut c = c;
        c.rho = vec![0.7, 0.65];
        let o = eval(&mut p, &c, &c.half_list(), true);
        let lrc = -11.1701 * (1.0 / h.powi(9) - 1.5 / h.powi(3));
        let pr = |k: usize| lennard_jones_state(c.rho[k], c.esph[k] / c.cv[k]).0 / (c.rho[k] * c.rho[k]) + lrc;
        let del = [-0.3, -0.2, -0.1];
        let r = (0.09f64 + 0.04 + 0.01).sqrt();
        let m = c.mass[1];
        let scalar = -m * m * (pr(0) + pr(1)) * lucy_f(r, h, true);
        for (f, d) in o.f[0].iter().zip(del) {
            assert_relative_eq!(*f, scalar * d, max_relative = 1e-12);
        }
    }
}
