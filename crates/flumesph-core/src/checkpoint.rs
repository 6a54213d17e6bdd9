//! The solver's complete dynamic state as bytes, so a run can stop and continue with the
//! same bits: a checkpoint restored into a solver built from the same case steps exactly as
//! the original would have (same particle order, same neighbour list, same Δt, same lagged
//! SPS stress, same column-depth bins).
//!
//! Format: the magic, then fields in a fixed order, little-endian; arrays are a u64 length
//! then the elements. The configuration it was written with (JSON, thread settings
//! normalised) comes first: a restore compares it field by field with the solver's, so a
//! field added to `SolverConfig` since (read back at its serde default, the value that means
//! "as before the field existed") does not block a resume, and a real difference is refused
//! naming the field. Formats 02-04 carry a digest of the configuration's Debug text instead.
use crate::config::SolverConfig;
use crate::error::CoreError;
use crate::neighbours::NeighbourChunk;
use crate::solver::Solver;
use crate::state::ParticleKind;
use crate::Real;

/// Format 03 added the shift velocities (numerics.shifting_continuity) after the 14 arrays of
/// format 02; format 04 adds the velocity gradient and ∇·r of the last force evaluation (5
/// arrays), which the probe's shear stress and the snapshots' ∇·r read, so outputs taken
/// right after a resume are those of the uninterrupted run. Older formats still read: with
/// zero shift velocities (02), and with those two observables zero until the next step.
/// Format 05 holds the configuration as JSON in place of the digest (same arrays as 04).
/// Format 06 adds the Verlet steps since the last corrective step at the end (before it,
/// corrective steps fell on the multiples of numerics.verlet_interval: steps mod interval).
const MAGIC: &[u8; 8] = b"FSPHCK06";
const MAGIC_05: &[u8; 8] = b"FSPHCK05";
const MAGIC_04: &[u8; 8] = b"FSPHCK04";
const MAGIC_03: &[u8; 8] = b"FSPHCK03";
const MAGIC_02: &[u8; 8] = b"FSPHCK02";
/// The particle arrays of format 03, in `save_state`'s order.
const STATE_ARRAYS: usize = 16;

#[derive(Default)]
struct Writer(Vec<u8>);

impl Writer {
    fn u64(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn f64(&mut self, v: Real) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn f64s(&mut self, v: &[Real]) {
        self.u64(v.len() as u64);
        for x in v {
            self.f64(*x);
        }
    }
    fn u32s(&mut self, v: &[u32]) {
        self.u64(v.len() as u64);
        for x in v {
            self.0.extend_from_slice(&x.to_le_bytes());
        }
    }
    fn bytes(&mut self, v: &[u8]) {
        self.u64(v.len() as u64);
        self.0.extend_from_slice(v);
    }
}

struct Reader<'a> {
    data: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], CoreError> {
        if self.at + n > self.data.len() {
            return Err(corrupt("truncated"));
        }
        let s = &self.data[self.at..self.at + n];
        self.at += n;
        Ok(s)
    }
    fn u64(&mut self) -> Result<u64, CoreError> {
        Ok(u64::from_le_bytes(self.take(8)?.try_into().unwrap()))
    }
    fn f64(&mut self) -> Result<Real, CoreError> {
        Ok(Real::from_le_bytes(self.take(8)?.try_into().unwrap()))
    }
    fn len(&mut self, max: usize) -> Result<usize, CoreError> {
        let n = self.u64()? as usize;
        if n > max {
            return Err(corrupt("array length out of range"));
        }
        Ok(n)
    }
    fn f64s(&mut self, max: usize) -> Result<Vec<Real>, CoreError> {
        let n = self.len(max)?;
        let raw = self.take(8 * n)?;
        Ok(raw.chunks_exact(8).map(|c| Real::from_le_bytes(c.try_into().unwrap())).collect())
    }
    fn u32s(&mut self, max: usize) -> Result<Vec<u32>, CoreError> {
        let n = self.len(max)?;
        let raw = self.take(4 * n)?;
        Ok(raw.chunks_exact(4).map(|c| u32::from_le_bytes(c.try_into().unwrap())).collect())
    }
    fn bytes(&mut self, max: usize) -> Result<&'a [u8], CoreError> {
        let n = self.len(max)?;
        self.take(n)
    }
}

fn corrupt(why: &str) -> CoreError {
    CoreError::Checkpoint(format!("the checkpoint is damaged or not a flumesph checkpoint ({why})"))
}

/// FNV-1a 64 of a configuration's Debug text (formats 02-04).
fn digest(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf29ce484222325;
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(0x100000001b3);
    }
    h
}

