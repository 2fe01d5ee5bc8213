//! Tests of the boundary: checked enums, null pointers, panics, pack and unpack.

use std::ffi::{c_int, CStr};

use super::boundary::{entry, from_c};
use super::*;
use crate::args::UserError;
use crate::integrate::AtomQuantity;
use crate::sph::pair::{PairCompute, PairKind};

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
    let past = PairKind::ALL.len() as c_int;
    for bad in [-1, past, 42, c_int::MAX, c_int::MIN] {
        assert!(dmp_pair_new(bad).is_null(), "pair kind {bad}");
    }
    for &c in &PairCompute::ALL {
        assert_eq!(from_c::<PairCompute>(c as c_int).unwrap(), c);
    }
    assert!(from_c::<PairCompute>(PairCompute::ALL.len() as c_int).is_err());
    let p = dmp_pair_new(PairKind::TaitWater as c_int);
    assert!(!p.is_null());
    // SAFETY: p came from dmp_pair_new
    unsafe { dmp_pair_free(p) };
    assert_eq!(from_c::<AtomQuantity>(2).unwrap(), AtomQuantity::Temperature);
    assert_eq!(from_c::<DmpFixStage>(9).unwrap(), DmpFixStage::CheckStationary);
    assert_eq!(from_c::<DmpFixStage>(4).unwrap(), DmpFixStage::StationaryInitial);
    for bad in [5, 6, 7, 10, -1] {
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
        let list = DmpNeighList { inum: 0, ilist: std::ptr::null(), numneigh: std::ptr::null(), firstneigh: std::ptr::null() };
        assert!(!dmp_pair_compute(p, std::ptr::null(), &list, std::ptr::null(), 3, 1, std::ptr::null(), &mut err));
        assert_eq!(text(&err), "lammps-dmp internal error: null atoms pointer");
        assert!(!dmp_pair_init_one(p, 1, 1, std::ptr::null_mut(), &mut err));
        assert_eq!(text(&err), "lammps-dmp internal error: null cut pointer");
        dmp_pair_free(p);
        assert!(!dmp_pair_settings(std::ptr::null_mut(), 0, 0, std::ptr::null(), &mut err));
        assert_eq!(text(&err), "lammps-dmp: pair style used before it was created");
        let mut k = 0.0;
        assert!(!dmp_bond_kv_coefficients(std::ptr::null_mut(), 1, &mut k, &mut k, std::ptr::null_mut()));
        assert_eq!(dmp_unpack(2, 0, [1.0, 2.0].as_ptr(), 1, std::ptr::null_mut()), -1);
        assert_eq!(dmp_unpack(0, 0, std::ptr::null(), 1, std::ptr::null_mut()), 0);
        // errors with no error pointer are only the failure value
        assert!(!dmp_pair_settings(std::ptr::null_mut(), 0, 0, std::ptr::null(), std::ptr::null_mut()));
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

#[test]
fn the_core_says_what_a_style_needs() {
    let needs = |kind: PairKind| {
        let p = dmp_pair_new(kind as c_int);
        let (mut fields, mut units) = (-1, -1);
        let mut err = new_error();
        // SAFETY: p came from dmp_pair_new, the outputs are valid
        unsafe {
            assert!(dmp_pair_needs(p, &mut fields, &mut units, &mut err));
            dmp_pair_free(p);
        }
        (fields, units)
    };
    let (rho, esph, vest, cv) =
        (DmpSphField::Rho as c_int, DmpSphField::Esph as c_int, DmpSphField::Vest as c_int, DmpSphField::Cv as c_int);
    assert_eq!(needs(PairKind::TaitWater), (rho | esph | vest, 1));
    assert_eq!(needs(PairKind::NasgLiquid), (rho | esph | vest, 1));
    assert_eq!(needs(PairKind::Lj), (rho | esph | vest | cv, 1));
    assert_eq!(needs(PairKind::HeatConduction), (rho | esph, 0));
    assert_eq!(needs(PairKind::RhoSum), (rho, 0));
}
