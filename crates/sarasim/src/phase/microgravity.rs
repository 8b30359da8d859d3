//! Residual acceleration in the experiment box (eq 12 and beyond).
