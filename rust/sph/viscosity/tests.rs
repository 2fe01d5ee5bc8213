use super::*;
use approx::assert_relative_eq;

fn rules(lines: &[&str], ntypes: usize) -> Result<ViscosityRules> {
    let mut r = ViscosityRules::new();
    for l in lines {
        let w: Vec<&str> = l.split_whitespace().collect();
        r.command(ntypes, &w)?;
    }
    Ok(r)
}

fn one(line: &str) -> ViscosityModel {
    rules(&[line], 1).unwrap().resolve(1).unwrap()[1].unwrap()
}

// reference values computed independently (Python's math module, double precision)
#[test]
fn laws_match_independent_values() {
    assert_relative_eq!(one("Arrhenius 1.83e-4 1879.9").mu(295.0), 0.10715466378607044, max_relative = 1e-14);
    assert_relative_eq!(one("sutherland 1.458e-6 110.4").mu(300.0), 1.8460015185931457e-05, max_relative = 1e-14);
    assert_relative_eq!(one("PowerLawGas 4.09142016294654e-07 0.666").mu(350.0), 2.0240600759681415e-05, max_relative = 1e-14);
    assert_relative_eq!(
        one("FourParameterExp 1.856e-14 4209 0.04527 -3.376e-5").mu(300.0),
        8.716107097123661e-04,
        max_relative = 1e-13
    );
    assert_eq!(one("constant 0.25").mu(1234.0), 0.25);
}

#[test]
fn paper_names_and_aliases_are_the_same_law() {
    for (a, b) in [
        ("FourParameterExp 1 2 3 4", "andrade 1 2 3 4"),
        ("Arrhenius 1 2", "arrhenius 1 2"),
        ("SutherlandViscosityLaw 1 2", "sutherland 1 2"),
        ("PowerLawGas 1 2", "powerlaw 1 2"),
        ("Constant 1", "constant 1"),
    ] {
        assert_eq!(one(a), one(b));
        assert_eq!(one(a).name(), a.split(' ').next().unwrap());
    }
}

#[test]
fn later_commands_override_earlier_ones_per_type() {
    let r = rules(&["Arrhenius 1 2", "sutherland 3 4 type 2*3", "none type 3"], 4).unwrap();
    let t = r.resolve(4).unwrap();
    assert_eq!(t[1], Some(ViscosityModel::Arrhenius { c1: 1.0, c2: 2.0 }));
    assert_eq!(t[2], Some(ViscosityModel::Sutherland { c1: 3.0, c2: 4.0 }));
    assert_eq!(t[3], None);
    assert_eq!(t[4], Some(ViscosityModel::Arrhenius { c1: 1.0, c2: 2.0 }));
    let r = rules(&["Arrhenius 1 2", "none"], 4).unwrap();
    assert!(r.is_empty());
    assert!(r.resolve(4).unwrap().iter().all(|m| m.is_none()));
}

#[test]
fn ranges_given_before_the_box_are_checked_when_resolved() {
    let r = rules(&["constant 1 type 2*", "constant 2 type 3"], 0).unwrap();
    let t = r.resolve(5).unwrap();
    assert_eq!(t[1], None);
    assert_eq!(t[2], Some(ViscosityModel::Constant { a: 1.0 }));
    assert_eq!(t[3], Some(ViscosityModel::Constant { a: 2.0 }));
    assert_eq!(t[5], Some(ViscosityModel::Constant { a: 1.0 }));
    let e = r.resolve(2).unwrap_err().to_string();
    assert!(e.contains("type range '3' goes beyond the 2 atom types"), "{e}");
}

