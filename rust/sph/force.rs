//! The SPH force styles, generic over their equation of state `E` and the viscous term `M` of
//! their momentum equation: per compute, the per-atom state (P/ρ², c) from `E` with the check
//! that every owned atom's state is one `E` can represent, the per-atom viscosities of the
//! `viscosity` command's laws, and the choice of the monomorphized loop (the viscosity source,
//! the kernel, the dimension and the tally, each resolved once).

use super::eos::{AtomState, EquationOfState};
use super::loops::{self, AllPairsAtomViscosity, Inviscid, SomePairsAtomViscosity, TypePairViscosity, TypePairs, Viscous};
use super::pair::{with_kernel, Base, KernelLoop, PairStyle, VirialRequest};
use super::tally::{Tally, VirialTally};
use super::timestep::Limit;
use super::viscosity::{atom_viscosity, fault_message, ViscosityModel, ViscosityRules};
use super::{Dim, Kernel, NeighborList, Particles, Rates};
use crate::args::{Result, UserError};
use std::marker::PhantomData;

/// The viscous term of a force style's momentum equation.
pub trait ViscousTerm {
    /// Morris' laminar viscosity (else Monaghan's artificial viscosity).
    const MORRIS: bool;
}

/// Monaghan's artificial viscosity (Monaghan 1992): `pair_coeff`'s viscosity is α.
pub struct Monaghan;

/// Morris' laminar viscosity (Morris, Fox & Zhu 1997): `pair_coeff`'s viscosity is μ.
pub struct Morris;

impl ViscousTerm for Monaghan {
    const MORRIS: bool = false;
}

impl ViscousTerm for Morris {
    const MORRIS: bool = true;
}

/// A force style: equation of state `E`, viscous term `M`.
pub struct ForceStyle<E: EquationOfState, M> {
    base: Base,
    /// per-type coefficients of `E`, set by the I range of `pair_coeff`
    coeffs: Vec<E::Coeffs>,
    /// per-atom (P/ρ², c), refilled every compute
    state: Vec<[f64; 2]>,
    /// per-type viscosity law of the `viscosity` command (resolved at `init`; index 0 unused)
    laws: Vec<Option<ViscosityModel>>,
    /// per type pair: both types have a law, so the pair uses the atoms' viscosities
    law_pair: Vec<bool>,
    /// per atom, what [`loops::AtomViscosity`] reads (μ/(cρ) or μ), refilled every compute
    visc_atom: Vec<f64>,
    _viscous: PhantomData<M>,
}

impl<E: EquationOfState, M: ViscousTerm> PairStyle for ForceStyle<E, M> {
    fn new(label: String) -> Self {
        ForceStyle {
            base: Base::new(label),
            coeffs: Vec::new(),
            state: Vec::new(),
            laws: Vec::new(),
            law_pair: Vec::new(),
            visc_atom: Vec::new(),
            _viscous: PhantomData,
        }
    }

    fn base(&self) -> &Base {
        &self.base
    }

    fn base_mut(&mut self) -> &mut Base {
        &mut self.base
    }

    fn coeff(&mut self, ntypes: usize, words: &[&str], setflag: &mut [i32]) -> Result<()> {
        let b = &mut self.base;
        let set = b.table.coeff(&b.label, E::WORDS, E::H, ntypes, words, setflag, E::parse)?;
        self.coeffs.resize(b.table.n + 1, E::Coeffs::default());
        if let Some((range, c)) = set {
            range.for_each(|i| self.coeffs[i] = c);
        }
        Ok(())
    }

    fn init(&mut self, viscosity: Option<&ViscosityRules>) -> Result<()> {
        let b = &mut self.base;
        if b.table.n == 0 {
            return Err(UserError(format!("{}: no pair_coeff given", b.label)));
        }
        let n1 = b.table.n + 1;
        self.laws = match viscosity {
            Some(r) => r.resolve(b.table.n)?,
            None => vec![None; n1],
        };
        self.law_pair = (0..n1 * n1).map(|k| self.laws[k / n1].is_some() && self.laws[k % n1].is_some()).collect();
        b.table.init(&b.label, E::PER_TYPE, false)
    }

