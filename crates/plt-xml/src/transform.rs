//! `<transform name="toWorld">` and its operations, composed like Mitsuba 0.6's `SceneHandler`:
//! each operation multiplies on the left (`M = op * M`), so they apply in the order written.
//!
//! | op | attributes | meaning |
//! |---|---|---|
//! | `translate` | `x`, `y`, `z` (default 0) or `value="x y z"` | translation |
//! | `rotate` | axis `x`, `y`, `z` (default 0) or `value`, `angle` in degrees | right-handed rotation about the axis |
//! | `scale` | `value` (1 or 3 numbers) or `x`, `y`, `z` (default 1) | scaling |
//! | `matrix` | `value`: 16 numbers, row major (9: a 3×3 linear part) | general matrix |
//! | `lookat`, `lookAt` | `origin`, `target`, optional `up` | camera-to-world frame |
//!
//! ```xml
//! <transform name="toWorld">
//!     <scale value="2"/>
//!     <rotate y="1" angle="90"/>
//!     <lookat origin="0, 1, 5" target="0, 1, 0" up="0, 1, 0"/>
//! </transform>
//! ```

use crate::expand::{check_attrs, required};
use crate::raw::Element;
use crate::values::{parse_finite, parse_list, parse_xyz, tokens};
use crate::{Error, Result};
use glam::{DMat3, DMat4, DVec3};

/// The matrix of a `<transform>` element.
pub(crate) fn parse_transform(el: &Element) -> Result<DMat4> {
    check_attrs(el, &["name"])?;
    let mut m = DMat4::IDENTITY;
    for op in &el.children {
        let what = format!(
            "<{}> in transform \"{}\"",
            op.tag,
            el.attr("name").unwrap_or("")
        );
        if !op.children.is_empty() {
            return Err(Error::at(
                &op.children[0].location,
                format!("{what} takes no child elements"),
            ));
        }
        let t = match op.tag.as_str() {
            "translate" => {
                check_attrs(op, &["x", "y", "z", "value"])?;
                DMat4::from_translation(parse_xyz(op, Some(0.0))?)
            }
            "rotate" => {
                check_attrs(op, &["x", "y", "z", "value", "angle"])?;
                let angle = parse_finite(required(op, "angle")?, &what, &op.location)?;
                let mut axis_el = op.clone();
                axis_el.attrs.retain(|(k, _)| k != "angle");
                let axis = parse_xyz(&axis_el, Some(0.0))?;
                if axis.length_squared() <= 0.0 || !axis.is_finite() {
                    return Err(Error::at(
                        &op.location,
                        format!("{what}: the rotation axis must be a non-zero vector"),
                    ));
                }
                DMat4::from_axis_angle(axis.normalize(), angle.to_radians())
            }
            "scale" => {
                check_attrs(op, &["x", "y", "z", "value"])?;
                let has_xyz = ["x", "y", "z"].iter().any(|a| op.attr(a).is_some());
                let s = match (op.attr("value"), has_xyz) {
                    (Some(_), true) => {
                        return Err(Error::at(
                            &op.location,
                            format!("{what}: give either value or x/y/z, not both"),
                        ))
                    }
                    (None, false) => {
                        return Err(Error::at(
                            &op.location,
                            format!("{what}: give value or x/y/z"),
                        ))
                    }
                    (Some(v), false) if tokens(v).len() == 1 => {
                        DVec3::splat(parse_finite(v, &what, &op.location)?)
                    }
                    _ => parse_xyz(op, Some(1.0))?,
                };
                DMat4::from_scale(s)
            }
            "matrix" => {
                check_attrs(op, &["value"])?;
                let text = required(op, "value")?;
                let n = tokens(text).len();
                if n == 9 {
                    let v = parse_list(text, 9, &what, &op.location)?;
                    DMat4::from_mat3(DMat3::from_cols_slice(&v).transpose())
                } else {
                    let v = parse_list(text, 16, &what, &op.location)?;
                    DMat4::from_cols_slice(&v).transpose()
                }
            }
            "lookat" | "lookAt" => {
                check_attrs(op, &["origin", "target", "up"])?;
                let vec = |attr: &str| -> Result<DVec3> {
                    let v = parse_list(
                        required(op, attr)?,
                        3,
                        &format!("{what} attribute \"{attr}\""),
                        &op.location,
                    )?;
                    Ok(DVec3::new(v[0], v[1], v[2]))
                };
                let origin = vec("origin")?;
                let target = vec("target")?;
                // An absent or empty `up` lets Mitsuba pick one.
                let up = match op.attr("up") {
                    Some(u) if !tokens(u).is_empty() => vec("up")?,
                    _ => DVec3::ZERO,
                };
                look_at(origin, target, up)
                    .map_err(|m| Error::at(&op.location, format!("{what}: {m}")))?
            }
            "animation" => {
                return Err(Error::at(
                    &op.location,
                    "animated transforms are not supported",
                ))
            }
            other => {
                return Err(Error::at(
                    &op.location,
                    format!(
                        "unknown transform operation <{other}> (expected translate, rotate, \
                         scale, matrix or lookat)"
                    ),
                ))
            }
        };
        if !t.is_finite() {
            return Err(Error::at(
                &op.location,
                format!("{what}: the matrix is not finite"),
            ));
        }
        m = t * m;
    }
    Ok(m)
}

