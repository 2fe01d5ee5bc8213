//! Unit tests of the SPH pair styles: closed forms for two particles, conservation laws on
//! random clouds, and the checks of `pair_coeff` and `init`.

use super::*;
use crate::sph::OwnedList;
use approx::assert_relative_eq;

use crate::sph::lj::lennard_jones_state;
use crate::testing::{half_list, lucy_f, Lcg};
use crate::vec3::{dot, sub};

struct Cloud {
    x: Vec<[f64; 3]>,
    v: Vec<[f64; 3]>,
    rho: Vec<f64>,
    esph: Vec<f64>,
    cv: Vec<f64>,
    typ: Vec<i32>,
    tag: Vec<i32>,
    mass: Vec<f64>,
}

impl Cloud {
    fn random(n: usize, three_d: bool, seed: u64, ntypes: i32) -> Cloud {
        let mut r = Lcg(seed);
        let mut c =
            Cloud { x: vec![], v: vec![], rho: vec![], esph: vec![], cv: vec![], typ: vec![], tag: vec![], mass: vec![0.0] };
        for t in 1..=ntypes {
            c.mass.push(0.8 + 0.3 * t as f64);
        }
        for k in 0..n {
            let z = if three_d { r.next() } else { 0.0 };
            c.x.push([r.next(), r.next(), z]);
            let vz = if three_d { r.next() - 0.5 } else { 0.0 };
            c.v.push([r.next() - 0.5, r.next() - 0.5, vz]);
            c.rho.push(0.95 + 0.1 * r.next());
            c.esph.push(1.0 + r.next());
            c.cv.push(1.0 + 0.5 * r.next());
            c.typ.push(1 + (k as i32 % ntypes));
            c.tag.push(k as i32 + 1);
        }
        c
    }

    fn particles(&self) -> Particles<'_> {
        Particles {
            nlocal: self.x.len(),
            x: &self.x,
            v: &self.v,
            rho: &self.rho,
            esph: &self.esph,
            cv: &self.cv,
            typ: &self.typ,
            tag: &self.tag,
            mass: &self.mass,
        }
    }

    /// All pairs i < j: a half list with every atom owned.
    fn half_list(&self) -> OwnedList {
        half_list(self.x.len())
    }
}

struct Out {
    f: Vec<[f64; 3]>,
    drho: Vec<f64>,
    desph: Vec<f64>,
}

fn eval(pair: &mut SphPair, c: &Cloud, list: &OwnedList, three_d: bool) -> Out {
    let n = c.x.len();
    let mut o = Out { f: vec![[0.0; 3]; n], drho: vec![0.0; n], desph: vec![0.0; n] };
    let mut rates = Rates { f: &mut o.f, drho: &mut o.drho, desph: &mut o.desph };
    let cutsq = pair.cutsq_of_set_pairs();
    pair.compute(&c.particles(), &mut rates, list, &cutsq, three_d, true, VirialRequest::default()).unwrap();
    o
}

fn style(kind: PairKind, ntypes: usize, coeffs: &[&[&str]], settings: &[&str]) -> SphPair {
    let mut p = SphPair::new(kind);
    p.settings(settings).unwrap();
    let mut flags = vec![0; (ntypes + 1) * (ntypes + 1)];
    for c in coeffs {
        p.coeff(ntypes, c, &mut flags).unwrap();
    }
    p.init(None).unwrap();
    p
}

fn two_particles(three_d: bool, approaching: bool) -> Cloud {
    let mut c = Cloud::random(2, three_d, 7, 1);
    c.x = vec![[0.0, 0.0, 0.0], [0.3, 0.2, if three_d { 0.1 } else { 0.0 }]];
    let s = if approaching { 1.0 } else { -1.0 };
    c.v = vec![[0.5 * s, 0.1, 0.0], [-0.2 * s, 0.0, 0.0]];
    c.rho = vec![1010.0, 995.0];
    c
}

/// The Monaghan pair of two particles 0 and 1 of one type in closed form: P/ρ² of each from
/// `p_over_rho2`, the sound speed c0 of both, α and the support h; the pair force on 0 is
/// `scalar` Δx.
struct ClosedPair {
    del: Vec<f64>,
    dvdr: f64,
    fw: f64,
    scalar: f64,
}

fn monaghan_closed_form(c: &Cloud, p_over_rho2: [f64; 2], c0: f64, alpha: f64, h: f64, three_d: bool) -> ClosedPair {
    let del: Vec<f64> = (0..3).map(|k| c.x[0][k] - c.x[1][k]).collect();
    let dv: Vec<f64> = (0..3).map(|k| c.v[0][k] - c.v[1][k]).collect();
    let r2: f64 = del.iter().map(|d| d * d).sum();
    let dvdr: f64 = del.iter().zip(&dv).map(|(a, b)| a * b).sum();
    let fw = lucy_f(r2.sqrt(), h, three_d);
    let pi = if dvdr < 0.0 {
        let mu = h * dvdr / (r2 + 0.01 * h * h);
        -alpha * 2.0 * c0 * mu / (c.rho[0] + c.rho[1])
    } else {
        0.0
    };
    let m = c.mass[1];
    let scalar = -m * m * (p_over_rho2[0] + p_over_rho2[1] + pi) * fw;
    ClosedPair { del, dvdr, fw, scalar }
}

