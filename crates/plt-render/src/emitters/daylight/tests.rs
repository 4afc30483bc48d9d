//! Tests of the daylight models against published values: the solar position against NREL's
//! Solar Position Algorithm (SPA, ±0.0003°), the sky model against the authors' reference
//! implementation, the solar spectrum's tables and continuation.

use super::hosek_wilkie::{radiance_from_channels, SkyDirection, SkyModel, CHANNELS};
use super::solar_position::{equatorial, solar_position, DateTime, Location};
use super::solar_spectrum::{
    air_mass, extraterrestrial_radiance, sun_radiance, sun_radiance_spectrum, transmittance,
};
use super::SunCoordinates;
use glam::DVec3;

/// The geometric elevation (degrees) of an apparent one, undoing SPA's refraction formula
/// `Δe = (P / 1010)(283 / (273 + T)) · 1.02 / (60 tan(e + 10.3 / (e + 5.11)))` (its Eq. 42,
/// `e` in degrees) by fixed-point iteration.
fn unrefract(apparent_deg: f64, pressure_mbar: f64, temperature_c: f64) -> f64 {
    let k = pressure_mbar / 1010.0 * 283.0 / (273.0 + temperature_c);
    let mut e = apparent_deg;
    for _ in 0..50 {
        let de = k * 1.02 / (60.0 * (e + 10.3 / (e + 5.11)).to_radians().tan());
        e = apparent_deg - de;
    }
    e
}

/// Angle (degrees) between two (zenith, azimuth) positions in degrees.
fn separation_deg(z1: f64, a1: f64, z2: f64, a2: f64) -> f64 {
    let d = |z: f64, a: f64| {
        SunCoordinates {
            zenith_rad: z.to_radians(),
            azimuth_rad: a.to_radians(),
        }
        .direction()
    };
    let (u, v) = (d(z1, a1), d(z2, a2));
    (2.0 * (u - v).length().atan2((u + v).length())).to_degrees()
}

#[test]
fn solar_position_matches_nrel_spa_to_a_hundredth_of_a_degree() {
    // (UTC date and time, latitude, longitude, SPA azimuth, SPA apparent zenith, P, T).
    // The first is the worked example of Reda & Andreas, "Solar Position Algorithm for Solar
    // Radiation Applications" (NREL/TP-560-34302, 2003/2008): 2003-10-17 12:30:30 at UTC−7,
    // Golden CO, 820 mbar, 11 °C. The others are SPA's output (spa.c, 08-SEP-2014; ΔT = 0,
    // 1000 mbar, 10 °C) in the reference table of klausbrunner/solarpositioning
    // (src/test/resources/azimuth_zenith/spa_reference_testdata.txt): Auckland in March,
    // Longyearbyen in June (78° N), Singapore in December, Brasília in September.
    #[rustfmt::skip]
    let cases = [
        ((2003, 10, 17, 19.0, 30.0, 30.0), 39.742476, -105.1786, 194.340241, 50.111622, 820.0, 11.0),
        ((2010, 3, 15, 0.0, 30.0, 0.0), -36.840556, 174.74, 0.047502, 34.572436, 1000.0, 10.0),
        ((2010, 6, 15, 12.0, 30.0, 0.0), 78.22, 15.65, 205.702181, 55.921375, 1000.0, 10.0),
        ((2010, 12, 15, 3.0, 30.0, 0.0), 1.283333, 103.833333, 139.765747, 32.808439, 1000.0, 10.0),
        ((2010, 9, 15, 12.0, 30.0, 0.0), -15.793889, -47.882778, 67.595957, 43.034097, 1000.0, 10.0),
    ];
    for ((y, mo, d, h, mi, s), lat, lon, az, zen_app, p, t) in cases {
        let time = DateTime {
            year: y,
            month: mo,
            day: d,
            hour: h,
            minute: mi,
            second: s,
        };
        let place = Location {
            latitude_deg: lat,
            longitude_deg: lon,
            timezone_h: 0.0,
        };
        let pos = solar_position(&time, &place);
        let zen = 90.0 - unrefract(90.0 - zen_app, p, t);
        let (z, a) = (pos.zenith_rad.to_degrees(), pos.azimuth_rad.to_degrees());
        let dz = z - zen;
        let sep = separation_deg(z, a, zen, az);
        eprintln!(
            "solar position {y}-{mo:02}-{d:02} {h:02}:{mi:02} UT at ({lat}, {lon}): zenith {z:.5}° \
             (SPA {zen:.5}°, error {dz:+.5}°), azimuth {a:.5}° (SPA {az:.5}°), separation {sep:.5}°"
        );
        assert!(
            dz.abs() < 0.01 && sep < 0.01,
            "zenith error {dz}°, separation {sep}°"
        );
    }
    // The same instant given as local time with its timezone.
    let local = solar_position(
        &DateTime {
            year: 2003,
            month: 10,
            day: 17,
            hour: 12.0,
            minute: 30.0,
            second: 30.0,
        },
        &Location {
            latitude_deg: 39.742476,
            longitude_deg: -105.1786,
            timezone_h: -7.0,
        },
    );
    let utc = solar_position(
        &DateTime {
            year: 2003,
            month: 10,
            day: 17,
            hour: 19.0,
            minute: 30.0,
            second: 30.0,
        },
        &Location {
            latitude_deg: 39.742476,
            longitude_deg: -105.1786,
            timezone_h: 0.0,
        },
    );
    assert!((local.zenith_rad - utc.zenith_rad).abs() < 1e-12);
}

