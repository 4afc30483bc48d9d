//! Which instruction set the ray queries run on, chosen once at run time.
//!
//! The queries (traversal, node and triangle tests) are compiled twice: for the x86-64 baseline
//! (SSE2) and for AVX2 with BMI1/2, LZCNT and POPCNT. The second form is the same floating-point
//! operations in the same order (no FMA: a fused multiply-add rounds once where the baseline
//! rounds twice), so both give the same hits bit for bit; it needs fewer instructions: three-
//! operand forms instead of register copies, one `popcnt`/`lzcnt` instead of bit tricks, and the
//! node test on all eight children at once ([`crate::node`]). On the Cornell box (path, 8 spp)
//! the queries' own instructions (traversal, tests, ray set-up, hit records) fell from 73.6 M
//! to 57.0 M (−23 %); on the 1 M-triangle traversal bench closest-hit rays got 12–18 % and
//! shadow rays 10–30 % faster.

/// [`has_avx2`]'s answer: 0 before the first query, then 1 (no) or 2 (yes).
#[cfg(target_arch = "x86_64")]
static AVX2: std::sync::atomic::AtomicU8 = std::sync::atomic::AtomicU8::new(0);

/// Whether this CPU runs the AVX2 form of the queries: one load and compare per query (asking
/// `std` for the five features each time was 20 instructions).
#[inline(always)]
pub(crate) fn has_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        match AVX2.load(std::sync::atomic::Ordering::Relaxed) {
            2 => true,
            1 => false,
            _ => detect_avx2(),
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

#[cfg(target_arch = "x86_64")]
#[cold]
#[inline(never)]
fn detect_avx2() -> bool {
    use std::arch::is_x86_feature_detected as has;
    let yes = has!("avx2") && has!("bmi1") && has!("bmi2") && has!("lzcnt") && has!("popcnt");
    AVX2.store(1 + yes as u8, std::sync::atomic::Ordering::Relaxed);
    yes
}

/// Defines method `$name` as `$body` compiled twice, `$base` for the baseline and `$avx2` with
/// the AVX2 features, and dispatching on [`has_avx2`]. In `$body`, the constant `$wide` is
/// whether it runs in the AVX2 form (for code that is written for it, such as the 8-wide node
/// test); closures in `$body` must be `#[inline(always)]`, or they stay baseline code.
macro_rules! twice {
    (
        $(#[$meta:meta])*
        $vis:vis fn $name:ident / $base:ident / $avx2:ident <const $wide:ident>
        (&$self:ident $(, $arg:ident: $ty:ty)* $(,)?) -> $ret:ty $body:block
    ) => {
        $(#[$meta])*
        #[inline]
        $vis fn $name(&$self $(, $arg: $ty)*) -> $ret {
            #[cfg(target_arch = "x86_64")]
            if crate::isa::has_avx2() {
                // SAFETY: the CPU has the features `$avx2` is compiled for.
                return unsafe { $self.$avx2($($arg),*) };
            }
            $self.$base($($arg),*)
        }

        // Not inlined into the dispatch above, which would then save and restore the
        // registers of the whole query before choosing either form.
        #[inline(never)]
        pub(crate) fn $base(&$self $(, $arg: $ty)*) -> $ret {
            const $wide: bool = false;
            $body
        }

        /// SAFETY: only on a CPU with AVX2, BMI1, BMI2, LZCNT and POPCNT.
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx,avx2,bmi1,bmi2,lzcnt,popcnt")]
        pub(crate) unsafe fn $avx2(&$self $(, $arg: $ty)*) -> $ret {
            const $wide: bool = true;
            $body
        }

        /// Elsewhere the baseline form (so that code naming it compiles everywhere).
        #[cfg(not(target_arch = "x86_64"))]
        #[inline(always)]
        pub(crate) unsafe fn $avx2(&$self $(, $arg: $ty)*) -> $ret {
            $self.$base($($arg),*)
        }
    };
}
pub(crate) use twice;
