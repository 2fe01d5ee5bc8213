//! `bond_style kv`: the Kelvin–Voigt bond, a spring and a dashpot in parallel (Albano et al.,
//! ChemEngineering 2021, 5, 30, Section 3):
//!
//!   E = K (r − r₀)²,   F₁ = −[2K (r − r₀) + b ṙ] r̂,   ṙ = Δx·Δv / r,   F₂ = −F₁,
//!
//! Δx = x₁ − x₂, Δv = v₁ − v₂. The tallied energy is the spring's; the dashpot only dissipates
//! (power −b ṙ²). With b = 0 it is `bond_style harmonic`, operation for operation.

use super::{BondAtoms, BondTally};
use crate::args::{Args, Bound, Result, UserError};
use crate::vec3::{dot, sub};

/// How the style names itself in error messages.
pub const STYLE: &str = "bond_style kv";

/// The coefficients of one bond type: spring constant K (energy/distance²), rest length r₀
/// (distance), dashpot coefficient b (force/velocity).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct KvCoeff {
    pub k: f64,
    pub r0: f64,
    pub b: f64,
}

impl KvCoeff {
    /// Check coefficients that come from elsewhere than `bond_coeff` (a restart file).
    fn validate(&self, btype: usize) -> Result<()> {
        let ok = |v: f64| v.is_finite() && v >= 0.0;
        if ok(self.k) && ok(self.r0) && ok(self.b) {
            Ok(())
        } else {
            Err(UserError(format!(
                "{STYLE}: bond type {btype} has invalid coefficients K = {}, r0 = {}, b = {} \
                 (each must be a finite number >= 0)",
                self.k, self.r0, self.b
            )))
        }
    }
}

/// The spring's energy K (r − r₀)².
#[inline(always)]
pub fn spring_energy(c: &KvCoeff, r: f64) -> f64 {
    let dr = r - c.r0;
    c.k * dr * dr
}

/// The Kelvin–Voigt force as LAMMPS' bond styles return it: `fbond` with F₁ = fbond·Δx, i.e.
/// fbond = −[2K (r − r₀) + b ṙ]/r with ṙ = (Δx·Δv)/r. Zero at r = 0, where r̂ is undefined.
#[inline(always)]
pub fn kelvin_voigt_force(c: &KvCoeff, r: f64, del_dot_dv: f64) -> f64 {
    if r > 0.0 {
        let rk = c.k * (r - c.r0);
        let rdot = del_dot_dv / r;
        -(2.0 * rk + c.b * rdot) / r
    } else {
        0.0
    }
}

/// One instance of `bond_style kv`: the coefficients per bond type.
#[derive(Default)]
pub struct KelvinVoigt {
    /// number of bond types; 0 until the first `bond_coeff` (or restart)
    n: usize,
    /// index 0 unused
    coeff: Vec<KvCoeff>,
    set: Vec<bool>,
    /// the last time-step warning given (each is given once)
    warned: Option<String>,
}

impl KelvinVoigt {
    pub fn new() -> Self {
        Self::default()
    }

    /// Make room for `nbondtypes` types, keeping what is set (read_data can add bond types).
    fn allocate(&mut self, nbondtypes: usize) {
        self.n = nbondtypes;
        self.coeff.resize(nbondtypes + 1, KvCoeff::default());
        self.set.resize(nbondtypes + 1, false);
    }

    /// `bond_coeff N K r0 b`; marks the types it sets in `setflag` (nbondtypes + 1 entries).
    pub fn coeff(&mut self, nbondtypes: usize, words: &[&str], setflag: &mut [i32]) -> Result<()> {
        let a = Args::new(STYLE, "bond_coeff", words);
        a.expect_count(&["N", "K", "r0", "b"])?;
        if self.n < nbondtypes {
            self.allocate(nbondtypes);
        }
        let (lo, hi) = a.bond_type_range(0, "N", nbondtypes)?;
        let c = KvCoeff {
            k: a.real(1, "K", Bound::NonNegative)?,
            r0: a.real(2, "r0", Bound::NonNegative)?,
            b: a.real(3, "b", Bound::NonNegative)?,
        };
        // the force is 2K (r - r0): a K whose double overflows gives inf (and NaN) at any stretch
        if !(2.0 * c.k).is_finite() {
            return Err(a.error(format!(
                "bond_coeff K = {:?} is beyond double precision: the spring force 2K (r - r0) overflows at any stretch",
                c.k
            )));
        }
        for t in lo..=hi {
            self.coeff[t] = c;
            self.set[t] = true;
            if let Some(s) = setflag.get_mut(t) {
                *s = 1;
            }
        }
        Ok(())
    }

