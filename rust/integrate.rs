//! Time integration of SPH particles (`fix sph`, `fix sph/stationary`) and the per-atom
//! quantities of the SPH computes.
//!
//! `fix sph` is velocity Verlet for x and v, with density and internal energy advanced by
//! half steps from their rates, and an extrapolated velocity v_est = v + Δt f/m (the
//! full-step estimate) that the pair styles use in their velocity-dependent terms.

/// Per-atom arrays the integrators touch; slices cover the owned atoms.
pub struct SphAtoms<'a> {
    pub mask: &'a [i32],
    pub x: &'a mut [[f64; 3]],
    pub v: &'a mut [[f64; 3]],
    pub f: &'a [[f64; 3]],
    pub vest: &'a mut [[f64; 3]],
    pub rho: &'a mut [f64],
    pub drho: &'a [f64],
    pub esph: &'a mut [f64],
    pub desph: &'a [f64],
    pub typ: &'a [i32],
    /// per-type masses (index 0 unused), used when `rmass` is empty
    pub mass: &'a [f64],
    /// per-atom masses, if the atom style has them
    pub rmass: &'a [f64],
}

impl SphAtoms<'_> {
    #[inline(always)]
    fn mass_of(&self, i: usize) -> f64 {
        if self.rmass.is_empty() {
            self.mass[self.typ[i] as usize]
        } else {
            self.rmass[i]
        }
    }
}

/// Time-step factors: `dtf` = ½ Δt · ftm2v (the kick: force/mass to velocity in the deck's
/// units), `dtv` = Δt, `dth` = ½ Δt (the half step of ρ and E, whose rates need no conversion).
#[derive(Clone, Copy, Debug)]
pub struct Step {
    pub dtf: f64,
    pub dtv: f64,
    pub dth: f64,
}

/// First half of the step for the atoms of `groupbit`: E and ρ by a half step, v by a half
/// kick, v_est extrapolated by a full kick, x by a drift.
pub fn sph_initial(a: &mut SphAtoms, groupbit: i32, s: Step) {
    for i in 0..a.mask.len() {
        if a.mask[i] & groupbit == 0 {
            continue;
        }
        let dtfm = s.dtf / a.mass_of(i);
        a.esph[i] += s.dth * a.desph[i];
        a.rho[i] += s.dth * a.drho[i];
        for k in 0..3 {
            a.vest[i][k] = a.v[i][k] + 2.0 * dtfm * a.f[i][k];
            a.v[i][k] += dtfm * a.f[i][k];
            a.x[i][k] += s.dtv * a.v[i][k];
        }
    }
}

/// Second half of the step: v by a half kick, E and ρ by a half step.
pub fn sph_final(a: &mut SphAtoms, groupbit: i32, s: Step) {
    for i in 0..a.mask.len() {
        if a.mask[i] & groupbit == 0 {
            continue;
        }
        let dtfm = s.dtf / a.mass_of(i);
        for k in 0..3 {
            a.v[i][k] += dtfm * a.f[i][k];
        }
        a.esph[i] += s.dth * a.desph[i];
        a.rho[i] += s.dth * a.drho[i];
    }
}

/// Before the first force evaluation of a run, v_est = v.
pub fn sph_setup(a: &mut SphAtoms, groupbit: i32) {
    for i in 0..a.mask.len() {
        if a.mask[i] & groupbit != 0 {
            a.vest[i] = a.v[i];
        }
    }
}

/// `fix sph/stationary`: the particles stay put; only E and ρ follow their rates (half step).
pub fn stationary_half(a: &mut SphAtoms, groupbit: i32, s: Step) {
    for i in 0..a.mask.len() {
        if a.mask[i] & groupbit == 0 {
            continue;
        }
        a.esph[i] += s.dth * a.desph[i];
        a.rho[i] += s.dth * a.drho[i];
    }
}

/// What a `compute sph/*/atom` reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AtomQuantity {
    Density,
    Energy,
    /// T = esph/cv (0 where cv ≤ 0, which has no temperature)
    Temperature,
}

