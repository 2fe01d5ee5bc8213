//! `pair_style sph/heatgasliquid`: heat exchange between an SPH liquid and an ideal gas
//! (Albano et al., ChemEngineering 2021, 5, 30, Section 5).
//!
//! Each particle's temperature follows the law of its phase (E = esph, the particle's internal
//! energy): liquid T = T_l0 + (E − E_l0)/C_p,l with C_p,l the heat capacity of a particle
//! (Eq. 10), ideal gas T = M (γ − 1)(E/m)/R (Eq. 11). Neighbours exchange
//!
//!   dE_i/dt = Σ_j (m_i m_j/(ρ_i ρ_j)) K_ij (T_i − T_j) F_ij,   dE_j/dt gets the opposite,
//!
//! (Cleary & Monaghan 1999) with F_ij the kernel's (1/r) dW/dr (Lucy's, or Wendland's with
//! `kernel wendland`) and K_ij = κ_i + κ_j (the paper) or 4κ_iκ_j/(κ_i + κ_j) (harmonic, for
//! interfaces between unlike conductivities).
//! The style changes only desph; the sum of E is conserved to round-off.

use super::base::{
    base_field, with_kernel, AtomTemperatures, Base, Example, KernelLoop, Needs, PairStyle, RatesStyle, Scene, VirialRequest,
};
use super::dt_reset::{Limits, Motion, StepLimit};
use super::kernel::{Dim, Kernel, KernelKind};
use super::loops::{self, TypePairs};
use super::tally::Tally;
use super::timestep::{g6, Limit, LimitKind};
use super::viscosity::ViscosityRules;
use super::{NeighborList, Particles, Rates};
use crate::args::{parse_type_range, Args, Bound, Result, UserError};

/// How the style names itself in error messages.
pub const STYLE: &str = "pair_style sph/heatgasliquid";

const SYNTAX: &str = "[liquid Ltypes kappa_l T_l0 E_l0 Cp_l] [gas Gtypes kappa_g] [gamma g] [molar_mass M] [R R] \
     [mean arithmetic|harmonic] [kernel lucy|wendland], with at least one phase";

/// The paper's ideal gas: γ = 1.4, water's molar mass 18 kg/kmol, R = 8314.33 J/(kmol K).
pub const DEFAULT_GAMMA: f64 = 1.4;
pub const DEFAULT_MOLAR_MASS: f64 = 18.0;
pub const DEFAULT_GAS_CONSTANT: f64 = 8314.33;

/// The coefficient C of the explicit-diffusion time-step estimate dt ≲ C ρ c h²/κ: 0.1 in 2D,
/// 0.09 in 3D, where the measured bound is 0.946–0.973 × 0.1 ρ c h²/κ (see `timestep`).
pub fn dt_estimate_factor(three_d: bool) -> f64 {
    super::timestep::diffusion_coefficient(three_d)
}

// ---------------------------------------------------------------------------------------
// the physics of one particle and one pair

/// Liquid temperature, the paper's Eq. 10: T = T_l0 + (E − E_l0)/C_p,l, E and C_p,l per particle.
#[inline(always)]
pub fn liquid_temperature(e: f64, t0: f64, e0: f64, cp: f64) -> f64 {
    t0 + (e - e0) / cp
}

/// Ideal-gas temperature, the paper's Eq. 11: T = M (γ − 1)(E/m)/R.
#[inline(always)]
pub fn gas_temperature(e: f64, mass: f64, molar_mass: f64, gamma: f64, gas_constant: f64) -> f64 {
    molar_mass * (gamma - 1.0) * (e / mass) / gas_constant
}

/// The pair conductance K_ij from the two particles' conductivities (chosen once per compute).
pub trait Mean {
    fn conductance(ki: f64, kj: f64) -> f64;
}

/// K_ij = κ_i + κ_j (the paper's choice).
pub struct Arithmetic;
/// K_ij = 4 κ_i κ_j/(κ_i + κ_j) (Cleary & Monaghan 1999): the series conductance of the two
/// halves of the pair, equal to the arithmetic form for κ_i = κ_j.
pub struct Harmonic;

