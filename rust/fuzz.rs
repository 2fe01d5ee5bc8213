//! Property-based fuzzing (proptest) of every entry that takes user numbers: argument parsing
//! (`args`, and the `settings`/`coeff` parsers of every style and the `viscosity` command fed
//! arbitrary words), the equations of state, the viscosity laws, the liquid/gas temperature
//! laws of `sph/heatgasliquid`, and `bond_style kv`. Each property: no panic, and no NaN or
//! infinity returned as a valid result (a value the caller uses is finite, or the entry says
//! it is not valid).
//!
//! `cargo test --release fuzz` runs each property `DMP_FUZZ_CASES` times (default 2000, a few
//! seconds in all; tests/run-all uses the default). A longer run:
//! `DMP_FUZZ_CASES=200000 cargo test --release fuzz` (see doc/reliability.md).

use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};

use crate::args::{parse_integer, parse_real, parse_type_range, Args, Bound};
use crate::bond::kv::{kelvin_voigt_force, spring_energy, KelvinVoigt, KvCoeff};
use crate::sph::heatgasliquid::{gas_temperature, liquid_temperature, MeanKind};
use crate::sph::idealgas::*;
use crate::sph::lj::*;
use crate::sph::nasgliquid::*;
use crate::sph::pair::{PairKind, Role, Scene, SphPair};
use crate::sph::taitwater::*;
use crate::sph::viscosity::{atom_viscosity, ViscosityModel, ViscosityRules, LAWS};

/// Cases per property: `DMP_FUZZ_CASES`, default 2000.
pub fn cases() -> u32 {
    std::env::var("DMP_FUZZ_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(2000)
}

fn runner() -> TestRunner {
    TestRunner::new(Config { cases: cases(), failure_persistence: None, ..Config::default() })
}

/// Words a user might type where a number or a type range goes: numbers in every notation
/// LAMMPS knows and some it does not, ranges, junk.
fn word() -> impl Strategy<Value = String> {
    prop_oneof![
        any::<f64>().prop_map(|v| format!("{v}")),
        any::<f64>().prop_map(|v| format!("{v:e}")),
        (-1e6f64..1e6).prop_map(|v| format!("{v}")),
        (0u32..12).prop_map(|v| v.to_string()),
        (0u32..12, 0u32..12).prop_map(|(a, b)| format!("{a}*{b}")),
        (0u32..12).prop_map(|a| format!("{a}*")),
        (0u32..12).prop_map(|a| format!("*{a}")),
        Just("*".to_string()),
        Just("1e309".to_string()),
        Just("-0".to_string()),
        Just("nan".to_string()),
        Just("inf".to_string()),
        "[-+.eE0-9*]{0,8}",
        "\\PC{0,6}",
        prop::sample::select(vec![
            "liquid",
            "gas",
            "gamma",
            "R",
            "molar_mass",
            "mean",
            "harmonic",
            "arithmetic",
            "type",
            "none",
            "arrhenius",
            "Constant",
            "andrade",
            "sutherland",
            "powerlaw",
            "PowerLawGas"
        ])
        .prop_map(str::to_string),
    ]
}

fn words(max: usize) -> impl Strategy<Value = Vec<String>> {
    prop::collection::vec(word(), 0..max)
}

#[test]
fn fuzz_parse_real_integer_and_type_range() {
    runner()
        .run(&("\\PC{0,12}", word(), 0usize..40), |(s, w, nmax)| {
            for text in [s.as_str(), w.as_str()] {
                if let Some(v) = parse_real(text) {
                    prop_assert!(v.is_finite(), "parse_real({text:?}) = {v}");
                    prop_assert_eq!(text.parse::<f64>().ok(), Some(v));
                }
                if let Some(n) = parse_integer(text) {
                    prop_assert_eq!(text.parse::<i64>().ok(), Some(n));
                }
                if let Some((lo, hi)) = parse_type_range(text, nmax) {
                    prop_assert!(1 <= lo && lo <= hi && hi <= nmax, "{text:?} in 1..={nmax}: {lo}..={hi}");
                }
            }
            Ok(())
        })
        .unwrap();
}

#[test]
fn fuzz_finite_numbers_round_trip() {
    runner()
        .run(&any::<f64>(), |v| {
            for text in [format!("{v:e}"), format!("{v:?}")] {
                if v.is_finite() {
                    prop_assert_eq!(parse_real(&text), Some(v), "{}", text);
                } else {
                    prop_assert_eq!(parse_real(&text), None, "{}", text);
                }
            }
            Ok(())
        })
        .unwrap();
}

#[test]
fn fuzz_args_real_honours_its_bound() {
    let bounds = [Bound::Any, Bound::NonNegative, Bound::Positive, Bound::Above(1.0)];
    runner()
        .run(&(words(4), 0usize..4, 0usize..4), |(ws, k, b)| {
            let ws: Vec<&str> = ws.iter().map(String::as_str).collect();
            let a = Args::new("pair_style test", "pair_coeff", &ws);
            match a.real(k, "x", bounds[b]) {
                Ok(v) => {
                    prop_assert!(v.is_finite());
                    let ok = match bounds[b] {
                        Bound::Any => true,
                        Bound::NonNegative => v >= 0.0,
                        Bound::Positive => v > 0.0,
                        Bound::Above(lo) => v > lo,
                    };
                    prop_assert!(ok, "{v} breaks {:?}", bounds[b]);
                }
                Err(e) => prop_assert!(e.0.contains("pair_style test"), "{}", e.0),
            }
            Ok(())
        })
        .unwrap();
}

/// A valid line with up to three of its words replaced by fuzzed words (so that most cases
/// get past the argument count and probe one value at a time), or a line of fuzzed words.
fn mutated(template: &'static [&'static str]) -> impl Strategy<Value = Vec<String>> {
    prop_oneof![
        3 => prop::collection::vec((0..template.len(), word()), 0..4).prop_map(move |subs| {
            let mut w: Vec<String> = template.iter().map(|s| s.to_string()).collect();
            for (k, v) in subs {
                w[k] = v;
            }
            w
        }),
        1 => words(template.len() + 2),
    ]
}

