//! The test harness of the SPH pair styles' unit tests: random clouds of particles, the
//! style set up from its `pair_coeff` words, one evaluation of its rates, two-particle closed
//! forms and the conservation checks. Each style's tests sit in its own file.

pub(crate) use crate::sph::kernel::KernelKind;
pub(crate) use crate::sph::pair::{PairKind, Scene, SphPair, VirialRequest};
pub(crate) use crate::sph::{OwnedList, Particles, Rates};
pub(crate) use crate::testing::{half_list, lucy_f, Lcg};
pub(crate) use crate::vec3::{dot, sub};
pub(crate) use approx::assert_relative_eq;

pub(crate) struct Cloud {
    pub(crate) x: Vec<[f64; 3]>,
    pub(crate) v: Vec<[f64; 3]>,
    pub(crate) rho: Vec<f64>,
    pub(crate) esph: Vec<f64>,
    pub(crate) cv: Vec<f64>,
    pub(crate) typ: Vec<i32>,
    pub(crate) tag: Vec<i32>,
    pub(crate) mass: Vec<f64>,
}

impl Cloud {
    pub(crate) fn random(n: usize, three_d: bool, seed: u64, ntypes: i32) -> Cloud {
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

    pub(crate) fn particles(&self) -> Particles<'_> {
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
    pub(crate) fn half_list(&self) -> OwnedList {
        half_list(self.x.len())
    }
}

pub(crate) struct Out {
    pub(crate) f: Vec<[f64; 3]>,
    pub(crate) drho: Vec<f64>,
    pub(crate) desph: Vec<f64>,
}

pub(crate) fn eval(pair: &mut SphPair, c: &Cloud, list: &OwnedList, three_d: bool) -> Out {
    let n = c.x.len();
    let mut o = Out { f: vec![[0.0; 3]; n], drho: vec![0.0; n], desph: vec![0.0; n] };
    let mut rates = Rates { f: &mut o.f, drho: &mut o.drho, desph: &mut o.desph };
    let cutsq = pair.cutsq_of_set_pairs();
    pair.compute(&c.particles(), &mut rates, &Scene { list, cutsq: &cutsq, three_d, newton: true }, VirialRequest::default())
        .unwrap();
    o
}

pub(crate) fn style(kind: PairKind, ntypes: usize, coeffs: &[&[&str]], settings: &[&str]) -> SphPair {
    let mut p = SphPair::new(kind);
    p.settings(settings, 0).unwrap();
    let mut flags = vec![0; (ntypes + 1) * (ntypes + 1)];
    for c in coeffs {
        p.coeff(ntypes, c, &mut flags).unwrap();
    }
    p.init(None).unwrap();
    p
}

pub(crate) fn two_particles(three_d: bool, approaching: bool) -> Cloud {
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
pub(crate) struct ClosedPair {
    pub(crate) del: Vec<f64>,
    pub(crate) dvdr: f64,
    pub(crate) fw: f64,
    pub(crate) scalar: f64,
}

pub(crate) fn monaghan_closed_form(c: &Cloud, p_over_rho2: [f64; 2], c0: f64, alpha: f64, h: f64, three_d: bool) -> ClosedPair {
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
pub(crate) fn assert_pair_rates(o: &Out, c: &Cloud, cp: &ClosedPair) {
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

/// Σf = 0 (momentum) and Σ f·v + Σ dE/dt = 0 (energy) to round-off, for the rates `o` of the
/// cloud `c`; `what` names the case in failures.
pub(crate) fn assert_conserves(o: &Out, c: &Cloud, what: &str) {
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

pub(crate) fn with_laws(kind: PairKind, ntypes: usize, coeffs: &[&[&str]], laws: &[&str]) -> SphPair {
    let mut p = SphPair::new(kind);
    p.settings(&[], 0).unwrap();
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