    fn local_type_stats(&self, p: &Particles, out: &mut [[f64; 3]]) {
        let sound = |k: usize, t: usize| E::state(&self.coeffs[t], self.atom(p, k, t))[1];
        let mu_over_rho = |k: usize, t: usize, rho: f64| {
            let law = self.laws.get(t)?.as_ref()?;
            atom_viscosity(law, p.esph[k], p.cv.get(k).copied().unwrap_or(f64::NAN)).ok().map(|mu| mu / rho)
        };
        self.base.type_stats(p, out, sound, mu_over_rho)
    }

    /// The acoustic limit 0.125 h/c and the viscous limit 0.04 h²/ν, ν = μ/ρ: the atoms' laws,
    /// Morris' μ, or α c h/8 for Monaghan's α (the paper's equivalence).
    fn dt_limits(&self, stats: &[[f64; 3]], three_d: bool) -> Vec<Limit> {
        self.base.limits(stats, three_d, true, |sp| {
            Some(if self.law_pair.get(sp.k).copied().unwrap_or(false) {
                ("viscous", sp.nu_max, "mu/rho of the viscosity law")
            } else if M::MORRIS {
                ("viscous", sp.transport / sp.rho_min, "mu/rho")
            } else {
                ("viscous", sp.transport * sp.c * sp.h / 8.0, "alpha c h/8")
            })
        })
    }

    fn uses_atom_viscosity(&self) -> bool {
        self.law_pair.iter().any(|&b| b)
    }

    fn pressure_temperature(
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
        if !E::TEMPERATURE {
            return Err(UserError(format!("lammps-dmp internal error: {} has no NASG state", self.base.label)));
        }
        if typ.len() < n || rho.len() < n || esph.len() < n || out.len() < n {
            return Err(UserError("lammps-dmp internal error: per-atom arrays shorter than nlocal".into()));
        }
        let has = &self.base.table.has_coeffs;
        for i in 0..n {
            let t = typ[i] as usize;
            out[i] = if mask[i] & groupbit != 0 && has.get(t).copied().unwrap_or(false) && t < mass.len() {
                E::pressure_temperature(&self.coeffs[t], AtomState { rho: rho[i], esph: esph[i], cv: f64::NAN, mass: mass[t] })
            } else {
                [0.0; 2]
            };
        }
        Ok(())
    }

    fn compute<L: NeighborList>(
        &mut self,
        p: &Particles,
        out: &mut Rates,
        list: &L,
        cutsq: &[f64],
        three_d: bool,
        newton: bool,
        virial: VirialRequest,
    ) -> Result<()> {
        self.fill_state(p)?;
        let per_atom = self.uses_atom_viscosity();
        if per_atom {
            self.fill_viscosity(p)?;
        }
        let tab = &self.base.tables(cutsq, p.mass, &self.law_pair, E::LONG_RANGE_CORRECTION)?;
        // every pair that can interact (cut² > 0) has laws on both types: no test per pair
        let every = per_atom && tab.pairs.iter().zip(&self.law_pair).all(|(pc, &law)| law || pc.cutsq <= 0.0);
        // no pair that can interact is viscous: the loops drop the viscous term
        let inviscid = !per_atom && tab.pairs.iter().all(|pc| pc.param == 0.0 || pc.cutsq <= 0.0);
        let mut vt = VirialTally { nlocal: p.nlocal, newton, global: virial.global, per_atom: virial.per_atom };
        let tally = (vt.global.is_some() || vt.per_atom.is_some()).then_some(&mut vt);
        let (state, a, kernel) = (&self.state[..], &self.visc_atom[..], self.base.kernel);
        macro_rules! run {
            ($visc:expr) => {
                with_kernel(
                    three_d,
                    kernel,
                    tally,
                    ForceLoop::<E, M, L, _> { tab, visc: $visc, state, p, out, list, newton, _style: PhantomData },
                )
            };
        }
        match (per_atom, every) {
            (false, _) if inviscid => run!(&Inviscid),
            (false, _) => run!(&TypePairViscosity),
            (true, false) => run!(&SomePairsAtomViscosity { a }),
            (true, true) => run!(&AllPairsAtomViscosity { a }),
        }
        Ok(())
    }
}

