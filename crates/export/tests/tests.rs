//! The export layer's contract, tested on the three real FMU binaries
//! (the mgfmu-*-fmu cdylibs) through their C functions, and its C types
//! against the standard's headers.

mod abi;
mod agreement;
mod fmi_export;
mod fuzz;
mod me_fuzz;
mod model_exchange;
mod parameters_changed;

/// A proptest runner whose seed is printed and can be given back:
/// `FUZZ_SEED=<n>` replays a run that CI reported, and without it every
/// run explores new sequences.
fn seeded_runner(config: proptest::test_runner::Config) -> (proptest::test_runner::TestRunner, u64) {
    use proptest::test_runner::{RngAlgorithm, TestRng, TestRunner};
    let seed = std::env::var("FUZZ_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or_else(|| {
        let now = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap_or_default();
        now.as_nanos() as u64 ^ u64::from(std::process::id()) << 32
    });
    let mut bytes = [0u8; 32];
    for (i, chunk) in bytes.chunks_mut(8).enumerate() {
        chunk.copy_from_slice(&seed.wrapping_mul(0x9E37_79B9_7F4A_7C15).wrapping_add(i as u64).to_le_bytes());
    }
    (TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &bytes)), seed)
}