impl Mean for Arithmetic {
    #[inline(always)]
    fn conductance(ki: f64, kj: f64) -> f64 {
        ki + kj
    }
}

impl Mean for Harmonic {
    #[inline(always)]
    fn conductance(ki: f64, kj: f64) -> f64 {
        // κ_i κ_j first, so that K_ij and K_ji are the same double
        4.0 * (ki * kj) / (ki + kj)
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeanKind {
    Arithmetic,
    Harmonic,
}

impl MeanKind {
    pub fn conductance(self, ki: f64, kj: f64) -> f64 {
        match self {
            MeanKind::Arithmetic => Arithmetic::conductance(ki, kj),
            MeanKind::Harmonic => Harmonic::conductance(ki, kj),
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    Liquid,
    Gas,
}

impl Phase {
    fn name(self) -> &'static str {
        match self {
            Phase::Liquid => "liquid",
            Phase::Gas => "gas",
        }
    }
}

/// The liquid: conductivity κ_l and the temperature law of Eq. 10.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Liquid {
    pub kappa: f64,
    pub t0: f64,
    pub e0: f64,
    /// heat capacity of one particle (energy/temperature)
    pub cp: f64,
}

/// The ideal gas: conductivity κ_g and the temperature law of Eq. 11.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gas {
    pub kappa: f64,
    pub gamma: f64,
    pub molar_mass: f64,
    pub gas_constant: f64,
}

impl Gas {
    /// dE/dT per unit mass at fixed volume, R/(M (γ − 1)): the c of the gas's diffusivity.
    pub fn specific_heat(&self) -> f64 {
        self.gas_constant / (self.molar_mass * (self.gamma - 1.0))
    }
}

/// A phase's type range as written (resolved once the number of atom types is known) and its
/// position among the `pair_style` arguments (1-based, for messages).
#[derive(Clone, Debug, PartialEq)]
pub struct TypeRange {
    pub text: String,
    pub position: usize,
}

/// Everything `pair_style` sets. A scene may have one phase alone: a liquid-only or gas-only
/// style does not invent the other.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    pub liquid: Option<Liquid>,
    pub gas: Option<Gas>,
    pub mean: MeanKind,
    /// the smoothing kernel (`kernel lucy|wendland`)
    pub kernel: KernelKind,
    pub ltypes: Option<TypeRange>,
    pub gtypes: Option<TypeRange>,
}

impl Settings {
    fn ranges(&self) -> (&str, &str) {
        fn text(r: &Option<TypeRange>) -> &str {
            r.as_ref().map_or("none", |r| r.text.as_str())
        }
        (text(&self.ltypes), text(&self.gtypes))
    }
}

/// The exchange over a half neighbour list ([`loops::heat_exchange`]), for the kernel `K` of
/// [`with_kernel`]: `temp` holds every local and ghost atom's temperature, or the temperature
/// less a common offset (only differences enter); the j atom gets the opposite increment when it
/// is owned or newton is on.
pub struct Exchange<'a, 'p, L> {
    /// the type-pair constants, with the pair conductance K_ij as `param`
    pub tab: &'a TypePairs,
    pub p: &'a Particles<'p>,
    pub temp: &'a [f64],
    pub desph: &'a mut [f64],
    pub list: &'a L,
    pub newton: bool,
}

impl<L: NeighborList> KernelLoop for Exchange<'_, '_, L> {
    fn run<K: Kernel, D: Dim, const WENDLAND: bool, T: Tally>(self, _tally: &mut T) {
        let Exchange { tab, p, temp, desph, list, newton } = self;
        loops::heat_exchange::<K, L>(tab, p, temp, desph, list, newton)
    }
}

/// K_ij of every type pair (row-major over (ntypes + 1)²) from the types' conductivities (NaN
/// for two types of zero conductivity with the harmonic mean, as the pair itself would give;
/// type pairs the style does not map have a zero cutoff and never enter the loop's sum).
fn conductances(kappa: &[f64], mean: MeanKind) -> Vec<f64> {
    let n1 = kappa.len();
    let mut k = vec![0.0; n1 * n1];
    for it in 0..n1 {
        for jt in 0..n1 {
            k[it * n1 + jt] = mean.conductance(kappa[it], kappa[jt]);
        }
    }
    k
}

