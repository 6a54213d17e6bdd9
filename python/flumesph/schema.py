"""Every case field, declared once: name, type, unit, default, bounds and meaning.

The TOML loader, the `--set` overrides, the CLI help and docs/case-reference.md are all
generated from this table, so they cannot drift apart.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any


@dataclass(frozen=True)
class Field:
    key: str  # dotted: section.name
    kind: str  # "float", "int", "bool", "str", "choice", "float-or-choice", "blocks", "floats"
    default: Any
    unit: str
    doc: str
    low: float | None = None  # inclusive unless low_open
    high: float | None = None  # inclusive unless high_open
    low_open: bool = False
    high_open: bool = False
    choices: tuple[str, ...] = field(default_factory=tuple)

    def allowed(self) -> str:
        """What is allowed, in words, for error messages and docs."""
        if self.kind == "choice":
            return "one of " + ", ".join(f'"{c}"' for c in self.choices)
        if self.kind == "bool":
            return "true or false"
        if self.kind == "blocks":
            return "a list of { x = [x0, x1], y = [y0, y1] } rectangles in m"
        if self.kind == "floats":
            return "a list of numbers"
        if self.kind == "str":
            return "a string"
        rng = self.range_text()
        if self.kind == "float-or-choice":
            alt = " or ".join(f'"{c}"' for c in self.choices)
            return f"a number {rng} or {alt}".replace("  ", " ")
        noun = "an integer" if self.kind == "int" else "a number"
        return f"{noun} {rng}".strip()

    def range_text(self) -> str:
        if self.low is None and self.high is None:
            return ""
        lo = "(" if self.low_open else "["
        hi = ")" if self.high_open else "]"
        a = "-∞" if self.low is None else f"{self.low:g}"
        b = "∞" if self.high is None else f"{self.high:g}"
        if self.low is None:
            lo = "("
        if self.high is None:
            hi = ")"
        return f"in {lo}{a}, {b}{hi}"


F = Field
FIELDS: tuple[Field, ...] = (
    F("name", "str", "case", "", "Case name, reported in summary.json."),
    # domain
    F("domain.kind", "choice", "flume", "", "Geometry: periodic flume with a bed and a free surface; periodic channel between a bed and a lid; a closed tank with fluid blocks; or a box, periodic in x and y with no walls and no free surface (domain.length × domain.height, both whole Δx; the Taylor-Green vortex).", choices=("flume", "channel", "tank", "box")),
    F("domain.length", "float", 0.2, "m", "Streamwise length (the period for flume and channel), rounded to a whole number of Δx.", low=0.0, low_open=True, high=100.0),
    F("domain.depth", "float", 0.046, "m", "Flume: initial water depth above the bed (total depth H), laid out exactly: round(H/Δx) rows H/round(H/Δx) apart, each particle of mass ρΔxΔy.", low=0.0, low_open=True, high=10.0),
    F("domain.height", "float", 0.05, "m", "Channel: plate spacing, laid out exactly as domain.depth; tank: wall height; box: the period in y; the last two rounded to a whole number of Δx.", low=0.0, low_open=True, high=100.0),
    F("domain.slope", "float", 0.0, "-", "Bed slope S₀ = tan θ; gravity is tilted to g(sin θ, −cos θ).", low=-1.0, high=1.0),
    F("domain.gravity", "float", 9.81, "m/s²", "Magnitude of gravity.", low=0.0, high=100.0),
    F("domain.fluid_blocks", "blocks", [], "m", "Tank: rectangles of fluid at the start."),
    # fluid
    F("fluid.density", "float", 1000.0, "kg/m³", "Reference density ρ₀.", low=0.0, low_open=True, high=1e5),
    F("fluid.viscosity", "float", 1.0e-6, "m²/s", "Kinematic viscosity ν₀ (Lo & Shao laminar term).", low=0.0, high=10.0),
    F("fluid.sound_speed", "float", 60.0, "m/s", "Numerical speed of sound c₀ (keep ≥ 10× the flow speed).", low=0.0, low_open=True, high=1e5),
    F("fluid.eos", "choice", "tait", "", "Equation of state: Tait P = B[(ρ/ρ₀)^γ − 1] or linear P = c₀²(ρ − ρ₀).", choices=("tait", "linear")),
    F("fluid.gamma", "float", 7.0, "-", "Tait exponent γ.", low=1.0, high=10.0),
    F("fluid.background_pressure", "float-or-choice", "auto", "Pa", "Background pressure p_b added to the equation of state (P = P_eos(ρ) + p_b, so ρ = ρ₀ where P = p_b): keeps the pressure positive in a flow without a free surface whose own pressure goes negative (the Taylor-Green vortex needs p_b ≥ ρ₀U²/2). \"auto\": ρ₀U² in a box (U = initial.speed or the uniform initial.velocity) under the validated and sphysics schemes, 0 under low-dissipation (its transport-velocity shift keeps the particles ordered instead) and everywhere else. Box and channel only: a free surface holds no background pressure.", low=0.0, high=1e9, choices=("auto",)),
    # numerics
    F("numerics.scheme", "choice", "validated", "", "Which numerics the unset fields default to. validated: the numerics that reproduce the 1D column model on the rough-bed conditions (flume: Wendland C2 kernel with particle shifting, modified DBC bed of 6 layers a quarter Δx below the bed line, no density filter, Verlet; tank: Fourtakas density diffusion in place of the MLS filter; the condition presets add their protocol: column-profile start, c₀ 15 m/s, window from the relaxation time) (docs/validation.md). sphysics: the paper's SPHysics 2D numerics and protocol (cubic spline with the tensile correction, MLS filter every 30 steps, predictor-corrector; conditions: uniform start at Table 1's U, c₀ 60 m/s, 120 s, statistics after 100 s; the bed stays mdbc, the paper's DBC is numerics.boundary = \"dbc\" with numerics.wall_layers = 2). low-dissipation: the numerics that dissipate least on the exact references (docs/research.md, \"Numerical dissipation\"): in a box the transport-velocity shift in place of the background pressure (Wendland C2, no density filter, numerics.shifting = 3 with numerics.shifting_speed = \"sound\"); in a flume the validated numerics with Fourtakas density diffusion, which keeps a standing wave that the validated numerics lose; in a tank or channel the validated numerics. Fields you set yourself win over any of them.", choices=("validated", "sphysics", "low-dissipation")),
    F("numerics.dx", "float", 0.0015, "m", "Initial particle spacing Δx.", low=0.0, low_open=True, high=1.0),
    F("numerics.h_over_dx", "float", 1.5, "-", "Smoothing length h as a multiple of Δx.", low=1.0, high=3.0),
    F("numerics.kernel", "choice", "cubic-spline", "", "Smoothing kernel.", choices=("cubic-spline", "wendland-c2")),
    F("numerics.tensile_correction", "choice", "auto", "", "Monaghan (2000) tensile correction: auto = on with the cubic spline (as SPHysics), off with Wendland.", choices=("auto", "on", "off")),
    F("numerics.integrator", "choice", "predictor-corrector", "", "Time integration: the SPHysics predictor-corrector (two force evaluations per step, the paper's), or the SPHysics Verlet scheme (one evaluation per step, a corrective step every numerics.verlet_interval steps or sooner where viscosity limits the step).", choices=("predictor-corrector", "verlet")),
    F("numerics.verlet_interval", "int", 50, "steps", "Verlet: the most steps between corrective (first-order) steps (SPHysics: 50); fewer where the viscous time-step bound Δt_ν limits them, at most Δt_ν/Δt (docs/numerics.md).", low=1, high=1_000_000),
    F("numerics.cfl", "float", 0.15, "-", "CFL number of the variable time step.", low=0.0, low_open=True, high=1.0),
    F("numerics.xsph_epsilon", "float", 0.0, "-", "XSPH ε (0: off, as in the paper).", low=0.0, high=1.0),
    F("numerics.shifting", "float", 0.0, "-", "Particle shifting coefficient A (Lind et al. 2012 in the form of Skillen et al. 2013, as DualSPHysics: each step a fluid particle also moves by −A h |v| Δt ∇C, towards sparser particles, and its velocity follows the field it moves through, unless numerics.shifting_continuity). 0: off, as in the paper; DualSPHysics uses 2.", low=0.0, high=10.0),
    F("numerics.shifting_continuity", "bool", False, "-", "With particle shifting, the particles move at v + u_s in the continuity equation too: dρ_a/dt += Σ_b m_b (u_s,a − u_s,b)·∇W_ab with each particle's shift velocity u_s of the previous force evaluation, so a particle's density follows the volume it is given and the layer keeps its volume; the particle carries its momentum along the shift (no velocity correction). False: the shift moves particles without changing their density (DualSPHysics), and an ordered flume layer slowly expands (docs/numerics.md, \"The shift in the continuity equation\"). Experimental: it held at c₀ = 15 m/s (3 mm for 120 s; 1.5 mm for 16-25 s from either start, Verlet or predictor-corrector), but broke the rows of a 1.5 mm run at c₀ = 60 m/s (predictor-corrector, uniform start) after 10 s; keep it to c₀ = 15 m/s. No effect without shifting."),
    F("numerics.pressure_gradient", "choice", "symmetric", "", "The pressure-gradient term: symmetric, −Σ m_b (P_a/ρ_a² + P_b/ρ_b²) ∇W_ab (SPHysics, the paper; conserves momentum, but between disordered particles it adds the pressure times the kernel's zero-order residue Σ V_b ∇W_ab, a numerical stress); corrected, the kernel-gradient-corrected difference form −(1/ρ_a) M_a⁻¹ Σ V_b (P_b − P_a) ∇W_ab (Bonet & Lok 1999), exact for any linear pressure on any arrangement, so a hydrostatic pressure exerts ρg and nothing else (docs/physics.md); split, the symmetric form on P − P_r(y), P_r the hydrostatic pressure below the still-water surface at start lowered by numerics.split_margin, with −∇P_r/ρ added exactly: conservative, and the zero-order error is carried by P − P_r instead of the whole hydrostatic pressure (flume and channel only; docs/physics.md). A research option: it takes out the lattice friction of a deep, weakly forced flume, but the particle rows come apart and the water swells in condition 1 (docs/research.md, \"Lattice friction over the drag bed\").", choices=("symmetric", "corrected", "split")),
    F("numerics.split_margin", "float", 0.0225, "m", "With numerics.pressure_gradient = \"split\": how far below the still-water surface at start the hydrostatic reference ends; below it the pair loop sees about ρ₀ g cosθ times this depth, which keeps its pressure positive under surface waves and acoustic noise. A depth, not a number of h, so that Δx leaves it alone: 22.5 mm held condition 1's particle rows at Δx = 1.5 and 3 mm with numerics.shifting_continuity, 11 mm did not at 1.5 mm (docs/research.md). Must be below the water depth.", low=0.0, high=1.0),
    F("numerics.shifting_speed", "choice", "flow", "", "The speed the shift scales with: flow, the particle's own |v| (Skillen et al. 2013, DualSPHysics); sound, c₀: u_s = −A h c₀ ∇C, the transport velocity of Adami, Hu & Adams (2013), which goes on ordering the particles where the flow is slow (stagnation points) and needs no background pressure; their p_b = ρ₀c₀² at CFL 0.15 is A = 0.3 (docs/numerics.md).", choices=("flow", "sound")),
    F("numerics.shifting_surface", "float", 1.9, "-", "Particles whose ∇·r is below this (2 inside the fluid in 2D, about 1 at the free surface) are not shifted (DualSPHysics' ShiftTFS). 1.9 keeps the band whose kernel the surface truncates unshifted: with DualSPHysics' 1.5 the surface of a 30 s flume run rose by 6.5 mm.", low=0.0, high=2.0),
    F("numerics.viscosity", "choice", "laminar", "", "Viscous term: Lo & Shao laminar (ν₀) or Monaghan artificial (α).", choices=("laminar", "artificial")),
    F("numerics.artificial_alpha", "float", 0.1, "-", "Artificial viscosity α (with numerics.viscosity = \"artificial\").", low=0.0, high=10.0),
    F("numerics.density_filter", "choice", "mls", "", "Density re-initialisation filter.", choices=("mls", "shepard", "none")),
    F("numerics.filter_interval", "int", 30, "steps", "Steps between density filter applications.", low=1, high=1_000_000),
    F("numerics.density_diffusion", "choice", "none", "", "Density diffusion in the continuity equation, between fluid particles: none (SPHysics, the paper), molteni (Molteni & Colagrossi 2009 δ-SPH: δ h c₀ ∇²ρ), or fourtakas (Fourtakas et al. 2019: the same less the hydrostatic density difference, so still water is not diffused). Usually with numerics.density_filter = \"none\"; in the flume over the DBC bed that combination lost particles through the bed within 1-7 s (docs/numerics.md), so keep the MLS filter there.", choices=("none", "molteni", "fourtakas")),
    F("numerics.diffusion_delta", "float", 0.1, "-", "δ of the density diffusion (Molteni & Colagrossi; DualSPHysics: 0.1).", low=0.0, high=1.0),
    F("numerics.boundary", "choice", "dbc", "", "Wall treatment: dbc (dynamic boundary particles, Dalrymple & Knio 2001: each wall particle's density follows its own continuity equation, clamped to ρ ≥ ρ₀; SPHysics, the paper), mdbc (modified DBC after English et al. 2022: before each force evaluation every wall particle takes the fluid density fitted at its mirror image across the wall line, carried down the hydrostatic gradient; removes DBC's wall-density ratchet, the gap it opens over a flume bed and most of the bed friction. mdbc needs numerics.wall_layers = 6 (the first fluid row's kernel reach below the bed) and a flume or channel (docs/numerics.md).", choices=("dbc", "mdbc")),
    F("numerics.wall_layers", "int", 2, "-", "Layers of dynamic boundary particles, Δx/2 apart, staggered (SPHysics: 2).", low=1, high=12),
    F("numerics.wall_offset", "float", 0.0, "-", "Depth of the first wall layer below the wall line, in Δx (flume and channel). 0 puts it on the line (SPHysics, the paper). Each wall particle stands for a strip Δx/2 high, so at 0 the top layer overlaps the first fluid row by Δx/4, and with particle shifting that row lifts by about Δx/4. 0.25 ends the strip on the line (the validated flume numerics).", low=0.0, high=1.0),
    F("numerics.neighbour_skin", "float", 0.05, "-", "Verlet-list skin as a fraction of the support 2h.", low=0.0, high=1.0),
    F("numerics.dt_min", "float", 1.0e-9, "s", "A time step below this is reported as a blow-up.", low=0.0, low_open=True, high=1.0),
    F("numerics.density_band", "float", 0.2, "-", "A density outside ρ₀(1 ± band) is reported as a blow-up.", low=0.0, low_open=True, high=10.0),
    F("numerics.adaptive_threads", "bool", True, "", "Measure the thread pool against a single thread during the run and use the faster (a busy machine can make one thread faster); results are the same bits either way."),
    F("numerics.threads", "int", 0, "-", "Worker threads (0: all cores).", low=0, high=1024),
    F("numerics.precision", "choice", "f64", "", "Arithmetic of the pair loop: f64 everywhere (the paper's double precision), or mixed: the pair terms in f32 (16 lanes per AVX-512 register where the CPU has AVX-512, else 8) with separations from hi/lo f32 pairs of the positions (about 1e-9 m) and state, EOS, integration and filters in f64 (docs/performance.md: speed and effect on the results).", choices=("f64", "mixed")),
    F("numerics.pair_loop", "choice", "auto", "", "Instruction set of the pair loop: auto (the best this CPU has: avx512, avx2 or portable), or one pinned. f64 gives the same bits with every one; mixed sums 16 lanes with avx512 and 8 otherwise, so its results differ between them by f32 rounding (about 1e-7 of a field): pin avx2 for the same bits on AVX2 and AVX-512 machines. A CPU without the pinned set refuses the case. Like the thread count, it may change on --resume.", choices=("auto", "portable", "avx2", "avx512")),
    # turbulence
    F("turbulence.model", "choice", "none", "", "Sub-particle-scale closure.", choices=("none", "smagorinsky", "mixing-length")),
    F("turbulence.smagorinsky_cs", "float", 0.12, "-", "Smagorinsky constant C_s.", low=0.0, high=10.0),
    F("turbulence.ci", "float", 0.0066, "-", "Isotropic SPS constant C_I.", low=0.0, high=1.0),
    F("turbulence.filter_width", "float", 0.0, "m", "SPS filter width Δ (0: Δx/√2 as in SPHysics).", low=0.0, high=1.0),
    F("turbulence.kappa", "float", 0.41, "-", "von Kármán constant κ of the mixing length.", low=0.0, low_open=True, high=1.0),
    F("turbulence.lambda", "float", 0.09, "-", "Outer mixing-length ratio λ (l_m = λH above y/H = λ/κ).", low=0.0, low_open=True, high=1.0),
    F("turbulence.depth", "choice", "column", "", "H in the mixing length: the local column depth (free surface of each 2h-wide column) or the initial depth.", choices=("column", "initial")),
    F("turbulence.depth_update_interval", "int", 10, "steps", "Steps between updates of the column depth.", low=1, high=1_000_000),
    # bed
    F("bed.model", "choice", "drag", "", "How the bed of spheres acts on the flow. drag: the drag term of bed.drag on the fluid inside the roughness layer (the paper's); resolved: the spheres as wall particles on the section of the layer (circles of diameter bed.sphere_diameter along the flume, their tops at bed.roughness_height, domain.length a whole number of diameters), no drag term; hybrid: the caps of those circles above bed.porous_fraction h_d as wall particles, and below them, down to the flume bed, a porous layer of fluid in which the drag term of bed.drag acts (its constant and form as for the drag model); for resolved and hybrid, unless given, numerics.boundary = \"dbc\" and numerics.density_diffusion = \"fourtakas\" (docs/physics.md, \"The resolved bed\", \"The hybrid bed\"). hybrid is a research option, not validated.", choices=("drag", "resolved", "hybrid")),
    F("bed.porous_fraction", "float", 0.5, "", "bed.model = \"hybrid\": the top of the porous layer as a share of bed.roughness_height h_d; the sphere caps above it are walls, the fluid below it feels the drag term. The layer must hold at least one particle row (its top at least Δx above the flume bed).", low=0.0, high=1.0, low_open=True, high_open=True),
    F("bed.section", "choice", "centreline", "", "bed.model = \"resolved\": which section of the hexagonal sphere layer. centreline: through the sphere centres (circles of diameter D); staggered: D/4 across (circles √3/2 D across with the same centres: lower tops, deeper gaps).", choices=("centreline", "staggered")),
    F("bed.drag", "bool", False, "", "Drag of a bed of spheres on fluid inside the roughness layer (paper Eq. 14-16)."),
    F("bed.sphere_diameter", "float", 0.025, "m", "Sphere diameter D.", low=0.0, low_open=True, high=1.0),
    F("bed.roughness_height", "float", 0.01, "m", "h_d: height of the sphere tops above the flume bed.", low=0.0, high=1.0),
    F("bed.drag_coefficient", "float", 0.8, "-", "Drag coefficient C_d.", low=0.0, high=10.0),
    F("bed.unit_width", "float", 1.0, "m", "b, the unit width of the 2D model in the drag.", low=0.0, low_open=True, high=100.0),
    F("bed.datum_below_top", "float", 0.004, "m", "Depth of the measurement datum y₀ below the sphere tops (y₀ = h_d − this): water depth and depth-averaged velocity are taken above y₀.", low=0.0, high=1.0),
    F("bed.drag_form", "choice", "paper", "", "paper: A_d = 2 l_r Δx per particle; resolution-independent: Δx replaced by 1.5 mm.", choices=("paper", "resolution-independent")),
    # forcing and start
    F("body_force.x", "float", 0.0, "m/s²", "Extra streamwise body acceleration.", low=-1e4, high=1e4),
    F("body_force.y", "float", 0.0, "m/s²", "Extra bed-normal body acceleration.", low=-1e4, high=1e4),
    F("initial.velocity", "float-or-choice", "rest", "m/s", "Initial velocity: a number (uniform streamwise), \"rest\", \"profile\" (the table initial.profile_y, initial.profile_u), \"column\" (the steady 1D column-model profile of this case; flume only), \"taylor-green\" (box only: u = −U cos kx sin ky, v = U sin kx cos ky, k = 2π/domain.length, with its pressure; U = initial.speed) or \"standing-wave\" (flume only, no slope: the linear standing wave of amplitude initial.wave_amplitude and wavelength domain.length at its level phase, where the speed is largest; docs/physics.md).", low=-100.0, high=100.0, choices=("rest", "profile", "column", "taylor-green", "standing-wave")),
    F("initial.speed", "float", 1.0, "m/s", "The Taylor-Green vortex's speed U (initial.velocity = \"taylor-green\").", low=0.0, low_open=True, high=100.0),
    F("initial.wave_amplitude", "float", 0.004, "m", "The standing wave's amplitude a (initial.velocity = \"standing-wave\"): the surface rises to a above still water.", low=0.0, low_open=True, high=10.0),
    F("initial.profile_y", "floats", [], "m", "Heights of the initial velocity table (increasing)."),
    F("initial.profile_u", "floats", [], "m/s", "Velocities of the initial velocity table."),
    F("time.t_end", "float-or-choice", 1.0, "s", "Simulated time to run to. \"auto\": 2.5 T after a start from the column profile, where T = U/(2 g S₀) is the e-folding time of the bulk momentum balance (flume with a slope; U the column model's), otherwise the paper's 120 s.", low=0.0, low_open=True, high=1e6, choices=("auto",)),
    F("time.stop", "choice", "t_end", "", "When the run ends: t_end, at time.t_end; converged, as soon as the statistics window is at least statistics.min_window long and its depth-averaged velocity U has a 95 % uncertainty (the autocorrelated mean's interval combined with the window's drift, summary.json depth_averaged_velocity_u95_ms) within statistics.tolerance of U, its steady test passes, and the water depth's uncertainty is within the same fraction; time.t_end is then the cap (\"auto\": the fixed window's end, 2.5 T after a column start; a run not converged by then says so, and --resume --set time.t_end=... runs it on) and summary.json says whether the run converged and why it stopped. Flume only.", choices=("t_end", "converged")),
    F("statistics.tolerance", "float", 0.005, "-", "time.stop = \"converged\": the 95 % uncertainty of U (and of the water depth) as a fraction of it at which the run ends.", low=0.0, low_open=True, high=1.0),
    F("statistics.min_window", "float-or-choice", "auto", "s", "time.stop = \"converged\": the shortest statistics window that may end the run. \"auto\": the relaxation time T after a column start (the fixed window's T … 2.5 T is 1.5 T), else 10 s.", low=0.0, low_open=True, high=1e6, choices=("auto",)),
    F("statistics.start", "float-or-choice", "auto", "s", "Start of the averaging window for summary statistics. \"auto\": T after a start from the column profile (T as in time.t_end), otherwise the paper's t_end − 20 s (100 s of a 120 s run) when t_end ≥ 40 s, else the second half of the run; never past t_end/2. \"steady\" (flume): at the first statistics sample at which the trailing half of statistics.min_window of the depth-averaged velocity passes the steady test (every sample within statistics.steady_tolerance of their mean, the drift across it below statistics.drift_tolerance); summary.json statistics_start_s gives the time, null if it never opened.", low=0.0, high=1e6, choices=("auto", "steady")),
    F("statistics.interval", "float", 0.05, "s", "Simulated time between statistics samples (profiles, depth-averaged velocity, surface).", low=0.0, low_open=True, high=1e6),
    F("statistics.steady_window", "float", 30.0, "s", "Steady-state rule (paper 4.1): the depth-averaged velocity stays within ±statistics.steady_tolerance of its mean over a window this long.", low=0.0, low_open=True, high=1e6),
    F("statistics.steady_tolerance", "float", 0.02, "-", "Relative band of the steady-state rule.", low=0.0, low_open=True, high=1.0),
    F("statistics.drift_tolerance", "float", 0.005, "-", "Steady test of the statistics window (summary.json window_steady): every sample of the depth-averaged velocity within ±statistics.steady_tolerance of the window's mean, and its linear drift changing it by less than this fraction over the window.", low=0.0, low_open=True, high=1.0),
    F("statistics.profile_columns", "int", 16, "-", "Number of x positions at which profiles are sampled (then averaged over x).", low=1, high=10000),
    F("statistics.dy", "float", 0.0005, "m", "Vertical spacing of the statistics grid (profiles and stats.nc).", low=1e-6, high=1.0),
    # water-surface gauges (paper Eq. 22)
    F("surface.gauges", "bool", True, "", "Water-surface gauges by the ∇·r method (flume cases): time series in surface.nc, σ and depth in summary.json."),
    F("surface.x_start", "float-or-choice", "auto", "m", "First gauge position; \"auto\": 0.1 × domain.length (0.02 m in the paper's 0.2 m flume).", low=0.0, high=100.0, choices=("auto",)),
    F("surface.x_end", "float-or-choice", "auto", "m", "Last gauge position (at most domain.length); \"auto\": 0.9 × domain.length (0.18 m).", low=0.0, high=100.0, choices=("auto",)),
    F("surface.spacing", "float", 0.0025, "m", "Distance between gauges.", low=1e-5, low_open=False, high=100.0),
    F("surface.interval", "float", 0.02, "s", "Sampling interval of the gauges (0.02 s: the paper's 50 Hz).", low=1e-6, high=1e6),
    F("surface.resolution", "float", 2.0e-5, "m", "Spacing of the ∇·r points through the surface region (the paper's 0.02 mm).", low=1e-7, high=0.01),
    F("surface.threshold", "float", 1.4, "-", "∇·r value that marks the free surface (2 inside the fluid in 2D).", low=0.1, high=1.99),
    # reference data (measured), for comparison in summary.json and the report; 0 = none
    F("reference.mean_velocity", "float", 0.0, "m/s", "Measured depth-averaged velocity U (Table 1); 0: none.", low=0.0, high=100.0),
    F("reference.depth", "float", 0.0, "m", "Measured water depth h_w above the datum y₀ (Table 1, or Table 2 where measured); 0: none.", low=0.0, high=100.0),
    F("reference.shear_velocity", "float", 0.0, "m/s", "Shear velocity u* = (g h_w S₀)^½ for the reference log law; 0: from the case.", low=0.0, high=100.0),
    F("reference.hydraulic_roughness", "float", 0.0, "m", "k_s of the reference rough-bed log law U/u* = ln(y/k_s)/κ + 8.5; 0: none.", low=0.0, high=10.0),
    F("reference.surface_sigma", "float", 0.0, "m", "Measured standard deviation of the water-surface fluctuation (Table 2); 0: none.", low=0.0, high=10.0),
    # output
    F("output.snapshot_interval", "float", 0.0, "s", "Simulated time between particle snapshots (0: 20 over the run).", low=0.0, high=1e6),
    F("output.checkpoint_interval", "float", 300.0, "s", "Wall-clock seconds between checkpoints in DIR/checkpoint (the last two are kept; 0: at every output time). Interrupted and finished runs always write one.", low=0.0, high=1e6),
    F("output.timeseries_interval", "float", 0.0, "s", "Simulated time between rows of timeseries.csv (0: 500 rows over the run).", low=0.0, high=1e6),
)

BY_KEY: dict[str, Field] = {f.key: f for f in FIELDS}

# What numerics.scheme = "validated" changes against the defaults above (which are SPHysics
# 2D's), by domain kind; the presets add their own protocol on top (presets.py). The flume
# values are the numerics that land on the column model in all 8 conditions
# (docs/research.md, "Particle order"); the tank's the density diffusion that holds the
# still-water particles' pressures to 1.4 % of ρ₀gH around hydrostatic, where they scatter by
# 11.8 % without it (docs/validation.md, "Still water in a tank"). The channel has no
# validated alternative yet.
VALIDATED: dict[str, dict[str, Any]] = {
    "flume": {
        "numerics.kernel": "wendland-c2",
        "numerics.shifting": 2.0,
        "numerics.density_filter": "none",
        "numerics.integrator": "verlet",
        "numerics.boundary": "mdbc",
        "numerics.wall_layers": 6,
        "numerics.wall_offset": 0.25,
    },
    "channel": {},
    # SPHysics' numerics otherwise: the box has no validated alternative, and the
    # Taylor-Green vortex measures these (docs/research.md, "Numerical dissipation")
    "box": {},
    "tank": {
        "numerics.density_filter": "none",
        "numerics.density_diffusion": "fourtakas",
    },
}
# The drag normalisation b (bed.unit_width) of a rough bed, one value for every flume: the drag
# sees only C_d/b, so this is the one global constant of the model, calibrated on the 8
# conditions with the column model (flumesph calibrate). With the paper's b = 1 m the column
# gives U 10-28 % above Table 1 in every condition; the laboratory flume's width, 0.46 m,
# gives −5.9 … +8.4 %; 0.43 m makes the worst of the eight least: −7.1 … +7.1 % (conditions 4
# and 6), against a floor of 5.78 % that Table 1 itself sets (conditions 4 and 5 differ in
# slope alone, so any such model has U₅/U₄ = √1.5). docs/validation.md. It saw D = 25 mm and
# h_d/D = 0.32-0.4 only.
UNIT_WIDTH = 0.43  # m

# What a rough-bed flume (bed.drag on, or bed.model = "resolved") gets in the fields not given,
# by scheme: the closure, the drag's global constant and form, and the run protocol with which
# the 8 condition presets were validated (docs/validation.md). Applied to every such case, the
# presets included: they add only Table 1's geometry and reference data. Two values follow
# from the column model in case.py (`Case._rough_bed_protocol`): c₀ (validated: at least 10×
# the column's largest speed, never below 15 m/s, which gives the U of c₀ = 60 within 0.05 %;
# sphysics: the paper's 60 m/s, or 10× the column's largest speed if that is more) and the
# paper's uniform start (sphysics: reference.mean_velocity, else the column's U).
ROUGH_BED: dict[str, dict[str, Any]] = {
    "validated": {
        "turbulence.model": "mixing-length",
        "bed.unit_width": UNIT_WIDTH,
        # Δx changes the numerics, not the bed: the drag per unit bed area is that of
        # Δx = 1.5 mm whatever Δx (the paper's form grows as 1/Δx: +17 % U at 3 mm)
        "bed.drag_form": "resolution-independent",
        # from the column profile the flow relaxes on T = U/(2 g S₀): window T to 2.5T
        "initial.velocity": "column",
        "time.t_end": "auto",
        "statistics.start": "auto",
    },
    "sphysics": {
        "turbulence.model": "mixing-length",
        "bed.unit_width": UNIT_WIDTH,
        "bed.drag_form": "paper",
        # the modified DBC bed in both schemes, not the paper's DBC: DBC's wall-density
        # ratchet takes ~1.8 Pa of a 1.8 Pa weight per bed area at the start and lifts the
        # flow off the bed (docs/research.md, "The modified DBC over the flume bed"). The
        # paper's wall: numerics.boundary = "dbc" with numerics.wall_layers = 2.
        "numerics.boundary": "mdbc",
        "numerics.wall_layers": 6,
        # the paper's protocol: 120 s, statistics over the last 20 s
        "time.t_end": 120.0,
        "statistics.start": "auto",
    },
}
ROUGH_BED["low-dissipation"] = dict(ROUGH_BED["validated"])
# the lowest c₀ of each scheme's rule, m/s
ROUGH_BED_MIN_SOUND_SPEED = {"validated": 15.0, "sphysics": 60.0, "low-dissipation": 15.0}

# What numerics.scheme = "low-dissipation" changes against the validated numerics, by domain
# kind, from what the exact references measure (docs/research.md, "Numerical dissipation"):
# - box (no free surface): the transport-velocity shift (shifting.rs: u_s = −A h c₀ ∇C, Adami,
#   Hu & Adams 2013) at A = 3 in place of the background pressure, with the Wendland kernel and
#   no density filter (the MLS re-initialisation every 30 steps is a dissipation of its own).
#   A = 3 is the least that keeps the Taylor-Green decay within 1 % at Re 100 and 50² (their
#   p_b = ρ₀c₀², A = 0.3, leaves it 2.3× too fast); at Re 1000 and 100² the decay is 1.11×
#   the exact, where the validated numerics give 3.6×.
# - flume: the validated numerics with Fourtakas' density diffusion: without it the standing
#   wave breaks up after 3.1 s (Δx 2.5 mm), with it it runs and keeps 0.980 of its amplitude a
#   period. The transport-velocity shift is not used at a free surface: it pumps the standing
#   wave (+20 % of amplitude a period), as the kernel-gradient-corrected pressure does (+8 %).
# - tank and channel: as validated (no exact reference measured here yet).
LOW_DISSIPATION: dict[str, dict[str, Any]] = {
    "box": {
        "numerics.kernel": "wendland-c2",
        "numerics.density_filter": "none",
        "numerics.shifting": 3.0,
        "numerics.shifting_speed": "sound",
    },
    "flume": {**VALIDATED["flume"], "numerics.density_diffusion": "fourtakas"},
    "tank": dict(VALIDATED["tank"]),
    "channel": dict(VALIDATED["channel"]),
}

# What bed.model = "resolved" changes in the fields not given, in either scheme: the modified
# DBC mirrors across flat wall lines only; over the curved walls the particle pressures
# scatter 48 % of ρ₀gH around hydrostatic at 0.5 s without density diffusion and 0.6 % with
# Fourtakas' (still water over condition 1's bed at 3 mm, docs/research.md, "The resolved bed").
RESOLVED_BED: dict[str, Any] = {
    "numerics.boundary": "dbc",
    "numerics.density_diffusion": "fourtakas",
}
SECTIONS: tuple[str, ...] = tuple(dict.fromkeys(f.key.split(".")[0] for f in FIELDS if "." in f.key))
