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

use super::base::{with_kernel, KernelLoop, TypeTable};
use super::kernel::{Dim, Kernel, KernelKind};
use super::loops::{self, TypePairs};
use super::tally::Tally;
use super::timestep::g6;
use super::{NeighborList, Particles};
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

pub struct HeatGasLiquid {
    settings: Option<Settings>,
    /// the type-pair cutoffs; its number of types is 0 until known (the first `pair_coeff`)
    table: TypeTable,
    /// per type, resolved from the type ranges
    phase: Vec<Option<Phase>>,
    kappa: Vec<f64>,
    /// per-atom temperatures less T_l0, refilled every compute: only differences enter the
    /// exchange, and so two liquid particles' differ by (E_i − E_j)/C_p,l as exactly as their
    /// energies do, whatever T_l0 is (T_l0 = 293 K and 1 mK between neighbours would otherwise
    /// lose five digits)
    temp: Vec<f64>,
}

impl Default for HeatGasLiquid {
    fn default() -> Self {
        Self::new()
    }
}

impl HeatGasLiquid {
    pub fn new() -> Self {
        HeatGasLiquid { settings: None, table: TypeTable::default(), phase: Vec::new(), kappa: Vec::new(), temp: Vec::new() }
    }

    /// `pair_style sph/heatgasliquid args...`; `ntypes` is 0 when no box exists yet (the type
    /// ranges are then checked against the number of types at the first `pair_coeff`).
    pub fn settings(&mut self, words: &[&str], ntypes: usize) -> Result<()> {
        let n = if self.table.n > 0 { self.table.n } else { ntypes };
        let s = parse_settings(words, n)?;
        if n > 0 {
            let (phase, kappa) = resolve_phases(&s, n)?;
            self.phase = phase;
            self.kappa = kappa;
        } else {
            self.phase.clear();
            self.kappa.clear();
        }
        self.settings = Some(s);
        Ok(())
    }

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

    /// `pair_coeff I J h`; marks the pairs it sets in `setflag` ((ntypes+1)², row-major).
    pub fn coeff(&mut self, ntypes: usize, words: &[&str], setflag: &mut [i32]) -> Result<()> {
        Args::new(STYLE, "pair_coeff", words).expect_count(&["I", "J", "h"])?;
        if self.table.n == 0 {
            self.resolve_phases(ntypes)?;
        }
        let line = self.table.parse_coeff(STYLE, &["I", "J", "h"], 2, ntypes, words, |_| Ok((0.0, None::<()>)))?;
        // every type of a pair this line sets must have a phase: say so before anything is changed
        let ((ilo, ihi), (jlo, jhi)) = (line.i, line.j);
        for i in ilo..=ihi {
            for j in jlo.max(i)..=jhi {
                if let Some(t) = [i, j].into_iter().find(|&t| self.phase[t].is_none()) {
                    return Err(self.neither_phase(t, &format!("pair_coeff {} {} includes", words[0], words[1])));
                }
            }
        }
        self.table.apply(&line, setflag);
        Ok(())
    }

    /// Checks once all coefficients are in (from `init_style`): mirrors the cutoffs, finds the
    /// types this style acts on, and checks that each has a phase (`pair_style` may have been
    /// given again since the `pair_coeff`).
    pub fn init(&mut self) -> Result<()> {
        if self.table.n == 0 {
            return Err(UserError(format!("{STYLE}: no pair_coeff given")));
        }
        for (i, j, _) in self.table.set_pairs() {
            for t in [i, j] {
                if self.phase[t].is_none() {
                    return Err(self.neither_phase(t, &format!("types {i} and {j} interact, but")));
                }
            }
        }
        self.table.init(STYLE, None, false)
    }

    /// The cutoff of a type pair, for LAMMPS' `init_one`.
    pub fn init_one(&self, i: usize, j: usize) -> Result<f64> {
        self.table
            .cut_of(i, j)
            .ok_or_else(|| UserError(format!("{STYLE}: pair coefficients for types {} {} are not set", i.min(j), i.max(j))))
    }