/// Formats 02-04: the configuration fields added after their checkpoints were first written,
/// each with its neutral value, left out of the digested text at that value. Format 05 needs
/// no such list.
const ADDED_FIELDS: &[(&str, &str)] = &[("wall_offset", "0.0"), ("shifting_continuity", "false"), ("row_spacing", "None"), ("origin", "0.0"), ("pair_loop", "None"), ("background_pressure", "0.0"), ("shifting_speed", "Flow"), ("pressure_gradient", "Symmetric"), ("periodic_height", "None"), ("layer_top", "None")];

/// The digested text: the configuration's Debug text `without_run_settings` and
/// the `ADDED_FIELDS` that hold their neutral value removed.
fn config_text(config: &crate::config::SolverConfig) -> String {
    // Those versions received the configuration as JSON text, parsed by serde_json's default
    // (not always correctly rounded) float parser: parse the shortest decimal form the same way.
    let json = serde_json::to_string(config).expect("a SolverConfig serialises");
    let c = without_run_settings(serde_json::from_str(&json).expect("a SolverConfig reads back"));
    // Debug prints every float in its shortest round-trip form, so equal configs give equal text.
    // the fields removed since, at the value they always held
    let mut text = format!("{c:?}").replacen(", total_depth: ", ", datum: 0.0, total_depth: ", 1);
    for (name, neutral) in ADDED_FIELDS {
        // Debug writes every field but the first as ", name: value"
        text = text.replacen(&format!(", {name}: {neutral},"), ",", 1);
    }
    text
}

/// The configuration with the settings that may change between save and restore (the same
/// bits either way: the thread count, the adaptive pool, the pair loop's instruction set in f64)
/// at their defaults, for the digest and the stored copy alike.
fn without_run_settings(mut c: SolverConfig) -> SolverConfig {
    c.threads = 0;
    c.adaptive_threads = true;
    c.pair_loop = None;
    c
}

fn config_digest(solver: &Solver) -> u64 {
    digest(config_text(&solver.config).as_bytes())
}

/// The configuration as written into a checkpoint, `without_run_settings`.
fn stored_config(config: &SolverConfig) -> serde_json::Value {
    serde_json::to_value(without_run_settings(config.clone())).expect("a SolverConfig serialises")
}

/// The first field (dotted path) where two configurations differ, with both values.
fn first_difference(stored: &serde_json::Value, current: &serde_json::Value, path: &str) -> Option<(String, String, String)> {
    use serde_json::Value;
    match (stored, current) {
        (Value::Object(a), Value::Object(b)) => {
            for (k, vb) in b {
                let sub = if path.is_empty() { k.clone() } else { format!("{path}.{k}") };
                match a.get(k) {
                    Some(va) => {
                        if let Some(d) = first_difference(va, vb, &sub) {
                            return Some(d);
                        }
                    }
                    None => return Some((sub, "absent".into(), vb.to_string())),
                }
            }
            a.keys().find(|k| !b.contains_key(*k)).map(|k| (k.clone(), a[k].to_string(), "absent".into()))
        }
        _ if stored == current => None,
        _ => Some((path.to_string(), stored.to_string(), current.to_string())),
    }
}

/// Checks a checkpoint's stored configuration (JSON) against the solver's, field by field.
/// Fields the checkpoint lacks take their serde default, as a case from before they existed.
fn check_stored_config(json: &[u8], config: &SolverConfig) -> Result<(), CoreError> {
    let stored: SolverConfig = serde_json::from_slice(json).map_err(|e| {
        CoreError::Checkpoint(format!(
            "the checkpoint's solver configuration cannot be read by this version of flumesph ({e})"
        ))
    })?;
    // The current configuration takes the same way through JSON text as the stored one did
    // (serde_json's float parser is not always correctly rounded), so equal configurations
    // compare equal to the bit.
    let text = serde_json::to_vec(&stored_config(config)).expect("a SolverConfig serialises");
    let current: SolverConfig = serde_json::from_slice(&text).expect("a SolverConfig reads back");
    if let Some((field, there, here)) = first_difference(&stored_config(&stored), &stored_config(&current), "") {
        return Err(CoreError::Checkpoint(format!(
            "the checkpoint was written for a different case: the solver's {field} is {there} there, {here} in this case"
        )));
    }
    Ok(())
}

