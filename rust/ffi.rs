//! The C ABI of lammps-dmp: every `extern "C"` entry and all `unsafe` of the crate.
//!
//! The C++ shim (cpp-shim/) calls these once per compute/coeff/pack call with raw views of
//! LAMMPS' arrays. Each entry turns pointers into slices (a length of 0 is an empty slice
//! whatever the pointer: a rank with no atoms is normal), runs the safe core under
//! `catch_unwind` so that a panic never crosses into C++, and reports failure as `false`
//! plus a message in a `DmpError`, which the shim passes to LAMMPS' `error->all/one`.
//! Outputs are written only on success.

use std::ffi::{c_char, c_int, c_void, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

use crate::args::UserError;
use crate::bond::kv::{KelvinVoigt, KvCoeff};
use crate::bond::{BondAtoms, EvTally, NoTally};
use crate::integrate::{self, AtomQuantity, FinalFault, Runaway, SphAtoms, Step};
use crate::sph::heatgasliquid::HeatGasLiquid;
use crate::sph::pair::{PairKind, SphPair, VirialRequest};
use crate::sph::viscosity::{self, ViscosityRules};
use crate::sph::{NeighborList, Particles, Rates};

/// A message for LAMMPS' `ERROR:` line, NUL-terminated.
#[repr(C)]
pub struct DmpError {
    pub text: [c_char; 1024],
}

/// Per-atom arrays of local + ghost atoms (`nall` = nlocal + nghost entries; vectors of 3
/// are LAMMPS' contiguous `x[0]` blocks). Pointers a style does not read may be null.
#[repr(C)]
pub struct DmpAtoms {
    pub nlocal: c_int,
    pub nall: c_int,
    pub x: *const f64,
    pub vest: *const f64,
    pub f: *mut f64,
    pub rho: *mut f64,
    pub drho: *mut f64,
    pub esph: *const f64,
    pub desph: *mut f64,
    pub cv: *const f64,
    pub type_: *const c_int,
    pub tag: *const c_int,
    /// per-type masses, ntypes + 1 entries
    pub mass: *const f64,
    pub ntypes: c_int,
}

/// A LAMMPS neighbour list (`inum`, `ilist`, `numneigh`, `firstneigh`).
#[repr(C)]
pub struct DmpNeighList {
    pub inum: c_int,
    pub ilist: *const c_int,
    pub numneigh: *const c_int,
    pub firstneigh: *const *const c_int,
}

/// Where to tally the virial; null members are not requested.
#[repr(C)]
pub struct DmpVirial {
    /// 6 components
    pub global: *mut f64,
    /// nall × 6
    pub per_atom: *mut f64,
}

/// Per-atom arrays of the owned atoms for the integrators. `rmass` null: per-type masses.
#[repr(C)]
pub struct DmpIntegrate {
    pub nlocal: c_int,
    pub groupbit: c_int,
    pub mask: *const c_int,
    pub x: *mut f64,
    pub v: *mut f64,
    pub f: *const f64,
    pub vest: *mut f64,
    pub rho: *mut f64,
    pub drho: *const f64,
    pub esph: *mut f64,
    pub desph: *const f64,
    pub type_: *const c_int,
    pub mass: *const f64,
    pub ntypes: c_int,
    pub rmass: *const f64,
    pub dtf: f64,
    pub dtv: f64,
    pub dth: f64,
    /// atom IDs of the owned atoms (may be null: errors then name the local index)
    pub tag: *const c_int,
    /// the current time step, for error messages
    pub ntimestep: i64,
    /// fix sph's final half step fails for an atom whose new velocity would carry it farther
    /// than this in one step (LAMMPS' neighbour cutoff, pair cutoff + skin); 0: no limit
    pub max_move: f64,
}

/// An SPH pair style instance, owned by its C++ `Pair`.
pub struct DmpPair(SphPair);

// ---------------------------------------------------------------------------------------
// boundary helpers

fn write_error(err: *mut DmpError, msg: &str) {
    if err.is_null() {
        return;
    }
    // SAFETY: the caller passes a valid DmpError.
    let buf = unsafe { &mut (*err).text };
    let bytes = msg.as_bytes();
    let n = bytes.len().min(buf.len() - 1);
    for (d, s) in buf.iter_mut().zip(&bytes[..n]) {
        *d = *s as c_char;
    }
    buf[n] = 0;
}

fn panic_text(p: Box<dyn std::any::Any + Send>) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".into()
    }
}

/// Run `f`, turning an error or a panic into `false` and a message.
fn guard(err: *mut DmpError, f: impl FnOnce() -> Result<(), UserError>) -> bool {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(())) => true,
        Ok(Err(e)) => {
            write_error(err, &e.0);
            false
        }
        Err(p) => {
            write_error(err, &format!("lammps-dmp internal error (Rust panic): {}", panic_text(p)));
            false
        }
    }
}

/// The outcome of a check that may warn, as the shim reads it: 1 and the text in `warning`
/// when `check` gave a warning, 0 when it gave none, -1 and `err` when it failed.
fn warning_outcome(
    err: *mut DmpError,
    warning: *mut DmpError,
    check: impl FnOnce() -> Result<Option<String>, UserError>,
) -> c_int {
    let mut warned = false;
    let ok = guard(err, || {
        if let Some(msg) = check()? {
            write_error(warning, &msg);
            warned = true;
        }
        Ok(())
    });
    if !ok {
        -1
    } else {
        warned as c_int
    }
}

/// A slice over `n` elements at `p`; empty when `n` is 0 or `p` is null.
fn slice<'a, T>(p: *const T, n: usize) -> &'a [T] {
    if n == 0 || p.is_null() {
        &[]
    } else {
        // SAFETY: the shim passes arrays of at least n elements that outlive the call.
        unsafe { std::slice::from_raw_parts(p, n) }
    }
}

fn slice_mut<'a, T>(p: *mut T, n: usize) -> &'a mut [T] {
    if n == 0 || p.is_null() {
        &mut []
    } else {
        // SAFETY: as `slice`, and the arrays are not aliased by other slices of the call.
        unsafe { std::slice::from_raw_parts_mut(p, n) }
    }
}