/// Mitsuba's `Transform::lookAt`: columns left = normalize(up × dir), newUp = dir × left, dir,
/// origin, with dir = normalize(target − origin). Without `up` (zero), Mitsuba's
/// `coordinateSystem(dir)` picks one.
pub(crate) fn look_at(origin: DVec3, target: DVec3, up: DVec3) -> Result<DMat4, String> {
    let d = target - origin;
    if d.length_squared() <= 0.0 || !d.is_finite() {
        return Err("origin and target must differ".into());
    }
    let dir = d.normalize();
    let up = if up.length_squared() == 0.0 {
        coordinate_system(dir)
    } else {
        up
    };
    let left = up.cross(dir);
    if left.length_squared() <= 1e-20 * up.length_squared() || !left.is_finite() {
        return Err("up is parallel to the viewing direction".into());
    }
    let left = left.normalize();
    let new_up = dir.cross(left);
    Ok(DMat4::from_cols(
        left.extend(0.0),
        new_up.extend(0.0),
        dir.extend(0.0),
        origin.extend(1.0),
    ))
}

/// Mitsuba 0.6's `coordinateSystem(a, b, c)`: returns `b`, a unit vector perpendicular to `a`.
fn coordinate_system(a: DVec3) -> DVec3 {
    let c = if a.x.abs() > a.y.abs() {
        DVec3::new(a.z, 0.0, -a.x) / (a.x * a.x + a.z * a.z).sqrt()
    } else {
        DVec3::new(0.0, a.z, -a.y) / (a.y * a.y + a.z * a.z).sqrt()
    };
    c.cross(a)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coordinate_system_is_orthonormal() {
        for a in [
            DVec3::X,
            DVec3::Y,
            DVec3::Z,
            DVec3::new(1.0, -2.0, 0.5).normalize(),
        ] {
            let b = coordinate_system(a);
            assert!(
                (b.length() - 1.0).abs() < 1e-12 && b.dot(a).abs() < 1e-12,
                "{a} {b}"
            );
        }
    }

    #[test]
    fn degenerate_look_at_is_an_error() {
        assert!(look_at(DVec3::ONE, DVec3::ONE, DVec3::Y).is_err());
        assert!(look_at(DVec3::ZERO, DVec3::Y, DVec3::Y).is_err());
        // No up: still a proper rotation with the third column along the view direction.
        let m = look_at(DVec3::ZERO, DVec3::new(0.0, 0.0, 2.0), DVec3::ZERO).unwrap();
        assert!((m.z_axis.truncate() - DVec3::Z).length() < 1e-12);
        assert!((DMat3::from_mat4(m).determinant() - 1.0).abs() < 1e-12);
    }
}
