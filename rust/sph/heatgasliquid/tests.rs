//! Unit tests of `sph/heatgasliquid`: the temperature laws, the two means, closed forms for two
//! particles, conservation on random clouds, equality with `sph/heatconduction` for one liquid
//! phase, the time-step estimate, and the argument and state checks.

use super::*;
use crate::sph::pair::{PairKind, SphPair, VirialRequest};
use crate::sph::{OwnedList, Rates};
use approx::assert_relative_eq;

use crate::testing::{half_list, lucy_f, Lcg};

struct Cloud {
    x: Vec<[f64; 3]>,
    rho: Vec<f64>,
    esph: Vec<f64>,
    typ: Vec<i32>,
    tag: Vec<i32>,
    mass: Vec<f64>,
}

impl Cloud {
    /// `n` particles in the unit square or cube, types 1..=ntypes in turn, energies in [e_lo, e_lo + 1).
    fn random(n: usize, three_d: bool, seed: u64, ntypes: i32, e_lo: f64) -> Cloud {
        let mut r = Lcg(seed);
        let mut c = Cloud { x: vec![], rho: vec![], esph: vec![], typ: vec![], tag: vec![], mass: vec![0.0] };
        for t in 1..=ntypes {
            c.mass.push(0.7 + 0.3 * t as f64);
        }
        for k in 0..n {
            let z = if three_d { r.next() } else { 0.0 };
            c.x.push([r.next(), r.next(), z]);
            c.rho.push(0.8 + 0.4 * r.next());
            c.esph.push(e_lo + r.next());
            c.typ.push(1 + (k as i32 % ntypes));
            c.tag.push(k as i32 + 1);
        }
        c
    }