/// Every pair style's settings and coeff lines: an error, or coefficients that init() accepts
/// (with finite cutoffs) or rejects with a message; never a panic.
#[test]
fn fuzz_pair_style_settings_and_coeff() {
    // from each style's example in the registry (settings "1" for a style that takes none, so
    // that the mutations have a word to change)
    let line = (0usize..PairKind::ALL.len()).prop_flat_map(|k| {
        let ex = PairKind::ALL[k].example();
        (Just(k), mutated(ex.coeff), mutated(if ex.settings.is_empty() { &["1"] } else { ex.settings }))
    });
    runner()
        .run(&(line, 1usize..5), |((k, coeff, settings), ntypes)| {
            let mut p = SphPair::new(PairKind::ALL[k]);
            let s: Vec<&str> = settings.iter().map(String::as_str).collect();
            let c: Vec<&str> = coeff.iter().map(String::as_str).collect();
            let mut flags = vec![0; (ntypes + 1) * (ntypes + 1)];
            let _ = p.settings(&s, ntypes);
            if p.coeff(ntypes, &c, &mut flags).is_ok() {
                prop_assert!(flags.iter().any(|&f| f != 0), "coeff succeeded but set no pair");
                if p.init(None).is_ok() {
                    for i in 1..=ntypes {
                        for j in i..=ntypes {
                            if flags[i * (ntypes + 1) + j] != 0 {
                                let cut = p.init_one(i, j);
                                prop_assert!(cut.is_ok(), "{:?}", cut);
                                let cut = cut.unwrap();
                                prop_assert!(cut.is_finite() && cut > 0.0, "cutoff {cut}");
                            }
                        }
                    }
                }
            }
            Ok(())
        })
        .unwrap();
}

