//! Tests of the NASG equation of state against values computed independently: from the
//! published liquid-water parameters (Le Métayer & Saurel 2016, physics.md) through the
//! thermal form P(v, T) = (γ − 1) C_v T/(v − b) − P∞ and the caloric form
//! e(v, T) = q + C_v T + (v − b) P∞ (the temperature formula solved for e), which share no
//! code path with `nasg_pressure`; and pinned numbers computed with 40-digit decimal
//! arithmetic outside this crate.

use super::*;
use crate::sph::base::{AtomSelection, PairStyle};
use crate::sph::cloud::*;
use crate::sph::idealgas::ideal_gas_state;
use crate::sph::pair::PairCompute;
use approx::assert_relative_eq;

/// Liquid water, ECOGEN's NASG set (physics.md).
const WATER: NasgParams =
    NasgParams { gamma: 1.19, p_inf: 7.028e8, b: 6.61e-4, q: -1_177_788.0, q_prime: 0.0, cv: 3610.0, cp: 4295.9 };
/// The other water set of physics.md (ρ ≈ 997 kg/m³, c ≈ 1500 m/s at 300 K and 1 bar).
const WATER_997: NasgParams = NasgParams { p_inf: 6.2178e8, b: 6.7212e-4, ..WATER };

/// The rounding a pressure evaluated by the EOS (or by the reference forms) can carry at
/// density ρ: a few ulps of the largest term, γP∞ (cancelled against the thermal term), or of
/// P itself, amplified by 1/(1 − bρ) near the covolume, where v − b itself cancels.
fn p_tol(p: f64, rho: f64, n: &NasgParams) -> f64 {
    8.0 * f64::EPSILON * (n.gamma * n.p_inf + p.abs()) / (1.0 - n.b * rho)
}

/// e of the state (ρ, T), from T = (e − q)/C_v − (v − b) P∞/C_v.
fn energy_of(rho: f64, t: f64, n: &NasgParams) -> f64 {
    n.q + n.cv * t + (1.0 / rho - n.b) * n.p_inf
}

#[test]
#[allow(clippy::excessive_precision, reason = "the pinned values carry the digits the reference computation printed")]
fn water_at_pinned_states() {
    // (T, ρ, e, P, c), evaluated in 40-digit decimal arithmetic from the formulas of physics.md
    let pinned = [
        (300.0, 997.0, 145575.94423269809, -101149213.89042856, 1451.2150781847185),
        (300.0, 1048.5, 110952.09175011922, 102165.39633773862, 1612.1628095407752),
        (350.0, 1020.0, 310180.80784313725, 48830855.178341212, 1640.6407161615482),
        (450.0, 900.0, 763050.08888888889, -17069316.218217724, 1496.0561570576607),
        (300.0, 1400.0, -57338.8, 3158835388.7399464, 6633.2395577032152),
    ];
    for (t, rho, e, p, c) in pinned {
        assert_relative_eq!(energy_of(rho, t, &WATER), e, max_relative = 1e-14);
        let got = nasg_pressure(rho, e, &WATER);
        assert!((got - p).abs() <= p_tol(p, rho, &WATER), "P({rho}, {e}) = {got}, expected {p}");
        assert_relative_eq!(nasg_temperature(rho, e, &WATER), t, max_relative = 1e-13);
        assert_relative_eq!(nasg_sound_speed(rho, e, &WATER), c, max_relative = 1e-12);
    }
}

/// P, T and c over a grid of states against the thermal and caloric forms.
#[test]
fn water_grid_matches_thermal_and_caloric_forms() {
    for n in [WATER, WATER_997] {
        for t in [280.0, 300.0, 373.15, 450.0, 600.0] {
            for rho in [700.0, 900.0, 997.0, 1050.0, 1300.0, 1450.0] {
                let v = 1.0 / rho;
                let e = energy_of(rho, t, &n);
                let p_thermal = (n.gamma - 1.0) * n.cv * t / (v - n.b) - n.p_inf;
                let c_thermal = v / (v - n.b) * (n.gamma * (n.gamma - 1.0) * n.cv * t).sqrt();
                let p = nasg_pressure(rho, e, &n);
                assert!((p - p_thermal).abs() <= p_tol(p_thermal, rho, &n), "T {t} rho {rho}: P {p} vs {p_thermal}");
                assert_relative_eq!(nasg_temperature(rho, e, &n), t, max_relative = 1e-12);
                assert_relative_eq!(nasg_sound_speed(rho, e, &n), c_thermal, max_relative = 1e-11);
            }
        }
    }
}

/// physics.md: the second water set gives ρ ≈ 997 kg/m³ and c ≈ 1500 m/s at 300 K and 1 bar.
#[test]
fn second_water_set_is_water_at_ambient_conditions() {
    let n = WATER_997;
    // solve P(ρ, T = 300) = 1e5 for v: v − b = (γ − 1) C_v T/(P + P∞)
    let v = n.b + (n.gamma - 1.0) * n.cv * 300.0 / (1e5 + n.p_inf);
    let rho = 1.0 / v;
    assert!((rho - 997.0).abs() < 1.0, "rho = {rho}");
    let e = energy_of(rho, 300.0, &n);
    assert!((nasg_pressure(rho, e, &n) - 1e5).abs() < 1e-3);
    let c = nasg_sound_speed(rho, e, &n);
    assert!((c - 1500.0).abs() < 5.0, "c = {c}");
}