/// Fill `out` for the owned atoms: the quantity in the group, 0 outside it.
pub fn atom_quantity(
    q: AtomQuantity,
    mask: &[i32],
    groupbit: i32,
    rho: &[f64],
    esph: &[f64],
    cv: &[f64],
    out: &mut [f64],
) {
    for i in 0..mask.len() {
        out[i] = if mask[i] & groupbit == 0 {
            0.0
        } else {
            match q {
                AtomQuantity::Density => rho[i],
                AtomQuantity::Energy => esph[i],
                AtomQuantity::Temperature => {
                    if cv[i] > 0.0 {
                        esph[i] / cv[i]
                    } else {
                        0.0
                    }
                }
            }
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// A constant force: x(t) = x0 + v0 t + ½ (F/m) t², exactly, and v_est = v + (F/m) Δt.
    #[test]
    fn constant_force_is_integrated_exactly() {
        let mask = [1];
        let (mut x, mut v, f, mut vest) = ([[0.0; 3]], [[1.0, 0.0, 0.0]], [[2.0, 0.0, -4.0]], [[0.0; 3]]);
        let (mut rho, drho, mut e, de) = ([1.0], [0.5], [3.0], [-1.0]);
        let typ = [1];
        let mass = [0.0, 2.0];
        let dt = 0.01;
        let s = Step { dtf: 0.5 * dt, dtv: dt, dth: 0.5 * dt };
        let n = 100;
        for _ in 0..n {
            let mut a = SphAtoms {
                mask: &mask, x: &mut x, v: &mut v, f: &f, vest: &mut vest, rho: &mut rho, drho: &drho,
                esph: &mut e, desph: &de, typ: &typ, mass: &mass, rmass: &[],
            };
            sph_initial(&mut a, 1, s);
            sph_final(&mut a, 1, s);
        }
        let t = dt * n as f64;
        assert_relative_eq!(x[0][0], t + 0.5 * 1.0 * t * t, max_relative = 1e-12);
        assert_relative_eq!(x[0][2], -0.5 * 2.0 * t * t, max_relative = 1e-12);
        assert_relative_eq!(v[0][0], 1.0 + t, max_relative = 1e-12);
        assert_relative_eq!(vest[0][0], 1.0 + (t - dt) + 1.0 * dt, max_relative = 1e-12);
        assert_relative_eq!(rho[0], 1.0 + 0.5 * t, max_relative = 1e-12);
        assert_relative_eq!(e[0], 3.0 - t, max_relative = 1e-12);
    }

    #[test]
    fn atoms_outside_the_group_do_not_move() {
        let mask = [2];
        let (mut x, mut v, f, mut vest) = ([[0.0; 3]], [[1.0; 3]], [[1.0; 3]], [[0.0; 3]]);
        let (mut rho, drho, mut e, de) = ([1.0], [1.0], [1.0], [1.0]);
        let mut a = SphAtoms {
            mask: &mask, x: &mut x, v: &mut v, f: &f, vest: &mut vest, rho: &mut rho, drho: &drho,
            esph: &mut e, desph: &de, typ: &[1], mass: &[0.0, 1.0], rmass: &[],
        };
        sph_initial(&mut a, 1, Step { dtf: 0.5, dtv: 1.0, dth: 0.5 });
        stationary_half(&mut a, 1, Step { dtf: 0.5, dtv: 1.0, dth: 0.5 });
        assert_eq!((x[0], rho[0], e[0]), ([0.0; 3], 1.0, 1.0));
    }

    #[test]
    fn temperature_is_energy_over_cv_and_zero_without_cv() {
        let mut out = [9.0; 3];
        atom_quantity(AtomQuantity::Temperature, &[1, 1, 0], 1, &[0.0; 3], &[2.0, 2.0, 2.0], &[4.0, 0.0, 1.0], &mut out);
        assert_eq!(out, [0.5, 0.0, 0.0]);
    }
}
