//! The rule that turns every source number type into the one byte per voxel VFleet keeps
//! (semantics §3.2), shared by all loaders.
//!
//! | source | byte |
//! |---|---|
//! | float32 / float64 | `trunc(255·(clamp(v,min,max) − min)/(max − min))`, evaluated in the source float type (exactly the original) |
//! | uint8 | copied (range ignored, as the original) |
//! | uint16 | `v >> 8` (range ignored, as the original) |
//! | int8, int16, int32, uint32 (and the HDF5-only int64/uint64) | `trunc(255·(clamp(v,min,max) − min)/(max − min))` in `f64` |
//!
//! For the integer types this is a deliberate deviation from the original (quirks C-17,
//! C-18, C-19 fixed): int8 is rescaled instead of bit-copied, int32/uint32 are rescaled
//! instead of being broken or taking the high byte, and a range computed from the data uses
//! the type's own signedness. For int16 with a correct range the result equals the
//! original's integer arithmetic: with integer `v`, `min`, `max` below 2⁴¹ the `f64`
//! quotient is never rounded across an integer, so `trunc` gives the exact integer
//! quotient. int64/uint64 beyond 2⁵³ are converted approximately.
//!
//! In every case `max == min` (constant data, or a degenerate stored range) gives zeros —
//! the original divided by zero there. A range with `max < min` is used with its ends
//! swapped. NaN voxels become 0.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// The number types a volume file may hold (semantics §3.1; HDF number-type codes in
/// Appendix A). The 64-bit integers occur only in HDF5 files.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum SourceType {
    /// IEEE float32 (`DFNT_FLOAT32` = 5).
    F32,
    /// IEEE float64 (`DFNT_FLOAT64` = 6).
    F64,
    /// Signed 8-bit (`DFNT_INT8` = 20).
    I8,
    /// Unsigned 8-bit (`DFNT_UINT8` = 21, also `DFNT_UCHAR8` = 3 and `DFNT_CHAR8` = 4).
    U8,
    /// Signed 16-bit (`DFNT_INT16` = 22).
    I16,
    /// Unsigned 16-bit (`DFNT_UINT16` = 23).
    U16,
    /// Signed 32-bit (`DFNT_INT32` = 24).
    I32,
    /// Unsigned 32-bit (`DFNT_UINT32` = 25).
    U32,
    /// Signed 64-bit (HDF5 only).
    I64,
    /// Unsigned 64-bit (HDF5 only).
    U64,
}

impl SourceType {
    /// The lower-case name used in messages and by `hdftobytes` (`float32`, `uint8`, ...).
    pub fn name(self) -> &'static str {
        match self {
            SourceType::F32 => "float32",
            SourceType::F64 => "float64",
            SourceType::I8 => "int8",
            SourceType::U8 => "uint8",
            SourceType::I16 => "int16",
            SourceType::U16 => "uint16",
            SourceType::I32 => "int32",
            SourceType::U32 => "uint32",
            SourceType::I64 => "int64",
            SourceType::U64 => "uint64",
        }
    }

    /// Size of one value in bytes.
    pub fn size(self) -> usize {
        match self {
            SourceType::I8 | SourceType::U8 => 1,
            SourceType::I16 | SourceType::U16 => 2,
            SourceType::F32 | SourceType::I32 | SourceType::U32 => 4,
            SourceType::F64 | SourceType::I64 | SourceType::U64 => 8,
        }
    }
}

impl std::fmt::Display for SourceType {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A data range in the units of the source data. Integer and float32 values are held
/// exactly in `f64`.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ValueRange {
    /// Value that maps to byte 0.
    pub min: f64,
    /// Value that maps to byte 255.
    pub max: f64,
}

impl ValueRange {
    /// A range from its two ends.
    pub fn new(min: f64, max: f64) -> Self {
        ValueRange { min, max }
    }

    /// The same range with `min <= max` (ends swapped if needed).
    pub fn ordered(self) -> Self {
        if self.max < self.min {
            ValueRange {
                min: self.max,
                max: self.min,
            }
        } else {
            self
        }
    }

    /// Whether both ends are finite numbers.
    pub fn is_finite(&self) -> bool {
        self.min.is_finite() && self.max.is_finite()
    }
}

/// A number type that can be converted to bytes by the §3.2 rule.
pub trait Sample: Copy + Send + Sync + 'static {
    /// The source type this Rust type represents.
    const TYPE: SourceType;
    /// The value as `f64` (exact for all but 64-bit integers beyond 2⁵³).
    fn to_f64(self) -> f64;
    /// The value from `f64` (saturating, truncating for integers); used for stored ranges.
    fn from_f64(v: f64) -> Self;
    /// The byte of one value under `range` (see the module documentation).
    fn to_byte(self, range: ValueRange) -> u8;
}