#[test]
fn fuzz_heatgasliquid_settings_and_coeff() {
    // a valid head, so the fuzzed words reach the keyword parser as well
    let head = prop::sample::select(vec![vec![], vec!["liquid", "1", "0.6", "293.15", "0.0", "0.0418", "gas", "2", "0.025"]]);
    runner()
        .run(&(head, words(12), words(4), 0usize..5), |(head, tail, coeff, ntypes)| {
            let mut h = SphPair::new(PairKind::HeatGasLiquid);
            let mut s: Vec<&str> = head.clone();
            s.extend(tail.iter().map(String::as_str));
            if h.settings(&s, ntypes).is_ok() && ntypes > 0 {
                let c: Vec<&str> = coeff.iter().map(String::as_str).collect();
                let mut flags = vec![0; (ntypes + 1) * (ntypes + 1)];
                let _ = h.coeff(ntypes, &c, &mut flags);
                let _ = h.init(None);
            }
            Ok(())
        })
        .unwrap();
}

#[test]
fn fuzz_bond_kv_coeff() {
    runner()
        .run(&(mutated(&["*", "100.0", "1.0", "2.5"]), 1usize..4), |(ws, n)| {
            let mut kv = KelvinVoigt::new();
            let w: Vec<&str> = ws.iter().map(String::as_str).collect();
            let mut flags = vec![0; n + 1];
            if kv.coeff(n, &w, &mut flags).is_ok() {
                for (t, &flag) in flags.iter().enumerate().skip(1) {
                    if flag != 0 {
                        let c = kv.coefficients(t).unwrap();
                        for v in [c.k, c.r0, c.b] {
                            prop_assert!(v.is_finite() && v >= 0.0, "{c:?}");
                        }
                    }
                }
            }
            Ok(())
        })
        .unwrap();
}

#[test]
fn fuzz_viscosity_command() {
    let line = prop_oneof![
        mutated(&["FourParameterExp", "1.856e-14", "4209", "0.04527", "-3.376e-5", "type", "1*2"]),
        mutated(&["arrhenius", "1.83e-4", "1879.9"]),
        mutated(&["SutherlandViscosityLaw", "1.458e-6", "110.4", "type", "2"]),
        mutated(&["powerlaw", "1e-5", "0.666"]),
        mutated(&["Constant", "0.25", "type", "*"]),
        mutated(&["none", "type", "2*"]),
    ];
    runner()
        .run(&(line, 0usize..5), |(ws, ntypes)| {
            let mut rules = ViscosityRules::new();
            let w: Vec<&str> = ws.iter().map(String::as_str).collect();
            let _ = rules.command(ntypes, &w);
            let _ = rules.resolve(ntypes.max(1));
            Ok(())
        })
        .unwrap();
}

fn model() -> impl Strategy<Value = ViscosityModel> {
    // every law of the table (a new one included, with no list here), its parameters drawn
    // within the bounds its entry declares
    let any_finite = || prop_oneof![-1e3f64..1e3, any::<f64>().prop_filter("finite", |v| v.is_finite())].boxed();
    let non_neg = || prop_oneof![0.0f64..1e3, (0.0f64..1.0).prop_map(|v| v * f64::MAX)].boxed();
    (0..LAWS.len()).prop_flat_map(move |k| {
        let law = &LAWS[k];
        let params: Vec<BoxedStrategy<f64>> = law
            .params
            .iter()
            .map(|&(_, bound)| match bound {
                Bound::Any => any_finite(),
                Bound::NonNegative => non_neg(),
                Bound::Positive => non_neg().prop_filter("positive", |v| *v > 0.0).boxed(),
                Bound::Above(lo) => non_neg().prop_map(move |v| lo + v).prop_filter("above", move |v| *v > lo).boxed(),
            })
            .collect();
        params.prop_map(move |v| (law.build)(&v))
    })
}

