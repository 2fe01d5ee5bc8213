//! Equations of state of the SPH pair styles, as pure functions of one particle's state.
//!
//! `rho` is the particle's density, `esph` its internal energy (extensive), `mass` its
//! mass and `cv` its heat capacity (extensive: mass times specific heat, so T = esph/cv), as
//! stored by `atom_style sph` (doc/conventions.md); `e` is the specific internal energy esph/mass.

/// Tait's equation of state for a weakly compressible liquid: P = B[(ρ/ρ₀)⁷ − 1].
/// Returns P/ρ², the quantity the momentum equation uses.
#[inline(always)]
pub fn tait_p_over_rho2(rho: f64, rho0: f64, b: f64) -> f64 {
    let s = rho / rho0;
    let s3 = s * s * s;
    b * (s3 * s3 * s - 1.0) / (rho * rho)
}

/// Tait's stiffness B = c₀² ρ₀ / 7 from the reference density and sound speed.
pub fn tait_b(rho0: f64, c0: f64) -> f64 {
    c0 * c0 * rho0 / 7.0
}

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

/// Parameters of the Noble–Abel stiffened gas (NASG; O. Le Métayer and R. Saurel,
/// Phys. Fluids 28, 046102, 2016), per unit mass: heat capacity ratio γ, stiffness P∞,
/// covolume b, heat-bond energy q, the entropy constant q′, and the heat capacities C_v, C_p.
/// (q′ and C_p enter only the entropy and Gibbs energy, which the SPH styles do not use.)
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NasgParams {
    pub gamma: f64,
    pub p_inf: f64,
    pub b: f64,
    pub q: f64,
    pub q_prime: f64,
    pub cv: f64,
    pub cp: f64,
}

/// NASG pressure from density and specific internal energy e = E/m:
/// P = (γ − 1)(e − q)/(v − b) − γ P∞ with v = 1/ρ, written as (γ − 1)(e − q) ρ/(1 − bρ) − γ P∞
/// (exactly (γ − 1)(e − q) ρ − γ P∞ when b = 0). Singular at ρ = 1/b.
#[inline(always)]
pub fn nasg_pressure(rho: f64, e: f64, p: &NasgParams) -> f64 {
    (p.gamma - 1.0) * (e - p.q) * rho / (1.0 - p.b * rho) - p.gamma * p.p_inf
}

/// NASG temperature (Albano et al. 2021, Eq. 8): T = (e − q)/C_v − (v − b) P∞/C_v, v = 1/ρ.
/// T < 0 exactly where P < −P∞ (then c² < 0): every state with e < q is one of them.
#[inline(always)]
pub fn nasg_temperature(rho: f64, e: f64, p: &NasgParams) -> f64 {
    let v_minus_b = (1.0 - p.b * rho) / rho;
    ((e - p.q) - v_minus_b * p.p_inf) / p.cv
}

/// NASG sound speed, c² = γ (P + P∞)/(ρ (1 − bρ)); NaN where c² < 0 (T < 0).
#[inline(always)]
pub fn nasg_sound_speed(rho: f64, e: f64, p: &NasgParams) -> f64 {
    let pr = nasg_pressure(rho, e, p);
    (p.gamma * (pr + p.p_inf) / (rho * (1.0 - p.b * rho))).sqrt()
}

#[cfg(test)]
mod nasg_tests;

#[cfg(test)]
mod tests {
    use super::*;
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
    fn ideal_gas_pressure_and_sound_speed() {
        let (f, c) = ideal_gas_state(2.0, 3.0, 1.5);
        // e = 2, P = 0.4 * 2 * 2 = 1.6, P/ρ² = 0.4
        assert_relative_eq!(f, 0.4, max_relative = 1e-15);
        assert_relative_eq!(c, 0.8f64.sqrt(), max_relative = 1e-15);
    }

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
}
