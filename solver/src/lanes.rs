//! Lanes: the pair arithmetic written once over a number type that is one
//! f64 ([`f64`] itself) or four of them in an AVX register ([`F64x4`]), so
//! that the kernel, the viscosity and the diffusion of a pair are one
//! function each, the scalar and the vector pair loop cannot drift, and
//! four pairs are evaluated by one instruction stream where the machine
//! has AVX (checked at run time: [`avx_available`]).
//!
//! Every operation is the IEEE one of each lane (add, sub, mul, div, sqrt,
//! ordered compares, select): no fused multiply-add, no reassociation, so
//! a lane has the bits of the scalar evaluation of the same expression.
//! What a branch did becomes a [`Lanes::select`] of both sides; the side
//! not taken is computed and thrown away (floating point does not trap).
//!
//! Written here rather than with a SIMD crate: the equations must read as
//! equations (`h * vr / (r2 + eta2 * h * h)`) in one generic function, which
//! needs operator overloading on both the scalar and the vector type;
//! `pulp`, the well-kept runtime-dispatch crate, has method calls only
//! (`simd.add_f64s(a, b)`), and `wide` picks its instructions at compile
//! time, not at run time.

use std::fmt::Debug;
use std::ops::{Add, BitAnd, Div, Mul, Sub};

/// Lanes of the vector types, at most.
pub const MAX_LANES: usize = 4;

/// A number type of `COUNT` f64 lanes with the IEEE operations lane by
/// lane.
pub trait Lanes:
    Copy
    + Debug
    + Default
    + Send
    + Sync
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
{
    /// Lanes.
    const COUNT: usize;
    /// [`Lanes::mask_bits`] of a mask true in every lane.
    const ALL: u32 = (1 << Self::COUNT) - 1;
    /// One truth value per lane.
    type Mask: Copy + Debug + Default + BitAnd<Output = Self::Mask>;
    /// Every lane `x`.
    fn splat(x: f64) -> Self;
    /// Lane l is `f(l)`.
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self;
    /// The lanes, then zeros up to [`MAX_LANES`].
    fn to_array(self) -> [f64; MAX_LANES];
    /// The square root of each lane (correctly rounded, as `f64::sqrt`).
    fn sqrt(self) -> Self;
    /// self < other, lane by lane (false with a NaN).
    fn lt(self, other: Self) -> Self::Mask;
    /// self >= other, lane by lane (false with a NaN).
    fn ge(self, other: Self) -> Self::Mask;
    /// self == other, lane by lane (false with a NaN).
    fn equals(self, other: Self) -> Self::Mask;
    /// `yes` where `mask` holds, `no` elsewhere.
    fn select(mask: Self::Mask, yes: Self, no: Self) -> Self;
    /// Lane l is `f(l)`.
    fn mask_from_fn(f: impl FnMut(usize) -> bool) -> Self::Mask;
    /// Bit l set where lane l of `mask` holds.
    fn mask_bits(mask: Self::Mask) -> u32;
}

impl Lanes for f64 {
    const COUNT: usize = 1;
    type Mask = bool;
    #[inline(always)]
    fn splat(x: f64) -> f64 {
        x
    }
    #[inline(always)]
    fn from_fn(mut f: impl FnMut(usize) -> f64) -> f64 {
        f(0)
    }
    #[inline(always)]
    fn to_array(self) -> [f64; MAX_LANES] {
        [self, 0.0, 0.0, 0.0]
    }
    #[inline(always)]
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn lt(self, other: f64) -> bool {
        self < other
    }
    #[inline(always)]
    fn ge(self, other: f64) -> bool {
        self >= other
    }
    #[inline(always)]
    fn equals(self, other: f64) -> bool {
        self == other
    }
    #[inline(always)]
    fn select(mask: bool, yes: f64, no: f64) -> f64 {
        if mask { yes } else { no }
    }
    #[inline(always)]
    fn mask_from_fn(mut f: impl FnMut(usize) -> bool) -> bool {
        f(0)
    }
    #[inline(always)]
    fn mask_bits(mask: bool) -> u32 {
        u32::from(mask)
    }
}

