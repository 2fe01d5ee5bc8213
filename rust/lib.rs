//! lammps-dmp: smoothed particle hydrodynamics and discrete-multiphysics styles for a stock
//! Debian LAMMPS, loaded as a plugin.
//!
//! The physics lives in safe Rust modules that know nothing about LAMMPS' memory layout:
//! [`sph`] (one file per SPH pair style — Tait, ideal gas, Lennard-Jones and Noble–Abel
//! stiffened-gas equations of state over shared force loops, heat conduction, the density sum,
//! the liquid–gas heat exchange of `sph/heatgasliquid` — with the kernels and viscosity laws),
//! [`bond`] (the Kelvin–Voigt bond `kv`), [`integrate`] (the `fix sph` integrators), [`ev`]
//! (LAMMPS' energy/virial shares, for pair and bond styles), [`args`] (argument parsing with
//! LAMMPS-style error messages).
//! [`ffi`] is the one thin module (a file per family of entries) that holds every `extern "C"` entry and all `unsafe` but one:
//! it turns LAMMPS' raw arrays into slices and results into status codes. (The other is the
//! call of the AVX2-compiled pair loops after the CPU check, in `sph/loops/simd/arch.rs`.) The
//! compiler checks this: `unsafe_code` is denied here and allowed in those two modules only.

#![deny(unsafe_code)]

pub mod args;
pub mod bond;
pub mod ev;
pub mod integrate;
pub mod sph;
pub mod vec3;

#[cfg(test)]
mod testing;

#[cfg(test)]
mod fuzz;

#[allow(unsafe_code)]
pub mod ffi;
