//! The SPH pair styles: their coefficients (`pair_style`/`pair_coeff` arguments, checked),
//! and one `compute` that picks the monomorphized loop for the scene.

use super::eos::{ideal_gas_state, lennard_jones_state, nasg_pressure, nasg_temperature, tait_b, tait_p_over_rho2, NasgParams};
use super::kernel::{KernelKind, Lucy, Wendland, D2, D3};
use super::loops::{self, AllPairsAtomViscosity, Inviscid, SomePairsAtomViscosity, TypePairViscosity, TypePairs};
use super::timestep::{self, Limit};
use super::viscosity::{atom_viscosity, fault_message, ViscosityModel, ViscosityRules};
use super::{NeighborList, Particles, Rates};
use crate::args::{Args, Bound, Result, UserError};
use crate::tally::{NoTally, VirialTally};

/// The SPH pair styles of the Rust core; crosses the C ABI (`dmp_pair_new`) as a C enum.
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

impl PairKind {
    pub const ALL: [PairKind; 7] = [
        PairKind::TaitWater,
        PairKind::TaitWaterMorris,
        PairKind::IdealGas,
        PairKind::Lj,
        PairKind::RhoSum,
        PairKind::HeatConduction,
        PairKind::NasgLiquid,
    ];

    pub fn name(self) -> &'static str {
        match self {
            PairKind::TaitWater => "sph/taitwater",
            PairKind::TaitWaterMorris => "sph/taitwater/morris",
            PairKind::IdealGas => "sph/idealgas",
            PairKind::Lj => "sph/lj",
            PairKind::RhoSum => "sph/rhosum",
            PairKind::HeatConduction => "sph/heatconduction",
            PairKind::NasgLiquid => "sph/nasgliquid",
        }
    }

    fn label(self) -> String {
        format!("pair_style {}", self.name())
    }

    /// The `pair_coeff` syntax after the two type ranges.
    fn coeff_names(self) -> &'static [&'static str] {
        match self {
            PairKind::TaitWater | PairKind::TaitWaterMorris => &["I", "J", "rho0", "c0", "viscosity", "h"],
            PairKind::IdealGas | PairKind::Lj => &["I", "J", "viscosity", "h"],
            PairKind::RhoSum => &["I", "J", "h"],
            PairKind::HeatConduction => &["I", "J", "D", "h"],
            PairKind::NasgLiquid => &["I", "J", "c0", "alpha", "h", "Cp", "Cv", "gamma", "Pinf", "b", "q", "qprime"],
        }
    }

    /// Position of h among the `pair_coeff` words (the last one, except in the paper's
    /// `sph/nasgliquid` order).
    fn h_index(self) -> usize {
        match self {
            PairKind::NasgLiquid => 4,
            _ => self.coeff_names().len() - 1,
        }
    }

    /// Styles whose viscous term the `viscosity` command can make per-atom.
    pub fn has_viscous_term(self) -> bool {
        matches!(self, PairKind::TaitWater | PairKind::TaitWaterMorris | PairKind::IdealGas | PairKind::Lj | PairKind::NasgLiquid)
    }

    fn has_per_type_eos(self) -> bool {
        matches!(self, PairKind::TaitWater | PairKind::TaitWaterMorris | PairKind::NasgLiquid)
    }

    /// The per-type coefficients, for messages about a type that lacks them.
    fn per_type_coeffs(self) -> &'static str {
        match self {
            PairKind::NasgLiquid => "NASG coefficients c0 Cp Cv gamma Pinf b q qprime",
            _ => "rho0 and c0",
        }
    }
}

/// The NASG parameters of a type without `sph/nasgliquid` coefficients (never used: `init`
/// rejects a type pair whose types lack them).
const NASG_UNSET: NasgParams =
    NasgParams { gamma: f64::NAN, p_inf: f64::NAN, b: f64::NAN, q: f64::NAN, q_prime: f64::NAN, cv: f64::NAN, cp: f64::NAN };

/// What a compute is asked to tally besides forces.
#[derive(Default)]
pub struct VirialRequest<'a> {
    pub global: Option<&'a mut [f64; 6]>,
    pub per_atom: Option<&'a mut [[f64; 6]]>,
}

/// One instance of an SPH pair style.
pub struct SphPair {
    kind: PairKind,
    /// number of atom types; 0 until the first `pair_coeff`
    n: usize,
    set: Vec<bool>,
    cut: Vec<f64>,
    param: Vec<f64>,
    // per-type Tait parameters, set by the I range of `pair_coeff`
    rho0: Vec<f64>,
    c0: Vec<f64>,
    b: Vec<f64>,
    /// per-type NASG parameters (`sph/nasgliquid`), set by the I range of `pair_coeff`
    nasg: Vec<NasgParams>,
    per_type: Vec<bool>,
    /// types that appear in a set pair (after `init`)
    active: Vec<bool>,
    /// `sph/rhosum`: recompute density every `nstep` steps (0: never)
    nstep: i64,
    /// the smoothing kernel (`pair_style ... kernel`)
    kernel: KernelKind,
    /// per-atom (P/ρ², c), refilled every compute
    state: Vec<[f64; 2]>,
    /// per-type viscosity law of the `viscosity` command (resolved at `init`; index 0 unused)
    laws: Vec<Option<ViscosityModel>>,
    /// per type pair: both types have a law, so the pair uses the atoms' viscosities
    law_pair: Vec<bool>,
    /// per atom, what [`AtomViscosity`] reads (μ/(cρ) or μ), refilled every compute
    visc_atom: Vec<f64>,
    /// the time step and acoustic limit of the last time-step check, for the ρ ≤ 0 error
    acoustic: Option<(f64, Limit)>,
    /// the last time-step warning given (so that each is given once)
    warned: Option<String>,
}

