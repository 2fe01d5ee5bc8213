//! Parsing of style arguments, with the error wording users see after `ERROR:`.
//!
//! Every message names the style, the argument (by position and by name) and what was
//! expected, e.g. `pair_style sph/taitwater: pair_coeff argument 4 (c0) must be a number >= 0, got 'abc'`.

use std::fmt;

/// A user-facing error: the text LAMMPS prints after `ERROR: `.
#[derive(Debug, Clone, PartialEq)]
pub struct UserError(pub String);

impl fmt::Display for UserError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl From<String> for UserError {
    fn from(s: String) -> Self {
        UserError(s)
    }
}

pub type Result<T> = std::result::Result<T, UserError>;

/// What a numeric argument must satisfy besides being a finite number.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bound {
    Any,
    Positive,
    NonNegative,
    /// strictly greater than the value (e.g. a heat capacity ratio > 1)
    Above(f64),
}

impl Bound {
    fn holds(self, v: f64) -> bool {
        match self {
            Bound::Any => true,
            Bound::Positive => v > 0.0,
            Bound::NonNegative => v >= 0.0,
            Bound::Above(lo) => v > lo,
        }
    }
    fn describe(self) -> String {
        match self {
            Bound::Any => "a number".into(),
            Bound::Positive => "a number > 0".into(),
            Bound::NonNegative => "a number >= 0".into(),
            Bound::Above(lo) => format!("a number > {lo}"),
        }
    }
}

/// The arguments of one command line (`pair_coeff`, `pair_style`, `fix`, ...) of one style,
/// so that errors can say where they come from.
pub struct Args<'a> {
    /// e.g. "pair_style sph/taitwater"
    pub style: &'a str,
    /// e.g. "pair_coeff"
    pub command: &'a str,
    pub words: &'a [&'a str],
}

impl<'a> Args<'a> {
    pub fn new(style: &'a str, command: &'a str, words: &'a [&'a str]) -> Self {
        Args { style, command, words }
    }

    pub fn error(&self, what: impl fmt::Display) -> UserError {
        UserError(format!("{}: {}", self.style, what))
    }

    /// Require exactly `names.len()` arguments; `names` documents the syntax.
    pub fn expect_count(&self, names: &[&str]) -> Result<()> {
        if self.words.len() == names.len() {
            Ok(())
        } else {
            let syntax = if names.is_empty() { "none".to_string() } else { names.join(" ") };
            Err(self.error(format!(
                "{} expects {} argument{} ({}), got {}",
                self.command,
                names.len(),
                if names.len() == 1 { "" } else { "s" },
                syntax,
                self.words.len()
            )))
        }
    }

    fn word(&self, k: usize) -> &'a str {
        self.words.get(k).copied().unwrap_or("")
    }

    /// A finite real number at position `k` (0-based), named `name` in messages.
    pub fn real(&self, k: usize, name: &str, bound: Bound) -> Result<f64> {
        let w = self.word(k);
        match parse_real(w) {
            Some(v) if bound.holds(v) => Ok(v),
            _ => Err(self.error(format!(
                "{} argument {} ({}) must be {}, got '{}'",
                self.command,
                k + 1,
                name,
                bound.describe(),
                w
            ))),
        }
    }

    /// [`Self::real`] for a coefficient the pair loops multiply into every force (a kernel
    /// support, a viscosity, a diffusivity): also 0 or of a magnitude within [`MAGNITUDE`], so
    /// that a value far beyond any scene is refused here rather than overflowing at step 0.
    pub fn coefficient(&self, k: usize, name: &str, bound: Bound) -> Result<f64> {
        let v = self.real(k, name, bound)?;
        if within_magnitude(v) {
            return Ok(v);
        }
        Err(self.error(format!(
            "{} argument {} ({}) must be 0 or of magnitude {:e} to {:e} (beyond it the pair loops can overflow), got '{}'",
            self.command,
            k + 1,
            name,
            MAGNITUDE.0,
            MAGNITUDE.1,
            self.word(k)
        )))
    }

    /// An integer at position `k` with `lo <= value`.
    pub fn integer(&self, k: usize, name: &str, lo: i64) -> Result<i64> {
        let w = self.word(k);
        match parse_integer(w) {
            Some(v) if v >= lo => Ok(v),
            _ => Err(self.error(format!(
                "{} argument {} ({}) must be an integer >= {}, got '{}'",
                self.command,
                k + 1,
                name,
                lo,
                w
            ))),
        }
    }

    /// A type or type range (`2`, `*`, `2*`, `*3`, `1*3`) within 1..=ntypes.
    pub fn type_range(&self, k: usize, name: &str, ntypes: usize) -> Result<(usize, usize)> {
        self.range_of(k, name, "an atom type", ntypes)
    }

    /// A bond type or range of bond types within 1..=nbondtypes, read as [`Self::type_range`].
    pub fn bond_type_range(&self, k: usize, name: &str, nbondtypes: usize) -> Result<(usize, usize)> {
        self.range_of(k, name, "a bond type", nbondtypes)
    }

    fn range_of(&self, k: usize, name: &str, what: &str, n: usize) -> Result<(usize, usize)> {
        let w = self.word(k);
        parse_type_range(w, n).ok_or_else(|| {
            self.error(format!(
                "{} argument {} ({}) must be {} or type range within 1-{}, got '{}'",
                self.command,
                k + 1,
                name,
                what,
                n,
                w
            ))
        })
    }
}

