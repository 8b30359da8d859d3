//! Modified Newtonian aerodynamics of an axisymmetric profile, integrated over panels.