impl SphPair {
    pub fn new(kind: PairKind) -> Self {
        SphPair {
            kind,
            n: 0,
            set: Vec::new(),
            cut: Vec::new(),
            param: Vec::new(),
            rho0: Vec::new(),
            c0: Vec::new(),
            b: Vec::new(),
            nasg: Vec::new(),
            per_type: Vec::new(),
            active: Vec::new(),
            nstep: 0,
            kernel: KernelKind::Standard,
            state: Vec::new(),
            laws: Vec::new(),
            law_pair: Vec::new(),
            visc_atom: Vec::new(),
            acoustic: None,
            warned: None,
        }
    }

    pub fn kind(&self) -> PairKind {
        self.kind
    }

    fn idx(&self, i: usize, j: usize) -> usize {
        i * (self.n + 1) + j
    }

    /// `pair_style <name> args...`
    /// `pair_style <name> [nstep] [kernel NAME]`: `sph/rhosum` takes nstep, every style the
    /// optional kernel (lucy or wendland; for `sph/rhosum` quartic or wendland).
    pub fn settings(&mut self, words: &[&str]) -> Result<()> {
        let label = self.kind.label();
        let a = Args::new(&label, "pair_style", words);
        let (fixed, standard): (&[&str], &str) =
            if self.kind == PairKind::RhoSum { (&["nstep"], "quartic") } else { (&[], "lucy") };
        let n = fixed.len();
        if words.len() != n && words.len() != n + 2 {
            let syntax = fixed.iter().map(|s| s.to_string()).chain([format!("[kernel {standard}|wendland]")]);
            return Err(a.error(format!(
                "pair_style expects {n} or {} arguments ({}), got {}",
                n + 2,
                syntax.collect::<Vec<_>>().join(" "),
                words.len()
            )));
        }
        if self.kind == PairKind::RhoSum {
            self.nstep = a.integer(0, "nstep", 0)?;
        }
        self.kernel = KernelKind::Standard;
        if words.len() == n + 2 {
            if words[n] != "kernel" {
                return Err(a.error(format!("pair_style: unknown keyword '{}' (expected kernel)", words[n])));
            }
            self.kernel = match words[n + 1] {
                w if w == standard => KernelKind::Standard,
                "wendland" => KernelKind::Wendland,
                w => return Err(a.error(format!("pair_style kernel must be {standard} or wendland, got '{w}'"))),
            };
        }
        Ok(())
    }

    /// The kernel chosen with `pair_style ... kernel`.
    pub fn kernel(&self) -> KernelKind {
        self.kernel
    }

    fn allocate(&mut self, ntypes: usize) {
        let n2 = (ntypes + 1) * (ntypes + 1);
        self.n = ntypes;
        self.set = vec![false; n2];
        self.cut = vec![0.0; n2];
        self.param = vec![0.0; n2];
        self.rho0 = vec![0.0; ntypes + 1];
        self.c0 = vec![0.0; ntypes + 1];
        self.b = vec![0.0; ntypes + 1];
        self.nasg = vec![NASG_UNSET; ntypes + 1];
        self.per_type = vec![false; ntypes + 1];
        self.active = vec![false; ntypes + 1];
    }

