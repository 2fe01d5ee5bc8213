//! `compute sph/heatgasliquid/t/atom`: the temperature `pair_style sph/heatgasliquid` gives each
//! particle, by the law of its type's phase (the paper's Eq. 10 for the liquid, Eq. 11 for the
//! gas), so that a dump shows the temperatures the exchange acts on (`compute sph/t/atom` gives
//! esph/cv, which this style does not read).

use super::{gas_temperature, liquid_temperature, HeatGasLiquid, Phase, STYLE};
use crate::args::{Result, UserError};
use crate::sph::base::{AtomSelection, AtomTemperatures};

impl HeatGasLiquid {
    /// The temperature of a particle of type `t` with internal energy `e` (of the particle) and
    /// mass `m`; None for a type in neither phase (or before the phases are known).
    pub fn temperature_of(&self, t: usize, e: f64, m: f64) -> Option<f64> {
        let s = self.settings.as_ref()?;
        match self.phase.get(t).copied().flatten()? {
            Phase::Liquid => s.liquid.as_ref().map(|l| liquid_temperature(e, l.t0, l.e0, l.cp)),
            Phase::Gas => s.gas.as_ref().map(|g| gas_temperature(e, m, g.molar_mass, g.gamma, g.gas_constant)),
        }
    }
}

impl AtomTemperatures for HeatGasLiquid {
    /// The per-atom values of the compute for the selected owned atoms: each atom's
    /// temperature, 0 outside the group and for types in neither phase. The values are reported
    /// as they are (a negative temperature, which the pair style refuses at its next evaluation,
    /// is shown, not hidden).
    fn atom_temperatures(&self, atoms: &AtomSelection, esph: &[f64], out: &mut [f64]) -> Result<()> {
        let AtomSelection { mask, groupbit, typ, mass } = *atoms;
        let n = mask.len();
        if typ.len() < n || esph.len() < n || out.len() < n {
            return Err(UserError("lammps-dmp internal error: per-atom arrays shorter than nlocal".into()));
        }
        if self.settings.is_none() || self.phase.is_empty() {
            return Err(UserError(format!(
                "compute sph/heatgasliquid/t/atom: the {STYLE} in use has no phases yet (give its pair_coeff first)"
            )));
        }
        for i in 0..n {
            let t = typ[i] as usize;
            out[i] = if mask[i] & groupbit == 0 {
                0.0
            } else {
                match mass.get(t) {
                    Some(&m) => self.temperature_of(t, esph[i], m).unwrap_or(0.0),
                    None => 0.0,
                }
            };
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::sph::base::PairStyle;

    fn new() -> HeatGasLiquid {
        HeatGasLiquid::new(STYLE.into())
    }

    fn temperatures(s: &HeatGasLiquid, mask: &[i32], typ: &[i32], esph: &[f64], mass: &[f64], out: &mut [f64]) -> Result<()> {
        s.atom_temperatures(&AtomSelection { mask, groupbit: 1, typ, mass }, esph, out)
    }

    fn style(words: &[&str], ntypes: usize) -> HeatGasLiquid {
        let mut s = new();
        s.settings(words, ntypes).unwrap();
        s
    }

    #[test]
    fn liquid_and_gas_laws_by_hand() {
        // liquid types 1-2: T = 293.15 + (E - 10)/0.5; gas type 3: T = M (g - 1) (E/m)/R
        let s = style(
            &[
                "liquid",
                "1*2",
                "0.6",
                "293.15",
                "10.0",
                "0.5",
                "gas",
                "3",
                "0.025",
                "gamma",
                "1.3",
                "molar_mass",
                "2.0",
                "R",
                "8.0",
            ],
            4,
        );
        let mass = [0.0, 2.0, 3.0, 0.25, 1.0];
        let typ = [1, 2, 3, 4, 3];
        let esph = [12.0, 9.0, 40.0, 5.0, -1.0];
        let mask = [1, 1, 1, 1, 2];
        let mut out = [f64::NAN; 5];
        temperatures(&s, &mask, &typ, &esph, &mass, &mut out).unwrap();
        assert_eq!(out[0], 293.15 + (12.0 - 10.0) / 0.5);
        assert_eq!(out[1], 293.15 + (9.0 - 10.0) / 0.5);
        // 2 * 0.3 * (40 / 0.25) / 8 = 12, written as the law is evaluated
        assert_eq!(out[2], 2.0 * (1.3 - 1.0) * (40.0 / 0.25) / 8.0);
        approx::assert_relative_eq!(out[2], 12.0, max_relative = 1e-15);
        assert_eq!(out[3], 0.0, "type 4 is in neither phase");
        assert_eq!(out[4], 0.0, "atom 5 is outside the group");
    }

    #[test]
    fn the_defaults_are_the_papers_water_vapour() {
        let s = style(&["liquid", "1", "0.6", "293.15", "0.0", "0.0418", "gas", "2", "0.025"], 2);
        // E = m c T with c = R/(M (gamma - 1)) = 8314.33/(18 * 0.4) gives back T
        let (m, t) = (1.0e-8, 373.15);
        let e = m * 8314.33 / (18.0 * 0.4) * t;
        approx::assert_relative_eq!(s.temperature_of(2, e, m).unwrap(), t, max_relative = 1e-14);
        assert_eq!(s.temperature_of(1, 0.0, 1.0), Some(293.15));
        assert_eq!(s.temperature_of(3, 0.0, 1.0), None);
    }

    #[test]
    fn no_phases_before_the_types_are_known() {
        let s = style(&["liquid", "1", "0.6", "293.15", "0.0", "0.0418", "gas", "2", "0.025"], 0);
        let mut out = [0.0];
        let e = temperatures(&s, &[1], &[1], &[1.0], &[0.0, 1.0], &mut out).unwrap_err();
        assert!(e.0.contains("has no phases yet"), "{}", e.0);
        assert!(temperatures(&new(), &[], &[], &[], &[], &mut []).is_err());
    }
}
