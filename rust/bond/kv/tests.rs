//! Unit tests of `bond_style kv`: closed-form values, the spring as the gradient of the energy,
//! the dashpot's sign and dissipation, conservation of momentum, the b = 0 limit against
//! `bond_style harmonic`'s arithmetic, the tallies, `single()`, and the coefficient checks.

use super::*;
use crate::bond::{EvTally, NoTally};
use approx::assert_relative_eq;

use crate::testing::Lcg;

fn style(nbondtypes: usize, lines: &[&[&str]]) -> KelvinVoigt {
    let mut s = KelvinVoigt::new();
    let mut flags = vec![0; nbondtypes + 1];
    for l in lines {
        s.coeff(nbondtypes, l, &mut flags).unwrap();
    }
    s
}

fn coeff_err(nbondtypes: usize, words: &[&str]) -> String {
    let mut flags = vec![0; nbondtypes + 1];
    KelvinVoigt::new().coeff(nbondtypes, words, &mut flags).unwrap_err().0
}

/// A ring of `n` atoms on a perturbed circle with random velocities, two bond types.
struct Ring {
    x: Vec<[f64; 3]>,
    v: Vec<[f64; 3]>,
    bonds: Vec<[i32; 3]>,
}

fn ring(n: usize, seed: u64) -> Ring {
    let mut r = Lcg(seed);
    let radius = n as f64 / (2.0 * std::f64::consts::PI);
    let x = (0..n)
        .map(|k| {
            let phi = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
            let d = r.vec3(0.2);
            [radius * phi.cos() + d[0], radius * phi.sin() + d[1], d[2]]
        })
        .collect();
    let v = (0..n).map(|_| r.vec3(2.0)).collect();
    let bonds = (0..n).map(|k| [k as i32, ((k + 1) % n) as i32, 1 + (k % 2) as i32]).collect();
    Ring { x, v, bonds }
}

fn forces(s: &KelvinVoigt, x: &[[f64; 3]], v: &[[f64; 3]], bonds: &[[i32; 3]]) -> Vec<[f64; 3]> {
    let mut f = vec![[0.0; 3]; x.len()];
    s.compute(&BondAtoms { nlocal: x.len(), x, v, tag: &[] }, &mut f, bonds, true, &mut NoTally).unwrap();
    f
}

fn energy(s: &KelvinVoigt, x: &[[f64; 3]], bonds: &[[i32; 3]]) -> f64 {
    let mut e = 0.0;
    let mut f = vec![[0.0; 3]; x.len()];
    let mut t = EvTally { nlocal: x.len(), newton: true, energy: Some(&mut e), virial: None, eatom: None, vatom: None };
    let still = vec![[0.0; 3]; x.len()];
    s.compute(&BondAtoms { nlocal: x.len(), x, v: &still, tag: &[] }, &mut f, bonds, true, &mut t).unwrap();
    e
}

/// K = 100, r0 = 1, b = 0.5 and two atoms at Δx = (0.9, 1.2, 0), Δv = (0.6, 0.2, 0.2).
fn two_atoms() -> (KelvinVoigt, [[f64; 3]; 2], [[f64; 3]; 2]) {
    let s = style(1, &[&["1", "100", "1.0", "0.5"]]);
    (s, [[0.9, 1.2, 0.0], [0.0, 0.0, 0.0]], [[0.5, 0.4, 0.2], [-0.1, 0.2, 0.0]])
}

#[test]
fn two_atoms_equal_the_closed_form() {
    // Δx = (0.9, 1.2, 0): r = 1.5; Δv = (0.6, 0.2, 0.2): ṙ = 0.78/1.5 = 0.52
    let (s, x, v) = two_atoms();
    let f = forces(&s, &x, &v, &[[0, 1, 1]]);
    // fbond = −(2·100·0.5 + 0.5·0.52)/1.5 = −66.84
    let fbond = -100.26 / 1.5;
    assert_relative_eq!(f[0][0], fbond * 0.9, max_relative = 1e-14);
    assert_relative_eq!(f[0][1], fbond * 1.2, max_relative = 1e-14);
    assert_eq!(f[0][2], 0.0);
    assert_eq!(f[1], [-f[0][0], -f[0][1], -f[0][2]]);
    assert_relative_eq!(energy(&s, &x, &[[0, 1, 1]]), 25.0, max_relative = 1e-14);
    // compressed and approaching: both terms push apart
    let x = [[0.3, 0.4, 0.0], [0.0, 0.0, 0.0]];
    let v = [[-0.3, -0.4, 0.0], [0.0, 0.0, 0.0]]; // ṙ = −0.5
    let f = forces(&s, &x, &v, &[[0, 1, 1]]);
    assert_relative_eq!(f[0][0], (100.0 + 0.25) / 0.5 * 0.3, max_relative = 1e-14);
    assert_relative_eq!(energy(&s, &x, &[[0, 1, 1]]), 25.0, max_relative = 1e-14);
}

