//! The case as the Python layer resolves and validates it (python/flumesph/schema.py, the
//! one declaration of every field and its default), section by section with the schema's
//! names, and what the core derives from it: the `SolverConfig` and the geometry. Every
//! field is required: the defaults live in schema.py. Fields the solver does not read
//! (output, statistics, surface, reference, time, name) are ignored.
use serde::Deserialize;

use crate::config::{
    BedDragConfig, BoundaryKind, DepthSource, DiffusionKind, EosKind, FilterKind, IntegratorKind, KernelKind, MixingLengthConfig,
    Precision, SolverConfig, TurbulenceKind, ViscosityKind,
};
use crate::geometry::GeometrySpec;
use crate::Real;

#[derive(Debug, Clone, Deserialize)]
pub struct Case {
    pub domain: Domain,
    pub fluid: Fluid,
    pub numerics: Numerics,
    pub turbulence: Turbulence,
    pub bed: Bed,
    pub body_force: BodyForce,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DomainKind {
    Flume,
    Channel,
    Tank,
    /// Periodic in x and y, no walls (the Taylor-Green vortex).
    Box,
}

#[derive(Debug, Clone, Deserialize)]
pub struct Domain {
    pub kind: DomainKind,
    /// m.
    pub length: Real,
    /// Water depth above the flume bed, m (flume; the mixing length's H at the start).
    pub depth: Real,
    /// Plate spacing (channel) or wall height (tank), m.
    pub height: Real,
    /// Bed slope S₀ = tan θ.
    pub slope: Real,
    /// g, m/s².
    pub gravity: Real,
    /// Tank: rectangles of fluid.
    pub fluid_blocks: Vec<crate::geometry::Block>,
}

#[derive(Debug, Clone, Deserialize)]
pub struct Fluid {
    pub density: Real,
    pub viscosity: Real,
    pub sound_speed: Real,
    pub eos: EosKind,
    pub gamma: Real,
    /// Pa (eos.rs).
    pub background_pressure: Real,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TensileCorrection {
    /// On with the cubic spline (as SPHysics), off with Wendland C2.
    Auto,
    On,
    Off,
}

#[derive(Debug, Clone, Deserialize)]
pub struct Numerics {
    pub dx: Real,
    pub h_over_dx: Real,
    pub kernel: KernelKind,
    pub tensile_correction: TensileCorrection,
    pub integrator: IntegratorKind,
    pub verlet_interval: u32,
    pub cfl: Real,
    pub xsph_epsilon: Real,
    pub shifting: Real,
    pub shifting_continuity: bool,
    pub shifting_surface: Real,
    pub shifting_speed: crate::config::ShiftSpeed,
    pub pressure_gradient: crate::config::PressureGradient,
    #[serde(default = "crate::config::default_split_margin")]
    pub split_margin: Real,
    pub viscosity: ViscosityKind,
    pub artificial_alpha: Real,
    pub density_filter: FilterKind,
    pub filter_interval: u32,
    pub density_diffusion: DiffusionKind,
    pub diffusion_delta: Real,
    pub boundary: BoundaryKind,
    pub wall_layers: usize,
    pub wall_offset: Real,
    pub neighbour_skin: Real,
    pub dt_min: Real,
    pub density_band: Real,
    pub adaptive_threads: bool,
    pub threads: usize,
    pub precision: Precision,
    /// "auto" (None) or an instruction set (cpu::Isa::from_setting).
    #[serde(default, deserialize_with = "crate::cpu::Isa::deserialize_setting")]
    pub pair_loop: Option<crate::cpu::Isa>,
}

#[derive(Debug, Clone, Deserialize)]
pub struct Turbulence {
    pub model: TurbulenceKind,
    pub smagorinsky_cs: Real,
    pub ci: Real,
    /// SPS filter width Δ, m (0: Δx/√2 as in SPHysics).
    pub filter_width: Real,
    pub kappa: Real,
    pub lambda: Real,
    pub depth: DepthSource,
    pub depth_update_interval: u32,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DragForm {
    /// A_d = 2 l_r Δx per particle (the paper).
    Paper,
    /// Δx replaced by the paper's 1.5 mm (bed/drag.rs).
    ResolutionIndependent,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BedModel {
    /// The sphere layer as a drag term on the fluid particles in it (bed/drag.rs).
    Drag,
    /// The spheres as wall particles on the section of the layer (geometry::SphereSection).
    Resolved,
    /// The spheres' caps above `porous_fraction` h_d as wall particles, the drag term in the
    /// fluid below them (the porous layer).
    Hybrid,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BedSection {
    /// Through the spheres' centres: circles of diameter D.
    Centreline,
    /// D/4 across from the centres: circles of diameter √3/2 D.
    Staggered,
}

#[derive(Debug, Clone, Deserialize)]
pub struct Bed {
    pub model: BedModel,
    pub section: BedSection,
    pub drag: bool,
    pub sphere_diameter: Real,
    pub roughness_height: Real,
    pub drag_coefficient: Real,
    pub unit_width: Real,
    pub drag_form: DragForm,
    /// bed.model = "hybrid": the top of the porous layer as a share of h_d.
    #[serde(default = "default_porous_fraction")]
    pub porous_fraction: Real,
}

fn default_porous_fraction() -> Real {
    0.5
}

#[derive(Debug, Clone, Deserialize)]
pub struct BodyForce {
    pub x: Real,
    pub y: Real,
}

impl Case {
    /// The geometry the domain section describes.
    pub fn geometry(&self) -> GeometrySpec {
        let d = &self.domain;
        match d.kind {
            DomainKind::Flume if self.bed.model != BedModel::Drag => GeometrySpec::SphereBed {
                length: d.length,
                depth: d.depth,
                diameter: self.bed.sphere_diameter,
                top: self.bed.roughness_height,
                staggered: self.bed.section == BedSection::Staggered,
                porous_top: self.porous_top(),
            },
            DomainKind::Flume => GeometrySpec::Flume { length: d.length, depth: d.depth },
            DomainKind::Channel => GeometrySpec::Channel { length: d.length, height: d.height },
            DomainKind::Tank => GeometrySpec::Tank { length: d.length, height: d.height, fluid_blocks: d.fluid_blocks.clone() },
            DomainKind::Box => GeometrySpec::Box { length: d.length, height: d.height },
        }
    }

    /// The top of a hybrid bed's porous layer, m above the flume bed (None for the others).
    pub fn porous_top(&self) -> Option<Real> {
        (self.bed.model == BedModel::Hybrid).then(|| self.bed.porous_fraction * self.bed.roughness_height)
    }

    /// The level the mixing length is measured from, m: a resolved (or hybrid) bed's mean
    /// surface of its whole circles (SphereSection::mean_surface over the laid-out length),
    /// the flume bed otherwise.
    pub fn zero_plane(&self) -> Real {
        match self.geometry() {
            GeometrySpec::SphereBed { length, diameter, top, staggered, .. } => {
                let period = (length / self.numerics.dx).round().max(1.0) * self.numerics.dx;
                crate::geometry::SphereSection::new(period, diameter, top, staggered).map_or(0.0, |b| b.mean_surface())
            }
            _ => 0.0,
        }
    }

    /// Layers of wall particles (numerics.wall_layers).
    pub fn wall_layers(&self) -> usize {
        self.numerics.wall_layers
    }

    /// The solver configuration this case determines. `periodic_length`, `row_spacing` and
    /// `wall_planes` come from the geometry (`Solver::from_geometry`).
    pub fn solver_config(&self) -> SolverConfig {
        let (n, f, t, b) = (&self.numerics, &self.fluid, &self.turbulence, &self.bed);
        let dx = n.dx;
        // g (sin θ, −cos θ), tan θ = S₀: the exact tilt, not the small-slope g(S₀, −1)
        let theta = self.domain.slope.atan();
        let g = self.domain.gravity;
        SolverConfig {
            dx,
            h: n.h_over_dx * dx,
            kernel: n.kernel,
            tensile_correction: match n.tensile_correction {
                TensileCorrection::On => true,
                TensileCorrection::Off => false,
                TensileCorrection::Auto => n.kernel == KernelKind::CubicSpline,
            },
            rho0: f.density,
            c0: f.sound_speed,
            eos: f.eos,
            background_pressure: f.background_pressure,
            gamma: f.gamma,
            viscosity: n.viscosity,
            nu: f.viscosity,
            artificial_alpha: n.artificial_alpha,
            turbulence: t.model,
            smagorinsky_cs: t.smagorinsky_cs,
            sps_ci: t.ci,
            sps_delta: if t.filter_width != 0.0 { t.filter_width } else { dx / Real::sqrt(2.0) },
            mixing_length: MixingLengthConfig {
                kappa: t.kappa,
                lambda: t.lambda,
                origin: self.zero_plane(),
                total_depth: self.domain.depth,
                depth_source: t.depth,
                depth_update_interval: t.depth_update_interval,
            },
            bed_drag: BedDragConfig {
                // a resolved bed is its own resistance; a hybrid one has the drag in its
                // porous layer only
                enabled: (b.drag && b.model == BedModel::Drag) || b.model == BedModel::Hybrid,
                layer_top: self.porous_top(),
                sphere_diameter: b.sphere_diameter,
                roughness_height: b.roughness_height,
                drag_coefficient: b.drag_coefficient,
                unit_width: b.unit_width,
                resolution_independent: b.drag_form == DragForm::ResolutionIndependent,
            },
            xsph_epsilon: n.xsph_epsilon,
            shifting: n.shifting,
            shifting_surface: n.shifting_surface,
            shifting_continuity: n.shifting_continuity,
            shifting_speed: n.shifting_speed,
            pressure_gradient: n.pressure_gradient,
            split_margin: n.split_margin,
            split_surface: None,
            wall_offset: n.wall_offset,
            density_filter: n.density_filter,
            filter_interval: n.filter_interval,
            density_diffusion: n.density_diffusion,
            diffusion_delta: n.diffusion_delta,
            integrator: n.integrator,
            verlet_interval: n.verlet_interval,
            cfl: n.cfl,
            dt_min: n.dt_min,
            density_band: n.density_band,
            gravity: [g * theta.sin(), -g * theta.cos()],
            body_force: [self.body_force.x, self.body_force.y],
            periodic_length: None,
            periodic_height: None,
            row_spacing: None,
            boundary: n.boundary,
            wall_planes: None,
            neighbour_skin: n.neighbour_skin,
            threads: n.threads,
            adaptive_threads: n.adaptive_threads,
            precision: n.precision,
            pair_loop: n.pair_loop,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn case(kernel: &str, tensile: &str, filter_width: Real, drag_form: &str) -> Case {
        let json = format!(
            r#"{{
            "name": "t", "time": {{"t_end": "auto"}},
            "domain": {{"kind": "flume", "length": 0.2, "depth": 0.046, "height": 0.05, "slope": 0.004, "gravity": 9.81, "fluid_blocks": []}},
            "fluid": {{"density": 1000.0, "viscosity": 1e-6, "sound_speed": 15.0, "eos": "tait", "gamma": 7.0, "background_pressure": 0.0}},
            "numerics": {{"dx": 0.0015, "h_over_dx": 1.5, "kernel": "{kernel}", "tensile_correction": "{tensile}", "integrator": "verlet",
                "verlet_interval": 50, "cfl": 0.15, "xsph_epsilon": 0.0, "shifting": 2.0, "shifting_continuity": false, "shifting_surface": 1.9, "shifting_speed": "flow", "pressure_gradient": "symmetric",
                "viscosity": "laminar", "artificial_alpha": 0.1, "density_filter": "none", "filter_interval": 30, "density_diffusion": "none",
                "diffusion_delta": 0.1, "boundary": "mdbc", "wall_layers": 6, "wall_offset": 0.25, "neighbour_skin": 0.05, "dt_min": 1e-9,
                "density_band": 0.2, "adaptive_threads": true, "threads": 0, "precision": "f64", "scheme": "validated"}},
            "turbulence": {{"model": "mixing-length", "smagorinsky_cs": 0.12, "ci": 0.0066, "filter_width": {filter_width}, "kappa": 0.41,
                "lambda": 0.09, "depth": "column", "depth_update_interval": 10}},
            "bed": {{"model": "drag", "section": "centreline", "drag": true, "sphere_diameter": 0.025, "roughness_height": 0.01, "drag_coefficient": 0.8, "unit_width": 0.43,
                "datum_below_top": 0.004, "drag_form": "{drag_form}"}},
            "body_force": {{"x": 0.0, "y": 0.0}}
        }}"#
        );
        serde_json::from_str(&json).unwrap()
    }

    #[test]
    fn the_solver_configuration_follows_from_the_case() {
        let c = case("wendland-c2", "auto", 0.0, "paper").solver_config();
        assert_eq!(c.h, 1.5 * 0.0015);
        assert!(!c.tensile_correction); // auto: off with Wendland C2
        assert_eq!(c.sps_delta, 0.0015 / Real::sqrt(2.0)); // 0: Δx/√2
        assert!(!c.bed_drag.resolution_independent);
        let theta = (0.004 as Real).atan();
        assert_eq!(c.gravity, [9.81 * theta.sin(), -9.81 * theta.cos()]);
        assert_eq!((c.nu, c.rho0, c.c0, c.mixing_length.total_depth), (1e-6, 1000.0, 15.0, 0.046));
        let c = case("cubic-spline", "auto", 0.002, "resolution-independent").solver_config();
        assert!(c.tensile_correction); // auto: on with the cubic spline, as SPHysics
        assert_eq!(c.sps_delta, 0.002);
        assert!(c.bed_drag.resolution_independent);
        assert!(!case("cubic-spline", "off", 0.0, "paper").solver_config().tensile_correction);
        assert!(case("wendland-c2", "on", 0.0, "paper").solver_config().tensile_correction);
        assert_eq!(case("wendland-c2", "on", 0.0, "paper").geometry(), GeometrySpec::Flume { length: 0.2, depth: 0.046 });
    }

    #[test]
    fn a_missing_field_is_named() {
        let e = serde_json::from_str::<Case>(r#"{"domain": {"kind": "flume"}}"#).unwrap_err().to_string();
        assert!(e.contains("missing field"), "{e}");
    }
}
