//! A wind profile from data: heights against the wind, linearly interpolated, read from a CSV
//! table or from a radiosonde sounding in the University of Wyoming's text listing.
//!
//! # Formats
//!
//! **CSV** (comma separated; `#` starts a comment line; one header line naming the columns in
//! any order, then one row per level):
//!
//! | column | unit | meaning |
//! |---|---|---|
//! | `height_m` | m | height above the surface below the flight |
//! | `speed_m_s`, `direction_deg` | m/s, deg | wind speed and the direction it blows **from**, clockwise from north (the meteorological convention: 270 is a west wind, blowing towards the east) |
//! | or `east_m_s`, `north_m_s` | m/s | the velocity's east and north components (towards) |
//!
//! **University of Wyoming sounding** (the `TEXT:LIST` page of weather.uwyo.edu, as saved
//! from the browser or with its HTML tags): the header line `PRES HGHT TEMP DWPT RELH MIXR
//! DRCT SKNT …`, a units line, a dashed line, then fixed-width rows of 7 characters a column.
//! sarasim reads `HGHT` (m), `DRCT` (deg, from) and `SKNT` (knots, 1 kt = 1852/3600 m/s);
//! levels without a wind (below the ground, or not reported) are skipped, and the listing ends
//! at the first line that is not a row (the station information that follows it). `HGHT` is
//! the geopotential height above mean sea level, taken as the height above the sea surface
//! (a splashdown at sea level; geopotential and geometric height differ by less than 0.5 %
//! below 30 km).
//!
//! # Interpolation
//!
//! The east and north components are interpolated linearly in height between levels (so a
//! wind turning through north does not sweep through the other 359°) and held at the lowest
//! and the highest level's values beyond them. Each level is a kink of the profile
//! ([`WindProfile::next_kink_below_m`]), where the shear jumps.
//!
//! The components are resolved against the trajectory's frame once, when the profile is
//! built: downrange along the azimuth ψ (clockwise from north) of the trajectory's plane,
//! crossrange to its left (the local frame's ĉ = û × d̂):
//! u_downrange = e sin ψ + n cos ψ, u_crossrange = −e cos ψ + n sin ψ.

use std::fmt;

/// One knot, m/s (the international nautical mile, 1852 m, per hour).
pub const KNOT_M_S: f64 = 1852.0 / 3600.0;

/// The most levels a profile may have (a high-resolution sounding has a few thousand).
pub const MAX_LEVELS: usize = 100_000;

/// One level of a profile as read: height and the wind's east and north components.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Level {
    /// Height above the surface, m.
    pub height_m: f64,
    /// East component of the velocity (towards), m/s.
    pub east_m_s: f64,
    /// North component of the velocity (towards), m/s.
    pub north_m_s: f64,
}

impl Level {
    /// The level of a wind of `speed_m_s` blowing **from** `from_deg` (clockwise from north).
    pub fn from_direction(height_m: f64, speed_m_s: f64, from_deg: f64) -> Self {
        let (s, c) = from_deg.to_radians().sin_cos();
        Self {
            height_m,
            east_m_s: -speed_m_s * s,
            north_m_s: -speed_m_s * c,
        }
    }
}

/// A profile text that cannot be read: where (1-based line, column name) and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ProfileError {
    /// Line of the text (1-based), when the problem is on one line.
    pub line: Option<usize>,
    /// Column, when the problem is in one column.
    pub column: Option<String>,
    /// What is wrong.
    pub message: String,
}

impl ProfileError {
    fn new(line: Option<usize>, column: Option<&str>, message: impl Into<String>) -> Self {
        Self {
            line,
            column: column.map(str::to_owned),
            message: message.into(),
        }
    }
}

impl fmt::Display for ProfileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.line, &self.column) {
            (Some(l), Some(c)) => write!(f, "line {l}, column `{c}`: {}", self.message),
            (Some(l), None) => write!(f, "line {l}: {}", self.message),
            (None, Some(c)) => write!(f, "column `{c}`: {}", self.message),
            (None, None) => f.write_str(&self.message),
        }
    }
}