#[test]
fn solar_declination_matches_meeus() {
    // Meeus, Astronomical Algorithms (2nd ed.), Example 25.b (VSOP87): 1992 October 13.0 TD
    // (JD 2448908.5), apparent right ascension 13h13m30.749s = 198.378121°, declination
    // −7°47′01.74″ = −7.783817°. (PSA is fitted for 1999–2015; 1992 is 7 years before.)
    let (ra, dec) = equatorial(2_448_908.5 - 2_451_545.0);
    let (ra, dec) = (ra.to_degrees(), dec.to_degrees());
    eprintln!(
        "Meeus 25.b: RA {ra:.5}° (198.37812°, error {:+.5}°), declination {dec:.5}° \
         (−7.78382°, error {:+.5}°)",
        ra - 198.378121,
        dec + 7.783817
    );
    assert!((ra - 198.378121).abs() < 0.01 && (dec + 7.783817).abs() < 0.01);
}

#[test]
fn sun_coordinates_follow_mitsubas_frame() {
    // north (azimuth 0) is −z, east (90°) is +x, the zenith +y
    let c = |z: f64, a: f64| {
        SunCoordinates {
            zenith_rad: z.to_radians(),
            azimuth_rad: a.to_radians(),
        }
        .direction()
    };
    assert!((c(90.0, 0.0) - DVec3::new(0.0, 0.0, -1.0)).length() < 1e-12);
    assert!((c(90.0, 90.0) - DVec3::X).length() < 1e-12);
    assert!((c(0.0, 123.0) - DVec3::Y).length() < 1e-12);
    let d = DVec3::new(0.3, 0.5, -0.7).normalize();
    let back = SunCoordinates::from_direction(d).direction();
    assert!((back - d).length() < 1e-12);
}

