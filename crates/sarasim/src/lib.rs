//! # sarasim
//!
//! Flight dynamics of recoverable sub-orbital platforms (the SARA capsule of IAE is the
//! reference vehicle): separation from the booster by spring pushers (the paper's SEPAR),
//! a restrainer cord (RESTR), the exo-atmospheric coast and its microgravity (eq 12), atmospheric
//! entry (ENTRY), stabilisation of the pitch oscillation (STAB) and the descent under parachutes
//! (TRAJDIN).
//!
//! Layers, each knowing only the ones below it (see `ARCHITECTURE.md`):
//! 1. [`ode`]: integrators (Dormand-Prince 5(4) with events, fixed-step RK4). No physics.
//! 2. [`atmosphere`], [`gravity`], [`aero`]: environment and aerodynamic models.
//! 3. [`vehicle`]: mass properties and geometry, plain data.
//! 4. [`phase`]: one module per flight phase: equations of motion plus end events.
//! 5. [`mission`]: chains the phases.
//! 6. [`scenario`]: the TOML schema, its validation and conversion to SI model parameters.
//! 7. [`campaign`]: Monte Carlo campaigns over scenarios (dispersions, shards, statistics).
//!
//! Everything inside is SI, angles in radians. The library never prints, reads files or exits.

pub mod aero;
pub mod atmosphere;
pub mod campaign;
pub mod environment;
pub mod error;
pub mod gravity;
pub mod history;
pub mod mission;
pub mod ode;
pub mod parachute;
pub mod phase;
pub mod scenario;
pub mod state;
pub mod validate;
pub mod vehicle;
pub mod wind;

pub use error::SimError;
pub use history::{History, Summary};
pub use state::FlightState;