fn vec3<'a>(p: *const f64, n: usize) -> &'a [[f64; 3]] {
    slice(p as *const [f64; 3], n)
}

fn vec3_mut<'a>(p: *mut f64, n: usize) -> &'a mut [[f64; 3]] {
    slice_mut(p as *mut [f64; 3], n)
}

fn words<'a>(narg: c_int, arg: *const *const c_char) -> Result<Vec<&'a str>, UserError> {
    slice(arg, narg.max(0) as usize)
        .iter()
        .map(|&p| {
            if p.is_null() {
                return Err(UserError("lammps-dmp: null argument".into()));
            }
            // SAFETY: LAMMPS passes NUL-terminated argument strings.
            unsafe { CStr::from_ptr(p) }.to_str().map_err(|_| UserError("lammps-dmp: argument is not valid UTF-8".into()))
        })
        .collect()
}

struct RawList<'a> {
    ilist: &'a [c_int],
    numneigh: *const c_int,
    firstneigh: *const *const c_int,
    nall: usize,
}

impl NeighborList for RawList<'_> {
    fn len(&self) -> usize {
        self.ilist.len()
    }
    fn atom(&self, ii: usize) -> usize {
        let i = self.ilist[ii] as usize;
        assert!(i < self.nall, "neighbour list atom {i} beyond nall {}", self.nall);
        i
    }
    fn neighbors(&self, i: usize) -> &[i32] {
        // SAFETY: numneigh/firstneigh are indexed by the atoms of ilist, checked < nall.
        unsafe {
            let n = *self.numneigh.add(i);
            slice(*self.firstneigh.add(i), n.max(0) as usize)
        }
    }
}

fn raw_list<'a>(l: &'a DmpNeighList, nall: usize) -> RawList<'a> {
    let ilist = slice(l.ilist, l.inum.max(0) as usize);
    RawList { ilist, numneigh: l.numneigh, firstneigh: l.firstneigh, nall }
}

fn particles<'a>(a: &'a DmpAtoms) -> Particles<'a> {
    let nall = a.nall.max(0) as usize;
    Particles {
        nlocal: a.nlocal.max(0) as usize,
        x: vec3(a.x, nall),
        v: vec3(a.vest, nall),
        rho: slice(a.rho, nall),
        esph: slice(a.esph, nall),
        cv: slice(a.cv, nall),
        typ: slice(a.type_, nall),
        tag: slice(a.tag, nall),
        mass: slice(a.mass, a.ntypes.max(0) as usize + 1),
    }
}

/// A style object for the C++ object that owns it (an opaque handle in C).
fn new_handle<T>(object: T) -> *mut T {
    Box::into_raw(Box::new(object))
}

/// The object behind a handle from [`new_handle`]; `what` names it in the error for null.
fn handle<'a, T>(p: *mut T, what: &str) -> Result<&'a mut T, UserError> {
    if p.is_null() {
        return Err(UserError(format!("lammps-dmp: {what} used before it was created")));
    }
    // SAFETY: p came from new_handle and is owned, and used one call at a time, by one C++ object.
    Ok(unsafe { &mut *p })
}

/// Free a handle from [`new_handle`] (null is a no-op).
fn free_handle<T>(p: *mut T) {
    if !p.is_null() {
        // SAFETY: p came from new_handle and is freed once, by its owner.
        drop(unsafe { Box::from_raw(p) });
    }
}

fn pair_ref<'a>(p: *mut DmpPair) -> Result<&'a mut SphPair, UserError> {
    handle(p, "pair style").map(|h| &mut h.0)
}

// ---------------------------------------------------------------------------------------
// SPH pair styles

/// Create a pair style: kind 0 sph/taitwater, 1 sph/taitwater/morris, 2 sph/idealgas,
/// 3 sph/lj, 4 sph/rhosum, 5 sph/heatconduction, 6 sph/nasgliquid. Null for an unknown kind.
#[no_mangle]
pub extern "C" fn dmp_pair_new(kind: c_int) -> *mut DmpPair {
    let Some(&k) = usize::try_from(kind).ok().and_then(|k| PairKind::ALL.get(k)) else {
        return std::ptr::null_mut();
    };
    new_handle(DmpPair(SphPair::new(k)))
}

#[no_mangle]
pub extern "C" fn dmp_pair_free(p: *mut DmpPair) {
    free_handle(p)
}

#[no_mangle]
pub extern "C" fn dmp_pair_settings(p: *mut DmpPair, narg: c_int, arg: *const *const c_char, err: *mut DmpError) -> bool {
    guard(err, || pair_ref(p)?.settings(&words(narg, arg)?))
}

/// `setflag`: LAMMPS' (ntypes+1)² block, marked for the pairs this line sets.
#[no_mangle]
pub extern "C" fn dmp_pair_coeff(
    p: *mut DmpPair,
    ntypes: c_int,
    narg: c_int,
    arg: *const *const c_char,
    setflag: *mut c_int,
    err: *mut DmpError,
) -> bool {
    guard(err, || {
        let n = ntypes.max(0) as usize;
        let flags = slice_mut(setflag, (n + 1) * (n + 1));
        pair_ref(p)?.coeff(n, &words(narg, arg)?, flags)
    })
}

/// Checks at `init_style`; `viscosity` holds the instance's `viscosity` commands (null: none).
#[no_mangle]
pub extern "C" fn dmp_pair_init(p: *mut DmpPair, viscosity: *const DmpViscosity, err: *mut DmpError) -> bool {
    guard(err, || {
        // SAFETY: null or a live handle from dmp_viscosity_new, not mutated during this call.
        let rules = unsafe { viscosity.as_ref() }.map(|v| &v.0);
        pair_ref(p)?.init(rules)
    })
}

#[no_mangle]
pub extern "C" fn dmp_pair_init_one(p: *mut DmpPair, i: c_int, j: c_int, cut: *mut f64, err: *mut DmpError) -> bool {
    guard(err, || {
        let c = pair_ref(p)?.init_one(i.max(0) as usize, j.max(0) as usize)?;
        // SAFETY: cut points to one double of the caller's.
        unsafe { *cut = c };
        Ok(())
    })
}

