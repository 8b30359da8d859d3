//! Campaigns: many missions over perturbed scenarios (Monte Carlo dispersions, sweeps), run in
//! parallel, reproducible run by run.
//!
//! - [`rng`]: one generator per run keyed by (seed, index).
//! - [`dispersion`]: what varies and how it is drawn.
//! - [`shard`]: which run indices a shard K/M owns.
//! - [`stats`]: mean, σ, percentiles, Wilson intervals.
//! - [`runner`]: the Monte Carlo runner (draw, load, fly; in parallel; failures are rows).
//! - [`results`]: rows, the table with its consistent column set, CSV, merging shards, the
//!   partial-file lines of an interrupted campaign.
//! - [`requirements`]: requirement verdicts from the summary scalars.
//! - [`report`]: the campaign's identity and its `stats.json` document.
//! - [`landing`]: the landing points on the map and their 1, 2, 3 σ ellipses.
//! - [`sweep`]: a grid of runs over varied keys (`sarasim sweep`, `sarasim.sweep`).

pub use crate::dispersion;
pub mod landing;
pub mod report;
pub mod requirements;
pub mod results;
pub mod rng;
pub mod runner;
pub mod shard;
pub mod stats;
pub mod sweep;

#[cfg(test)]
mod dispersion_tests;

pub use report::{CampaignInfo, CampaignStats, campaign_stats};
pub use results::{Columns, ResultTable, RunOutputs, RunRow, RunStatus};
pub use runner::{Campaign, CampaignError, CampaignSpec, Hooks};
