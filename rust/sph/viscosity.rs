//! Temperature-dependent viscosity per atom (Albano et al. 2021, Sections 6–7): the laws
//! μ(T) of the `viscosity` command, and the rules that say which atom types follow which law.
//!
//! T is the particle's `esph/cv` (the paper's choice). The pair styles evaluate μ once per atom
//! and step — not once per pair — and use it in their viscous terms where both atoms of a
//! pair have a law (see `loops::Viscous`).

use crate::args::{parse_type_range, Args, Bound, Result, UserError};

/// A viscosity law μ(T).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ViscosityModel {
    /// `FourParameterExp A B C D` (Andrade): μ = A exp(B/T + C T + D T²)
    Andrade { a: f64, b: f64, c: f64, d: f64 },
    /// `Arrhenius C1 C2`: μ = C1 exp(C2/T)
    Arrhenius { c1: f64, c2: f64 },
    /// `SutherlandViscosityLaw C1 C2`: μ = C1 T^1.5/(T + C2)
    Sutherland { c1: f64, c2: f64 },
    /// `PowerLawGas B n`: μ = B Tⁿ
    PowerLaw { b: f64, n: f64 },
    /// `Constant A`: μ = A
    Constant { a: f64 },
}

/// The models as the command names them: the paper's name, its lower-case alias, parameters.
const MODELS: [(&str, &str, &[&str]); 5] = [
    ("FourParameterExp", "andrade", &["A", "B", "C", "D"]),
    ("Arrhenius", "arrhenius", &["C1", "C2"]),
    ("SutherlandViscosityLaw", "sutherland", &["C1", "C2"]),
    ("PowerLawGas", "powerlaw", &["B", "n"]),
    ("Constant", "constant", &["A"]),
];

impl ViscosityModel {
    /// μ at temperature `t`.
    #[inline]
    pub fn mu(&self, t: f64) -> f64 {
        match *self {
            ViscosityModel::Andrade { a, b, c, d } => a * (b / t + c * t + d * t * t).exp(),
            ViscosityModel::Arrhenius { c1, c2 } => c1 * (c2 / t).exp(),
            ViscosityModel::Sutherland { c1, c2 } => c1 * t * t.sqrt() / (t + c2),
            ViscosityModel::PowerLaw { b, n } => b * t.powf(n),
            ViscosityModel::Constant { a } => a,
        }
    }

    /// Whether μ depends on T: only such laws need a temperature T = esph/cv > 0 (`Constant`
    /// holds for atoms of any esph and cv, e.g. an isothermal liquid at esph = 0).
    #[inline]
    pub fn reads_temperature(&self) -> bool {
        !matches!(self, ViscosityModel::Constant { .. })
    }

    /// The paper's name of the model.
    pub fn name(&self) -> &'static str {
        let k = match self {
            ViscosityModel::Andrade { .. } => 0,
            ViscosityModel::Arrhenius { .. } => 1,
            ViscosityModel::Sutherland { .. } => 2,
            ViscosityModel::PowerLaw { .. } => 3,
            ViscosityModel::Constant { .. } => 4,
        };
        MODELS[k].0
    }

    /// The model named `words[0]` with its parameters `words[1..]` (positions in messages
    /// count from the command's first argument).
    fn parse(a: &Args, words: &[&str]) -> Result<Self> {
        let name = words[0];
        let Some(k) = MODELS.iter().position(|(n, alias, _)| *n == name || *alias == name) else {
            let names: Vec<String> = MODELS.iter().map(|(n, alias, _)| format!("{n} ({alias})")).collect();
            return Err(a.error(format!("unknown model '{name}': expected one of {}, or none", names.join(", "))));
        };
        let (full, _, params) = MODELS[k];
        if words.len() - 1 != params.len() {
            // a word that is no number is likely a misspelt keyword: name it
            if let Some(p) = words.iter().skip(1).position(|w| w.parse::<f64>().is_err()) {
                return Err(a.error(format!(
                    "unknown word '{}' (argument {}): {full} takes {} parameter{} ({}), optionally followed by \
                     'type Irange'",
                    words[p + 1],
                    p + 2,
                    params.len(),
                    if params.len() == 1 { "" } else { "s" },
                    params.join(" ")
                )));
            }
            return Err(a.error(format!(
                "{full} expects {} parameter{} ({}), got {}",
                params.len(),
                if params.len() == 1 { "" } else { "s" },
                params.join(" "),
                words.len() - 1
            )));
        }
        // prefactors must keep μ >= 0; Sutherland's C2 >= 0 keeps T + C2 > 0 for every T > 0
        let p = |i: usize, bound: Bound| a.real(i + 1, params[i], bound);
        Ok(match k {
            0 => ViscosityModel::Andrade {
                a: p(0, Bound::NonNegative)?,
                b: p(1, Bound::Any)?,
                c: p(2, Bound::Any)?,
                d: p(3, Bound::Any)?,
            },
            1 => ViscosityModel::Arrhenius { c1: p(0, Bound::NonNegative)?, c2: p(1, Bound::Any)? },
            2 => ViscosityModel::Sutherland { c1: p(0, Bound::NonNegative)?, c2: p(1, Bound::NonNegative)? },
            3 => ViscosityModel::PowerLaw { b: p(0, Bound::NonNegative)?, n: p(1, Bound::Any)? },
            _ => ViscosityModel::Constant { a: p(0, Bound::NonNegative)? },
        })
    }
}