/// One force evaluation; `cutsq` the style's (ntypes+1)² squared cutoffs as LAMMPS set them,
/// `dimension` 2 or 3, `newton` LAMMPS' newton_pair.
#[no_mangle]
pub extern "C" fn dmp_pair_compute(
    p: *mut DmpPair,
    atoms: *const DmpAtoms,
    list: *const DmpNeighList,
    cutsq: *const f64,
    dimension: c_int,
    newton: c_int,
    virial: *const DmpVirial,
    err: *mut DmpError,
) -> bool {
    guard(err, || {
        let pair = pair_ref(p)?;
        // SAFETY: the shim passes valid structs for the duration of the call.
        let (a, l) = unsafe { (&*atoms, &*list) };
        let nall = a.nall.max(0) as usize;
        let parts = particles(a);
        let mut out = Rates { f: vec3_mut(a.f, nall), drho: slice_mut(a.drho, nall), desph: slice_mut(a.desph, nall) };
        let mut req = VirialRequest::default();
        if !virial.is_null() {
            // SAFETY: as above.
            let v = unsafe { &*virial };
            if !v.global.is_null() {
                // SAFETY: global points to 6 doubles.
                req.global = Some(unsafe { &mut *(v.global as *mut [f64; 6]) });
            }
            if !v.per_atom.is_null() {
                req.per_atom = Some(slice_mut(v.per_atom as *mut [f64; 6], nall));
            }
        }
        let n1 = a.ntypes.max(0) as usize + 1;
        let cutsq = slice(cutsq, n1 * n1);
        pair.compute(&parts, &mut out, &raw_list(l, nall), cutsq, dimension == 3, newton != 0, req)
    })
}

/// Per type (ntypes + 1 rows of 3 doubles in `out`), over this rank's owned atoms: the largest
/// sound speed the style uses, −(the smallest density), the largest μ/ρ of atoms with a
/// viscosity law; −∞ where there are none. For the caller's MPI_MAX and [`dmp_pair_dt_check`].
#[no_mangle]
pub extern "C" fn dmp_pair_type_stats(p: *mut DmpPair, atoms: *const DmpAtoms, out: *mut f64, err: *mut DmpError) -> bool {
    guard(err, || {
        let pair = pair_ref(p)?;
        // SAFETY: the shim passes a valid struct for the duration of the call.
        let a = unsafe { &*atoms };
        let out = slice_mut(out as *mut [f64; 3], a.ntypes.max(0) as usize + 1);
        pair.local_type_stats(&particles(a), out);
        Ok(())
    })
}

/// The time-step check at `run` from the global per-type `stats` of [`dmp_pair_type_stats`]:
/// 1 and a message in `warning` when `dt` exceeds a limit of the scene (acoustic, viscous or heat
/// diffusion) and that warning was not given before, 0 when not, -1 and `err` on failure.
#[no_mangle]
pub extern "C" fn dmp_pair_dt_check(
    p: *mut DmpPair,
    ntypes: c_int,
    stats: *const f64,
    dt: f64,
    dimension: c_int,
    warning: *mut DmpError,
    err: *mut DmpError,
) -> c_int {
    warning_outcome(err, warning, || {
        let pair = pair_ref(p)?;
        let stats = slice(stats as *const [f64; 3], ntypes.max(0) as usize + 1);
        Ok(pair.dt_check(stats, dt, dimension == 3))
    })
}

/// `sph/rhosum`: 1 if the density of the owned atoms was recomputed, 0 if not, -1 on error.
/// Over a half list; with `newton` the ghosts' rho then hold sums for their owners (reverse
/// communication with [`dmp_unpack_add`]). Atoms with `mask & frozen != 0` (`fix
/// sph/fullstationary` groups) keep their density.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub extern "C" fn dmp_pair_rho_sum(
    p: *mut DmpPair,
    atoms: *const DmpAtoms,
    list: *const DmpNeighList,
    cutsq: *const f64,
    dimension: c_int,
    newton: c_int,
    ntimestep: i64,
    mask: *const c_int,
    frozen: c_int,
    err: *mut DmpError,
) -> c_int {
    let mut did = false;
    let ok = guard(err, || {
        let pair = pair_ref(p)?;
        // SAFETY: the shim passes valid structs for the duration of the call.
        let (a, l) = unsafe { (&*atoms, &*list) };
        let nall = a.nall.max(0) as usize;
        let x = vec3(a.x, nall);
        let typ = slice(a.type_, nall);
        let mass = slice(a.mass, a.ntypes.max(0) as usize + 1);
        let rho = slice_mut(a.rho, nall);
        let n1 = a.ntypes.max(0) as usize + 1;
        let cutsq = slice(cutsq, n1 * n1);
        let keep = if frozen != 0 { Some((slice(mask, nall), frozen)) } else { None };
        let local = (a.nlocal.clamp(0, a.nall.max(0)) as usize, newton != 0);
        did = pair.rho_sum(x, typ, mass, rho, &raw_list(l, nall), cutsq, dimension == 3, local, ntimestep, keep)?;
        Ok(())
    });
    if !ok {
        -1
    } else {
        did as c_int
    }
}

/// Gather `width` values per atom, `src[list[k]*width ..]`, into `buf` (forward communication
/// of a per-atom quantity). Returns the number of doubles packed, -1 on a bad index.
#[no_mangle]
pub extern "C" fn dmp_pack(n: c_int, list: *const c_int, src: *const f64, width: c_int, nall: c_int, buf: *mut f64) -> c_int {
    let w = width.max(0) as usize;
    let idx = slice(list, n.max(0) as usize);
    let src = slice(src, nall.max(0) as usize * w);
    let out = slice_mut(buf, idx.len() * w);
    let ok = catch_unwind(AssertUnwindSafe(|| {
        for (o, &i) in out.chunks_exact_mut(w.max(1)).zip(idx) {
            let i = i as usize * w;
            o.copy_from_slice(&src[i..i + w]);
        }
    }));
    if ok.is_ok() {
        (idx.len() * w) as c_int
    } else {
        -1
    }
}

