//! The vector instruction sets of the processor, and so which pair loop it runs.
//!
//! The crate is built for the x86-64 baseline, so one build runs on every x86-64 CPU. The
//! pair loops that need more (`forces::f64_loop` on AVX2 + FMA, `forces::mixed` on AVX2 +
//! FMA or AVX-512F) are compiled for their instruction set with `#[target_feature]` and
//! picked at run time (`forces::PairData::fluid_fn`) from what the CPU reports here.
//! `SolverConfig::pair_loop` can pin one of them (`numerics.pair_loop`), where the CPU has it.
use serde::{Deserialize, Serialize};

/// An instruction set the pair loop can be compiled for, from the least to the most.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Isa {
    /// Scalar code for any x86-64 (or other) CPU; f64 blocks of 4 and f32 blocks of 8
    /// neighbours as arrays.
    Portable,
    /// AVX2 and FMA (Haswell, Zen 1 and later): f64 blocks of 4, f32 blocks of 8 neighbours
    /// in one register per field.
    Avx2,
    /// AVX-512F with AVX2 and FMA (Skylake-SP, Ice Lake, Zen 4 and later): the f32 blocks
    /// hold 16 neighbours; the f64 loop is the AVX2 one.
    Avx512,
}

impl Isa {
    pub const ALL: [Isa; 3] = [Isa::Portable, Isa::Avx2, Isa::Avx512];

    /// The name in case files and reports.
    pub fn name(self) -> &'static str {
        match self {
            Isa::Portable => "portable",
            Isa::Avx2 => "avx2",
            Isa::Avx512 => "avx512",
        }
    }

    pub fn from_name(name: &str) -> Option<Isa> {
        Isa::ALL.into_iter().find(|i| i.name() == name)
    }

    /// A `numerics.pair_loop` setting: "auto" (None: this CPU's best) or an instruction set.
    pub fn from_setting(setting: &str) -> Result<Option<Isa>, crate::CoreError> {
        match setting {
            "auto" => Ok(None),
            name => Isa::from_name(name)
                .map(Some)
                .ok_or_else(|| crate::CoreError::config("numerics.pair_loop", format!("\"{name}\" is not auto, portable, avx2 or avx512"))),
        }
    }

    /// `from_setting` for serde: a case's `numerics.pair_loop`.
    pub(crate) fn deserialize_setting<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<Isa>, D::Error> {
        let setting = <String as Deserialize>::deserialize(d)?;
        Isa::from_setting(&setting).map_err(serde::de::Error::custom)
    }

    /// Whether this CPU (and its operating system, which must save the wide registers)
    /// runs code compiled for this instruction set, and the process allows it (`cap`).
    pub fn supported(self) -> bool {
        self <= cap() && self.in_hardware()
    }

    fn in_hardware(self) -> bool {
        match self {
            Isa::Portable => true,
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma"),
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => Isa::Avx2.supported() && std::is_x86_feature_detected!("avx512f"),
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }

    /// The instruction sets this CPU runs, from the least.
    pub fn available() -> Vec<Isa> {
        Isa::ALL.into_iter().filter(|i| i.supported()).collect()
    }

    /// The most this CPU runs: what `numerics.pair_loop = "auto"` picks.
    pub fn best() -> Isa {
        *Isa::available().last().expect("the portable loop runs everywhere")
    }

    /// The pinned instruction set, or this CPU's best; an error naming the field if the CPU
    /// lacks the pinned one.
    pub fn resolve(pinned: Option<Isa>) -> Result<Isa, crate::CoreError> {
        match pinned {
            None => Ok(Isa::best()),
            Some(isa) if isa.supported() => Ok(isa),
            Some(isa) => {
                let why = if isa.in_hardware() {
                    format!("is above FLUMESPH_PAIR_LOOP_CAP = {}", cap().name())
                } else {
                    format!("needs {}, which this CPU lacks", isa.needs())
                };
                let runs = Isa::available().iter().map(|i| i.name()).collect::<Vec<_>>().join(", ");
                Err(crate::CoreError::config("numerics.pair_loop", format!("\"{}\" {why}; this process runs: auto, {runs}", isa.name())))
            }
        }
    }

    fn needs(self) -> &'static str {
        match self {
            Isa::Portable => "nothing",
            Isa::Avx2 => "AVX2 and FMA",
            Isa::Avx512 => "AVX-512F, AVX2 and FMA",
        }
    }
}

/// The most the process may use: `FLUMESPH_PAIR_LOOP_CAP` (portable, avx2 or avx512; read
/// once), else no cap. It lets one machine run everything as a CPU with less would, such as
/// the test suite as on an AVX2-only machine (`FLUMESPH_PAIR_LOOP_CAP=avx2 make test`).
pub fn cap() -> Isa {
    static CAP: std::sync::OnceLock<Isa> = std::sync::OnceLock::new();
    *CAP.get_or_init(|| {
        std::env::var("FLUMESPH_PAIR_LOOP_CAP").ok().and_then(|v| Isa::from_name(v.trim())).unwrap_or(Isa::Avx512)
    })
}

#[cfg(test)]
mod tests {
    use super::Isa;

    #[test]
    fn the_best_instruction_set_is_one_the_cpu_has_and_names_read_back() {
        assert!(Isa::best().supported());
        assert_eq!(Isa::available()[0], Isa::Portable);
        for isa in Isa::ALL {
            assert_eq!(Isa::from_name(isa.name()), Some(isa));
            assert_eq!(serde_json::to_string(&isa).unwrap(), format!("\"{}\"", isa.name()));
        }
        assert_eq!(Isa::resolve(None), Ok(Isa::best()));
        assert_eq!(Isa::from_setting("auto"), Ok(None));
        assert_eq!(Isa::from_setting("avx2"), Ok(Some(Isa::Avx2)));
        assert!(Isa::from_setting("sse9").is_err());
        for isa in Isa::ALL {
            let r = Isa::resolve(Some(isa));
            assert_eq!(r.is_ok(), isa.supported(), "{isa:?}: {r:?}");
        }
    }
}
