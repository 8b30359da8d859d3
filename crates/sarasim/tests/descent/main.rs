//! Descent under parachutes (TRAJDIN): physics checks against independent results.
//!
//! - steady descent equals the analytic terminal speed √(2 m g / (ρ Σ C_D S));
//! - the opening load of a Knacke canopy equals Pflanz's closed form where its assumptions hold
//!   (and how far off it is for the paper's vertical deployment);
//! - no wind, no drift; constant wind, drift = wind × time after the transient;
//! - the small-amplitude pendulum of the platform under the canopy has the period and damping
//!   of the linearised riser model (roots of its characteristic cubic);
//! - triggers fire exactly at their altitude, time and event.
//!
//! - [`physics`]: the checks above against closed forms;
//! - [`paper`]: the paper's Fig 10 case and its numbers;
//! - [`campaign`]: the quasi-steady descent against the full model over dispersed runs;
//! - [`six_dof`]: the descent in three dimensions: the riser pendulum in two orthogonal planes and
//!   a conical swing, torque-free free fall without air and canopies.

mod campaign;
mod common;
mod paper;
mod physics;
mod six_dof;
