//! Hot loops compiled for AVX2 when the CPU has it, with the same bits as
//! the portable build.
//!
//! The networks' inner loops are element-wise (`out += a * w` and
//! `z = beta * z + w`) over `hidden` or `atoms` numbers; compiled for AVX2
//! they process four `f64` per instruction instead of two. Rust never fuses
//! a multiply and an add and never reorders a floating-point sum, so the
//! wider build performs the same operations in the same order: results are
//! byte-identical on every x86-64 CPU, with or without AVX2 (property tests
//! compare each AVX2 copy with its portable body bit for bit).

/// `avx2_dispatch!(fn name / name_portable(a: A, b: B) { body })` defines
/// `name_portable`, the function with that body, and `name`, which runs it
/// compiled for AVX2 if this CPU has it (detected once and cached by the
/// standard library) and the portable copy otherwise. Attributes (docs,
/// lints) go on both.
macro_rules! avx2_dispatch {
    ($(#[$m:meta])* $vis:vis fn $name:ident / $portable:ident($($arg:ident: $ty:ty),* $(,)?) $body:block) => {
        $(#[$m])*
        #[inline(always)]
        $vis fn $portable($($arg: $ty),*) $body

        $(#[$m])*
        #[inline]
        $vis fn $name($($arg: $ty),*) {
            #[cfg(target_arch = "x86_64")]
            if std::arch::is_x86_feature_detected!("avx2") {
                $(#[$m])*
                #[target_feature(enable = "avx2")]
                unsafe fn wide($($arg: $ty),*) {
                    $portable($($arg),*)
                }
                // SAFETY: the CPU has AVX2 (checked just above).
                unsafe { wide($($arg),*) };
                return;
            }
            $portable($($arg),*)
        }
    };
}
pub(crate) use avx2_dispatch;
