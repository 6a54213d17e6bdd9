//! The hybrid bed's drag (bed.model = "hybrid"): the drag term acts in its porous layer only,
//! y ≤ layer_top, and there exactly as over the drag model's bed; above it, between the
//! resolved caps, the fluid feels none.
use flumesph_core::bed::drag;
use flumesph_core::geometry::{GeometrySpec, InitialVelocity};
use flumesph_core::{ParticleKind, Real, Solver, SolverConfig};

fn rates_with(layer_top: Option<Real>) -> Vec<(Real, Real, Real)> {
    let dx = 1.0e-3;
    let mut c = SolverConfig::with_dx(dx);
    c.gravity = [0.05, -9.81];
    c.threads = 1;
    c.bed_drag.enabled = true;
    c.bed_drag.roughness_height = 0.008;
    c.bed_drag.sphere_diameter = 0.02;
    c.bed_drag.layer_top = layer_top;
    let spec = GeometrySpec::Flume { length: 0.04, depth: 0.02 };
    let s = Solver::from_geometry(c, &spec, 2, &InitialVelocity::Uniform { u: 0.1 }).unwrap();
    let (r, p) = (s.rates(), &s.particles);
    (0..p.len()).filter(|&i| p.kind[i] == ParticleKind::Fluid).map(|i| (p.y[i], p.u[i], r[i].ax)).collect()
}

#[test]
fn the_drag_acts_below_the_porous_layer_top_only() {
    let (whole, porous) = (rates_with(None), rates_with(Some(0.004)));
    let (mut above, mut below) = (0, 0);
    for (&(y, u, ax_whole), &(_, _, ax_porous)) in whole.iter().zip(&porous) {
        let f = drag::acceleration(y, u, 0.02, 0.008, 0.8, 1.0e-3, 1.0);
        if y <= 0.004 {
            below += 1;
            assert_eq!(ax_porous, ax_whole, "at y = {y}: the layer's drag is the drag model's");
        } else {
            // above the layer the same rate without the drag (to the rounding of the sum)
            assert!((ax_porous - (ax_whole - f)).abs() <= 1e-12 * (1.0 + ax_whole.abs()), "at y = {y}: {ax_porous} against {} without the drag {f}", ax_whole - f);
            if f != 0.0 {
                above += 1;
            }
        }
    }
    assert!(below > 0 && above > 0, "{below} particles in the layer, {above} with drag above it");
}
