//! `pair_style sph/rhosum`: density by summation, ρ_i = m_i W(0) + Σ_j m_j W(r_ij), every
//! nstep steps, with the quartic kernel (or Wendland's, `kernel wendland`).
//!
//! `pair_style sph/rhosum nstep [kernel quartic|wendland]`, `pair_coeff I J h`; the
//! self-density of type t uses the h of the t–t pair.

use super::kernel::{Dim, Kernel};
use super::loops::{self, TypePairs};
use super::pair::{parse_kernel, with_kernel, Base, KernelLoop, PairStyle, VirialRequest};
use super::tally::Tally;
use super::timestep::Limit;
use super::viscosity::ViscosityRules;
use super::{NeighborList, Particles, Rates};
use crate::args::{Args, Result, UserError};

/// `sph/rhosum`.
pub struct RhoSum {
    base: Base,
    /// recompute density every `nstep` steps (0: never)
    nstep: i64,
}

impl PairStyle for RhoSum {
    fn new(label: String) -> Self {
        RhoSum { base: Base::new(label), nstep: 0 }
    }

    fn base(&self) -> &Base {
        &self.base
    }

    fn base_mut(&mut self) -> &mut Base {
        &mut self.base
    }

    /// `pair_style sph/rhosum nstep [kernel quartic|wendland]`.
    fn settings(&mut self, words: &[&str]) -> Result<()> {
        let a = Args::new(&self.base.label, "pair_style", words);
        if words.len() == 1 || words.len() == 3 {
            self.nstep = a.integer(0, "nstep", 0)?;
        }
        self.base.kernel = parse_kernel(&a, words, &["nstep"], "quartic")?;
        Ok(())
    }

    fn coeff(&mut self, ntypes: usize, words: &[&str], setflag: &mut [i32]) -> Result<()> {
        let b = &mut self.base;
        b.table.coeff(&b.label, &["I", "J", "h"], 2, ntypes, words, setflag, |_| Ok((0.0, None::<()>)))?;
        Ok(())
    }

    fn init(&mut self, _viscosity: Option<&ViscosityRules>) -> Result<()> {
        self.base.table.init(&self.base.label, None, true)
    }

    /// None: the density sum does not limit the time step.
    fn dt_limits(&self, _stats: &[[f64; 3]], _three_d: bool) -> Vec<Limit> {
        Vec::new()
    }

    fn compute<L: NeighborList>(
        &mut self,
        _p: &Particles,
        _out: &mut Rates,
        _list: &L,
        _cutsq: &[f64],
        _three_d: bool,
        _newton: bool,
        _virial: VirialRequest,
    ) -> Result<()> {
        Err(UserError("sph/rhosum computes density, not forces".into()))
    }
}

impl RhoSum {
    /// See [`super::pair::SphPair::rho_sum`].
    #[allow(clippy::too_many_arguments)]
    pub fn rho_sum<L: NeighborList>(
        &self,
        x: &[[f64; 3]],
        typ: &[i32],
        mass: &[f64],
        rho: &mut [f64],
        list: &L,
        cutsq: &[f64],
        three_d: bool,
        (nlocal, newton): (usize, bool),
        ntimestep: i64,
        keep: Option<(&[i32], i32)>,
    ) -> Result<bool> {
        if self.nstep == 0 || ntimestep % self.nstep != 0 {
            return Ok(false);
        }
        let tab = &self.base.tables(cutsq, mass, &[], false)?;
        if let Some((mask, _)) = keep {
            if mask.len() < rho.len() {
                return Err(UserError("lammps-dmp internal error: atom masks shorter than the atoms".into()));
            }
        }
        with_kernel(three_d, self.base.kernel, None, DensityLoop { tab, x, typ, rho, list, nlocal, newton, keep });
        Ok(true)
    }
}

struct DensityLoop<'a, L> {
    tab: &'a TypePairs,
    x: &'a [[f64; 3]],
    typ: &'a [i32],
    rho: &'a mut [f64],
    list: &'a L,
    nlocal: usize,
    newton: bool,
    keep: Option<(&'a [i32], i32)>,
}

impl<L: NeighborList> KernelLoop for DensityLoop<'_, L> {
    fn run<K: Kernel, D: Dim, const WENDLAND: bool, T: Tally>(self, _tally: &mut T) {
        let s = self;
        loops::rho_sum::<D, L, WENDLAND>(s.tab, s.x, s.typ, s.rho, s.list, s.nlocal, s.newton, s.keep)
    }
}