impl Solver {
    /// The complete dynamic state as bytes (see the module docs).
    pub fn save_state(&self) -> Vec<u8> {
        let mut w = Writer::default();
        w.0.extend_from_slice(MAGIC);
        w.bytes(&serde_json::to_vec(&stored_config(&self.config)).expect("a SolverConfig serialises"));
        w.f64(self.time);
        w.u64(self.steps);
        w.f64(self.dt);
        w.u64(self.mls_fallbacks);
        let t = self.times;
        for v in [t.neighbours, t.forces, t.turbulence, t.integrate, t.filter, t.checks] {
            w.f64(v);
        }
        let p = &self.particles;
        for a in [&p.x, &p.y, &p.u, &p.v, &p.rho, &p.p, &p.mass, &p.tau_xx, &p.tau_xy, &p.tau_yy, &p.nu_t, &p.u_prev, &p.v_prev, &p.rho_prev, &p.shift_u, &p.shift_v] {
            w.f64s(a);
        }
        let rates = self.rates();
        let rate = |f: &dyn Fn(&crate::rates::Rates) -> Real| -> Vec<Real> { (0..p.len()).map(|i| rates.get(i).map_or(0.0, f)).collect() };
        for k in 0..4 {
            w.f64s(&rate(&|r| r.grad[k]));
        }
        w.f64s(&rate(&|r| r.div_r));
        w.bytes(&p.kind.iter().map(|k| *k as u8).collect::<Vec<u8>>());
        w.u32s(&p.id);
        let s = self.internals();
        w.f64(s.list_radius);
        w.u64(s.list_builds);
        w.f64s(&s.x_built);
        w.f64s(&s.y_built);
        w.u64(s.chunks.len() as u64);
        for c in &s.chunks {
            w.u64(c.start as u64);
            w.u32s(&c.offsets);
            w.u32s(&c.neighbours);
        }
        w.f64s(&s.column_depths);
        w.f64(s.column_width);
        w.f64(s.motion_bounds.0);
        w.f64(s.motion_bounds.1);
        w.u64(s.since_corrective);
        w.0
    }