/// One force compute's loop, for [`with_kernel`].
struct ForceLoop<'a, 'p, 'o, E, M, L, V> {
    tab: &'a TypePairs,
    visc: &'a V,
    state: &'a [[f64; 2]],
    p: &'a Particles<'p>,
    out: &'a mut Rates<'o>,
    list: &'a L,
    newton: bool,
    _style: PhantomData<(E, M)>,
}

impl<E: EquationOfState, M: ViscousTerm, L: NeighborList, V: Viscous> KernelLoop for ForceLoop<'_, '_, '_, E, M, L, V> {
    fn run<K: Kernel, D: Dim, const WENDLAND: bool, T: Tally>(self, tally: &mut T) {
        let ForceLoop { tab, visc, state, p, out, list, newton, .. } = self;
        if M::MORRIS {
            loops::morris::<K, T, L, V>(tab, visc, state, p, out, list, newton, tally)
        } else if E::LONG_RANGE_CORRECTION {
            loops::monaghan::<K, T, L, V, true>(tab, visc, state, p, out, list, newton, tally)
        } else {
            loops::monaghan::<K, T, L, V, false>(tab, visc, state, p, out, list, newton, tally)
        }
    }
}

impl<E: EquationOfState, M: ViscousTerm> ForceStyle<E, M> {
    /// What `E` reads of atom k of type t.
    #[inline(always)]
    fn atom(&self, p: &Particles, k: usize, t: usize) -> AtomState {
        AtomState { rho: p.rho[k], esph: p.esph[k], cv: p.cv.get(k).copied().unwrap_or(f64::NAN), mass: p.mass[t] }
    }

    /// Fill the per-atom (P/ρ², c) of `E` (NaN for types the style does not act on), and reject
    /// an owned atom whose density, energy or state is not one SPH and `E` can work with before
    /// it can spread. The check is folded into the fill (one branch-free pass over the atoms);
    /// the atom is named by a second look only when there is one.
    fn fill_state(&mut self, p: &Particles) -> Result<()> {
        let n = p.x.len();
        let nlocal = p.nlocal.min(n);
        self.state.resize(n, [0.0; 2]);
        let (active, coeffs, state) = (&self.base.table.active[..], &self.coeffs[..], &mut self.state[..n]);
        // per-type tables cut to the types' count, so that the test of `active` covers their indexing
        let nt = active.len().min(coeffs.len()).min(p.mass.len());
        let (active, coeffs, mass) = (&active[..nt], &coeffs[..nt], &p.mass[..nt]);
        let (typ, rho, esph) = (&p.typ[..n], &p.rho[..n], &p.esph[..n]);
        // cv only where the atom style has it (else a zero-length slice)
        let cv = if p.cv.len() >= n { &p.cv[..n] } else { &[][..] };
        let mut ok = true;
        for k in 0..n {
            let t = typ[k] as usize;
            let on = t < nt && active[t];
            let s = if on {
                let a = AtomState { rho: rho[k], esph: esph[k], cv: cv.get(k).copied().unwrap_or(f64::NAN), mass: mass[t] };
                let s = E::state(&coeffs[t], a);
                if k < nlocal {
                    let good = a.rho > 0.0
                        && a.rho.is_finite()
                        && a.esph.is_finite()
                        && s[0].is_finite()
                        && s[1].is_finite()
                        && E::in_domain(&coeffs[t], a);
                    ok &= good;
                }
                s
            } else {
                [f64::NAN; 2]
            };
            state[k] = s;
        }
        if ok {
            return Ok(());
        }
        self.base.check_owned(p)?;
        for k in 0..nlocal {
            let t = p.typ[k] as usize;
            if !self.base.table.is_active(p.typ[k]) {
                continue;
            }
            let a = self.atom(p, k, t);
            if !E::in_domain(&self.coeffs[t], a) {
                return Err(UserError(format!(
                    "{}: atom {} has a state its equation of state cannot represent (rho = {:?}, esph = {:?}): {}",
                    self.base.label,
                    p.tag.get(k).copied().unwrap_or(-1),
                    a.rho,
                    a.esph,
                    E::domain_error(&self.coeffs[t], a)
                )));
            }
            let s = self.state[k];
            if !(s[0].is_finite() && s[1].is_finite()) {
                return Err(UserError(format!(
                    "{}: atom {} has a state its equation of state cannot represent \
                     (rho = {:?}, esph = {:?}{}): P/rho^2 = {:?}, c = {:?}",
                    self.base.label,
                    p.tag.get(k).copied().unwrap_or(-1),
                    a.rho,
                    a.esph,
                    if E::READS_CV { format!(", cv = {:?}", a.cv) } else { String::new() },
                    s[0],
                    s[1]
                )));
            }
        }
        Err(UserError(format!("{}: lammps-dmp internal error: an atom's state failed a check no atom fails", self.base.label)))
    }

