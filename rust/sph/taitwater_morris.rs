//! `pair_style sph/taitwater/morris`: the Tait liquid of [`super::taitwater`] with Morris'
//! laminar viscosity (Morris, Fox & Zhu 1997) instead of Monaghan's artificial one: an extra
//! pair force m_i m_j (μ_i + μ_j)/(ρ_i ρ_j) F_ij Δv.
//!
//! `pair_coeff I J rho0 c0 mu h`: ρ₀ and c₀ per type of the I range, the dynamic viscosity μ
//! and h per type pair.

use super::force::{ForceStyle, Morris};
use super::taitwater::TaitEos;

/// `sph/taitwater/morris`.
pub type TaitWaterMorris = ForceStyle<TaitEos, Morris>;

#[cfg(test)]
mod tests {
    use crate::sph::cloud::*;

    /// Morris viscosity decelerates a shear: the viscous part alone removes kinetic energy.
    #[test]
    fn morris_viscosity_dissipates() {
        let mut c = Cloud::random(40, false, 3, 1);
        c.rho = vec![1.0; 40]; // P = 0: only viscous forces remain
        let mut p = style(PairKind::TaitWaterMorris, 1, &[&["1", "1", "1.0", "3.0", "0.1", "0.5"]], &[]);
        let o = eval(&mut p, &c, &c.half_list(), false);
        let power: f64 = o.f.iter().zip(&c.v).map(|(f, v)| f[0] * v[0] + f[1] * v[1]).sum();
        assert!(power < 0.0, "viscous power {power} must be negative");
    }
}