#[test]
fn bad_commands_say_what_was_expected() {
    let err = |l: &str, n: usize| rules(&[l], n).unwrap_err().to_string();
    let e = err("Andrad 1 2 3 4", 2);
    assert!(e.starts_with("viscosity: unknown model 'Andrad'"), "{e}");
    for m in [
        "FourParameterExp (andrade)",
        "Arrhenius (arrhenius)",
        "SutherlandViscosityLaw (sutherland)",
        "PowerLawGas (powerlaw)",
        "Constant (constant)",
    ] {
        assert!(e.contains(m), "{e}");
    }
    for (line, expected) in [
        ("Arrhenius 1", "Arrhenius expects 2 parameters (C1 C2), got 1"),
        ("constant 1 2", "Constant expects 1 parameter (A), got 2"),
        ("sutherland 1 -2", "viscosity argument 3 (C2) must be a number >= 0, got '-2'"),
        ("arrhenius abc 2", "viscosity argument 2 (C1) must be a number >= 0, got 'abc'"),
        ("constant 1 type 3", "viscosity argument 4 (Irange) must be an atom type or type range within 1-2, got '3'"),
        ("constant 1 type 1 2", "'type' must be followed by exactly one type range"),
        ("none 3", "none takes no parameters"),
        // a misspelt keyword is named, not counted as a parameter
        ("arrhenius 1.83e-4 1879.9 types 1", "unknown word 'types' (argument 4): Arrhenius takes 2 parameters (C1 C2)"),
        ("constant 1e-3 tpye 1", "unknown word 'tpye' (argument 3)"),
    ] {
        let e = err(line, 2);
        assert!(e.contains(expected), "{line}: {e}");
    }
    let e = rules(&[""], 2).unwrap_err().to_string();
    assert!(e.contains("expects a model"), "{e}");
}

#[test]
fn atoms_outside_a_law_are_named() {
    let m = ViscosityModel::Arrhenius { c1: 1.83e-4, c2: 1879.9 };
    assert!(matches!(atom_viscosity(&m, 1.0, 0.0), Err(ViscosityFault::HeatCapacity)));
    assert!(matches!(atom_viscosity(&m, -1.0, 1.0), Err(ViscosityFault::Temperature)));
    assert!(matches!(atom_viscosity(&m, 0.0, 1.0), Err(ViscosityFault::Temperature)));
    // exp(1879.9/2.6) overflows (physics.md: below 2.65 K)
    let f = atom_viscosity(&m, 2.6, 1.0);
    assert!(matches!(f, Err(ViscosityFault::Viscosity(mu)) if mu.is_infinite()));
    let msg = fault_message("pair_style sph/taitwater", &m, 17, 2.6, 1.0, atom_viscosity(&m, 2.6, 1.0).err().unwrap());
    assert!(msg.contains("atom 17") && msg.contains("T = 2.6") && msg.contains("Arrhenius"), "{msg}");
    assert_relative_eq!(atom_viscosity(&m, 2.0 * 295.0, 2.0).ok().unwrap(), m.mu(295.0));
}

#[test]
fn per_atom_compute_gives_zero_outside_group_or_law() {
    let per_type = vec![None, Some(ViscosityModel::Constant { a: 3.0 }), None];
    let mask = [1, 1, 0];
    let typ = [1, 2, 1];
    let mut out = [9.0; 3];
    viscosity_atom(&per_type, &mask, 1, &typ, &[1.0; 3], &[1.0; 3], &[1, 2, 3], &mut out).unwrap();
    assert_eq!(out, [3.0, 0.0, 0.0]);
    let per_type = vec![None, Some(ViscosityModel::Arrhenius { c1: 1.0, c2: 1.0 })];
    let e = viscosity_atom(&per_type, &[1], 1, &[1], &[-5.0], &[1.0], &[42], &mut out[..1]).unwrap_err().to_string();
    assert!(e.contains("compute sph/viscosity/atom: atom 42"), "{e}");
}

