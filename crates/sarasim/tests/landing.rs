//! The campaign's landing map against its runs: over the rotating WGS84 Earth the campaign's
//! landing points are the runs' own geodetic splashdowns and its centre their mean, where the
//! sphere's mapping of the same runs' ground coordinates is hundreds of metres off; on the
//! sphere the runs' points are the sphere's mapping.

use sarasim::campaign::landing::{
    GEODETIC_LANDING_COLUMNS, LANDING_COLUMNS, LandingEarth, SiteInfo, landing_dispersion,
    landing_points,
};
use sarasim::campaign::runner::Files;
use sarasim::campaign::{Campaign, CampaignSpec, Hooks, ResultTable};
use sarasim::geodesy::{Geodetic, WGS84};

const SARA: &str = include_str!("../../../scenarios/sara.toml");
const SARA_MC: &str = include_str!("../../../scenarios/sara-mc.toml");
const ALCANTARA: &str = include_str!("../../../scenarios/sara-alcantara.toml");
const ROTATING: &str = include_str!("../../../scenarios/sara-alcantara-rotating.toml");

/// The whole mission of `runs` runs of `text` (which extends the scenarios above).
fn campaign(text: &str, runs: u64) -> (SiteInfo, ResultTable) {
    let c = Campaign::new(CampaignSpec {
        text: text.to_owned(),
        origin: "scenarios/landing.toml".to_owned(),
        overrides: vec![],
        phases: vec![],
        seed: 18,
        runs,
        files: Files::from_texts(&[
            ("sara.toml", SARA),
            ("sara-mc.toml", SARA_MC),
            ("sara-alcantara.toml", ALCANTARA),
        ]),
    })
    .unwrap();
    let rows = c.run_shard(sarasim::campaign::shard::Shard::WHOLE, Hooks::default());
    let table = ResultTable::from_rows(c.inputs(), rows);
    assert!(
        table.rows.iter().all(|r| r.status.is_ok()),
        "{}",
        table.to_csv()
    );
    (c.site().expect("a site"), table)
}

/// North and east distances (m) from `a` to `b` (deg) at their mean latitude: M Δφ, N cos φ Δλ.
fn north_east_m(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    let phi = (0.5 * (a.0 + b.0)).to_radians();
    (
        WGS84.meridian_radius_m(phi) * (b.0 - a.0).to_radians(),
        WGS84.prime_vertical_radius_m(phi) * phi.cos() * (b.1 - a.1).to_radians(),
    )
}

/// The mean of geodetic points (deg) as the foot of the normal through their mean ECEF position.
fn ecef_mean(points: &[(f64, f64)]) -> (f64, f64) {
    let mut m = [0.0; 3];
    for &(lat, lon) in points {
        let r = WGS84.to_ecef(Geodetic::from_deg(lat, lon, 0.0));
        for k in 0..3 {
            m[k] += r[k] / points.len() as f64;
        }
    }
    let g = WGS84.to_geodetic(m);
    (g.latitude_rad.to_degrees(), g.longitude_rad.to_degrees())
}

#[test]
fn over_the_rotating_earth_the_campaigns_landing_points_are_its_runs_own() {
    let (site, table) = campaign(ROTATING, 24);
    assert_eq!(site.earth, LandingEarth::Wgs84);
    // each run's splashdown columns are its mission summary's (tests/campaign.rs,
    // a_campaign_row_is_the_full_run_of_its_draw): the campaign's points are those, bit for bit
    let lat = table.ok_column(GEODETIC_LANDING_COLUMNS[0]).unwrap();
    let lon = table.ok_column(GEODETIC_LANDING_COLUMNS[1]).unwrap();
    let points = landing_points(&site, &table);
    assert_eq!(points.len(), 24);
    for (k, p) in points.iter().enumerate() {
        assert_eq!(p.latitude_deg.to_bits(), lat[k].to_bits(), "run {k}");
        assert_eq!(p.longitude_deg.to_bits(), lon[k].to_bits(), "run {k}");
    }
    let geodetic: Vec<(f64, f64)> = lat.iter().copied().zip(lon.iter().copied()).collect();
    // the centre is the points' mean (through ECEF; the plain mean of the latitudes and of
    // the longitudes differs from that by O(d²/R), centimetres here)
    let l = landing_dispersion(&site, &table).unwrap();
    let centre = (l.centre_latitude_deg, l.centre_longitude_deg);
    let (dn, de) = north_east_m(ecef_mean(&geodetic), centre);
    assert!(
        dn.hypot(de) < 1e-3,
        "centre {dn} m north, {de} m east of the mean"
    );
    let n = geodetic.len() as f64;
    let plain = (lat.iter().sum::<f64>() / n, lon.iter().sum::<f64>() / n);
    let (pn, pe) = north_east_m(plain, centre);
    // the sphere's mapping of the same ground coordinates (the campaign before it knew its
    // Earth): ~0.5-1 km off at Alcântara, each point and the centre
    let sphere = SiteInfo {
        earth: LandingEarth::Spherical,
        ..site
    };
    let old = landing_dispersion(&sphere, &table).unwrap();
    let (on, oe) = north_east_m(plain, (old.centre_latitude_deg, old.centre_longitude_deg));
    let x = table.ok_column(LANDING_COLUMNS[0]).unwrap();
    let y = table.ok_column(LANDING_COLUMNS[1]).unwrap();
    let frame = sphere.frame();
    let worst = geodetic
        .iter()
        .zip(x.iter().zip(&y))
        .map(|(&g, (&x, &y))| {
            let (a, b) = frame.latitude_longitude(x, y);
            let (n, e) = north_east_m(g, (a.to_degrees(), b.to_degrees()));
            n.hypot(e)
        })
        .fold(0.0, f64::max);
    // measured: the centre 0 m from the ECEF mean, 3.1 cm from the plain mean; the sphere's
    // centre 491 m from it, its worst point 543 m from the run's own
    assert!(
        pn.hypot(pe) < 0.1,
        "{pn} m north, {pe} m east of the plain mean"
    );
    assert!(on.hypot(oe) > 100.0, "{on} m north, {oe} m east");
    assert!(worst > 100.0, "{worst} m");
}

#[test]
fn on_the_sphere_the_runs_points_are_the_spheres_mapping_of_their_ground_coordinates() {
    let (site, table) = campaign(ALCANTARA, 24);
    assert_eq!(site.earth, LandingEarth::Spherical);
    let x = table.ok_column(LANDING_COLUMNS[0]).unwrap();
    let y = table.ok_column(LANDING_COLUMNS[1]).unwrap();
    let frame = site.frame();
    let points = landing_points(&site, &table);
    assert_eq!(points.len(), 24);
    let mut worst: f64 = 0.0;
    let mut same = 0;
    for (p, (&x, &y)) in points.iter().zip(x.iter().zip(&y)) {
        let (lat, lon) = frame.latitude_longitude(x, y);
        let (lat, lon) = (lat.to_degrees(), lon.to_degrees());
        worst = worst
            .max((p.latitude_deg - lat).abs())
            .max((p.longitude_deg - lon).abs());
        same += usize::from(
            p.latitude_deg.to_bits() == lat.to_bits() && p.longitude_deg.to_bits() == lon.to_bits(),
        );
    }
    // 1e-12° is 0.1 µm; measured 7.1e-15° (the site's round trip through degrees in the
    // campaign's record), so the sphere's ellipses stay computed from the ground coordinates
    // as before, bit for bit
    assert!(worst < 1e-12, "{worst}° ({same} of 24 bit-identical)");
}