    /// The coefficients of bond type `t`, if set.
    pub fn coefficients(&self, t: usize) -> Option<KvCoeff> {
        (t >= 1 && t <= self.n && self.set[t]).then(|| self.coeff[t])
    }

    /// Set every bond type 1..=coeffs.len() at once (`read_restart`).
    pub fn set_all(&mut self, coeffs: &[KvCoeff]) -> Result<()> {
        for (t, c) in coeffs.iter().enumerate() {
            c.validate(t + 1)?;
        }
        self.allocate(coeffs.len());
        self.coeff[1..].copy_from_slice(coeffs);
        self.set.iter_mut().skip(1).for_each(|s| *s = true);
        Ok(())
    }

    /// The first bond type with a dashpot (b > 0), whose force needs the velocities.
    pub fn dashpot_type(&self) -> Option<usize> {
        (1..=self.n).find(|&t| self.set[t] && self.coeff[t].b > 0.0)
    }

    /// Checks once all coefficients are in (`init_style`): if a dashpot acts, the ghost atoms
    /// must carry velocities (LAMMPS' `comm_modify vel yes`). That every bond type is set is
    /// LAMMPS' check (`Bond::init`): under `bond_style hybrid` this style owns only some types.
    pub fn init(&self, ghost_velocity: bool) -> Result<()> {
        if let (Some(t), false) = (self.dashpot_type(), ghost_velocity) {
            return Err(UserError(format!(
                "{STYLE}: the dashpot of bond type {t} (b = {}) needs the velocities of ghost atoms: \
                 use 'comm_modify vel yes'",
                self.coeff[t].b
            )));
        }
        Ok(())
    }

    /// The time-step check at `run`: `mass_min[t]` is the smallest mass of an atom carrying a
    /// bond of type t (+∞ for none). Velocity Verlet is stable for the spring of two masses m
    /// while dt < 2/ω₀ = sqrt(m/K) (ω₀ = 2 sqrt(K/m)), and the dashpot, which acts on the
    /// half-step velocity, as a mass defect b dt (tests/test_bond_kv.py): while dt < m/b. The
    /// warning names each limit dt exceeds, with its bond type and factor.
    pub fn dt_warning(&self, mass_min: &[f64], dt: f64) -> Option<String> {
        use crate::sph::timestep::{g6, tighter, warning, Limit, LimitKind};
        let (mut spring, mut dashpot) = (None, None);
        for t in 1..=self.n {
            let Some(&m) = mass_min.get(t) else { continue };
            if !(self.set[t] && m.is_finite() && m > 0.0) {
                continue;
            }
            let c = self.coeff[t];
            if c.k > 0.0 {
                let at = format!("bond type {t}: K = {}, m = {}", g6(c.k), g6(m));
                tighter(
                    &mut spring,
                    Limit { kind: LimitKind::Spring, formula: "2/omega0 = sqrt(m/K)".into(), dt: (m / c.k).sqrt(), at },
                );
            }
            if c.b > 0.0 {
                let at = format!("bond type {t}: b = {}, m = {}", g6(c.b), g6(m));
                tighter(&mut dashpot, Limit { kind: LimitKind::Dashpot, formula: "m/b".into(), dt: m / c.b, at });
            }
        }
        let limits: Vec<Limit> = spring.into_iter().chain(dashpot).collect();
        warning(STYLE, dt, &limits)
    }

    /// [`Self::dt_warning`], given once: None when it is the warning given last.
    pub fn dt_check(&mut self, mass_min: &[f64], dt: f64) -> Option<String> {
        let w = self.dt_warning(mass_min, dt)?;
        if self.warned.as_deref() == Some(w.as_str()) {
            return None;
        }
        self.warned = Some(w.clone());
        Some(w)
    }

    /// One force evaluation over LAMMPS' bond list: adds the forces to `f` and tallies.
    pub fn compute<T: BondTally>(
        &self,
        atoms: &BondAtoms,
        f: &mut [[f64; 3]],
        bonds: &[[i32; 3]],
        newton: bool,
        tally: &mut T,
    ) -> Result<()> {
        // a scene without dashpots reads no velocities, exactly as harmonic does
        if self.dashpot_type().is_some() {
            if atoms.v.len() < atoms.x.len() {
                return Err(UserError(format!("{STYLE}: the atom style provides no velocities")));
            }
            self.bond_loop::<T, true>(atoms, f, bonds, newton, tally)
        } else {
            self.bond_loop::<T, false>(atoms, f, bonds, newton, tally)
        }
    }

