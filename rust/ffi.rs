//! The C ABI of lammps-dmp: every `extern "C"` entry and all `unsafe` of the crate.
//!
//! The C++ shim (cpp-shim/) calls these once per compute/coeff/pack call with raw views of
//! LAMMPS' arrays. Every entry runs its body through [`entry`], the one boundary: it catches a
//! panic so that it never crosses into C++, and reports failure (an error, a panic, a null
//! pointer where one is required) as the entry's failure value (`false`, -1 or null) plus a
//! message in a `DmpError`, which the shim passes to LAMMPS' `error->all/one`. Outputs are
//! written only on success. Inside, pointers become references through [`try_ref`] and
//! [`try_mut`] (null: an error) and slices through [`slice`] and friends (a length of 0 is an
//! empty slice whatever the pointer: a rank with no atoms is normal).
//!
//! Codes that name a choice (the pair style, the integrator stage, the per-atom quantity) are
//! `#[repr(C)]` enums that cbindgen exports into dmp_core.h (`DmpPairKind`, `DmpFixStage`,
//! `DmpAtomQuantity`). They cross as the C enum's integer (`c_int`) and are converted with
//! [`from_c`], which rejects a value no variant has: a Rust enum holding such a value would be
//! undefined behaviour, and C lets any integer through an enum type (rustls-ffi takes its TLS
//! versions as `u16` the same way).
//!
//! # Safety
//!
//! The contract of every `unsafe extern "C"` entry (the C++ shim keeps it; Rust code does not
//! call the entries):
//! - a pointer argument, and a pointer member of a struct argument, is null or valid for the
//!   duration of the call: a struct points to one initialized struct, an output to a writable
//!   value, an array to at least the number of elements its documentation gives (a null array
//!   with a nonzero length reads as empty); arrays written by a call do not overlap any other
//!   array of that call;
//! - a handle (`DmpPair *`, `DmpViscosity *`, ...) is null or came from its `_new` and was not
//!   freed, and is used by one thread at a time; `_free` is called once per handle;
//! - a string is NUL-terminated.
//!
//! The entries that only forward into the shim (the plugin entry point and the interposers of
//! LAMMPS' own functions) run no Rust code that could panic; they are `extern "C-unwind"`,
//! because on LAMMPS 4 Feb 2025 an `ERROR:` is a C++ exception that travels through them to
//! lmp's `main()` (a `catch_unwind` there would turn it into an abort).

use std::ffi::{c_char, c_int, c_void, CStr, CString};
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

/// The stages of `fix sph` and `fix sph/stationary` ([`dmp_fix_sph`]). Every stage fails,
/// naming the atom, when a value it reads or writes is NaN or infinite.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DmpFixStage {
    /// fix sph before the setup force evaluation: v_est = v
    Setup = 0,
    /// fix sph's first half step
    Initial = 1,
    /// fix sph's second half step
    Final = 2,
    /// fix sph/stationary, both half steps: E and ρ only
    StationaryHalf = 3,
    /// fix sph after a run's setup force evaluation: force and rates are finite
    CheckMoving = 8,
    /// fix sph/stationary after a run's setup force evaluation: rates are finite
    CheckStationary = 9,
}

/// An SPH pair style instance, owned by its C++ `Pair`.
pub struct DmpPair(SphPair, CString);

// ---------------------------------------------------------------------------------------
// the boundary: one wrapper for every entry, checked pointers, checked enums

/// The value an entry returns to C when it failed.
trait Failure {
    const FAILED: Self;
}

impl Failure for bool {
    const FAILED: bool = false;
}

impl Failure for c_int {
    const FAILED: c_int = -1;
}

impl<T> Failure for *mut T {
    const FAILED: *mut T = std::ptr::null_mut();
}

/// Write `msg` into `err` (truncated to fit, NUL-terminated); nothing if `err` is null.
///
/// # Safety
/// `err` is null or points to a writable `DmpError`.
unsafe fn write_error(err: *mut DmpError, msg: &str) {
    let Some(e) = (unsafe { err.as_mut() }) else { return };
    let buf = &mut e.text;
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

/// The boundary of every entry: runs `body`, turning an error or a panic into a message in
/// `err` (if not null) and the entry's failure value.
///
/// # Safety
/// `err` as for [`write_error`].
unsafe fn entry<R: Failure>(err: *mut DmpError, body: impl FnOnce() -> Result<R, UserError>) -> R {
    let msg = match catch_unwind(AssertUnwindSafe(body)) {
        Ok(Ok(r)) => return r,
        Ok(Err(e)) => e.0,
        Err(p) => format!("lammps-dmp internal error (Rust panic): {}", panic_text(p)),
    };
    unsafe { write_error(err, &msg) };
    R::FAILED
}

/// [`entry`] for a body that reports only success (`true`) or failure (`false`).
///
/// # Safety
/// As [`entry`].
unsafe fn guard(err: *mut DmpError, body: impl FnOnce() -> Result<(), UserError>) -> bool {
    unsafe { entry(err, || body().map(|()| true)) }
}

/// [`entry`] for a check that may warn, as the shim reads it: 1 and the text in `warning`
/// when `check` gave a warning, 0 when it gave none, -1 and `err` when it failed.
///
/// # Safety
/// `err` and `warning` as for [`write_error`].
unsafe fn warning_outcome(
    err: *mut DmpError,
    warning: *mut DmpError,
    check: impl FnOnce() -> Result<Option<String>, UserError>,
) -> c_int {
    unsafe {
        entry(err, || {
            Ok(match check()? {
                Some(msg) => {
                    write_error(warning, &msg);
                    1
                }
                None => 0,
            })
        })
    }
}

/// The struct behind a pointer argument; `what` names it in the error for null.
///
/// # Safety
/// `p` is null or points to an initialized `T` that outlives `'a` and is not written meanwhile.
unsafe fn try_ref<'a, T>(p: *const T, what: &str) -> Result<&'a T, UserError> {
    unsafe { p.as_ref() }.ok_or_else(|| UserError(format!("lammps-dmp internal error: null {what} pointer")))
}

/// The value behind an output pointer; `what` names it in the error for null.
///
/// # Safety
/// `p` is null or points to a writable `T` that outlives `'a` and is not otherwise accessed meanwhile.
unsafe fn try_mut<'a, T>(p: *mut T, what: &str) -> Result<&'a mut T, UserError> {
    unsafe { p.as_mut() }.ok_or_else(|| UserError(format!("lammps-dmp internal error: null {what} pointer")))
}

/// A slice over `n` elements at `p`; empty when `n` is 0 or `p` is null.
///
/// # Safety
/// When `p` is not null and `n` > 0, `p` points to `n` initialized elements that outlive `'a`
/// and are not written meanwhile.
unsafe fn slice<'a, T>(p: *const T, n: usize) -> &'a [T] {
    if n == 0 || p.is_null() {
        &[]
    } else {
        unsafe { std::slice::from_raw_parts(p, n) }
    }
}

/// A mutable slice over `n` elements at `p`; empty when `n` is 0 or `p` is null.
///
/// # Safety
/// As [`slice`], and the elements are not accessed through any other pointer meanwhile.
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> &'a mut [T] {
    if n == 0 || p.is_null() {
        &mut []
    } else {
        unsafe { std::slice::from_raw_parts_mut(p, n) }
    }
}

