//! [`SampledSpectrum`]: spectral values at the `N` wavelengths of one [`crate::SampledWavelengths`].

use std::ops::{
    Add, AddAssign, Div, DivAssign, Index, IndexMut, Mul, MulAssign, Neg, Sub, SubAssign,
};

/// Values of a spectral quantity at `N` sampled wavelengths (element `i` belongs to
/// `wavelengths.lambda(i)`). Plain `f32` arithmetic, element-wise.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampledSpectrum<const N: usize>(pub [f32; N]);

impl<const N: usize> Default for SampledSpectrum<N> {
    fn default() -> Self {
        Self::zero()
    }
}

impl<const N: usize> SampledSpectrum<N> {
    /// All zeros.
    #[inline]
    pub const fn zero() -> Self {
        Self([0.0; N])
    }
    /// All elements `v`.
    #[inline]
    pub const fn splat(v: f32) -> Self {
        Self([v; N])
    }
    /// From an array.
    #[inline]
    pub const fn new(v: [f32; N]) -> Self {
        Self(v)
    }
    /// Largest element (`-inf` for `N = 0`).
    #[inline]
    pub fn max_component(&self) -> f32 {
        self.0.iter().copied().fold(f32::NEG_INFINITY, f32::max)
    }
    /// Smallest element (`+inf` for `N = 0`).
    #[inline]
    pub fn min_component(&self) -> f32 {
        self.0.iter().copied().fold(f32::INFINITY, f32::min)
    }
    /// Arithmetic mean of the elements.
    #[inline]
    pub fn average(&self) -> f32 {
        self.0.iter().sum::<f32>() / N as f32
    }
    /// True when every element is exactly zero.
    #[inline]
    pub fn is_black(&self) -> bool {
        self.0.iter().all(|&v| v == 0.0)
    }
    /// True when no element is NaN or infinite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.0.iter().all(|v| v.is_finite())
    }
    /// Applies `f` to each element.
    #[inline]
    pub fn map(self, f: impl Fn(f32) -> f32) -> Self {
        Self(self.0.map(f))
    }
    /// Element-wise `exp`.
    #[inline]
    pub fn exp(self) -> Self {
        self.map(f32::exp)
    }
    /// Element-wise `sqrt` (of the value clamped to ≥ 0).
    #[inline]
    pub fn sqrt(self) -> Self {
        self.map(|v| v.max(0.0).sqrt())
    }
    /// Element-wise clamp to `[lo, hi]`.
    #[inline]
    pub fn clamp(self, lo: f32, hi: f32) -> Self {
        self.map(|v| v.clamp(lo, hi))
    }
    /// Element-wise division that gives 0 where the divisor is 0 (pbrt's `SafeDiv`).
    #[inline]
    pub fn safe_div(self, d: Self) -> Self {
        let mut r = self;
        for i in 0..N {
            r.0[i] = if d.0[i] != 0.0 {
                self.0[i] / d.0[i]
            } else {
                0.0
            };
        }
        r
    }
}

impl<const N: usize> Index<usize> for SampledSpectrum<N> {
    type Output = f32;
    #[inline]
    fn index(&self, i: usize) -> &f32 {
        &self.0[i]
    }
}

impl<const N: usize> IndexMut<usize> for SampledSpectrum<N> {
    #[inline]
    fn index_mut(&mut self, i: usize) -> &mut f32 {
        &mut self.0[i]
    }
}

impl<const N: usize> Neg for SampledSpectrum<N> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        self.map(|v| -v)
    }
}

macro_rules! binop {
    ($tr:ident, $f:ident, $tra:ident, $fa:ident, $opa:tt) => {
        impl<const N: usize> $tra for SampledSpectrum<N> {
            #[inline]
            fn $fa(&mut self, rhs: Self) {
                for (v, r) in self.0.iter_mut().zip(rhs.0) {
                    *v $opa r;
                }
            }
        }
        impl<const N: usize> $tra<f32> for SampledSpectrum<N> {
            #[inline]
            fn $fa(&mut self, rhs: f32) {
                for v in &mut self.0 {
                    *v $opa rhs;
                }
            }
        }
        impl<const N: usize> $tr for SampledSpectrum<N> {
            type Output = Self;
            #[inline]
            fn $f(mut self, rhs: Self) -> Self {
                self $opa rhs;
                self
            }
        }
        impl<const N: usize> $tr<f32> for SampledSpectrum<N> {
            type Output = Self;
            #[inline]
            fn $f(mut self, rhs: f32) -> Self {
                self $opa rhs;
                self
            }
        }
    };
}

binop!(Add, add, AddAssign, add_assign, +=);
binop!(Sub, sub, SubAssign, sub_assign, -=);
binop!(Mul, mul, MulAssign, mul_assign, *=);
binop!(Div, div, DivAssign, div_assign, /=);

impl<const N: usize> Mul<SampledSpectrum<N>> for f32 {
    type Output = SampledSpectrum<N>;
    #[inline]
    fn mul(self, rhs: SampledSpectrum<N>) -> SampledSpectrum<N> {
        rhs * self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arithmetic_is_elementwise() {
        let a = SampledSpectrum([1.0, 2.0, 3.0, 4.0]);
        let b = SampledSpectrum([2.0, 2.0, 0.5, -1.0]);
        assert_eq!((a + b).0, [3.0, 4.0, 3.5, 3.0]);
        assert_eq!((a - b).0, [-1.0, 0.0, 2.5, 5.0]);
        assert_eq!((a * b).0, [2.0, 4.0, 1.5, -4.0]);
        assert_eq!((a / b).0, [0.5, 1.0, 6.0, -4.0]);
        assert_eq!((a * 2.0).0, (2.0 * a).0);
        let mut c = a;
        c += b;
        c *= 2.0;
        assert_eq!(c.0, [6.0, 8.0, 7.0, 6.0]);
        assert_eq!(a.max_component(), 4.0);
        assert_eq!(a.average(), 2.5);
        assert!(SampledSpectrum::<4>::zero().is_black());
        assert!(!a.is_black());
        assert!(!(a / SampledSpectrum::zero()).is_finite());
        assert_eq!(
            a.safe_div(SampledSpectrum([0.0, 1.0, 0.0, 2.0])).0,
            [0.0, 2.0, 0.0, 2.0]
        );
        assert_eq!(a[2], 3.0);
    }
}