/// `arhosekskymodel_radiance` of the authors' implementation (ArHosekSkyModel 1.1, the C code
/// in Mitsuba 0.6's `src/emitters/sunsky/skymodel.cpp`, compiled with g++ in double precision):
/// (turbidity, albedo, solar elevation °, θ °, γ °, radiance at 360, 455, 610, 720 nm).
#[rustfmt::skip]
const REFERENCE: [(f64, f64, f64, f64, f64, [f64; 4]); 20] = [
    (3.0, 0.2, 30.0, 0.0, 60.0, [4.546523408e-02, 5.979926271e-02, 1.893418568e-02, 8.247795111e-03]),
    (3.0, 0.2, 30.0, 45.0, 10.0, [8.152873181e-02, 1.708089306e-01, 1.136942748e-01, 7.311635579e-02]),
    (3.0, 0.2, 30.0, 80.0, 95.0, [6.785585135e-02, 1.665230794e-01, 7.663018679e-02, 3.631075730e-02]),
    (3.0, 0.2, 30.0, 89.0, 3.0, [1.078210039e-01, 7.171853226e-01, 1.005056957e+00, 7.650506244e-01]),
    (3.0, 0.2, 30.0, 30.0, 0.5, [7.386717797e-02, 1.517217093e-01, 1.055793667e-01, 6.967864068e-02]),
    (1.5, 0.0, 60.0, 0.0, 60.0, [6.292117847e-02, 6.286436077e-02, 1.567523775e-02, 6.290775399e-03]),
    (1.5, 0.0, 60.0, 45.0, 10.0, [1.036703071e-01, 1.362631263e-01, 5.247930940e-02, 2.730379208e-02]),
    (1.5, 0.0, 60.0, 80.0, 95.0, [1.000964752e-01, 1.765358129e-01, 6.921213338e-02, 3.153934778e-02]),
    (1.5, 0.0, 60.0, 89.0, 3.0, [1.473720888e-01, 5.350623544e-01, 3.356881248e-01, 1.926199795e-01]),
    (1.5, 0.0, 60.0, 30.0, 0.5, [9.327749112e-02, 1.167214194e-01, 4.890798664e-02, 2.527034044e-02]),
    (7.3, 0.8, 5.0, 0.0, 60.0, [9.792144926e-03, 2.279370286e-02, 1.216351514e-02, 6.668387871e-03]),
    (7.3, 0.8, 5.0, 45.0, 10.0, [1.456864112e-02, 7.005757581e-02, 1.296148203e-01, 1.220140512e-01]),
    (7.3, 0.8, 5.0, 80.0, 95.0, [9.049227735e-03, 4.352952598e-02, 4.452306187e-02, 3.075709962e-02]),
    (7.3, 0.8, 5.0, 89.0, 3.0, [8.467180395e-03, 1.557765557e-01, 6.437268801e-01, 8.010500661e-01]),
    (7.3, 0.8, 5.0, 30.0, 0.5, [1.315691255e-02, 6.016219459e-02, 1.068798718e-01, 9.922968791e-02]),
    (10.0, 1.0, 85.0, 0.0, 60.0, [8.073689349e-02, 1.469368750e-01, 8.115399414e-02, 5.528660172e-02]),
    (10.0, 1.0, 85.0, 45.0, 10.0, [3.999576348e-01, 1.144149683e+00, 1.067080801e+00, 8.015359505e-01]),
    (10.0, 1.0, 85.0, 80.0, 95.0, [1.291646682e-01, 2.815195242e-01, 2.373220524e-01, 1.829592777e-01]),
    (10.0, 1.0, 85.0, 89.0, 3.0, [6.853446983e-01, 5.012816641e+00, 3.983628897e+00, 3.072928883e+00]),
    (10.0, 1.0, 85.0, 30.0, 0.5, [4.450272386e-01, 1.242984993e+00, 1.221867773e+00, 9.093949615e-01]),
];

#[test]
fn sky_radiance_matches_the_authors_implementation() {
    // f32 evaluation of a product of exponentials: 1e-5 relative is a few ulps × the largest
    // exponent (|E γ| ≲ 10); the reference is double precision.
    let mut worst = 0.0f64;
    for (t, a, e, theta, gamma, want) in REFERENCE {
        let m = SkyModel::new(t, &[a; CHANNELS], e.to_radians());
        let d = SkyDirection {
            cos_theta: (theta as f32).to_radians().cos(),
            gamma: (gamma as f32).to_radians(),
        };
        for (l, w) in [360.0, 455.0, 610.0, 720.0].into_iter().zip(want) {
            let got = m.radiance(l, &d) as f64;
            let rel = (got - w).abs() / w;
            worst = worst.max(rel);
            assert!(
                rel < 1e-5,
                "T={t} a={a} e={e} θ={theta} γ={gamma} λ={l}: {got} vs {w}"
            );
        }
    }
    eprintln!(
        "sky model vs reference implementation: worst relative error {worst:.2e} (80 values)"
    );
}