/// `n` vectors of 3 at `p` (LAMMPS' `x[0]` blocks).
///
/// # Safety
/// As [`slice`], for 3 `n` doubles.
unsafe fn vec3<'a>(p: *const f64, n: usize) -> &'a [[f64; 3]] {
    unsafe { slice(p as *const [f64; 3], n) }
}

/// # Safety
/// As [`slice_mut`], for 3 `n` doubles.
unsafe fn vec3_mut<'a>(p: *mut f64, n: usize) -> &'a mut [[f64; 3]] {
    unsafe { slice_mut(p as *mut [f64; 3], n) }
}

/// A count from C (negative: none).
fn count(n: c_int) -> usize {
    n.max(0) as usize
}

/// The `narg` argument strings at `arg` (LAMMPS' `char **arg`).
///
/// # Safety
/// `arg` as for [`slice`] with `narg` elements, each null or a NUL-terminated string that outlives `'a`.
unsafe fn words<'a>(narg: c_int, arg: *const *const c_char) -> Result<Vec<&'a str>, UserError> {
    unsafe { slice(arg, count(narg)) }
        .iter()
        .map(|&p| {
            if p.is_null() {
                return Err(UserError("lammps-dmp: null argument".into()));
            }
            unsafe { CStr::from_ptr(p) }.to_str().map_err(|_| UserError("lammps-dmp: argument is not valid UTF-8".into()))
        })
        .collect()
}

/// A C enum of dmp_core.h that crosses the boundary as its integer.
trait CEnum: Copy + Sized + 'static {
    /// every variant
    const ALL: &'static [Self];
    /// what the value names in an error
    const WHAT: &'static str;
    fn code(self) -> c_int;
}

macro_rules! c_enum {
    ($t:ty, $all:expr, $what:literal) => {
        impl CEnum for $t {
            const ALL: &'static [Self] = &$all;
            const WHAT: &'static str = $what;
            fn code(self) -> c_int {
                self as c_int
            }
        }
    };
}

c_enum!(PairKind, PairKind::ALL, "pair kind");
c_enum!(AtomQuantity, AtomQuantity::ALL, "per-atom quantity");
c_enum!(
    DmpFixStage,
    [
        DmpFixStage::Setup,
        DmpFixStage::Initial,
        DmpFixStage::Final,
        DmpFixStage::StationaryHalf,
        DmpFixStage::CheckMoving,
        DmpFixStage::CheckStationary
    ],
    "integrator stage"
);

/// The enum value C passed as `v`, or an error for a value no variant has.
fn from_c<E: CEnum>(v: c_int) -> Result<E, UserError> {
    E::ALL.iter().copied().find(|e| e.code() == v).ok_or_else(|| UserError(format!("lammps-dmp: unknown {} {v}", E::WHAT)))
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
        // SAFETY: raw_list's contract: numneigh/firstneigh, not null (checked there), are
        // indexed by the atoms of ilist, checked < nall by `atom`.
        unsafe {
            let n = *self.numneigh.add(i);
            slice(*self.firstneigh.add(i), count(n))
        }
    }
}

/// A neighbour list for the loops over `nall` atoms.
///
/// # Safety
/// `l`'s arrays are LAMMPS' of a list over `nall` atoms: `ilist` of `inum` entries,
/// `numneigh` and `firstneigh` indexed by atom, `firstneigh[i]` of `numneigh[i]` entries.
unsafe fn raw_list<'a>(l: &'a DmpNeighList, nall: usize) -> Result<RawList<'a>, UserError> {
    let ilist = unsafe { slice(l.ilist, count(l.inum)) };
    if !ilist.is_empty() && (l.numneigh.is_null() || l.firstneigh.is_null()) {
        return Err(UserError("lammps-dmp internal error: neighbour list without numneigh or firstneigh".into()));
    }
    Ok(RawList { ilist, numneigh: l.numneigh, firstneigh: l.firstneigh, nall })
}

