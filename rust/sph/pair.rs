//! The registry of the SPH pair styles: one line each, naming the style's kind, its LAMMPS name
//! and the type that implements it, and [`SphPair`], the instance behind LAMMPS' `Pair`, which
//! hands each call to its style. It is the one file that names every style; what the styles
//! share (the interface, tables, checks, loop dispatch) is [`super::base`], which names none.
//!
//! The styles themselves are one file each: the force styles are an equation of state
//! ([`super::eos::EquationOfState`]) with a viscous term over the shared loops
//! ([`super::force::ForceStyle`]); `sph/heatconduction` and `sph/rhosum` have their own loops.

pub use super::base::VirialRequest;
use super::base::{Needs, PairStyle};
use super::kernel::KernelKind;
use super::timestep::{Limit, LimitKind};
use super::viscosity::ViscosityRules;
use super::{NeighborList, Particles, Rates};
use crate::args::{Result, UserError};

/// The SPH pair styles of the Rust core, one variant each; crosses the C ABI (`dmp_pair_new`)
/// as the C enum `DmpPairKind` of dmp_core.h. Every variant has its line in the registry below
/// (the compiler checks it: the registry's matches are exhaustive).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PairKind {
    TaitWater,
    TaitWaterMorris,
    IdealGas,
    Lj,
    RhoSum,
    HeatConduction,
    NasgLiquid,
}

/// The registry: each [`PairKind`] with its LAMMPS name and the type that implements it
/// ([`PairStyle`]).
macro_rules! pair_styles {
    ($($kind:ident = $name:literal => $style:ty,)*) => {
        impl PairKind {
            pub const ALL: [PairKind; [$(stringify!($kind)),*].len()] = [$(PairKind::$kind,)*];

            /// The style's LAMMPS name, `sph/taitwater`.
            pub fn name(self) -> &'static str {
                match self {
                    $(PairKind::$kind => $name,)*
                }
            }
        }

        enum Style {
            $($kind($style),)*
        }

        impl Style {
            fn new(kind: PairKind) -> Self {
                match kind {
                    $(PairKind::$kind => Style::$kind(<$style as PairStyle>::new(format!("pair_style {}", $name))),)*
                }
            }
        }

        /// `each_style!(style, s => expression of s)`: the expression for whichever style it is.
        macro_rules! each_style {
            ($s:expr, $x:ident => $body:expr) => {
                match $s {
                    $(Style::$kind($x) => $body,)*
                }
            };
        }
    };
}

pair_styles! {
    TaitWater = "sph/taitwater" => super::taitwater::TaitWater,
    TaitWaterMorris = "sph/taitwater/morris" => super::taitwater_morris::TaitWaterMorris,
    IdealGas = "sph/idealgas" => super::idealgas::IdealGas,
    Lj = "sph/lj" => super::lj::Lj,
    RhoSum = "sph/rhosum" => super::rhosum::RhoSum,
    HeatConduction = "sph/heatconduction" => super::heatconduction::HeatConduction,
    NasgLiquid = "sph/nasgliquid" => super::nasgliquid::NasgLiquid,
}

/// One instance of an SPH pair style (the handle behind LAMMPS' `Pair` object).
pub struct SphPair(Style);

impl SphPair {
    pub fn new(kind: PairKind) -> Self {
        SphPair(Style::new(kind))
    }

    /// `pair_style <name> [nstep] [kernel NAME]`: `sph/rhosum` takes nstep, every style the
    /// optional kernel (lucy or wendland; for `sph/rhosum` quartic or wendland).
    pub fn settings(&mut self, words: &[&str]) -> Result<()> {
        each_style!(&mut self.0, s => s.settings(words))
    }

    /// The kernel chosen with `pair_style ... kernel`.
    pub fn kernel(&self) -> KernelKind {
        each_style!(&self.0, s => s.base().kernel)
    }

    /// `pair_coeff I J args...`; marks the pairs it sets in `setflag` ((ntypes+1)², row-major).
    pub fn coeff(&mut self, ntypes: usize, words: &[&str], setflag: &mut [i32]) -> Result<()> {
        each_style!(&mut self.0, s => s.coeff(ntypes, words, setflag))
    }

    /// Checks that can only be made once all coefficients are in (from `init_style`):
    /// mirrors the tables, finds the types this style acts on, and takes the per-type
    /// viscosity laws of the instance's `viscosity` commands (`None`: there were none).
    pub fn init(&mut self, viscosity: Option<&ViscosityRules>) -> Result<()> {
        each_style!(&mut self.0, s => s.init(viscosity))
    }

    /// The cutoff of a type pair, for LAMMPS' `init_one`.
    pub fn init_one(&self, i: usize, j: usize) -> Result<f64> {
        each_style!(&self.0, s => s.base().init_one(i, j))
    }

    /// cut² of every pair this style's coefficients set, 0 for the others: what `Pair::init()`
    /// gives a style that is not a `hybrid` sub-style.
    pub fn cutsq_of_set_pairs(&self) -> Vec<f64> {
        each_style!(&self.0, s => s.base().table.cutsq_of_set_pairs())
    }

    /// Per type, over this rank's owned atoms of the types the style acts on: [the largest
    /// sound speed the style uses, −(the smallest density), the largest μ/ρ of atoms with a
    /// viscosity law], −∞ where there are none: what the time-step check needs, for the
    /// caller's MPI_MAX. Atoms whose state the style cannot use are left to the compute's checks.
    pub fn local_type_stats(&self, p: &Particles, out: &mut [[f64; 3]]) {
        each_style!(&self.0, s => s.local_type_stats(p, out))
    }

