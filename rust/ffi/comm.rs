//! Packing of per-atom quantities for LAMMPS' forward and reverse communication.

use std::ffi::c_int;

use super::boundary::{count, entry, slice, slice_mut};
use crate::args::UserError;

/// Gather `width` values per atom, `src[list[k]*width ..]`, into `buf` (forward communication
/// of a per-atom quantity; `src` has `nall` atoms). Returns the number of doubles packed, -1 on
/// a bad index.
///
/// # Safety
/// The contract of every entry, in the documentation at the top of rust/ffi/mod.rs.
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
/// The contract at the top of rust/ffi/mod.rs; `dst` has at least (first + n) · width elements.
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
/// The contract of every entry, in the documentation at the top of rust/ffi/mod.rs.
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
