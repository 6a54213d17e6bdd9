//! Shepard density filter (zeroth order; Panizzo 2004, Colagrossi & Landrini 2003):
//! ρ_a ← Σ_b m_b W_ab / Σ_b (m_b/ρ_b) W_ab, the sums including b = a.
use super::mls_dilts_1999::Sums;
use crate::Real;

#[inline(always)]
pub fn density(s: &Sums) -> Real {
    s.m_w / s.a[0]
}
