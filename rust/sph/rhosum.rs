//! `pair_style sph/rhosum`: density by summation, ρ_i = m_i W(0) + Σ_j m_j W(r_ij), every
//! nstep steps, with the quartic kernel (or Wendland's, `kernel wendland`).
//!
//! `pair_style sph/rhosum nstep [kernel quartic|wendland]`, `pair_coeff I J h`; the
//! self-density of type t uses the h of the t–t pair.

use super::base::{base_field, parse_kernel, with_kernel, Base, Example, KernelLoop, Needs, PairStyle};
use super::kernel::{Dim, Kernel, KernelKind};
use super::loops::{self, DensityArgs};
use super::tally::Tally;
use super::timestep::Limit;
use super::viscosity::ViscosityRules;
use super::NeighborList;
use crate::args::{Args, Result, UserError};

/// `sph/rhosum`.
pub struct RhoSum {
    base: Base,
    /// recompute density every `nstep` steps (0: never)
    nstep: i64,
}

impl PairStyle for RhoSum {
    /// The density alone (from the positions and per-type masses).
    const NEEDS: Needs = Needs { rho: true, esph: false, vest: false, cv: false, units: false };
    const EXAMPLE: Example = Example { settings: &["1"], coeff: &["*", "*", "2.5"] };

    fn new(label: String) -> Self {
        let mut base = Base::new(label);
        base.kernel = KernelKind::Quartic;
        RhoSum { base, nstep: 0 }
    }

    base_field!();

    /// `pair_style sph/rhosum nstep [kernel quartic|wendland]`.
    fn settings(&mut self, words: &[&str], _ntypes: usize) -> Result<()> {
        let a = Args::new(&self.base.label, "pair_style", words);
        if words.len() == 1 || words.len() == 3 {
            self.nstep = a.integer(0, "nstep", 0)?;
        }
        self.base.kernel = parse_kernel(&a, words, &["nstep"], KernelKind::Quartic)?;
        Ok(())
    }

    fn coeff(&mut self, ntypes: usize, words: &[&str], setflag: &mut [i32]) -> Result<()> {
        let b = &mut self.base;
        b.table.coeff(&b.label, &["I", "J", "h"], 2, ntypes, words, setflag, |_| Ok((0.0, None::<()>)))?;
        Ok(())
    }

    fn init(&mut self, _viscosity: Option<&ViscosityRules>) -> Result<()> {
        self.base.table.init(&self.base.label, None, true)
    }

    /// None: the density sum does not limit the time step.
    fn dt_limits(&self, _stats: &[[f64; 3]], _three_d: bool) -> Vec<Limit> {
        Vec::new()
    }
}

/// The inputs and output of a density sum ([`super::pair::SphPair::rho_sum`]): positions and
/// types of the owned and ghost atoms, per-type masses (index 0 unused), the densities it
/// writes, the half neighbour list, the (ntypes+1)² squared cutoffs as LAMMPS set them, 3D or
/// 2D, LAMMPS' nlocal and newton_pair, the time step's number, and `keep = (mask, bits)`: atoms
/// whose mask has a bit of `bits` keep their density.
pub struct DensityScene<'a, L> {
    pub x: &'a [[f64; 3]],
    pub typ: &'a [i32],
    pub mass: &'a [f64],
    pub rho: &'a mut [f64],
    pub list: &'a L,
    pub cutsq: &'a [f64],
    pub three_d: bool,
    pub nlocal: usize,
    pub newton: bool,
    pub ntimestep: i64,
    pub keep: Option<(&'a [i32], i32)>,
}

impl RhoSum {
    /// See [`super::pair::SphPair::rho_sum`].
    pub fn rho_sum<L: NeighborList>(&self, s: DensityScene<L>) -> Result<bool> {
        let DensityScene { x, typ, mass, rho, list, cutsq, three_d, nlocal, newton, ntimestep, keep } = s;
        if self.nstep == 0 || ntimestep % self.nstep != 0 {
            return Ok(false);
        }
        let tab = &self.base.tables(cutsq, mass, &[], None)?;
        if let Some((mask, _)) = keep {
            if mask.len() < rho.len() {
                return Err(UserError("lammps-dmp internal error: atom masks shorter than the atoms".into()));
            }
        }
        let sum = DensityArgs { tab, x, typ, rho, list, nlocal, newton, keep };
        with_kernel(three_d, self.base.kernel, None, DensityLoop(sum));
        Ok(true)
    }
}

struct DensityLoop<'a, L>(DensityArgs<'a, L>);

impl<L: NeighborList> KernelLoop for DensityLoop<'_, L> {
    fn run<K: Kernel, D: Dim, const WENDLAND: bool, T: Tally>(self, _tally: &mut T) {
        loops::rho_sum::<D, L, WENDLAND>(self.0)
    }
}

#[cfg(test)]
mod tests {
    use super::DensityScene;
    use crate::sph::cloud::*;