impl std::error::Error for ProfileError {}

/// 150 m/s is beyond any jet stream; a bigger wind is a unit mistake.
const MAX_SPEED_M_S: f64 = 150.0;

/// Appends `level` (read on `line`) after checking it against the last one and the level
/// count.
fn push_level(levels: &mut Vec<Level>, level: Level, line: usize) -> Result<(), ProfileError> {
    check_level(&level, levels.last().map(|l| l.height_m), line)?;
    if levels.len() == MAX_LEVELS {
        return Err(ProfileError::new(
            Some(line),
            None,
            format!("more than {MAX_LEVELS} levels"),
        ));
    }
    levels.push(level);
    Ok(())
}

/// Checks a level's values (finite, speeds within reason, height above −1 km and below
/// 1000 km) and that heights increase; `line` locates it.
fn check_level(level: &Level, previous: Option<f64>, line: usize) -> Result<(), ProfileError> {
    let at =
        |column: &str, message: String| Err(ProfileError::new(Some(line), Some(column), message));
    let h = level.height_m;
    if !h.is_finite() || !(-1e3..=1e6).contains(&h) {
        return at(
            "height",
            format!("height {h} m is not between -1 km and 1000 km"),
        );
    }
    if let Some(p) = previous
        && h <= p
    {
        return at(
            "height",
            format!("heights must increase from one level to the next ({h} m after {p} m)"),
        );
    }
    let speed = level.east_m_s.hypot(level.north_m_s);
    if !speed.is_finite() || speed > MAX_SPEED_M_S {
        return at(
            "wind",
            format!("wind speed {speed} m/s is not between 0 and {MAX_SPEED_M_S} m/s"),
        );
    }
    Ok(())
}

/// Parses a CSV profile (see the module docs).
pub fn parse_csv(text: &str) -> Result<Vec<Level>, ProfileError> {
    let mut rows = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let Some((header_line, header)) = rows.next() else {
        return Err(ProfileError::new(None, None, "no header line"));
    };
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let find = |name: &str| names.iter().position(|n| *n == name);
    for (i, n) in names.iter().enumerate() {
        if ![
            "height_m",
            "speed_m_s",
            "direction_deg",
            "east_m_s",
            "north_m_s",
        ]
        .contains(n)
        {
            return Err(ProfileError::new(
                Some(header_line),
                Some(n),
                "unknown column: the columns are height_m and either speed_m_s, direction_deg \
                 or east_m_s, north_m_s",
            ));
        }
        if names[..i].contains(n) {
            return Err(ProfileError::new(
                Some(header_line),
                Some(n),
                "repeated column",
            ));
        }
    }
    let height = find("height_m")
        .ok_or_else(|| ProfileError::new(Some(header_line), None, "missing column `height_m`"))?;
    enum Columns {
        Polar(usize, usize),
        Components(usize, usize),
    }
    let columns = match (
        find("speed_m_s"),
        find("direction_deg"),
        find("east_m_s"),
        find("north_m_s"),
    ) {
        (Some(s), Some(d), None, None) => Columns::Polar(s, d),
        (None, None, Some(e), Some(n)) => Columns::Components(e, n),
        _ => {
            return Err(ProfileError::new(
                Some(header_line),
                None,
                "needs either speed_m_s and direction_deg or east_m_s and north_m_s",
            ));
        }
    };
    let mut levels: Vec<Level> = Vec::new();
    for (line, row) in rows {
        let fields: Vec<&str> = row.split(',').map(str::trim).collect();
        if fields.len() != names.len() {
            return Err(ProfileError::new(
                Some(line),
                None,
                format!("{} fields, the header has {}", fields.len(), names.len()),
            ));
        }
        let number = |i: usize| -> Result<f64, ProfileError> {
            fields[i]
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    ProfileError::new(
                        Some(line),
                        Some(names[i]),
                        format!("`{}` is not a finite number", fields[i]),
                    )
                })
        };
        let h = number(height)?;
        let level = match columns {
            Columns::Polar(s, d) => {
                let speed = number(s)?;
                if speed < 0.0 {
                    return Err(ProfileError::new(
                        Some(line),
                        Some(names[s]),
                        format!("speed {speed} m/s is negative"),
                    ));
                }
                Level::from_direction(h, speed, number(d)?)
            }
            Columns::Components(e, n) => Level {
                height_m: h,
                east_m_s: number(e)?,
                north_m_s: number(n)?,
            },
        };
        push_level(&mut levels, level, line)?;
    }
    if levels.is_empty() {
        return Err(ProfileError::new(None, None, "no levels after the header"));
    }
    Ok(levels)
}

