//! Parachute models: steady drag area, inflation (Knacke filling time, drag-area growth
//! (t/t_f)^j), Pflanz opening load, canopy added mass. See `physics.md` §5.