    /// cut² of every set pair, 0 for the others (what `Pair::init()` gives a non-hybrid style).
    pub fn cutsq_of_set_pairs(&self) -> Vec<f64> {
        self.table.cutsq_of_set_pairs()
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

    /// The smallest density of the owned atoms of each active type (`out` has ntypes + 1
    /// entries; +∞ where this rank has none), for the time-step estimate.
    pub fn local_rho_min(&self, p: &Particles, out: &mut [f64]) {
        out.iter_mut().for_each(|v| *v = f64::INFINITY);
        for k in 0..p.nlocal.min(p.rho.len()) {
            let t = p.typ[k] as usize;
            if self.table.is_active(p.typ[k]) && t < out.len() {
                out[t] = out[t].min(p.rho[k]);
            }
        }
    }

    /// The explicit-diffusion time-step estimate dt ≲ 0.1 ρ c h²/κ, taken over every
    /// interacting type pair and both of its sides with the conductivity the pair acts with,
    /// K_ij/2 (κ within a phase; between phases it depends on the mean: the arithmetic one lets
    /// the better conductor drive the poorer one's particles). `rho_min`: per type, the smallest
    /// density (+∞ for a type without atoms). None when no pair has atoms on both sides.
    pub fn dt_estimate(&self, rho_min: &[f64], mass: &[f64], three_d: bool) -> Option<DtEstimate> {
        let s = self.settings.as_ref()?;
        let mut best: Option<DtEstimate> = None;
        for (i, j, k) in self.table.set_pairs() {
            let h = self.table.cut[k];
            let k_half = 0.5 * s.mean.conductance(self.kappa[i], self.kappa[j]);
            for (a, b) in [(i, j), (j, i)] {
                let (Some(&rho), Some(&m)) = (rho_min.get(a), mass.get(a)) else { continue };
                if !(rho.is_finite() && rho_min.get(b).is_some_and(|r| r.is_finite())) {
                    continue;
                }
                let Some(c) = self.specific_heat(s, a, m) else { continue };
                let dt = dt_estimate_factor(three_d) * rho * c * h * h / k_half;
                if best.is_none_or(|e| dt < e.dt) {
                    best = Some(DtEstimate { dt, itype: a, jtype: b, rho, c, h, kappa: k_half });
                }
            }
        }
        best
    }

    /// The warning to print at setup when `dt` exceeds [`Self::dt_estimate`].
    pub fn dt_warning(&self, rho_min: &[f64], mass: &[f64], dt: f64, three_d: bool) -> Option<String> {
        let e = self.dt_estimate(rho_min, mass, three_d)?;
        if dt <= e.dt {
            return None;
        }
        let s = self.settings.as_ref()?;
        let phase = |t: usize| self.phase[t].map_or("?", |p| p.name());
        let side = if e.itype == e.jtype || self.phase[e.itype] == self.phase[e.jtype] {
            format!("type {} ({})", e.itype, phase(e.itype))
        } else {
            format!(
                "type {} ({}) next to type {} ({}), K_ij/2 with mean {}",
                e.itype,
                phase(e.itype),
                e.jtype,
                phase(e.jtype),
                if s.mean == MeanKind::Arithmetic { "arithmetic" } else { "harmonic" }
            )
        };
        Some(format!(
            "{STYLE}: timestep {dt} exceeds the explicit heat-conduction estimate \
             dt < {} rho c h^2/kappa = {} for {side} (rho = {}, c = {}, h = {}, kappa = {}) by a factor {}; \
             the exchange becomes unstable near it",
            dt_estimate_factor(three_d),
            g6(e.dt),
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
            let phase = match (self.table.is_active(p.typ[k]), self.phase.get(t)) {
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

    /// One evaluation: adds the exchange to `desph` (local + ghost atoms). `cutsq`: the squared
    /// cutoffs LAMMPS set ((ntypes+1)²; 0 for pairs a `hybrid` style does not map here).
    pub fn compute<L: NeighborList>(
        &mut self,
        p: &Particles,
        desph: &mut [f64],
        list: &L,
        cutsq: &[f64],
        three_d: bool,
        newton: bool,
    ) -> Result<()> {
        let n1 = self.table.n + 1;
        if self.table.n == 0 || cutsq.len() != n1 * n1 || self.kappa.len() != n1 || p.mass.len() != n1 {
            return Err(UserError(format!(
                "{STYLE}: lammps-dmp internal error: {} squared cutoffs and {} masses for {} types",
                cutsq.len(),
                p.mass.len(),
                self.table.n
            )));
        }
        if desph.len() < p.x.len() {
            return Err(UserError(format!("{STYLE}: lammps-dmp internal error: no desph")));
        }
        let (mean, kernel) = {
            let s = self.settings_or_err()?;
            (s.mean, s.kernel)
        };
        self.fill_temperatures(p)?;
        let t = &self.table;
        let tab = &TypePairs::new(n1, cutsq, &t.cut, &conductances(&self.kappa, mean), p.mass, &[], None);
        let temp = &self.temp[..];
        with_kernel(three_d, kernel, None, Exchange { tab, p, temp, desph, list, newton });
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