    /// Fill the per-atom viscosity coefficient the loops read (μ/(cρ) for Monaghan's form, μ
    /// for Morris') from each atom's law, and reject an owned atom whose law cannot give one,
    /// naming it and its temperature.
    fn fill_viscosity(&mut self, p: &Particles) -> Result<()> {
        let nall = p.x.len();
        let nlocal = p.nlocal.min(nall);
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
            let a = if M::MORRIS { mu } else { mu / (state[k][1] * rho[k]) };
            let has_t = !law.reads_temperature() || (cv[k] > 0.0 && cv[k].is_finite() && t > 0.0 && t.is_finite());
            let good = has_t && mu >= 0.0 && mu.is_finite() && a.is_finite();
            ok &= good | (k >= nlocal);
            // a ghost that fails gets NaN: its owner reports it
            out[k] = if good { a } else { f64::NAN };
        }
        if ok {
            return Ok(());
        }
        let label = &self.base.label;
        for k in 0..nlocal {
            let Some(Some(law)) = self.laws.get(p.typ[k] as usize) else {
                continue;
            };
            let (e, cv) = (p.esph[k], p.cv[k]);
            let tag = p.tag.get(k).copied().unwrap_or(-1);
            match atom_viscosity(law, e, cv) {
                Err(fault) => return Err(UserError(fault_message(label, law, tag, e, cv, fault))),
                Ok(_) if !self.visc_atom[k].is_finite() => {
                    return Err(UserError(format!(
                        "{label}: atom {tag} has sound speed c = {:?} and density rho = {:?}: per-atom viscosity in the \
                         Monaghan form, alpha = (4/h)(mu_i/(c_i rho_i) + mu_j/(c_j rho_j)), needs c rho > 0",
                        self.state[k][1], p.rho[k]
                    )))
                }
                Ok(_) => {}
            }
        }
        Err(UserError(format!("{label}: lammps-dmp internal error: an atom's viscosity failed a check no atom fails")))
    }
}

#[cfg(test)]
impl<E: EquationOfState, M: ViscousTerm> ForceStyle<E, M> {
    /// [`PairStyle::compute`] always with the general loop of the type pairs' viscosities (which
    /// evaluates a zero viscous term as zeros), never the inviscid one: for the test that the
    /// two agree.
    pub(crate) fn compute_viscous<L: NeighborList>(
        &mut self,
        p: &Particles,
        out: &mut Rates,
        list: &L,
        cutsq: &[f64],
        three_d: bool,
    ) -> Result<()> {
        self.fill_state(p)?;
        let tab = &self.base.tables(cutsq, p.mass, &self.law_pair, E::LONG_RANGE_CORRECTION)?;
        let (state, newton) = (&self.state[..], true);
        let body = ForceLoop::<E, M, L, _> { tab, visc: &TypePairViscosity, state, p, out, list, newton, _style: PhantomData };
        with_kernel(three_d, self.base.kernel, None, body);
        Ok(())
    }

    /// The per-type coefficients (index: type).
    pub(crate) fn coeffs(&self) -> &[E::Coeffs] {
        &self.coeffs
    }
}