    /// Restores a state saved by `save_state` from a solver of the same case (any thread
    /// count); the current state is replaced only if the whole checkpoint reads back.
    pub fn load_state(&mut self, bytes: &[u8]) -> Result<(), CoreError> {
        let mut r = Reader { data: bytes, at: 0 };
        let magic = r.take(8).map_err(|_| corrupt("too short"))?;
        let n_arrays = if magic == MAGIC || magic == MAGIC_05 || magic == MAGIC_04 {
            STATE_ARRAYS + 5
        } else if magic == MAGIC_03 {
            STATE_ARRAYS
        } else if magic == MAGIC_02 {
            14
        } else {
            return Err(corrupt("wrong magic"));
        };
        if magic == MAGIC || magic == MAGIC_05 {
            check_stored_config(r.bytes(usize::MAX / 8)?, &self.config)?;
        } else if r.u64()? != config_digest(self) {
            return Err(CoreError::Checkpoint(
                "the checkpoint was written for a different case or by another version of flumesph (the solver configuration differs)".into(),
            ));
        }
        let n = self.particles.len();
        let time = r.f64()?;
        let steps = r.u64()?;
        let dt = r.f64()?;
        let mls_fallbacks = r.u64()?;
        let mut times = [0.0; 6];
        for v in times.iter_mut() {
            *v = r.f64()?;
        }
        let mut arrays = Vec::with_capacity(16);
        for _ in 0..n_arrays {
            let a = r.f64s(n)?;
            if a.len() != n {
                return Err(CoreError::Checkpoint(format!(
                    "the checkpoint holds {} particles, this case {n}",
                    a.len()
                )));
            }
            arrays.push(a);
        }
        let kind: Vec<ParticleKind> = r
            .bytes(n)?
            .iter()
            .map(|b| match b {
                0 => Ok(ParticleKind::Fluid),
                1 => Ok(ParticleKind::Wall),
                _ => Err(corrupt("particle kind")),
            })
            .collect::<Result<_, _>>()?;
        let id = r.u32s(n)?;
        if kind.len() != n || id.len() != n {
            return Err(corrupt("particle count"));
        }
        let radius = r.f64()?;
        let builds = r.u64()?;
        let x_built = r.f64s(n)?;
        let y_built = r.f64s(n)?;
        let nchunks = r.len(n + 1)?;
        let mut chunks = Vec::with_capacity(nchunks);
        for _ in 0..nchunks {
            let start = r.u64()? as usize;
            let offsets = r.u32s(n + 1)?;
            let neighbours = r.u32s(usize::MAX / 8)?;
            if start > n || offsets.last().map_or(true, |&o| o as usize != neighbours.len()) || neighbours.iter().any(|&b| b as usize >= n) {
                return Err(corrupt("neighbour list"));
            }
            chunks.push(NeighbourChunk { start, offsets, neighbours });
        }
        let surface_bins = r.f64s(usize::MAX / 8)?;
        let bin_width = r.f64()?;
        let mb = (r.f64()?, r.f64()?);
        let since_corrective = if magic == MAGIC { r.u64()? } else { steps % self.config.verlet_interval as u64 };
        if r.at != bytes.len() {
            return Err(corrupt("trailing bytes"));
        }
        // all read: commit
        self.time = time;
        self.steps = steps;
        self.dt = dt;
        self.mls_fallbacks = mls_fallbacks;
        let t = &mut self.times;
        [t.neighbours, t.forces, t.turbulence, t.integrate, t.filter, t.checks] = times;
        let p = &mut self.particles;
        let observables: Vec<Vec<Real>> = arrays.split_off(arrays.len().min(STATE_ARRAYS));
        let mut it = arrays.into_iter();
        for dst in [
            &mut p.x, &mut p.y, &mut p.u, &mut p.v, &mut p.rho, &mut p.p, &mut p.mass, &mut p.tau_xx, &mut p.tau_xy, &mut p.tau_yy, &mut p.nu_t,
            &mut p.u_prev, &mut p.v_prev, &mut p.rho_prev, &mut p.shift_u, &mut p.shift_v,
        ] {
            *dst = it.next().unwrap_or_else(|| vec![0.0; n]);
        }
        p.kind = kind;
        p.id = id;
        self.restore_internals(crate::solver::Internals {
            list_radius: radius,
            list_builds: builds,
            x_built,
            y_built,
            chunks,
            column_depths: surface_bins,
            column_width: bin_width,
            motion_bounds: mb,
            since_corrective,
        });
        if let [g0, g1, g2, g3, div_r] = &observables[..] {
            self.restore_observables([g0, g1, g2, g3], div_r);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn added_fields_at_their_neutral_value_leave_the_digested_text_alone() {
        let mut c = crate::config::SolverConfig::with_dx(0.003);
        let full = format!("{c:?}");
        for (name, _) in super::ADDED_FIELDS {
            assert!(full.contains(&format!(", {name}: ")), "{name} is not a field of SolverConfig");
        }
        let text = super::config_text(&c);
        for (name, _) in super::ADDED_FIELDS {
            assert!(!text.contains(name), "{text}");
        }
        let removed: usize = super::ADDED_FIELDS.iter().map(|(name, neutral)| format!(", {name}: {neutral}").len()).sum();
        assert_eq!(text.len() + removed, full.len() + ", datum: 0.0".len());
        // a value other than the neutral one is part of the digest
        c.wall_offset = 0.25;
        let moved = super::config_text(&c);
        assert!(moved.contains(", wall_offset: 0.25,"), "{moved}");
        assert_ne!(super::digest(moved.as_bytes()), super::digest(text.as_bytes()));
    }

    #[test]
    fn a_field_added_since_the_checkpoint_reads_back_at_its_default_and_a_change_is_named() {
        let c = crate::config::SolverConfig::with_dx(0.003);
        let mut stored = super::stored_config(&c);
        // a checkpoint from before `shifting_continuity` and `precision` existed
        let map = stored.as_object_mut().unwrap();
        map.remove("shifting_continuity");
        map.remove("precision");
        let json = serde_json::to_vec(&stored).unwrap();
        assert!(super::check_stored_config(&json, &c).is_ok());
        // a float whose shortest decimal form serde_json's default parser reads 1 ulp off
        let mut g = c.clone();
        g.gravity = [9.81 * (0.004f64).atan().sin(), -9.81 * (0.004f64).atan().cos()];
        let gjson = serde_json::to_vec(&super::stored_config(&g)).unwrap();
        assert!(super::check_stored_config(&gjson, &g).is_ok());
        // the thread settings may change
        let mut threads = c.clone();
        threads.threads = 2;
        threads.adaptive_threads = false;
        assert!(super::check_stored_config(&json, &threads).is_ok());
        // a real difference, also in a nested field, is refused naming the field
        let mut other = c.clone();
        other.c0 = 15.0;
        let e = super::check_stored_config(&json, &other).unwrap_err().to_string();
        assert!(e.contains("the solver's c0 is 60.0 there, 15.0 in this case"), "{e}");
        let mut nested = c.clone();
        nested.mixing_length.kappa = 0.4;
        let e = super::check_stored_config(&json, &nested).unwrap_err().to_string();
        assert!(e.contains("mixing_length.kappa is 0.41 there, 0.4 in this case"), "{e}");
        // a field added since at a non-default value is a difference too
        let mut cont = c.clone();
        cont.shifting_continuity = true;
        let e = super::check_stored_config(&json, &cont).unwrap_err().to_string();
        assert!(e.contains("shifting_continuity is false there, true"), "{e}");
    }

    #[test]
    fn digest_is_fnv1a() {
        // FNV-1a 64 test vectors
        assert_eq!(super::digest(b""), 0xcbf29ce484222325);
        assert_eq!(super::digest(b"a"), 0xaf63dc4c8601ec8c);
    }
}