/// True when this machine runs the AVX lanes ([`F64x4`]); the result is
/// cached by the standard library after the first call.
#[inline]
pub fn avx_available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

// Crate-private: safe code outside the pair loop's AVX function must not
// be able to run AVX instructions on a machine without them.
#[cfg(target_arch = "x86_64")]
pub(crate) use avx::F64x4;

#[cfg(target_arch = "x86_64")]
mod avx {
    //! Four f64 lanes in an AVX register.
    //!
    //! SAFETY (for every `unsafe` block here): the AVX intrinsics need the
    //! CPU feature, and these types are only ever used by functions with
    //! `#[target_feature(enable = "avx")]` that the pair loop calls after
    //! [`super::avx_available`] returned true. Every method is
    //! `#[inline(always)]`, so it is compiled into those functions, with
    //! their feature.
    use super::{Lanes, MAX_LANES};
    use std::arch::x86_64::*;
    use std::fmt;
    use std::ops::{Add, BitAnd, Div, Mul, Sub};

    /// Four f64 lanes.
    #[derive(Clone, Copy)]
    pub struct F64x4(__m256d);

    /// Four truth values (all bits set where true).
    #[derive(Clone, Copy)]
    pub struct M64x4(__m256d);

    impl fmt::Debug for F64x4 {
        fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            write!(f, "F64x4{:?}", self.to_array())
        }
    }

    impl fmt::Debug for M64x4 {
        fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            write!(f, "M64x4({:04b})", F64x4::mask_bits(*self))
        }
    }

    impl Default for F64x4 {
        #[inline(always)]
        fn default() -> Self {
            F64x4::splat(0.0)
        }
    }

    impl Default for M64x4 {
        #[inline(always)]
        fn default() -> Self {
            // SAFETY: see the module doc.
            M64x4(unsafe { _mm256_setzero_pd() })
        }
    }

    /// The binary operators, each the one intrinsic of its operation.
    macro_rules! binary {
        ($trait:ident, $method:ident, $intrinsic:ident) => {
            impl $trait for F64x4 {
                type Output = F64x4;
                #[inline(always)]
                fn $method(self, other: F64x4) -> F64x4 {
                    // SAFETY: see the module doc.
                    F64x4(unsafe { $intrinsic(self.0, other.0) })
                }
            }
        };
    }
    binary!(Add, add, _mm256_add_pd);
    binary!(Sub, sub, _mm256_sub_pd);
    binary!(Mul, mul, _mm256_mul_pd);
    binary!(Div, div, _mm256_div_pd);

    impl BitAnd for M64x4 {
        type Output = M64x4;
        #[inline(always)]
        fn bitand(self, other: M64x4) -> M64x4 {
            // SAFETY: see the module doc.
            M64x4(unsafe { _mm256_and_pd(self.0, other.0) })
        }
    }

    impl Lanes for F64x4 {
        const COUNT: usize = 4;
        type Mask = M64x4;
        #[inline(always)]
        fn splat(x: f64) -> F64x4 {
            // SAFETY: see the module doc.
            F64x4(unsafe { _mm256_set1_pd(x) })
        }
        #[inline(always)]
        fn from_fn(mut f: impl FnMut(usize) -> f64) -> F64x4 {
            let (a, b, c, d) = (f(0), f(1), f(2), f(3));
            // SAFETY: see the module doc.
            F64x4(unsafe { _mm256_setr_pd(a, b, c, d) })
        }
        #[inline(always)]
        fn to_array(self) -> [f64; MAX_LANES] {
            // SAFETY: see the module doc; the store writes 32 bytes into a
            // 32-byte array (unaligned store).
            let mut out = [0.0; 4];
            unsafe { _mm256_storeu_pd(out.as_mut_ptr(), self.0) };
            out
        }
        #[inline(always)]
        fn sqrt(self) -> F64x4 {
            // SAFETY: see the module doc.
            F64x4(unsafe { _mm256_sqrt_pd(self.0) })
        }
        #[inline(always)]
        fn lt(self, other: F64x4) -> M64x4 {
            // SAFETY: see the module doc.
            M64x4(unsafe { _mm256_cmp_pd::<_CMP_LT_OQ>(self.0, other.0) })
        }
        #[inline(always)]
        fn ge(self, other: F64x4) -> M64x4 {
            // SAFETY: see the module doc.
            M64x4(unsafe { _mm256_cmp_pd::<_CMP_GE_OQ>(self.0, other.0) })
        }
        #[inline(always)]
        fn equals(self, other: F64x4) -> M64x4 {
            // SAFETY: see the module doc.
            M64x4(unsafe { _mm256_cmp_pd::<_CMP_EQ_OQ>(self.0, other.0) })
        }
        #[inline(always)]
        fn select(mask: M64x4, yes: F64x4, no: F64x4) -> F64x4 {
            // SAFETY: see the module doc.
            F64x4(unsafe { _mm256_blendv_pd(no.0, yes.0, mask.0) })
        }
        #[inline(always)]
        fn mask_from_fn(mut f: impl FnMut(usize) -> bool) -> M64x4 {
            let mut bits = |l: usize| if f(l) { f64::from_bits(u64::MAX) } else { 0.0 };
            let (a, b, c, d) = (bits(0), bits(1), bits(2), bits(3));
            // SAFETY: see the module doc.
            M64x4(unsafe { _mm256_setr_pd(a, b, c, d) })
        }
        #[inline(always)]
        fn mask_bits(mask: M64x4) -> u32 {
            // SAFETY: see the module doc.
            unsafe { _mm256_movemask_pd(mask.0) as u32 }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Sample values that exercise rounding: thirds, square roots, signs,
    /// a zero and a negative zero.
    const VALUES: [f64; 8] = [
        1.0 / 3.0,
        -2.0f64 / 7.0,
        1e-300,
        0.0,
        -0.0,
        12.5,
        1.0e8 + 0.1,
        -3.3,
    ];

    /// Every operation of the trait, over any lanes.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    fn operations<L: Lanes>(x: L, y: L) -> [L; 7] {
        [
            x + y,
            x - y,
            x * y,
            x / y,
            (x * x).sqrt(),
            L::select(x.lt(y), x, y),
            L::select(x.ge(y) & x.equals(x), x, y),
        ]
    }

    /// Each AVX lane has the bits of the scalar operation on its inputs.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx_lanes_are_the_scalar_bits() {
        if !avx_available() {
            return;
        }
        #[target_feature(enable = "avx")]
        fn check(a: [f64; 4], b: [f64; 4]) {
            let (x, y) = (F64x4::from_fn(|l| a[l]), F64x4::from_fn(|l| b[l]));
            let lanes = operations(x, y);
            for l in 0..4 {
                let scalar = operations(a[l], b[l]);
                for (got, want) in lanes.iter().zip(scalar) {
                    let got = got.to_array()[l];
                    assert_eq!(got.to_bits(), want.to_bits(), "{} {}", a[l], b[l]);
                }
            }
            let mask = F64x4::mask_from_fn(|l| a[l] < b[l]);
            let want = (0..4).map(|l| u32::from(a[l] < b[l]) << l).sum::<u32>();
            assert_eq!(F64x4::mask_bits(mask), want);
        }
        for shift in 0..VALUES.len() {
            let a = std::array::from_fn(|l| VALUES[(l + shift) % 8]);
            let b = std::array::from_fn(|l| VALUES[(l + 3 * shift + 1) % 8]);
            // SAFETY: AVX was detected above.
            unsafe { check(a, b) };
        }
    }

    /// The scalar lanes are the f64 operations themselves.
    #[test]
    fn scalar_lanes_are_f64() {
        let (x, y) = (VALUES[0], VALUES[1]);
        assert_eq!(<f64 as Lanes>::select(x.lt(y), x, y), y);
        assert_eq!(<f64 as Lanes>::mask_bits(x.ge(y)), 1);
        assert_eq!(<f64 as Lanes>::from_fn(|l| VALUES[l + 5]), 12.5);
        assert_eq!(Lanes::sqrt(4.0f64), 2.0);
    }
}