    /// `pair_coeff I J args...`; marks the pairs it sets in `setflag` ((ntypes+1)², row-major).
    pub fn coeff(&mut self, ntypes: usize, words: &[&str], setflag: &mut [i32]) -> Result<()> {
        let label = self.kind.label();
        let a = Args::new(&label, "pair_coeff", words);
        a.expect_count(self.kind.coeff_names())?;
        if self.n == 0 {
            self.allocate(ntypes);
        }
        let (ilo, ihi) = a.type_range(0, "I", self.n)?;
        let (jlo, jhi) = a.type_range(1, "J", self.n)?;
        let h = a.real(self.kind.h_index(), "h", Bound::Positive)?;
        let mut nasg = None;
        let (param, tait) = match self.kind {
            PairKind::TaitWater | PairKind::TaitWaterMorris => {
                let rho0 = a.real(2, "rho0", Bound::Positive)?;
                let c0 = a.real(3, "c0", Bound::NonNegative)?;
                let visc = a.real(4, "viscosity", Bound::NonNegative)?;
                if !tait_b(rho0, c0).is_finite() {
                    return Err(a.error(format!(
                        "pair_coeff rho0 = {rho0:?} and c0 = {c0:?} give a Tait stiffness B = c0^2 rho0/7 beyond double precision"
                    )));
                }
                (visc, Some((rho0, c0)))
            }
            PairKind::IdealGas | PairKind::Lj => (a.real(2, "viscosity", Bound::NonNegative)?, None),
            PairKind::HeatConduction => (a.real(2, "D", Bound::NonNegative)?, None),
            PairKind::RhoSum => (0.0, None),
            PairKind::NasgLiquid => {
                let c0 = a.real(2, "c0", Bound::NonNegative)?;
                let alpha = a.real(3, "alpha", Bound::NonNegative)?;
                let n = NasgParams {
                    cp: a.real(5, "Cp", Bound::Positive)?,
                    cv: a.real(6, "Cv", Bound::Positive)?,
                    gamma: a.real(7, "gamma", Bound::Above(1.0))?,
                    p_inf: a.real(8, "Pinf", Bound::NonNegative)?,
                    b: a.real(9, "b", Bound::NonNegative)?,
                    q: a.real(10, "q", Bound::Any)?,
                    q_prime: a.real(11, "qprime", Bound::Any)?,
                };
                if !(n.gamma * n.p_inf).is_finite() {
                    return Err(a.error(format!(
                        "pair_coeff gamma = {:?} and Pinf = {:?} give gamma Pinf beyond double precision",
                        n.gamma, n.p_inf
                    )));
                }
                nasg = Some((c0, n));
                (alpha, None)
            }
        };
        // I ranges above J set nothing: say so before anything is changed
        if !(ilo..=ihi).any(|i| jlo.max(i) <= jhi) {
            return Err(a.error(format!("pair_coeff {} {} sets no type pair (I must not exceed J)", words[0], words[1])));
        }
        for i in ilo..=ihi {
            if let Some((rho0, c0)) = tait {
                self.rho0[i] = rho0;
                self.c0[i] = c0;
                self.b[i] = tait_b(rho0, c0);
                self.per_type[i] = true;
            }
            if let Some((c0, n)) = nasg {
                self.c0[i] = c0;
                self.nasg[i] = n;
                self.per_type[i] = true;
            }
            for j in jlo.max(i)..=jhi {
                let k = self.idx(i, j);
                self.cut[k] = h;
                self.param[k] = param;
                self.set[k] = true;
                if let Some(s) = setflag.get_mut(k) {
                    *s = 1;
                }
            }
        }
        Ok(())
    }

    /// Checks that can only be made once all coefficients are in (from `init_style`):
    /// mirrors the tables, finds the types this style acts on, and takes the per-type
    /// viscosity laws of the instance's `viscosity` commands (`None`: there were none).
    pub fn init(&mut self, viscosity: Option<&ViscosityRules>) -> Result<()> {
        let label = self.kind.label();
        if self.n == 0 {
            return Err(UserError(format!("{label}: no pair_coeff given")));
        }
        let n1 = self.n + 1;
        self.laws = match viscosity {
            Some(r) => r.resolve(self.n)?,
            None => vec![None; n1],
        };
        if !self.kind.has_viscous_term() {
            self.laws.iter_mut().for_each(|l| *l = None);
        }
        self.law_pair = (0..n1 * n1).map(|k| self.laws[k / n1].is_some() && self.laws[k % n1].is_some()).collect();
        self.active.iter_mut().for_each(|a| *a = false);
        for i in 1..=self.n {
            for j in i..=self.n {
                let k = self.idx(i, j);
                if !self.set[k] {
                    continue;
                }
                self.active[i] = true;
                self.active[j] = true;
                let m = self.idx(j, i);
                self.cut[m] = self.cut[k];
                self.param[m] = self.param[k];
                if self.kind.has_per_type_eos() {
                    for t in [i, j] {
                        if !self.per_type[t] {
                            return Err(UserError(format!(
                                "{label}: types {i} and {j} interact, but type {t} has no {} \
                                 (give a pair_coeff whose I range includes {t})",
                                self.kind.per_type_coeffs()
                            )));
                        }
                    }
                }
                if self.kind == PairKind::RhoSum {
                    for t in [i, j] {
                        if !self.set[self.idx(t, t)] {
                            return Err(UserError(format!(
                                "{label}: types {i} and {j} interact, but pair_coeff {t} {t} is not set \
                                 (the self-density of type {t} uses its h)"
                            )));
                        }
                    }
                }
            }
        }
        Ok(())
    }

    /// The cutoff of a type pair, for LAMMPS' `init_one`.
    pub fn init_one(&self, i: usize, j: usize) -> Result<f64> {
        let (a, b) = if i <= j { (i, j) } else { (j, i) };
        if self.n == 0 || b > self.n || !self.set[self.idx(a, b)] {
            return Err(UserError(format!("{}: pair coefficients for types {a} {b} are not set", self.kind.label())));
        }
        Ok(self.cut[self.idx(a, b)])
    }