/// c² is the isentropic derivative ∂P/∂ρ at constant s, along which de = (P/ρ²) dρ
/// (central difference, so the curvature of the isentrope cancels to O(δ²)).
#[test]
fn sound_speed_is_the_isentropic_derivative() {
    for (t, rho) in [(300.0, 997.0), (350.0, 1100.0), (500.0, 800.0)] {
        let e = energy_of(rho, t, &WATER);
        let p = nasg_pressure(rho, e, &WATER);
        let d = 1e-3;
        let de = p / (rho * rho) * d;
        let dp = (nasg_pressure(rho + d, e + de, &WATER) - nasg_pressure(rho - d, e - de, &WATER)) / (2.0 * d);
        let c = nasg_sound_speed(rho, e, &WATER);
        assert_relative_eq!(c * c, dp, max_relative = 1e-6);
    }
}

/// b = 0, P∞ = 0, q = 0, γ = 1.4: the ideal gas of `sph/idealgas`, P = 0.4 ρ e, T = e/C_v,
/// and the adiabatic sound speed c² = γ P/ρ (upstream's style uses sqrt(0.4 e) instead).
#[test]
fn ideal_gas_limit() {
    let n = NasgParams { gamma: 1.4, p_inf: 0.0, b: 0.0, q: 0.0, q_prime: 0.0, cv: 2.5, cp: 3.5 };
    for (rho, esph, mass) in [(1.0, 2.5, 1.0), (0.37, 0.81, 0.125), (12.0, 3e3, 7.0)] {
        let e = esph / mass;
        let p = nasg_pressure(rho, e, &n);
        assert_relative_eq!(p, 0.4 * rho * e, max_relative = 1e-15);
        assert_relative_eq!(p / (rho * rho), ideal_gas_state(rho, esph, mass).0, max_relative = 1e-15);
        assert_relative_eq!(nasg_temperature(rho, e, &n), e / 2.5, max_relative = 1e-15);
        assert_relative_eq!(nasg_sound_speed(rho, e, &n), (1.4 * p / rho).sqrt(), max_relative = 1e-15);
    }
}

/// Toward ρ = 1/b the pressure grows without bound, as (γ − 1)(e − q)/(v − b), and stays
/// finite below it; at and beyond it the form has no physical meaning (the pair style stops).
#[test]
fn pressure_diverges_at_the_covolume() {
    let n = WATER;
    let e = energy_of(1000.0, 300.0, &n);
    let limit = 1.0 / n.b;
    let mut last = f64::NEG_INFINITY;
    for k in 1..=12 {
        let rho = limit * (1.0 - 10f64.powi(-k));
        let p = nasg_pressure(rho, e, &n);
        assert!(p.is_finite() && p > last, "rho {rho}: P {p} after {last}");
        let v_minus_b = 1.0 / rho - n.b;
        assert_relative_eq!(p + n.gamma * n.p_inf, (n.gamma - 1.0) * (e - n.q) / v_minus_b, max_relative = 1e-3);
        last = p;
    }
    assert!(last > 1e18);
}

/// e below q: T < 0 and P < −γ P∞; more generally T < 0 exactly where P < −P∞ and c² < 0.
#[test]
fn energy_below_q_is_negative_temperature() {
    let n = WATER;
    for rho in [900.0, 1000.0, 1200.0] {
        let e = n.q - 1.0;
        assert!(nasg_temperature(rho, e, &n) < 0.0);
        assert!(nasg_pressure(rho, e, &n) < -n.gamma * n.p_inf);
        assert!(nasg_sound_speed(rho, e, &n).is_nan());
        // the boundary T = 0 is P = −P∞, c = 0
        let e0 = energy_of(rho, 0.0, &n);
        assert!((nasg_pressure(rho, e0, &n) + n.p_inf).abs() <= p_tol(n.p_inf, rho, &n));
        assert!(nasg_temperature(rho, e0, &n).abs() < 1e-9);
    }
}