/// Width of a column of the Wyoming listing, characters.
const WYOMING_COLUMN: usize = 7;

/// Parses a University of Wyoming sounding listing (see the module docs).
pub fn parse_wyoming(text: &str) -> Result<Vec<Level>, ProfileError> {
    let lines: Vec<&str> = text.lines().collect();
    let Some(header) = lines
        .iter()
        .position(|l| l.split_whitespace().take(2).eq(["PRES", "HGHT"]))
    else {
        return Err(ProfileError::new(
            None,
            None,
            "no `PRES   HGHT   TEMP …` header line: not a University of Wyoming sounding listing",
        ));
    };
    let names: Vec<&str> = lines[header].split_whitespace().collect();
    let column = |name: &str| {
        names.iter().position(|n| *n == name).ok_or_else(|| {
            ProfileError::new(Some(header + 1), Some(name), "missing from the header line")
        })
    };
    let (hght, drct, sknt) = (column("HGHT")?, column("DRCT")?, column("SKNT")?);
    // units line, then the dashed line; the rows follow
    let first = header + 3;
    if lines
        .get(header + 2)
        .is_none_or(|l| !l.trim_start().starts_with("---"))
    {
        return Err(ProfileError::new(
            Some(header + 3),
            None,
            "expected the dashed line below the units line",
        ));
    }
    let mut levels: Vec<Level> = Vec::new();
    for (i, raw) in lines.iter().enumerate().skip(first) {
        let line = i + 1;
        // a row is fixed-width numbers; the listing ends at the first line that is not one
        // (the station information, an HTML tag) or at a blank line
        let field = |k: usize| -> Option<&str> {
            let start = k * WYOMING_COLUMN;
            raw.get(start..(start + WYOMING_COLUMN).min(raw.len()))
                .map(str::trim)
                .filter(|f| !f.is_empty())
        };
        let is_row = raw.is_ascii()
            && raw
                .split_whitespace()
                .next()
                .is_some_and(|t| t.parse::<f64>().is_ok());
        if !is_row {
            break;
        }
        let number = |k: usize, name: &str| -> Result<Option<f64>, ProfileError> {
            match field(k) {
                None => Ok(None),
                Some(f) => f.parse::<f64>().map(Some).map_err(|_| {
                    ProfileError::new(Some(line), Some(name), format!("`{f}` is not a number"))
                }),
            }
        };
        let (Some(h), Some(d), Some(s)) = (
            number(hght, "HGHT")?,
            number(drct, "DRCT")?,
            number(sknt, "SKNT")?,
        ) else {
            continue; // a level without a wind (below the ground, or not reported)
        };
        if !(0.0..=360.0).contains(&d) || s < 0.0 {
            return Err(ProfileError::new(
                Some(line),
                Some(if s < 0.0 { "SKNT" } else { "DRCT" }),
                format!(
                    "direction {d}° and speed {s} kt: the direction must be in [0, 360] and the speed not negative"
                ),
            ));
        }
        let level = Level::from_direction(h, s * KNOT_M_S, d);
        push_level(&mut levels, level, line)?;
    }
    if levels.is_empty() {
        return Err(ProfileError::new(
            None,
            None,
            "the listing has no level with a wind direction and speed",
        ));
    }
    Ok(levels)
}