/// Defines the float rule `trunc(255·(clamp(v,min,max) − min)/(max − min))` evaluated in
/// the source float type (semantics §3.2); reversed bounds are swapped, `min == max` and
/// NaN give 0.
macro_rules! float_to_byte {
    ($name:ident, $t:ty) => {
        #[doc = concat!("The float rule in `", stringify!($t), "`: `trunc(255·(clamp(v,min,max) − min)/(max − min))`.")]
        #[inline]
        pub fn $name(v: $t, min: $t, max: $t) -> u8 {
            let (min, max) = if max < min { (max, min) } else { (min, max) };
            if max == min || v.is_nan() || min.is_nan() || max.is_nan() {
                return 0;
            }
            let c = v.clamp(min, max);
            // `as` truncates toward zero and saturates into 0..=255.
            (255.0 * (c - min) / (max - min)) as u8
        }
    };
}

float_to_byte!(f32_to_byte, f32);
float_to_byte!(f64_to_byte, f64);

/// uint16 → byte: the high byte `v >> 8` (the original's rule; the range is ignored).
#[inline]
pub fn u16_to_byte(v: u16) -> u8 {
    (v >> 8) as u8
}

macro_rules! int_sample {
    ($t:ty, $st:expr) => {
        impl Sample for $t {
            const TYPE: SourceType = $st;
            #[inline]
            fn to_f64(self) -> f64 {
                self as f64
            }
            #[inline]
            fn from_f64(v: f64) -> Self {
                v as $t
            }
            #[inline]
            fn to_byte(self, r: ValueRange) -> u8 {
                f64_to_byte(self as f64, r.min, r.max)
            }
        }
    };
}

int_sample!(i8, SourceType::I8);
int_sample!(i16, SourceType::I16);
int_sample!(i32, SourceType::I32);
int_sample!(u32, SourceType::U32);
int_sample!(i64, SourceType::I64);
int_sample!(u64, SourceType::U64);

impl Sample for u8 {
    const TYPE: SourceType = SourceType::U8;
    fn to_f64(self) -> f64 {
        self as f64
    }
    fn from_f64(v: f64) -> Self {
        v as u8
    }
    #[inline]
    fn to_byte(self, _: ValueRange) -> u8 {
        self
    }
}

impl Sample for u16 {
    const TYPE: SourceType = SourceType::U16;
    fn to_f64(self) -> f64 {
        self as f64
    }
    fn from_f64(v: f64) -> Self {
        v as u16
    }
    #[inline]
    fn to_byte(self, _: ValueRange) -> u8 {
        u16_to_byte(self)
    }
}

impl Sample for f32 {
    const TYPE: SourceType = SourceType::F32;
    fn to_f64(self) -> f64 {
        self as f64
    }
    fn from_f64(v: f64) -> Self {
        v as f32
    }
    #[inline]
    fn to_byte(self, r: ValueRange) -> u8 {
        f32_to_byte(self, r.min as f32, r.max as f32)
    }
}

impl Sample for f64 {
    const TYPE: SourceType = SourceType::F64;
    fn to_f64(self) -> f64 {
        self
    }
    fn from_f64(v: f64) -> Self {
        v
    }
    #[inline]
    fn to_byte(self, r: ValueRange) -> u8 {
        f64_to_byte(self, r.min, r.max)
    }
}

/// The range `(min, max)` of `values`, ignoring NaN and infinities; `None` when no value
/// is finite. Integer types are compared in their own signedness (quirk C-19 fixed).
pub fn data_range<T: Sample>(values: &[T]) -> Option<ValueRange> {
    let (lo, hi) = values
        .par_chunks(1 << 16)
        .map(|c| {
            let mut lo = f64::INFINITY;
            let mut hi = f64::NEG_INFINITY;
            for &v in c {
                let x = v.to_f64();
                if x.is_finite() {
                    lo = lo.min(x);
                    hi = hi.max(x);
                }
            }
            (lo, hi)
        })
        .reduce(
            || (f64::INFINITY, f64::NEG_INFINITY),
            |a, b| (a.0.min(b.0), a.1.max(b.1)),
        );
    (lo <= hi).then(|| ValueRange::new(lo, hi))
}

/// Merges two optional ranges into the range covering both.
pub fn union_range(a: Option<ValueRange>, b: Option<ValueRange>) -> Option<ValueRange> {
    match (a, b) {
        (Some(a), Some(b)) => Some(ValueRange::new(a.min.min(b.min), a.max.max(b.max))),
        (x, None) | (None, x) => x,
    }
}

