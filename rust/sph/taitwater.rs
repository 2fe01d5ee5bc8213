//! `pair_style sph/taitwater`: a weakly compressible liquid with Tait's equation of state,
//! P = B[(ρ/ρ₀)⁷ − 1], B = c₀² ρ₀/7, and Monaghan's artificial viscosity α.
//!
//! `pair_coeff I J rho0 c0 alpha h`: ρ₀ and c₀ belong to the types of the I range, α and h to
//! the type pair. `sph/taitwater/morris` ([`super::taitwater_morris`]) shares this equation of
//! state.

use super::eos::{AtomState, EquationOfState};
use super::force::{ForceStyle, Monaghan};
use crate::args::{Args, Bound, Result};

/// `sph/taitwater`.
pub type TaitWater = ForceStyle<TaitEos, Monaghan>;

/// Tait's equation of state for a weakly compressible liquid.
pub struct TaitEos;

/// Per-type Tait coefficients: reference density, sound speed and the stiffness B.
#[derive(Clone, Copy, Debug, Default)]
pub struct TaitCoeffs {
    pub rho0: f64,
    pub c0: f64,
    pub b: f64,
}

/// Tait's P/ρ² = B[(ρ/ρ₀)⁷ − 1]/ρ², the quantity the momentum equation uses.
#[inline(always)]
pub fn tait_p_over_rho2(rho: f64, rho0: f64, b: f64) -> f64 {
    let s = rho / rho0;
    let s3 = s * s * s;
    b * (s3 * s3 * s - 1.0) / (rho * rho)
}

/// Tait's local sound speed c = √(dP/dρ) = c₀ (ρ/ρ₀)³ (7B/ρ₀ = c₀²).
#[inline(always)]
pub fn tait_sound_speed(rho: f64, rho0: f64, c0: f64) -> f64 {
    let s = rho / rho0;
    c0 * s * s * s
}

/// Tait's stiffness B = c₀² ρ₀ / 7 from the reference density and sound speed.
pub fn tait_b(rho0: f64, c0: f64) -> f64 {
    c0 * c0 * rho0 / 7.0
}

impl EquationOfState for TaitEos {
    type Coeffs = TaitCoeffs;
    const WORDS: &'static [&'static str] = &["I", "J", "rho0", "c0", "viscosity", "h"];
    const EXAMPLE: &'static [&'static str] = &["*", "*", "1.0", "10.0", "0.1", "2.5"];
    const PER_TYPE: Option<&'static str> = Some("rho0 and c0");

    fn parse(a: &Args) -> Result<(f64, Option<TaitCoeffs>)> {
        let rho0 = a.real(2, "rho0", Bound::Positive)?;
        let c0 = a.real(3, "c0", Bound::NonNegative)?;
        let visc = a.coefficient(4, "viscosity", Bound::NonNegative)?;
        let b = tait_b(rho0, c0);
        if !b.is_finite() {
            return Err(a.error(format!(
                "pair_coeff rho0 = {rho0:?} and c0 = {c0:?} give a Tait stiffness B = c0^2 rho0/7 beyond double precision"
            )));
        }
        Ok((visc, Some(TaitCoeffs { rho0, c0, b })))
    }

    #[inline(always)]
    fn state(c: &TaitCoeffs, a: AtomState) -> [f64; 2] {
        [tait_p_over_rho2(a.rho, c.rho0, c.b), c.c0]
    }

    #[inline(always)]
    fn sound_speed(c: &TaitCoeffs, a: AtomState) -> f64 {
        tait_sound_speed(a.rho, c.rho0, c.c0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sph::cloud::*;
    use approx::assert_relative_eq;

    #[test]
    fn tait_is_zero_at_reference_density_and_stiffens() {
        let b = tait_b(1000.0, 10.0);
        assert_relative_eq!(b, 100.0 * 1000.0 / 7.0);
        assert_eq!(tait_p_over_rho2(1000.0, 1000.0, b), 0.0);
        let rho = 1010.0;
        let p = b * ((rho / 1000.0f64).powi(7) - 1.0);
        assert_relative_eq!(tait_p_over_rho2(rho, 1000.0, b), p / (rho * rho), max_relative = 1e-14);
        // dP/dρ at ρ₀ is c₀²
        let eps = 1e-4;
        let dp = (tait_p_over_rho2(1000.0 + eps, 1000.0, b) * (1000.0f64 + eps).powi(2)
            - tait_p_over_rho2(1000.0 - eps, 1000.0, b) * (1000.0f64 - eps).powi(2))
            / (2.0 * eps);
        assert_relative_eq!(dp, 100.0, max_relative = 1e-7);
    }

    #[test]
    fn tait_local_sound_speed_is_the_slope_of_the_pressure() {
        let (rho0, c0) = (1000.0, 10.0);
        let b = tait_b(rho0, c0);
        assert_eq!(tait_sound_speed(rho0, rho0, c0), c0);
        // 10 % compressed: c0 1.1^3 = 13.31, and the central difference of P agrees
        assert_relative_eq!(tait_sound_speed(1100.0, rho0, c0), 13.31, max_relative = 1e-14);
        let p = |r: f64| tait_p_over_rho2(r, rho0, b) * r * r;
        let eps = 1e-3;
        let c2 = (p(1100.0 + eps) - p(1100.0 - eps)) / (2.0 * eps);
        assert_relative_eq!(c2.sqrt(), 13.31, max_relative = 1e-8);
    }

    #[test]
    fn taitwater_two_particles_equal_the_closed_form() {
        for three_d in [false, true] {
            for approaching in [true, false] {
                let c = two_particles(three_d, approaching);
                let (rho0, c0, alpha, h) = (1000.0, 10.0, 0.8, 0.5);
                let mut p = style(PairKind::TaitWater, 1, &[&["1", "1", "1000", "10", "0.8", "0.5"]], &[]);
                let o = eval(&mut p, &c, &c.half_list(), three_d);

                let b = c0 * c0 * rho0 / 7.0;
                let pr = |k: usize| b * ((c.rho[k] / rho0).powi(7) - 1.0) / c.rho[k].powi(2);
                let cp = monaghan_closed_form(&c, [pr(0), pr(1)], c0, alpha, h, three_d);
                assert_pair_rates(&o, &c, &cp);
            }
        }
    }
}