/// The magnitudes a coefficient ([`Args::coefficient`]) may have besides 0: the range in which
/// lammps-dmp's loops are known not to overflow (doc/reliability.md).
pub const MAGNITUDE: (f64, f64) = (1e-100, 1e100);

/// Whether `v` is 0 or of a magnitude within [`MAGNITUDE`].
pub fn within_magnitude(v: f64) -> bool {
    v == 0.0 || (MAGNITUDE.0..=MAGNITUDE.1).contains(&v.abs())
}

/// A finite floating-point number in the syntax LAMMPS accepts (no `inf`/`nan`, no hex).
pub fn parse_real(w: &str) -> Option<f64> {
    let ok_chars = !w.is_empty() && w.bytes().all(|b| b.is_ascii_digit() || matches!(b, b'+' | b'-' | b'.' | b'e' | b'E'));
    if !ok_chars {
        return None;
    }
    w.parse::<f64>().ok().filter(|v| v.is_finite())
}

/// An integer in plain decimal syntax.
pub fn parse_integer(w: &str) -> Option<i64> {
    let digits = w.strip_prefix(['+', '-']).unwrap_or(w);
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    w.parse::<i64>().ok()
}

/// `n`, `*`, `n*`, `*n`, `m*n` within 1..=nmax, as LAMMPS' `utils::bounds` reads them;
/// `None` when malformed, out of range or empty (lo > hi).
pub fn parse_type_range(w: &str, nmax: usize) -> Option<(usize, usize)> {
    let num = |s: &str| -> Option<usize> {
        if s.is_empty() || !s.bytes().all(|b| b.is_ascii_digit()) {
            return None;
        }
        s.parse::<usize>().ok()
    };
    let (lo, hi) = match w.find('*') {
        None => {
            let n = num(w)?;
            (n, n)
        }
        Some(p) => {
            let (a, b) = (&w[..p], &w[p + 1..]);
            let lo = if a.is_empty() { 1 } else { num(a)? };
            let hi = if b.is_empty() { nmax } else { num(b)? };
            (lo, hi)
        }
    };
    if lo < 1 || hi > nmax || lo > hi {
        None
    } else {
        Some((lo, hi))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn type_ranges_read_like_lammps() {
        assert_eq!(parse_type_range("2", 3), Some((2, 2)));
        assert_eq!(parse_type_range("*", 3), Some((1, 3)));
        assert_eq!(parse_type_range("2*", 3), Some((2, 3)));
        assert_eq!(parse_type_range("*2", 3), Some((1, 2)));
        assert_eq!(parse_type_range("1*3", 3), Some((1, 3)));
        assert_eq!(parse_type_range("4", 3), None);
        assert_eq!(parse_type_range("0", 3), None);
        assert_eq!(parse_type_range("3*1", 3), None);
        assert_eq!(parse_type_range("a", 3), None);
        assert_eq!(parse_type_range("", 3), None);
        assert_eq!(parse_type_range("1*4", 3), None);
    }

    #[test]
    fn reals_reject_non_numbers_and_non_finite() {
        assert_eq!(parse_real("1.5e3"), Some(1500.0));
        assert_eq!(parse_real("-2"), Some(-2.0));
        assert_eq!(parse_real(".5"), Some(0.5));
        assert_eq!(parse_real("abc"), None);
        assert_eq!(parse_real("inf"), None);
        assert_eq!(parse_real("nan"), None);
        assert_eq!(parse_real("1e999"), None);
        assert_eq!(parse_real(""), None);
        assert_eq!(parse_real("1,5"), None);
    }

    #[test]
    fn messages_name_style_argument_and_expectation() {
        let w = ["1", "1", "1000", "abc", "1.0", "0.04"];
        let a = Args::new("pair_style sph/taitwater", "pair_coeff", &w);
        let e = a.real(3, "c0", Bound::NonNegative).unwrap_err();
        assert_eq!(e.0, "pair_style sph/taitwater: pair_coeff argument 4 (c0) must be a number >= 0, got 'abc'");
        let e = a.expect_count(&["I", "J", "h"]).unwrap_err();
        assert_eq!(e.0, "pair_style sph/taitwater: pair_coeff expects 3 arguments (I J h), got 6");
        let e = a.type_range(0, "I", 0).unwrap_err();
        assert!(e.0.contains("within 1-0, got '1'"));
    }

    #[test]
    fn integers() {
        assert_eq!(parse_integer("12"), Some(12));
        assert_eq!(parse_integer("-3"), Some(-3));
        assert_eq!(parse_integer("1.0"), None);
        assert_eq!(parse_integer("x"), None);
    }
}