/// Scatter `buf` into `dst[first*width .. (first+n)*width]`.
#[no_mangle]
pub extern "C" fn dmp_unpack(n: c_int, first: c_int, buf: *const f64, width: c_int, dst: *mut f64) {
    let w = width.max(0) as usize;
    let n = n.max(0) as usize * w;
    let first = first.max(0) as usize * w;
    let src = slice(buf, n);
    if n == 0 || dst.is_null() || src.len() != n {
        return;
    }
    // SAFETY: dst has at least (first + n) * width elements (LAMMPS' ghost range).
    let out = unsafe { std::slice::from_raw_parts_mut(dst.add(first), n) };
    out.copy_from_slice(src);
}

/// Reverse communication of a per-atom quantity: `dst[list[k]*width ..] += buf[k*width ..]`.
/// Returns the number of doubles read, -1 on a bad index (nothing is added past it).
#[no_mangle]
pub extern "C" fn dmp_unpack_add(
    n: c_int,
    list: *const c_int,
    buf: *const f64,
    width: c_int,
    nall: c_int,
    dst: *mut f64,
) -> c_int {
    let w = width.max(0) as usize;
    let idx = slice(list, n.max(0) as usize);
    let src = slice(buf, idx.len() * w);
    let dst = slice_mut(dst, nall.max(0) as usize * w);
    for (s, &i) in src.chunks_exact(w.max(1)).zip(idx) {
        let Some(d) = (i as usize).checked_mul(w).and_then(|k| dst.get_mut(k..k + w)) else {
            return -1;
        };
        for (d, s) in d.iter_mut().zip(s) {
            *d += s;
        }
    }
    (idx.len() * w) as c_int
}

// ---------------------------------------------------------------------------------------
// fix sph, fix sph/stationary, compute sph/*/atom

fn sph_atoms<'a>(a: &'a DmpIntegrate) -> SphAtoms<'a> {
    let n = a.nlocal.max(0) as usize;
    SphAtoms {
        mask: slice(a.mask, n),
        x: vec3_mut(a.x, n),
        v: vec3_mut(a.v, n),
        f: vec3(a.f, n),
        vest: vec3_mut(a.vest, n),
        rho: slice_mut(a.rho, n),
        drho: slice(a.drho, n),
        esph: slice_mut(a.esph, n),
        desph: slice(a.desph, n),
        typ: slice(a.type_, n),
        mass: slice(a.mass, a.ntypes.max(0) as usize + 1),
        rmass: slice(a.rmass, n),
    }
}

/// Integrator stages: 0 setup (v_est = v), 1 initial, 2 final (fix sph);
/// 3 half step of E and ρ (fix sph/stationary, both stages); 8 and 9 check the force and
/// rates after a run's setup force evaluation (8 fix sph, 9 fix sph/stationary). Every
/// stage fails, naming the atom, when a value it reads or writes is NaN or infinite.
#[no_mangle]
pub extern "C" fn dmp_fix_sph(stage: c_int, a: *const DmpIntegrate, err: *mut DmpError) -> bool {
    guard(err, || {
        // SAFETY: the shim passes a valid struct for the duration of the call.
        let a = unsafe { &*a };
        let mut atoms = sph_atoms(a);
        let s = Step { dtf: a.dtf, dtv: a.dtv, dth: a.dth };
        let scan = match stage {
            0 => integrate::sph_setup(&mut atoms, a.groupbit),
            1 => {
                integrate::sph_initial(&mut atoms, a.groupbit, s);
                Ok(())
            }
            2 => {
                let limit = if a.max_move > 0.0 { a.max_move } else { f64::INFINITY };
                return integrate::sph_final(&mut atoms, a.groupbit, s, limit).map_err(|fault| match fault {
                    FinalFault::NonFinite(bad) => non_finite_error(a, stage, bad),
                    FinalFault::Runaway(r) => runaway_error(a, r),
                });
            }
            3 => integrate::stationary_half(&mut atoms, a.groupbit, s),
            8 | 9 => {
                integrate::check_rates(&atoms, a.groupbit, stage == 8).map_err(|bad| non_finite_error(a, stage, bad))?;
                let limit = if stage == 8 && a.max_move > 0.0 { a.max_move } else { f64::INFINITY };
                return match integrate::setup_runaway(&atoms, a.groupbit, s, limit) {
                    Some(r) => Err(runaway_error(a, r)),
                    None => Ok(()),
                };
            }
            _ => return Err(UserError(format!("lammps-dmp: unknown integrator stage {stage}"))),
        };
        scan.map_err(|bad| non_finite_error(a, stage, bad))
    })
}

/// Per-atom quantity of `compute sph/rho/atom` (0), `sph/e/atom` (1), `sph/t/atom` (2).
#[no_mangle]
pub extern "C" fn dmp_compute_sph_atom(
    which: c_int,
    nlocal: c_int,
    mask: *const c_int,
    groupbit: c_int,
    rho: *const f64,
    esph: *const f64,
    cv: *const f64,
    out: *mut f64,
    err: *mut DmpError,
) -> bool {
    guard(err, || {
        let n = nlocal.max(0) as usize;
        let q = match which {
            0 => AtomQuantity::Density,
            1 => AtomQuantity::Energy,
            2 => AtomQuantity::Temperature,
            _ => return Err(UserError(format!("lammps-dmp: unknown per-atom quantity {which}"))),
        };
        let (rho, esph, cv) = (slice(rho, n), slice(esph, n), slice(cv, n));
        let missing = |s: &[f64]| n > 0 && s.is_empty();
        let absent = match q {
            AtomQuantity::Density => missing(rho),
            AtomQuantity::Energy => missing(esph),
            AtomQuantity::Temperature => missing(esph) || missing(cv),
        };
        if absent {
            return Err(UserError("lammps-dmp: the atom style lacks the SPH per-atom arrays".into()));
        }
        integrate::atom_quantity(q, slice(mask, n), groupbit, rho, esph, cv, slice_mut(out, n));
        Ok(())
    })
}

