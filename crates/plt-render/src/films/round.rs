//! `x.ceil() as i32` and `x.floor() as i32` without the rounding call: x86-64's baseline (SSE2)
//! has no rounding instruction, so `f32::ceil` and `f32::floor` are calls into the compiler's
//! libm (~20 instructions each), and every splat needs one of each per axis for its filter
//! footprint. Truncating to an integer and correcting by one where the truncation went the
//! wrong way gives the same integer for every `f32`, NaN included (0, as `as i32` gives it).

/// `x.ceil() as i32`, exactly (saturating as `as` does).
#[inline(always)]
pub fn ceil_i32(x: f32) -> i32 {
    let i = x as i32;
    if (i as f32) < x && i < i32::MAX {
        i + 1
    } else {
        i
    }
}

/// `x.floor() as i32`, exactly (saturating as `as` does).
#[inline(always)]
pub fn floor_i32(x: f32) -> i32 {
    let i = x as i32;
    if x < (i as f32) && i > i32::MIN {
        i - 1
    } else {
        i
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(x: f32) {
        assert_eq!(
            ceil_i32(x),
            x.ceil() as i32,
            "ceil {x:e} ({:#x})",
            x.to_bits()
        );
        assert_eq!(
            floor_i32(x),
            x.floor() as i32,
            "floor {x:e} ({:#x})",
            x.to_bits()
        );
    }

    /// Equal to the library rounding on every integer and half-integer near zero, on the f32
    /// neighbours of integers, at the ends of the i32 range, on ±0, subnormals, ±∞, NaN, and on
    /// a million random bit patterns.
    #[test]
    fn equal_to_the_library_rounding() {
        for k in -4096..=4096 {
            let x = k as f32 * 0.5;
            for y in [x, x.next_up(), x.next_down()] {
                check(y);
            }
        }
        for x in [
            0.0,
            -0.0,
            f32::MIN_POSITIVE,
            -f32::MIN_POSITIVE,
            1e-45,
            -1e-45,
            0.999_999_94,
            -0.999_999_94,
            8_388_607.5,
            -8_388_607.5,
            16_777_216.0,
            2_147_483_520.0,
            2_147_483_648.0,
            -2_147_483_648.0,
            -2_147_483_904.0,
            3e9,
            -3e9,
            f32::MAX,
            f32::MIN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
        ] {
            check(x);
            check(x.next_up());
            check(x.next_down());
        }
        let mut s = 0x2545_f491_4f6c_dd1du64;
        for _ in 0..1_000_000 {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            check(f32::from_bits(s as u32));
            check((s >> 40) as f32 / 65536.0 - 128.0);
        }
    }
}
