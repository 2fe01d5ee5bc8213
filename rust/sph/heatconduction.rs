//! `pair_style sph/heatconduction`: heat conduction between SPH particles (Cleary & Monaghan
//! 1999), dE_i/dt = Σ_j 2 m_i m_j/(m_i + m_j) (ρ_i + ρ_j)/(ρ_i ρ_j) D (E_i − E_j) F_ij.
//!
//! `pair_coeff I J D h`, both per type pair.

use super::base::{base_field, with_kernel, Base, Example, KernelLoop, Needs, PairStyle, RatesStyle, Scene, VirialRequest};
use super::dt_reset::{self, Limits, Motion, StepLimit};
use super::kernel::{Dim, Kernel};
use super::loops::{self, TypePairs};
use super::tally::Tally;
use super::timestep::{Limit, LimitKind};
use super::viscosity::ViscosityRules;
use super::{NeighborList, Particles, Rates};
use crate::args::{Bound, Result};

/// `sph/heatconduction`.
pub struct HeatConduction {
    base: Base,
}

impl PairStyle for HeatConduction {
    /// Heat only: no velocities, no forces whose units must agree.
    const NEEDS: Needs = Needs { rho: true, esph: true, vest: false, cv: false, units: false };
    const EXAMPLE: Example = Example { settings: &[], coeff: &["*", "*", "0.05", "2.5"] };

    fn new(label: String) -> Self {
        HeatConduction { base: Base::new(label) }
    }

    base_field!();

    fn coeff(&mut self, ntypes: usize, words: &[&str], setflag: &mut [i32]) -> Result<()> {
        let b = &mut self.base;
        let parse = |a: &crate::args::Args| Ok((a.coefficient(2, "D", Bound::NonNegative)?, None::<()>));
        b.table.coeff(&b.label, &["I", "J", "D", "h"], 3, ntypes, words, setflag, parse)?;
        Ok(())
    }

    fn init(&mut self, _viscosity: Option<&ViscosityRules>) -> Result<()> {
        self.base.table.init(&self.base.label, None, false)
    }

    /// The heat-diffusion limit C h²/D (C = 0.1 in 2D, 0.09 in 3D).
    fn dt_limits(&self, stats: &[[f64; 3]], three_d: bool) -> Vec<Limit> {
        self.base.limits(stats, three_d, false, |sp| Some((LimitKind::HeatDiffusion, sp.transport, "pair_coeff D")))
    }

    /// The heat-diffusion limit C h²/D of each type pair of a group atom's type.
    fn atom_limits(&self, p: &Particles, m: &Motion, out: &mut Limits) {
        let t = &self.base.table;
        for k in m.atoms() {
            if t.is_active(p.typ[k]) {
                for (kk, h) in t.pairs_of(p.typ[k] as usize) {
                    out.tighten(StepLimit::HeatDiffusion, dt_reset::diffusion(h, t.transport[kk], m.three_d));
                }
            }
        }
    }
}

impl RatesStyle for HeatConduction {
    fn compute<L: NeighborList>(
        &mut self,
        p: &Particles,
        out: &mut Rates,
        scene: &Scene<L>,
        _virial: VirialRequest,
    ) -> Result<()> {
        let &Scene { list, cutsq, three_d, newton } = scene;
        self.base.check_owned(p)?;
        let tab = &self.base.tables(cutsq, p.mass, &[], None)?;
        with_kernel(three_d, self.base.kernel, None, HeatLoop { tab, p, desph: &mut *out.desph, list, newton });
        Ok(())
    }
}

struct HeatLoop<'a, 'b, L> {
    tab: &'a TypePairs,
    p: &'a Particles<'b>,
    desph: &'a mut [f64],
    list: &'a L,
    newton: bool,
}

impl<L: NeighborList> KernelLoop for HeatLoop<'_, '_, L> {
    fn run<K: Kernel, D: Dim, const WENDLAND: bool, T: Tally>(self, _tally: &mut T) {
        loops::heat_conduction::<K, L>(self.tab, self.p, self.desph, self.list, self.newton)
    }
}

#[cfg(test)]
mod tests {
    use crate::sph::cloud::*;

    #[test]
    fn heat_conduction_conserves_energy_and_flows_downhill() {
        for three_d in [false, true] {
            let c = Cloud::random(50, three_d, 5, 2);
            let mut p = style(PairKind::HeatConduction, 2, &[&["*", "*", "0.1", "0.45"]], &[]);
            let o = eval(&mut p, &c, &c.half_list(), three_d);
            let total: f64 = o.desph.iter().sum();
            let scale: f64 = o.desph.iter().map(|d| d.abs()).sum();
            assert!(scale > 0.0);
            assert!(total.abs() < 1e-13 * scale, "sum desph = {total}");
            // the hottest particle with neighbours loses energy
            let hot = (0..50).max_by(|&a, &b| c.esph[a].partial_cmp(&c.esph[b]).unwrap()).unwrap();
            assert!(o.desph[hot] <= 0.0);
        }
    }
}