/// One `viscosity` command: a law (or `none`) for the types `lo..=hi` (`hi` = `usize::MAX`
/// for an open range such as `2*` given before the number of types was known).
#[derive(Clone, Debug, PartialEq)]
struct Rule {
    lo: usize,
    hi: usize,
    model: Option<ViscosityModel>,
    /// the range as written, for messages
    range: String,
}

/// The `viscosity` commands of one LAMMPS instance, in order: later ones override earlier ones
/// for the types they name.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ViscosityRules {
    rules: Vec<Rule>,
    /// the commands that made `rules`, one per line (what a restart file stores)
    commands: Vec<String>,
}

const LABEL: &str = "viscosity";
const SYNTAX: &str = "viscosity Model params ... [type Irange] | viscosity none [type Irange]";

impl ViscosityRules {
    pub fn new() -> Self {
        ViscosityRules::default()
    }

    /// True when no type has a law (nothing to do per atom).
    pub fn is_empty(&self) -> bool {
        self.rules.iter().all(|r| r.model.is_none())
    }

    /// `viscosity words...`; `ntypes` is 0 before the simulation box exists (type ranges are
    /// then checked when a pair style resolves the rules).
    pub fn command(&mut self, ntypes: usize, words: &[&str]) -> Result<()> {
        let a = Args::new(LABEL, "viscosity", words);
        if words.is_empty() {
            return Err(a.error(format!("expects a model and its parameters ({SYNTAX})")));
        }
        // an optional trailing `type Irange`
        let (body, range) = match words.iter().position(|w| *w == "type") {
            None => (words, None),
            Some(p) if p + 2 == words.len() && p > 0 => (&words[..p], Some((p + 1, words[p + 1]))),
            Some(p) => {
                return Err(a.error(format!(
                    "'type' must be followed by exactly one type range and end the command ({SYNTAX}), \
                     got {} word(s) after it",
                    words.len() - p - 1
                )))
            }
        };
        let model = if body[0] == "none" {
            if body.len() != 1 {
                return Err(a.error(format!("none takes no parameters ({SYNTAX}), got {}", body.len() - 1)));
            }
            None
        } else {
            Some(ViscosityModel::parse(&a, body)?)
        };
        let (lo, hi, text) = match range {
            None => (1, usize::MAX, "*"),
            Some((k, w)) => {
                let nmax = if ntypes > 0 { ntypes } else { usize::MAX };
                let (lo, hi) = parse_type_range(w, nmax).ok_or_else(|| {
                    a.error(format!(
                        "viscosity argument {} (Irange) must be an atom type or type range{}, got '{w}'",
                        k + 1,
                        if ntypes > 0 { format!(" within 1-{ntypes}") } else { String::new() }
                    ))
                })?;
                let open = ntypes == 0 && w.ends_with('*');
                (lo, if open { usize::MAX } else { hi }, w)
            }
        };
        if model.is_none() && range.is_none() {
            self.rules.clear(); // `viscosity none`: back to the pair coefficients everywhere
            self.commands.clear();
        }
        self.rules.push(Rule { lo, hi, model, range: text.to_string() });
        self.commands.push(words.join(" "));
        Ok(())
    }

    /// The commands that made these rules, one per line: the text a restart file stores.
    pub fn to_text(&self) -> String {
        self.commands.join("\n")
    }