// ---------------------------------------------------------------------------------------
// the style: arguments, checks, and one compute

/// The time-step estimate of [`HeatGasLiquid::dt_estimate`] and the pair side that sets it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DtEstimate {
    pub dt: f64,
    /// the particle type whose heat capacity limits it, and its neighbour's type
    pub itype: usize,
    pub jtype: usize,
    pub rho: f64,
    pub c: f64,
    pub h: f64,
    /// K_ij/2, the conductivity the pair acts with (κ for a pair of one phase)
    pub kappa: f64,
}

/// `sph/heatgasliquid`.
pub struct HeatGasLiquid {
    /// the label, the type-pair cutoffs (its number of types is 0 until known: the first
    /// `pair_coeff`) and the kernel of `pair_style ... kernel`
    base: Base,
    settings: Option<Settings>,
    /// per type, resolved from the type ranges
    phase: Vec<Option<Phase>>,
    kappa: Vec<f64>,
    /// per-atom temperatures less T_l0, refilled every compute: only differences enter the
    /// exchange, and so two liquid particles' differ by (E_i − E_j)/C_p,l as exactly as their
    /// energies do, whatever T_l0 is (T_l0 = 293 K and 1 mK between neighbours would otherwise
    /// lose five digits)
    temp: Vec<f64>,
}

impl PairStyle for HeatGasLiquid {
    /// Heat only: the density and energy, no velocities, no forces whose units must agree.
    const NEEDS: Needs = Needs { rho: true, esph: true, vest: false, cv: false, units: false };
    /// every type liquid, so that `* *` sets a pair for any number of types
    const EXAMPLE: Example = Example { settings: &["liquid", "*", "0.6", "293.15", "0.0", "0.0418"], coeff: &["*", "*", "2.5"] };

    fn new(label: String) -> Self {
        HeatGasLiquid { base: Base::new(label), settings: None, phase: Vec::new(), kappa: Vec::new(), temp: Vec::new() }
    }

    base_field!();

    /// `pair_style sph/heatgasliquid args...`; `ntypes` is 0 when no box exists yet (the type
    /// ranges are then checked against the number of types at the first `pair_coeff`).
    fn settings(&mut self, words: &[&str], ntypes: usize) -> Result<()> {
        let n = if self.base.table.n > 0 { self.base.table.n } else { ntypes };
        let s = parse_settings(words, n)?;
        if n > 0 {
            let (phase, kappa) = resolve_phases(&s, n)?;
            self.phase = phase;
            self.kappa = kappa;
        } else {
            self.phase.clear();
            self.kappa.clear();
        }
        self.base.kernel = s.kernel;
        self.settings = Some(s);
        Ok(())
    }

    /// `pair_coeff I J h`; marks the pairs it sets in `setflag` ((ntypes+1)², row-major).
    fn coeff(&mut self, ntypes: usize, words: &[&str], setflag: &mut [i32]) -> Result<()> {
        Args::new(STYLE, "pair_coeff", words).expect_count(&["I", "J", "h"])?;
        if self.base.table.n == 0 {
            self.resolve_phases(ntypes)?;
        }
        let line = self.base.table.parse_coeff(STYLE, &["I", "J", "h"], 2, ntypes, words, |_| Ok((0.0, None::<()>)))?;
        // every type of a pair this line sets must have a phase: say so before anything is changed
        let ((ilo, ihi), (jlo, jhi)) = (line.i, line.j);
        for i in ilo..=ihi {
            for j in jlo.max(i)..=jhi {
                if let Some(t) = [i, j].into_iter().find(|&t| self.phase[t].is_none()) {
                    return Err(self.neither_phase(t, &format!("pair_coeff {} {} includes", words[0], words[1])));
                }
            }
        }
        self.base.table.apply(&line, setflag);
        Ok(())
    }

