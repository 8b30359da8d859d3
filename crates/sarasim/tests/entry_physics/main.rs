//! Physics checks of the entry (ENTRY) and stabilisation (STAB) phases against independent
//! results: Allen & Eggers (1958) ballistic entry, the small-angle pitch frequency, the
//! Tobak & Allen (1958) and Allen (1957) oscillation envelopes (`docs/references.md` §4), and the
//! Sutton-Graves heat load integrated in closed form.
//!
//! Every case runs the public phase functions on a `MissionSpec` built here, in the
//! simplified settings the analytic results assume (flat Earth, no gravity, exponential
//! atmosphere, linear aerodynamics with constant coefficients).
//!
//! - [`ballistic`]: Allen & Eggers and Sutton-Graves;
//! - [`oscillation`]: frequency and envelopes;
//! - [`scenario`]: the SARA scenario's entry and stabilisation.

mod ballistic;
mod common;
mod oscillation;
mod scenario;
