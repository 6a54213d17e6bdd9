//! Initial particle layouts: the periodic flume, the periodic channel, the tank and the
//! doubly periodic box.
//!
//! Fluid particles sit at cell centres ((i+½)Δx, (j+½)Δy). In a tank Δy = Δx; in a flume
//! or channel the layer of depth H holds n = round(H/Δx) rows at Δy = H/n, so the laid-out
//! depth is H exactly at every Δx (not n Δx), and each particle's mass ρΔxΔy is that of
//! the water it represents. Walls are dynamic
//! boundary particles laid as in SPHysics 2D: staggered layers Δx/2 apart, each particle
//! of mass ½ρ₀Δx² (so the wall's number density matches ρ₀). The first layer sits on
//! the wall line (y = 0 for a bed), or `wall_offset` Δx outside it in a flume or channel,
//! further layers outside that.
//! Start-up density is hydrostatic: P = ρ₀ g cosθ (H − y) through the EOS, mass = ρΔx².
use std::collections::BTreeSet;

use serde::{Deserialize, Serialize};

use crate::config::WallPlanes;
use crate::eos::Eos;
use crate::error::CoreError;
use crate::state::{ParticleKind, Particles};
use crate::Real;

/// A rectangle of fluid [x0, x1] × [y0, y1], m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Block {
    pub x: [Real; 2],
    pub y: [Real; 2],
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum GeometrySpec {
    /// Periodic in x, a bed of wall particles at y = 0, free surface at y = depth.
    Flume { length: Real, depth: Real },
    /// A flume whose bed is a row of spheres resolved as wall particles: the section of the
    /// sphere layer (circles of diameter `diameter` along the flume, their tops at `top`
    /// above the flume bed y = 0, the flume bed below), periodic in x, free surface at y =
    /// depth. `staggered`: the section D/4 off the spheres' centreline, whose circles are
    /// √3/2 D across with the same centres, so lower tops and deeper gaps. `porous_top`
    /// (bed.model = "hybrid"): only the circles' caps above that height are solid; below it,
    /// down to the flume bed, the section is fluid (the porous layer, where the drag acts).
    SphereBed {
        length: Real,
        depth: Real,
        diameter: Real,
        top: Real,
        staggered: bool,
        #[serde(default)]
        porous_top: Option<Real>,
    },
    /// Periodic in x, walls at y = 0 and y = height.
    Channel { length: Real, height: Real },
    /// Periodic in x (period `length`) and y (period `height`), fluid everywhere, no walls.
    Box { length: Real, height: Real },
    /// Closed walls at x = 0, x = length and y = 0 up to `height`; fluid blocks inside.
    Tank {
        length: Real,
        height: Real,
        fluid_blocks: Vec<Block>,
    },
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum InitialVelocity {
    Rest,
    Uniform {
        u: Real,
    },
    /// u(y) by linear interpolation in a table (constant beyond its ends).
    Profile {
        y: Vec<Real>,
        u: Vec<Real>,
    },
    /// The Taylor-Green vortex of speed `u` in a box of side `length` (k = 2π/L):
    /// u = −U cos kx sin ky, v = U sin kx cos ky, with its pressure
    /// p = −ρ₀U²/4 (cos 2kx + cos 2ky) (`pressure`). It decays as exp(−2νk²t) in speed,
    /// exp(−4νk²t) = exp(−16π²νt/L²) in kinetic energy (Taylor & Green 1937).
    TaylorGreen { u: Real, length: Real },
    /// A linear standing wave of amplitude `amplitude` (m) and wavelength `wavelength` on
    /// still water of depth `depth` above the bed y = 0, at the phase where the surface is
    /// level and the speed largest (k = 2π/λ, ω² = gk tanh kd):
    /// u = −aω cosh k y / sinh kd · sin kx, v = aω sinh k y / sinh kd · cos kx, so the
    /// surface then rises as η = a sin ωt cos kx (Airy; Lamb 1932 §227).
    StandingWave { amplitude: Real, wavelength: Real, depth: Real, gravity: Real },
}

impl InitialVelocity {
    /// (u, v) at (x, y), m/s.
    pub fn velocity(&self, x: Real, y: Real) -> [Real; 2] {
        use std::f64::consts::PI;
        match self {
            InitialVelocity::Rest => [0.0, 0.0],
            InitialVelocity::Uniform { u } => [*u, 0.0],
            InitialVelocity::Profile { y: ys, u: us } => [interpolate(ys, us, y), 0.0],
            InitialVelocity::TaylorGreen { u, length } => {
                let k = 2.0 * PI / length;
                [-u * (k * x).cos() * (k * y).sin(), u * (k * x).sin() * (k * y).cos()]
            }
            InitialVelocity::StandingWave { amplitude, wavelength, depth, gravity } => {
                let k = 2.0 * PI / wavelength;
                let omega = (gravity * k * (k * depth).tanh()).sqrt();
                let s = amplitude * omega / (k * depth).sinh();
                [-s * (k * y).cosh() * (k * x).sin(), s * (k * y).sinh() * (k * x).cos()]
            }
        }
    }

    /// The pressure that belongs to the field, above the hydrostatic one, Pa (ρ₀ = `rho0`).
    pub fn pressure(&self, rho0: Real, x: Real, y: Real) -> Real {
        match self {
            InitialVelocity::TaylorGreen { u, length } => {
                let k = 2.0 * std::f64::consts::PI / length;
                -0.25 * rho0 * u * u * ((2.0 * k * x).cos() + (2.0 * k * y).cos())
            }
            _ => 0.0,
        }
    }
}

fn interpolate(xs: &[Real], ys: &[Real], x: Real) -> Real {
    if xs.is_empty() {
        return 0.0;
    }
    if x <= xs[0] {
        return ys[0];
    }
    for i in 1..xs.len() {
        if x <= xs[i] {
            let t = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
            return ys[i - 1] + t * (ys[i] - ys[i - 1]);
        }
    }
    ys[ys.len() - 1]
}

/// Number of whole spacings nearest to `length` (lengths are rounded to a multiple of Δx;
/// the Python layer reports the rounding to the user).
fn cells(field: &str, length: Real, dx: Real) -> Result<usize, CoreError> {
    let n = (length / dx).round();
    if !(n >= 1.0) {
        return Err(CoreError::config(
            field,
            format!("{length} m is shorter than one particle spacing Δx = {dx} m"),
        ));
    }
    Ok(n as usize)
}

pub struct Layout {
    pub particles: Particles,
    pub periodic_length: Option<Real>,
    /// Period in y (the box), m.
    pub periodic_height: Option<Real>,
    /// The wall lines (modified DBC mirrors wall particles across them); None for the tank,
    /// whose corners the staggered wall lattice does not fill to the kernel's reach.
    pub wall_planes: Option<WallPlanes>,
    /// Highest fluid level at start, m.
    pub surface: Real,
    /// Vertical spacing Δy of the fluid rows, m (Δx in a tank).
    pub row_spacing: Real,
}

/// The section of a row of spheres on the flume bed (GeometrySpec::SphereBed): circles of
/// radius r centred at ((k + ½) L/n, y_c) for the n = L/D spheres of a period L, and the half
/// plane y < 0 of the flume bed below; with `porous_top` y_p only the circles' caps above y_p
/// (the hybrid bed: fluid between y = 0 and the caps).
#[derive(Debug, Clone, Copy)]
pub struct SphereSection {
    pub period: Real,
    pub count: usize,
    pub radius: Real,
    pub centre_y: Real,
    pub porous_top: Option<Real>,
}

impl SphereSection {
    /// The section of spheres of `diameter` whose tops are at `top` above the flume bed, in
    /// a period `period` that holds a whole number of them (to 5 % of D); `staggered`: D/4 off their
    /// centreline (radius √(R² − (D/4)²), the same centres).
    pub fn new(period: Real, diameter: Real, top: Real, staggered: bool) -> Result<Self, CoreError> {
        if !(diameter > 0.0) {
            return Err(CoreError::config("bed.sphere_diameter", format!("{diameter} must be positive for bed.model = \"resolved\"")));
        }
        // the laid-out length is whole Δx, so the spheres sit period/count apart, within
        // Δx/2 of D (their diameter stays D)
        let count = (period / diameter).round() as usize;
        if count == 0 || (count as Real * diameter - period).abs() > 0.05 * diameter {
            return Err(CoreError::config(
                "domain.length",
                format!("{period} m must hold a whole number of spheres of bed.sphere_diameter = {diameter} m for bed.model = \"resolved\" (the bed repeats with the period)"),
            ));
        }
        if !(top > 0.0 && top <= diameter) {
            return Err(CoreError::config("bed.roughness_height", format!("{top} m must be in (0, bed.sphere_diameter = {diameter} m] for bed.model = \"resolved\": the sphere tops above the flume bed")));
        }
        let r_sphere = 0.5 * diameter;
        let offset = if staggered { 0.25 * diameter } else { 0.0 };
        Ok(SphereSection { period, count, radius: (r_sphere * r_sphere - offset * offset).sqrt(), centre_y: top - r_sphere, porous_top: None })
    }

    /// The hybrid bed's section: only the caps above `porous_top` (in (0, the section's top))
    /// solid, fluid below them down to the flume bed.
    pub fn with_porous_top(self, porous_top: Real) -> Result<Self, CoreError> {
        if !(porous_top > 0.0 && porous_top < self.top()) {
            return Err(CoreError::config(
                "bed.porous_fraction",
                format!("gives a porous layer top of {porous_top} m, which must lie between the flume bed and the sphere tops ({} m) for bed.model = \"hybrid\"", self.top()),
            ));
        }
        Ok(SphereSection { porous_top: Some(porous_top), ..self })
    }

    /// Height of the section's highest point above the flume bed, m.
    pub fn top(&self) -> Real {
        self.centre_y + self.radius
    }

    /// The mean height of the bed's surface over a period, m above the flume bed: the
    /// zero-plane the mixing length is measured from over a resolved bed (about 0.73 h_d for
    /// condition 1's centreline section). The surface is the highest circle's top or the
    /// flume bed, averaged over the pitch by the midpoint rule on 4000 points (to ~1e-7 m).
    pub fn mean_surface(&self) -> Real {
        let pitch = self.period / self.count as Real;
        let n = 4000;
        let sum: Real = (0..n)
            .map(|k| {
                let xi = (k as Real + 0.5) / n as Real * pitch - 0.5 * pitch;
                let w = self.radius * self.radius - xi * xi;
                if w > 0.0 { (self.centre_y + w.sqrt()).max(0.0) } else { 0.0 }
            })
            .sum();
        sum / n as Real
    }

    /// Signed distance from (x, y) to the solid (negative inside), m: the least of the
    /// circles' (or caps') and the flume bed's (exact outside but for the caps' corners, where
    /// it is less; inside, the depth under the nearest surface).
    pub fn signed_distance(&self, x: Real, y: Real) -> Real {
        let pitch = self.period / self.count as Real;
        // the nearest centre in x, periodically
        let k = ((x / pitch) - 0.5).round();
        let mut dx = x - (k + 0.5) * pitch;
        dx -= self.period * (dx / self.period).round();
        let d_circle = (dx * dx + (y - self.centre_y) * (y - self.centre_y)).sqrt() - self.radius;
        match self.porous_top {
            // the cap: the circle and the half plane above y_p
            Some(yp) => d_circle.max(yp - y).min(y),
            None => d_circle.min(y),
        }
    }
}

/// One row of `nx` wall particles at height y (wall layer k: odd layers staggered by Δx/2).
fn wall_row(p: &mut Particles, nx: usize, dx: Real, k: usize, y: Real, rho: Real, mass: Real) {
    let off = if k % 2 == 1 { 0.5 * dx } else { 0.0 };
    for i in 0..nx {
        p.push(i as Real * dx + off, y, 0.0, 0.0, rho, mass, ParticleKind::Wall);
    }
}

/// `ny` rows of `nx` fluid particles at the centres of Δx × Δy cells, density ρ(y),
/// mass ρ(y)ΔxΔy, velocity `initial`.
fn fluid_rows(p: &mut Particles, nx: usize, ny: usize, dx: Real, dy: Real, rho_at: impl Fn(Real) -> Real, initial: &InitialVelocity) {
    for j in 0..ny {
        let y = (j as Real + 0.5) * dy;
        let rho = rho_at(y);
        for i in 0..nx {
            let x = (i as Real + 0.5) * dx;
            let [u, v] = initial.velocity(x, y);
            p.push(x, y, u, v, rho, rho * dx * dy, ParticleKind::Fluid);
        }
    }
}

/// Builds the particles of `spec` with spacing `dx` and `wall_layers` wall layers, the first
/// `wall_offset` Δx outside the wall line (flume and channel; a tank's walls stay on it).
#[allow(clippy::too_many_arguments)]
pub fn build(
    spec: &GeometrySpec,
    dx: Real,
    wall_layers: usize,
    wall_offset: Real,
    eos: &Eos,
    g_normal: Real,
    initial: &InitialVelocity,
) -> Result<Layout, CoreError> {
    if wall_layers == 0 {
        return Err(CoreError::config("numerics.wall_layers", "must be ≥ 1"));
    }
    let rho0 = eos.rho0;
    let hydro = |surface: Real, y: Real| eos.density(rho0 * g_normal * (surface - y).max(0.0));
    let wall_mass = 0.5 * rho0 * dx * dx;
    let mut p = Particles::default();
    match spec {
        GeometrySpec::Flume { length, depth } => {
            let nx = cells("domain.length", *length, dx)?;
            let ny = cells("domain.depth", *depth, dx)?;
            let dy = *depth / ny as Real;
            for k in 0..wall_layers {
                let y = -(k as Real * 0.5 + wall_offset) * dx;
                wall_row(&mut p, nx, dx, k, y, hydro(*depth, y).max(rho0), wall_mass);
            }
            fluid_rows(&mut p, nx, ny, dx, dy, |y| hydro(*depth, y), initial);
            Ok(Layout {
                particles: p,
                periodic_length: Some(nx as Real * dx),
                periodic_height: None,
                surface: *depth,
                row_spacing: dy,
                wall_planes: Some(WallPlanes { y_lo: Some(0.0), ..Default::default() }),
            })
        }
        GeometrySpec::SphereBed { length, depth, diameter, top, staggered, porous_top } => {
            let nx = cells("domain.length", *length, dx)?;
            let ny = cells("domain.depth", *depth, dx)?;
            let dy = *depth / ny as Real;
            let l = nx as Real * dx;
            let mut bed = SphereSection::new(l, *diameter, *top, *staggered)?;
            if let Some(yp) = *porous_top {
                bed = bed.with_porous_top(yp)?;
            }
            // walls: the half-spacing checkerboard of the flat bed's staggered layers, the
            // points from the solid's surface (less the offset) to wall_layers Δx/2 into it
            let (deep, shallow) = (-(wall_layers as Real * 0.5 + wall_offset) * dx, -wall_offset * dx);
            let lowest = (deep / (0.5 * dx)).floor() as i64 - 1;
            let highest = ((bed.top() + dx) / (0.5 * dx)).ceil() as i64;
            for j in lowest..=highest {
                let y = j as Real * 0.5 * dx;
                for i in 0..2 * nx as i64 {
                    if (i + j).rem_euclid(2) != 0 {
                        continue;
                    }
                    let x = i as Real * 0.5 * dx;
                    let d = bed.signed_distance(x, y);
                    if d <= shallow + 1e-9 * dx && d > deep + 1e-9 * dx {
                        p.push(x, y, 0.0, 0.0, hydro(*depth, y).max(rho0), wall_mass, ParticleKind::Wall);
                    }
                }
            }
            // fluid: the flat flume's rows, less the cells within Δx/2 of the solid
            for j in 0..ny {
                let y = (j as Real + 0.5) * dy;
                let rho = hydro(*depth, y);
                for i in 0..nx {
                    let x = (i as Real + 0.5) * dx;
                    if bed.signed_distance(x, y) >= 0.5 * dx - 1e-9 * dx {
                        let [u, v] = initial.velocity(x, y);
                        p.push(x, y, u, v, rho, rho * dx * dy, ParticleKind::Fluid);
                    }
                }
            }
            Ok(Layout { particles: p, periodic_length: Some(l), periodic_height: None, surface: *depth, row_spacing: dy, wall_planes: None })
        }
        GeometrySpec::Channel { length, height } => {
            let nx = cells("domain.length", *length, dx)?;
            let ny = cells("domain.height", *height, dx)?;
            let dy = *height / ny as Real;
            for k in 0..wall_layers {
                let out = (k as Real * 0.5 + wall_offset) * dx;
                for y in [-out, *height + out] {
                    wall_row(&mut p, nx, dx, k, y, hydro(*height, y).max(rho0), wall_mass);
                }
            }
            fluid_rows(&mut p, nx, ny, dx, dy, |y| hydro(*height, y), initial);
            Ok(Layout {
                particles: p,
                periodic_length: Some(nx as Real * dx),
                periodic_height: None,
                surface: *height,
                row_spacing: dy,
                wall_planes: Some(WallPlanes { y_lo: Some(0.0), y_hi: Some(*height), ..Default::default() }),
            })
        }
        GeometrySpec::Tank {
            length,
            height,
            fluid_blocks,
        } => {
            if wall_offset != 0.0 {
                return Err(CoreError::config("numerics.wall_offset", format!("{wall_offset} is for a flume or a channel; a tank's walls stay on its wall lines (use 0)")));
            }
            let nx = cells("domain.length", *length, dx)?;
            let ny = cells("domain.height", *height, dx)?;
            let (length, height) = (&(nx as Real * dx), &(ny as Real * dx));
            if fluid_blocks.is_empty() {
                return Err(CoreError::config(
                    "domain.fluid_blocks",
                    "a tank needs at least one fluid block",
                ));
            }
            let surface = fluid_blocks
                .iter()
                .map(|b| b.y[1])
                .fold(Real::NEG_INFINITY, Real::max);
            // Walls on a half-spacing lattice; a set removes corner duplicates deterministically.
            let mut walls: BTreeSet<(i64, i64)> = BTreeSet::new();
            let (nx2, ny2) = (2 * nx as i64, 2 * ny as i64);
            for k in 0..wall_layers as i64 {
                let off = k % 2; // staggered by Δx/2 (one half-unit)
                                 // bottom: y = −k/2 Δx, x from −k/2 to L + k/2
                let mut i = -k + off;
                while i <= nx2 + k {
                    walls.insert((i, -k));
                    i += 2;
                }
                // sides: x = −k/2 Δx and L + k/2 Δx, y from 0 to height
                let mut j = off;
                while j <= ny2 {
                    walls.insert((-k, j));
                    walls.insert((nx2 + k, j));
                    j += 2;
                }
            }
            for (i, j) in walls {
                let (x, y) = (i as Real * 0.5 * dx, j as Real * 0.5 * dx);
                p.push(
                    x,
                    y,
                    0.0,
                    0.0,
                    hydro(surface, y).max(rho0),
                    wall_mass,
                    ParticleKind::Wall,
                );
            }
            for (bi, b) in fluid_blocks.iter().enumerate() {
                let field = format!("domain.fluid_blocks[{bi}]");
                if !(b.x[0] >= 0.0
                    && b.x[1] <= *length + 1e-12
                    && b.x[0] < b.x[1]
                    && b.y[0] >= 0.0
                    && b.y[0] < b.y[1]
                    && b.y[1] <= *height + 1e-12)
                {
                    return Err(CoreError::config(&field, format!("x {:?}, y {:?} must lie inside the tank [0, {length}] × [0, {height}] m", b.x, b.y)));
                }
                let i0 = (b.x[0] / dx).round() as usize;
                let i1 = (b.x[1] / dx).round() as usize;
                let j0 = (b.y[0] / dx).round() as usize;
                let j1 = (b.y[1] / dx).round() as usize;
                for j in j0..j1 {
                    let y = (j as Real + 0.5) * dx;
                    let rho = hydro(b.y[1], y);
                    for i in i0..i1 {
                        let x = (i as Real + 0.5) * dx;
                        let [u, v] = initial.velocity(x, y);
                        p.push(x, y, u, v, rho, rho * dx * dx, ParticleKind::Fluid);
                    }
                }
            }
            Ok(Layout {
                particles: p,
                periodic_length: None,
                periodic_height: None,
                surface,
                row_spacing: dx,
                wall_planes: None,
            })
        }
        GeometrySpec::Box { length, height } => {
            // square cells: both periods in whole Δx
            let nx = cells("domain.length", *length, dx)?;
            let ny = cells("domain.height", *height, dx)?;
            let (l, hgt) = (nx as Real * dx, ny as Real * dx);
            for j in 0..ny {
                let y = (j as Real + 0.5) * dx;
                for i in 0..nx {
                    let x = (i as Real + 0.5) * dx;
                    let [u, v] = initial.velocity(x, y);
                    let rho = eos.density(initial.pressure(rho0, x, y));
                    p.push(x, y, u, v, rho, rho * dx * dx, ParticleKind::Fluid);
                }
            }
            Ok(Layout { particles: p, periodic_length: Some(l), periodic_height: Some(hgt), surface: hgt, row_spacing: dx, wall_planes: None })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::EosKind;

    #[test]
    fn the_sphere_bed_lays_walls_in_the_spheres_and_fluid_clear_of_them() {
        let eos = Eos::new(EosKind::Tait, 1000.0, 15.0, 7.0);
        let (dx, d, top, depth) = (0.0015, 0.025, 0.01, 0.046);
        for staggered in [false, true] {
            let spec = GeometrySpec::SphereBed { length: 0.2, depth, diameter: d, top, staggered, porous_top: None };
            let l = build(&spec, dx, 6, 0.25, &eos, 9.81, &InitialVelocity::Rest).unwrap();
            let period = l.periodic_length.unwrap();
            let bed = SphereSection::new(period, d, top, staggered).unwrap();
            assert_eq!(bed.count, 8);
            // the section's top: D/2 above the centres (centreline), √3/4 D (staggered)
            let expect = if staggered { top - 0.5 * d + 0.75f64.sqrt() * 0.5 * d } else { top };
            assert!((bed.top() - expect).abs() < 1e-12, "{} against {expect}", bed.top());
            let p = &l.particles;
            let (mut walls, mut fluid, mut highest) = (0, 0, Real::NEG_INFINITY);
            for i in 0..p.len() {
                let sd = bed.signed_distance(p.x[i], p.y[i]);
                if p.kind[i] == ParticleKind::Wall {
                    walls += 1;
                    highest = highest.max(p.y[i]);
                    // from 0.25 Δx (the offset) to 3.25 Δx (6 layers Δx/2 apart) inside the solid
                    assert!(sd <= -0.25 * dx + 1e-12 && sd > -3.25 * dx - 1e-12, "wall at ({}, {}) is {sd} from the surface", p.x[i], p.y[i]);
                    assert_eq!(p.mass[i], 0.5 * 1000.0 * dx * dx);
                    // on the half-spacing checkerboard of the flat bed's staggered layers
                    let (a, b) = ((p.x[i] / (0.5 * dx)).round() as i64, (p.y[i] / (0.5 * dx)).round() as i64);
                    assert_eq!((a + b).rem_euclid(2), 0);
                } else {
                    fluid += 1;
                    assert!(sd >= 0.5 * dx - 1e-12, "fluid at ({}, {}) is {sd} from the surface", p.x[i], p.y[i]);
                    assert!(p.y[i] < depth);
                }
            }
            // the highest wall particle lies within Δx of the section's top, below it
            assert!(highest <= bed.top() - 0.25 * dx + 1e-12 && highest > bed.top() - 1.25 * dx, "highest wall {highest}, top {}", bed.top());
            // every fluid cell of the flat flume at least Δx/2 clear of the solid is laid out
            let (nx, ny) = ((0.2 / dx).round() as usize, (depth / dx).round() as usize);
            let dy = depth / ny as Real;
            let clear = (0..nx).flat_map(|i| (0..ny).map(move |j| ((i as Real + 0.5) * dx, (j as Real + 0.5) * dy))).filter(|&(x, y)| bed.signed_distance(x, y) >= 0.5 * dx - 1e-9 * dx).count();
            assert_eq!(fluid, clear);
            // a solid area of about the section's: walls × Δx²/2 fills the layers' depth
            assert!(walls > 8 * 20 && fluid > nx * (ny - (top / dx).ceil() as usize));
        }
        assert!(SphereSection::new(0.2, 0.03, 0.01, false).is_err(), "0.2 m is not a whole number of 30 mm spheres");
        // the mean surface of touching circles whose centres sit on the flume bed: πr/4
        let half = SphereSection::new(0.1, 0.025, 0.0125, false).unwrap();
        assert!((half.mean_surface() - std::f64::consts::PI * 0.0125 / 4.0).abs() < 1e-7, "{}", half.mean_surface());
        // condition 1's bed: between the flume bed and the tops, about 0.73 h_d
        let c1 = SphereSection::new(0.1995, 0.025, 0.01, false).unwrap().mean_surface();
        assert!(c1 > 0.7 * 0.01 && c1 < 0.76 * 0.01, "{c1}");
        assert!(SphereSection::new(0.2, 0.025, 0.03, false).is_err(), "tops above the sphere diameter");
    }

    #[test]
    fn the_hybrid_bed_keeps_the_caps_solid_and_the_layer_below_them_fluid() {
        let eos = Eos::new(EosKind::Tait, 1000.0, 15.0, 7.0);
        let (dx, d, top, depth, yp) = (0.0015, 0.025, 0.01, 0.046, 0.005);
        let spec = GeometrySpec::SphereBed { length: 0.2, depth, diameter: d, top, staggered: false, porous_top: Some(yp) };
        let l = build(&spec, dx, 4, 0.25, &eos, 9.81, &InitialVelocity::Rest).unwrap();
        let bed = SphereSection::new(l.periodic_length.unwrap(), d, top, false).unwrap().with_porous_top(yp).unwrap();
        let whole = SphereSection::new(l.periodic_length.unwrap(), d, top, false).unwrap();
        let p = &l.particles;
        let (mut under_caps, mut in_gaps) = (0, 0);
        for i in 0..p.len() {
            let (x, y) = (p.x[i], p.y[i]);
            if p.kind[i] == ParticleKind::Wall {
                // walls in the caps (above y_p) or in the flume bed (below y = 0), never in the layer
                assert!(y > yp || y < 0.0, "wall at ({x}, {y}) inside the porous layer");
                assert!(bed.signed_distance(x, y) <= -0.25 * dx + 1e-12);
            } else {
                assert!(bed.signed_distance(x, y) >= 0.5 * dx - 1e-12, "fluid at ({x}, {y}) inside a cap");
                if y < yp {
                    // fluid where the whole spheres would be solid: the layer under the caps
                    if whole.signed_distance(x, y) < 0.0 { under_caps += 1 } else { in_gaps += 1 }
                }
            }
        }
        // the layer holds fluid under the caps as well as in the gaps between them
        assert!(under_caps > 8 * 5 && in_gaps > 0, "{under_caps} under the caps, {in_gaps} in the gaps");
        // the layer's top must lie between the flume bed and the tops
        let s = SphereSection::new(0.2, d, top, false).unwrap();
        assert!(s.with_porous_top(0.0).is_err() && s.with_porous_top(top).is_err() && s.with_porous_top(0.5 * top).is_ok());
    }

    #[test]
    fn flume_counts_and_mass() {
        let eos = Eos::new(EosKind::Tait, 1000.0, 60.0, 7.0);
        let dx = 0.0015;
        let l = build(
            &GeometrySpec::Flume {
                length: 0.2,
                depth: 0.045,
            },
            dx,
            2,
            0.0,
            &eos,
            9.81,
            &InitialVelocity::Uniform { u: 0.3 },
        )
        .unwrap();
        let nx = (0.2f64 / dx).round() as usize;
        assert_eq!(l.particles.n_fluid(), nx * 30);
        assert_eq!(nx, 133);
        assert_eq!(l.particles.n_wall(), nx * 2);
        // Fluid mass = ∫ρ dA within the hydrostatic compression (ρ₀gH/c₀²·ρ₀ per m² is tiny).
        let m: Real = (0..l.particles.len())
            .filter(|&i| l.particles.kind[i] == ParticleKind::Fluid)
            .map(|i| l.particles.mass[i])
            .sum();
        let expected = 1000.0 * 133.0 * dx * 0.045;
        assert!((m - expected).abs() / expected < 1e-3, "{m}");
    }

    #[test]
    fn rounds_length_to_whole_spacings() {
        let eos = Eos::new(EosKind::Tait, 1000.0, 60.0, 7.0);
        let l = build(
            &GeometrySpec::Flume {
                length: 0.2,
                depth: 0.046,
            },
            0.0015,
            2,
            0.0,
            &eos,
            9.81,
            &InitialVelocity::Rest,
        )
        .unwrap();
        // The paper's channel: 133 columns × (31 fluid + 2 wall rows) = 4389 particles; the
        // length is a whole number of Δx, the depth is exact (31 rows 46/31 mm apart).
        assert_eq!(l.particles.len(), 4389);
        assert!((l.periodic_length.unwrap() - 0.1995).abs() < 1e-12);
        assert!((l.surface - 0.046).abs() < 1e-12);
        assert!((l.row_spacing - 0.046 / 31.0).abs() < 1e-15);
    }

    #[test]
    fn the_laid_out_depth_and_mass_are_exact_at_every_spacing() {
        let eos = Eos::new(EosKind::Tait, 1000.0, 60.0, 7.0);
        let depth = 0.046;
        for dx in [0.001, 0.0015, 0.002, 0.003] {
            let l = build(&GeometrySpec::Flume { length: 0.06, depth }, dx, 2, 0.0, &eos, 9.81, &InitialVelocity::Rest).unwrap();
            let p = &l.particles;
            let fluid: Vec<usize> = (0..p.len()).filter(|&i| p.kind[i] == ParticleKind::Fluid).collect();
            let nx = (0.06 / dx).round();
            let dy = l.row_spacing;
            // the top row's half-cell ends on the surface: depth exact to rounding
            let top = fluid.iter().map(|&i| p.y[i]).fold(Real::NEG_INFINITY, Real::max);
            assert!((top + 0.5 * dy - depth).abs() < 1e-12, "dx {dx}: top {top}, dy {dy}");
            assert!((dy - dx).abs() <= 0.5 * dx * dx / depth + 1e-15, "dx {dx}: dy {dy}");
            // Σ m = ∫ρ dA over the laid-out area, with ρ the hydrostatic density of each row
            let m: Real = fluid.iter().map(|&i| p.mass[i]).sum();
            let exact: Real = fluid.iter().map(|&i| p.rho[i] * dx * dy).sum();
            assert!((m - exact).abs() < 1e-12 * exact, "dx {dx}: {m} vs {exact}");
            let area = nx * dx * depth;
            let volume: Real = fluid.iter().map(|&i| p.mass[i] / p.rho[i]).sum();
            assert!((volume - area).abs() < 1e-12 * area, "dx {dx}: Σ m/ρ {volume} vs {area}");
        }
    }

    #[test]
    fn wall_offset_moves_the_wall_layers_out_of_the_fluid() {
        let eos = Eos::new(EosKind::Tait, 1000.0, 60.0, 7.0);
        let dx = 0.003;
        let walls_y = |spec: &GeometrySpec, offset: Real| -> Vec<Real> {
            let l = build(spec, dx, 6, offset, &eos, 9.81, &InitialVelocity::Rest).unwrap();
            let p = &l.particles;
            let mut y: Vec<Real> = (0..p.len()).filter(|&i| p.kind[i] == ParticleKind::Wall).map(|i| p.y[i]).collect();
            y.sort_by(|a, b| a.partial_cmp(b).unwrap());
            y.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
            y
        };
        let flume = GeometrySpec::Flume { length: 0.03, depth: 0.012 };
        let on_line = walls_y(&flume, 0.0);
        let lower = walls_y(&flume, 0.25);
        assert_eq!(on_line.len(), 6);
        for (a, b) in on_line.iter().zip(&lower) {
            assert!((b - (a - 0.25 * dx)).abs() < 1e-12, "{a} {b}");
        }
        // with the offset, the top layer's strip, Δx/2 high, ends on the wall line y = 0
        assert!((lower[5] + 0.25 * dx).abs() < 1e-12);
        // a channel's lid moves out by the same amount
        let channel = GeometrySpec::Channel { length: 0.03, height: 0.012 };
        let y = walls_y(&channel, 0.25);
        assert!((y[y.len() - 1] - (0.012 + 2.75 * dx)).abs() < 1e-12 && (y[0] + 2.75 * dx).abs() < 1e-12);
        // a tank refuses it, naming the field
        let tank = GeometrySpec::Tank { length: 0.03, height: 0.03, fluid_blocks: vec![Block { x: [0.0, 0.01], y: [0.0, 0.01] }] };
        let e = build(&tank, dx, 2, 0.25, &eos, 9.81, &InitialVelocity::Rest).err().unwrap();
        assert!(e.to_string().contains("numerics.wall_offset"), "{e}");
    }
}
