//! Criterion benchmarks of flumesph-core: see benches/.
