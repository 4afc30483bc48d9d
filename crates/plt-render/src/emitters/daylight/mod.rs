//! What `sky`, `sun` and `sunsky` share: the sun's position from Mitsuba 0.6's parameters, the
//! sky model ([`hosek_wilkie`]), the solar spectrum ([`solar_spectrum`]) and the solar position
//! algorithm ([`solar_position`](mod@solar_position)).
//!
//! # The emitter frame (Mitsuba 0.6's `toSphere` / `fromSphere`, checked against its source)
//! `+y` is up; a direction at zenith angle θ and azimuth φ is `(sin φ sin θ, cos θ, −cos φ sin θ)`,
//! with φ measured from north towards east, so `+x` is east and `−z` north. (Mitsuba 0.6's
//! documentation says north is `+z`; its code, which plt follows, puts north at `−z`.) This
//! is also `envmap`'s latitude–longitude mapping: `u = φ / 2π`, `v = θ / π`.
//!
//! # Sun position parameters (as Mitsuba 0.6's `computeSunCoordinates`)
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `year`, `month`, `day` | integer | 2010, 7, 10 | date of the observation |
//! | `hour`, `minute`, `second` | float | 15, 0, 0 | local clock time |
//! | `latitude`, `longitude`, `timezone` | float | 35.6894, 139.6917, 9 | observer (degrees, north and east positive; hours ahead of UTC) — Tokyo |
//! | `sunDirection` | vector | — | world-space direction towards the sun, instead of the above |
//!
//! With `sunDirection`, giving `latitude`, `longitude`, `timezone` or `day` is an error (as in
//! Mitsuba 0.6); the other time fields are left unread, so the loader warns about them.

pub mod hosek_wilkie;
pub mod solar_position;
pub mod solar_spectrum;
#[cfg(test)]
mod tests;

use super::param_error;
use glam::{DMat3, DVec3};
use plt_xml::{Properties, Result};
use solar_position::{solar_position, DateTime, Location};
use std::f64::consts::{FRAC_PI_2, TAU};

/// Mitsuba 0.6's `SUN_APP_RADIUS` (0.5358°), which it uses as the sun's apparent *diameter*:
/// the disk's half-angle is 0.2679°.
pub const SUN_APPARENT_DIAMETER_DEG: f64 = 0.5358;

/// The sun's half-angle in radians (before `sunRadiusScale`).
pub fn sun_half_angle_rad() -> f64 {
    (0.5 * SUN_APPARENT_DIAMETER_DEG).to_radians()
}

/// The sun's direction in the emitter frame (Mitsuba's `SphericalCoordinates`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SunCoordinates {
    /// Angle from `+y`, radians.
    pub zenith_rad: f64,
    /// Angle from north (`−z`) towards east (`+x`), radians in `[0, 2π)`.
    pub azimuth_rad: f64,
}

impl SunCoordinates {
    /// The unit direction (module doc).
    pub fn direction(&self) -> DVec3 {
        let (st, ct) = self.zenith_rad.sin_cos();
        let (sp, cp) = self.azimuth_rad.sin_cos();
        DVec3::new(sp * st, ct, -cp * st)
    }

    /// The coordinates of a unit direction.
    pub fn from_direction(d: DVec3) -> SunCoordinates {
        SunCoordinates {
            zenith_rad: d.y.clamp(-1.0, 1.0).acos(),
            azimuth_rad: d.x.atan2(-d.z).rem_euclid(TAU),
        }
    }

    /// Elevation above the horizon, radians.
    pub fn elevation_rad(&self) -> f64 {
        FRAC_PI_2 - self.zenith_rad
    }

    /// These coordinates with the zenith angle multiplied by `stretch` (Mitsuba 0.6 moves the
    /// sun this way when `stretch` extends the sky below the horizon).
    pub fn stretched(&self, stretch: f64) -> SunCoordinates {
        SunCoordinates {
            zenith_rad: self.zenith_rad * stretch,
            ..*self
        }
    }
}

