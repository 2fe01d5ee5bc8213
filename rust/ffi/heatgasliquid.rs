//! `pair_style sph/heatgasliquid` and `compute sph/heatgasliquid/t/atom`.

use std::ffi::{c_char, c_int};

use super::boundary::{count, guard, slice, slice_mut, try_mut, try_ref, warning_outcome, words, DmpError};
use super::handles::{create, handle, object, release};
use super::views::{cutsq_of, particles, raw_list, DmpAtoms, DmpNeighList};
use crate::args::UserError;
use crate::sph::heatgasliquid::HeatGasLiquid;

/// A `pair_style sph/heatgasliquid` instance, owned by its C++ `Pair`.
pub struct DmpHeatGasLiquid(HeatGasLiquid);
handle!(DmpHeatGasLiquid, HeatGasLiquid, "pair style");

#[no_mangle]
pub extern "C" fn dmp_heatgasliquid_new() -> *mut DmpHeatGasLiquid {
    create(|| Ok(DmpHeatGasLiquid(HeatGasLiquid::new())))
}

/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi/mod.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_heatgasliquid_free(p: *mut DmpHeatGasLiquid) {
    unsafe { release(p) }
}

/// `pair_style sph/heatgasliquid args...`; `ntypes` 0 when no simulation box exists yet.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi/mod.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_heatgasliquid_settings(
    p: *mut DmpHeatGasLiquid,
    ntypes: c_int,
    narg: c_int,
    arg: *const *const c_char,
    err: *mut DmpError,
) -> bool {
    unsafe { guard(err, || object(p)?.settings(&words(narg, arg)?, count(ntypes))) }
}

/// `pair_coeff I J h`; `setflag`: LAMMPS' (ntypes+1)² block, marked for the pairs this line sets.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi/mod.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_heatgasliquid_coeff(
    p: *mut DmpHeatGasLiquid,
    ntypes: c_int,
    narg: c_int,
    arg: *const *const c_char,
    setflag: *mut c_int,
    err: *mut DmpError,
) -> bool {
    unsafe {
        guard(err, || {
            let n = count(ntypes);
            let flags = slice_mut(setflag, (n + 1) * (n + 1));
            object(p)?.coeff(n, &words(narg, arg)?, flags)
        })
    }
}

/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi/mod.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_heatgasliquid_init(p: *mut DmpHeatGasLiquid, err: *mut DmpError) -> bool {
    unsafe { guard(err, || object(p)?.init()) }
}

/// The cutoff of types `i`, `j` into `cut`.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi/mod.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_heatgasliquid_init_one(
    p: *mut DmpHeatGasLiquid,
    i: c_int,
    j: c_int,
    cut: *mut f64,
    err: *mut DmpError,
) -> bool {
    unsafe {
        guard(err, || {
            let out = try_mut(cut, "cut")?;
            *out = object(p)?.init_one(count(i), count(j))?;
            Ok(())
        })
    }
}

/// The smallest density of this rank's owned atoms of each type the style acts on, into
/// `rho_min` (ntypes + 1 entries, +inf where there are none), for the caller's MPI_MIN.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi/mod.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_heatgasliquid_rho_min(
    p: *mut DmpHeatGasLiquid,
    atoms: *const DmpAtoms,
    rho_min: *mut f64,
    err: *mut DmpError,
) -> bool {
    unsafe {
        guard(err, || {
            let hgl = object(p)?;
            let a = try_ref(atoms, "atoms")?;
            let out = slice_mut(rho_min, count(a.ntypes) + 1);
            hgl.local_rho_min(&particles(a), out);
            Ok(())
        })
    }
}

/// The time-step check at setup: 1 and a message in `warning` when `dt` exceeds the
/// explicit-diffusion estimate (from the global per-type `rho_min` and the per-type `mass`,
/// ntypes + 1 entries each), 0 when it does not, -1 and `err` on failure.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi/mod.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_heatgasliquid_dt_check(
    p: *mut DmpHeatGasLiquid,
    ntypes: c_int,
    rho_min: *const f64,
    mass: *const f64,
    dt: f64,
    dimension: c_int,
    warning: *mut DmpError,
    err: *mut DmpError,
) -> c_int {
    unsafe {
        warning_outcome(err, warning, || {
            let hgl = object(p)?;
            let n1 = count(ntypes) + 1;
            Ok(hgl.dt_warning(slice(rho_min, n1), slice(mass, n1), dt, dimension == 3))
        })
    }
}

/// One evaluation: adds the heat exchange to `desph`; `cutsq` the style's (ntypes+1)² squared
/// cutoffs as LAMMPS set them, `dimension` 2 or 3, `newton` LAMMPS' newton_pair.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi/mod.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_heatgasliquid_compute(
    p: *mut DmpHeatGasLiquid,
    atoms: *const DmpAtoms,
    list: *const DmpNeighList,
    cutsq: *const f64,
    dimension: c_int,
    newton: c_int,
    err: *mut DmpError,
) -> bool {
    unsafe {
        guard(err, || {
            let hgl = object(p)?;
            let (a, l) = (try_ref(atoms, "atoms")?, try_ref(list, "neighbour list")?);
            let nall = count(a.nall);
            let parts = particles(a);
            let desph = slice_mut(a.desph, nall);
            let cutsq = cutsq_of(cutsq, a.ntypes);
            hgl.compute(&parts, desph, &raw_list(l, nall)?, cutsq, dimension == 3, newton != 0)
        })
    }
}

/// `compute sph/heatgasliquid/t/atom`: the temperature each of the `nlocal` owned atoms has by
/// the law of its phase in the `sph/heatgasliquid` instance `p`, written to `out` (nlocal
/// entries); 0 outside the group `groupbit` and for types in neither phase. `mass`: per-type
/// masses, ntypes + 1 entries.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi/mod.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_compute_heatgasliquid_t_atom(
    p: *mut DmpHeatGasLiquid,
    nlocal: c_int,
    mask: *const c_int,
    groupbit: c_int,
    type_: *const c_int,
    esph: *const f64,
    mass: *const f64,
    ntypes: c_int,
    out: *mut f64,
    err: *mut DmpError,
) -> bool {
    unsafe {
        guard(err, || {
            let hgl = object(p)?;
            let n = count(nlocal);
            let esph = slice(esph, n);
            if n > 0 && esph.is_empty() {
                return Err(UserError("lammps-dmp: the atom style lacks the SPH per-atom arrays".into()));
            }
            let mass = slice(mass, count(ntypes) + 1);
            hgl.atom_temperatures(slice(mask, n), groupbit, slice(type_, n), esph, mass, slice_mut(out, n))
        })
    }
}
