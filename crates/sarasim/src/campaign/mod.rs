//! Campaigns: many missions over perturbed scenarios (Monte Carlo dispersions, sweeps), run in
//! parallel, reproducible run by run.
//!
//! - [`rng`]: one generator per run keyed by (seed, index).
//! - [`dispersion`]: what varies and how it is drawn.
//! - [`shard`]: which run indices a shard K/M owns.
//! - [`stats`]: mean, σ, percentiles, Wilson intervals.

pub mod dispersion;
pub mod rng;
pub mod shard;
pub mod stats;