/// The read-only per-atom view of `a`.
///
/// # Safety
/// `a`'s arrays as its documentation gives them, not written during `'a` except through the
/// [`Rates`] of the same call (f, drho, desph, which this view does not read).
unsafe fn particles<'a>(a: &'a DmpAtoms) -> Particles<'a> {
    let nall = count(a.nall);
    unsafe {
        Particles {
            nlocal: count(a.nlocal),
            x: vec3(a.x, nall),
            v: vec3(a.vest, nall),
            rho: slice(a.rho, nall),
            esph: slice(a.esph, nall),
            cv: slice(a.cv, nall),
            typ: slice(a.type_, nall),
            tag: slice(a.tag, nall),
            mass: slice(a.mass, count(a.ntypes) + 1),
        }
    }
}

/// The squared cutoffs of `ntypes` types, LAMMPS' (ntypes+1)² block.
///
/// # Safety
/// As [`slice`].
unsafe fn cutsq_of<'a>(cutsq: *const f64, ntypes: c_int) -> &'a [f64] {
    let n1 = count(ntypes) + 1;
    unsafe { slice(cutsq, n1 * n1) }
}

/// A style object for the C++ object that owns it (an opaque handle in C).
fn new_handle<T>(object: T) -> *mut T {
    Box::into_raw(Box::new(object))
}

/// The object behind a handle from [`new_handle`]; `what` names it in the error for null.
///
/// # Safety
/// `p` is null or came from [`new_handle`], was not freed, and is used by one call at a time.
unsafe fn handle<'a, T>(p: *mut T, what: &str) -> Result<&'a mut T, UserError> {
    unsafe { p.as_mut() }.ok_or_else(|| UserError(format!("lammps-dmp: {what} used before it was created")))
}

/// Free a handle from [`new_handle`] (null is a no-op).
///
/// # Safety
/// `p` is null or came from [`new_handle`] and is freed once.
unsafe fn free_handle<T>(p: *mut T) {
    if !p.is_null() {
        drop(unsafe { Box::from_raw(p) });
    }
}

/// # Safety
/// As [`handle`].
unsafe fn pair_ref<'a>(p: *mut DmpPair) -> Result<&'a mut SphPair, UserError> {
    unsafe { handle(p, "pair style") }.map(|h| &mut h.0)
}

/// Where the pair virial goes: the global 6 components and the nall × 6 per-atom block, each if requested.
///
/// # Safety
/// `v` as for [`try_ref`], its members as their documentation gives them.
unsafe fn virial_request<'a>(v: *const DmpVirial, nall: usize) -> VirialRequest<'a> {
    let mut req = VirialRequest::default();
    if let Some(v) = unsafe { v.as_ref() } {
        req.global = unsafe { (v.global as *mut [f64; 6]).as_mut() };
        if !v.per_atom.is_null() {
            req.per_atom = Some(unsafe { slice_mut(v.per_atom as *mut [f64; 6], nall) });
        }
    }
    req
}

// ---------------------------------------------------------------------------------------
// SPH pair styles

/// Create a pair style of kind `kind` (a `DmpPairKind`); null for a value that is none.
#[no_mangle]
pub extern "C" fn dmp_pair_new(kind: c_int) -> *mut DmpPair {
    // SAFETY: no error pointer
    unsafe {
        entry(std::ptr::null_mut(), || {
            let kind = from_c::<PairKind>(kind)?;
            let label = CString::new(format!("pair_style {}", kind.name())).expect("style names have no NUL");
            Ok(new_handle(DmpPair(SphPair::new(kind), label)))
        })
    }
}

/// "pair_style <name>" of the pair style, for the shim's messages: valid while the handle
/// lives; null for a null handle.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_pair_label(p: *const DmpPair) -> *const c_char {
    unsafe { p.as_ref() }.map_or(std::ptr::null(), |h| h.1.as_ptr())
}

/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_pair_free(p: *mut DmpPair) {
    unsafe {
        guard(std::ptr::null_mut(), || {
            free_handle(p);
            Ok(())
        })
    };
}

/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_pair_settings(p: *mut DmpPair, narg: c_int, arg: *const *const c_char, err: *mut DmpError) -> bool {
    unsafe { guard(err, || pair_ref(p)?.settings(&words(narg, arg)?)) }
}

/// `setflag`: LAMMPS' (ntypes+1)² block, marked for the pairs this line sets.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_pair_coeff(
    p: *mut DmpPair,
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
            pair_ref(p)?.coeff(n, &words(narg, arg)?, flags)
        })
    }
}

/// Checks at `init_style`; `viscosity` holds the instance's `viscosity` commands (null: none).
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_pair_init(p: *mut DmpPair, viscosity: *const DmpViscosity, err: *mut DmpError) -> bool {
    unsafe {
        guard(err, || {
            let rules = viscosity.as_ref().map(|v| &v.0);
            pair_ref(p)?.init(rules)
        })
    }
}

/// The cutoff of types `i`, `j` into `cut`.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_pair_init_one(p: *mut DmpPair, i: c_int, j: c_int, cut: *mut f64, err: *mut DmpError) -> bool {
    unsafe {
        guard(err, || {
            let out = try_mut(cut, "cut")?;
            *out = pair_ref(p)?.init_one(count(i), count(j))?;
            Ok(())
        })
    }
}

/// One force evaluation; `cutsq` the style's (ntypes+1)² squared cutoffs as LAMMPS set them,
/// `dimension` 2 or 3, `newton` LAMMPS' newton_pair; `virial` null: none requested.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_pair_compute(
    p: *mut DmpPair,
    atoms: *const DmpAtoms,
    list: *const DmpNeighList,
    cutsq: *const f64,
    dimension: c_int,
    newton: c_int,
    virial: *const DmpVirial,
    err: *mut DmpError,
) -> bool {
    unsafe {
        guard(err, || {
            let pair = pair_ref(p)?;
            let (a, l) = (try_ref(atoms, "atoms")?, try_ref(list, "neighbour list")?);
            let nall = count(a.nall);
            let parts = particles(a);
            let mut out = Rates { f: vec3_mut(a.f, nall), drho: slice_mut(a.drho, nall), desph: slice_mut(a.desph, nall) };
            let req = virial_request(virial, nall);
            let cutsq = cutsq_of(cutsq, a.ntypes);
            pair.compute(&parts, &mut out, &raw_list(l, nall)?, cutsq, dimension == 3, newton != 0, req)
        })
    }
}