/// Large P∞ (1e9 Pa) and a small isentropic density perturbation: the change of pressure the
/// EOS returns is c² Δρ to first order, with a rounding error of a few ulps of γP∞ (the
/// cancellation the form itself has) and no more.
#[test]
fn large_p_inf_resolves_small_perturbations() {
    let n = NasgParams { p_inf: 1e9, ..WATER };
    let rho0 = 1000.0;
    // P0 = 1 bar at this density
    let e0 = n.q + (1e5 + n.gamma * n.p_inf) * (1.0 / rho0 - n.b) / (n.gamma - 1.0);
    let p0 = nasg_pressure(rho0, e0, &n);
    assert!((p0 - 1e5).abs() < p_tol(1e5, rho0, &n));
    let c2 = n.gamma * (p0 + n.p_inf) / (rho0 * (1.0 - n.b * rho0));
    for eps in [1e-4, 1e-6, 1e-8] {
        let drho = rho0 * eps;
        let de = p0 / (rho0 * rho0) * drho;
        let dp = nasg_pressure(rho0 + drho, e0 + de, &n) - p0;
        let lin = c2 * drho;
        // second-order terms are O(ε) of the first-order one; rounding: ~2 p_tol
        let tol = 3.0 * eps * lin.abs() + 2.0 * p_tol(p0, rho0, &n);
        assert!((dp - lin).abs() <= tol, "eps {eps}: dP {dp} vs c^2 drho {lin} (tolerance {tol})");
    }
}

// ---------------------------------------------------------------------------------------
// the style: two-particle closed forms, conservation, the limits of the state, the arguments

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
        let mut s = NasgLiquid::new("pair_style sph/nasgliquid".into());
        for w in [&t12, &t2] {
            s.coeff(2, w, &mut [0; 9]).unwrap();
        }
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
    p.compute(
        &c.particles(),
        &mut rates,
        &Scene { list: &c.half_list(), cutsq: &cutsq, three_d: false, newton: true },
        VirialRequest::default(),
    )
    .unwrap_err()
    .0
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
    p.compute(
        &c.particles(),
        &mut rates,
        &Scene { list: &c.half_list(), cutsq: &cutsq, three_d: false, newton: true },
        VirialRequest::default(),
    )
    .unwrap();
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
    p.compute(
        &c.particles(),
        &mut rates,
        &Scene { list: &c.half_list(), cutsq: &cutsq, three_d: false, newton: true },
        VirialRequest::default(),
    )
    .unwrap();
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
    let atoms = AtomSelection { mask: &mask, groupbit: 1, typ: &typ, mass: &mass };
    p.nasg_state().unwrap().pressure_temperature(&atoms, &rho, &esph, &mut out).unwrap();
    for i in 0..2 {
        let e = esph[i] / 2.0;
        assert_relative_eq!(out[i][0], nasg_p(rho[i], e), max_relative = 1e-13);
        assert_relative_eq!(out[i][1], ((e + 2.0) - (1.0 / rho[i] - 0.3) * 70.0) / 1.5, max_relative = 1e-13);
    }
    assert_eq!(out[2], [0.0; 2]); // type 2 has no NASG coefficients
    assert!(out[3][0].is_nan() && out[3][1].is_nan()); // beyond 1/b
    assert_eq!(out[4], [0.0; 2]); // not in the group
    let t = style(PairKind::TaitWater, 1, &[&["1", "1", "1000", "10", "1.0", "0.1"]], &[]);
    // a style whose equation of state has no temperature offers none, and the compute does not apply
    assert!(t.nasg_state().is_none() && !t.serves(PairCompute::NasgAtom) && p.serves(PairCompute::NasgAtom));
    assert_eq!(PairCompute::NasgAtom.styles(), "sph/nasgliquid");
    assert_eq!(PairCompute::HeatGasLiquidTAtom.styles(), "sph/heatgasliquid");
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

/// The fixed-step check and `fix sph/dt/reset` read the sound speed at each atom's NASG state,
/// not the reference c0 of `pair_coeff` (10 here).
#[test]
fn nasgliquid_time_step_limits_use_the_local_sound_speed() {
    use crate::sph::dt_reset::{Limits, Motion, StepLimit};
    let mut c = Cloud::random(3, false, 9, 1);
    let m = c.mass[1];
    c.rho = vec![1.2, 1.0, 1.0];
    c.esph = vec![50.0 * m; 3];
    let p = style(PairKind::NasgLiquid, 1, &[&NASG_COEFF], &[]);
    let n = NasgParams { gamma: 1.19, p_inf: 70.0, b: 0.3, q: -2.0, q_prime: 0.1, cv: 1.5, cp: 2.0 };
    let c_local = (0..3).map(|k| nasg_sound_speed(c.rho[k], 50.0, &n)).fold(0.0, f64::max);
    assert!((c_local - 2.845).abs() < 1e-3, "{c_local}"); // rho = 1.2, e = 50
    let mut stats = vec![[0.0; 3]; 2];
    p.local_type_stats(&c.particles(), &mut stats);
    assert_eq!(stats[1][0], c_local);
    // at rest, without forces: the acoustic limit alone, 0.125 h/c at the fastest sound
    let (v, f, mask) = (vec![[0.0; 3]; 3], vec![[0.0; 3]; 3], vec![1; 3]);
    let mut l = Limits::default();
    p.atom_limits(&c.particles(), &Motion { v: &v, f: &f, mask: &mask, groupbit: 1, three_d: false }, &mut l);
    assert_eq!(l.get(StepLimit::Acoustic), 0.125 * 0.5 / c_local);
    assert_eq!(l.get(StepLimit::Force), f64::INFINITY);
}