/// Converts `src` to bytes into `dst` (same length) by the §3.2 rule, in parallel.
///
/// # Panics
/// If the lengths differ (a programming error, never a property of a file).
pub fn convert_into<T: Sample>(src: &[T], range: ValueRange, dst: &mut [u8]) {
    assert_eq!(src.len(), dst.len(), "convert_into: length mismatch");
    let range = range.ordered();
    dst.par_chunks_mut(1 << 16)
        .zip(src.par_chunks(1 << 16))
        .for_each(|(d, s)| {
            for (o, &v) in d.iter_mut().zip(s) {
                *o = v.to_byte(range);
            }
        });
}

/// Converts `src` to a new byte vector by the §3.2 rule.
pub fn convert<T: Sample>(src: &[T], range: ValueRange) -> Vec<u8> {
    let mut out = vec![0u8; src.len()];
    convert_into(src, range, &mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn float_rule_hand_values() {
        // vortices.hdf test vectors (Appendix A), range 0 … 22.7731.
        let max = 22.773_1f32;
        assert_eq!(f32_to_byte(0.377_838, 0.0, max), 4);
        assert_eq!(f32_to_byte(0.814_774_6, 0.0, max), 9);
        assert_eq!(f32_to_byte(max, 0.0, max), 255);
        assert_eq!(f32_to_byte(0.002_586, 0.0, max), 0);
        // 255·0.5 = 127.5 → 127 (truncation, not rounding).
        assert_eq!(f32_to_byte(0.5, 0.0, 1.0), 127);
        assert_eq!(f64_to_byte(0.5, 0.0, 1.0), 127);
        // Clamping.
        assert_eq!(f32_to_byte(1.7, 0.0, 1.0), 255);
        assert_eq!(f32_to_byte(-3.0, 0.0, 1.0), 0);
        // min == max and NaN give zero.
        assert_eq!(f32_to_byte(3.0, 3.0, 3.0), 0);
        assert_eq!(f64_to_byte(f64::NAN, 0.0, 1.0), 0);
        // Reversed range is swapped.
        assert_eq!(f64_to_byte(0.25, 1.0, 0.0), 63);
    }

    #[test]
    fn integer_rules_hand_values() {
        let r = ValueRange::new(-8088.0, 7077.0);
        // 255·(−34 + 8088)/15165 = 2053770/15165 = 135.43 → 135
        assert_eq!((-34i16).to_byte(r), 135);
        assert_eq!((-8088i16).to_byte(r), 0);
        assert_eq!(7077i16.to_byte(r), 255);
        // 255·(6912+8088)/15165 = 3825000/15165 = 252.23 → 252
        assert_eq!(6912i16.to_byte(r), 252);
        // int8 rescaled over its range, not bit-copied (C-17 fixed).
        let r8 = ValueRange::new(-128.0, 127.0);
        assert_eq!((-128i8).to_byte(r8), 0);
        assert_eq!((-1i8).to_byte(r8), 127);
        assert_eq!(127i8.to_byte(r8), 255);
        // int32 and uint32 over wide ranges (C-18 fixed).
        let r32 = ValueRange::new(i32::MIN as f64, i32::MAX as f64);
        assert_eq!(0i32.to_byte(r32), 127);
        assert_eq!(i32::MAX.to_byte(r32), 255);
        let ru = ValueRange::new(0.0, u32::MAX as f64);
        assert_eq!(u32::MAX.to_byte(ru), 255);
        assert_eq!((u32::MAX / 2).to_byte(ru), 127);
        // uint8 copied, uint16 high byte, ranges ignored.
        assert_eq!(200u8.to_byte(ValueRange::new(0.0, 1.0)), 200);
        assert_eq!(0x12ffu16.to_byte(ValueRange::new(0.0, 1.0)), 0x12);
    }

    #[test]
    fn integer_rule_matches_exact_integer_arithmetic() {
        let (min, max) = (-8088i64, 7077i64);
        let r = ValueRange::new(min as f64, max as f64);
        for v in min..=max {
            let exact = (255 * (v - min) / (max - min)) as u8;
            assert_eq!((v as i16).to_byte(r), exact, "v = {v}");
        }
    }

    #[test]
    fn computed_range_uses_own_signedness() {
        let r = data_range(&[-5i16, 3, -1]).unwrap();
        assert_eq!((r.min, r.max), (-5.0, 3.0));
        let r = data_range(&[1.0f32, f32::NAN, -2.0, f32::INFINITY]).unwrap();
        assert_eq!((r.min, r.max), (-2.0, 1.0));
        assert!(data_range::<f32>(&[f32::NAN]).is_none());
        assert_eq!(
            convert(&[3.0f32, 3.0], ValueRange::new(3.0, 3.0)),
            vec![0, 0]
        );
    }
}
