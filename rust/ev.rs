//! LAMMPS' energy and virial ("ev") bookkeeping that pair and bond styles share: which part of
//! an interaction's energy or virial between atoms i and j this rank tallies, globally and per
//! atom, with owned atoms (index < nlocal) and ghosts, newton on or off (`Pair::ev_tally`,
//! `Bond::ev_tally`).
//!
//! With newton on, the rank that computes an interaction tallies all of it; with newton off an
//! interaction with a ghost is computed by both ranks, so each owned end counts half. Per atom,
//! each end receives half, where it is owned or newton is on (ghosts' shares are then summed
//! onto their owners by LAMMPS' reverse communication).

/// Call `add(w)` with the weight of each share of the global sum this rank tallies: once with
/// 1 (newton on), or once with ½ per owned end.
#[inline(always)]
pub fn global_shares(nlocal: usize, newton: bool, i: usize, j: usize, mut add: impl FnMut(f64)) {
    if newton {
        add(1.0);
    } else {
        if i < nlocal {
            add(0.5);
        }
        if j < nlocal {
            add(0.5);
        }
    }
}

/// Call `add(k)` for each end k of (i, j) whose per-atom sum receives half of the interaction.
#[inline(always)]
pub fn tallied_ends(nlocal: usize, newton: bool, i: usize, j: usize, mut add: impl FnMut(usize)) {
    for k in [i, j] {
        if newton || k < nlocal {
            add(k);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shares_of_owned_and_ghost_ends() {
        let shares = |newton, i, j| {
            let mut w = Vec::new();
            global_shares(2, newton, i, j, |x| w.push(x));
            let mut e = Vec::new();
            tallied_ends(2, newton, i, j, |k| e.push(k));
            (w, e)
        };
        assert_eq!(shares(true, 0, 5), (vec![1.0], vec![0, 5]));
        assert_eq!(shares(false, 0, 5), (vec![0.5], vec![0]));
        assert_eq!(shares(false, 0, 1), (vec![0.5, 0.5], vec![0, 1]));
        assert_eq!(shares(false, 4, 5), (vec![], vec![]));
    }
}