    /// Checks once all coefficients are in (from `init_style`): mirrors the cutoffs, finds the
    /// types this style acts on, and checks that each has a phase (`pair_style` may have been
    /// given again since the `pair_coeff`). The style reads no viscosity laws.
    fn init(&mut self, _viscosity: Option<&ViscosityRules>) -> Result<()> {
        if self.base.table.n == 0 {
            return Err(UserError(format!("{STYLE}: no pair_coeff given")));
        }
        for (i, j, _) in self.base.table.set_pairs() {
            for t in [i, j] {
                if self.phase[t].is_none() {
                    return Err(self.neither_phase(t, &format!("types {i} and {j} interact, but")));
                }
            }
        }
        self.base.table.init(STYLE, None, false)
    }

    /// Per type the style acts on, over this rank's owned atoms: [the type's specific heat
    /// dE/dT per unit mass (the same for every atom of the type), −(the smallest density), −∞];
    /// −∞ where there are none: what [`Self::dt_estimate`] needs, for the caller's MPI_MAX.
    fn local_type_stats(&self, p: &Particles, out: &mut [[f64; 3]]) {
        out.iter_mut().for_each(|o| *o = [f64::NEG_INFINITY; 3]);
        let Some(s) = self.settings.as_ref() else { return };
        for k in 0..p.nlocal.min(p.rho.len()) {
            let t = p.typ[k] as usize;
            if self.base.table.is_active(p.typ[k]) && t < out.len() {
                let o = &mut out[t];
                o[1] = o[1].max(-p.rho[k]);
                if let Some(c) = p.mass.get(t).and_then(|&m| self.specific_heat(s, t, m)) {
                    o[0] = o[0].max(c);
                }
            }
        }
    }

    /// The explicit-diffusion estimate of [`Self::dt_estimate`], as a heat-diffusion limit.
    fn dt_limits(&self, stats: &[[f64; 3]], three_d: bool) -> Vec<Limit> {
        let Some(e) = self.dt_estimate(&stats_sides(stats), three_d) else { return Vec::new() };
        let formula = format!("{} rho c h^2/kappa", dt_estimate_factor(three_d));
        vec![Limit { kind: LimitKind::HeatDiffusion, formula, dt: e.dt, at: self.side(&e) }]
    }

    /// [`Self::dt_estimate`]'s C ρ c h²/(K_ij/2) at each group atom's own density, for each type
    /// pair of its type.
    fn atom_limits(&self, p: &Particles, m: &Motion, out: &mut Limits) {
        let (Some(s), t) = (self.settings.as_ref(), &self.base.table) else { return };
        let cd = dt_estimate_factor(m.three_d);
        for k in m.atoms() {
            let (ty, rho) = (p.typ[k], p.rho[k]);
            if !(t.is_active(ty) && rho > 0.0) {
                continue;
            }
            let a = ty as usize;
            let Some(c) = p.mass.get(a).and_then(|&mass| self.specific_heat(s, a, mass)) else { continue };
            for (kk, h) in t.pairs_of(a) {
                let b = kk % (t.n + 1);
                let k_half = 0.5 * s.mean.conductance(self.kappa[a], self.kappa[b]);
                out.tighten(StepLimit::HeatDiffusion, cd * rho * c * h * h / k_half);
            }
        }
    }

    /// The warning to print at setup when `dt` exceeds [`Self::dt_estimate`] (at every setup
    /// it does); `dt` ≤ 0, the time step is not known: none.
    fn dt_check(&mut self, stats: &[[f64; 3]], dt: f64, three_d: bool) -> Option<String> {
        self.dt_warning(&stats_sides(stats), dt, three_d)
    }

    fn temperature_law(&self) -> Option<&dyn AtomTemperatures> {
        Some(self)
    }
}

