//! Virial tallies of pair forces, with LAMMPS' `Pair::ev_tally` bookkeeping for styles that
//! tally no pair energy (all SPH styles): global virial and per-atom virial, newton on or off.
//! Chosen once per compute: a scene that asks for no virial pays nothing per pair.

use crate::ev::{central_virial, tally_virial};

pub trait Tally {
    /// Tally a central pair force `fpair·Δx` between i and j.
    fn pair(&mut self, i: usize, j: usize, fpair: f64, del: [f64; 3]);
    /// Tally a pair force `f` on i (−f on j) of any direction, as `Pair::ev_tally_xyz`: the
    /// virial Δx ⊗ f (xx, yy, zz, xy, xz, yz), what LAMMPS' f·r sum gives with newton on.
    fn pair_xyz(&mut self, i: usize, j: usize, f: [f64; 3], del: [f64; 3]);
}

/// No virial requested (or computed by LAMMPS from f·r after the loop).
pub struct NoTally;

impl Tally for NoTally {
    #[inline(always)]
    fn pair(&mut self, _i: usize, _j: usize, _fpair: f64, _del: [f64; 3]) {}
    #[inline(always)]
    fn pair_xyz(&mut self, _i: usize, _j: usize, _f: [f64; 3], _del: [f64; 3]) {}
}

pub struct VirialTally<'a> {
    pub nlocal: usize,
    pub newton: bool,
    pub global: Option<&'a mut [f64; 6]>,
    pub per_atom: Option<&'a mut [[f64; 6]]>,
}

impl Tally for VirialTally<'_> {
    #[inline]
    fn pair(&mut self, i: usize, j: usize, fpair: f64, del: [f64; 3]) {
        self.add(i, j, central_virial(fpair, del));
    }

    #[inline]
    fn pair_xyz(&mut self, i: usize, j: usize, f: [f64; 3], del: [f64; 3]) {
        let [dx, dy, dz] = del;
        self.add(i, j, [dx * f[0], dy * f[1], dz * f[2], dx * f[1], dx * f[2], dy * f[2]]);
    }
}

impl VirialTally<'_> {
    /// Add one pair's virial `v` with LAMMPS' shares ([`crate::ev`]).
    #[inline]
    fn add(&mut self, i: usize, j: usize, v: [f64; 6]) {
        tally_virial(self.nlocal, self.newton, i, j, v, self.global.as_deref_mut(), self.per_atom.as_deref_mut());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn newton_off_counts_ghost_pairs_half() {
        let mut g = [0.0; 6];
        let mut t = VirialTally { nlocal: 1, newton: false, global: Some(&mut g), per_atom: None };
        t.pair(0, 1, 2.0, [1.0, 0.0, 0.0]); // j is a ghost
        assert_eq!(g[0], 1.0);
        let mut g = [0.0; 6];
        let mut t = VirialTally { nlocal: 2, newton: true, global: Some(&mut g), per_atom: None };
        t.pair(0, 1, 2.0, [1.0, 1.0, 0.0]);
        assert_eq!(g, [2.0, 2.0, 0.0, 2.0, 0.0, 0.0]);
    }

    /// A non-central force: the virial is Δx ⊗ f, xy from Δx and f_y (as LAMMPS' f·r sum).
    #[test]
    fn xyz_force_tallies_the_outer_product() {
        let mut g = [0.0; 6];
        let mut t = VirialTally { nlocal: 2, newton: true, global: Some(&mut g), per_atom: None };
        t.pair_xyz(0, 1, [1.0, 3.0, 0.5], [2.0, -1.0, 4.0]);
        assert_eq!(g, [2.0, -3.0, 2.0, 6.0, 1.0, -0.5]);
        // a central force gives what `pair` gives
        let (mut a, mut b) = ([0.0; 6], [0.0; 6]);
        VirialTally { nlocal: 1, newton: false, global: Some(&mut a), per_atom: None }.pair(0, 1, 0.5, [2.0, -1.0, 4.0]);
        VirialTally { nlocal: 1, newton: false, global: Some(&mut b), per_atom: None }.pair_xyz(
            0,
            1,
            [1.0, -0.5, 2.0],
            [2.0, -1.0, 4.0],
        );
        assert_eq!(a, b);
    }

    #[test]
    fn per_atom_virial_splits_evenly() {
        let mut a = [[0.0; 6]; 2];
        let mut t = VirialTally { nlocal: 2, newton: true, global: None, per_atom: Some(&mut a) };
        t.pair(0, 1, 1.0, [0.0, 2.0, 0.0]);
        assert_eq!(a[0][1], 2.0);
        assert_eq!(a[1][1], 2.0);
    }
}
