//! A method compiled twice, for the baseline and for AVX, the AVX copy run where the CPU
//! has it: for the model's right-hand side with friction, called out of line from the
//! integrator's stages, so that it has the instruction set of the integrator's own AVX
//! copy (docs/decisions.md, "Friction"). The `unsafe` of calling target-feature code
//! is kept here, out of the model, as `crate::pair` keeps its intrinsics'.

/// `fn $name(&self, args) -> $ret` calling the `#[inline(always)]` expression `$body`
/// (over `self` and the arguments) in its AVX copy `$avx` where the CPU has AVX.
macro_rules! avx_method {
    ($(#[$attr:meta])* $vis:vis fn $name:ident, $avx:ident (&$self:ident, $($arg:ident: $ty:ty),*) -> $ret:ty $body:block) => {
        $(#[$attr])*
        #[inline(never)]
        $vis fn $name(&$self, $($arg: $ty),*) -> $ret {
            #[cfg(target_arch = "x86_64")]
            if std::arch::is_x86_feature_detected!("avx") {
                // SAFETY: the CPU supports AVX, checked just above.
                return unsafe { $self.$avx($($arg),*) };
            }
            $body
        }

        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx")]
        #[inline(never)]
        fn $avx(&$self, $($arg: $ty),*) -> $ret $body
    };
}

pub(crate) use avx_method;