/// The first half of a compute of a style with per-atom viscosities ([`SphPair::prepare`]).
/// `*ghosts_from_owners` is set first, and on every rank alike: 1 when the style has per-atom
/// viscosities, and the caller brings the ghosts' values from their owners (into
/// [`dmp_pair_atom_viscosity`]'s array, which then exists even if this call fails) before
/// [`dmp_pair_compute`]; 0 when it has nothing to prepare. False and `err` when an owned atom
/// fails.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_pair_prepare(
    p: *mut DmpPair,
    atoms: *const DmpAtoms,
    ghosts_from_owners: *mut c_int,
    err: *mut DmpError,
) -> bool {
    unsafe {
        guard(err, || {
            let pair = pair_ref(p)?;
            *try_mut(ghosts_from_owners, "ghosts_from_owners")? = pair.uses_atom_viscosity() as c_int;
            pair.prepare(&particles(try_ref(atoms, "atoms")?))?;
            Ok(())
        })
    }
}

/// The per-atom viscosities of the last [`dmp_pair_prepare`], `nall` (local + ghost) of them,
/// for the forward communication to fill the ghosts'; null and `err` when the style has no
/// array of that length.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_pair_atom_viscosity(p: *mut DmpPair, nall: c_int, err: *mut DmpError) -> *mut f64 {
    unsafe {
        entry(err, || {
            let a = pair_ref(p)?.atom_viscosity_mut();
            if a.len() != count(nall) {
                return Err(UserError(format!(
                    "lammps-dmp internal error: {} per-atom viscosities for {} atoms",
                    a.len(),
                    count(nall)
                )));
            }
            Ok(a.as_mut_ptr())
        })
    }
}

/// Per type (ntypes + 1 rows of 3 doubles in `out`), over this rank's owned atoms: the largest
/// sound speed the style uses, −(the smallest density), the largest μ/ρ of atoms with a
/// viscosity law; −∞ where there are none. For the caller's MPI_MAX and [`dmp_pair_dt_check`].
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_pair_type_stats(p: *mut DmpPair, atoms: *const DmpAtoms, out: *mut f64, err: *mut DmpError) -> bool {
    unsafe {
        guard(err, || {
            let pair = pair_ref(p)?;
            let a = try_ref(atoms, "atoms")?;
            let out = slice_mut(out as *mut [f64; 3], count(a.ntypes) + 1);
            pair.local_type_stats(&particles(a), out);
            Ok(())
        })
    }
}

/// The time-step check at `run` from the global per-type `stats` of [`dmp_pair_type_stats`]:
/// 1 and a message in `warning` when `dt` exceeds a limit of the scene (acoustic, viscous or heat
/// diffusion) and that warning was not given before, 0 when not, -1 and `err` on failure.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_pair_dt_check(
    p: *mut DmpPair,
    ntypes: c_int,
    stats: *const f64,
    dt: f64,
    dimension: c_int,
    warning: *mut DmpError,
    err: *mut DmpError,
) -> c_int {
    unsafe {
        warning_outcome(err, warning, || {
            let pair = pair_ref(p)?;
            let stats = slice(stats as *const [f64; 3], count(ntypes) + 1);
            Ok(pair.dt_check(stats, dt, dimension == 3))
        })
    }
}

/// `sph/rhosum`: 1 if the density of the owned atoms was recomputed, 0 if not, -1 on error.
/// Over a half list; with `newton` the ghosts' rho then hold sums for their owners (reverse
/// communication with [`dmp_unpack_add`]). Atoms with `mask & frozen != 0` (`fix
/// sph/fullstationary` groups) keep their density.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_pair_rho_sum(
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
    unsafe {
        entry(err, || {
            let pair = pair_ref(p)?;
            let (a, l) = (try_ref(atoms, "atoms")?, try_ref(list, "neighbour list")?);
            let nall = count(a.nall);
            let x = vec3(a.x, nall);
            let typ = slice(a.type_, nall);
            let mass = slice(a.mass, count(a.ntypes) + 1);
            let rho = slice_mut(a.rho, nall);
            let cutsq = cutsq_of(cutsq, a.ntypes);
            let keep = if frozen != 0 { Some((slice(mask, nall), frozen)) } else { None };
            let local = (a.nlocal.clamp(0, a.nall.max(0)) as usize, newton != 0);
            let list = raw_list(l, nall)?;
            let did = pair.rho_sum(x, typ, mass, rho, &list, cutsq, dimension == 3, local, ntimestep, keep)?;
            Ok(did as c_int)
        })
    }
}

// ---------------------------------------------------------------------------------------
// communication of per-atom quantities

/// Gather `width` values per atom, `src[list[k]*width ..]`, into `buf` (forward communication
/// of a per-atom quantity; `src` has `nall` atoms). Returns the number of doubles packed, -1 on
/// a bad index.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_pack(
    n: c_int,
    list: *const c_int,
    src: *const f64,
    width: c_int,
    nall: c_int,
    buf: *mut f64,
) -> c_int {
    unsafe {
        entry(std::ptr::null_mut(), || {
            let w = count(width);
            let idx = slice(list, count(n));
            let src = slice(src, count(nall) * w);
            let out = slice_mut(buf, idx.len() * w);
            for (o, &i) in out.chunks_exact_mut(w.max(1)).zip(idx) {
                let Some(s) = (i as usize).checked_mul(w).and_then(|k| src.get(k..k + w)) else {
                    return Err(UserError(format!("lammps-dmp: pack of atom index {i} out of range")));
                };
                o.copy_from_slice(s);
            }
            Ok((idx.len() * w) as c_int)
        })
    }
}

