//! The names of the flight phases: in scenarios, on the command line, in output files and in
//! errors. A module of its own, below [`crate::error`] and [`crate::phase`], which both name
//! phases.

use std::fmt;
use std::str::FromStr;

/// The flight phases, in flight order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum PhaseName {
    /// Separation from the booster by spring pushers (the paper's SEPAR, eqs 1-9).
    Separation,
    /// Restrainer cord (RESTR, eqs 10-11).
    Restrainer,
    /// Exo-atmospheric coast to the entry interface, with microgravity (eq 12).
    Coast,
    /// Atmospheric entry, about 100 → 50 km (ENTRY, eqs 13-17).
    Entry,
    /// Stabilisation of the pitch oscillation, 50 → 6 km (STAB, eqs 18-21).
    Stabilization,
    /// Descent under drag and main parachutes (TRAJDIN).
    Descent,
}

impl PhaseName {
    /// All phases in flight order.
    pub const ALL: [PhaseName; 6] = [
        PhaseName::Separation,
        PhaseName::Restrainer,
        PhaseName::Coast,
        PhaseName::Entry,
        PhaseName::Stabilization,
        PhaseName::Descent,
    ];

    /// The name used in scenarios, on the command line and in output files.
    pub fn as_str(self) -> &'static str {
        match self {
            PhaseName::Separation => "separation",
            PhaseName::Restrainer => "restrainer",
            PhaseName::Coast => "coast",
            PhaseName::Entry => "entry",
            PhaseName::Stabilization => "stabilization",
            PhaseName::Descent => "descent",
        }
    }

    /// The paper's program name for the phase, where it has one.
    pub fn paper_program(self) -> Option<&'static str> {
        match self {
            PhaseName::Separation => Some("SEPAR"),
            PhaseName::Restrainer => Some("RESTR"),
            PhaseName::Coast => None,
            PhaseName::Entry => Some("ENTRY"),
            PhaseName::Stabilization => Some("STAB"),
            PhaseName::Descent => Some("TRAJDIN"),
        }
    }
}

impl fmt::Display for PhaseName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// An unknown phase name.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error(
    "unknown phase '{0}' (expected separation, restrainer, coast, entry, stabilization or descent; \
     or the paper's names separ, restr, stab, trajdin)"
)]
pub struct UnknownPhase(pub String);

impl FromStr for PhaseName {
    type Err = UnknownPhase;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "separation" | "separ" => Ok(PhaseName::Separation),
            "restrainer" | "restr" => Ok(PhaseName::Restrainer),
            "coast" => Ok(PhaseName::Coast),
            "entry" => Ok(PhaseName::Entry),
            "stabilization" | "stabilisation" | "stab" => Ok(PhaseName::Stabilization),
            "descent" | "trajdin" => Ok(PhaseName::Descent),
            _ => Err(UnknownPhase(s.to_owned())),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_program_names_are_aliases() {
        assert_eq!("SEPAR".parse::<PhaseName>(), Ok(PhaseName::Separation));
        assert_eq!("restr".parse::<PhaseName>(), Ok(PhaseName::Restrainer));
        assert_eq!("Stab".parse::<PhaseName>(), Ok(PhaseName::Stabilization));
        assert_eq!("trajdin".parse::<PhaseName>(), Ok(PhaseName::Descent));
        assert!("landing".parse::<PhaseName>().is_err());
        for p in PhaseName::ALL {
            assert_eq!(p.as_str().parse::<PhaseName>(), Ok(p));
        }
    }
}