#[test]
fn constant_law_needs_no_temperature() {
    let m = ViscosityModel::Constant { a: 1.0e-3 };
    assert!(!m.reads_temperature());
    // an isothermal liquid at esph = 0, and atoms whose cv is 0 or whose T is negative
    for (esph, cv) in [(0.0, 1.0), (0.0, 0.0), (-3.0, 1.0), (1.0, f64::NAN)] {
        assert_eq!(atom_viscosity(&m, esph, cv).ok(), Some(1.0e-3), "esph {esph} cv {cv}");
    }
    assert!(ViscosityModel::Arrhenius { c1: 1.0, c2: 1.0 }.reads_temperature());
}

/// The commands round-trip through the text a restart file stores, to the same rules.
#[test]
fn rules_round_trip_through_restart_text() {
    let r = rules(&["Arrhenius 1.83e-4 1879.9", "sutherland 1.458e-6 110.4 type 2*3", "none type 3"], 4).unwrap();
    let text = r.to_text();
    let body = "Arrhenius 1.83e-4 1879.9\nsutherland 1.458e-6 110.4 type 2*3\nnone type 3";
    assert_eq!(text, format!("{RESTART_HEADER} {} bytes, fnv1a64 {:016x}\n{body}", body.len(), fnv1a64(body.as_bytes())));
    let back = ViscosityRules::from_text(4, &text).unwrap();
    assert_eq!(back, r);
    assert_eq!(back.resolve(4).unwrap(), r.resolve(4).unwrap());
    // text written before the header existed reads as it is
    assert_eq!(ViscosityRules::from_text(4, body).unwrap(), r);
    // `viscosity none` forgets what came before, in the text too
    let r = rules(&["Arrhenius 1 2", "none", "constant 3"], 2).unwrap();
    assert!(r.to_text().ends_with("\nnone\nconstant 3"));
    assert_eq!(ViscosityRules::new().to_text(), "");
    // a restart into a box with fewer types names the problem
    let e = ViscosityRules::from_text(1, "constant 1 type 2").unwrap_err().0;
    assert!(e.contains("the restart file's viscosity laws (the section of the internal fix DMP_VISCOSITY) do not apply"), "{e}");
}

// FNV-1a 64 of "a", the published test vector
#[test]
fn checksum_is_fnv1a64() {
    assert_eq!(fnv1a64(b""), 0xcbf29ce484222325);
    assert_eq!(fnv1a64(b"a"), 0xaf63dc4c8601ec8c);
}

// every one-byte change of the stored text is an error naming the section, never other laws
#[test]
fn damaged_restart_text_is_an_error() {
    let r = rules(&["Arrhenius 1.83e-4 1879.9 type 1", "sutherland 1.458e-6 110.4 type 2"], 2).unwrap();
    let text = r.to_text().into_bytes();
    let mut caught = 0;
    for at in 0..text.len() {
        for delta in [1u8, 7, 128] {
            let mut b = text.clone();
            b[at] = b[at].wrapping_add(delta);
            let Ok(t) = std::str::from_utf8(&b) else { continue };
            let e = ViscosityRules::from_text(2, t).expect_err(t).0;
            assert!(e.starts_with("viscosity: the restart file's viscosity laws"), "{e}");
            caught += 1;
        }
    }
    assert!(caught > text.len(), "{caught}");
    // truncated
    let t = std::str::from_utf8(&text[..text.len() - 3]).unwrap();
    assert!(ViscosityRules::from_text(2, t).unwrap_err().0.contains("are damaged"));
}

// the table: every law parses back from its name and alias to itself, with its parameters in order
#[test]
fn every_law_of_the_table_parses_to_itself() {
    for law in LAWS {
        let values: Vec<f64> = (1..=law.params.len()).map(|k| k as f64 * 0.5).collect();
        let m = (law.build)(&values);
        assert_eq!(m.name(), law.name);
        let words: Vec<String> = values.iter().map(|v| v.to_string()).collect();
        for name in [law.name, law.alias] {
            assert_eq!(one(&format!("{name} {}", words.join(" "))), m);
        }
    }
    let e = rules(&["Arhenius 1 2"], 1).unwrap_err().0;
    assert!(e.contains("unknown model 'Arhenius'"), "{e}");
}