/// Scatter `buf` into `dst[first*width .. (first+n)*width]` (the ghosts LAMMPS receives into).
/// Returns the number of doubles written, -1 when `dst` is null with `n` > 0.
///
/// # Safety
/// The contract at the top of rust/ffi.rs; `dst` has at least (first + n) · width elements.
#[no_mangle]
pub unsafe extern "C" fn dmp_unpack(n: c_int, first: c_int, buf: *const f64, width: c_int, dst: *mut f64) -> c_int {
    unsafe {
        entry(std::ptr::null_mut(), || {
            let w = count(width);
            let n = count(n) * w;
            let src = slice(buf, n);
            if n == 0 {
                return Ok(0);
            }
            if dst.is_null() || src.len() != n {
                return Err(UserError("lammps-dmp internal error: unpack into a null array".into()));
            }
            slice_mut(dst.add(count(first) * w), n).copy_from_slice(src);
            Ok(n as c_int)
        })
    }
}

/// Reverse communication of a per-atom quantity: `dst[list[k]*width ..] += buf[k*width ..]`.
/// Returns the number of doubles read, -1 on a bad index (nothing is added past it).
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_unpack_add(
    n: c_int,
    list: *const c_int,
    buf: *const f64,
    width: c_int,
    nall: c_int,
    dst: *mut f64,
) -> c_int {
    unsafe {
        entry(std::ptr::null_mut(), || {
            let w = count(width);
            let idx = slice(list, count(n));
            let src = slice(buf, idx.len() * w);
            let dst = slice_mut(dst, count(nall) * w);
            for (s, &i) in src.chunks_exact(w.max(1)).zip(idx) {
                let Some(d) = (i as usize).checked_mul(w).and_then(|k| dst.get_mut(k..k + w)) else {
                    return Err(UserError(format!("lammps-dmp: reverse communication to atom index {i} out of range")));
                };
                for (d, s) in d.iter_mut().zip(s) {
                    *d += s;
                }
            }
            Ok((idx.len() * w) as c_int)
        })
    }
}

// ---------------------------------------------------------------------------------------
// fix sph, fix sph/stationary, compute sph/*/atom

/// The integrators' view of `a`'s owned atoms.
///
/// # Safety
/// `a`'s arrays as its documentation gives them, for `nlocal` atoms.
unsafe fn sph_atoms<'a>(a: &'a DmpIntegrate) -> SphAtoms<'a> {
    let n = count(a.nlocal);
    unsafe {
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
            mass: slice(a.mass, count(a.ntypes) + 1),
            rmass: slice(a.rmass, n),
        }
    }
}

/// One stage (a `DmpFixStage`) of `fix sph` or `fix sph/stationary` over the atoms of `a`.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_fix_sph(stage: c_int, a: *const DmpIntegrate, err: *mut DmpError) -> bool {
    unsafe {
        guard(err, || {
            let stage: DmpFixStage = from_c(stage)?;
            let a = try_ref(a, "integrator view")?;
            let tags = slice(a.tag, count(a.nlocal));
            let mut atoms = sph_atoms(a);
            let s = Step { dtf: a.dtf, dtv: a.dtv, dth: a.dth };
            let scan = match stage {
                DmpFixStage::Setup => integrate::sph_setup(&mut atoms, a.groupbit),
                DmpFixStage::Initial => {
                    integrate::sph_initial(&mut atoms, a.groupbit, s);
                    Ok(())
                }
                DmpFixStage::Final => {
                    let limit = if a.max_move > 0.0 { a.max_move } else { f64::INFINITY };
                    return integrate::sph_final(&mut atoms, a.groupbit, s, limit).map_err(|fault| match fault {
                        FinalFault::NonFinite(bad) => non_finite_error(a, tags, stage, bad),
                        FinalFault::Runaway(r) => runaway_error(a, tags, r),
                    });
                }
                DmpFixStage::StationaryHalf => integrate::stationary_half(&mut atoms, a.groupbit, s),
                DmpFixStage::CheckMoving | DmpFixStage::CheckStationary => {
                    let moving = stage == DmpFixStage::CheckMoving;
                    integrate::check_rates(&atoms, a.groupbit, moving).map_err(|bad| non_finite_error(a, tags, stage, bad))?;
                    let limit = if moving && a.max_move > 0.0 { a.max_move } else { f64::INFINITY };
                    return match integrate::setup_runaway(&atoms, a.groupbit, s, limit) {
                        Some(r) => Err(runaway_error(a, tags, r)),
                        None => Ok(()),
                    };
                }
            };
            scan.map_err(|bad| non_finite_error(a, tags, stage, bad))
        })
    }
}