    /// The tables of the loops, with the squared cutoffs LAMMPS decided on: `Pair::init()` sets
    /// cut² for every type pair, `pair_style hybrid` only for the pairs it maps to this style
    /// (0 elsewhere, so `pair_coeff I J none` pairs do not interact).
    fn tables(&self, cutsq: &[f64], mass: &[f64]) -> Result<TypePairs> {
        let n2 = (self.n + 1) * (self.n + 1);
        if cutsq.len() != n2 || mass.len() != self.n + 1 {
            return Err(UserError(format!(
                "{}: lammps-dmp internal error: {} squared cutoffs and {} masses for {} types",
                self.kind.label(),
                cutsq.len(),
                mass.len(),
                self.n
            )));
        }
        let lrc = self.kind == PairKind::Lj;
        Ok(TypePairs::new(self.n + 1, cutsq, &self.cut, &self.param, mass, &self.law_pair, lrc))
    }

    /// cut² of every pair this style's coefficients set, 0 for the others: what `Pair::init()`
    /// gives a style that is not a `hybrid` sub-style.
    pub fn cutsq_of_set_pairs(&self) -> Vec<f64> {
        let n1 = self.n + 1;
        let mut c = vec![0.0; n1 * n1];
        for i in 1..n1 {
            for j in 1..n1 {
                let k = if i <= j { self.idx(i, j) } else { self.idx(j, i) };
                if self.set[k] {
                    c[i * n1 + j] = self.cut[k] * self.cut[k];
                }
            }
        }
        c
    }

    /// Reject an owned atom of this style whose density or energy no SPH style can work with
    /// (ρ ≤ 0 or not finite, E not finite), naming it, before the loops spread NaN.
    fn check_owned(&self, p: &Particles) -> Result<()> {
        for k in 0..p.nlocal.min(p.x.len()) {
            let t = p.typ[k] as usize;
            if !self.active.get(t).copied().unwrap_or(false) {
                continue;
            }
            let (rho, e) = (p.rho[k], p.esph.get(k).copied().unwrap_or(0.0));
            if !(rho > 0.0 && rho.is_finite() && e.is_finite()) {
                // a density driven below 0 is the usual sign of a time step beyond the acoustic limit
                let why = match &self.acoustic {
                    Some((dt, l)) if rho <= 0.0 => format!(
                        " (timestep {} against the scene's acoustic limit dt < {} = {} at the start of the run, {}: \
                         a factor {})",
                        timestep::g6(*dt),
                        l.formula,
                        timestep::g6(l.dt),
                        l.at,
                        timestep::g6(dt / l.dt)
                    ),
                    _ => String::new(),
                };
                return Err(UserError(format!(
                    "{}: atom {} has density rho = {rho:?} and energy esph = {e:?}; SPH needs a finite rho > 0 and finite esph{why}",
                    self.kind.label(),
                    p.tag.get(k).copied().unwrap_or(-1),
                )));
            }
        }
        Ok(())
    }

    /// Fill the per-atom (P/ρ², c) of the style's equation of state, and reject an owned atom
    /// whose density, energy or state is not one SPH can work with (see [`Self::check_owned`])
    /// before it can spread. The check is folded into the fill (one pass over the atoms); the
    /// atom is named by a second look only when there is one.
    fn fill_state(&mut self, p: &Particles) -> Result<()> {
        let nall = p.x.len();
        self.state.resize(nall, [0.0; 2]);
        let (active, state) = (&self.active[..], &mut self.state[..]);
        // per-type tables cut to the types' count, so the test of `active` covers their indexing
        let nt = active.len();
        let (rho0, b, c0) = (&self.rho0[..nt], &self.b[..nt], &self.c0[..nt]);
        let ok = match self.kind {
            PairKind::TaitWater | PairKind::TaitWaterMorris => {
                fill_eos(state, active, p, |a, t| [tait_p_over_rho2(a.rho, rho0[t], b[t]), c0[t]])
            }
            PairKind::IdealGas => {
                let mass = &p.mass[..nt];
                fill_eos(state, active, p, |a, t| {
                    let (f, c) = ideal_gas_state(a.rho, a.esph, mass[t]);
                    [f, c]
                })
            }
            PairKind::Lj => fill_eos(state, active, p, |a, _| {
                let (pr, c) = lennard_jones_state(a.rho, a.esph / a.cv);
                [pr / (a.rho * a.rho), c]
            }),
            PairKind::NasgLiquid => return self.fill_nasg_state(p),
            PairKind::RhoSum | PairKind::HeatConduction => {
                state.fill([0.0; 2]);
                true
            }
        };
        if ok {
            return Ok(());
        }
        self.check_owned(p)?;
        let k = (0..p.nlocal.min(nall)).find(|&k| !(self.state[k][0].is_finite() && self.state[k][1].is_finite()));
        Err(self.state_fault(p, k.unwrap_or(0)))
    }

    /// The error for an owned atom `k` whose (P/ρ², c) is not finite.
    fn state_fault(&self, p: &Particles, k: usize) -> UserError {
        let s = self.state.get(k).copied().unwrap_or([f64::NAN; 2]);
        UserError(format!(
            "{}: atom {} has a state its equation of state cannot represent \
             (rho = {:?}, esph = {:?}{}): P/rho^2 = {:?}, c = {:?}",
            self.kind.label(),
            p.tag.get(k).copied().unwrap_or(-1),
            p.rho.get(k).copied().unwrap_or(f64::NAN),
            p.esph.get(k).copied().unwrap_or(f64::NAN),
            if self.kind == PairKind::Lj {
                format!(", cv = {:?}", p.cv.get(k).copied().unwrap_or(f64::NAN))
            } else {
                String::new()
            },
            s[0],
            s[1]
        ))
    }