    fn particles(&self) -> Particles<'_> {
        Particles {
            nlocal: self.x.len(),
            x: &self.x,
            v: &[],
            rho: &self.rho,
            esph: &self.esph,
            cv: &[],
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

/// A style with no coefficients, as the registry makes it.
fn new() -> HeatGasLiquid {
    <HeatGasLiquid as PairStyle>::new(STYLE.into())
}

/// One compute, which adds only to `desph`.
fn exchange<L: NeighborList>(
    p: &mut HeatGasLiquid,
    parts: &Particles,
    desph: &mut [f64],
    list: &L,
    cutsq: &[f64],
    three_d: bool,
    newton: bool,
) -> Result<()> {
    let n = desph.len();
    let (mut f, mut drho) = (vec![[0.0; 3]; n], vec![0.0; n]);
    let mut rates = Rates { f: &mut f, drho: &mut drho, desph };
    p.compute(parts, &mut rates, &Scene { list, cutsq, three_d, newton }, VirialRequest::default())?;
    assert!(f.iter().all(|f| *f == [0.0; 3]) && drho.iter().all(|d| *d == 0.0), "a heat style changes only desph");
    Ok(())
}

/// The estimate from per-type smallest densities and masses.
fn estimate(p: &HeatGasLiquid, rho_min: &[f64], mass: &[f64], three_d: bool) -> Option<DtEstimate> {
    p.dt_estimate(&p.sides(rho_min, mass), three_d)
}

/// The warning from per-type smallest densities and masses.
fn warning(p: &HeatGasLiquid, rho_min: &[f64], mass: &[f64], dt: f64, three_d: bool) -> Option<String> {
    p.dt_warning(&p.sides(rho_min, mass), dt, three_d)
}

fn cutsq_of(p: &HeatGasLiquid) -> Vec<f64> {
    p.base().table.cutsq_of_set_pairs()
}

fn style(settings: &[&str], ntypes: usize, coeffs: &[&[&str]]) -> HeatGasLiquid {
    let mut p = new();
    p.settings(settings, ntypes).unwrap();
    let mut flags = vec![0; (ntypes + 1) * (ntypes + 1)];
    for c in coeffs {
        p.coeff(ntypes, c, &mut flags).unwrap();
    }
    p.init(None).unwrap();
    p
}

fn eval(p: &mut HeatGasLiquid, c: &Cloud, three_d: bool) -> Vec<f64> {
    let mut desph = vec![0.0; c.x.len()];
    let cutsq = cutsq_of(p);
    exchange(p, &c.particles(), &mut desph, &c.half_list(), &cutsq, three_d, true).unwrap();
    desph
}

// liquid types 1, gas type 2: kappa_l 0.6, T_l0 300, E_l0 2, Cp_l 0.01; kappa_g 0.05
const TWO_PHASES: [&str; 9] = ["liquid", "1", "0.6", "300", "2.0", "0.01", "gas", "2", "0.05"];

fn with(extra: &[&'static str]) -> Vec<&'static str> {
    TWO_PHASES.iter().copied().chain(extra.iter().copied()).collect()
}

#[test]
fn temperature_laws() {
    // Eq. 10: T_l0 at E_l0, slope 1/Cp_l
    assert_eq!(liquid_temperature(2.0, 300.0, 2.0, 0.01), 300.0);
    assert_relative_eq!(liquid_temperature(2.5, 300.0, 2.0, 0.01), 350.0, max_relative = 1e-15);
    assert_relative_eq!(liquid_temperature(1.0, 300.0, 2.0, 0.01), 200.0, max_relative = 1e-15);
    // Eq. 11 with the paper's constants: a gas of specific energy R T/(M (γ − 1)) is at T
    let (m, t) = (3.0e-6, 373.15);
    let e = m * DEFAULT_GAS_CONSTANT * t / (DEFAULT_MOLAR_MASS * (DEFAULT_GAMMA - 1.0));
    assert_relative_eq!(gas_temperature(e, m, 18.0, 1.4, 8314.33), t, max_relative = 1e-14);
    // linear in E/m
    assert_relative_eq!(gas_temperature(2.0 * e, 2.0 * m, 18.0, 1.4, 8314.33), t, max_relative = 1e-14);
    let g = Gas { kappa: 1.0, gamma: 1.4, molar_mass: 18.0, gas_constant: 8314.33 };
    assert_relative_eq!(g.specific_heat(), 8314.33 / (18.0 * 0.4), max_relative = 1e-15);
}

#[test]
fn the_two_means() {
    assert_eq!(Arithmetic::conductance(0.6, 0.05), 0.65);
    assert_relative_eq!(Harmonic::conductance(0.6, 0.05), 4.0 * 0.6 * 0.05 / 0.65, max_relative = 1e-15);
    // equal conductivities: both give 2κ
    for k in [1e-3, 0.6, 7.0] {
        assert_relative_eq!(Arithmetic::conductance(k, k), 2.0 * k, max_relative = 1e-15);
        assert_relative_eq!(Harmonic::conductance(k, k), 2.0 * k, max_relative = 1e-15);
    }
    // symmetric to the last bit (exact conservation), harmonic never above arithmetic
    let mut r = Lcg(3);
    for _ in 0..1000 {
        let (a, b) = (r.next() * 10.0 + 1e-6, r.next() * 1e-2 + 1e-9);
        assert_eq!(Harmonic::conductance(a, b), Harmonic::conductance(b, a));
        assert_eq!(Arithmetic::conductance(a, b), Arithmetic::conductance(b, a));
        assert!(Harmonic::conductance(a, b) <= Arithmetic::conductance(a, b));
        // harmonic is bounded by 4 min(κ): the poorer conductor limits the flux
        assert!(Harmonic::conductance(a, b) <= 4.0 * a.min(b) * (1.0 + 1e-15));
    }
}

/// A liquid and a gas particle: desph = ∓ m_l m_g/(ρ_l ρ_g) K (T_l − T_g) F(r), in both orders
/// of the list, 2D and 3D, both means.
#[test]
fn liquid_gas_pair_equals_the_closed_form() {
    let (h, m_l, m_g, rho_l, rho_g) = (0.5, 1.0e-3, 2.0e-6, 1000.0, 0.6);
    let (e_l, e_g) = (2.3, 5.0e-4);
    let (kl, kg) = (0.6, 0.05);
    for three_d in [false, true] {
        for mean in ["arithmetic", "harmonic"] {
            for liquid_first in [true, false] {
                let mut p = style(&with(&["mean", mean]), 2, &[&["*", "*", "0.5"]]);
                let (tl, tg) = (1usize, 2usize);
                let order = if liquid_first { [tl, tg] } else { [tg, tl] };
                let mut c = Cloud::random(0, three_d, 1, 2, 0.0);
                c.mass = vec![0.0, m_l, m_g];
                for (k, &t) in order.iter().enumerate() {
                    c.x.push(if k == 0 { [0.0, 0.0, 0.0] } else { [0.21, -0.13, if three_d { 0.1 } else { 0.0 }] });
                    c.typ.push(t as i32);
                    c.rho.push(if t == tl { rho_l } else { rho_g });
                    c.esph.push(if t == tl { e_l } else { e_g });
                    c.tag.push(k as i32 + 1);
                }
                let d = eval(&mut p, &c, three_d);
                let t_l = 300.0 + (e_l - 2.0) / 0.01;
                let t_g = 18.0 * 0.4 * (e_g / m_g) / 8314.33;
                let r = (0.21f64 * 0.21 + 0.13 * 0.13 + if three_d { 0.01 } else { 0.0 }).sqrt();
                let k = if mean == "arithmetic" { kl + kg } else { 4.0 * kl * kg / (kl + kg) };
                let de_l = m_l * m_g / (rho_l * rho_g) * k * (t_l - t_g) * lucy_f(r, h, three_d);
                let (il, ig) = if liquid_first { (0, 1) } else { (1, 0) };
                assert!(t_l > t_g && de_l < 0.0, "the warmer liquid loses energy");
                assert_relative_eq!(d[il], de_l, max_relative = 1e-13);
                assert_relative_eq!(d[ig], -de_l, max_relative = 1e-13);
            }
        }
    }
}

/// Σ desph = 0 to round-off, and heat flows from warm to cold (Σ desph_i T_i ≤ 0), on random
/// clouds of two liquid types and a gas type, both means, 2D and 3D.
#[test]
fn random_clouds_conserve_energy_and_flow_downhill() {
    let settings = ["liquid", "1*2", "0.6", "1.0", "1.0", "0.5", "gas", "3", "0.05", "R", "0.72", "molar_mass", "1.0"];
    for three_d in [false, true] {
        for mean in ["arithmetic", "harmonic"] {
            let s: Vec<&str> = settings.iter().copied().chain(["mean", mean]).collect();
            let mut p = style(&s, 3, &[&["1", "*", "0.45"], &["2", "2", "0.4"], &["2", "3", "0.35"], &["3", "3", "0.5"]]);
            let c = Cloud::random(80, three_d, 17, 3, 0.5);
            let d = eval(&mut p, &c, three_d);
            let total: f64 = d.iter().sum();
            let scale: f64 = d.iter().map(|v| v.abs()).sum();
            assert!(scale > 0.0);
            assert!(total.abs() < 1e-14 * scale, "3d={three_d} {mean}: sum desph = {total} of {scale}");
            // p.temp holds T − T_l0: Σ desph (T − T_l0) = Σ desph T
            let flow: f64 = d.iter().zip(&p.temp).map(|(de, t)| de * t).sum();
            assert!(flow < 0.0, "Σ desph T = {flow} must be negative");
            assert!(p.temp.iter().all(|t| t.is_finite() && *t > -1.0));
        }
    }
}

/// One liquid phase, equal masses and densities: the exchange is `sph/heatconduction` with
/// D = κ m/(ρ C_p,l): (m²/ρ²) 2κ (E_i − E_j)/C_p = 2 m²/(2m) (2ρ/ρ²) D (E_i − E_j), with
/// either kernel (the same `kernel` keyword on both styles).
#[test]
fn one_liquid_phase_is_heat_conduction() {
    for (three_d, kernel) in [(false, "lucy"), (true, "lucy"), (false, "wendland"), (true, "wendland")] {
        let (kappa, cp, rho) = (0.3, 0.7, 1.1);
        let mut c = Cloud::random(70, three_d, 23, 1, 1.0);
        c.mass = vec![0.0, 0.9, 0.9];
        c.rho = vec![rho; c.x.len()];
        let ks = kappa.to_string();
        let cps = cp.to_string();
        let mut p =
            style(&["liquid", "1", &ks, "1.0", "1.0", &cps, "gas", "2", "0.05", "kernel", kernel], 2, &[&["*", "*", "0.4"]]);
        let ours = eval(&mut p, &c, three_d);
        // the liquid alone (no gas phase invented): type 1 only
        let mut alone = style(&["kernel", kernel, "liquid", "1*2", &ks, "1.0", "1.0", &cps], 2, &[&["*", "*", "0.4"]]);
        assert_eq!(eval(&mut alone, &c, three_d), ours);
        let d = kappa * c.mass[1] / (rho * cp);
        let mut hc = SphPair::new(PairKind::HeatConduction);
        hc.settings(&["kernel", kernel], 0).unwrap();
        let mut flags = vec![0; 9];
        hc.coeff(2, &["*", "*", &d.to_string(), "0.4"], &mut flags).unwrap();
        hc.init(None).unwrap();
        let n = c.x.len();
        let (mut f, mut dr, mut theirs) = (vec![[0.0; 3]; n], vec![0.0; n], vec![0.0; n]);
        let mut rates = Rates { f: &mut f, drho: &mut dr, desph: &mut theirs };
        let parts = c.particles();
        let cutsq = hc.cutsq_of_set_pairs();
        hc.compute(
            &parts,
            &mut rates,
            &Scene { list: &c.half_list(), cutsq: &cutsq, three_d, newton: true },
            VirialRequest::default(),
        )
        .unwrap();
        let scale = theirs.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        assert!(scale > 0.0);
        for k in 0..n {
            assert!((ours[k] - theirs[k]).abs() < 1e-13 * scale, "{kernel} atom {k}: {} vs {}", ours[k], theirs[k]);
        }
    }
    // the kernels differ
    let mut c = Cloud::random(70, false, 23, 1, 1.0);
    c.mass = vec![0.0, 0.9, 0.9];
    let with = |k: &str| {
        eval(&mut style(&["liquid", "1*2", "0.3", "1.0", "1.0", "0.7", "kernel", k], 2, &[&["*", "*", "0.4"]]), &c, false)
    };
    assert_ne!(with("lucy"), with("wendland"));
    let e = parse_settings(&["liquid", "1", "0.3", "1.0", "1.0", "0.7", "kernel", "gauss"], 1).unwrap_err().0;
    assert!(e.ends_with("pair_style argument 8 (kernel) must be lucy or wendland, got 'gauss'"), "{e}");
}

/// Pairs beyond the cutoff LAMMPS set (0 for type pairs a hybrid style does not map here) and
/// types without a set pair do not take part.
#[test]
fn only_the_pairs_lammps_maps_interact() {
    let mut p = style(&TWO_PHASES, 2, &[&["1", "1", "0.5"], &["1", "2", "0.5"]]);
    let mut c = Cloud::random(3, false, 5, 2, 1.0);
    c.x = vec![[0.0; 3], [0.1, 0.0, 0.0], [0.2, 0.0, 0.0]];
    c.typ = vec![1, 2, 2];
    let mut desph = vec![0.0; 3];
    let mut cutsq = cutsq_of(&p);
    cutsq[3 + 2] = 0.0; // hybrid: 1-2 mapped elsewhere
    cutsq[2 * 3 + 1] = 0.0;
    exchange(&mut p, &c.particles(), &mut desph, &c.half_list(), &cutsq, false, true).unwrap();
    assert_eq!(desph, vec![0.0; 3]);
}

#[test]
fn time_step_estimate() {
    // one liquid type: 0.1 ρ (Cp/m) h²/κ
    let p = style(&TWO_PHASES, 2, &[&["1", "1", "0.5"]]);
    let mass = [0.0, 2.0, 1.0];
    let mut rho = vec![f64::INFINITY; 3];
    rho[1] = 1000.0;
    let e = estimate(&p, &rho, &mass, false).unwrap();
    assert_relative_eq!(e.dt, 0.1 * 1000.0 * (0.01 / 2.0) * 0.25 / 0.6, max_relative = 1e-15);
    assert_eq!((e.itype, e.jtype), (1, 1));
    assert!(warning(&p, &rho, &mass, 0.99 * e.dt, false).is_none());
    let w = warning(&p, &rho, &mass, 1.01 * e.dt, false).unwrap();
    assert!(w.starts_with("pair_style sph/heatgasliquid: timestep"), "{w}");
    assert!(w.contains(&g6(e.dt)) && w.contains("dt < 0.1 rho c h^2/kappa") && w.contains("by a factor 1.01"), "{w}");
    // 3D: the measured bound is 0.946 of 0.1 rho c h^2/kappa on a lattice (h = 2 dx): 0.09
    let e3 = estimate(&p, &rho, &mass, true).unwrap();
    assert_relative_eq!(e3.dt, 0.9 * e.dt, max_relative = 1e-15);
    assert!(warning(&p, &rho, &mass, 0.95 * e.dt, true).unwrap().contains("dt < 0.09 rho c h^2/kappa"));
    assert_eq!(
        (g6(0.0104167), g6(123456.7), g6(1.5e-7), g6(2.0)),
        ("0.0104167".into(), "123457".into(), "1.5e-7".into(), "2".into())
    );
    // no atoms: no estimate
    assert!(estimate(&p, &[f64::INFINITY; 3], &mass, false).is_none());

    // liquid next to gas: the gas side with K/2; the arithmetic mean makes it much smaller
    let coeffs: &[&[&str]] = &[&["*", "*", "0.5"]];
    let rho = [f64::INFINITY, 1000.0, 0.6];
    let mass = [0.0, 1e-3, 6e-7];
    let cg = 8314.33 / (18.0 * 0.4);
    let ar = estimate(&style(&TWO_PHASES, 2, coeffs), &rho, &mass, false).unwrap();
    let hm = estimate(&style(&with(&["mean", "harmonic"]), 2, coeffs), &rho, &mass, false).unwrap();
    assert_eq!((ar.itype, ar.jtype), (2, 1));
    assert_relative_eq!(ar.dt, 0.1 * 0.6 * cg * 0.25 / (0.5 * 0.65), max_relative = 1e-14);
    assert_relative_eq!(hm.dt, 0.1 * 0.6 * cg * 0.25 / (2.0 * 0.6 * 0.05 / 0.65), max_relative = 1e-14);
    assert!(ar.dt < hm.dt);
    let w = warning(&style(&TWO_PHASES, 2, coeffs), &rho, &mass, 1e3, false).unwrap();
    assert!(w.contains("type 2 (gas) next to type 1 (liquid), K_ij/2 with mean arithmetic"), "{w}");
}

#[test]
fn settings_errors_name_the_argument() {
    let err = |w: &[&str], ntypes: usize| new().settings(w, ntypes).unwrap_err().0;
    let s = |edit: &[(usize, &'static str)]| {
        let mut v: Vec<&str> = TWO_PHASES.to_vec();
        for &(k, w) in edit {
            v[k] = w;
        }
        v
    };
    assert_eq!(
        err(&TWO_PHASES[..8], 2),
        "pair_style sph/heatgasliquid: pair_style 'gas' (argument 7) needs 2 values (Gtypes kappa_g), got 1"
    );
    assert!(err(&TWO_PHASES[..5], 2)
        .contains("pair_style 'liquid' (argument 1) needs 5 values (Ltypes kappa_l T_l0 E_l0 Cp_l), got 4"));
    assert_eq!(
        err(&[], 2),
        "pair_style sph/heatgasliquid: pair_style needs a liquid or a gas phase, or both ([liquid Ltypes kappa_l T_l0 \
         E_l0 Cp_l] [gas Gtypes kappa_g] [gamma g] [molar_mass M] [R R] [mean arithmetic|harmonic] [kernel lucy|wendland], with at least one phase)"
    );
    assert!(err(&s(&[(6, "vapour")]), 2)
        .contains("argument 7 must be liquid, gas or a keyword (gamma, molar_mass, R, mean or kernel), got 'vapour'"));
    // a phase or keyword given twice is refused, not the last one taken
    assert_eq!(
        err(&with(&["gamma", "1.3", "gamma", "1.5"]), 2),
        "pair_style sph/heatgasliquid: pair_style keyword 'gamma' is given twice (arguments 10 and 12): give it once"
    );
    assert!(err(&with(&["gas", "2", "0.1"]), 2).contains("keyword 'gas' is given twice (arguments 7 and 10)"));
    assert!(err(&with(&["mean", "harmonic", "mean", "harmonic"]), 2).contains("keyword 'mean' is given twice"));
    // the gas law's keywords need a gas
    assert!(err(&["liquid", "1", "0.6", "300", "2.0", "0.01", "molar_mass", "0.018"], 2)
        .contains("keyword 'molar_mass' (argument 7) sets the gas's temperature law, but there is no gas phase"));
    assert_eq!(
        err(&s(&[(2, "0")]), 2),
        "pair_style sph/heatgasliquid: pair_style argument 3 (kappa_l) must be a number > 0, got '0'"
    );
    assert!(err(&s(&[(8, "-0.1")]), 2).contains("argument 9 (kappa_g) must be a number > 0, got '-0.1'"));
    assert!(err(&s(&[(5, "0.0")]), 2).contains("argument 6 (Cp_l) must be a number > 0, got '0.0'"));
    assert!(err(&s(&[(3, "hot")]), 2).contains("argument 4 (T_l0) must be a number, got 'hot'"));
    assert!(err(&s(&[(4, "nan")]), 2).contains("argument 5 (E_l0) must be a number, got 'nan'"));
    assert!(err(&s(&[(1, "x")]), 2).contains("argument 2 (Ltypes) must be an atom type or type range within 1-2, got 'x'"));
    assert!(err(&s(&[(7, "3")]), 2).contains("argument 8 (Gtypes) must be an atom type or type range within 1-2, got '3'"));
    // before the box: only the form is checked
    assert!(err(&s(&[(7, "2*1")]), 0).contains("argument 8 (Gtypes) must be an atom type or type range, got '2*1'"));
    assert_eq!(
        err(&s(&[(7, "1*2")]), 2),
        "pair_style sph/heatgasliquid: type 1 is in both phases (liquid types 1, gas types 1*2)"
    );
    assert!(err(&with(&["gamma", "1.0"]), 2).contains("argument 11 (gamma) must be a number > 1, got '1.0'"));
    assert!(err(&with(&["gamma", "0.5"]), 2).contains("argument 11 (gamma) must be a number > 1, got '0.5'"));
    assert!(err(&with(&["gamma", "x"]), 2).contains("argument 11 (gamma) must be a number, got 'x'"));
    assert!(err(&with(&["mean", "arithmetic", "molar_mass", "0"]), 2)
        .contains("argument 13 (molar_mass) must be a number > 0, got '0'"));
    assert!(err(&with(&["R", "-8314"]), 2).contains("argument 11 (R) must be a number > 0, got '-8314'"));
    assert!(err(&with(&["mean", "geometric"]), 2).contains("argument 11 (mean) must be arithmetic or harmonic, got 'geometric'"));
    assert!(err(&with(&["mean"]), 2).contains("pair_style keyword 'mean' (argument 10) needs a value"));
    assert!(err(&with(&["gamma", "1.3", "cv", "1"]), 2)
        .contains("argument 12 must be liquid, gas or a keyword (gamma, molar_mass, R, mean or kernel), got 'cv'"));
    assert!(err(&with(&["R", "1e300", "molar_mass", "1e-10"]), 2).contains("beyond double precision"));

    // defaults, and keywords in any order, the last one winning
    let st = parse_settings(&TWO_PHASES, 2).unwrap();
    assert_eq!(st.gas, Some(Gas { kappa: 0.05, gamma: 1.4, molar_mass: 18.0, gas_constant: 8314.33 }));
    assert_eq!(st.mean, MeanKind::Arithmetic);
    assert_eq!(st.liquid, Some(Liquid { kappa: 0.6, t0: 300.0, e0: 2.0, cp: 0.01 }));
    let st = parse_settings(&with(&["mean", "harmonic", "R", "8.314", "gamma", "1.3", "molar_mass", "0.018"]), 0).unwrap();
    assert_eq!(st.gas, Some(Gas { kappa: 0.05, gamma: 1.3, molar_mass: 0.018, gas_constant: 8.314 }));
    assert_eq!(st.mean, MeanKind::Harmonic);
    // either phase alone, and the phases in either order
    let st = parse_settings(&TWO_PHASES[..6], 2).unwrap();
    assert_eq!((st.gas, st.gtypes), (None, None));
    let st = parse_settings(&["gas", "1*2", "0.05", "gamma", "1.67"], 2).unwrap();
    assert_eq!((st.liquid, st.gas.unwrap().gamma), (None, 1.67));
    let swapped = ["gas", "2", "0.05", "liquid", "1", "0.6", "300", "2.0", "0.01"];
    let (a, b) = (parse_settings(&swapped, 2).unwrap(), parse_settings(&TWO_PHASES, 2).unwrap());
    assert_eq!((a.liquid, a.gas), (b.liquid, b.gas));
}

#[test]
fn coeff_and_init_errors() {
    // pair_style before the box (ntypes 0): the type ranges are checked at the first pair_coeff
    let mut p = new();
    p.settings(&["liquid", "1", "0.6", "300", "2", "0.01", "gas", "4", "0.05"], 0).unwrap();
    let mut flags = vec![0; 16];
    let e = p.coeff(3, &["1", "1", "0.5"], &mut flags).unwrap_err();
    assert!(e.0.contains("pair_style argument 8 (Gtypes) must be an atom type or type range within 1-3, got '4'"), "{}", e.0);

    let mut p = new();
    p.settings(&["liquid", "1", "0.6", "300", "2", "0.01", "gas", "2", "0.05"], 0).unwrap();
    let e = p.coeff(3, &["*", "*", "0.5"], &mut flags).unwrap_err();
    assert_eq!(
        e.0,
        "pair_style sph/heatgasliquid: pair_coeff * * includes type 3, which is in neither phase \
         (liquid types 1, gas types 2); every type the style acts on must be liquid or gas"
    );
    assert!(flags.iter().all(|&f| f == 0), "nothing set by a rejected line");
    let e = p.coeff(3, &["1", "2"], &mut flags).unwrap_err();
    assert_eq!(e.0, "pair_style sph/heatgasliquid: pair_coeff expects 3 arguments (I J h), got 2");
    assert!(p.coeff(3, &["1", "2", "0"], &mut flags).unwrap_err().0.contains("argument 3 (h) must be a number > 0, got '0'"));
    assert!(p.coeff(3, &["2", "1", "1"], &mut flags).unwrap_err().0.contains("sets no type pair"));
    assert!(p.coeff(3, &["1", "4", "1"], &mut flags).unwrap_err().0.contains("argument 2 (J) must be an atom type"));
    p.coeff(3, &["1", "2", "0.5"], &mut flags).unwrap();
    assert_eq!(flags[4 + 2], 1);
    // a type outside both phases may exist when no pair names it
    p.init(None).unwrap();
    assert_eq!(p.base().init_one(2, 1).unwrap(), 0.5);
    assert!(p.base().init_one(1, 1).unwrap_err().0.contains("pair coefficients for types 1 1 are not set"));
    // pair_style again, now without a phase for type 2: caught at init
    p.settings(&["liquid", "1", "0.6", "300", "2", "0.01", "gas", "3", "0.05"], 3).unwrap();
    let e = p.init(None).unwrap_err();
    assert!(e.0.contains("types 1 and 2 interact, but type 2, which is in neither phase"), "{}", e.0);

    let mut q = new();
    q.settings(&TWO_PHASES, 2).unwrap();
    assert!(q.init(None).unwrap_err().0.contains("no pair_coeff given"));
}

#[test]
fn a_temperature_out_of_range_names_the_atom() {
    let mut p = style(&TWO_PHASES, 2, &[&["*", "*", "0.5"]]);
    let run = |p: &mut HeatGasLiquid, c: &Cloud| {
        let mut desph = vec![0.0; c.x.len()];
        let cutsq = cutsq_of(p);
        exchange(p, &c.particles(), &mut desph, &c.half_list(), &cutsq, false, true)
    };
    let mut c = Cloud::random(4, false, 9, 2, 2.0);
    c.tag = vec![11, 12, 13, 14];
    // liquid: T = 300 + (E − 2)/0.01 < 0 for E < −1
    c.esph[2] = -1.5;
    let e = run(&mut p, &c).unwrap_err();
    assert_eq!(
        e.0,
        "pair_style sph/heatgasliquid: atom 13 (liquid, type 1) has temperature T = -50.0 (esph = -1.5); \
         the temperature must be finite and >= 0"
    );
    // gas: T < 0 for E < 0
    c.esph[2] = 2.5;
    c.esph[1] = -1e-3;
    assert!(run(&mut p, &c).unwrap_err().0.contains("atom 12 (gas, type 2) has temperature T = -"));
    c.esph[1] = f64::INFINITY;
    assert!(run(&mut p, &c).unwrap_err().0.contains("atom 12 (gas, type 2) has temperature T = inf"));
    c.esph[1] = 1.0;
    c.rho[3] = 0.0;
    assert!(run(&mut p, &c).unwrap_err().0.contains("atom 14 has density rho = 0.0; SPH needs a finite rho > 0"));
    c.rho[3] = 1.0;
    run(&mut p, &c).unwrap();
    // a ghost atom is checked by its owner, not here
    let mut g = Cloud::random(4, false, 9, 2, 2.0);
    g.esph[3] = -1e9;
    let mut desph = vec![0.0; 4];
    let cutsq = cutsq_of(&p);
    let mut parts = g.particles();
    parts.nlocal = 3;
    exchange(&mut p, &parts, &mut desph, &g.half_list(), &cutsq, false, false).unwrap();
}

/// A type outside the only phase stays an error; the gas alone exchanges heat too.
#[test]
fn one_phase_alone() {
    let mut p = new();
    p.settings(&["liquid", "1", "0.6", "300", "2", "0.01"], 2).unwrap();
    let mut flags = vec![0; 9];
    let e = p.coeff(2, &["*", "*", "0.5"], &mut flags).unwrap_err();
    assert!(e.0.contains("includes type 2, which is in neither phase (liquid types 1, gas types none)"), "{}", e.0);
    let mut g = style(&["gas", "*", "0.05"], 2, &[&["*", "*", "0.5"]]);
    let c = Cloud::random(30, false, 3, 2, 1.0);
    let d = eval(&mut g, &c, false);
    assert!(d.iter().any(|v| *v != 0.0));
    assert!(d.iter().sum::<f64>().abs() < 1e-12 * d.iter().fold(0.0f64, |a, b| a.max(b.abs())));
}
