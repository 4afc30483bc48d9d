//! The sun's position for an observer at a date, time and place: the PSA algorithm of
//! Blanco-Muriel, Alarcón-Padilla, López-Moratalla and Lara-Coira, "Computing the solar vector",
//! Solar Energy 70(5), 2001 — the algorithm Mitsuba 0.6's `sky`, `sun` and `sunsky` use.
//!
//! PSA is fitted for 1999–2015 and claims 0.5′ (≈ 0.008°) there; it degrades slowly outside.
//! Times are local clock time with a fixed `timezone` offset (no daylight saving). The result
//! includes the parallax of the observer's offset from the Earth's centre and no atmospheric
//! refraction. Computed in `f64` throughout (Mitsuba 0.6 rounds the local sidereal time to
//! `f32`, a difference below 0.001°).

use std::f64::consts::{PI, TAU};

/// A calendar date and local clock time (Mitsuba's `DateTimeRecord`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DateTime {
    pub year: i32,
    /// 1–12.
    pub month: i32,
    /// 1–31.
    pub day: i32,
    pub hour: f64,
    pub minute: f64,
    pub second: f64,
}

/// An observer on the Earth (Mitsuba's `LocationRecord`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Location {
    /// Degrees, north positive.
    pub latitude_deg: f64,
    /// Degrees, east positive.
    pub longitude_deg: f64,
    /// Hours ahead of UTC (Tokyo: 9).
    pub timezone_h: f64,
}

/// The sun's direction in the observer's sky.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolarPosition {
    /// Angle from the zenith, radians.
    pub zenith_rad: f64,
    /// Angle from north towards east (clockwise seen from above), radians in `[0, 2π)`.
    pub azimuth_rad: f64,
}

/// Mean Earth radius over the astronomical unit (PSA's parallax term, both in km).
const EARTH_RADIUS_OVER_AU: f64 = 6371.01 / 149_597_890.0;

/// Days since JD 2451545.0 (2000-01-01 12:00 UT), and the UT hour of the day.
fn days_since_j2000(t: &DateTime, timezone_h: f64) -> (f64, f64) {
    let ut_hours = t.hour - timezone_h + (t.minute + t.second / 60.0) / 60.0;
    // Julian day number of the civil date (integer arithmetic truncating towards zero, as in
    // the paper).
    let (y, m, d) = (t.year as i64, t.month as i64, t.day as i64);
    let a = (m - 14) / 12;
    let jdn = (1461 * (y + 4800 + a)) / 4 + (367 * (m - 2 - 12 * a)) / 12
        - (3 * ((y + 4900 + a) / 100)) / 4
        + d
        - 32075;
    let jd = jdn as f64 - 0.5 + ut_hours / 24.0;
    (jd - 2_451_545.0, ut_hours)
}

/// Right ascension and declination of the sun (radians) `n` days after J2000.0.
pub fn equatorial(n: f64) -> (f64, f64) {
    let omega = 2.1429 - 0.001_039_459_4 * n;
    let mean_longitude = 4.895_063_0 + 0.017_202_791_698 * n;
    let mean_anomaly = 6.240_060_0 + 0.017_201_969_9 * n;
    let ecliptic_longitude = mean_longitude
        + 0.033_416_07 * mean_anomaly.sin()
        + 0.000_348_94 * (2.0 * mean_anomaly).sin()
        - 0.000_113_4
        - 0.000_020_3 * omega.sin();
    let obliquity = 0.409_092_8 - 6.214e-9 * n + 0.000_039_6 * omega.cos();
    let sin_l = ecliptic_longitude.sin();
    let ra = (obliquity.cos() * sin_l)
        .atan2(ecliptic_longitude.cos())
        .rem_euclid(TAU);
    let dec = (obliquity.sin() * sin_l).asin();
    (ra, dec)
}

/// The sun's zenith angle and azimuth at `time` seen from `place` (see the module doc).
pub fn solar_position(time: &DateTime, place: &Location) -> SolarPosition {
    let (n, ut_hours) = days_since_j2000(time, place.timezone_h);
    let (ra, dec) = equatorial(n);
    let gmst_hours = 6.697_424_324_2 + 0.065_709_828_3 * n + ut_hours;
    let lmst = (gmst_hours * 15.0 + place.longitude_deg).to_radians();
    let lat = place.latitude_deg.to_radians();
    let hour_angle = lmst - ra;
    let (sin_lat, cos_lat) = lat.sin_cos();
    let cos_h = hour_angle.cos();
    let zenith = (cos_lat * cos_h * dec.cos() + dec.sin() * sin_lat)
        .clamp(-1.0, 1.0)
        .acos();
    let azimuth = (-hour_angle.sin())
        .atan2(dec.tan() * cos_lat - sin_lat * cos_h)
        .rem_euclid(TAU);
    SolarPosition {
        zenith_rad: (zenith + EARTH_RADIUS_OVER_AU * zenith.sin()).min(PI),
        azimuth_rad: azimuth,
    }
}