/// Per-atom quantity `which` (a `DmpAtomQuantity`) of `compute sph/rho/atom`, `sph/e/atom`,
/// `sph/t/atom` for the `nlocal` owned atoms into `out`; 0 outside the group `groupbit`.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_compute_sph_atom(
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
    unsafe {
        guard(err, || {
            let n = count(nlocal);
            let q: AtomQuantity = from_c(which)?;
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
}

/// `compute sph/nasg/atom`: pressure and NASG temperature of the `nlocal` owned atoms, written
/// to `out` (nlocal × 2, row-major), with the coefficients of the `sph/nasgliquid` instance `p`;
/// 0 outside the group `groupbit`. `mass`: per-type masses, ntypes + 1 entries.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_compute_nasg_atom(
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
    unsafe {
        guard(err, || {
            let pair = pair_ref(p)?;
            let n = count(nlocal);
            let (rho, esph) = (slice(rho, n), slice(esph, n));
            if n > 0 && (rho.is_empty() || esph.is_empty()) {
                return Err(UserError("lammps-dmp: the atom style lacks the SPH per-atom arrays".into()));
            }
            let mass = slice(mass, count(ntypes) + 1);
            let out = slice_mut(out as *mut [f64; 2], n);
            pair.nasg_atom_values(slice(mask, n), groupbit, slice(type_, n), rho, esph, mass, out)
        })
    }
}

// ---------------------------------------------------------------------------------------
// the `viscosity` command and compute sph/viscosity/atom

/// The `viscosity` commands of one LAMMPS instance, owned by the shim's per-instance table.
pub struct DmpViscosity(ViscosityRules);

#[no_mangle]
pub extern "C" fn dmp_viscosity_new() -> *mut DmpViscosity {
    // SAFETY: no error pointer
    unsafe { entry(std::ptr::null_mut(), || Ok(new_handle(DmpViscosity(ViscosityRules::new())))) }
}

/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_viscosity_free(v: *mut DmpViscosity) {
    unsafe {
        guard(std::ptr::null_mut(), || {
            free_handle(v);
            Ok(())
        })
    };
}

/// `viscosity args...`; `ntypes` 0 when no simulation box exists yet.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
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
            let rules = &mut handle(v, "viscosity")?.0;
            rules.command(count(ntypes), &words(narg, arg)?)
        })
    }
}

/// The commands behind the laws as text (one per line) into `buf` (`cap` bytes, NUL-terminated
/// when it fits); returns the text's length without the NUL (write nothing if `cap` is too
/// small; 0 for a null `v`, -1 on failure).
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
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
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_viscosity_restore(
    v: *mut DmpViscosity,
    ntypes: c_int,
    text: *const c_char,
    err: *mut DmpError,
) -> bool {
    unsafe {
        guard(err, || {
            let rules = &mut handle(v, "viscosity")?.0;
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
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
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

/// # Safety
/// As [`handle`].
unsafe fn bond_kv_ref<'a>(p: *mut DmpBondKV) -> Result<&'a mut KelvinVoigt, UserError> {
    unsafe { handle(p, "bond style") }.map(|h| &mut h.0)
}

#[no_mangle]
pub extern "C" fn dmp_bond_kv_new() -> *mut DmpBondKV {
    // SAFETY: no error pointer
    unsafe { entry(std::ptr::null_mut(), || Ok(new_handle(DmpBondKV(KelvinVoigt::new())))) }
}

/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_bond_kv_free(p: *mut DmpBondKV) {
    unsafe {
        guard(std::ptr::null_mut(), || {
            free_handle(p);
            Ok(())
        })
    };
}

/// `bond_coeff N K r0 b`; `setflag`: LAMMPS' nbondtypes + 1 flags, marked for the types set.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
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
            bond_kv_ref(p)?.coeff(n, &words(narg, arg)?, slice_mut(setflag, n + 1))
        })
    }
}

/// Checks at `init_style`; `ghost_velocity` is LAMMPS' `comm->ghost_velocity`.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_bond_kv_init(p: *mut DmpBondKV, ghost_velocity: c_int, err: *mut DmpError) -> bool {
    unsafe { guard(err, || bond_kv_ref(p)?.init(ghost_velocity != 0)) }
}

/// The time-step check at `run`: 1 and a message in `warning` when `dt` exceeds the spring's or
/// the dashpot's stability limit; `mass_min` (nbondtypes + 1 entries) the smallest mass of an
/// atom with a bond of each type over all ranks (+inf for none); 0 when within, -1 on failure.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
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
            let kv = bond_kv_ref(p)?;
            Ok(kv.dt_check(slice(mass_min, count(nbondtypes) + 1), dt))
        })
    }
}

/// The coefficients of bond type `btype` into `k`, `r0`, `b` (false, outputs untouched, if it
/// is not set or a pointer is null).
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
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
            Ok(match bond_kv_ref(p)?.coefficients(count(btype)) {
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
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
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
            bond_kv_ref(p)?.set_all(&c)
        })
    }
}

/// One force evaluation over LAMMPS' bond list (`nbondlist` triples i1, i2, type at
/// `bondlist`, i.e. `neighbor->bondlist[0]`); `newton` is LAMMPS' newton_bond.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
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
            let kv = bond_kv_ref(p)?;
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
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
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
            let kv = bond_kv_ref(p)?;
            let (energy, fforce) = (try_mut(energy, "energy")?, try_mut(fforce, "fforce")?);
            let (d, w) = (slice(del, 3), slice(dv, 3));
            let motion = (d.len() == 3 && w.len() == 3).then(|| ([d[0], d[1], d[2]], [w[0], w[1], w[2]]));
            (*energy, *fforce) = kv.single(count(btype), rsq, motion)?;
            Ok(())
        })
    }
}

// ---------------------------------------------------------------------------------------
// pair_style sph/heatgasliquid

/// A `pair_style sph/heatgasliquid` instance, owned by its C++ `Pair`.
pub struct DmpHeatGasLiquid(HeatGasLiquid);

/// # Safety
/// As [`handle`].
unsafe fn heatgasliquid_ref<'a>(p: *mut DmpHeatGasLiquid) -> Result<&'a mut HeatGasLiquid, UserError> {
    unsafe { handle(p, "pair style") }.map(|h| &mut h.0)
}

