//! Transform composition against hand-computed matrices. Tolerance 1e-12: the inputs are exact
//! or short decimals and the arithmetic is f64, so only sin/cos rounding remains.

use crate::{first, load, scene};
use glam::{DMat4, DVec3, DVec4};
use plt_xml::ObjectKind;

fn transform(ops: &str) -> DMat4 {
    let tree = load(&scene(&format!(
        "<shape type=\"cube\"><transform name=\"toWorld\">\n{ops}\n</transform></shape>"
    )));
    first(&tree, ObjectKind::Shape)
        .props
        .transform("toWorld")
        .unwrap()
}

/// Compares against a matrix written row by row.
fn assert_rows(m: DMat4, rows: [[f64; 4]; 4]) {
    let expected = DMat4::from_cols_array_2d(&rows).transpose();
    assert!(
        m.abs_diff_eq(expected, 1e-12),
        "got (rows) {:?}\nexpected {rows:?}",
        m.transpose().to_cols_array_2d()
    );
}

#[test]
fn single_operations() {
    assert_rows(transform(""), DMat4::IDENTITY.to_cols_array_2d());
    assert_rows(
        transform("<translate x=\"1\" z=\"-3\"/>"),
        [
            [1., 0., 0., 1.],
            [0., 1., 0., 0.],
            [0., 0., 1., -3.],
            [0., 0., 0., 1.],
        ],
    );
    assert_rows(
        transform("<translate value=\"1 2 3\"/>"),
        [
            [1., 0., 0., 1.],
            [0., 1., 0., 2.],
            [0., 0., 1., 3.],
            [0., 0., 0., 1.],
        ],
    );
    assert_rows(
        transform("<scale value=\"2\"/>"),
        [
            [2., 0., 0., 0.],
            [0., 2., 0., 0.],
            [0., 0., 2., 0.],
            [0., 0., 0., 1.],
        ],
    );
    // Missing components of an x/y/z scale are 1.
    assert_rows(
        transform("<scale x=\"2\" z=\"-1\"/>"),
        [
            [2., 0., 0., 0.],
            [0., 1., 0., 0.],
            [0., 0., -1., 0.],
            [0., 0., 0., 1.],
        ],
    );
    // Row major: the last column is the translation.
    assert_rows(
        transform("<matrix value=\"1 2 3 4, 5 6 7 8, 9 10 11 12, 0 0 0 1\"/>"),
        [
            [1., 2., 3., 4.],
            [5., 6., 7., 8.],
            [9., 10., 11., 12.],
            [0., 0., 0., 1.],
        ],
    );
    assert_rows(
        transform("<matrix value=\"0 -1 0 1 0 0 0 0 1\"/>"),
        [
            [0., -1., 0., 0.],
            [1., 0., 0., 0.],
            [0., 0., 1., 0.],
            [0., 0., 0., 1.],
        ],
    );
}

#[test]
fn rotations_are_right_handed_in_degrees() {
    // 90° about z takes x to y.
    assert_rows(
        transform("<rotate z=\"1\" angle=\"90\"/>"),
        [
            [0., -1., 0., 0.],
            [1., 0., 0., 0.],
            [0., 0., 1., 0.],
            [0., 0., 0., 1.],
        ],
    );
    // 90° about x takes y to z; the axis need not be normalised.
    assert_rows(
        transform("<rotate x=\"5\" angle=\"90\"/>"),
        [
            [1., 0., 0., 0.],
            [0., 0., -1., 0.],
            [0., 1., 0., 0.],
            [0., 0., 0., 1.],
        ],
    );
    // 120° about (1,1,1) cycles x → y → z.
    assert_rows(
        transform("<rotate value=\"1, 1, 1\" angle=\"120\"/>"),
        [
            [0., 0., 1., 0.],
            [1., 0., 0., 0.],
            [0., 1., 0., 0.],
            [0., 0., 0., 1.],
        ],
    );
    // -180° about y (mitsuba-matpreview's envmap) negates x and z.
    assert_rows(
        transform("<rotate y=\"1\" angle=\"-180\"/>"),
        [
            [-1., 0., 0., 0.],
            [0., 1., 0., 0.],
            [0., 0., -1., 0.],
            [0., 0., 0., 1.],
        ],
    );
}

#[test]
fn operations_apply_in_the_order_written() {
    // translate, then scale: M = S · T, so the origin goes to 2 · (1, 0, 0).
    let m = transform("<translate x=\"1\"/>\n<scale value=\"2\"/>");
    assert_rows(
        m,
        [
            [2., 0., 0., 2.],
            [0., 2., 0., 0.],
            [0., 0., 2., 0.],
            [0., 0., 0., 1.],
        ],
    );
    // scale, then rotate 90° about z, then translate: x ↦ R(2x) + t.
    let m = transform("<scale value=\"2\"/>\n<rotate z=\"1\" angle=\"90\"/>\n<translate y=\"5\"/>");
    let p = m * DVec4::new(1.0, 0.0, 0.0, 1.0);
    assert!((p - DVec4::new(0.0, 7.0, 0.0, 1.0)).length() < 1e-12, "{p}");
}

#[test]
fn look_at_matches_mitsubas_frame() {
    // dir = +x, up = +z: left = up × dir = +y, newUp = dir × left = +z; columns left, up, dir, origin.
    assert_rows(
        transform("<lookat origin=\"1, 2, 3\" target=\"5, 2, 3\" up=\"0, 0, 1\"/>"),
        [
            [0., 0., 1., 1.],
            [1., 0., 0., 2.],
            [0., 1., 0., 3.],
            [0., 0., 0., 1.],
        ],
    );
    // The camera-case spelling; up need not be perpendicular (it is re-orthogonalised).
    let m = transform("<lookAt origin=\"0 0 0\" target=\"0 0 -2\" up=\"0 1 1\"/>");
    assert_rows(
        m,
        [
            [-1., 0., 0., 0.],
            [0., 1., 0., 0.],
            [0., 0., -1., 0.],
            [0., 0., 0., 1.],
        ],
    );
    // Followed by a translation: M = T · L.
    let m =
        transform("<lookat origin=\"0 0 0\" target=\"0 0 1\" up=\"0 1 0\"/>\n<translate x=\"1\"/>");
    assert!((m.w_axis.truncate() - DVec3::X).length() < 1e-12);
}
