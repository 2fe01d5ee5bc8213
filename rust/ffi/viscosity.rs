//! The `viscosity` command and `compute sph/viscosity/atom`.

use std::ffi::{c_char, c_int, CStr};

use super::boundary::{count, entry, guard, slice, slice_mut, words, DmpError};
use super::handles::{create, handle, object, release};
use crate::args::UserError;
use crate::sph::viscosity::{self, ViscosityRules};

/// The `viscosity` commands of one LAMMPS instance, owned by the shim's per-instance table.
pub struct DmpViscosity(pub(super) ViscosityRules);
handle!(DmpViscosity, ViscosityRules, "viscosity");

#[no_mangle]
pub extern "C" fn dmp_viscosity_new() -> *mut DmpViscosity {
    create(|| Ok(DmpViscosity(ViscosityRules::new())))
}

/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi/mod.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_viscosity_free(v: *mut DmpViscosity) {
    unsafe { release(v) }
}

/// `viscosity args...`; `ntypes` 0 when no simulation box exists yet.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi/mod.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_viscosity_command(
    v: *mut DmpViscosity,
    ntypes: c_int,
    narg: c_int,
    arg: *const *const c_char,
    err: *mut DmpError,
) -> bool {
    unsafe {
        guard(err, || {
            let rules = object(v)?;
            rules.command(count(ntypes), &words(narg, arg)?)
        })
    }
}

/// The commands behind the laws as text (one per line) into `buf` (`cap` bytes, NUL-terminated
/// when it fits); returns the text's length without the NUL (write nothing if `cap` is too
/// small; 0 for a null `v`, -1 on failure).
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi/mod.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_viscosity_text(v: *const DmpViscosity, buf: *mut c_char, cap: c_int) -> c_int {
    unsafe {
        entry(std::ptr::null_mut(), || {
            let Some(rules) = v.as_ref() else { return Ok(0) };
            let text = rules.0.to_text();
            let out = slice_mut(buf, count(cap));
            if out.len() > text.len() {
                for (d, s) in out.iter_mut().zip(text.as_bytes()) {
                    *d = *s as c_char;
                }
                out[text.len()] = 0;
            }
            Ok(text.len() as c_int)
        })
    }
}

/// Replace the laws with those of `text` (from [`dmp_viscosity_text`], read from a restart file).
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi/mod.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_viscosity_restore(
    v: *mut DmpViscosity,
    ntypes: c_int,
    text: *const c_char,
    err: *mut DmpError,
) -> bool {
    unsafe {
        guard(err, || {
            let rules = object(v)?;
            if text.is_null() {
                return Err(UserError("lammps-dmp: no viscosity restart text".into()));
            }
            let t = CStr::from_ptr(text).to_str().map_err(|_| UserError("viscosity: restart text is not UTF-8".into()))?;
            *rules = ViscosityRules::from_text(count(ntypes), t)?;
            Ok(())
        })
    }
}

/// `compute sph/viscosity/atom`: μ of the `nlocal` owned atoms into `out`, 0 outside the group
/// `groupbit` or where no law applies (`v` null: no `viscosity` command was given).
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi/mod.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_viscosity_atom(
    v: *const DmpViscosity,
    ntypes: c_int,
    nlocal: c_int,
    mask: *const c_int,
    groupbit: c_int,
    type_: *const c_int,
    esph: *const f64,
    cv: *const f64,
    tag: *const c_int,
    out: *mut f64,
    err: *mut DmpError,
) -> bool {
    unsafe {
        guard(err, || {
            let n = count(nlocal);
            let out = slice_mut(out, n);
            let Some(rules) = v.as_ref() else {
                out.iter_mut().for_each(|o| *o = 0.0);
                return Ok(());
            };
            let per_type = rules.0.resolve(count(ntypes))?;
            let (esph, cv) = (slice(esph, n), slice(cv, n));
            if n > 0 && (esph.is_empty() || cv.is_empty()) {
                return Err(UserError(
                    "compute sph/viscosity/atom: the atom style lacks esph and cv (use atom_style sph)".into(),
                ));
            }
            viscosity::viscosity_atom(&per_type, slice(mask, n), groupbit, slice(type_, n), esph, cv, slice(tag, n), out)
        })
    }
}