/// `compute sph/nasg/atom`: pressure and NASG temperature of the `nlocal` owned atoms, written
/// to `out` (nlocal × 2, row-major), with the coefficients of the `sph/nasgliquid` instance `p`;
/// 0 outside the group `groupbit`. `mass`: per-type masses, ntypes + 1 entries.
#[no_mangle]
pub extern "C" fn dmp_compute_nasg_atom(
    p: *mut DmpPair,
    nlocal: c_int,
    mask: *const c_int,
    groupbit: c_int,
    type_: *const c_int,
    rho: *const f64,
    esph: *const f64,
    mass: *const f64,
    ntypes: c_int,
    out: *mut f64,
    err: *mut DmpError,
) -> bool {
    guard(err, || {
        let pair = pair_ref(p)?;
        let n = nlocal.max(0) as usize;
        let (rho, esph) = (slice(rho, n), slice(esph, n));
        if n > 0 && (rho.is_empty() || esph.is_empty()) {
            return Err(UserError("lammps-dmp: the atom style lacks the SPH per-atom arrays".into()));
        }
        let mass = slice(mass, ntypes.max(0) as usize + 1);
        let out = slice_mut(out as *mut [f64; 2], n);
        pair.nasg_atom_values(slice(mask, n), groupbit, slice(type_, n), rho, esph, mass, out)
    })
}

// ---------------------------------------------------------------------------------------
// the `viscosity` command and compute sph/viscosity/atom

/// The `viscosity` commands of one LAMMPS instance, owned by the shim's per-instance table.
pub struct DmpViscosity(ViscosityRules);

#[no_mangle]
pub extern "C" fn dmp_viscosity_new() -> *mut DmpViscosity {
    new_handle(DmpViscosity(ViscosityRules::new()))
}

#[no_mangle]
pub extern "C" fn dmp_viscosity_free(v: *mut DmpViscosity) {
    free_handle(v)
}

/// `viscosity args...`; `ntypes` 0 when no simulation box exists yet.
#[no_mangle]
pub extern "C" fn dmp_viscosity_command(
    v: *mut DmpViscosity,
    ntypes: c_int,
    narg: c_int,
    arg: *const *const c_char,
    err: *mut DmpError,
) -> bool {
    guard(err, || {
        let rules = &mut handle(v, "viscosity")?.0;
        rules.command(ntypes.max(0) as usize, &words(narg, arg)?)
    })
}

/// The commands behind the laws as text (one per line) into `buf` (`cap` bytes, NUL-terminated
/// when it fits); returns the text's length without the NUL (write nothing if `cap` is too small).
#[no_mangle]
pub extern "C" fn dmp_viscosity_text(v: *const DmpViscosity, buf: *mut c_char, cap: c_int) -> c_int {
    // SAFETY: null or a live handle from dmp_viscosity_new, not mutated during this call.
    let Some(rules) = (unsafe { v.as_ref() }) else { return 0 };
    let text = rules.0.to_text();
    let out = slice_mut(buf, cap.max(0) as usize);
    if out.len() > text.len() {
        for (d, s) in out.iter_mut().zip(text.as_bytes()) {
            *d = *s as c_char;
        }
        out[text.len()] = 0;
    }
    text.len() as c_int
}

/// Replace the laws with those of `text` (from [`dmp_viscosity_text`], read from a restart file).
#[no_mangle]
pub extern "C" fn dmp_viscosity_restore(v: *mut DmpViscosity, ntypes: c_int, text: *const c_char, err: *mut DmpError) -> bool {
    guard(err, || {
        let rules = &mut handle(v, "viscosity")?.0;
        if text.is_null() {
            return Err(UserError("lammps-dmp: no viscosity restart text".into()));
        }
        // SAFETY: LAMMPS passes the NUL-terminated state it read from the restart file.
        let t = unsafe { CStr::from_ptr(text) }.to_str().map_err(|_| UserError("viscosity: restart text is not UTF-8".into()))?;
        *rules = ViscosityRules::from_text(ntypes.max(0) as usize, t)?;
        Ok(())
    })
}

/// `compute sph/viscosity/atom`: μ of the `nlocal` owned atoms into `out`, 0 outside the group
/// `groupbit` or where no law applies (`v` null: no `viscosity` command was given).
#[no_mangle]
pub extern "C" fn dmp_viscosity_atom(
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
    guard(err, || {
        let n = nlocal.max(0) as usize;
        let out = slice_mut(out, n);
        // SAFETY: null or a live handle from dmp_viscosity_new, not mutated during this call.
        let Some(rules) = (unsafe { v.as_ref() }) else {
            out.iter_mut().for_each(|o| *o = 0.0);
            return Ok(());
        };
        let per_type = rules.0.resolve(ntypes.max(0) as usize)?;
        let (esph, cv) = (slice(esph, n), slice(cv, n));
        if n > 0 && (esph.is_empty() || cv.is_empty()) {
            return Err(UserError("compute sph/viscosity/atom: the atom style lacks esph and cv (use atom_style sph)".into()));
        }
        viscosity::viscosity_atom(&per_type, slice(mask, n), groupbit, slice(type_, n), esph, cv, slice(tag, n), out)
    })
}

// ---------------------------------------------------------------------------------------
// bond_style kv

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

fn bond_kv_ref<'a>(p: *mut DmpBondKV) -> Result<&'a mut KelvinVoigt, UserError> {
    handle(p, "bond style").map(|h| &mut h.0)
}

#[no_mangle]
pub extern "C" fn dmp_bond_kv_new() -> *mut DmpBondKV {
    new_handle(DmpBondKV(KelvinVoigt::new()))
}

#[no_mangle]
pub extern "C" fn dmp_bond_kv_free(p: *mut DmpBondKV) {
    free_handle(p)
}