impl RatesStyle for HeatGasLiquid {
    /// One evaluation: adds the exchange to `desph` (local + ghost atoms). `cutsq`: the squared
    /// cutoffs LAMMPS set ((ntypes+1)²; 0 for pairs a `hybrid` style does not map here).
    fn compute<L: NeighborList>(
        &mut self,
        p: &Particles,
        out: &mut Rates,
        scene: &Scene<L>,
        _virial: VirialRequest,
    ) -> Result<()> {
        let &Scene { list, cutsq, three_d, newton } = scene;
        // the pair conductances in place of a pair_coeff transport (Base::tables_with checks
        // their size, with the cutoffs' and masses', against the types)
        let conductance = conductances(&self.kappa, self.settings_or_err()?.mean);
        let tab = &self.base.tables_with(cutsq, p.mass, &conductance, &[], None)?;
        let desph = &mut *out.desph;
        if desph.len() < p.x.len() {
            return Err(UserError(format!("{STYLE}: lammps-dmp internal error: no desph")));
        }
        self.fill_temperatures(p)?;
        let temp = &self.temp[..];
        with_kernel(three_d, self.base.kernel, None, Exchange { tab, p, temp, desph, list, newton });
        Ok(())
    }
}

/// The sides of [`HeatGasLiquid::dt_estimate`] from the global per-type stats of
/// [`HeatGasLiquid::local_type_stats`]: per type (the smallest density, the specific heat),
/// None for a type without atoms.
fn stats_sides(stats: &[[f64; 3]]) -> Vec<Option<(f64, f64)>> {
    stats.iter().map(|s| ((-s[1]).is_finite() && s[0] > f64::NEG_INFINITY).then_some((-s[1], s[0]))).collect()
}

impl HeatGasLiquid {
    /// The phases and conductivities of the `ntypes` types, at the first `pair_coeff`.
    fn resolve_phases(&mut self, ntypes: usize) -> Result<()> {
        let s = self
            .settings
            .as_ref()
            .ok_or_else(|| UserError(format!("{STYLE}: lammps-dmp internal error: pair_coeff before pair_style")))?;
        let (phase, kappa) = resolve_phases(s, ntypes)?;
        self.phase = phase;
        self.kappa = kappa;
        Ok(())
    }

    fn neither_phase(&self, t: usize, what: &str) -> UserError {
        let (l, g) = self.settings.as_ref().map_or(("?", "?"), |s| s.ranges());
        UserError(format!(
            "{STYLE}: {what} type {t}, which is in neither phase (liquid types {l}, gas types {g}); \
             every type the style acts on must be liquid or gas"
        ))
    }

    fn settings_or_err(&self) -> Result<&Settings> {
        self.settings.as_ref().ok_or_else(|| UserError(format!("{STYLE}: lammps-dmp internal error: used before pair_style")))
    }

    /// dE/dT per unit mass of a particle of type `t` (mass `m`): C_p,l/m or R/(M(γ − 1)).
    fn specific_heat(&self, s: &Settings, t: usize, m: f64) -> Option<f64> {
        match self.phase.get(t).copied().flatten()? {
            Phase::Liquid => Some(s.liquid.as_ref()?.cp / m),
            Phase::Gas => Some(s.gas.as_ref()?.specific_heat()),
        }
    }

    /// Per type, (the smallest density, the specific heat) of a type with atoms, from the
    /// per-type smallest densities `rho_min` (+∞ for a type without atoms) and masses.
    pub fn sides(&self, rho_min: &[f64], mass: &[f64]) -> Vec<Option<(f64, f64)>> {
        let Some(s) = self.settings.as_ref() else { return Vec::new() };
        (0..rho_min.len())
            .map(|t| {
                let (&rho, &m) = (rho_min.get(t)?, mass.get(t)?);
                rho.is_finite().then_some(())?;
                Some((rho, self.specific_heat(s, t, m)?))
            })
            .collect()
    }