    /// The scene's time-step limits from the global per-type stats of
    /// [`Self::local_type_stats`] (see each style's `dt_limits`).
    pub fn dt_limits(&self, stats: &[[f64; 3]], three_d: bool) -> Vec<Limit> {
        each_style!(&self.0, s => s.dt_limits(stats, three_d))
    }

    /// The time-step check at `run`: the warning to give (once per distinct warning) when `dt`
    /// exceeds a limit of [`Self::dt_limits`]; keeps the acoustic limit for the ρ ≤ 0 error.
    /// `dt` ≤ 0: the time step is not known (a fix such as `fix dt/reset` sets it): no check.
    /// A style with an acoustic limit (a force style) also warns, once, when two types interact
    /// with densities too far apart for its formulation ([`super::base::DENSITY_RATIO_WARNING`]);
    /// the two warnings are then one line each.
    pub fn dt_check(&mut self, stats: &[[f64; 3]], dt: f64, three_d: bool) -> Option<String> {
        each_style!(&mut self.0, s => {
            let limits = s.dt_limits(stats, three_d);
            let fluid = limits.iter().any(|l| l.kind == LimitKind::Acoustic);
            let limits = if dt > 0.0 { limits } else { Vec::new() };
            let step = s.base_mut().dt_check(&limits, dt);
            let ratio = if fluid { s.base_mut().density_ratio_check(stats) } else { None };
            match (step, ratio) {
                (Some(a), Some(b)) => Some(a + "\n" + &b),
                (a, b) => a.or(b),
            }
        })
    }

    /// What the style needs of LAMMPS (its declaration [`PairStyle::NEEDS`]).
    pub fn needs(&self) -> Needs {
        fn of<S: PairStyle>(_: &S) -> Needs {
            S::NEEDS
        }
        each_style!(&self.0, s => of(s))
    }

    /// Whether any pair of this style uses the atoms' viscosities.
    pub fn uses_atom_viscosity(&self) -> bool {
        each_style!(&self.0, s => s.uses_atom_viscosity())
    }

    /// The first half of a compute on a rank with ghosts, for a style with per-atom
    /// viscosities: the per-atom state of every atom and the viscosities of the owned atoms,
    /// each evaluated once where it is owned. Returns whether it did; the caller then brings the
    /// ghosts' viscosities from their owners ([`Self::atom_viscosity_mut`], LAMMPS' forward
    /// communication) before [`Self::compute`], which then uses them. Without it, `compute`
    /// evaluates every atom's viscosity itself.
    pub fn prepare(&mut self, p: &Particles) -> Result<bool> {
        each_style!(&mut self.0, s => s.prepare(p))
    }

    /// The per-atom viscosities (local + ghost atoms) of the last [`Self::prepare`]; empty for
    /// a style without them.
    pub fn atom_viscosity_mut(&mut self) -> &mut [f64] {
        each_style!(&mut self.0, s => s.atom_viscosity_mut())
    }

    /// `compute sph/nasg/atom`: pressure and temperature of each of the `mask.len()` atoms that
    /// is in the group (`mask & groupbit`) and of a type with coefficients, 0 for the others;
    /// NaN for both where the equation of state is undefined. Only styles whose equation of
    /// state defines a temperature have them.
    #[allow(clippy::too_many_arguments)]
    pub fn nasg_atom_values(
        &self,
        mask: &[i32],
        groupbit: i32,
        typ: &[i32],
        rho: &[f64],
        esph: &[f64],
        mass: &[f64],
        out: &mut [[f64; 2]],
    ) -> Result<()> {
        each_style!(&self.0, s => s.pressure_temperature(mask, groupbit, typ, rho, esph, mass, out))
    }

    /// One force evaluation of a force or heat style (not `sph/rhosum`, see [`Self::rho_sum`]).
    #[allow(clippy::too_many_arguments)]
    pub fn compute<L: NeighborList>(
        &mut self,
        p: &Particles,
        out: &mut Rates,
        list: &L,
        cutsq: &[f64],
        three_d: bool,
        newton: bool,
        virial: VirialRequest,
    ) -> Result<()> {
        each_style!(&mut self.0, s => s.compute(p, out, list, cutsq, three_d, newton, virial))
    }

    /// `sph/rhosum`: recompute the density of the owned atoms when `ntimestep` is a multiple
    /// of nstep, over a half neighbour list, except for atoms whose mask has a bit of
    /// `keep = (mask, bits)` (walls of `fix sph/fullstationary`). Returns whether it did: the
    /// caller then adds the ghosts' sums to their owners if `newton` (see
    /// [`super::loops::rho_sum`]) and updates the ghosts.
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
        local: (usize, bool),
        ntimestep: i64,
        keep: Option<(&[i32], i32)>,
    ) -> Result<bool> {
        match &self.0 {
            Style::RhoSum(s) => s.rho_sum(x, typ, mass, rho, list, cutsq, three_d, local, ntimestep, keep),
            _ => Err(UserError(format!("lammps-dmp internal error: {} does not sum density", self.label()))),
        }
    }

    fn label(&self) -> &str {
        each_style!(&self.0, s => &s.base().label)
    }
}

#[cfg(test)]
mod tests;