/// `bond_coeff N K r0 b`; `setflag`: LAMMPS' nbondtypes + 1 flags, marked for the types set.
#[no_mangle]
pub extern "C" fn dmp_bond_kv_coeff(
    p: *mut DmpBondKV,
    nbondtypes: c_int,
    narg: c_int,
    arg: *const *const c_char,
    setflag: *mut c_int,
    err: *mut DmpError,
) -> bool {
    guard(err, || {
        let n = nbondtypes.max(0) as usize;
        bond_kv_ref(p)?.coeff(n, &words(narg, arg)?, slice_mut(setflag, n + 1))
    })
}

/// Checks at `init_style`; `ghost_velocity` is LAMMPS' `comm->ghost_velocity`.
#[no_mangle]
pub extern "C" fn dmp_bond_kv_init(p: *mut DmpBondKV, ghost_velocity: c_int, err: *mut DmpError) -> bool {
    guard(err, || bond_kv_ref(p)?.init(ghost_velocity != 0))
}

/// The time-step check at `run`: 1 and a message in `warning` when `dt` exceeds the spring's or
/// the dashpot's stability limit; `mass_min` (nbondtypes + 1 entries) the smallest mass of an
/// atom with a bond of each type over all ranks (+inf for none); 0 when within, -1 on failure.
#[no_mangle]
pub extern "C" fn dmp_bond_kv_dt_check(
    p: *mut DmpBondKV,
    nbondtypes: c_int,
    mass_min: *const f64,
    dt: f64,
    warning: *mut DmpError,
    err: *mut DmpError,
) -> c_int {
    warning_outcome(err, warning, || {
        let kv = bond_kv_ref(p)?;
        Ok(kv.dt_check(slice(mass_min, nbondtypes.max(0) as usize + 1), dt))
    })
}

/// The coefficients of bond type `btype` (false, outputs untouched, if it is not set).
#[no_mangle]
pub extern "C" fn dmp_bond_kv_coefficients(p: *const DmpBondKV, btype: c_int, k: *mut f64, r0: *mut f64, b: *mut f64) -> bool {
    if p.is_null() || k.is_null() || r0.is_null() || b.is_null() {
        return false;
    }
    // SAFETY: p came from dmp_bond_kv_new; k, r0, b point to one double each.
    unsafe {
        match (*p).0.coefficients(btype.max(0) as usize) {
            Some(c) => {
                (*k, *r0, *b) = (c.k, c.r0, c.b);
                true
            }
            None => false,
        }
    }
}

/// Set bond types 1..=n from arrays of n entries each (`read_restart`).
#[no_mangle]
pub extern "C" fn dmp_bond_kv_restore(
    p: *mut DmpBondKV,
    n: c_int,
    k: *const f64,
    r0: *const f64,
    b: *const f64,
    err: *mut DmpError,
) -> bool {
    guard(err, || {
        let n = n.max(0) as usize;
        let (k, r0, b) = (slice(k, n), slice(r0, n), slice(b, n));
        if k.len() < n || r0.len() < n || b.len() < n {
            return Err(UserError("lammps-dmp: bond_style kv restart arrays missing".into()));
        }
        let c: Vec<KvCoeff> = (0..n).map(|t| KvCoeff { k: k[t], r0: r0[t], b: b[t] }).collect();
        bond_kv_ref(p)?.set_all(&c)
    })
}

/// One force evaluation over LAMMPS' bond list (`nbondlist` triples i1, i2, type at
/// `bondlist`, i.e. `neighbor->bondlist[0]`); `newton` is LAMMPS' newton_bond.
#[no_mangle]
pub extern "C" fn dmp_bond_kv_compute(
    p: *mut DmpBondKV,
    atoms: *const DmpBondAtoms,
    nbondlist: c_int,
    bondlist: *const c_int,
    newton: c_int,
    tally: *const DmpBondTally,
    err: *mut DmpError,
) -> bool {
    guard(err, || {
        let kv = bond_kv_ref(p)?;
        // SAFETY: the shim passes valid structs for the duration of the call.
        let (a, t) = unsafe { (&*atoms, &*tally) };
        let nall = a.nall.max(0) as usize;
        let view =
            BondAtoms { nlocal: a.nlocal.max(0) as usize, x: vec3(a.x, nall), v: vec3(a.v, nall), tag: slice(a.tag, nall) };
        let f = vec3_mut(a.f, nall);
        let bonds = slice(bondlist as *const [c_int; 3], nbondlist.max(0) as usize);
        let newton = newton != 0;
        if t.energy.is_null() && t.virial.is_null() && t.eatom.is_null() && t.vatom.is_null() {
            return kv.compute(&view, f, bonds, newton, &mut NoTally);
        }
        let mut ev = EvTally {
            nlocal: view.nlocal,
            newton,
            // SAFETY: energy points to one double, virial to 6, when not null.
            energy: unsafe { t.energy.as_mut() },
            virial: unsafe { (t.virial as *mut [f64; 6]).as_mut() },
            eatom: (!t.eatom.is_null()).then(|| slice_mut(t.eatom, nall)),
            vatom: (!t.vatom.is_null()).then(|| slice_mut(t.vatom as *mut [f64; 6], nall)),
        };
        kv.compute(&view, f, bonds, newton, &mut ev)
    })
}

/// LAMMPS' `Bond::single` for bond type `btype` at squared distance `rsq`: the spring energy
/// and `fforce` (force on atom 1 = fforce·Δx). `del` and `dv` (3 doubles each, Δx and Δv of
/// the two atoms) may be null when no atoms are known; the dashpot then does not act.
#[no_mangle]
pub extern "C" fn dmp_bond_kv_single(
    p: *mut DmpBondKV,
    btype: c_int,
    rsq: f64,
    del: *const f64,
    dv: *const f64,
    energy: *mut f64,
    fforce: *mut f64,
    err: *mut DmpError,
) -> bool {
    guard(err, || {
        let kv = bond_kv_ref(p)?;
        let (d, w) = (slice(del, 3), slice(dv, 3));
        let motion = (d.len() == 3 && w.len() == 3).then(|| ([d[0], d[1], d[2]], [w[0], w[1], w[2]]));
        let (e, f) = kv.single(btype.max(0) as usize, rsq, motion)?;
        // SAFETY: energy and fforce point to one double each of the caller's.
        unsafe {
            *energy = e;
            *fforce = f;
        }
        Ok(())
    })
}

