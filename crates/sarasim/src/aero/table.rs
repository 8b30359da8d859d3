//! Tabulated aerodynamics: C_A, C_N, C_m on an (α, M) grid, bilinear interpolation.
