//! `fix sph` and `fix sph/stationary`: the integrators' view of the owned atoms, their stages,
//! and the `ERROR:` texts of their scans for non-finite values and runaway atoms.

use std::ffi::c_int;

use super::boundary::{c_enum, count, from_c, guard, slice, slice_mut, try_ref, vec3, vec3_mut, DmpError};
use crate::args::UserError;
use crate::integrate::{self, FinalFault, Runaway, SphAtoms, Step};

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
    /// fix sph/stationary's second half step: E and ρ only, after checking their rates
    StationaryHalf = 3,
    /// fix sph/stationary's first half step: E and ρ only, unchecked (it reads the rates the
    /// second half step, or the setup check, of the same force evaluation has passed)
    StationaryInitial = 4,
    /// fix sph after a run's setup force evaluation: force and rates are finite
    CheckMoving = 8,
    /// fix sph/stationary after a run's setup force evaluation: rates are finite
    CheckStationary = 9,
}

c_enum!(
    DmpFixStage,
    [
        DmpFixStage::Setup,
        DmpFixStage::Initial,
        DmpFixStage::Final,
        DmpFixStage::StationaryHalf,
        DmpFixStage::StationaryInitial,
        DmpFixStage::CheckMoving,
        DmpFixStage::CheckStationary
    ],
    "integrator stage"
);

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
/// The contract of every entry, in the documentation at the top of rust/ffi/mod.rs.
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
                DmpFixStage::StationaryHalf => integrate::stationary_half(&mut atoms, a.groupbit, s, true),
                DmpFixStage::StationaryInitial => integrate::stationary_half(&mut atoms, a.groupbit, s, false),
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
        DmpFixStage::StationaryHalf | DmpFixStage::StationaryInitial | DmpFixStage::CheckStationary => "fix sph/stationary",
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
