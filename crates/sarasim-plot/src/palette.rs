//! The fixed colour-blind-safe palette.
//!
//! Colours are the eight of Okabe & Ito (2002), "Color Universal Design", distinguishable
//! under the common forms of colour blindness (protanopia, deuteranopia, tritanopia). Series
//! without an explicit colour take them in [`Colour::SERIES_ORDER`]: yellow comes last because
//! it is faint on white, black is kept for the paper's reference values.

/// A palette colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Colour {
    /// Blue, #0072B2.
    Blue,
    /// Vermillion, #D55E00.
    Vermillion,
    /// Bluish green, #009E73.
    Green,
    /// Reddish purple, #CC79A7.
    Purple,
    /// Orange, #E69F00.
    Orange,
    /// Sky blue, #56B4E9.
    SkyBlue,
    /// Yellow, #F0E442 (faint on white: use for bands, not thin lines).
    Yellow,
    /// Black, #000000.
    Black,
    /// Mid grey, #7F7F7F (not an Okabe-Ito colour; used for neutral bands and markers).
    Grey,
}

impl Colour {
    /// The order in which series without an explicit colour are coloured.
    pub const SERIES_ORDER: [Colour; 7] = [
        Colour::Blue,
        Colour::Vermillion,
        Colour::Green,
        Colour::Purple,
        Colour::Orange,
        Colour::SkyBlue,
        Colour::Yellow,
    ];

    /// The colour of the `index`-th automatically coloured series (wraps around).
    pub fn nth(index: usize) -> Colour {
        Self::SERIES_ORDER[index % Self::SERIES_ORDER.len()]
    }

    /// The colour as 8-bit sRGB components.
    pub fn rgb(self) -> (u8, u8, u8) {
        match self {
            Colour::Blue => (0x00, 0x72, 0xB2),
            Colour::Vermillion => (0xD5, 0x5E, 0x00),
            Colour::Green => (0x00, 0x9E, 0x73),
            Colour::Purple => (0xCC, 0x79, 0xA7),
            Colour::Orange => (0xE6, 0x9F, 0x00),
            Colour::SkyBlue => (0x56, 0xB4, 0xE9),
            Colour::Yellow => (0xF0, 0xE4, 0x42),
            Colour::Black => (0x00, 0x00, 0x00),
            Colour::Grey => (0x7F, 0x7F, 0x7F),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn automatic_colours_are_distinct_and_wrap() {
        let first: Vec<_> = (0..7).map(Colour::nth).collect();
        for (i, a) in first.iter().enumerate() {
            for b in &first[i + 1..] {
                assert_ne!(a.rgb(), b.rgb());
            }
        }
        assert_eq!(Colour::nth(7), Colour::nth(0));
    }
}