    fn bond_loop<T: BondTally, const DASHPOT: bool>(
        &self,
        atoms: &BondAtoms,
        f: &mut [[f64; 3]],
        bonds: &[[i32; 3]],
        newton: bool,
        tally: &mut T,
    ) -> Result<()> {
        let (x, v, nlocal) = (atoms.x, atoms.v, atoms.nlocal);
        let nall = x.len().min(f.len());
        // a force or energy that overflows is reported below, naming the bond, before it spreads
        let mut finite = true;
        for &[i1, i2, t] in bonds {
            let (i, j) = (i1 as usize, i2 as usize);
            let c = match self.coefficients(t as usize) {
                Some(c) if i1 >= 0 && i2 >= 0 && i < nall && j < nall => c,
                _ => {
                    return Err(UserError(format!(
                        "{STYLE}: bond list entry ({i1}, {i2}, type {t}) is out of range \
                         ({nall} atoms, {} bond types set)",
                        self.n
                    )))
                }
            };
            let del = sub(x[i], x[j]);
            let r = dot(del, del).sqrt();
            let del_dot_dv = if DASHPOT { dot(del, sub(v[i], v[j])) } else { 0.0 };
            let fbond = kelvin_voigt_force(&c, r, del_dot_dv);
            finite &= (fbond * r).is_finite() & spring_energy(&c, r).is_finite();
            if newton || i < nlocal {
                for k in 0..3 {
                    f[i][k] += del[k] * fbond;
                }
            }
            if newton || j < nlocal {
                for k in 0..3 {
                    f[j][k] -= del[k] * fbond;
                }
            }
            let ebond = if T::ENERGY { spring_energy(&c, r) } else { 0.0 };
            tally.bond(i, j, ebond, fbond, del);
        }
        if finite {
            return Ok(());
        }
        Err(self.overflow_fault(atoms, bonds, DASHPOT))
    }

    /// The error for the first bond whose force or energy is not finite.
    fn overflow_fault(&self, atoms: &BondAtoms, bonds: &[[i32; 3]], dashpot: bool) -> UserError {
        let id = |i: usize| atoms.tag.get(i).map_or(format!("local atom {i}"), |t| format!("atom {t}"));
        for &[i1, i2, t] in bonds {
            let (i, j) = (i1 as usize, i2 as usize);
            let Some(c) = self.coefficients(t as usize) else { continue };
            let del = sub(atoms.x[i], atoms.x[j]);
            let r = dot(del, del).sqrt();
            let dv = if dashpot { dot(del, sub(atoms.v[i], atoms.v[j])) } else { 0.0 };
            let (fbond, e) = (kelvin_voigt_force(&c, r, dv), spring_energy(&c, r));
            if !((fbond * r).is_finite() && e.is_finite()) {
                return UserError(format!(
                    "{STYLE}: the bond of type {t} between {} and {} has a force |F| = {:?} and energy {:?} beyond \
                     double precision (r = {r:?}, K = {:?}, r0 = {:?}, b = {:?}); the run cannot continue",
                    id(i),
                    id(j),
                    (fbond * r).abs(),
                    e,
                    c.k,
                    c.r0,
                    c.b
                ));
            }
        }
        UserError(format!("{STYLE}: lammps-dmp internal error: a bond overflowed that no bond overflows"))
    }

    /// LAMMPS' `Bond::single`: the spring energy and `fbond` of a bond of type `t` at distance
    /// √rsq. `motion` is (Δx, Δv) of the two atoms when the caller names atoms (`compute
    /// bond/local`); the dashpot acts only if that Δx is the separation asked about, because
    /// `bond_write` calls single() with atom types where atoms would be.
    pub fn single(&self, t: usize, rsq: f64, motion: Option<([f64; 3], [f64; 3])>) -> Result<(f64, f64)> {
        let c = self.coefficients(t).ok_or_else(|| UserError(format!("{STYLE}: bond type {t} is not set")))?;
        let r = rsq.sqrt();
        let del_dot_dv = match motion {
            Some((del, dv)) if (dot(del, del) - rsq).abs() <= 1e-10 * rsq => dot(del, dv),
            _ => 0.0,
        };
        Ok((spring_energy(&c, r), kelvin_voigt_force(&c, r, del_dot_dv)))
    }
}

#[cfg(test)]
mod tests;