/// A viscosity the pair styles use is finite and >= 0; anything else is reported as a fault.
#[test]
fn fuzz_viscosity_laws_never_return_nan_as_a_viscosity() {
    runner()
        .run(&(model(), any::<f64>(), any::<f64>()), |(m, esph, cv)| {
            if let Ok(mu) = atom_viscosity(&m, esph, cv) {
                prop_assert!(mu.is_finite() && mu >= 0.0, "{m:?} at esph {esph}, cv {cv}: {mu}");
            }
            Ok(())
        })
        .unwrap();
}

/// The equations of state give finite values over their physical domain (the pair styles
/// check finiteness for states outside it, see `SphPair::fill_state`).
#[test]
fn fuzz_equations_of_state_are_finite_in_their_domain() {
    let pos = |lo: f64, hi: f64| (lo.ln()..hi.ln()).prop_map(f64::exp);
    runner()
        .run(
            &(pos(1e-3, 1e4), pos(1e-2, 1e2), pos(1e-3, 1e4), pos(1e-3, 1e3), pos(1e-2, 1e3), pos(1e-3, 1.5), pos(0.1, 10.0)),
            |(rho0, s, c0, e, mass, rho_lj, t_lj)| {
                let rho = rho0 * s;
                let b = tait_b(rho0, c0);
                prop_assert!(tait_p_over_rho2(rho, rho0, b).is_finite());
                let (f, c) = ideal_gas_state(rho, e, mass);
                prop_assert!(f.is_finite() && c.is_finite() && c >= 0.0);
                // a negative energy has no ideal-gas sound speed: not finite, so the style stops
                prop_assert!(!ideal_gas_state(rho, -e, mass).1.is_finite());
                let (p, c) = lennard_jones_state(rho_lj, t_lj);
                prop_assert!(p.is_finite() && c.is_finite() && c >= 0.0, "LJ rho {rho_lj} T {t_lj}: {p} {c}");
                Ok(())
            },
        )
        .unwrap();
}

/// NASG (Le Métayer & Saurel 2016): inside ρ < 1/b with T ≥ 0 the pressure, temperature and
/// sound speed are finite, T ≥ 0 goes with P ≥ −P∞ (to rounding), and c² ≥ 0 there.
#[test]
fn fuzz_nasg_state_inside_its_domain() {
    let pos = |lo: f64, hi: f64| (lo.ln()..hi.ln()).prop_map(f64::exp);
    runner()
        .run(
            &(
                1.01f64..3.0,
                prop_oneof![Just(0.0), pos(1e-3, 1e10)],
                prop_oneof![Just(0.0), pos(1e-6, 1e-2)],
                -1e7f64..1e7,
                pos(1e-2, 1e4),
                0.0f64..0.999,
                pos(1e-3, 1e4),
                pos(1e-6, 1e6),
            ),
            |(gamma, p_inf, b, q, cv, frac, rho_scale, t)| {
                let n = NasgParams { gamma, p_inf, b, q, q_prime: 0.0, cv, cp: gamma * cv };
                let rho = if b > 0.0 { frac.max(1e-6) / b } else { rho_scale };
                // the energy of temperature t at this density (T = (e - q)/cv - (v - b) P∞/cv)
                let v_minus_b = (1.0 - b * rho) / rho;
                let e = q + cv * t + v_minus_b * p_inf;
                let p = nasg_pressure(rho, e, &n);
                let temp = nasg_temperature(rho, e, &n);
                let c = nasg_sound_speed(rho, e, &n);
                prop_assert!(p.is_finite() && temp.is_finite(), "{n:?} rho {rho} e {e}: P {p} T {temp}");
                let scale = gamma * p_inf + (gamma - 1.0) * (e - q).abs() / v_minus_b;
                prop_assert!(p + p_inf >= -1e-12 * scale, "T = {temp} > 0 but P + Pinf = {}", p + p_inf);
                prop_assert!(c.is_finite() || p + p_inf < 0.0, "c = {c} with P + Pinf = {}", p + p_inf);
                Ok(())
            },
        )
        .unwrap();
}

