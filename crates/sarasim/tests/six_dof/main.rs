//! The coast, entry and stabilisation flown as the rigid body in three dimensions
//! (`[dynamics] model = "six_dof"`), against the planar flight and the analytic results of
//! torque-free rotation (issue #17 item 3, for these phases).
//!
//! - [`coast`]: the coast's planar limit, torque-free coning over it, the residual at an
//!   experiment off the axis, the hand-over to the entry, no allocation per step;
//! - [`planar_limit`]: in the pitch plane the six_dof flight is the planar one;
//! - [`out_of_plane`]: a rolled start (β ≠ 0, the same physical motion), a tumble above the
//!   atmosphere (|H| and the body-cone rate), coning below it; no allocation per step;
//! - [`restrainer`]: the tether in three dimensions: conservation, planar limit, hand-over;
//! - [`dispersions`]: the CG off the axis (trim), the roll rate at release;
//! - [`scenario`]: the `[dynamics]` key and the platform's inertia through the loader.

#[path = "../common/counting_alloc.rs"]
mod counting_alloc;

mod coast;
mod common;
mod descent;
mod dispersions;
mod out_of_plane;
mod planar_limit;
mod restrainer;
mod rotating;
mod scenario;
mod separation;