    /// The density sum of step 4 over every atom of `c` (all owned), newton on.
    fn step_4<'a>(
        c: &'a Cloud,
        rho: &'a mut [f64],
        list: &'a OwnedList,
        cutsq: &'a [f64],
        three_d: bool,
    ) -> DensityScene<'a, OwnedList> {
        let (x, typ, mass, nlocal) = (&c.x[..], &c.typ[..], &c.mass[..], c.x.len());
        DensityScene { x, typ, mass, rho, list, cutsq, three_d, nlocal, newton: true, ntimestep: 4, keep: None }
    }

    #[test]
    fn rho_sum_of_a_lattice_is_its_density() {
        for three_d in [false, true] {
            let a: f64 = 0.1;
            let n = if three_d { 9 } else { 21 };
            let mut c = Cloud::random(0, three_d, 1, 1);
            for i in 0..n {
                for j in 0..n {
                    for k in 0..(if three_d { n } else { 1 }) {
                        c.x.push([i as f64 * a, j as f64 * a, k as f64 * a]);
                        c.typ.push(1);
                    }
                }
            }
            let m = c.mass[1];
            let p = style(PairKind::RhoSum, 1, &[&["1", "1", "0.35"]], &["1"]);
            let mut rho = vec![0.0; c.x.len()];
            let centre = if three_d { (n * n * n) / 2 } else { (n * n) / 2 };
            let list = c.half_list();
            let cutsq = p.cutsq_of_set_pairs();
            assert!(p.rho_sum(step_4(&c, &mut rho, &list, &cutsq, three_d)).unwrap());
            let expected = m / a.powi(if three_d { 3 } else { 2 });
            assert_relative_eq!(rho[centre], expected, max_relative = 2e-3);
            // nstep = 3: not on step 4
            let p3 = style(PairKind::RhoSum, 1, &[&["1", "1", "0.35"]], &["3"]);
            assert!(!p3.rho_sum(step_4(&c, &mut rho, &list, &cutsq, three_d)).unwrap());
            // the Wendland C2 kernel sums to the lattice's density too, a little less closely at
            // h = 3.5 a (2.5e-3 in 2D)
            let pw = style(PairKind::RhoSum, 1, &[&["1", "1", "0.35"]], &["1", "kernel", "wendland"]);
            let mut rho_w = vec![0.0; c.x.len()];
            assert!(pw.rho_sum(step_4(&c, &mut rho_w, &list, &cutsq, three_d)).unwrap());
            assert_relative_eq!(rho_w[centre], expected, max_relative = 4e-3);
            assert!(rho_w[centre] != rho[centre]);
        }
    }
    /// The half-list density sum against the definition, ρ_i = m_i W(0) + Σ_j m_j W(r_ij) over
    /// every other atom, summed directly: two types with their own h, atoms beyond the cutoff,
    /// the last atoms ghosts (a LAMMPS half list with newton: owned i, j owned or ghost, no
    /// ghost–ghost pair), frozen atoms owned and ghost. With newton the ghosts end with the sum
    /// of their owned neighbours' contributions (what the reverse communication adds to their
    /// owner); without it their value is left as it was (the forward communication replaces it).
    #[test]
    fn rho_sum_over_a_half_list_is_the_direct_sum() {
        let quartic = |rsq: f64, h: f64, three_d: bool| {
            let w = (1.0 - rsq / (h * h)).powi(4);
            // upstream's normalisations, 3465/(512 π h³) and 5/(π h²)
            let pi = std::f64::consts::PI;
            if three_d {
                3465.0 / (512.0 * pi) * w / h.powi(3)
            } else {
                5.0 / pi * w / (h * h)
            }
        };
        for three_d in [false, true] {
            for keep_some in [false, true] {
                let n = 60;
                let nlocal = 45;
                let c = Cloud::random(n, three_d, 7, 2);
                let coeffs: &[&[&str]] = &[&["1", "1", "0.45"], &["2", "2", "0.35"], &["1", "2", "0.4"]];
                let p = style(PairKind::RhoSum, 2, coeffs, &["1"]);
                let cutsq = p.cutsq_of_set_pairs();
                let h = |a: i32, b: i32| cutsq[a as usize * 3 + b as usize].sqrt();
                let mask: Vec<i32> = (0..n).map(|k| if keep_some && k % 7 == 3 { 0b101 } else { 1 }).collect();
                let frozen = |k: usize| keep_some && k % 7 == 3;
                let list = OwnedList {
                    atoms: (0..nlocal).collect(),
                    neigh: (0..nlocal).map(|i| ((i + 1) as i32..n as i32).collect()).collect(),
                };
                let r2 = |i: usize, j: usize| {
                    let d = sub(c.x[i], c.x[j]);
                    dot(d, d)
                };
                for newton in [true, false] {
                    let mut rho = c.rho.clone();
                    let keep = if keep_some { Some((&mask[..], 0b100)) } else { None };
                    let (x, typ, mass, list, cutsq) = (&c.x[..], &c.typ[..], &c.mass[..], &list, &cutsq[..]);
                    let scene =
                        DensityScene { x, typ, mass, rho: &mut rho, list, cutsq, three_d, nlocal, newton, ntimestep: 2, keep };
                    assert!(p.rho_sum(scene).unwrap());
                    let mut beyond = 0;
                    #[allow(clippy::needless_range_loop, reason = "i indexes every per-atom array of the cloud")]
                    for i in 0..n {
                        let mut want = if i < nlocal {
                            c.mass[c.typ[i] as usize] * quartic(0.0, h(c.typ[i], c.typ[i]), three_d)
                        } else {
                            0.0
                        };
                        for j in 0..n {
                            // owned atoms see everyone, ghosts only the owned atoms
                            if j == i || (i >= nlocal && j >= nlocal) {
                                continue;
                            }
                            let hh = h(c.typ[i], c.typ[j]);
                            if r2(i, j) < hh * hh {
                                want += c.mass[c.typ[j] as usize] * quartic(r2(i, j), hh, three_d);
                            } else {
                                beyond += 1;
                            }
                        }
                        let got = rho[i];
                        if frozen(i) && (i < nlocal || newton) {
                            let kept = if i < nlocal { c.rho[i] } else { 0.0 };
                            assert_eq!(got, kept, "frozen atom {i} (newton {newton})");
                        } else if i < nlocal || newton {
                            assert_relative_eq!(got, want, max_relative = 1e-13);
                        }
                    }
                    assert!(beyond > 100, "the cloud must have pairs beyond the cutoff ({beyond})");
                }
            }
        }
    }
}
