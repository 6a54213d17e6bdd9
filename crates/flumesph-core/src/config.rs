//! Solver configuration: every numerical and physical option of the core, as the solver
//! reads it. It is derived from the case (case.rs), whose fields and defaults schema.py
//! declares once; `SolverConfig::check` re-checks the invariants the core relies on, so the
//! core is safe to drive directly from Rust too (`with_dx` gives a configuration for Rust
//! callers and tests). The serde defaults on fields added after checkpoints were first
//! written are the values that mean "as before the field existed" (checkpoint.rs).
use serde::{Deserialize, Serialize};

use crate::error::CoreError;
use crate::Real;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum KernelKind {
    /// Monaghan & Lattanzio (1985) cubic spline, support 2h.
    CubicSpline,
    /// Wendland (1995) C2 quintic, support 2h.
    WendlandC2,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum EosKind {
    /// Tait: P = B[(ρ/ρ₀)^γ − 1], B = c₀²ρ₀/γ.
    Tait,
    /// Linearised: P = c₀²(ρ − ρ₀).
    Linear,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ViscosityKind {
    /// Lo & Shao (2002) laminar viscosity with ν₀.
    Laminar,
    /// Monaghan (1992) artificial viscosity with α.
    Artificial,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TurbulenceKind {
    None,
    /// SPS with ν_t = (C_s Δ)²|S| (Gotoh et al. 2001; Dalrymple & Rogers 2006).
    Smagorinsky,
    /// SPS with ν_t = l_m²|S|, l_m from the Nezu & Nakagawa mixing length (paper Eq. 12-13).
    MixingLength,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FilterKind {
    None,
    /// Zeroth-order Shepard re-initialisation.
    Shepard,
    /// First-order moving-least-squares re-initialisation (Dilts 1999).
    Mls,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum IntegratorKind {
    /// SPHysics predictor-corrector (Monaghan 1989): two force evaluations per step.
    PredictorCorrector,
    /// SPHysics Verlet (Verlet 1967; Monaghan 1989 form): one force evaluation per step,
    /// with a first-order corrective step every `verlet_interval` steps.
    Verlet,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DiffusionKind {
    /// No density diffusion (SPHysics; the paper).
    #[default]
    None,
    /// Molteni & Colagrossi (2009) δ-SPH: δ h c₀ times an SPH Laplacian of ρ.
    Molteni,
    /// Fourtakas et al. (2019): the same with the hydrostatic part of the density difference
    /// removed, so a hydrostatic column is not diffused.
    Fourtakas,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum BoundaryKind {
    /// Dynamic boundary particles (Dalrymple & Knio 2001; SPHysics, the paper): the wall
    /// density follows the continuity equation, clamped to ρ ≥ ρ₀.
    #[default]
    #[serde(rename = "dbc")]
    Dynamic,
    /// Modified DBC (English et al. 2022): before each force evaluation the wall density is
    /// the fluid's, reconstructed to first order at the wall particle's mirror image across
    /// the wall line and extrapolated back (boundary/modified.rs).
    #[serde(rename = "mdbc")]
    Modified,
}

/// The wall lines of a geometry (m): a wall particle beyond or on one of them is mirrored
/// across it to find its ghost node (modified DBC).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct WallPlanes {
    pub x_lo: Option<Real>,
    pub x_hi: Option<Real>,
    pub y_lo: Option<Real>,
    pub y_hi: Option<Real>,
}

impl WallPlanes {
    /// The ghost node of a wall particle at (x, y): its mirror image across every wall line
    /// it lies on or beyond (a corner particle is mirrored through the corner).
    pub fn ghost(&self, x: Real, y: Real) -> (Real, Real) {
        let mirror = |v: Real, lo: Option<Real>, hi: Option<Real>| match (lo, hi) {
            (Some(a), _) if v <= a => 2.0 * a - v,
            (_, Some(b)) if v >= b => 2.0 * b - v,
            _ => v,
        };
        (mirror(x, self.x_lo, self.x_hi), mirror(y, self.y_lo, self.y_hi))
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Precision {
    /// Everything in f64 (the paper's and SPHysics' double precision).
    #[default]
    F64,
    /// The pair loop in f32 (separations from hi/lo f32 pairs of the f64 positions); state, integration,
    /// filters and the sums' results in f64.
    Mixed,
}

/// The pressure-gradient term (pressure/).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PressureGradient {
    /// −Σ_b m_b (P_a/ρ_a² + P_b/ρ_b²) ∇_a W_ab (SPHysics, the paper; conservative).
    #[default]
    Symmetric,
    /// The kernel-gradient-corrected difference form (Bonet & Lok 1999).
    Corrected,
    /// The symmetric form on P less a hydrostatic reference, whose gradient is added exactly
    /// (pressure/hydrostatic_split.rs; flume, sphere bed and channel).
    Split,
}

/// The speed particle shifting scales with (shifting.rs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ShiftSpeed {
    /// The particle's own |v| (Skillen et al. 2013; DualSPHysics).
    #[default]
    Flow,
    /// c₀: the transport-velocity form (Adami, Hu & Adams 2013).
    Sound,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DepthSource {
    /// H fixed to `total_depth`.
    Initial,
    /// H of the particle's column from the highest fluid particle in its x-bin,
    /// updated every `depth_update_interval` steps.
    Column,
}

/// Mixing-length closure parameters (paper Eq. 12-13).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MixingLengthConfig {
    pub kappa: Real,
    pub lambda: Real,
    /// The level the mixing length's y and H are measured from, m above the flume bed: 0
    /// (the zero-velocity level of the drag model's flat bed), or a resolved bed's zero-plane
    /// (geometry::SphereSection::mean_surface).
    #[serde(default)]
    pub origin: Real,
    /// Total depth H above the flume bed (the zero-velocity level) used when
    /// `depth_source = initial`, m.
    pub total_depth: Real,
    pub depth_source: DepthSource,
    pub depth_update_interval: u32,
}

/// Sphere-bed drag (paper Eq. 14-16).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BedDragConfig {
    pub enabled: bool,
    /// D, m.
    pub sphere_diameter: Real,
    /// h_d, height of the sphere tops above the flume bed, m.
    pub roughness_height: Real,
    /// C_d, dimensionless.
    pub drag_coefficient: Real,
    /// b, the unit width of the 2D model, m.
    pub unit_width: Real,
    /// The top of the layer the drag acts in, m (h_d where None; a hybrid bed's porous
    /// layer top).
    #[serde(default)]
    pub layer_top: Option<Real>,
    /// Δx used in A_d = 2 l_r Δx; the paper's form uses the particle spacing.
    /// `resolution_independent` replaces the per-particle strip by the drag per unit
    /// bed area (see bed/drag.rs).
    pub resolution_independent: bool,
}

fn default_verlet_interval() -> u32 {
    50
}

fn default_diffusion_delta() -> Real {
    0.1
}

pub(crate) fn default_split_margin() -> Real {
    0.0225
}

fn default_shifting_surface() -> Real {
    1.9
}

fn default_true() -> bool {
    true
}

impl Default for BedDragConfig {
    fn default() -> Self {
        BedDragConfig {
            enabled: false,
            sphere_diameter: 0.025,
            roughness_height: 0.01,
            drag_coefficient: 0.8,
            unit_width: 1.0,
            layer_top: None,
            resolution_independent: false,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SolverConfig {
    /// Initial particle spacing Δx, m.
    pub dx: Real,
    /// Smoothing length h, m.
    pub h: Real,
    pub kernel: KernelKind,
    /// Monaghan (2000) tensile correction (SPHysics applies it with the cubic spline).
    pub tensile_correction: bool,
    /// Reference density ρ₀, kg/m³.
    pub rho0: Real,
    /// Speed of sound c₀, m/s.
    pub c0: Real,
    pub eos: EosKind,
    /// Background pressure p_b added to the EOS, Pa (eos.rs; 0 but in the box).
    #[serde(default)]
    pub background_pressure: Real,
    /// Tait exponent γ.
    pub gamma: Real,
    pub viscosity: ViscosityKind,
    /// Kinematic viscosity ν₀, m²/s.
    pub nu: Real,
    /// Artificial viscosity α.
    pub artificial_alpha: Real,
    pub turbulence: TurbulenceKind,
    /// Smagorinsky constant C_s.
    pub smagorinsky_cs: Real,
    /// Isotropic SPS constant C_I.
    pub sps_ci: Real,
    /// SPS filter width Δ, m (SPHysics: Δx/√2).
    pub sps_delta: Real,
    pub mixing_length: MixingLengthConfig,
    pub bed_drag: BedDragConfig,
    /// XSPH ε (0 disables).
    pub xsph_epsilon: Real,
    /// Particle shifting coefficient A (shifting.rs; 0 disables, DualSPHysics uses 2).
    #[serde(default)]
    pub shifting: Real,
    /// ∇·r below which a particle counts as free surface and is not shifted.
    #[serde(default = "default_shifting_surface")]
    pub shifting_surface: Real,
    /// The continuity equation sees the shift: dρ_a/dt += Σ_b m_b (u_s,a − u_s,b)·∇_a W_ab
    /// with each particle's shift velocity u_s of the previous evaluation (shifting.rs), so
    /// a particle's density follows the volume its neighbours leave it as it moves; the
    /// shift's velocity correction is then off (shifting.rs). No effect when `shifting` = 0.
    #[serde(default)]
    pub shifting_continuity: bool,
    /// The pressure-gradient term (pressure/).
    #[serde(default)]
    pub pressure_gradient: PressureGradient,
    /// How far below the still-water surface the reference of `Split` ends, m.
    #[serde(default = "default_split_margin")]
    pub split_margin: Real,
    /// The reference surface y_r of `Split`, m (set by `Solver::from_geometry`: the still-water
    /// surface at start less `split_margin`).
    #[serde(default)]
    pub split_surface: Option<Real>,
    /// The speed the shift scales with (shifting.rs).
    #[serde(default)]
    pub shifting_speed: ShiftSpeed,
    /// Depth of the first wall layer below the wall line, in Δx (geometry.rs; flume and
    /// channel). 0: on the line (SPHysics). 0.25: the top layer's strip ends at the line.
    #[serde(default)]
    pub wall_offset: Real,
    pub density_filter: FilterKind,
    /// Steps between density filter applications.
    pub filter_interval: u32,
    /// Density diffusion term in the continuity equation.
    #[serde(default)]
    pub density_diffusion: DiffusionKind,
    /// Its coefficient δ (DualSPHysics and Fourtakas et al. 2019: 0.1).
    #[serde(default = "default_diffusion_delta")]
    pub diffusion_delta: Real,
    pub integrator: IntegratorKind,
    /// Verlet: steps between corrective (Euler) steps that re-couple φⁿ and φ^{n−1}
    /// (SPHysics: 50).
    #[serde(default = "default_verlet_interval")]
    pub verlet_interval: u32,
    pub cfl: Real,
    /// A step below this Δt is a blow-up, s.
    pub dt_min: Real,
    /// Allowed relative density band |ρ/ρ₀ − 1| before the run is declared unstable.
    pub density_band: Real,
    /// Gravity vector (g sinθ, −g cosθ), m/s².
    pub gravity: [Real; 2],
    /// Extra body acceleration, m/s².
    pub body_force: [Real; 2],
    /// Period in x, m (None: not periodic).
    pub periodic_length: Option<Real>,
    /// Period in y, m (None: not periodic; the doubly periodic box).
    #[serde(default)]
    pub periodic_height: Option<Real>,
    /// Vertical spacing Δy of the laid-out fluid rows, m (set by `Solver::from_geometry`;
    /// None: Δx). The column-depth estimate adds Δy/2 to the highest particle.
    #[serde(default)]
    pub row_spacing: Option<Real>,
    /// Wall treatment.
    #[serde(default)]
    pub boundary: BoundaryKind,
    /// The geometry's wall lines (set by `Solver::from_geometry`; needed by `"mdbc"`).
    #[serde(default)]
    pub wall_planes: Option<WallPlanes>,
    /// Neighbour-list skin as a fraction of the support radius 2h.
    pub neighbour_skin: Real,
    /// Worker threads (0: all cores).
    pub threads: usize,
    /// Measure the full pool against a single thread during the run and use the faster
    /// (see threads.rs); the results are the same bits either way.
    #[serde(default = "default_true")]
    pub adaptive_threads: bool,
    /// The instruction set the pair loop is compiled for (cpu.rs); None: this CPU's best.
    /// Like the thread count, it may change between a checkpoint and its resume.
    #[serde(default)]
    pub pair_loop: Option<crate::cpu::Isa>,
    /// Arithmetic of the pair loop.
    #[serde(default)]
    pub precision: Precision,
}

impl SolverConfig {
    /// A configuration with SPHysics-like defaults for spacing `dx`.
    pub fn with_dx(dx: Real) -> Self {
        SolverConfig {
            dx,
            h: 1.5 * dx,
            kernel: KernelKind::CubicSpline,
            tensile_correction: true,
            rho0: 1000.0,
            c0: 60.0,
            eos: EosKind::Tait,
            background_pressure: 0.0,
            gamma: 7.0,
            viscosity: ViscosityKind::Laminar,
            nu: 1.0e-6,
            artificial_alpha: 0.1,
            turbulence: TurbulenceKind::None,
            smagorinsky_cs: 0.12,
            sps_ci: 0.0066,
            sps_delta: dx / std::f64::consts::SQRT_2,
            mixing_length: MixingLengthConfig {
                kappa: 0.41,
                lambda: 0.09,
                origin: 0.0,
                total_depth: 0.046,
                depth_source: DepthSource::Column,
                depth_update_interval: 10,
            },
            bed_drag: BedDragConfig::default(),
            xsph_epsilon: 0.0,
            shifting: 0.0,
            shifting_surface: 1.9,
            shifting_continuity: false,
            shifting_speed: ShiftSpeed::Flow,
            pressure_gradient: PressureGradient::Symmetric,
            split_margin: default_split_margin(),
            split_surface: None,
            wall_offset: 0.0,
            density_filter: FilterKind::None,
            filter_interval: 30,
            density_diffusion: DiffusionKind::None,
            diffusion_delta: 0.1,
            integrator: IntegratorKind::PredictorCorrector,
            verlet_interval: 50,
            cfl: 0.15,
            dt_min: 1.0e-12,
            density_band: 0.2,
            gravity: [0.0, -9.81],
            body_force: [0.0, 0.0],
            periodic_length: None,
            periodic_height: None,
            row_spacing: None,
            boundary: BoundaryKind::Dynamic,
            wall_planes: None,
            neighbour_skin: 0.05,
            threads: 0,
            adaptive_threads: true,
            pair_loop: None,
            precision: Precision::F64,
        }
    }

    /// Kernel support radius 2h, m.
    pub fn support(&self) -> Real {
        2.0 * self.h
    }

    /// The reference surface y_r of the split pressure term for a still-water surface at
    /// `still_surface`, m: that surface less `split_margin` (pressure/hydrostatic_split.rs).
    pub fn split_surface_below(&self, still_surface: Real) -> Real {
        still_surface - self.split_margin
    }

    /// Checks the invariants the core relies on.
    pub fn check(&self) -> Result<(), CoreError> {
        crate::cpu::Isa::resolve(self.pair_loop)?;
        if self.pressure_gradient == PressureGradient::Split {
            if !(self.split_margin.is_finite() && self.split_margin >= 0.0) {
                return Err(CoreError::config("numerics.split_margin", format!("must be a depth ≥ 0 m, got {}", self.split_margin)));
            }
            if self.split_surface.is_none() {
                return Err(CoreError::config(
                    "numerics.pressure_gradient",
                    "\"split\" needs a still-water surface to hang its hydrostatic reference from: a flume (domain.kind = \"flume\") or a channel, built from its geometry",
                ));
            }
        }
        let positive = [
            ("numerics.dx", self.dx),
            ("numerics.h", self.h),
            ("fluid.density", self.rho0),
            ("fluid.sound_speed", self.c0),
            ("numerics.cfl", self.cfl),
            ("numerics.dt_min", self.dt_min),
        ];
        for (name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(CoreError::config(
                    name,
                    format!("must be a positive number, got {value}"),
                ));
            }
        }
        if self.cfl > 1.0 {
            return Err(CoreError::config(
                "numerics.cfl",
                format!("must be in (0, 1], got {}", self.cfl),
            ));
        }
        if !(self.nu >= 0.0) {
            return Err(CoreError::config(
                "fluid.viscosity",
                format!("must be ≥ 0, got {}", self.nu),
            ));
        }
        if self.filter_interval == 0 {
            return Err(CoreError::config(
                "numerics.filter_interval",
                "must be ≥ 1 step",
            ));
        }
        if !(self.shifting.is_finite() && self.shifting >= 0.0) {
            return Err(CoreError::config(
                "numerics.shifting",
                format!("must be a number ≥ 0 (0: off; DualSPHysics uses 2), got {}", self.shifting),
            ));
        }
        if !(self.shifting_surface >= 0.0 && self.shifting_surface <= 2.0) {
            return Err(CoreError::config(
                "numerics.shifting_surface",
                format!("must be in [0, 2] (∇·r is 2 inside the fluid in 2D), got {}", self.shifting_surface),
            ));
        }
        if !(self.diffusion_delta.is_finite() && self.diffusion_delta >= 0.0) {
            return Err(CoreError::config(
                "numerics.diffusion_delta",
                format!("must be a number ≥ 0, got {}", self.diffusion_delta),
            ));
        }
        if self.verlet_interval == 0 {
            return Err(CoreError::config(
                "numerics.verlet_interval",
                "must be ≥ 1 step",
            ));
        }
        if !(self.neighbour_skin >= 0.0 && self.neighbour_skin <= 1.0) {
            return Err(CoreError::config(
                "numerics.neighbour_skin",
                "must be in [0, 1]",
            ));
        }
        if self.boundary != BoundaryKind::Dynamic && self.wall_planes.is_none() {
            return Err(CoreError::config(
                "numerics.boundary",
                "\"mdbc\" is available for the flume and the channel (flat walls, built by Solver::from_geometry); a tank's corners are not filled to the kernel's reach by its wall lattice, and particles given directly have no wall lines: use \"dbc\"",
            ));
        }
        let cell = self.support() * (1.0 + self.neighbour_skin);
        for (field, what, period) in [("domain.length", "length", self.periodic_length), ("domain.height", "height", self.periodic_height)] {
            if let Some(l) = period {
                if !(l >= 3.0 * cell) {
                    return Err(CoreError::config(field, format!("periodic {what} {l} m must be at least 3 cells of 2h(1+skin) = {cell:.3e} m")));
                }
            }
        }
        if self.mixing_length.depth_update_interval == 0 {
            return Err(CoreError::config(
                "turbulence.depth_update_interval",
                "must be ≥ 1 step",
            ));
        }
        Ok(())
    }
}
