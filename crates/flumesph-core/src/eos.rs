//! Equations of state for weakly-compressible SPH (SPHysics user guide §1.4).
//!
//! Tait (Batchelor 1967; Monaghan 1994): P = B[(ρ/ρ₀)^γ − 1], B = c₀²ρ₀/γ, γ = 7.
//! Linear: P = c₀²(ρ − ρ₀), adequate for these low-Mach flows (paper §2).
//! ρ₀ [kg/m³], c₀ [m/s], P [Pa].
use crate::config::EosKind;
use crate::Real;

#[derive(Debug, Clone, Copy)]
pub struct Eos {
    pub kind: EosKind,
    pub rho0: Real,
    pub c0: Real,
    pub gamma: Real,
    b: Real,
}

impl Eos {
    pub fn new(kind: EosKind, rho0: Real, c0: Real, gamma: Real) -> Self {
        Eos {
            kind,
            rho0,
            c0,
            gamma,
            b: c0 * c0 * rho0 / gamma,
        }
    }

    #[inline(always)]
    pub fn pressure(&self, rho: Real) -> Real {
        match self.kind {
            EosKind::Tait => {
                let r = rho / self.rho0;
                // γ = 7 is the SPHysics value; powi keeps it exact and fast.
                if self.gamma == 7.0 {
                    let r2 = r * r;
                    self.b * (r2 * r2 * r2 * r - 1.0)
                } else {
                    self.b * (r.powf(self.gamma) - 1.0)
                }
            }
            EosKind::Linear => self.c0 * self.c0 * (rho - self.rho0),
        }
    }

    /// Density for pressure P (the inverse of `pressure`), for hydrostatic start-up.
    pub fn density(&self, p: Real) -> Real {
        match self.kind {
            EosKind::Tait => self.rho0 * (1.0 + p / self.b).powf(1.0 / self.gamma),
            EosKind::Linear => self.rho0 + p / (self.c0 * self.c0),
        }
    }

    /// Local sound speed c = (dP/dρ)^½, m/s.
    #[inline(always)]
    pub fn sound_speed(&self, rho: Real) -> Real {
        match self.kind {
            EosKind::Tait => {
                let r = rho / self.rho0;
                // c² = c₀² (ρ/ρ₀)^(γ−1); γ = 7 gives c = c₀ r³ without a pow call.
                if self.gamma == 7.0 {
                    self.c0 * r * r * r
                } else {
                    self.c0 * r.powf(0.5 * (self.gamma - 1.0))
                }
            }
            EosKind::Linear => self.c0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn density_inverts_pressure() {
        for kind in [EosKind::Tait, EosKind::Linear] {
            let eos = Eos::new(kind, 1000.0, 60.0, 7.0);
            for p in [0.0, 100.0, 4513.0, -50.0] {
                let rho = eos.density(p);
                assert!(
                    (eos.pressure(rho) - p).abs() < 1e-8 * (1.0 + p.abs()),
                    "{kind:?} {p}"
                );
            }
            assert_eq!(eos.pressure(1000.0), 0.0);
        }
    }

    #[test]
    fn tait_sound_speed_is_dp_drho() {
        let eos = Eos::new(EosKind::Tait, 1000.0, 60.0, 7.0);
        let rho = 1003.0;
        let d = 1e-4;
        let c2 = (eos.pressure(rho + d) - eos.pressure(rho - d)) / (2.0 * d);
        assert!((c2.sqrt() - eos.sound_speed(rho)).abs() < 1e-6 * eos.sound_speed(rho));
    }
}
