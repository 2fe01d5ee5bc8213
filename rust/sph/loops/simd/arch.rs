//! The instruction-set trampolines of the vectorised loops: the one module besides `ffi.rs`
//! that holds `unsafe`, and only for this.
//!
//! A function compiled with `#[target_feature(enable = ...)]` may use instructions the baseline
//! x86-64 CPU lacks, so calling it is `unsafe` (Rust 1.85, the project's `rust-version`, has no
//! safe target-feature functions): the caller must know the CPU has the features. Each
//! trampoline here checks that with `is_x86_feature_detected!` (std caches the answer: one load
//! per call, and a call is one pair compute) and then runs the job. The job's `run` is
//! `#[inline(always)]`, so its loop is compiled into the trampoline, with the trampoline's
//! instruction set. No intrinsics, no raw pointers: the loops themselves are safe Rust over
//! lane arrays, which the compiler turns into vector instructions.

use super::Job;

/// Whether this CPU runs the AVX2 trampoline.
#[inline]
pub(super) fn has_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Run `job` compiled for AVX2 and FMA. Panics (before running anything) on a CPU without them.
#[cfg(target_arch = "x86_64")]
pub(super) fn avx2<J: Job>(job: J) {
    assert!(has_avx2(), "lammps-dmp internal error: the AVX2 loops were chosen on a CPU without AVX2 and FMA");
    // SAFETY: `avx2_body` differs from safe code only in being compiled with AVX2 and FMA
    // enabled; the CPU has both (checked just above).
    unsafe { avx2_body(job) }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn avx2_body<J: Job>(job: J) {
    job.run()
}

#[cfg(not(target_arch = "x86_64"))]
pub(super) fn avx2<J: Job>(_job: J) {
    unreachable!("lammps-dmp internal error: the AVX2 loops exist on x86-64 only")
}