#[test]
fn spring_force_is_minus_the_gradient_of_the_energy() {
    let s = style(2, &[&["1", "37.5", "1.3", "2.0"], &["2", "80", "0.7", "0.0"]]);
    let ring = ring(12, 3);
    let still = vec![[0.0; 3]; ring.x.len()]; // no relative motion: spring only
    let f = forces(&s, &ring.x, &still, &ring.bonds);
    let h = 1e-6;
    for a in 0..ring.x.len() {
        for k in 0..3 {
            let mut xp = ring.x.clone();
            let mut xm = ring.x.clone();
            xp[a][k] += h;
            xm[a][k] -= h;
            let de = (energy(&s, &xp, &ring.bonds) - energy(&s, &xm, &ring.bonds)) / (2.0 * h);
            assert_relative_eq!(f[a][k], -de, max_relative = 1e-7, epsilon = 1e-6);
        }
    }
}

#[test]
fn dashpot_opposes_the_rate_of_extension_and_only_dissipates() {
    let s = style(1, &[&["1", "10", "1.0", "3.0"]]);
    // at rest length: only the dashpot acts, against ṙ
    let x = [[1.0, 0.0, 0.0], [0.0, 0.0, 0.0]];
    for (vx, sign) in [(0.4, -1.0), (-0.4, 1.0)] {
        let f = forces(&s, &x, &[[vx, 0.7, 0.0], [0.0, 0.0, 0.0]], &[[0, 1, 1]]);
        assert_eq!(f[0][0], sign * 3.0 * 0.4);
        assert_eq!(f[0][1], 0.0, "motion across the bond is not damped");
    }
    // Σ F·v = −Σ_bonds (dE_spring/dt + b ṙ²) on a random ring
    let s = style(2, &[&["1", "10", "1.0", "3.0"], &["2", "25", "1.2", "0.5"]]);
    let ring = ring(16, 5);
    let f = forces(&s, &ring.x, &ring.v, &ring.bonds);
    let power: f64 = f.iter().zip(&ring.v).map(|(f, v)| dot(*f, *v)).sum();
    let (mut spring_rate, mut dissipation) = (0.0, 0.0);
    for &[i, j, t] in &ring.bonds {
        let c = s.coefficients(t as usize).unwrap();
        let del = sub(ring.x[i as usize], ring.x[j as usize]);
        let r = dot(del, del).sqrt();
        let rdot = dot(del, sub(ring.v[i as usize], ring.v[j as usize])) / r;
        spring_rate += 2.0 * c.k * (r - c.r0) * rdot;
        dissipation += c.b * rdot * rdot;
    }
    assert!(dissipation > 0.0);
    assert_relative_eq!(power, -(spring_rate + dissipation), max_relative = 1e-12);
}

#[test]
fn forces_sum_to_zero() {
    let s = style(2, &[&["*", "50", "1.0", "4.0"]]);
    let ring = ring(40, 9);
    let f = forces(&s, &ring.x, &ring.v, &ring.bonds);
    let fmax = f.iter().flat_map(|f| f.iter()).fold(0.0f64, |a, b| a.max(b.abs()));
    assert!(fmax > 1.0);
    for k in 0..3 {
        let sum: f64 = f.iter().map(|f| f[k]).sum();
        assert!(sum.abs() < 1e-14 * fmax * 40.0, "sum f[{k}] = {sum}");
    }
}

/// `bond_style harmonic`'s arithmetic, transcribed from its formula.
fn harmonic_fbond_and_energy(k: f64, r0: f64, del: [f64; 3]) -> (f64, f64) {
    let rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
    let r = rsq.sqrt();
    let dr = r - r0;
    let rk = k * dr;
    (if r > 0.0 { -2.0 * rk / r } else { 0.0 }, rk * dr)
}