    /// The explicit-diffusion time-step estimate dt ≲ 0.1 ρ c h²/κ, taken over every
    /// interacting type pair and both of its sides with the conductivity the pair acts with,
    /// K_ij/2 (κ within a phase; between phases it depends on the mean: the arithmetic one lets
    /// the better conductor drive the poorer one's particles). `sides`: per type, (the smallest
    /// density, the specific heat), None for a type without atoms ([`Self::sides`]). None when
    /// no pair has atoms on both sides.
    pub fn dt_estimate(&self, sides: &[Option<(f64, f64)>], three_d: bool) -> Option<DtEstimate> {
        let s = self.settings.as_ref()?;
        let t = &self.base.table;
        let mut best: Option<DtEstimate> = None;
        for (i, j, k) in t.set_pairs() {
            let h = t.cut[k];
            let k_half = 0.5 * s.mean.conductance(self.kappa[i], self.kappa[j]);
            for (a, b) in [(i, j), (j, i)] {
                let (Some(Some((rho, c))), Some(Some(_))) = (sides.get(a), sides.get(b)) else { continue };
                let (rho, c) = (*rho, *c);
                let dt = dt_estimate_factor(three_d) * rho * c * h * h / k_half;
                if best.is_none_or(|e| dt < e.dt) {
                    best = Some(DtEstimate { dt, itype: a, jtype: b, rho, c, h, kappa: k_half });
                }
            }
        }
        best
    }

    /// Which side of which pair sets the estimate `e`, for messages.
    fn side(&self, e: &DtEstimate) -> String {
        let phase = |t: usize| self.phase[t].map_or("?", |p| p.name());
        if e.itype == e.jtype || self.phase[e.itype] == self.phase[e.jtype] {
            format!("type {} ({})", e.itype, phase(e.itype))
        } else {
            let harmonic = self.settings.as_ref().is_some_and(|s| s.mean == MeanKind::Harmonic);
            format!(
                "type {} ({}) next to type {} ({}), K_ij/2 with mean {}",
                e.itype,
                phase(e.itype),
                e.jtype,
                phase(e.jtype),
                if harmonic { "harmonic" } else { "arithmetic" }
            )
        }
    }

    /// The warning to print at setup when `dt` exceeds [`Self::dt_estimate`].
    pub fn dt_warning(&self, sides: &[Option<(f64, f64)>], dt: f64, three_d: bool) -> Option<String> {
        let e = self.dt_estimate(sides, three_d)?;
        if dt <= e.dt {
            return None;
        }
        Some(format!(
            "{STYLE}: timestep {dt} exceeds the explicit heat-conduction estimate \
             dt < {} rho c h^2/kappa = {} for {} (rho = {}, c = {}, h = {}, kappa = {}) by a factor {}; \
             the exchange becomes unstable near it",
            dt_estimate_factor(three_d),
            g6(e.dt),
            self.side(&e),
            g6(e.rho),
            g6(e.c),
            g6(e.h),
            g6(e.kappa),
            g6(dt / e.dt)
        ))
    }

    /// Fill the per-atom temperatures of local and ghost atoms of the active types, rejecting
    /// an owned atom whose density or temperature the exchange cannot work with.
    fn fill_temperatures(&mut self, p: &Particles) -> Result<()> {
        let (liquid, gas) = {
            let s = self.settings_or_err()?;
            (s.liquid, s.gas)
        };
        // temperatures are held less T_l0 (or less 0 without a liquid): only differences enter
        let t_offset = liquid.map_or(0.0, |l| l.t0);
        let nall = p.x.len();
        if p.esph.len() < nall || p.rho.len() < nall {
            return Err(UserError(format!("{STYLE}: lammps-dmp internal error: no rho or esph")));
        }
        self.temp.resize(nall, 0.0);
        for k in 0..nall {
            let t = p.typ[k] as usize;
            let phase = match (self.base.table.is_active(p.typ[k]), self.phase.get(t)) {
                (true, Some(&Some(ph))) => ph,
                _ => {
                    self.temp[k] = f64::NAN;
                    continue;
                }
            };
            let e = p.esph[k];
            // a type has a phase only if the style has that phase (resolve_phases)
            let (temp, above_t0) = match (phase, liquid, gas) {
                (Phase::Liquid, Some(l), _) => (liquid_temperature(e, l.t0, l.e0, l.cp), (e - l.e0) / l.cp),
                (Phase::Gas, _, Some(g)) => {
                    let t_g = gas_temperature(e, p.mass[t], g.molar_mass, g.gamma, g.gas_constant);
                    (t_g, t_g - t_offset)
                }
                _ => return Err(UserError(format!("{STYLE}: lammps-dmp internal error: type {t} has a phase the style lacks"))),
            };
            if k < p.nlocal {
                let tag = p.tag.get(k).copied().unwrap_or(-1);
                let rho = p.rho[k];
                if !(rho > 0.0 && rho.is_finite()) {
                    return Err(UserError(format!("{STYLE}: atom {tag} has density rho = {rho:?}; SPH needs a finite rho > 0")));
                }
                if !(temp.is_finite() && temp >= 0.0) {
                    return Err(UserError(format!(
                        "{STYLE}: atom {tag} ({}, type {t}) has temperature T = {temp:?} (esph = {e:?}); \
                         the temperature must be finite and >= 0",
                        phase.name()
                    )));
                }
            }
            self.temp[k] = above_t0;
        }
        Ok(())
    }
}

