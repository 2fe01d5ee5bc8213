//! `pair_style sph/idealgas`: an ideal gas, P = (γ − 1) ρ e with e = esph/m and γ = 1.4 (a
//! diatomic gas), with Monaghan's artificial viscosity α.
//!
//! `pair_coeff I J alpha h`, both per type pair; the gas needs no per-type coefficients.

use super::eos::{AtomState, EquationOfState};
use super::force::{ForceStyle, Monaghan};
use crate::args::{Args, Bound, Result};

/// `sph/idealgas`.
pub type IdealGas = ForceStyle<IdealGasEos, Monaghan>;

/// The ideal gas of `sph/idealgas`.
pub struct IdealGasEos;

/// γ − 1 of the ideal gas of `sph/idealgas` (γ = 1.4, a diatomic gas).
pub const IDEAL_GAS_GAMMA_MINUS_1: f64 = 0.4;

/// Ideal gas: P = (γ − 1) ρ e with e = E/m. Returns (P/ρ², sound speed sqrt((γ − 1) e)).
/// (The sound speed is the isothermal-like form upstream uses, kept for equal numbers.)
#[inline(always)]
pub fn ideal_gas_state(rho: f64, esph: f64, mass: f64) -> (f64, f64) {
    let p_over_rho2 = IDEAL_GAS_GAMMA_MINUS_1 * esph / mass / rho;
    let c = (IDEAL_GAS_GAMMA_MINUS_1 * esph / mass).sqrt();
    (p_over_rho2, c)
}

impl EquationOfState for IdealGasEos {
    type Coeffs = ();
    const WORDS: &'static [&'static str] = &["I", "J", "viscosity", "h"];
    const EXAMPLE: &'static [&'static str] = &["*", "*", "0.1", "2.5"];

    fn parse(a: &Args) -> Result<(f64, Option<()>)> {
        Ok((a.coefficient(2, "viscosity", Bound::NonNegative)?, None))
    }

    #[inline(always)]
    fn state(_c: &(), a: AtomState) -> [f64; 2] {
        let (f, c) = ideal_gas_state(a.rho, a.esph, a.mass);
        [f, c]
    }

    /// The adiabatic sound speed √(γ P/ρ) = √(γ (γ − 1) e): the energy equation makes the gas
    /// adiabatic, so sound travels faster than the √((γ − 1) e) of [`ideal_gas_state`].
    #[inline(always)]
    fn sound_speed(_c: &(), a: AtomState) -> f64 {
        ((1.0 + IDEAL_GAS_GAMMA_MINUS_1) * IDEAL_GAS_GAMMA_MINUS_1 * a.esph / a.mass).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn ideal_gas_pressure_and_sound_speed() {
        let (f, c) = ideal_gas_state(2.0, 3.0, 1.5);
        // e = 2, P = 0.4 * 2 * 2 = 1.6, P/ρ² = 0.4
        assert_relative_eq!(f, 0.4, max_relative = 1e-15);
        assert_relative_eq!(c, 0.8f64.sqrt(), max_relative = 1e-15);
        // adiabatic: γ P/ρ = 1.4 * 1.6/2 = 1.12
        let a = AtomState { rho: 2.0, esph: 3.0, cv: f64::NAN, mass: 1.5 };
        assert_relative_eq!(IdealGasEos::sound_speed(&(), a), 1.12f64.sqrt(), max_relative = 1e-15);
    }
}