#[test]
fn without_dashpot_it_is_harmonic_bit_for_bit() {
    let s = style(2, &[&["1", "37.5", "1.3", "0"], &["2", "80.123", "0.7", "0.0"]]);
    let ring = ring(30, 21);
    let f = forces(&s, &ring.x, &ring.v, &ring.bonds);
    let mut fh = vec![[0.0; 3]; ring.x.len()];
    let mut eh = 0.0;
    for &[i, j, t] in &ring.bonds {
        let c = s.coefficients(t as usize).unwrap();
        let del = sub(ring.x[i as usize], ring.x[j as usize]);
        let (fbond, e) = harmonic_fbond_and_energy(c.k, c.r0, del);
        for k in 0..3 {
            fh[i as usize][k] += del[k] * fbond;
            fh[j as usize][k] -= del[k] * fbond;
        }
        eh += e;
    }
    for (a, b) in f.iter().zip(&fh) {
        for k in 0..3 {
            assert_eq!(a[k].to_bits(), b[k].to_bits());
        }
    }
    assert_eq!(energy(&s, &ring.x, &ring.bonds).to_bits(), eh.to_bits());
}

#[test]
fn newton_off_leaves_ghosts_alone_and_tallies_halves() {
    let (s, x, v) = two_atoms();
    let atoms = BondAtoms { nlocal: 1, x: &x, v: &v, tag: &[] }; // atom 1 is a ghost
    let (mut e, mut g, mut ea, mut va) = (0.0, [0.0; 6], vec![0.0; 2], vec![[0.0; 6]; 2]);
    let mut f = vec![[0.0; 3]; 2];
    let mut t = EvTally {
        nlocal: 1,
        newton: false,
        energy: Some(&mut e),
        virial: Some(&mut g),
        eatom: Some(&mut ea),
        vatom: Some(&mut va),
    };
    s.compute(&atoms, &mut f, &[[0, 1, 1]], false, &mut t).unwrap();
    assert_eq!(f[1], [0.0; 3]);
    assert!(f[0][0] != 0.0);
    let fbond = -100.26 / 1.5;
    assert_relative_eq!(e, 12.5, max_relative = 1e-14);
    assert_relative_eq!(g[0], 0.5 * fbond * 0.81, max_relative = 1e-14);
    assert_relative_eq!(g[3], 0.5 * fbond * 1.08, max_relative = 1e-14);
    assert_relative_eq!(ea[0], 12.5, max_relative = 1e-14);
    assert_eq!(ea[1], 0.0);
    assert_eq!(va[1], [0.0; 6]);
    assert_relative_eq!(va[0][1], 0.5 * fbond * 1.44, max_relative = 1e-14);
}

#[test]
fn tallies_do_not_change_forces() {
    let s = style(2, &[&["1*2", "50", "1.0", "4.0"]]);
    let ring = ring(20, 13);
    let n = ring.x.len();
    let plain = forces(&s, &ring.x, &ring.v, &ring.bonds);
    let (mut e, mut g, mut ea, mut va) = (0.0, [0.0; 6], vec![0.0; n], vec![[0.0; 6]; n]);
    let mut f = vec![[0.0; 3]; n];
    let mut t = EvTally {
        nlocal: n,
        newton: true,
        energy: Some(&mut e),
        virial: Some(&mut g),
        eatom: Some(&mut ea),
        vatom: Some(&mut va),
    };
    s.compute(&BondAtoms { nlocal: n, x: &ring.x, v: &ring.v, tag: &[] }, &mut f, &ring.bonds, true, &mut t).unwrap();
    assert_eq!(f, plain);
    assert_relative_eq!(ea.iter().sum::<f64>(), e, max_relative = 1e-14);
    for k in 0..6 {
        assert_relative_eq!(va.iter().map(|a| a[k]).sum::<f64>(), g[k], max_relative = 1e-12, epsilon = 1e-12);
    }
    // virial = Σ_atoms x ⊗ f for a bonded system without periodic images
    let wxx: f64 = ring.x.iter().zip(&f).map(|(x, f)| x[0] * f[0]).sum();
    let wxy: f64 = ring.x.iter().zip(&f).map(|(x, f)| x[0] * f[1]).sum();
    assert_relative_eq!(g[0], wxx, max_relative = 1e-10);
    assert_relative_eq!(g[3], wxy, max_relative = 1e-10);
}