/// The temperature laws of sph/heatgasliquid (Eq. 10, 11) over the ranges the style accepts.
#[test]
fn fuzz_heatgasliquid_temperature_laws_and_means() {
    let pos = |lo: f64, hi: f64| (lo.ln()..hi.ln()).prop_map(f64::exp);
    runner()
        .run(
            &(
                -1e9f64..1e9,
                -1e4f64..1e4,
                -1e9f64..1e9,
                pos(1e-9, 1e9),
                pos(1e-12, 1e6),
                pos(1e-3, 1e3),
                1.0001f64..3.0,
                pos(1e-3, 1e5),
                pos(1e-6, 1e6),
                pos(1e-6, 1e6),
            ),
            |(e, t0, e0, cp, mass, molar, gamma, r, kl, kg)| {
                prop_assert!(liquid_temperature(e, t0, e0, cp).is_finite());
                prop_assert!(gas_temperature(e, mass, molar, gamma, r).is_finite());
                for mean in [MeanKind::Arithmetic, MeanKind::Harmonic] {
                    let k = mean.conductance(kl, kg);
                    prop_assert!(k.is_finite() && k > 0.0, "{mean:?} of {kl}, {kg}: {k}");
                }
                Ok(())
            },
        )
        .unwrap();
}

/// bond kv over its physical range: finite force and energy, zero force at r = 0 (no
/// direction), the dashpot only dissipates, single() agrees with the force law.
#[test]
fn fuzz_bond_kv_force() {
    let pos = |lo: f64, hi: f64| (lo.ln()..hi.ln()).prop_map(f64::exp);
    runner()
        .run(
            &(
                prop_oneof![Just(0.0), pos(1e-6, 1e12)],
                prop_oneof![Just(0.0), pos(1e-6, 1e6)],
                prop_oneof![Just(0.0), pos(1e-6, 1e6)],
                prop_oneof![Just(0.0), pos(1e-6, 1e6)],
                -1e6f64..1e6,
            ),
            |(k, r0, b, r, rdot)| {
                let c = KvCoeff { k, r0, b };
                let f = kelvin_voigt_force(&c, r, rdot * r);
                let e = spring_energy(&c, r);
                prop_assert!(f.is_finite() && e.is_finite() && e >= 0.0, "{c:?} r {r}: f {f} e {e}");
                if r == 0.0 {
                    prop_assert_eq!(f, 0.0);
                } else {
                    // dashpot power −b ṙ² ≤ 0: its share of the force opposes ṙ
                    let dashpot = f - kelvin_voigt_force(&c, r, 0.0);
                    prop_assert!(dashpot * rdot <= 1e-12 * (dashpot.abs() * rdot.abs()).max(f64::MIN_POSITIVE));
                }
                let mut kv = KelvinVoigt::new();
                kv.set_all(&[c]).unwrap();
                let (es, fs) = kv.single(1, r * r, None).unwrap();
                prop_assert_eq!(es, spring_energy(&c, (r * r).sqrt()));
                prop_assert_eq!(fs, kelvin_voigt_force(&c, (r * r).sqrt(), 0.0));
                Ok(())
            },
        )
        .unwrap();
}