/// Parse the `pair_style` arguments; with `ntypes` 0 (no box yet) the type ranges are only
/// checked for their form. The phases and keywords come in any order, each at most once.
pub fn parse_settings(words: &[&str], ntypes: usize) -> Result<Settings> {
    let a = Args::new(STYLE, "pair_style", words);
    let (mut liquid, mut ltypes, mut gas_part) = (None, None, None);
    let (mut gamma, mut molar_mass, mut gas_constant, mut mean, mut kernel) = (None, None, None, None, None);
    let mut seen: Vec<(&str, usize)> = Vec::new();
    let mut k = 0;
    while k < words.len() {
        let key = words[k];
        let (values, what): (usize, &str) = match key {
            "liquid" => (5, "Ltypes kappa_l T_l0 E_l0 Cp_l"),
            "gas" => (2, "Gtypes kappa_g"),
            "gamma" | "molar_mass" | "R" | "mean" | "kernel" => (1, "a value"),
            _ => {
                return Err(a.error(format!(
                    "pair_style argument {} must be liquid, gas or a keyword (gamma, molar_mass, R, mean or kernel), got '{key}'",
                    k + 1
                )))
            }
        };
        if let Some(&(_, first)) = seen.iter().find(|(w, _)| *w == key) {
            return Err(
                a.error(format!("pair_style keyword '{key}' is given twice (arguments {first} and {}): give it once", k + 1))
            );
        }
        seen.push((key, k + 1));
        if k + values >= words.len() {
            return Err(if values == 1 {
                a.error(format!("pair_style keyword '{key}' (argument {}) needs a value", k + 1))
            } else {
                a.error(format!(
                    "pair_style '{key}' (argument {}) needs {values} values ({what}), got {}",
                    k + 1,
                    words.len() - k - 1
                ))
            });
        }
        match key {
            "liquid" => {
                ltypes = Some(TypeRange { text: range_form(&a, k + 1, "Ltypes", ntypes)?, position: k + 2 });
                liquid = Some(Liquid {
                    kappa: a.real(k + 2, "kappa_l", Bound::Positive)?,
                    t0: a.real(k + 3, "T_l0", Bound::Any)?,
                    e0: a.real(k + 4, "E_l0", Bound::Any)?,
                    cp: a.real(k + 5, "Cp_l", Bound::Positive)?,
                });
            }
            "gas" => {
                let range = TypeRange { text: range_form(&a, k + 1, "Gtypes", ntypes)?, position: k + 2 };
                gas_part = Some((range, a.real(k + 2, "kappa_g", Bound::Positive)?));
            }
            "gamma" => {
                let g = a.real(k + 1, "gamma", Bound::Any)?;
                if g <= 1.0 {
                    return Err(a.error(format!(
                        "pair_style argument {} (gamma) must be a number > 1, got '{}'",
                        k + 2,
                        words[k + 1]
                    )));
                }
                gamma = Some(g);
            }
            "molar_mass" => molar_mass = Some(a.real(k + 1, "molar_mass", Bound::Positive)?),
            "R" => gas_constant = Some(a.real(k + 1, "R", Bound::Positive)?),
            "kernel" => {
                kernel = Some(match words[k + 1] {
                    "lucy" => KernelKind::Lucy,
                    "wendland" => KernelKind::Wendland,
                    w => {
                        return Err(a.error(format!("pair_style argument {} (kernel) must be lucy or wendland, got '{w}'", k + 2)))
                    }
                })
            }
            _ => {
                mean = Some(match words[k + 1] {
                    "arithmetic" => MeanKind::Arithmetic,
                    "harmonic" => MeanKind::Harmonic,
                    w => {
                        return Err(
                            a.error(format!("pair_style argument {} (mean) must be arithmetic or harmonic, got '{w}'", k + 2))
                        )
                    }
                })
            }
        }
        k += values + 1;
    }
    if liquid.is_none() && gas_part.is_none() {
        return Err(a.error(format!("pair_style needs a liquid or a gas phase, or both ({SYNTAX})")));
    }
    let (gtypes, gas) = match gas_part {
        Some((range, kappa)) => {
            let gas = Gas {
                kappa,
                gamma: gamma.unwrap_or(DEFAULT_GAMMA),
                molar_mass: molar_mass.unwrap_or(DEFAULT_MOLAR_MASS),
                gas_constant: gas_constant.unwrap_or(DEFAULT_GAS_CONSTANT),
            };
            if !gas.specific_heat().is_finite() {
                return Err(a.error(format!(
                    "R = {:?}, molar_mass = {:?} and gamma = {:?} give a gas heat capacity R/(M (gamma - 1)) beyond double precision",
                    gas.gas_constant, gas.molar_mass, gas.gamma
                )));
            }
            (Some(range), Some(gas))
        }
        None => {
            // the gas law's keywords without a gas would be silently ignored
            if let Some(&(key, at)) = seen.iter().find(|(w, _)| matches!(*w, "gamma" | "molar_mass" | "R")) {
                return Err(a.error(format!(
                    "pair_style keyword '{key}' (argument {at}) sets the gas's temperature law, but there is no gas phase"
                )));
            }
            (None, None)
        }
    };
    let (mean, kernel) = (mean.unwrap_or(MeanKind::Arithmetic), kernel.unwrap_or(KernelKind::Lucy));
    Ok(Settings { liquid, gas, mean, kernel, ltypes, gtypes })
}