/// A wind profile resolved into the trajectory's frame: heights and the (downrange,
/// crossrange) velocity at each, linearly interpolated between them.
#[derive(Clone, Debug, PartialEq)]
pub struct WindProfile {
    heights_m: Vec<f64>,
    velocity_m_s: Vec<[f64; 2]>,
}

impl WindProfile {
    /// The profile of `levels` (heights increasing, at least one level), each wind scaled by
    /// `scale` and its direction turned clockwise (seen from above) by `rotation_rad`, resolved
    /// against a trajectory plane of azimuth `downrange_azimuth_rad` (clockwise from north).
    pub fn new(
        levels: &[Level],
        downrange_azimuth_rad: f64,
        scale: f64,
        rotation_rad: f64,
    ) -> Self {
        let (sr, cr) = rotation_rad.sin_cos();
        let (sp, cp) = downrange_azimuth_rad.sin_cos();
        let velocity_m_s = levels
            .iter()
            .map(|l| {
                // a clockwise turn by ρ of a vector given as (east, north)
                let e = scale * (l.east_m_s * cr + l.north_m_s * sr);
                let n = scale * (-l.east_m_s * sr + l.north_m_s * cr);
                [e * sp + n * cp, -e * cp + n * sp]
            })
            .collect();
        Self {
            heights_m: levels.iter().map(|l| l.height_m).collect(),
            velocity_m_s,
        }
    }

    /// The levels' heights, m.
    pub fn heights_m(&self) -> &[f64] {
        &self.heights_m
    }

    /// Index i of the segment [z_i, z_{i+1}] holding `height_m` (0 below the first level; the
    /// last level's index at and above it).
    fn segment(&self, height_m: f64) -> usize {
        self.heights_m
            .partition_point(|&z| z <= height_m)
            .saturating_sub(1)
    }

    /// Wind velocity (downrange, crossrange) at `height_m`, m/s: linear between levels, held
    /// beyond the first and the last.
    pub fn velocity_m_s(&self, height_m: f64) -> [f64; 2] {
        let z = &self.heights_m;
        let v = &self.velocity_m_s;
        let n = z.len();
        if height_m <= z[0] {
            return v[0];
        }
        if height_m >= z[n - 1] {
            return v[n - 1];
        }
        let i = self.segment(height_m);
        let f = (height_m - z[i]) / (z[i + 1] - z[i]);
        [
            v[i][0] + f * (v[i + 1][0] - v[i][0]),
            v[i][1] + f * (v[i + 1][1] - v[i][1]),
        ]
    }

    /// The shear du/dz at `height_m` (downrange, crossrange), 1/s: the slope of the segment
    /// holding it (at a level, the segment above; 0 beyond the ends, where the wind is held).
    /// The second derivative is 0 between levels.
    pub fn shear(&self, height_m: f64) -> [f64; 2] {
        let z = &self.heights_m;
        let n = z.len();
        if n < 2 || height_m < z[0] || height_m >= z[n - 1] {
            return [0.0; 2];
        }
        let i = self.segment(height_m);
        let (a, b) = (self.velocity_m_s[i], self.velocity_m_s[i + 1]);
        let dz = z[i + 1] - z[i];
        [(b[0] - a[0]) / dz, (b[1] - a[1]) / dz]
    }

    /// The highest level strictly below `height_m` (where the shear jumps), if any.
    pub fn next_kink_below_m(&self, height_m: f64) -> Option<f64> {
        let i = self.heights_m.partition_point(|&z| z < height_m);
        i.checked_sub(1).map(|k| self.heights_m[k])
    }
}