/// Two particles of one type within the kernel support, with arbitrary density, energy and
/// heat capacity (NaN, infinities, negative values included): each force style either refuses
/// the state with an error or returns finite forces and rates, for magnitudes between 1e-100
/// and 1e100, positions within the support and velocities up to 1e6. Beyond those (a density
/// of 1e-309, a velocity of 1e162: found by this test) the loops can overflow to inf or NaN
/// while the state passes the pair styles' checks; then fix sph's check of the force and rates
/// (`integrate::check_rates`, after every force evaluation) must report it, which is asserted
/// for every case.
#[test]
fn fuzz_pair_styles_refuse_or_return_finite_rates() {
    use crate::sph::pair::VirialRequest;
    use crate::sph::{OwnedList, Particles, Rates};
    let state = || prop_oneof![3 => 0.1f64..10.0, 1 => any::<f64>()];
    let coord = || prop_oneof![3 => -1.0f64..1.0, 1 => -1e6f64..1e6, 1 => any::<f64>()];
    runner()
        .run(
            &(
                0usize..PairKind::ALL.len(),
                [state(), state()],
                [state(), state()],
                [state(), state()],
                [coord(), coord(), coord()],
                [coord(), coord(), coord()],
                any::<bool>(),
                any::<bool>(),
            ),
            |(k, rho, esph, cv, dx, dv, three_d, newton)| {
                let kind = PairKind::ALL[k];
                if kind.role() != Role::Rates {
                    return Ok(());
                }
                let mut p = SphPair::new(kind);
                let ex = kind.example();
                let mut flags = vec![0; 4];
                p.settings(ex.settings, 1).unwrap();
                p.coeff(1, ex.coeff, &mut flags).unwrap();
                p.init(None).unwrap();
                let h = p.init_one(1, 1).unwrap();
                let x = [[0.0; 3], [dx[0] * 0.5 * h, dx[1] * 0.5 * h, if three_d { dx[2] * 0.5 * h } else { 0.0 }]];
                let v = [[0.0; 3], dv];
                let parts = Particles {
                    nlocal: 2,
                    x: &x,
                    v: &v,
                    rho: &rho,
                    esph: &esph,
                    cv: &cv,
                    typ: &[1, 1],
                    tag: &[1, 2],
                    mass: &[0.0, 1.0],
                };
                let (mut f, mut drho, mut desph) = ([[0.0; 3]; 2], [0.0; 2], [0.0; 2]);
                let mut out = Rates { f: &mut f, drho: &mut drho, desph: &mut desph };
                let list = OwnedList { atoms: vec![0, 1], neigh: vec![vec![1], vec![]] };
                let cutsq = [h * h; 4];
                let ok = p
                    .compute(&parts, &mut out, &Scene { list: &list, cutsq: &cutsq, three_d, newton }, VirialRequest::default())
                    .is_ok();
                if ok {
                    let finite = f.iter().flatten().chain(drho.iter()).chain(desph.iter()).all(|v| v.is_finite());
                    // magnitudes a simulation meets (a non-finite or non-positive state must be refused)
                    let tame = |v: &f64| !v.is_finite() || *v == 0.0 || (1e-100..=1e100).contains(&v.abs());
                    let physical = dx.iter().chain(dv.iter()).all(|c| c.abs() <= 1e6)
                        && rho.iter().chain(esph.iter()).chain(cv.iter()).all(tame);
                    prop_assert!(
                        finite || !physical,
                        "{kind:?}: rho {rho:?} esph {esph:?} cv {cv:?} x {x:?} v {v:?}: f {f:?} drho {drho:?} desph {desph:?}"
                    );
                    let (mut xs, mut vs, mut vest, mut r, mut e) = (x, v, v, rho, esph);
                    let atoms = crate::integrate::SphAtoms {
                        mask: &[1, 1],
                        x: &mut xs,
                        v: &mut vs,
                        f: &f,
                        vest: &mut vest,
                        rho: &mut r,
                        drho: &drho,
                        esph: &mut e,
                        desph: &desph,
                        typ: &[1, 1],
                        mass: &[0.0, 1.0],
                        rmass: &[],
                    };
                    prop_assert_eq!(crate::integrate::check_rates(&atoms, 1, true).is_ok(), finite);
                }
                Ok(())
            },
        )
        .unwrap();
}