/// Forces, drho and desph of both particles equal the closed form `cp`.
fn assert_pair_rates(o: &Out, c: &Cloud, cp: &ClosedPair) {
    let m = c.mass[1];
    for k in 0..3 {
        assert_relative_eq!(o.f[0][k], cp.scalar * cp.del[k], max_relative = 1e-12, epsilon = 1e-12);
        assert_relative_eq!(o.f[1][k], -cp.scalar * cp.del[k], max_relative = 1e-12, epsilon = 1e-12);
    }
    assert_relative_eq!(o.drho[0], m * cp.dvdr * cp.fw, max_relative = 1e-12);
    assert_relative_eq!(o.drho[1], m * cp.dvdr * cp.fw, max_relative = 1e-12);
    assert_relative_eq!(o.desph[0], -0.5 * cp.scalar * cp.dvdr, max_relative = 1e-12);
    assert_relative_eq!(o.desph[1], -0.5 * cp.scalar * cp.dvdr, max_relative = 1e-12);
}

#[test]
fn taitwater_two_particles_equal_the_closed_form() {
    for three_d in [false, true] {
        for approaching in [true, false] {
            let c = two_particles(three_d, approaching);
            let (rho0, c0, alpha, h) = (1000.0, 10.0, 0.8, 0.5);
            let mut p = style(PairKind::TaitWater, 1, &[&["1", "1", "1000", "10", "0.8", "0.5"]], &[]);
            let o = eval(&mut p, &c, &c.half_list(), three_d);

            let b = c0 * c0 * rho0 / 7.0;
            let pr = |k: usize| b * ((c.rho[k] / rho0).powi(7) - 1.0) / c.rho[k].powi(2);
            let cp = monaghan_closed_form(&c, [pr(0), pr(1)], c0, alpha, h, three_d);
            assert_pair_rates(&o, &c, &cp);
        }
    }
}

#[test]
fn lj_long_range_correction_is_added_once_per_particle() {
    let c = two_particles(true, false); // receding: no artificial viscosity
    let h: f64 = 1.0;
    let mut p = style(PairKind::Lj, 1, &[&["1", "1", "0.5", "1.0"]], &[]);
    let mut c = c;
    c.rho = vec![0.7, 0.65];
    let o = eval(&mut p, &c, &c.half_list(), true);
    let lrc = -11.1701 * (1.0 / h.powi(9) - 1.5 / h.powi(3));
    let pr = |k: usize| lennard_jones_state(c.rho[k], c.esph[k] / c.cv[k]).0 / (c.rho[k] * c.rho[k]) + lrc;
    let del = [-0.3, -0.2, -0.1];
    let r = (0.09f64 + 0.04 + 0.01).sqrt();
    let m = c.mass[1];
    let scalar = -m * m * (pr(0) + pr(1)) * lucy_f(r, h, true);
    for (f, d) in o.f[0].iter().zip(del) {
        assert_relative_eq!(*f, scalar * d, max_relative = 1e-12);
    }
}

/// Σf = 0 (momentum) and Σ f·v + Σ dE/dt = 0 (energy) to round-off, for the rates `o` of the
/// cloud `c`; `what` names the case in failures.
fn assert_conserves(o: &Out, c: &Cloud, what: &str) {
    let n = c.x.len() as f64;
    let fmax = o.f.iter().flat_map(|f| f.iter()).fold(0.0f64, |a, b| a.max(b.abs()));
    assert!(fmax > 0.0, "{what}: no interactions");
    for k in 0..3 {
        let s: f64 = o.f.iter().map(|f| f[k]).sum();
        assert!(s.abs() < 1e-12 * fmax * n, "{what}: sum f[{k}] = {s}");
    }
    let power: f64 = o.f.iter().zip(&c.v).map(|(f, v)| f[0] * v[0] + f[1] * v[1] + f[2] * v[2]).sum();
    let heat: f64 = o.desph.iter().sum();
    let scale: f64 = o.desph.iter().map(|d| d.abs()).sum();
    assert!((power + heat).abs() < 1e-12 * scale, "{what}: power {power} heat {heat}");
}

/// Σf = 0 (momentum) and Σ f·v + Σ dE/dt = 0 (energy) to round-off, on a random cloud.
#[test]
fn force_styles_conserve_momentum_and_energy() {
    let cases: Vec<(PairKind, Vec<Vec<&str>>)> = vec![
        (
            PairKind::TaitWater,
            vec![
                vec!["1", "1", "1.0", "3.0", "0.5", "0.4"],
                vec!["1", "2", "1.1", "2.0", "0.3", "0.35"],
                vec!["2", "2", "1.1", "2.0", "0.2", "0.3"],
            ],
        ),
        (PairKind::TaitWaterMorris, vec![vec!["*", "*", "1.0", "3.0", "0.05", "0.4"]]),
        (PairKind::IdealGas, vec![vec!["*", "*", "0.7", "0.4"]]),
        (PairKind::Lj, vec![vec!["*", "*", "0.7", "0.4"]]),
    ];
    for (three_d, kernel) in [(false, "lucy"), (true, "lucy"), (false, "wendland"), (true, "wendland")] {
        for (kind, coeffs) in &cases {
            let c = Cloud::random(60, three_d, 11, 2);
            let refs: Vec<&[&str]> = coeffs.iter().map(|v| v.as_slice()).collect();
            let mut p = style(*kind, 2, &refs, &["kernel", kernel]);
            let o = eval(&mut p, &c, &c.half_list(), three_d);
            assert_conserves(&o, &c, &format!("{kind:?} 3d={three_d}"));
        }
    }
}