// ---------------------------------------------------------------------------------------
// pair_style sph/heatgasliquid

/// A `pair_style sph/heatgasliquid` instance, owned by its C++ `Pair`.
pub struct DmpHeatGasLiquid(HeatGasLiquid);

fn heatgasliquid_ref<'a>(p: *mut DmpHeatGasLiquid) -> Result<&'a mut HeatGasLiquid, UserError> {
    handle(p, "pair style").map(|h| &mut h.0)
}

#[no_mangle]
pub extern "C" fn dmp_heatgasliquid_new() -> *mut DmpHeatGasLiquid {
    new_handle(DmpHeatGasLiquid(HeatGasLiquid::new()))
}

#[no_mangle]
pub extern "C" fn dmp_heatgasliquid_free(p: *mut DmpHeatGasLiquid) {
    free_handle(p)
}

/// `pair_style sph/heatgasliquid args...`; `ntypes` 0 when no simulation box exists yet.
#[no_mangle]
pub extern "C" fn dmp_heatgasliquid_settings(
    p: *mut DmpHeatGasLiquid,
    ntypes: c_int,
    narg: c_int,
    arg: *const *const c_char,
    err: *mut DmpError,
) -> bool {
    guard(err, || heatgasliquid_ref(p)?.settings(&words(narg, arg)?, ntypes.max(0) as usize))
}

/// `pair_coeff I J h`; `setflag`: LAMMPS' (ntypes+1)² block, marked for the pairs this line sets.
#[no_mangle]
pub extern "C" fn dmp_heatgasliquid_coeff(
    p: *mut DmpHeatGasLiquid,
    ntypes: c_int,
    narg: c_int,
    arg: *const *const c_char,
    setflag: *mut c_int,
    err: *mut DmpError,
) -> bool {
    guard(err, || {
        let n = ntypes.max(0) as usize;
        let flags = slice_mut(setflag, (n + 1) * (n + 1));
        heatgasliquid_ref(p)?.coeff(n, &words(narg, arg)?, flags)
    })
}

#[no_mangle]
pub extern "C" fn dmp_heatgasliquid_init(p: *mut DmpHeatGasLiquid, err: *mut DmpError) -> bool {
    guard(err, || heatgasliquid_ref(p)?.init())
}

#[no_mangle]
pub extern "C" fn dmp_heatgasliquid_init_one(
    p: *mut DmpHeatGasLiquid,
    i: c_int,
    j: c_int,
    cut: *mut f64,
    err: *mut DmpError,
) -> bool {
    guard(err, || {
        let c = heatgasliquid_ref(p)?.init_one(i.max(0) as usize, j.max(0) as usize)?;
        // SAFETY: cut points to one double of the caller's.
        unsafe { *cut = c };
        Ok(())
    })
}

/// The smallest density of this rank's owned atoms of each type the style acts on, into
/// `rho_min` (ntypes + 1 entries, +inf where there are none), for the caller's MPI_MIN.
#[no_mangle]
pub extern "C" fn dmp_heatgasliquid_rho_min(
    p: *mut DmpHeatGasLiquid,
    atoms: *const DmpAtoms,
    rho_min: *mut f64,
    err: *mut DmpError,
) -> bool {
    guard(err, || {
        let hgl = heatgasliquid_ref(p)?;
        // SAFETY: the shim passes a valid struct for the duration of the call.
        let a = unsafe { &*atoms };
        let out = slice_mut(rho_min, a.ntypes.max(0) as usize + 1);
        hgl.local_rho_min(&particles(a), out);
        Ok(())
    })
}

/// The time-step check at setup: 1 and a message in `warning` when `dt` exceeds the
/// explicit-diffusion estimate (from the global per-type `rho_min` and the per-type `mass`,
/// ntypes + 1 entries each), 0 when it does not, -1 and `err` on failure.
#[no_mangle]
pub extern "C" fn dmp_heatgasliquid_dt_check(
    p: *mut DmpHeatGasLiquid,
    ntypes: c_int,
    rho_min: *const f64,
    mass: *const f64,
    dt: f64,
    dimension: c_int,
    warning: *mut DmpError,
    err: *mut DmpError,
) -> c_int {
    warning_outcome(err, warning, || {
        let hgl = heatgasliquid_ref(p)?;
        let n1 = ntypes.max(0) as usize + 1;
        Ok(hgl.dt_warning(slice(rho_min, n1), slice(mass, n1), dt, dimension == 3))
    })
}

/// One evaluation: adds the heat exchange to `desph`; `cutsq` the style's (ntypes+1)² squared
/// cutoffs as LAMMPS set them, `dimension` 2 or 3, `newton` LAMMPS' newton_pair.
#[no_mangle]
pub extern "C" fn dmp_heatgasliquid_compute(
    p: *mut DmpHeatGasLiquid,
    atoms: *const DmpAtoms,
    list: *const DmpNeighList,
    cutsq: *const f64,
    dimension: c_int,
    newton: c_int,
    err: *mut DmpError,
) -> bool {
    guard(err, || {
        let hgl = heatgasliquid_ref(p)?;
        // SAFETY: the shim passes valid structs for the duration of the call.
        let (a, l) = unsafe { (&*atoms, &*list) };
        let nall = a.nall.max(0) as usize;
        let parts = particles(a);
        let desph = slice_mut(a.desph, nall);
        let n1 = a.ntypes.max(0) as usize + 1;
        let cutsq = slice(cutsq, n1 * n1);
        hgl.compute(&parts, desph, &raw_list(l, nall), cutsq, dimension == 3, newton != 0)
    })
}