#[test]
fn single_returns_what_compute_applies() {
    let (s, x, v) = two_atoms();
    let f = forces(&s, &x, &v, &[[0, 1, 1]]);
    let del = sub(x[0], x[1]);
    let (e, fbond) = s.single(1, dot(del, del), Some((del, sub(v[0], v[1])))).unwrap();
    assert_relative_eq!(e, 25.0, max_relative = 1e-14);
    assert_eq!(f[0][0], del[0] * fbond);
    assert_eq!(f[0][1], del[1] * fbond);
    // bond_write: the "atoms" are not at the distance asked about, so spring only
    let (e, fbond) = s.single(1, 4.0, Some((del, sub(v[0], v[1])))).unwrap();
    assert_eq!(e, 100.0);
    assert_eq!(fbond, -100.0);
    assert_eq!(s.single(1, 4.0, None).unwrap(), (100.0, -100.0));
    assert!(s.single(2, 1.0, None).unwrap_err().0.contains("bond type 2 is not set"));
}

#[test]
fn bond_coeff_errors_name_the_style_and_the_argument() {
    let number = |n: usize, name: &str, got: &str| {
        format!("bond_style kv: bond_coeff argument {n} ({name}) must be a number >= 0, got '{got}'")
    };
    let cases = [
        (&["1", "100", "1.0"][..], "bond_style kv: bond_coeff expects 4 arguments (N K r0 b), got 3".to_string()),
        (&["1", "x", "1.0", "0.5"], number(2, "K", "x")),
        (&["1", "-1", "1.0", "0.5"], number(2, "K", "-1")),
        (&["1", "1", "1.0q", "0.5"], number(3, "r0", "1.0q")),
        (&["1", "1", "1.0", "-0.5"], number(4, "b", "-0.5")),
        (&["1", "1", "1.0", "nan"], number(4, "b", "nan")),
        (
            &["3", "1", "1.0", "0.5"],
            "bond_style kv: bond_coeff argument 1 (N) must be a bond type or type range within 1-2, got '3'".to_string(),
        ),
    ];
    for (words, want) in cases {
        assert_eq!(coeff_err(2, words), want, "bond_coeff {words:?}");
    }
    assert!(coeff_err(2, &["0", "1", "1.0", "0.5"]).contains("argument 1 (N)"));
    assert!(coeff_err(2, &["2*1", "1", "1.0", "0.5"]).contains("got '2*1'"));
}

#[test]
fn bond_coeff_ranges_set_types_and_flags() {
    let mut s = KelvinVoigt::new();
    let mut flags = vec![0; 5];
    s.coeff(4, &["2*3", "1", "2", "3"], &mut flags).unwrap();
    assert_eq!(flags, vec![0, 0, 1, 1, 0]);
    assert_eq!(s.coefficients(2), Some(KvCoeff { k: 1.0, r0: 2.0, b: 3.0 }));
    assert_eq!(s.coefficients(1), None);
    assert!(s.init(true).is_ok(), "unset types are LAMMPS' check (hybrid sub-styles own some)");
    s.coeff(4, &["*", "5", "1", "0"], &mut flags).unwrap();
    assert_eq!(flags, vec![0, 1, 1, 1, 1]);
    s.coeff(4, &["4*", "6", "1", "0.25"], &mut flags).unwrap();
    s.coeff(4, &["*1", "7", "1", "0"], &mut flags).unwrap();
    assert_eq!(s.coefficients(1).unwrap().k, 7.0);
    assert_eq!(s.coefficients(4).unwrap().b, 0.25);
    assert!(s.init(true).is_ok());
    let e = s.init(false).unwrap_err().0;
    assert!(e.contains("bond type 4 (b = 0.25)") && e.contains("comm_modify vel yes"), "{e}");
    // without dashpots, no ghost velocities are needed
    let s = style(2, &[&["*", "5", "1", "0"]]);
    assert!(s.init(false).is_ok());
}