    /// [`Self::fill_state`] for `sph/nasgliquid`, whose owned atoms are also checked against
    /// the limits of the NASG state (one by one: the check names the limit crossed).
    fn fill_nasg_state(&mut self, p: &Particles) -> Result<()> {
        self.check_owned(p)?;
        let nall = p.x.len();
        for k in 0..nall {
            let t = p.typ[k] as usize;
            if !self.active.get(t).copied().unwrap_or(false) {
                self.state[k] = [f64::NAN; 2];
                continue;
            }
            let n = &self.nasg[t];
            let e = p.esph[k] / p.mass[t];
            if k < p.nlocal {
                self.check_nasg_state(p, k, e, n)?;
            }
            let s = [nasg_pressure(p.rho[k], e, n) / (p.rho[k] * p.rho[k]), self.c0[t]];
            self.state[k] = s;
            if k < p.nlocal && !(s[0].is_finite() && s[1].is_finite()) {
                return Err(self.state_fault(p, k));
            }
        }
        Ok(())
    }

    /// `sph/nasgliquid` holds for ρ < 1/b and T ≥ 0 (equivalently P ≥ −P∞, where c² ≥ 0; every
    /// e < q is outside): name an owned atom beyond that, with the limit it crossed.
    fn check_nasg_state(&self, p: &Particles, k: usize, e: f64, n: &NasgParams) -> Result<()> {
        let rho = p.rho[k];
        let why = if n.b * rho >= 1.0 {
            format!("rho must stay below the covolume limit 1/b = {:?}", 1.0 / n.b)
        } else {
            let t = nasg_temperature(rho, e, n);
            if t >= 0.0 {
                return Ok(());
            }
            let e_min = n.q + (1.0 - n.b * rho) / rho * n.p_inf;
            format!(
                "its NASG temperature T = {t:?} is negative (e = esph/m = {e:?} must be at least q + (1/rho - b) Pinf = {e_min:?})"
            )
        };
        Err(UserError(format!(
            "{}: atom {} has a state its equation of state cannot represent (rho = {rho:?}, esph = {:?}): {why}",
            self.kind.label(),
            p.tag.get(k).copied().unwrap_or(-1),
            p.esph[k],
        )))
    }

    /// Fill what [`AtomViscosity`] reads for every atom with a law: μ/(c ρ) for the Monaghan
    /// form (c from the style's state), μ for Morris'. An owned atom whose μ cannot be
    /// evaluated is an error naming it; a ghost gets NaN (its owner reports it).
    fn fill_viscosity(&mut self, p: &Particles) -> Result<()> {
        let nall = p.x.len();
        let nlocal = p.nlocal.min(nall);
        let monaghan = self.kind != PairKind::TaitWaterMorris;
        self.visc_atom.resize(nall, 0.0);
        let (laws, state, out) = (&self.laws, &self.state[..nall], &mut self.visc_atom[..nall]);
        let (typ, rho, esph, cv) = (&p.typ[..nall], &p.rho[..nall], &p.esph[..nall], &p.cv[..nall]);
        // one pass, the validity of each atom folded into a flag (the conditions of
        // `atom_viscosity` and c ρ > 0 of the Monaghan form); the atom is named below
        let mut ok = true;
        for k in 0..nall {
            let Some(Some(law)) = laws.get(typ[k] as usize) else {
                out[k] = f64::NAN;
                continue;
            };
            let t = esph[k] / cv[k];
            let mu = law.mu(t);
            let a = if monaghan { mu / (state[k][1] * rho[k]) } else { mu };
            let has_t = !law.reads_temperature() || (cv[k] > 0.0 && cv[k].is_finite() && t > 0.0 && t.is_finite());
            let good = has_t && mu >= 0.0 && mu.is_finite() && a.is_finite();
            ok &= good | (k >= nlocal);
            // a ghost that fails gets NaN: its owner reports it
            out[k] = if good { a } else { f64::NAN };
        }
        if ok {
            return Ok(());
        }
        for k in 0..nlocal {
            let Some(Some(law)) = self.laws.get(p.typ[k] as usize) else {
                continue;
            };
            let (e, cv) = (p.esph[k], p.cv[k]);
            let tag = p.tag.get(k).copied().unwrap_or(-1);
            match atom_viscosity(law, e, cv) {
                Err(fault) => return Err(UserError(fault_message(&self.kind.label(), law, tag, e, cv, fault))),
                Ok(_) if !self.visc_atom[k].is_finite() => {
                    return Err(UserError(format!(
                        "{}: atom {tag} has sound speed c = {:?} and density rho = {:?}: per-atom viscosity in the \
                         Monaghan form, alpha = (4/h)(mu_i/(c_i rho_i) + mu_j/(c_j rho_j)), needs c rho > 0",
                        self.kind.label(),
                        self.state[k][1],
                        p.rho[k]
                    )))
                }
                Ok(_) => {}
            }
        }
        Err(UserError(format!(
            "{}: lammps-dmp internal error: an atom's viscosity failed a check no atom fails",
            self.kind.label()
        )))
    }

