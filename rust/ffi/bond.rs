//! `bond_style kv`, the Kelvin–Voigt bond.

use std::ffi::{c_char, c_int};

use super::boundary::{
    count, entry, guard, slice, slice_mut, try_mut, try_ref, vec3, vec3_mut, warning_outcome, words, DmpError,
};
use super::handles::{create, handle, object, release};
use crate::args::UserError;
use crate::bond::kv::{KelvinVoigt, KvCoeff};
use crate::bond::{BondAtoms, EvTally, NoTally};

/// Per-atom arrays of local + ghost atoms for a bond style (`nall` entries of 3: LAMMPS'
/// `x[0]`, `v[0]`, `f[0]` blocks). `v` may be null when no bond type has a dashpot.
#[repr(C)]
pub struct DmpBondAtoms {
    pub nlocal: c_int,
    pub nall: c_int,
    pub x: *const f64,
    pub v: *const f64,
    pub f: *mut f64,
    /// atom IDs (nall entries; may be null: messages then give local indices)
    pub tag: *const c_int,
}

/// Where to tally (LAMMPS' `Bond::energy`, `virial`, `eatom`, `vatom`); null members are not
/// requested.
#[repr(C)]
pub struct DmpBondTally {
    pub energy: *mut f64,
    /// 6 components
    pub virial: *mut f64,
    /// nall entries
    pub eatom: *mut f64,
    /// nall × 6
    pub vatom: *mut f64,
}

/// A `bond_style kv` instance, owned by its C++ `Bond`.
pub struct DmpBondKV(KelvinVoigt);
handle!(DmpBondKV, KelvinVoigt, "bond style");

#[no_mangle]
pub extern "C" fn dmp_bond_kv_new() -> *mut DmpBondKV {
    create(|| Ok(DmpBondKV(KelvinVoigt::new())))
}

/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi/mod.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_bond_kv_free(p: *mut DmpBondKV) {
    unsafe { release(p) }
}

/// `bond_coeff N K r0 b`; `setflag`: LAMMPS' nbondtypes + 1 flags, marked for the types set.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi/mod.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_bond_kv_coeff(
    p: *mut DmpBondKV,
    nbondtypes: c_int,
    narg: c_int,
    arg: *const *const c_char,
    setflag: *mut c_int,
    err: *mut DmpError,
) -> bool {
    unsafe {
        guard(err, || {
            let n = count(nbondtypes);
            object(p)?.coeff(n, &words(narg, arg)?, slice_mut(setflag, n + 1))
        })
    }
}

/// Checks at `init_style`; `ghost_velocity` is LAMMPS' `comm->ghost_velocity`.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi/mod.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_bond_kv_init(p: *mut DmpBondKV, ghost_velocity: c_int, err: *mut DmpError) -> bool {
    unsafe { guard(err, || object(p)?.init(ghost_velocity != 0)) }
}

/// The time-step check at `run`: 1 and a message in `warning` when `dt` exceeds the spring's or
/// the dashpot's stability limit; `mass_min` (nbondtypes + 1 entries) the smallest mass of an
/// atom with a bond of each type over all ranks (+inf for none); 0 when within, -1 on failure.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi/mod.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_bond_kv_dt_check(
    p: *mut DmpBondKV,
    nbondtypes: c_int,
    mass_min: *const f64,
    dt: f64,
    warning: *mut DmpError,
    err: *mut DmpError,
) -> c_int {
    unsafe {
        warning_outcome(err, warning, || {
            let kv = object(p)?;
            Ok(kv.dt_check(slice(mass_min, count(nbondtypes) + 1), dt))
        })
    }
}

/// The coefficients of bond type `btype` into `k`, `r0`, `b` (false, outputs untouched, if it
/// is not set or a pointer is null).
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi/mod.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_bond_kv_coefficients(
    p: *mut DmpBondKV,
    btype: c_int,
    k: *mut f64,
    r0: *mut f64,
    b: *mut f64,
) -> bool {
    unsafe {
        entry(std::ptr::null_mut(), || {
            let (k, r0, b) = (try_mut(k, "k")?, try_mut(r0, "r0")?, try_mut(b, "b")?);
            Ok(match object(p)?.coefficients(count(btype)) {
                Some(c) => {
                    (*k, *r0, *b) = (c.k, c.r0, c.b);
                    true
                }
                None => false,
            })
        })
    }
}