/// A type range's form (`2`, `*`, `2*`, `*3`, `1*3`), before the number of types is known.
fn range_form(a: &Args, k: usize, name: &str, ntypes: usize) -> Result<String> {
    let w = a.words[k];
    if ntypes > 0 && parse_type_range(w, ntypes).is_none() {
        return Err(range_error(w, k + 1, name, ntypes));
    }
    if parse_type_range(w, usize::MAX).is_none() {
        return Err(a.error(format!("{} argument {} ({name}) must be an atom type or type range, got '{w}'", a.command, k + 1)));
    }
    Ok(w.to_string())
}

/// The phase and conductivity of every type 1..=ntypes (index 0 unused).
fn resolve_phases(s: &Settings, ntypes: usize) -> Result<(Vec<Option<Phase>>, Vec<f64>)> {
    let mut phase = vec![None; ntypes + 1];
    let mut kappa = vec![0.0; ntypes + 1];
    let parts = [
        (s.ltypes.as_ref(), s.liquid.map(|l| l.kappa), Phase::Liquid, "Ltypes"),
        (s.gtypes.as_ref(), s.gas.map(|g| g.kappa), Phase::Gas, "Gtypes"),
    ];
    for (range, k, ph, name) in parts {
        let (Some(range), Some(k)) = (range, k) else { continue };
        let (lo, hi) =
            parse_type_range(&range.text, ntypes).ok_or_else(|| range_error(&range.text, range.position, name, ntypes))?;
        for t in lo..=hi {
            if phase[t].is_some() {
                let (l, g) = s.ranges();
                return Err(UserError(format!("{STYLE}: type {t} is in both phases (liquid types {l}, gas types {g})")));
            }
            phase[t] = Some(ph);
            kappa[t] = k;
        }
    }
    Ok((phase, kappa))
}

fn range_error(w: &str, position: usize, name: &str, ntypes: usize) -> UserError {
    UserError(format!(
        "{STYLE}: pair_style argument {position} ({name}) must be an atom type or type range within 1-{ntypes}, got '{w}'"
    ))
}

mod temperature;

#[cfg(test)]
mod tests;
