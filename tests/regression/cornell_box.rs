//! The bundled Cornell box beyond its reference image (that test is in [`super::scenes`]).

use plt_regression::{load, render};

#[test]
fn cornell_box_left_wall_is_red_and_right_wall_green() {
    // Guards the camera convention independently of the reference: Mitsuba's lookAt frame puts the
    // red wall (reflectance 0.63, 0.065, 0.05) on the image's left.
    let scene = load("cornell-box/cornell-box.xml", &[("res", "64")], None).unwrap();
    let image = render(&scene, 16, 3).unwrap();
    let avg = |x0: usize, x1: usize| {
        let mut acc = [0.0f64; 3];
        let mut n = 0.0;
        for y in 24..40 {
            for x in x0..x1 {
                let i = (y * image.width + x) * image.channels;
                for (a, v) in acc.iter_mut().zip(&image.data[i..i + 3]) {
                    *a += *v as f64;
                }
                n += 1.0;
            }
        }
        acc.map(|v| v / n)
    };
    let left = avg(2, 8);
    let right = avg(56, 62);
    assert!(left[0] > 2.0 * left[1], "left wall not red: {left:?}");
    assert!(right[1] > 1.5 * right[0], "right wall not green: {right:?}");
}