#[test]
fn restart_coefficients_are_checked() {
    let mut s = KelvinVoigt::new();
    let c = [KvCoeff { k: 1.0, r0: 2.0, b: 0.0 }, KvCoeff { k: 3.0, r0: 0.5, b: 0.1 }];
    s.set_all(&c).unwrap();
    assert_eq!(s.coefficients(2), Some(c[1]));
    assert!(s.init(true).is_ok());
    let bad = [KvCoeff { k: 1.0, r0: 2.0, b: -1.0 }];
    assert!(s.set_all(&bad).unwrap_err().0.contains("bond type 1"));
    let bad = [KvCoeff { k: f64::NAN, r0: 2.0, b: 0.0 }];
    assert!(s.set_all(&bad).is_err());
}

#[test]
fn bad_bond_list_entries_are_errors_not_crashes() {
    let s = style(1, &[&["1", "1", "1", "1"]]);
    let x = [[0.0; 3]; 2];
    let mut f = vec![[0.0; 3]; 2];
    let atoms = BondAtoms { nlocal: 2, x: &x, v: &x, tag: &[] };
    for bad in [[0, 2, 1], [0, 1, 2], [-1, 1, 1], [0, 1, 0]] {
        assert!(s.compute(&atoms, &mut f, &[bad], true, &mut NoTally).is_err(), "{bad:?}");
    }
    let no_v = BondAtoms { nlocal: 2, x: &x, v: &[], tag: &[] };
    assert!(s.compute(&no_v, &mut f, &[[0, 1, 1]], true, &mut NoTally).unwrap_err().0.contains("velocities"));
}

/// A K whose spring force overflows at any stretch is refused at bond_coeff; a force or energy
/// that overflows during a run names the bond's atoms instead of spreading NaN.
#[test]
fn overflowing_bonds_are_refused_or_named() {
    let mut s = KelvinVoigt::new();
    let mut flags = vec![0; 2];
    let e = s.coeff(1, &["1", "1e308", "1.0", "0.0"], &mut flags).unwrap_err().0;
    assert!(e.contains("bond_coeff K = 1e308 is beyond double precision"), "{e}");
    assert_eq!(flags, [0, 0]);
    let s = style(1, &[&["1", "1e300", "1.0", "0.0"]]);
    let x = [[0.0; 3], [1e9, 0.0, 0.0], [2e9, 0.0, 0.0]];
    let mut f = vec![[0.0; 3]; 3];
    let atoms = BondAtoms { nlocal: 3, x: &x, v: &x, tag: &[7, 8, 9] };
    // 2K (r - r0) = 2e300 * 1e9 overflows for both bonds: the first in the list is named
    let e = s.compute(&atoms, &mut f, &[[1, 2, 1], [0, 1, 1]], true, &mut NoTally).unwrap_err().0;
    assert!(e.contains("the bond of type 1 between atom 8 and atom 9 has a force |F| = inf"), "{e}");
    // a stretch the double can hold
    let x = [[0.0; 3], [1.5, 0.0, 0.0], [3.0, 0.0, 0.0]];
    let atoms = BondAtoms { nlocal: 3, x: &x, v: &x, tag: &[7, 8, 9] };
    s.compute(&atoms, &mut f, &[[1, 2, 1]], true, &mut NoTally).unwrap();
}

/// The time-step warning names the spring's and the dashpot's stability limits it exceeds.
#[test]
fn time_step_limits_of_spring_and_dashpot() {
    let s = style(2, &[&["1", "100", "1.0", "0.0"], &["2", "1", "1.0", "20"]]);
    let mass = [f64::INFINITY, 1.0, 1.0];
    // spring: sqrt(m/K) = 0.1 (type 1); dashpot: m/b = 0.05 (type 2)
    assert_eq!(s.dt_warning(&mass, 0.04), None);
    let w = s.dt_warning(&mass, 0.06).unwrap();
    assert!(w.contains("the dashpot limit dt < m/b = 0.05 (bond type 2: b = 20, m = 1) by a factor 1.2"), "{w}");
    assert!(!w.contains("spring"), "{w}");
    let w = s.dt_warning(&mass, 0.2).unwrap();
    assert!(w.contains("the spring limit dt < 2/omega0 = sqrt(m/K) = 0.1 (bond type 1: K = 100, m = 1) by a factor 2"), "{w}");
    // a bond type no atom carries has no limit
    assert_eq!(s.dt_warning(&[f64::INFINITY; 3], 10.0), None);
}