    /// Per type, over this rank's owned atoms of the types the style acts on: [the largest
    /// sound speed the style uses, −(the smallest density), the largest μ/ρ of atoms with a
    /// viscosity law], −∞ where there are none: what the time-step check needs, for the
    /// caller's MPI_MAX. Atoms whose state the style cannot use are left to the compute's checks.
    pub fn local_type_stats(&self, p: &Particles, out: &mut [[f64; 3]]) {
        out.iter_mut().for_each(|o| *o = [f64::NEG_INFINITY; 3]);
        for k in 0..p.nlocal.min(p.x.len()) {
            let t = p.typ[k] as usize;
            if !self.active.get(t).copied().unwrap_or(false) || t >= out.len() {
                continue;
            }
            let (rho, e) = (p.rho[k], p.esph.get(k).copied().unwrap_or(0.0));
            if !(rho > 0.0 && rho.is_finite()) {
                continue;
            }
            let c = match self.kind {
                PairKind::TaitWater | PairKind::TaitWaterMorris | PairKind::NasgLiquid => self.c0[t],
                PairKind::IdealGas => ideal_gas_state(rho, e, p.mass[t]).1,
                PairKind::Lj => lennard_jones_state(rho, e / p.cv.get(k).copied().unwrap_or(f64::NAN)).1,
                PairKind::RhoSum | PairKind::HeatConduction => f64::NEG_INFINITY,
            };
            let o = &mut out[t];
            if c.is_finite() {
                o[0] = o[0].max(c);
            }
            o[1] = o[1].max(-rho);
            if let Some(Some(law)) = self.laws.get(t) {
                if let Ok(mu) = atom_viscosity(law, e, p.cv.get(k).copied().unwrap_or(f64::NAN)) {
                    o[2] = o[2].max(mu / rho);
                }
            }
        }
    }

    /// The scene's time-step limits from the global per-type stats of
    /// [`Self::local_type_stats`]: acoustic 0.125 h/c for the force styles, and the diffusion
    /// limits of the viscous term, 0.04 h²/ν (ν = μ/ρ: the Morris viscosity, the atoms' laws, or
    /// α c h/8 for the Monaghan α, the paper's equivalence), or of heat conduction, C h²/D,
    /// each over the type pairs with atoms on both sides.
    pub fn dt_limits(&self, stats: &[[f64; 3]], three_d: bool) -> Vec<Limit> {
        let (mut acoustic, mut diffusion) = (None, None);
        let cd = timestep::diffusion_coefficient(three_d);
        let force = !matches!(self.kind, PairKind::RhoSum | PairKind::HeatConduction);
        for i in 1..=self.n {
            for j in i..=self.n {
                let k = self.idx(i, j);
                let (Some(si), Some(sj)) = (stats.get(i), stats.get(j)) else { continue };
                if !self.set[k] || !(si[1].is_finite() && sj[1].is_finite()) {
                    continue;
                }
                let (h, param) = (self.cut[k], self.param[k]);
                let c = si[0].max(sj[0]);
                let rho_min = (-si[1]).min(-sj[1]);
                let pair = if i == j { format!("type {i}") } else { format!("types {i} and {j}") };
                if force && c > 0.0 {
                    let at = format!("{pair}: h = {}, c = {}", timestep::g6(h), timestep::g6(c));
                    timestep::tighter(
                        &mut acoustic,
                        Limit {
                            kind: "acoustic",
                            formula: format!("{} h/c", timestep::ACOUSTIC),
                            dt: timestep::ACOUSTIC * h / c,
                            at,
                        },
                    );
                }
                let (kind, nu, what) = match self.kind {
                    PairKind::RhoSum => continue,
                    PairKind::HeatConduction => ("heat diffusion", param, "pair_coeff D"),
                    _ if self.law_pair.get(k).copied().unwrap_or(false) => {
                        ("viscous", si[2].max(sj[2]), "mu/rho of the viscosity law")
                    }
                    PairKind::TaitWaterMorris => ("viscous", param / rho_min, "mu/rho"),
                    _ => ("viscous", param * c * h / 8.0, "alpha c h/8"),
                };
                if nu > 0.0 && nu.is_finite() {
                    let (coef, sym) = if kind == "viscous" { (timestep::VISCOUS, "nu") } else { (cd, "D") };
                    let at = format!("{pair}: h = {}, {sym} = {what} = {}", timestep::g6(h), timestep::g6(nu));
                    timestep::tighter(
                        &mut diffusion,
                        Limit { kind, formula: format!("{coef} h^2/{sym}"), dt: coef * h * h / nu, at },
                    );
                }
            }
        }
        acoustic.into_iter().chain(diffusion).collect()
    }