    /// Rules from [`Self::to_text`], replayed as commands (type ranges checked against `ntypes`).
    pub fn from_text(ntypes: usize, text: &str) -> Result<Self> {
        let mut r = ViscosityRules::new();
        for line in text.lines().filter(|l| !l.trim().is_empty()) {
            let words: Vec<&str> = line.split_whitespace().collect();
            r.command(ntypes, &words)
                .map_err(|e| UserError(format!("{LABEL}: the laws stored in the restart file do not apply: {}", e.0)))?;
        }
        Ok(r)
    }

    /// The law of each type 1..=ntypes (index 0 unused), or an error for a range beyond ntypes.
    pub fn resolve(&self, ntypes: usize) -> Result<Vec<Option<ViscosityModel>>> {
        let mut per_type = vec![None; ntypes + 1];
        for r in &self.rules {
            if r.hi != usize::MAX && r.hi > ntypes {
                return Err(UserError(format!(
                    "{LABEL}: type range '{}' goes beyond the {ntypes} atom types of the box",
                    r.range
                )));
            }
            for t in per_type.iter_mut().take(r.hi.min(ntypes) + 1).skip(r.lo) {
                *t = r.model;
            }
        }
        Ok(per_type)
    }
}

/// Why an atom's viscosity cannot be evaluated.
pub enum ViscosityFault {
    HeatCapacity,
    Temperature,
    Viscosity(f64),
}

/// μ of one atom with energy `esph` and heat capacity `cv` (T = esph/cv), or why not. A law
/// that does not read T (`Constant`) asks nothing of esph and cv.
#[inline]
pub fn atom_viscosity(model: &ViscosityModel, esph: f64, cv: f64) -> std::result::Result<f64, ViscosityFault> {
    if !model.reads_temperature() {
        let mu = model.mu(f64::NAN);
        return if mu >= 0.0 && mu.is_finite() { Ok(mu) } else { Err(ViscosityFault::Viscosity(mu)) };
    }
    if !(cv > 0.0 && cv.is_finite()) {
        return Err(ViscosityFault::HeatCapacity);
    }
    let t = esph / cv;
    if !(t > 0.0 && t.is_finite()) {
        return Err(ViscosityFault::Temperature);
    }
    let mu = model.mu(t);
    if !(mu >= 0.0 && mu.is_finite()) {
        return Err(ViscosityFault::Viscosity(mu));
    }
    Ok(mu)
}

/// The `ERROR:` text for atom `tag` whose viscosity cannot be evaluated.
pub fn fault_message(who: &str, model: &ViscosityModel, tag: i32, esph: f64, cv: f64, fault: ViscosityFault) -> String {
    let t = esph / cv;
    let why = match fault {
        ViscosityFault::HeatCapacity => format!("its heat capacity cv = {cv:?} must be > 0 (T = esph/cv)"),
        ViscosityFault::Temperature => format!("its temperature T = esph/cv = {t:?} must be > 0 (esph = {esph:?}, cv = {cv:?})"),
        ViscosityFault::Viscosity(mu) => format!("{} gives mu = {mu:?} at T = {t:?}", model.name()),
    };
    format!("{who}: atom {tag} has no valid viscosity ({} law): {why}", model.name())
}

/// `compute sph/viscosity/atom`: μ of each of the `mask.len()` owned atoms that is in the group
/// and of a type with a law, 0 for the others; an error names the first atom whose μ cannot be
/// evaluated.
#[allow(clippy::too_many_arguments)]
pub fn viscosity_atom(
    per_type: &[Option<ViscosityModel>],
    mask: &[i32],
    groupbit: i32,
    typ: &[i32],
    esph: &[f64],
    cv: &[f64],
    tag: &[i32],
    out: &mut [f64],
) -> Result<()> {
    for i in 0..mask.len() {
        out[i] = 0.0;
        if mask[i] & groupbit == 0 {
            continue;
        }
        let Some(Some(m)) = per_type.get(typ[i] as usize) else {
            continue;
        };
        out[i] = atom_viscosity(m, esph[i], cv[i]).map_err(|f| {
            UserError(fault_message("compute sph/viscosity/atom", m, tag.get(i).copied().unwrap_or(-1), esph[i], cv[i], f))
        })?;
    }
    Ok(())
}

#[cfg(test)]
mod tests;
