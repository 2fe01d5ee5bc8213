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

/// The virial (xx, yy, zz, xy, xz, yz) of a central force `f·Δx` between two atoms.
#[inline(always)]
pub fn central_virial(f: f64, del: [f64; 3]) -> [f64; 6] {
    let [dx, dy, dz] = del;
    [dx * dx * f, dy * dy * f, dz * dz * f, dx * dy * f, dx * dz * f, dy * dz * f]
}

/// Tally the virial `v` of an interaction between i and j with this rank's shares: into the
/// global sum `global` ([`global_shares`]) and half into each tallied end's row of `per_atom`
/// ([`tallied_ends`]); `None`: not requested.
#[inline(always)]
pub fn tally_virial(
    nlocal: usize,
    newton: bool,
    i: usize,
    j: usize,
    v: [f64; 6],
    global: Option<&mut [f64; 6]>,
    per_atom: Option<&mut [[f64; 6]]>,
) {
    if let Some(g) = global {
        global_shares(nlocal, newton, i, j, |w| (0..6).for_each(|k| g[k] += w * v[k]));
    }
    if let Some(a) = per_atom {
        tallied_ends(nlocal, newton, i, j, |e| (0..6).for_each(|k| a[e][k] += 0.5 * v[k]));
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
