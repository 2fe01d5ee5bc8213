//! Bond styles: per-bond-type coefficients and the loops over LAMMPS' bond list, with the
//! energy and virial bookkeeping of LAMMPS' `Bond::ev_tally`.
//!
//! Conventions (LAMMPS' bond styles): the bond list holds (i1, i2, type) for each bond this
//! rank computes, i1 and i2 indices into the local + ghost arrays; Δx = x₁ − x₂; a bond force
//! is `fbond·Δx` on atom 1 and `−fbond·Δx` on atom 2, and atom k receives it when it is owned
//! (k < nlocal) or `newton_bond` is on.

pub mod kv;

use crate::ev::{central_virial, global_shares, tallied_ends, tally_virial};

/// Per-atom arrays of local + ghost atoms that a bond loop reads.
pub struct BondAtoms<'a> {
    pub nlocal: usize,
    pub x: &'a [[f64; 3]],
    /// `atom->v`; may be empty for a style (or scene) that does not read velocities
    pub v: &'a [[f64; 3]],
    /// atom IDs, for messages (may be empty: messages then give local indices)
    pub tag: &'a [i32],
}

/// Energy and virial tallies of one bond, chosen once per compute so that a step that asks
/// for neither pays nothing per bond.
pub trait BondTally {
    /// Whether the energy of each bond is wanted at all (it is not computed otherwise).
    const ENERGY: bool;
    /// Tally the energy `ebond` and the central force `fbond·Δx` of the bond (i, j).
    fn bond(&mut self, i: usize, j: usize, ebond: f64, fbond: f64, del: [f64; 3]);
}

/// No energy or virial requested.
pub struct NoTally;

impl BondTally for NoTally {
    const ENERGY: bool = false;
    #[inline(always)]
    fn bond(&mut self, _i: usize, _j: usize, _ebond: f64, _fbond: f64, _del: [f64; 3]) {}
}

/// LAMMPS' `Bond::ev_tally`: global and per-atom energy and virial; `None` members were not
/// requested. With newton_bond off a bond is computed by every rank that owns one of its
/// atoms, so each owned end counts half.
pub struct EvTally<'a> {
    pub nlocal: usize,
    pub newton: bool,
    pub energy: Option<&'a mut f64>,
    pub virial: Option<&'a mut [f64; 6]>,
    pub eatom: Option<&'a mut [f64]>,
    pub vatom: Option<&'a mut [[f64; 6]]>,
}

impl BondTally for EvTally<'_> {
    const ENERGY: bool = true;

    #[inline]
    fn bond(&mut self, i: usize, j: usize, ebond: f64, fbond: f64, del: [f64; 3]) {
        let (nlocal, newton) = (self.nlocal, self.newton);
        if let Some(e) = self.energy.as_deref_mut() {
            global_shares(nlocal, newton, i, j, |w| *e += w * ebond);
        }
        if let Some(ea) = self.eatom.as_deref_mut() {
            tallied_ends(nlocal, newton, i, j, |k| ea[k] += 0.5 * ebond);
        }
        if self.virial.is_some() || self.vatom.is_some() {
            let v = central_virial(fbond, del);
            tally_virial(nlocal, newton, i, j, v, self.virial.as_deref_mut(), self.vatom.as_deref_mut());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tally_one(nlocal: usize, newton: bool, i: usize, j: usize) -> (f64, [f64; 6], Vec<f64>, Vec<[f64; 6]>) {
        let (mut e, mut g) = (0.0, [0.0; 6]);
        let (mut ea, mut va) = (vec![0.0; 2], vec![[0.0; 6]; 2]);
        let mut t =
            EvTally { nlocal, newton, energy: Some(&mut e), virial: Some(&mut g), eatom: Some(&mut ea), vatom: Some(&mut va) };
        t.bond(i, j, 3.0, 2.0, [1.0, 2.0, 0.5]);
        (e, g, ea, va)
    }

    #[test]
    fn newton_on_tallies_whole_bonds_and_ghost_ends() {
        let (e, g, ea, va) = tally_one(1, true, 0, 1); // atom 1 is a ghost
        assert_eq!(e, 3.0);
        assert_eq!(g, [2.0, 8.0, 0.5, 4.0, 1.0, 2.0]);
        assert_eq!(ea, vec![1.5, 1.5]);
        assert_eq!(va[1], [1.0, 4.0, 0.25, 2.0, 0.5, 1.0]);
    }

    #[test]
    fn newton_off_tallies_only_owned_ends() {
        let (e, g, ea, va) = tally_one(1, false, 0, 1);
        assert_eq!(e, 1.5);
        assert_eq!(g, [1.0, 4.0, 0.25, 2.0, 0.5, 1.0]);
        assert_eq!(ea, vec![1.5, 0.0]);
        assert_eq!(va[1], [0.0; 6]);
        // both owned: the same as newton on
        let both = tally_one(2, false, 0, 1);
        let on = tally_one(2, true, 0, 1);
        assert_eq!((both.0, both.1, both.2), (on.0, on.1, on.2));
    }
}
