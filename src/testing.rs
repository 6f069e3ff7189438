//! Test support shared by the unit tests: the property tests' configuration.
//!
//! CI must not fail on a case nobody has seen (a fresh random draw once failed a landing on
//! water at 404.54 K, 2.829 bar), so when the `CI` environment variable is set every property
//! test draws from one fixed seed; elsewhere the draws stay random and find new cases. A seed in
//! `PROPTEST_RNG_SEED` wins over both. Failures found are kept under `proptest-regressions/`
//! (committed) and re-run first, in CI too.

use proptest::test_runner::{Config, RngSeed};

/// The seed of every property test when `CI` is set.
const CI_SEED: u64 = 0x726f_636b_6a65_7431;

/// `cases` cases, from the fixed seed under CI.
pub(crate) fn proptest_config(cases: u32) -> Config {
    let ci = std::env::var_os("CI").is_some();
    let seed_given = std::env::var_os("PROPTEST_RNG_SEED").is_some();
    config_for(cases, ci, seed_given)
}

fn config_for(cases: u32, ci: bool, seed_given: bool) -> Config {
    let mut config = Config::with_cases(cases);
    if ci && !seed_given {
        config.rng_seed = RngSeed::Fixed(CI_SEED);
    }
    config
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ci_fixes_the_seed_and_an_explicit_seed_wins() {
        assert_eq!(config_for(8, true, false).rng_seed, RngSeed::Fixed(CI_SEED));
        assert_eq!(config_for(8, false, false).rng_seed, RngSeed::Random);
        assert_ne!(config_for(8, true, true).rng_seed, RngSeed::Fixed(CI_SEED));
        assert_eq!(config_for(8, true, false).cases, 8);
    }
}