    /// The time-step check at `run`: the warning to give (once per distinct warning) when `dt`
    /// exceeds a limit of [`Self::dt_limits`]; keeps the acoustic limit for the ρ ≤ 0 error.
    /// `dt` ≤ 0: the time step is not known (a fix such as `fix dt/reset` sets it): no check.
    pub fn dt_check(&mut self, stats: &[[f64; 3]], dt: f64, three_d: bool) -> Option<String> {
        if !(dt > 0.0) {
            self.acoustic = None;
            return None;
        }
        let limits = self.dt_limits(stats, three_d);
        self.acoustic = limits.iter().find(|l| l.kind == "acoustic").map(|l| (dt, l.clone()));
        let w = timestep::warning(&self.kind.label(), dt, &limits)?;
        if self.warned.as_deref() == Some(w.as_str()) {
            return None;
        }
        self.warned = Some(w.clone());
        Some(w)
    }

    /// Whether any pair of this style uses the atoms' viscosities.
    pub fn uses_atom_viscosity(&self) -> bool {
        self.law_pair.iter().any(|&b| b)
    }

    /// `compute sph/nasg/atom`: pressure and NASG temperature of each of the `mask.len()` atoms
    /// that is in the group (`mask & groupbit`) and of a type with NASG coefficients, 0 for the
    /// others; NaN for both where the EOS is undefined (ρ ≤ 0 or ρ ≥ 1/b).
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
        let n = mask.len();
        if self.kind != PairKind::NasgLiquid {
            return Err(UserError(format!("lammps-dmp internal error: {} has no NASG state", self.kind.label())));
        }
        if typ.len() < n || rho.len() < n || esph.len() < n || out.len() < n {
            return Err(UserError("lammps-dmp internal error: per-atom arrays shorter than nlocal".into()));
        }
        for i in 0..n {
            let t = typ[i] as usize;
            let has = self.per_type.get(t).copied().unwrap_or(false) && t < mass.len();
            out[i] = if mask[i] & groupbit == 0 || !has {
                [0.0; 2]
            } else {
                let par = &self.nasg[t];
                let (r, e) = (rho[i], esph[i] / mass[t]);
                if r > 0.0 && par.b * r < 1.0 {
                    [nasg_pressure(r, e, par), nasg_temperature(r, e, par)]
                } else {
                    [f64::NAN; 2]
                }
            };
        }
        Ok(())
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
        if self.kind == PairKind::HeatConduction {
            self.check_owned(p)?;
            let tab = self.tables(cutsq, p.mass)?;
            match (three_d, self.kernel) {
                (true, KernelKind::Standard) => loops::heat_conduction::<Lucy<D3>, L>(&tab, p, out.desph, list, newton),
                (false, KernelKind::Standard) => loops::heat_conduction::<Lucy<D2>, L>(&tab, p, out.desph, list, newton),
                (true, KernelKind::Wendland) => loops::heat_conduction::<Wendland<D3>, L>(&tab, p, out.desph, list, newton),
                (false, KernelKind::Wendland) => loops::heat_conduction::<Wendland<D2>, L>(&tab, p, out.desph, list, newton),
            }
            return Ok(());
        }
        if self.kind == PairKind::RhoSum {
            return Err(UserError("sph/rhosum computes density, not forces".into()));
        }
        self.fill_state(p)?;
        let per_atom = self.uses_atom_viscosity();
        if per_atom {
            self.fill_viscosity(p)?;
        }
        let tab = &self.tables(cutsq, p.mass)?;
        let state = &self.state[..];
        let some_visc = SomePairsAtomViscosity { a: &self.visc_atom };
        let all_visc = AllPairsAtomViscosity { a: &self.visc_atom };
        // every pair that can interact (cut² > 0) has laws on both types: no test per pair
        let every = per_atom && tab.pairs.iter().zip(&self.law_pair).all(|(pc, &law)| law || pc.cutsq <= 0.0);
        // no pair that can interact is viscous: the loops drop the viscous term
        let inviscid = !per_atom && tab.pairs.iter().all(|pc| pc.param == 0.0 || pc.cutsq <= 0.0);
        let want_virial = virial.global.is_some() || virial.per_atom.is_some();
        let mut vt = VirialTally { nlocal: p.nlocal, newton, global: virial.global, per_atom: virial.per_atom };
        macro_rules! run {
            ($loop:ident, $visc:expr, $($lrc:tt)?) => {
                match (three_d, self.kernel, want_virial) {
                    (true, KernelKind::Standard, true) => loops::$loop::<Lucy<D3>, _, L, _ $(, $lrc)?>(tab, $visc, state, p, out, list, newton, &mut vt),
                    (true, KernelKind::Standard, false) => loops::$loop::<Lucy<D3>, _, L, _ $(, $lrc)?>(tab, $visc, state, p, out, list, newton, &mut NoTally),
                    (false, KernelKind::Standard, true) => loops::$loop::<Lucy<D2>, _, L, _ $(, $lrc)?>(tab, $visc, state, p, out, list, newton, &mut vt),
                    (false, KernelKind::Standard, false) => loops::$loop::<Lucy<D2>, _, L, _ $(, $lrc)?>(tab, $visc, state, p, out, list, newton, &mut NoTally),
                    (true, KernelKind::Wendland, true) => loops::$loop::<Wendland<D3>, _, L, _ $(, $lrc)?>(tab, $visc, state, p, out, list, newton, &mut vt),
                    (true, KernelKind::Wendland, false) => loops::$loop::<Wendland<D3>, _, L, _ $(, $lrc)?>(tab, $visc, state, p, out, list, newton, &mut NoTally),
                    (false, KernelKind::Wendland, true) => loops::$loop::<Wendland<D2>, _, L, _ $(, $lrc)?>(tab, $visc, state, p, out, list, newton, &mut vt),
                    (false, KernelKind::Wendland, false) => loops::$loop::<Wendland<D2>, _, L, _ $(, $lrc)?>(tab, $visc, state, p, out, list, newton, &mut NoTally),
                }
            };
        }
        match (self.kind, per_atom, every) {
            (PairKind::TaitWater | PairKind::IdealGas | PairKind::NasgLiquid, false, _) if inviscid => {
                run!(monaghan, &Inviscid, false)
            }
            (PairKind::TaitWater | PairKind::IdealGas | PairKind::NasgLiquid, false, _) => {
                run!(monaghan, &TypePairViscosity, false)
            }
            (PairKind::TaitWater | PairKind::IdealGas | PairKind::NasgLiquid, true, false) => run!(monaghan, &some_visc, false),
            (PairKind::TaitWater | PairKind::IdealGas | PairKind::NasgLiquid, true, true) => run!(monaghan, &all_visc, false),
            (PairKind::Lj, false, _) if inviscid => run!(monaghan, &Inviscid, true),
            (PairKind::Lj, false, _) => run!(monaghan, &TypePairViscosity, true),
            (PairKind::Lj, true, false) => run!(monaghan, &some_visc, true),
            (PairKind::Lj, true, true) => run!(monaghan, &all_visc, true),
            (PairKind::TaitWaterMorris, false, _) if inviscid => run!(morris, &Inviscid,),
            (PairKind::TaitWaterMorris, false, _) => run!(morris, &TypePairViscosity,),
            (PairKind::TaitWaterMorris, true, false) => run!(morris, &some_visc,),
            (PairKind::TaitWaterMorris, true, true) => run!(morris, &all_visc,),
            (PairKind::RhoSum | PairKind::HeatConduction, ..) => unreachable!(),
        }
        Ok(())
    }

    /// `sph/rhosum`: recompute the density of the owned atoms when `ntimestep` is a multiple
    /// of nstep, over a half neighbour list, except for atoms whose mask has a bit of
    /// `keep = (mask, bits)` (walls of `fix sph/fullstationary`). Returns whether it did: the
    /// caller then adds the ghosts' sums to their owners if `newton` (see [`loops::rho_sum`])
    /// and updates the ghosts.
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
        let tab = &self.tables(cutsq, mass)?;
        if let Some((mask, _)) = keep {
            if mask.len() < rho.len() {
                return Err(UserError("lammps-dmp internal error: atom masks shorter than the atoms".into()));
            }
        }
        let (n, nt) = (nlocal, newton);
        match (three_d, self.kernel) {
            (true, KernelKind::Standard) => loops::rho_sum::<D3, L, false>(tab, x, typ, rho, list, n, nt, keep),
            (false, KernelKind::Standard) => loops::rho_sum::<D2, L, false>(tab, x, typ, rho, list, n, nt, keep),
            (true, KernelKind::Wendland) => loops::rho_sum::<D3, L, true>(tab, x, typ, rho, list, n, nt, keep),
            (false, KernelKind::Wendland) => loops::rho_sum::<D2, L, true>(tab, x, typ, rho, list, n, nt, keep),
        }
        Ok(true)
    }
}

