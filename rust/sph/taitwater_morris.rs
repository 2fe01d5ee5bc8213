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
