//! SPH smoothing kernels, in the forms the pair loops use.
//!
//! Lucy kernel with support h (the pair cutoff): W(r) = C (1 + 3q)(1 − q)³, q = r/h,
//! C = 5/(π h²) in 2D and 105/(16 π h³) in 3D. The loops need F = (1/r) dW/dr =
//! −12 C (h − r)²/h⁴: the missing factor r is restored by Δx (force) or Δx·Δv (density, energy).
//!
//! `sph/rhosum` sums density with the quartic ("quadric") kernel W = C (1 − r²/h²)⁴,
//! C = 5/(π h²) in 2D and 3465/(512 π h³) in 3D, as this LAMMPS version does.

/// 60/π: the 2D Lucy (1/r) dW/dr prefactor, times h⁻⁶ · (h − r)².
pub const LUCY_FD_2D: f64 = 19.098593171027440292;
/// 315/(4π): the 3D Lucy (1/r) dW/dr prefactor, times h⁻⁷ · (h − r)².
pub const LUCY_FD_3D: f64 = 25.066903536973515383;
/// 5/π: the 2D quartic kernel normalisation, times h⁻².
pub const QUARTIC_W_2D: f64 = 1.5915494309189533576;
/// 3465/(512π): the 3D quartic kernel normalisation used by `sph/rhosum`, times h⁻³.
pub const QUARTIC_W_3D: f64 = 2.1541870227086614782;

/// Spatial dimension, chosen once per compute and baked into the loops.
pub trait Dim {
    const THREE: bool;
    /// Lucy (1/r) dW/dr at distance r = sqrt(rsq) < h; `ih` = 1/h, `ihsq` = 1/h².
    fn lucy_fd(h: f64, r: f64, ih: f64, ihsq: f64) -> f64;
    /// Quartic kernel W at r² = rsq < h².
    fn quartic_w(rsq: f64, ih: f64, ihsq: f64) -> f64;
    /// Quartic kernel W at r = 0.
    fn quartic_w0(h: f64) -> f64;
}

pub struct D2;
pub struct D3;

impl Dim for D2 {
    const THREE: bool = false;
    #[inline(always)]
    fn lucy_fd(h: f64, r: f64, _ih: f64, ihsq: f64) -> f64 {
        let d = h - r;
        -LUCY_FD_2D * d * d * ihsq * ihsq * ihsq
    }
    #[inline(always)]
    fn quartic_w(rsq: f64, _ih: f64, ihsq: f64) -> f64 {
        let mut w = 1.0 - rsq * ihsq;
        w = w * w;
        w = w * w;
        QUARTIC_W_2D * w * ihsq
    }
    #[inline(always)]
    fn quartic_w0(h: f64) -> f64 {
        QUARTIC_W_2D / (h * h)
    }
}

impl Dim for D3 {
    const THREE: bool = true;
    #[inline(always)]
    fn lucy_fd(h: f64, r: f64, ih: f64, ihsq: f64) -> f64 {
        let d = h - r;
        -LUCY_FD_3D * d * d * ihsq * ihsq * ihsq * ih
    }
    #[inline(always)]
    fn quartic_w(rsq: f64, ih: f64, ihsq: f64) -> f64 {
        let mut w = 1.0 - rsq * ihsq;
        w = w * w;
        w = w * w;
        QUARTIC_W_3D * w * ihsq * ih
    }
    #[inline(always)]
    fn quartic_w0(h: f64) -> f64 {
        QUARTIC_W_3D / (h * h * h)
    }
}

/// Lucy kernel value W(r) (for tests and diagnostics).
pub fn lucy_w(r: f64, h: f64, three_d: bool) -> f64 {
    if r >= h {
        return 0.0;
    }
    let q = r / h;
    let c = if three_d {
        105.0 / (16.0 * std::f64::consts::PI * h * h * h)
    } else {
        5.0 / (std::f64::consts::PI * h * h)
    };
    c * (1.0 + 3.0 * q) * (1.0 - q).powi(3)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use std::f64::consts::PI;

    #[test]
    fn constants_are_the_closed_forms() {
        assert_relative_eq!(LUCY_FD_2D, 60.0 / PI, max_relative = 1e-15);
        assert_relative_eq!(LUCY_FD_3D, 315.0 / (4.0 * PI), max_relative = 1e-15);
        assert_relative_eq!(QUARTIC_W_2D, 5.0 / PI, max_relative = 1e-15);
        assert_relative_eq!(QUARTIC_W_3D, 3465.0 / (512.0 * PI), max_relative = 1e-15);
    }

    /// (1/r) dW/dr from the loops equals a central finite difference of W, divided by r.
    #[test]
    fn lucy_derivative_matches_finite_difference() {
        let h = 0.7;
        for &r in &[0.05, 0.2, 0.33, 0.5, 0.69] {
            let eps = 1e-6;
            for three in [false, true] {
                let fd = (lucy_w(r + eps, h, three) - lucy_w(r - eps, h, three)) / (2.0 * eps) / r;
                let (ih, ihsq) = (1.0 / h, 1.0 / (h * h));
                let k = if three { D3::lucy_fd(h, r, ih, ihsq) } else { D2::lucy_fd(h, r, ih, ihsq) };
                assert_relative_eq!(k, fd, max_relative = 1e-7);
            }
        }
    }

    /// Both kernels are normalised: ∫W dV = 1 (midpoint rule).
    #[test]
    fn kernels_are_normalised() {
        let h = 1.3;
        let n = 200_000;
        let dr = h / n as f64;
        let (mut l2, mut l3, mut q2, mut q3) = (0.0, 0.0, 0.0, 0.0);
        let (ih, ihsq) = (1.0 / h, 1.0 / (h * h));
        for k in 0..n {
            let r = (k as f64 + 0.5) * dr;
            l2 += lucy_w(r, h, false) * 2.0 * PI * r * dr;
            l3 += lucy_w(r, h, true) * 4.0 * PI * r * r * dr;
            q2 += D2::quartic_w(r * r, ih, ihsq) * 2.0 * PI * r * dr;
            q3 += D3::quartic_w(r * r, ih, ihsq) * 4.0 * PI * r * r * dr;
        }
        assert_relative_eq!(l2, 1.0, max_relative = 1e-8);
        assert_relative_eq!(l3, 1.0, max_relative = 1e-8);
        assert_relative_eq!(q2, 1.0, max_relative = 1e-8);
        assert_relative_eq!(q3, 1.0, max_relative = 1e-8);
        assert_relative_eq!(D3::quartic_w0(h), D3::quartic_w(0.0, ih, ihsq), max_relative = 1e-15);
    }
}
