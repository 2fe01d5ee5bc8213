//! Entry points into LAMMPS (implemented by the shim; exported from here because a cdylib
//! exports only Rust's symbols). They only forward, and are "C-unwind": see the module's doc.

use std::ffi::{c_int, c_void};

extern "C-unwind" {
    fn dmp_shim_plugin_init(lmp: *mut c_void, handle: *mut c_void, regfunc: *mut c_void);
    fn dmp_shim_input_file(input: *mut c_void);
    fn dmp_shim_lammps_create(lmp: *mut c_void);
    fn dmp_shim_atom_constructed(atom: *mut c_void, lmp: *mut c_void, complete: c_int);
    fn dmp_shim_register(lmp: *mut c_void) -> c_int;
    fn dmp_shim_errors_to_stderr(lmp: *mut c_void) -> c_int;
}

/// For a LAMMPS instance created without a screen (`-screen none`): give it one that passes
/// `ERROR` lines to stderr and drops the rest, so that an error that ends the process is seen.
/// 1 if installed, 0 if the instance has a screen, -1 on failure.
///
/// # Safety
/// `lmp` is null or a live `LAMMPS *`.
#[no_mangle]
pub unsafe extern "C-unwind" fn dmp_errors_to_stderr(lmp: *mut c_void) -> c_int {
    if lmp.is_null() {
        return -1;
    }
    unsafe { dmp_shim_errors_to_stderr(lmp) }
}

/// The LAMMPS plugin entry point (`plugin load`).
///
/// # Safety
/// LAMMPS' plugin loader passes its `LAMMPS *`, the dlopen handle and its regfunc.
#[no_mangle]
pub unsafe extern "C-unwind" fn lammpsplugin_init(lmp: *mut c_void, handle: *mut c_void, regfunc: *mut c_void) {
    if lmp.is_null() || regfunc.is_null() {
        return;
    }
    unsafe { dmp_shim_plugin_init(lmp, handle, regfunc) }
}

/// Interposes `LAMMPS_NS::Input::file()` when preloaded into the stock `lmp` (bin/lmp-dmp):
/// registers every style of the package, then runs the real input loop.
///
/// # Safety
/// Called by lmp's main() as `Input::file()` on a valid `Input *`.
#[export_name = "_ZN9LAMMPS_NS5Input4fileEv"]
pub unsafe extern "C-unwind" fn dmp_input_file_interposer(input: *mut c_void) {
    unsafe { dmp_shim_input_file(input) }
}

/// Interposes `LAMMPS_NS::LAMMPS::create()` when preloaded: LAMMPS calls it when an instance
/// is constructed and again at `clear`, which rebuilds the style registries; registering after
/// it keeps the styles available across `clear`.
///
/// # Safety
/// Called by LAMMPS as `LAMMPS::create()` on a valid `LAMMPS *`.
#[export_name = "_ZN9LAMMPS_NS6LAMMPS6createEv"]
pub unsafe extern "C-unwind" fn dmp_lammps_create_interposer(lmp: *mut c_void) {
    unsafe { dmp_shim_lammps_create(lmp) }
}

/// Interpose the two constructors of `LAMMPS_NS::Atom` (complete object and base object,
/// `Atom::Atom(LAMMPS*)`) when preloaded: `replicate` builds a new Atom whose registry of atom
/// styles must hold `sph` and `meso` before it re-creates the deck's atom style in it.
///
/// # Safety
/// Called by LAMMPS as the constructor of the Atom at `atom`, for instance `lmp`.
#[export_name = "_ZN9LAMMPS_NS4AtomC1EPNS_6LAMMPSE"]
pub unsafe extern "C-unwind" fn dmp_atom_complete_ctor_interposer(atom: *mut c_void, lmp: *mut c_void) {
    unsafe { dmp_shim_atom_constructed(atom, lmp, 1) }
}

/// # Safety
/// As [`dmp_atom_complete_ctor_interposer`], the base-object constructor.
#[export_name = "_ZN9LAMMPS_NS4AtomC2EPNS_6LAMMPSE"]
pub unsafe extern "C-unwind" fn dmp_atom_base_ctor_interposer(atom: *mut c_void, lmp: *mut c_void) {
    unsafe { dmp_shim_atom_constructed(atom, lmp, 0) }
}

/// Make every style of the package available in a LAMMPS instance (a `LAMMPS*`, e.g. the
/// `lmp` handle of Python's `lammps.lammps()`). Returns the number of styles registered, -1
/// for a null `lmp`.
///
/// # Safety
/// `lmp` is null or a live `LAMMPS *`.
#[no_mangle]
pub unsafe extern "C-unwind" fn dmp_register(lmp: *mut c_void) -> c_int {
    if lmp.is_null() {
        return -1;
    }
    unsafe { dmp_shim_register(lmp) }
}