#[test]
fn sky_spectrum_beyond_the_tables_falls_or_holds() {
    let m = SkyModel::new(3.0, &[0.2; CHANNELS], 30f64.to_radians());
    let d = SkyDirection {
        cos_theta: 0.7,
        gamma: 1.0,
    };
    let c = m.channels(&d);
    assert!(c[9] > c[10], "a blue sky falls from 680 to 720 nm");
    let l720 = m.radiance(720.0, &d);
    assert!(
        (m.radiance(720.001, &d) - l720).abs() < 1e-5 * l720,
        "continuous at 720 nm"
    );
    let mut prev = l720;
    for l in [740.0, 780.0, 830.0] {
        let v = m.radiance(l, &d);
        assert!(v < prev && v > 0.0);
        assert_eq!(v, radiance_from_channels(&c, l));
        prev = v;
    }
    let r: f32 = c[10] / c[9];
    assert!((m.radiance(830.0, &d) - l720 * r.powf(2.75)).abs() < 1e-5 * l720);
    // rising from 680 to 720 nm (a low sun near the horizon): held constant
    let mut rising = c;
    rising[9] = 0.5 * rising[10];
    assert_eq!(radiance_from_channels(&rising, 800.0), rising[10]);
    // inside the table: linear between channels
    let mid = radiance_from_channels(&c, 340.0);
    assert!((mid - 0.5 * (c[0] + c[1])).abs() < 1e-6 * mid);
}

#[test]
fn solar_spectrum_tables_and_continuation() {
    // the table's knots, and continuity where the blackbody takes over
    assert_eq!(extraterrestrial_radiance(550.0), 25503.8);
    assert_eq!(extraterrestrial_radiance(380.0), 16559.0);
    assert_eq!(extraterrestrial_radiance(750.0), 18259.2);
    for edge in [380.0, 750.0] {
        let (a, b) = (
            extraterrestrial_radiance(edge - 1e-6),
            extraterrestrial_radiance(edge + 1e-6),
        );
        assert!(
            (a - b).abs() < 1e-3 * a,
            "continuous at {edge} nm: {a} vs {b}"
        );
    }
    // the continuation follows Planck at 5778 K, which matches the table's red end to 5 %
    let planck = plt_spectrum::planck_nm(750.0, 5778.0) as f64;
    assert!((planck / 18259.2 - 1.0).abs() < 0.05, "{planck}");
    let ratio = extraterrestrial_radiance(830.0) / extraterrestrial_radiance(750.0);
    let want = plt_spectrum::planck_nm(830.0, 5778.0) as f64 / planck;
    assert!((ratio - want).abs() < 1e-4);
    // Kasten's air mass: 1 at the zenith, ≈ 1/cos θ at 60°, finite at the horizon (≈ 38)
    assert!((air_mass(0.0) - 1.0).abs() < 1e-3);
    assert!((air_mass(60f64.to_radians()) - 2.0).abs() < 0.01);
    let horizon = air_mass(std::f64::consts::FRAC_PI_2);
    assert!(horizon > 30.0 && horizon < 45.0, "{horizon}");
    // transmittance: in (0, 1], falls with the zenith angle and with turbidity, and the O₂ A
    // band (760 nm) absorbs
    for l in [360.0, 450.0, 550.0, 700.0, 830.0] {
        let t = transmittance(l, 0.5, 3.0);
        assert!(t > 0.0 && t <= 1.0);
        assert!(transmittance(l, 1.2, 3.0) < t && transmittance(l, 0.5, 6.0) < t);
    }
    assert!(transmittance(760.0, 0.5, 3.0) < 0.8 * transmittance(750.0, 0.5, 3.0));
    // the 1 nm table reproduces the model at whole nanometres
    let s = sun_radiance_spectrum(0.7, 2.5, 2.0);
    for l in [360.0f32, 457.0, 555.0, 760.0, 830.0] {
        let want = 2.0 * sun_radiance(l as f64, 0.7, 2.5);
        assert!(
            (s.eval(l) as f64 - want).abs() < 1e-5 * want.max(1.0),
            "{l}"
        );
    }
}