/// Fill `state[k] = eos(k, type)` for every atom (NaN for types the style does not cover) and
/// tell whether every owned atom of the style has ρ > 0 and finite ρ, E and state: a
/// branch-free check, so the fill stays one pass.
#[inline(always)]
fn fill_eos(state: &mut [[f64; 2]], active: &[bool], p: &Particles, eos: impl Fn(AtomState, usize) -> [f64; 2]) -> bool {
    let n = state.len();
    let nlocal = p.nlocal.min(n);
    let (typ, rho) = (&p.typ[..n], &p.rho[..n]);
    // every SPH atom style has esph; cv only where the atom style has it (else a zero-length slice)
    let (esph, cv) = (&p.esph[..n], if p.cv.len() >= n { &p.cv[..n] } else { &[][..] });
    let mut ok = true;
    for k in 0..n {
        let t = typ[k] as usize;
        let on = active.get(t).copied().unwrap_or(false);
        let a = AtomState { rho: rho[k], esph: esph[k], cv: cv.get(k).copied().unwrap_or(f64::NAN) };
        let s = if on { eos(a, t) } else { [f64::NAN; 2] };
        if k < nlocal {
            let good = a.rho > 0.0 && a.rho.is_finite() && a.esph.is_finite() && s[0].is_finite() && s[1].is_finite();
            ok &= good | !on;
        }
        state[k] = s;
    }
    ok
}

/// What an equation of state reads of one atom.
#[derive(Clone, Copy)]
struct AtomState {
    rho: f64,
    esph: f64,
    cv: f64,
}

#[cfg(test)]
mod tests;