#[no_mangle]
pub extern "C" fn dmp_heatgasliquid_new() -> *mut DmpHeatGasLiquid {
    // SAFETY: no error pointer
    unsafe { entry(std::ptr::null_mut(), || Ok(new_handle(DmpHeatGasLiquid(HeatGasLiquid::new())))) }
}

/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_heatgasliquid_free(p: *mut DmpHeatGasLiquid) {
    unsafe {
        guard(std::ptr::null_mut(), || {
            free_handle(p);
            Ok(())
        })
    };
}

/// `pair_style sph/heatgasliquid args...`; `ntypes` 0 when no simulation box exists yet.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_heatgasliquid_settings(
    p: *mut DmpHeatGasLiquid,
    ntypes: c_int,
    narg: c_int,
    arg: *const *const c_char,
    err: *mut DmpError,
) -> bool {
    unsafe { guard(err, || heatgasliquid_ref(p)?.settings(&words(narg, arg)?, count(ntypes))) }
}

/// `pair_coeff I J h`; `setflag`: LAMMPS' (ntypes+1)² block, marked for the pairs this line sets.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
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
            heatgasliquid_ref(p)?.coeff(n, &words(narg, arg)?, flags)
        })
    }
}

/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_heatgasliquid_init(p: *mut DmpHeatGasLiquid, err: *mut DmpError) -> bool {
    unsafe { guard(err, || heatgasliquid_ref(p)?.init()) }
}

/// The cutoff of types `i`, `j` into `cut`.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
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
            *out = heatgasliquid_ref(p)?.init_one(count(i), count(j))?;
            Ok(())
        })
    }
}

/// The smallest density of this rank's owned atoms of each type the style acts on, into
/// `rho_min` (ntypes + 1 entries, +inf where there are none), for the caller's MPI_MIN.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
#[no_mangle]
pub unsafe extern "C" fn dmp_heatgasliquid_rho_min(
    p: *mut DmpHeatGasLiquid,
    atoms: *const DmpAtoms,
    rho_min: *mut f64,
    err: *mut DmpError,
) -> bool {
    unsafe {
        guard(err, || {
            let hgl = heatgasliquid_ref(p)?;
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
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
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
            let hgl = heatgasliquid_ref(p)?;
            let n1 = count(ntypes) + 1;
            Ok(hgl.dt_warning(slice(rho_min, n1), slice(mass, n1), dt, dimension == 3))
        })
    }
}

/// One evaluation: adds the heat exchange to `desph`; `cutsq` the style's (ntypes+1)² squared
/// cutoffs as LAMMPS set them, `dimension` 2 or 3, `newton` LAMMPS' newton_pair.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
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
            let hgl = heatgasliquid_ref(p)?;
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
/// The contract of every entry, in the documentation at the top of rust/ffi.rs.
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
            let hgl = heatgasliquid_ref(p)?;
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

// ---------------------------------------------------------------------------------------
// entry points into LAMMPS (implemented by the shim; exported from here because a cdylib
// exports only Rust's symbols). They only forward, and are "C-unwind": see the module's doc.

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

// ---------------------------------------------------------------------------------------
// reports of the integrators' scans for non-finite values

/// Who an error names: the atom ID from `tags`, else the local index.
fn atom_name(tags: &[c_int], index: usize) -> String {
    match tags.get(index) {
        Some(tag) => format!("atom {tag}"),
        None => format!("local atom {index}"),
    }
}

/// The `ERROR:` text for a NaN or infinity an integrator stage found.
fn non_finite_error(a: &DmpIntegrate, tags: &[c_int], stage: DmpFixStage, bad: integrate::NonFinite) -> UserError {
    let style = match stage {
        DmpFixStage::StationaryHalf | DmpFixStage::CheckStationary => "fix sph/stationary",
        _ => "fix sph",
    };
    let who = atom_name(tags, bad.index);
    let value = if bad.width == 3 { format!("{:?}", bad.value) } else { format!("{:?}", bad.value[0]) };
    let when = match stage {
        DmpFixStage::Setup => "at the start of the run",
        DmpFixStage::CheckMoving | DmpFixStage::CheckStationary => "after the force evaluation at the start of the run",
        _ => "after this step's force evaluation",
    };
    UserError(format!(
        "{style}: {who} has a non-finite {} = {value} at step {} ({when}); the run cannot continue",
        bad.field, a.ntimestep
    ))
}