/// The sun's coordinates in the emitter frame from `sunDirection` (world space, brought into
/// the frame by `to_local`, the inverse of the emitter's `toWorld` rotation) or from the date,
/// time and place (module doc).
pub fn sun_coordinates(props: &Properties, to_local: DMat3) -> Result<SunCoordinates> {
    if let Some(d) = props.point_opt("sunDirection")? {
        for other in ["latitude", "longitude", "timezone", "day"] {
            if props.has(other) {
                return Err(param_error(
                    props,
                    other,
                    format!("give either sunDirection or the time and place ({other}), not both"),
                ));
            }
        }
        let local = (to_local * d).normalize_or_zero();
        if local == DVec3::ZERO || !local.is_finite() {
            return Err(param_error(
                props,
                "sunDirection",
                "sunDirection is zero or not finite",
            ));
        }
        return Ok(SunCoordinates::from_direction(local));
    }
    let place = Location {
        latitude_deg: props.float("latitude", 35.6894)?,
        longitude_deg: props.float("longitude", 139.6917)?,
        timezone_h: props.float("timezone", 9.0)?,
    };
    if !(place.latitude_deg.abs() <= 90.0) {
        return Err(param_error(
            props,
            "latitude",
            "latitude must be in [−90, 90] degrees",
        ));
    }
    if !(place.longitude_deg.is_finite() && place.timezone_h.is_finite()) {
        return Err(param_error(
            props,
            "longitude",
            "longitude and timezone must be finite",
        ));
    }
    let time = DateTime {
        year: int_in(props, "year", 2010, -4000, 10000)?,
        month: int_in(props, "month", 7, 1, 12)?,
        day: int_in(props, "day", 10, 1, 31)?,
        hour: props.float("hour", 15.0)?,
        minute: props.float("minute", 0.0)?,
        second: props.float("second", 0.0)?,
    };
    if !(time.hour.is_finite() && time.minute.is_finite() && time.second.is_finite()) {
        return Err(param_error(
            props,
            "hour",
            "hour, minute and second must be finite",
        ));
    }
    let p = solar_position(&time, &place);
    Ok(SunCoordinates {
        zenith_rad: p.zenith_rad,
        azimuth_rad: p.azimuth_rad,
    })
}

fn int_in(props: &Properties, name: &str, default: i64, lo: i64, hi: i64) -> Result<i32> {
    let v = props.int(name, default)?;
    if !(lo..=hi).contains(&v) {
        return Err(param_error(
            props,
            name,
            format!("{name} must be in [{lo}, {hi}], got {v}"),
        ));
    }
    Ok(v as i32)
}

/// A float parameter that must lie in `[lo, hi]`.
pub fn float_in(props: &Properties, name: &str, default: f64, lo: f64, hi: f64) -> Result<f64> {
    let v = props.float(name, default)?;
    if !(v >= lo && v <= hi) {
        return Err(param_error(
            props,
            name,
            format!("{name} must be in [{lo}, {hi}], got {v}"),
        ));
    }
    Ok(v)
}

/// `turbidity` (default 3, in [1, 10]).
pub fn turbidity(props: &Properties) -> Result<f64> {
    float_in(props, "turbidity", 3.0, 1.0, 10.0)
}

/// `stretch` (default 1, in [1, 2]).
pub fn stretch(props: &Properties) -> Result<f64> {
    float_in(props, "stretch", 1.0, 1.0, 2.0)
}

/// `resolution` (default 512: a 512 × 256 sampling table).
pub fn resolution(props: &Properties) -> Result<usize> {
    let r = props.int("resolution", 512)?;
    if !(4..=16384).contains(&r) {
        return Err(param_error(
            props,
            "resolution",
            format!("resolution must be in [4, 16384], got {r}"),
        ));
    }
    Ok(r as usize)
}

/// An error when the sun is below the horizon (the sky model has no night).
pub fn check_above_horizon(props: &Properties, sun: &SunCoordinates) -> Result<()> {
    if sun.elevation_rad() < 0.0 {
        let what = if props.has("sunDirection") {
            "sunDirection"
        } else {
            "hour"
        };
        return Err(param_error(
            props,
            what,
            format!(
                "the sun is below the horizon (elevation {:.2}°), which the sky model does not support",
                sun.elevation_rad().to_degrees()
            ),
        ));
    }
    Ok(())
}
