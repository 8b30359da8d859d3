//! # sarasim
//!
//! Flight dynamics of recoverable sub-orbital platforms (the SARA capsule of IAE is the
//! reference vehicle): separation from the booster by spring pushers (the paper's SEPAR),
//! a restrainer cord (RESTR), the exo-atmospheric coast and its microgravity (eq 12), atmospheric
//! entry (ENTRY), stabilisation of the pitch oscillation (STAB) and the descent under parachutes
//! (TRAJDIN).
//!
//! Layers, each knowing only the ones below it (see `ARCHITECTURE.md`; `tests/layers.rs`
//! checks the rules that have broken before):
//! 0. [`phase_name`], [`state`], [`history`], [`error`]: names and shared types (the
//!    hand-over `FlightState`, `History` and the one `HistoryMode` of every phase, `SimError`
//!    with its typed `ModelFailure`).
//! 1. [`ode`]: integrators (Dormand-Prince 5(4) and 8(5,3) with events, fixed-step RK4). No
//!    physics.
//! 2. [`atmosphere`], [`gravity`], [`geodesy`], [`wind`], [`environment`], [`aero`]:
//!    environment and aerodynamic models, the WGS84 ellipsoid and the sphere's geodesy.
//! 3. [`vehicle`], [`parachute`]: mass properties, geometry, canopies, plain data;
//!    [`dispersion`]: what a campaign varies, plain data; [`dynamics`]: the equations of
//!    motion behind the `FlightDynamics` seam (the planar rigid body, the point mass and the
//!    coast's ballistic body), and the two-body seam of the separation and the restrainer
//!    (`dynamics::two_body`: each body's motion, the relative CG motion, impulses, the
//!    hand-over state); the phases read their states only through these.
//! 4. [`phase`]: one module per flight phase, `run(context, params, start)`; a phase never
//!    sees the mission.
//! 5. [`mission`]: the phases as an ordered list, chained.
//! 6. [`scenario`]: the TOML schema, its validation and conversion to SI model parameters.
//! 7. [`campaign`]: Monte Carlo campaigns over scenarios (shards, statistics); [`validate`]:
//!    the checks of `sarasim validate`.
//!
//! Everything inside is SI, angles in radians. The library never prints, reads files or exits.

pub mod aero;
pub mod atmosphere;
pub mod campaign;
pub mod check;
pub mod dispersion;
pub mod dynamics;
pub mod environment;
pub mod error;
pub mod geodesy;
pub mod gravity;
pub mod history;
pub mod mission;
pub mod ode;
pub mod parachute;
pub mod phase;
pub mod phase_name;
pub mod scenario;
pub mod state;
pub mod validate;
pub mod vehicle;
pub mod wind;

pub use error::SimError;
pub use history::{History, Summary};
pub use state::FlightState;