/// The `ERROR:` text for an atom whose velocity would carry it out of its neighbours' reach.
fn runaway_error(a: &DmpIntegrate, tags: &[c_int], r: Runaway) -> UserError {
    let who = atom_name(tags, r.index);
    UserError(format!(
        "fix sph: {who} would move {:?} in the next step (dt = {:?}, velocity after the half kick v + dtf f/m = {:?}) \
         at step {}, farther than the neighbour cutoff {:?} (pair cutoff + skin); the run has blown up (a force far \
         too large for the time step: check dt against the scene's limits and the atoms' viscosity and pressure) \
         and cannot continue",
        r.step, a.dtv, r.v, a.ntimestep, r.limit
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(e: &DmpError) -> String {
        // SAFETY: write_error NUL-terminates
        unsafe { CStr::from_ptr(e.text.as_ptr()) }.to_string_lossy().into_owned()
    }

    fn new_error() -> DmpError {
        DmpError { text: [0; 1024] }
    }

    #[test]
    fn enum_values_from_c_are_checked() {
        // every style comes back from its C value
        for &kind in &PairKind::ALL {
            assert_eq!(from_c::<PairKind>(kind as c_int).unwrap(), kind);
        }
        for bad in [-1, 7, 42, c_int::MAX, c_int::MIN] {
            assert!(dmp_pair_new(bad).is_null(), "pair kind {bad}");
        }
        let p = dmp_pair_new(PairKind::TaitWater as c_int);
        assert!(!p.is_null());
        // SAFETY: p came from dmp_pair_new
        unsafe { dmp_pair_free(p) };
        assert_eq!(from_c::<AtomQuantity>(2).unwrap(), AtomQuantity::Temperature);
        assert_eq!(from_c::<DmpFixStage>(9).unwrap(), DmpFixStage::CheckStationary);
        for bad in [4, 5, 7, 10, -1] {
            assert!(from_c::<DmpFixStage>(bad).is_err(), "stage {bad}");
        }
    }

    #[test]
    fn an_unknown_stage_or_quantity_is_an_error_not_undefined_behaviour() {
        let mut err = new_error();
        let view = DmpIntegrate {
            nlocal: 0,
            groupbit: 1,
            mask: std::ptr::null(),
            x: std::ptr::null_mut(),
            v: std::ptr::null_mut(),
            f: std::ptr::null(),
            vest: std::ptr::null_mut(),
            rho: std::ptr::null_mut(),
            drho: std::ptr::null(),
            esph: std::ptr::null_mut(),
            desph: std::ptr::null(),
            type_: std::ptr::null(),
            mass: std::ptr::null(),
            ntypes: 0,
            rmass: std::ptr::null(),
            dtf: 0.0,
            dtv: 0.0,
            dth: 0.0,
            tag: std::ptr::null(),
            ntimestep: 0,
            max_move: 0.0,
        };
        // SAFETY: valid or null pointers, as the contract allows
        unsafe {
            assert!(!dmp_fix_sph(5, &view, &mut err));
            assert_eq!(text(&err), "lammps-dmp: unknown integrator stage 5");
            assert!(dmp_fix_sph(DmpFixStage::Initial as c_int, &view, &mut err));
            let null: *const f64 = std::ptr::null();
            assert!(!dmp_compute_sph_atom(3, 0, std::ptr::null(), 1, null, null, null, std::ptr::null_mut(), &mut err));
            assert_eq!(text(&err), "lammps-dmp: unknown per-atom quantity 3");
        }
    }

    #[test]
    fn null_pointers_are_errors() {
        let mut err = new_error();
        // SAFETY: null pointers, which the entries reject
        unsafe {
            assert!(!dmp_fix_sph(DmpFixStage::Setup as c_int, std::ptr::null(), &mut err));
            assert_eq!(text(&err), "lammps-dmp internal error: null integrator view pointer");
            let p = dmp_pair_new(PairKind::TaitWater as c_int);
            let list =
                DmpNeighList { inum: 0, ilist: std::ptr::null(), numneigh: std::ptr::null(), firstneigh: std::ptr::null() };
            assert!(!dmp_pair_compute(p, std::ptr::null(), &list, std::ptr::null(), 3, 1, std::ptr::null(), &mut err));
            assert_eq!(text(&err), "lammps-dmp internal error: null atoms pointer");
            assert!(!dmp_pair_init_one(p, 1, 1, std::ptr::null_mut(), &mut err));
            assert_eq!(text(&err), "lammps-dmp internal error: null cut pointer");
            dmp_pair_free(p);
            assert!(!dmp_pair_settings(std::ptr::null_mut(), 0, std::ptr::null(), &mut err));
            assert_eq!(text(&err), "lammps-dmp: pair style used before it was created");
            let mut k = 0.0;
            assert!(!dmp_bond_kv_coefficients(std::ptr::null_mut(), 1, &mut k, &mut k, std::ptr::null_mut()));
            assert_eq!(dmp_unpack(2, 0, [1.0, 2.0].as_ptr(), 1, std::ptr::null_mut()), -1);
            assert_eq!(dmp_unpack(0, 0, std::ptr::null(), 1, std::ptr::null_mut()), 0);
            // errors with no error pointer are only the failure value
            assert!(!dmp_pair_settings(std::ptr::null_mut(), 0, std::ptr::null(), std::ptr::null_mut()));
        }
    }

    #[test]
    fn a_panic_becomes_the_failure_value_and_a_message() {
        let mut err = new_error();
        // SAFETY: err is a valid DmpError
        let r: c_int = unsafe { entry(&mut err, || -> Result<c_int, UserError> { panic!("boom") }) };
        assert_eq!(r, -1);
        assert_eq!(text(&err), "lammps-dmp internal error (Rust panic): boom");
    }

    #[test]
    fn pack_and_unpack_check_their_indices() {
        let src = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        let mut buf = [0.0; 4];
        // SAFETY: arrays of the lengths given
        unsafe {
            assert_eq!(dmp_pack(2, [2, 0].as_ptr(), src.as_ptr(), 2, 3, buf.as_mut_ptr()), 4);
            assert_eq!(buf, [5.0, 6.0, 1.0, 2.0]);
            assert_eq!(dmp_pack(1, [3].as_ptr(), src.as_ptr(), 2, 3, buf.as_mut_ptr()), -1);
            assert_eq!(dmp_pack(1, [-1].as_ptr(), src.as_ptr(), 2, 3, buf.as_mut_ptr()), -1);
            let mut dst = [0.0; 6];
            assert_eq!(dmp_unpack(2, 1, [7.0, 8.0, 9.0, 10.0].as_ptr(), 2, dst.as_mut_ptr()), 4);
            assert_eq!(dst, [0.0, 0.0, 7.0, 8.0, 9.0, 10.0]);
            assert_eq!(dmp_unpack_add(1, [0].as_ptr(), [1.0, 1.0].as_ptr(), 2, 3, dst.as_mut_ptr()), 2);
            assert_eq!(dst[..2], [1.0, 1.0]);
            assert_eq!(dmp_unpack_add(1, [3].as_ptr(), [1.0, 1.0].as_ptr(), 2, 3, dst.as_mut_ptr()), -1);
        }
    }
}