/// Set bond types 1..=n from arrays of n entries each (`read_restart`).
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi/mod.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_bond_kv_restore(
    p: *mut DmpBondKV,
    n: c_int,
    k: *const f64,
    r0: *const f64,
    b: *const f64,
    err: *mut DmpError,
) -> bool {
    unsafe {
        guard(err, || {
            let n = count(n);
            let (k, r0, b) = (slice(k, n), slice(r0, n), slice(b, n));
            if k.len() < n || r0.len() < n || b.len() < n {
                return Err(UserError("lammps-dmp: bond_style kv restart arrays missing".into()));
            }
            let c: Vec<KvCoeff> = (0..n).map(|t| KvCoeff { k: k[t], r0: r0[t], b: b[t] }).collect();
            object(p)?.set_all(&c)
        })
    }
}

/// One force evaluation over LAMMPS' bond list (`nbondlist` triples i1, i2, type at
/// `bondlist`, i.e. `neighbor->bondlist[0]`); `newton` is LAMMPS' newton_bond.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi/mod.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_bond_kv_compute(
    p: *mut DmpBondKV,
    atoms: *const DmpBondAtoms,
    nbondlist: c_int,
    bondlist: *const c_int,
    newton: c_int,
    tally: *const DmpBondTally,
    err: *mut DmpError,
) -> bool {
    unsafe {
        guard(err, || {
            let kv = object(p)?;
            let (a, t) = (try_ref(atoms, "bond atoms")?, try_ref(tally, "bond tally")?);
            let nall = count(a.nall);
            let view = BondAtoms { nlocal: count(a.nlocal), x: vec3(a.x, nall), v: vec3(a.v, nall), tag: slice(a.tag, nall) };
            let f = vec3_mut(a.f, nall);
            let bonds = slice(bondlist as *const [c_int; 3], count(nbondlist));
            let newton = newton != 0;
            if t.energy.is_null() && t.virial.is_null() && t.eatom.is_null() && t.vatom.is_null() {
                return kv.compute(&view, f, bonds, newton, &mut NoTally);
            }
            let mut ev = EvTally {
                nlocal: view.nlocal,
                newton,
                energy: t.energy.as_mut(),
                virial: (t.virial as *mut [f64; 6]).as_mut(),
                eatom: (!t.eatom.is_null()).then(|| slice_mut(t.eatom, nall)),
                vatom: (!t.vatom.is_null()).then(|| slice_mut(t.vatom as *mut [f64; 6], nall)),
            };
            kv.compute(&view, f, bonds, newton, &mut ev)
        })
    }
}

/// LAMMPS' `Bond::single` for bond type `btype` at squared distance `rsq`: the spring energy
/// and `fforce` (force on atom 1 = fforce·Δx). `del` and `dv` (3 doubles each, Δx and Δv of
/// the two atoms) may be null when no atoms are known; the dashpot then does not act.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi/mod.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_bond_kv_single(
    p: *mut DmpBondKV,
    btype: c_int,
    rsq: f64,
    del: *const f64,
    dv: *const f64,
    energy: *mut f64,
    fforce: *mut f64,
    err: *mut DmpError,
) -> bool {
    unsafe {
        guard(err, || {
            let kv = object(p)?;
            let (energy, fforce) = (try_mut(energy, "energy")?, try_mut(fforce, "fforce")?);
            let (d, w) = (slice(del, 3), slice(dv, 3));
            let motion = (d.len() == 3 && w.len() == 3).then(|| ([d[0], d[1], d[2]], [w[0], w[1], w[2]]));
            (*energy, *fforce) = kv.single(count(btype), rsq, motion)?;
            Ok(())
        })
    }
}