#[test]
fn heat_conduction_conserves_energy_and_flows_downhill() {
    for three_d in [false, true] {
        let c = Cloud::random(50, three_d, 5, 2);
        let mut p = style(PairKind::HeatConduction, 2, &[&["*", "*", "0.1", "0.45"]], &[]);
        let o = eval(&mut p, &c, &c.half_list(), three_d);
        let total: f64 = o.desph.iter().sum();
        let scale: f64 = o.desph.iter().map(|d| d.abs()).sum();
        assert!(scale > 0.0);
        assert!(total.abs() < 1e-13 * scale, "sum desph = {total}");
        // the hottest particle with neighbours loses energy
        let hot = (0..50).max_by(|&a, &b| c.esph[a].partial_cmp(&c.esph[b]).unwrap()).unwrap();
        assert!(o.desph[hot] <= 0.0);
    }
}

/// Morris viscosity decelerates a shear: the viscous part alone removes kinetic energy.
#[test]
fn morris_viscosity_dissipates() {
    let mut c = Cloud::random(40, false, 3, 1);
    c.rho = vec![1.0; 40]; // P = 0: only viscous forces remain
    let mut p = style(PairKind::TaitWaterMorris, 1, &[&["1", "1", "1.0", "3.0", "0.1", "0.5"]], &[]);
    let o = eval(&mut p, &c, &c.half_list(), false);
    let power: f64 = o.f.iter().zip(&c.v).map(|(f, v)| f[0] * v[0] + f[1] * v[1]).sum();
    assert!(power < 0.0, "viscous power {power} must be negative");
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
        let local = (c.x.len(), true);
        assert!(p.rho_sum(&c.x, &c.typ, &c.mass, &mut rho, &list, &cutsq, three_d, local, 4, None).unwrap());
        let expected = m / a.powi(if three_d { 3 } else { 2 });
        assert_relative_eq!(rho[centre], expected, max_relative = 2e-3);
        // nstep = 3: not on step 4
        let p3 = style(PairKind::RhoSum, 1, &[&["1", "1", "0.35"]], &["3"]);
        assert!(!p3.rho_sum(&c.x, &c.typ, &c.mass, &mut rho, &list, &cutsq, three_d, local, 4, None).unwrap());
        // the Wendland C2 kernel sums to the lattice's density too, a little less closely at
        // h = 3.5 a (2.5e-3 in 2D)
        let pw = style(PairKind::RhoSum, 1, &[&["1", "1", "0.35"]], &["1", "kernel", "wendland"]);
        let mut rho_w = vec![0.0; c.x.len()];
        assert!(pw.rho_sum(&c.x, &c.typ, &c.mass, &mut rho_w, &list, &cutsq, three_d, local, 4, None).unwrap());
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
                assert!(p.rho_sum(&c.x, &c.typ, &c.mass, &mut rho, &list, &cutsq, three_d, (nlocal, newton), 2, keep).unwrap());
                let mut beyond = 0;
                #[allow(clippy::needless_range_loop, reason = "i indexes every per-atom array of the cloud")]
                for i in 0..n {
                    let mut want =
                        if i < nlocal { c.mass[c.typ[i] as usize] * quartic(0.0, h(c.typ[i], c.typ[i]), three_d) } else { 0.0 };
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

/// `kernel wendland`: the two-particle forces, drho and desph of sph/taitwater are the Lucy
/// closed form with Wendland's (1/r) dW/dr, −20 C (1 − r/h)³/h², C = 7/(π h²) or 21/(2π h³).
#[test]
fn wendland_two_particles_equal_the_closed_form() {
    for three_d in [false, true] {
        let c = two_particles(three_d, false); // receding: no artificial viscosity
        let h: f64 = 0.5;
        let coeff: &[&str] = &["1", "1", "1000", "10", "0.8", "0.5"];
        let mut pl = style(PairKind::TaitWater, 1, &[coeff], &[]);
        let mut pw = style(PairKind::TaitWater, 1, &[coeff], &["kernel", "wendland"]);
        let (ol, ow) = (eval(&mut pl, &c, &c.half_list(), three_d), eval(&mut pw, &c, &c.half_list(), three_d));
        let r = (0..3).map(|k| (c.x[0][k] - c.x[1][k]).powi(2)).sum::<f64>().sqrt();
        let cw = if three_d { 21.0 / (2.0 * std::f64::consts::PI * h.powi(3)) } else { 7.0 / (std::f64::consts::PI * h * h) };
        let fw = -20.0 * cw * (1.0 - r / h).powi(3) / (h * h);
        let ratio = fw / lucy_f(r, h, three_d);
        for k in 0..3 {
            assert_relative_eq!(ow.f[0][k], ol.f[0][k] * ratio, max_relative = 1e-12, epsilon = 1e-300);
            assert_relative_eq!(ow.f[1][k], ol.f[1][k] * ratio, max_relative = 1e-12, epsilon = 1e-300);
        }
        for a in 0..2 {
            assert_relative_eq!(ow.drho[a], ol.drho[a] * ratio, max_relative = 1e-12);
            assert_relative_eq!(ow.desph[a], ol.desph[a] * ratio, max_relative = 1e-12);
        }
    }
}

#[test]
fn a_state_the_eos_cannot_represent_names_the_atom() {
    let mut c = Cloud::random(3, false, 9, 1);
    c.esph[1] = -1.0;
    c.tag[1] = 42;
    let mut p = style(PairKind::IdealGas, 1, &[&["1", "1", "0.1", "0.5"]], &[]);
    let n = 3;
    let (mut f, mut dr, mut de) = (vec![[0.0; 3]; n], vec![0.0; n], vec![0.0; n]);
    let mut rates = Rates { f: &mut f, drho: &mut dr, desph: &mut de };
    let cutsq = p.cutsq_of_set_pairs();
    let e = p.compute(&c.particles(), &mut rates, &c.half_list(), &cutsq, false, true, VirialRequest::default()).unwrap_err();
    assert!(e.0.contains("pair_style sph/idealgas: atom 42"), "{}", e.0);
    assert!(e.0.contains("esph = -1"), "{}", e.0);
}

#[test]
fn coefficient_errors_name_style_and_argument() {
    let mut p = SphPair::new(PairKind::TaitWater);
    let mut flags = vec![0; 9];
    let e = p.coeff(2, &["1", "1", "1000", "10", "1.0"], &mut flags).unwrap_err();
    assert_eq!(e.0, "pair_style sph/taitwater: pair_coeff expects 6 arguments (I J rho0 c0 viscosity h), got 5");
    let e = p.coeff(2, &["1", "3", "1000", "10", "1.0", "0.1"], &mut flags).unwrap_err();
    assert!(e.0.contains("argument 2 (J) must be an atom type or type range within 1-2, got '3'"), "{}", e.0);
    let e = p.coeff(2, &["1", "1", "1000", "10", "1.0", "0"], &mut flags).unwrap_err();
    assert!(e.0.contains("argument 6 (h) must be a number > 0, got '0'"), "{}", e.0);
    let e = p.coeff(2, &["1", "1", "-1", "10", "1.0", "0.1"], &mut flags).unwrap_err();
    assert!(e.0.contains("(rho0) must be a number > 0"), "{}", e.0);
    let e = p.coeff(2, &["2", "1", "1", "10", "1.0", "0.1"], &mut flags).unwrap_err();
    assert!(e.0.contains("sets no type pair"), "{}", e.0);
    assert!(flags.iter().all(|&f| f == 0));

    // types 1 and 2 interact, but type 2 never got its own rho0 and c0
    p.coeff(2, &["1", "*", "1000", "10", "1.0", "0.1"], &mut flags).unwrap();
    assert_eq!(flags, vec![0, 0, 0, 0, 1, 1, 0, 0, 0]);
    let e = p.init(None).unwrap_err();
    assert!(e.0.contains("type 2 has no rho0 and c0"), "{}", e.0);
    assert!(p.init_one(2, 2).is_err());

    let mut r = SphPair::new(PairKind::RhoSum);
    assert!(r.settings(&["-1"]).unwrap_err().0.contains("(nstep) must be an integer >= 0"));
    let e = r.settings(&[]).unwrap_err().0;
    assert!(e.contains("pair_style expects 1 or 3 arguments (nstep [kernel quartic|wendland]), got 0"), "{e}");
    let mut t = SphPair::new(PairKind::IdealGas);
    let e = t.settings(&["1"]).unwrap_err().0;
    assert!(e.contains("pair_style expects 0 or 2 arguments ([kernel lucy|wendland]), got 1"), "{e}");
}

#[test]
fn kernel_keyword() {
    for kind in PairKind::ALL {
        let mut p = SphPair::new(kind);
        let lead: &[&str] = if kind == PairKind::RhoSum { &["1"] } else { &[] };
        let with = |extra: &[&'static str]| [lead, extra].concat();
        p.settings(&with(&[])).unwrap();
        assert_eq!(p.kernel(), KernelKind::Standard);
        p.settings(&with(&["kernel", "wendland"])).unwrap();
        assert_eq!(p.kernel(), KernelKind::Wendland);
        let standard = if kind == PairKind::RhoSum { "quartic" } else { "lucy" };
        p.settings(&with(&["kernel", standard])).unwrap();
        assert_eq!(p.kernel(), KernelKind::Standard);
        let e = p.settings(&with(&["kernel", "gauss"])).unwrap_err().0;
        assert!(e.contains(&format!("pair_style kernel must be {standard} or wendland, got 'gauss'")), "{e}");
        let e = p.settings(&with(&["kernal", "wendland"])).unwrap_err().0;
        assert!(e.contains("unknown keyword 'kernal' (expected kernel)"), "{e}");
        assert!(e.starts_with(&format!("pair_style {}:", kind.name())), "{e}");
    }
}

#[test]
fn tables_are_mirrored_at_init() {
    let p = style(PairKind::IdealGas, 2, &[&["1", "1", "0.1", "0.5"], &["1", "2", "0.2", "0.6"], &["2", "2", "0.3", "0.7"]], &[]);
    assert_eq!(p.init_one(2, 1).unwrap(), 0.6);
    let cutsq = p.cutsq_of_set_pairs();
    let mass = [0.0, 1.0, 3.0];
    let base = each_style!(&p.0, s => s.base());
    let t = base.tables(&cutsq, &mass, &[], false).unwrap();
    let pc = t.pairs[2 * 3 + 1];
    assert_eq!(pc.param, 0.2);
    assert_eq!(pc.cutsq, 0.36);
    assert_eq!((pc.h, pc.ih, pc.jmass, pc.mimj), (0.6, 1.0 / 0.6, 1.0, 3.0));
    assert_eq!(pc.mred2, 2.0 * 3.0 * 1.0 / 4.0);
    assert!(base.tables(&cutsq[1..], &mass, &[], false).is_err());
    assert!(base.tables(&cutsq, &mass[1..], &[], false).is_err());
}

// ---------------------------------------------------------------------------------------
// sph/nasgliquid

/// pair_coeff words of a water-like NASG liquid in reduced units (P ~ 1, c ~ 10 at ρ ~ 1):
/// I J c0 alpha h Cp Cv gamma Pinf b q qprime.
const NASG_COEFF: [&str; 12] = ["1", "1", "10", "0.8", "0.5", "2.0", "1.5", "1.19", "70", "0.3", "-2", "0.1"];

fn nasg_p(rho: f64, e: f64) -> f64 {
    // the paper's form, with v = 1/ρ: P = (γ − 1)(e − q)/(v − b) − γ P∞
    0.19 * (e + 2.0) / (1.0 / rho - 0.3) - 1.19 * 70.0
}

/// Two particles within h: force, drho and desph equal the Monaghan closed form with P from the
/// NASG EOS and c = c0 in the viscosity, approaching (viscous) and receding, 2D and 3D.
#[test]
fn nasgliquid_two_particles_equal_the_closed_form() {
    for three_d in [false, true] {
        for approaching in [true, false] {
            let mut c = two_particles(three_d, approaching);
            c.rho = vec![1.02, 0.97];
            c.esph = vec![380.0, 420.0];
            let (c0, alpha, h) = (10.0, 0.8, 0.5);
            let mut p = style(PairKind::NasgLiquid, 1, &[&NASG_COEFF], &[]);
            let o = eval(&mut p, &c, &c.half_list(), three_d);

            let m = c.mass[1];
            let pr = |k: usize| nasg_p(c.rho[k], c.esph[k] / m);
            assert!(pr(0) > 0.0 && pr(1) > 0.0);
            let cp = monaghan_closed_form(&c, [pr(0) / c.rho[0].powi(2), pr(1) / c.rho[1].powi(2)], c0, alpha, h, three_d);
            assert_eq!(cp.dvdr < 0.0, approaching);
            assert_pair_rates(&o, &c, &cp);
        }
    }
}

/// Per-type coefficients come from the I range; two types with different EOS conserve
/// momentum and energy like the other force styles.
#[test]
fn nasgliquid_two_types_conserve_momentum_and_energy() {
    let t2 = ["2", "2", "5", "0.3", "0.45", "1.0", "0.7", "1.4", "0", "0", "0", "0"];
    let t12 = ["1", "2", "10", "0.5", "0.4", "2.0", "1.5", "1.19", "70", "0.3", "-2", "0.1"];
    for three_d in [false, true] {
        let mut c = Cloud::random(60, three_d, 13, 2);
        c.esph.iter_mut().for_each(|e| *e *= 250.0);
        let mut p = style(PairKind::NasgLiquid, 2, &[&t12, &t2], &[]);
        let Style::NasgLiquid(s) = &p.0 else { unreachable!() };
        assert_eq!(s.coeffs()[1].n.gamma, 1.19);
        assert_eq!(s.coeffs()[2].n.gamma, 1.4);
        let o = eval(&mut p, &c, &c.half_list(), three_d);
        assert_conserves(&o, &c, &format!("nasgliquid 3d={three_d}"));
    }
}

fn nasg_error(c: &Cloud) -> String {
    let mut p = style(PairKind::NasgLiquid, 1, &[&NASG_COEFF], &[]);
    let n = c.x.len();
    let (mut f, mut dr, mut de) = (vec![[0.0; 3]; n], vec![0.0; n], vec![0.0; n]);
    let mut rates = Rates { f: &mut f, drho: &mut dr, desph: &mut de };
    let cutsq = p.cutsq_of_set_pairs();
    p.compute(&c.particles(), &mut rates, &c.half_list(), &cutsq, false, true, VirialRequest::default()).unwrap_err().0
}

/// ρ at or beyond 1/b, and a negative NASG temperature (e below q + (v − b)P∞, e.g. e < q),
/// end the run naming the atom, its state and the limit.
#[test]
fn nasgliquid_states_outside_the_eos_name_the_atom_and_the_limit() {
    let mut c = Cloud::random(3, false, 9, 1);
    c.esph = vec![400.0; 3];
    c.tag[1] = 42;
    let m = c.mass[1];
    // just below the covolume limit 1/b = 3.333...: fine
    c.rho[1] = 3.3333;
    let mut p = style(PairKind::NasgLiquid, 1, &[&NASG_COEFF], &[]);
    let (mut f, mut dr, mut de) = (vec![[0.0; 3]; 3], vec![0.0; 3], vec![0.0; 3]);
    let cutsq = p.cutsq_of_set_pairs();
    let mut rates = Rates { f: &mut f, drho: &mut dr, desph: &mut de };
    p.compute(&c.particles(), &mut rates, &c.half_list(), &cutsq, false, true, VirialRequest::default()).unwrap();
    c.rho[1] = 1.0 / 0.3;
    let e = nasg_error(&c);
    assert!(e.starts_with("pair_style sph/nasgliquid: atom 42 has a state its equation of state cannot represent (rho = 3.3333333333333335, esph = 400.0): rho must stay below the covolume limit 1/b = 3.3333333333333335"), "{e}");
    c.rho[1] = 5.0;
    assert!(nasg_error(&c).contains("atom 42"));

    // T = 0 at e = q + (v − b) P∞; just below it: negative temperature
    c.rho[1] = 1.0;
    let e_min = -2.0 + (1.0 - 0.3) * 70.0;
    c.esph[1] = m * e_min * (1.0 + 1e-9);
    let mut rates = Rates { f: &mut f, drho: &mut dr, desph: &mut de };
    p.compute(&c.particles(), &mut rates, &c.half_list(), &cutsq, false, true, VirialRequest::default()).unwrap();
    c.esph[1] = m * e_min * (1.0 - 1e-9);
    let e = nasg_error(&c);
    assert!(e.contains("atom 42 has a state its equation of state cannot represent (rho = 1.0"), "{e}");
    assert!(e.contains("its NASG temperature T = -"), "{e}");
    assert!(e.contains("must be at least q + (1/rho - b) Pinf = 47"), "{e}");
    c.esph[1] = m * (-2.0 - 1.0); // e < q
    assert!(nasg_error(&c).contains("its NASG temperature T = -"));
}

/// The values of `compute sph/nasg/atom`: P and T of the group's atoms of NASG types, 0 for
/// the rest, NaN where the EOS is undefined.
#[test]
fn nasgliquid_per_atom_pressure_and_temperature() {
    let p = style(PairKind::NasgLiquid, 2, &[&NASG_COEFF], &[]);
    let mass = [0.0, 2.0, 3.0];
    let typ = [1, 1, 2, 1, 1];
    let rho = [1.1, 0.9, 1.0, 4.0, 1.0];
    let esph = [720.0, 610.0, 100.0, 100.0, 100.0];
    let mask = [1, 1, 1, 1, 0];
    let mut out = [[7.0; 2]; 5];
    p.nasg_atom_values(&mask, 1, &typ, &rho, &esph, &mass, &mut out).unwrap();
    for i in 0..2 {
        let e = esph[i] / 2.0;
        assert_relative_eq!(out[i][0], nasg_p(rho[i], e), max_relative = 1e-13);
        assert_relative_eq!(out[i][1], ((e + 2.0) - (1.0 / rho[i] - 0.3) * 70.0) / 1.5, max_relative = 1e-13);
    }
    assert_eq!(out[2], [0.0; 2]); // type 2 has no NASG coefficients
    assert!(out[3][0].is_nan() && out[3][1].is_nan()); // beyond 1/b
    assert_eq!(out[4], [0.0; 2]); // not in the group
    let t = style(PairKind::TaitWater, 1, &[&["1", "1", "1000", "10", "1.0", "0.1"]], &[]);
    assert!(t.nasg_atom_values(&mask, 1, &typ, &rho, &esph, &mass, &mut out).is_err());
}

#[test]
fn nasgliquid_coefficient_errors_name_the_argument() {
    let mut p = SphPair::new(PairKind::NasgLiquid);
    let mut flags = vec![0; 4];
    let with = |k: usize, w: &'static str| {
        let mut v = NASG_COEFF.to_vec();
        v[k] = w;
        v
    };
    let e = p.coeff(1, &NASG_COEFF[..11], &mut flags).unwrap_err();
    assert_eq!(
        e.0,
        "pair_style sph/nasgliquid: pair_coeff expects 12 arguments (I J c0 alpha h Cp Cv gamma Pinf b q qprime), got 11"
    );
    let cases = [
        (2, "-1", "argument 3 (c0) must be a number >= 0, got '-1'"),
        (3, "x", "argument 4 (alpha) must be a number >= 0, got 'x'"),
        (4, "0", "argument 5 (h) must be a number > 0, got '0'"),
        (5, "0", "argument 6 (Cp) must be a number > 0, got '0'"),
        (6, "-3", "argument 7 (Cv) must be a number > 0, got '-3'"),
        (7, "1", "argument 8 (gamma) must be a number > 1, got '1'"),
        (7, "0.9", "argument 8 (gamma) must be a number > 1, got '0.9'"),
        (8, "-1e5", "argument 9 (Pinf) must be a number >= 0, got '-1e5'"),
        (8, "inf", "argument 9 (Pinf) must be a number >= 0, got 'inf'"),
        (9, "-1e-4", "argument 10 (b) must be a number >= 0, got '-1e-4'"),
        (10, "q", "argument 11 (q) must be a number, got 'q'"),
        (11, "nan", "argument 12 (qprime) must be a number, got 'nan'"),
    ];
    for (k, w, msg) in cases {
        let e = p.coeff(1, &with(k, w), &mut flags).unwrap_err();
        assert!(e.0.starts_with("pair_style sph/nasgliquid: pair_coeff ") && e.0.ends_with(msg), "{}", e.0);
    }
    let e = p.coeff(1, &with(8, "1.7e308"), &mut flags).unwrap_err();
    assert!(e.0.contains("give gamma Pinf beyond double precision"), "{}", e.0);
    assert!(flags.iter().all(|&f| f == 0));

    // types 1 and 2 interact, but type 2 never got its own NASG coefficients
    let mut p = SphPair::new(PairKind::NasgLiquid);
    let mut flags = vec![0; 9];
    let mut w = NASG_COEFF.to_vec();
    w[1] = "*";
    p.coeff(2, &w, &mut flags).unwrap();
    let e = p.init(None).unwrap_err();
    assert!(
        e.0.contains(
            "type 2 has no NASG coefficients c0 Cp Cv gamma Pinf b q qprime (give a pair_coeff whose I range includes 2)"
        ),
        "{}",
        e.0
    );
}

// ---------------------------------------------------------------------------------------
// per-atom viscosity (the `viscosity` command)

fn with_laws(kind: PairKind, ntypes: usize, coeffs: &[&[&str]], laws: &[&str]) -> SphPair {
    let mut p = SphPair::new(kind);
    p.settings(&[]).unwrap();
    let mut flags = vec![0; (ntypes + 1) * (ntypes + 1)];
    for c in coeffs {
        p.coeff(ntypes, c, &mut flags).unwrap();
    }
    let mut r = crate::sph::viscosity::ViscosityRules::new();
    for l in laws {
        r.command(ntypes, &l.split_whitespace().collect::<Vec<_>>()).unwrap();
    }
    p.init(Some(&r)).unwrap();
    p
}

/// `viscosity constant A` in the Morris form is the pair viscosity A, bit for bit.
#[test]
fn morris_constant_law_equals_the_pair_viscosity() {
    for three_d in [false, true] {
        let c = Cloud::random(50, three_d, 21, 2);
        let mut plain = style(PairKind::TaitWaterMorris, 2, &[&["*", "*", "1.0", "3.0", "0.07", "0.4"]], &[]);
        let mut law = with_laws(PairKind::TaitWaterMorris, 2, &[&["*", "*", "1.0", "3.0", "0.5", "0.4"]], &["constant 0.07"]);
        assert!(law.uses_atom_viscosity() && !plain.uses_atom_viscosity());
        let (a, b) = (eval(&mut plain, &c, &c.half_list(), three_d), eval(&mut law, &c, &c.half_list(), three_d));
        assert_eq!(a.f, b.f);
        assert_eq!(a.desph, b.desph);
        assert_eq!(a.drho, b.drho);
    }
}

/// `viscosity constant A` reads no temperature: at esph = 0 (T = 0) it still is the pair
/// viscosity A (an isothermal Tait liquid).
#[test]
fn constant_law_at_zero_energy_equals_the_pair_viscosity() {
    for three_d in [false, true] {
        let mut c = Cloud::random(50, three_d, 23, 2);
        c.esph.iter_mut().for_each(|e| *e = 0.0);
        let mut plain = style(PairKind::TaitWaterMorris, 2, &[&["*", "*", "1.0", "3.0", "0.07", "0.4"]], &[]);
        let mut law = with_laws(PairKind::TaitWaterMorris, 2, &[&["*", "*", "1.0", "3.0", "0.5", "0.4"]], &["constant 0.07"]);
        let (a, b) = (eval(&mut plain, &c, &c.half_list(), three_d), eval(&mut law, &c, &c.half_list(), three_d));
        assert_eq!(a.f, b.f);
        assert_eq!(a.desph, b.desph);
    }
}

/// Monaghan form with per-atom μ: α_ij = (4/h)(μ_i/(c_i ρ_i) + μ_j/(c_j ρ_j)) (paper Eq. 13, 19).
#[test]
fn monaghan_per_atom_alpha_equals_the_closed_form() {
    for three_d in [false, true] {
        let mut c = two_particles(three_d, true);
        c.esph = vec![300.0, 360.0];
        c.cv = vec![1.0, 1.2];
        let (rho0, c0, h) = (1000.0, 10.0, 0.5);
        let (c1, c2) = (1.83e-4, 1879.9);
        let mut p = with_laws(PairKind::TaitWater, 1, &[&["1", "1", "1000", "10", "0.8", "0.5"]], &["Arrhenius 1.83e-4 1879.9"]);
        let o = eval(&mut p, &c, &c.half_list(), three_d);
        let mu = |k: usize| c1 * (c2 / (c.esph[k] / c.cv[k])).exp();
        let alpha = 4.0 / h * (mu(0) / (c0 * c.rho[0]) + mu(1) / (c0 * c.rho[1]));
        let b = c0 * c0 * rho0 / 7.0;
        let pr = |k: usize| b * ((c.rho[k] / rho0).powi(7) - 1.0) / c.rho[k].powi(2);
        let cp = monaghan_closed_form(&c, [pr(0), pr(1)], c0, alpha, h, three_d);
        assert!(cp.dvdr < 0.0);
        for k in 0..3 {
            assert_relative_eq!(o.f[0][k], cp.scalar * cp.del[k], max_relative = 1e-12, epsilon = 1e-15);
        }
    }
}

/// Per-type laws (liquid Arrhenius, gas Sutherland) keep the pair forces equal and opposite
/// and the energy balance; pairs with a type without a law keep the pair viscosity.
#[test]
fn per_type_laws_conserve_momentum_and_energy() {
    for kind in [PairKind::TaitWater, PairKind::TaitWaterMorris, PairKind::IdealGas] {
        for three_d in [false, true] {
            let mut c = Cloud::random(60, three_d, 13, 3);
            for k in 0..60 {
                c.esph[k] = 280.0 + 60.0 * (k as f64 / 60.0);
            }
            let coeffs: Vec<&[&str]> = if kind == PairKind::IdealGas {
                vec![&["*", "*", "0.2", "0.4"]]
            } else {
                vec![&["*", "*", "1.0", "3.0", "0.05", "0.4"]]
            };
            let mut p = with_laws(kind, 3, &coeffs, &["arrhenius 1.83e-4 1879.9 type 1", "sutherland 1.458e-6 110.4 type 2"]);
            let o = eval(&mut p, &c, &c.half_list(), three_d);
            assert_conserves(&o, &c, &format!("{kind:?} with laws, 3d={three_d}"));
            // the laws change the answer against the pair viscosity alone
            let mut plain = style(kind, 3, &coeffs, &[]);
            assert_ne!(eval(&mut plain, &c, &c.half_list(), three_d).f, o.f);
        }
    }
}

#[test]
fn an_atom_outside_its_law_is_named_with_its_temperature() {
    let mut c = Cloud::random(10, false, 2, 1);
    c.esph[4] = -3.0;
    let mut p = with_laws(PairKind::TaitWaterMorris, 1, &[&["1", "1", "1.0", "3.0", "0.05", "0.4"]], &["arrhenius 1 1"]);
    let n = c.x.len();
    let (mut f, mut d, mut e) = (vec![[0.0; 3]; n], vec![0.0; n], vec![0.0; n]);
    let mut rates = Rates { f: &mut f, drho: &mut d, desph: &mut e };
    let cutsq = p.cutsq_of_set_pairs();
    let err = p
        .compute(&c.particles(), &mut rates, &c.half_list(), &cutsq, false, true, VirialRequest::default())
        .unwrap_err()
        .to_string();
    assert!(err.contains("atom 5") && err.contains("T = esph/cv = -") && err.contains("Arrhenius"), "{err}");
    // a ghost (beyond nlocal) is its owner's to report
    let mut parts = c.particles();
    parts.nlocal = 4;
    let mut list = c.half_list();
    list.atoms.truncate(4);
    let mut rates = Rates { f: &mut f, drho: &mut d, desph: &mut e };
    p.compute(&parts, &mut rates, &list, &cutsq, false, true, VirialRequest::default()).unwrap();
}

/// With zero viscosity on every type pair the loops drop the viscous term (`Inviscid`): the
/// forces, drho and desph must equal the general loop's, which evaluates the term as zeros.
#[test]
fn inviscid_loops_equal_the_viscous_loops_at_zero_viscosity() {
    let cases: [(PairKind, &[&str]); 4] = [
        (PairKind::TaitWater, &["*", "*", "1.0", "10", "0.0", "0.45"]),
        (PairKind::TaitWaterMorris, &["*", "*", "1.0", "10", "0.0", "0.45"]),
        (PairKind::IdealGas, &["*", "*", "0.0", "0.45"]),
        (PairKind::Lj, &["*", "*", "0.0", "0.45"]),
    ];
    for three_d in [false, true] {
        for (kind, coeff) in cases {
            let mut p = style(kind, 2, &[coeff], &[]);
            let c = Cloud::random(50, three_d, 11, 2);
            let list = c.half_list();
            let got = eval(&mut p, &c, &list, three_d);
            let parts = c.particles();
            let n = c.x.len();
            let mut want = Out { f: vec![[0.0; 3]; n], drho: vec![0.0; n], desph: vec![0.0; n] };
            let mut r = Rates { f: &mut want.f, drho: &mut want.drho, desph: &mut want.desph };
            let cutsq = p.cutsq_of_set_pairs();
            match &mut p.0 {
                Style::TaitWater(s) => s.compute_viscous(&parts, &mut r, &list, &cutsq, three_d),
                Style::TaitWaterMorris(s) => s.compute_viscous(&parts, &mut r, &list, &cutsq, three_d),
                Style::IdealGas(s) => s.compute_viscous(&parts, &mut r, &list, &cutsq, three_d),
                Style::Lj(s) => s.compute_viscous(&parts, &mut r, &list, &cutsq, three_d),
                _ => unreachable!(),
            }
            .unwrap();
            assert!(got.f.iter().any(|f| f[0] != 0.0), "{kind:?}: no force");
            assert_eq!(got.f, want.f, "{kind:?} forces (3D {three_d})");
            assert_eq!(got.drho, want.drho, "{kind:?} drho");
            assert_eq!(got.desph, want.desph, "{kind:?} desph");
        }
    }
}