/// `compute sph/heatgasliquid/t/atom`: the temperature each of the `nlocal` owned atoms has by
/// the law of its phase in the `sph/heatgasliquid` instance `p`, written to `out` (nlocal
/// entries); 0 outside the group `groupbit` and for types in neither phase. `mass`: per-type
/// masses, ntypes + 1 entries.
#[no_mangle]
pub extern "C" fn dmp_compute_heatgasliquid_t_atom(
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
    guard(err, || {
        let hgl = heatgasliquid_ref(p)?;
        let n = nlocal.max(0) as usize;
        let esph = slice(esph, n);
        if n > 0 && esph.is_empty() {
            return Err(UserError("lammps-dmp: the atom style lacks the SPH per-atom arrays".into()));
        }
        let mass = slice(mass, ntypes.max(0) as usize + 1);
        hgl.atom_temperatures(slice(mask, n), groupbit, slice(type_, n), esph, mass, slice_mut(out, n))
    })
}

// ---------------------------------------------------------------------------------------
// entry points into LAMMPS (implemented by the shim; exported from here because a cdylib
// exports only Rust's symbols)

extern "C" {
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
#[no_mangle]
pub extern "C" fn dmp_errors_to_stderr(lmp: *mut c_void) -> c_int {
    if lmp.is_null() {
        return -1;
    }
    // SAFETY: lmp is a live LAMMPS instance.
    unsafe { dmp_shim_errors_to_stderr(lmp) }
}

/// The LAMMPS plugin entry point (`plugin load`).
#[no_mangle]
pub extern "C" fn lammpsplugin_init(lmp: *mut c_void, handle: *mut c_void, regfunc: *mut c_void) {
    // SAFETY: LAMMPS' plugin loader passes its LAMMPS*, the dlopen handle and its regfunc.
    unsafe { dmp_shim_plugin_init(lmp, handle, regfunc) }
}

/// Interposes `LAMMPS_NS::Input::file()` when preloaded into the stock `lmp` (bin/lmp-dmp):
/// registers every style of the package, then runs the real input loop.
#[export_name = "_ZN9LAMMPS_NS5Input4fileEv"]
pub extern "C" fn dmp_input_file_interposer(input: *mut c_void) {
    // SAFETY: called by lmp's main() as Input::file() on a valid Input*.
    unsafe { dmp_shim_input_file(input) }
}

/// Interposes `LAMMPS_NS::LAMMPS::create()` when preloaded: LAMMPS calls it when an instance
/// is constructed and again at `clear`, which rebuilds the style registries; registering after
/// it keeps the styles available across `clear`.
#[export_name = "_ZN9LAMMPS_NS6LAMMPS6createEv"]
pub extern "C" fn dmp_lammps_create_interposer(lmp: *mut c_void) {
    // SAFETY: called by LAMMPS as LAMMPS::create() on a valid LAMMPS*.
    unsafe { dmp_shim_lammps_create(lmp) }
}

/// Interpose the two constructors of `LAMMPS_NS::Atom` (complete object and base object,
/// `Atom::Atom(LAMMPS*)`) when preloaded: `replicate` builds a new Atom whose registry of atom
/// styles must hold `sph` and `meso` before it re-creates the deck's atom style in it.
#[export_name = "_ZN9LAMMPS_NS4AtomC1EPNS_6LAMMPSE"]
pub extern "C" fn dmp_atom_complete_ctor_interposer(atom: *mut c_void, lmp: *mut c_void) {
    // SAFETY: called by LAMMPS as the constructor of the Atom at `atom`, for instance `lmp`.
    unsafe { dmp_shim_atom_constructed(atom, lmp, 1) }
}

#[export_name = "_ZN9LAMMPS_NS4AtomC2EPNS_6LAMMPSE"]
pub extern "C" fn dmp_atom_base_ctor_interposer(atom: *mut c_void, lmp: *mut c_void) {
    // SAFETY: as above, the base-object constructor.
    unsafe { dmp_shim_atom_constructed(atom, lmp, 0) }
}

/// Make every style of the package available in a LAMMPS instance (a `LAMMPS*`, e.g. the
/// `lmp` handle of Python's `lammps.lammps()`). Returns the number of styles registered.
#[no_mangle]
pub extern "C" fn dmp_register(lmp: *mut c_void) -> c_int {
    if lmp.is_null() {
        return -1;
    }
    // SAFETY: lmp is a live LAMMPS instance.
    unsafe { dmp_shim_register(lmp) }
}

// ---------------------------------------------------------------------------------------
// reports of the integrators' scans for non-finite values

/// The `ERROR:` text for a NaN or infinity an integrator stage found.
fn non_finite_error(a: &DmpIntegrate, stage: c_int, bad: integrate::NonFinite) -> UserError {
    let style = if stage == 3 || stage == 9 { "fix sph/stationary" } else { "fix sph" };
    let n = a.nlocal.max(0) as usize;
    let who = match slice(a.tag, n).get(bad.index) {
        Some(tag) => format!("atom {tag}"),
        None => format!("local atom {}", bad.index),
    };
    let value = if bad.width == 3 { format!("{:?}", bad.value) } else { format!("{:?}", bad.value[0]) };
    let when = match stage {
        0 => "at the start of the run",
        8 | 9 => "after the force evaluation at the start of the run",
        _ => "after this step's force evaluation",
    };
    UserError(format!(
        "{style}: {who} has a non-finite {} = {value} at step {} ({when}); the run cannot continue",
        bad.field, a.ntimestep
    ))
}

/// The `ERROR:` text for an atom whose velocity would carry it out of its neighbours' reach.
fn runaway_error(a: &DmpIntegrate, r: Runaway) -> UserError {
    let n = a.nlocal.max(0) as usize;
    let who = match slice(a.tag, n).get(r.index) {
        Some(tag) => format!("atom {tag}"),
        None => format!("local atom {}", r.index),
    };
    UserError(format!(
        "fix sph: {who} would move {:?} in the next step (dt = {:?}, velocity after the half kick v + dtf f/m = {:?}) \
         at step {}, farther than the neighbour cutoff {:?} (pair cutoff + skin); the run has blown up (a force far \
         too large for the time step: check dt against the scene's limits and the atoms' viscosity and pressure) \
         and cannot continue",
        r.step, a.dtv, r.v, a.ntimestep, r.limit
    ))
}
