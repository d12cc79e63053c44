//! The tracing loop compiled a second time for the x86-64-v3 instruction set (AVX2, BMI1/2,
//! FMA, LZCNT, MOVBE), chosen at run time where the processor has it.
//!
//! The floating-point operations are the same IEEE operations either way (Rust never fuses
//! a multiply and an add on its own), so both give bit-identical pictures; the wider set
//! only lets the compiler use three-operand instructions and shifts that need no fixed
//! register, which the walk has many of. Portable: a processor without it runs the
//! baseline code, and no build setting ties the binary to the machine that built it.

#[cfg(target_arch = "x86_64")]
use super::{
    entry::{Entry, Miss},
    Acc, Pyramid, RayResult, RayState, RenderStats, ScreenRect, TracedPixel, Tracer, WalkPoint,
    WalkStack, Walker,
};
use std::sync::atomic::{AtomicBool, Ordering};

/// Cleared by [`use_wide_instructions`]`(false)`.
pub(super) static WIDE_ALLOWED: AtomicBool = AtomicBool::new(true);

/// Whether renders use the x86-64-v3 loop: allowed, and this processor has the set
/// (checked once, then cached by std).
#[inline]
pub(crate) fn has_x86_64_v3() -> bool {
    if !WIDE_ALLOWED.load(Ordering::Relaxed) {
        return false;
    }
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
            && std::arch::is_x86_feature_detected!("bmi1")
            && std::arch::is_x86_feature_detected!("bmi2")
            && std::arch::is_x86_feature_detected!("fma")
            && std::arch::is_x86_feature_detected!("lzcnt")
            && std::arch::is_x86_feature_detected!("movbe")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// [`Tracer::rows`] compiled for x86-64-v3.
///
/// # Safety
/// Only where [`has_x86_64_v3`] is true.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx,avx2,bmi1,bmi2,fma,lzcnt,movbe,popcnt")]
pub(super) unsafe fn rows_v3<T: TracedPixel>(
    tracer: &Tracer<'_>,
    y0: usize,
    px: &mut [T],
) -> (RenderStats, Option<ScreenRect>) {
    tracer.rows(y0, px)
}

/// [`Tracer::walk_basic`] without primitives, out of line, compiled for x86-64-v3.
///
/// # Safety
/// Only where [`has_x86_64_v3`] is true.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx,avx2,bmi1,bmi2,fma,lzcnt,movbe,popcnt")]
#[inline(never)]
pub(super) unsafe fn walk_basic_v3(
    tracer: &Tracer<'_>,
    e: &Entry,
    init: Acc,
    stack: &mut WalkStack,
) -> (RayState, RayResult) {
    tracer.walk_basic_on(e, init, &mut super::prims::NoHits, stack)
}

/// [`Tracer::walk_beyond`] out of line, compiled for x86-64-v3.
///
/// # Safety
/// Only where [`has_x86_64_v3`] is true.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx,avx2,bmi1,bmi2,fma,lzcnt,movbe,popcnt")]
#[inline(never)]
pub(super) unsafe fn walk_beyond_v3(
    tracer: &Tracer<'_>,
    st: &mut RayState,
    res: &mut RayResult,
    stack: &mut WalkStack,
) {
    tracer.walk_beyond_on(st, res, stack)
}

/// [`Walker::resume`] out of line, compiled for x86-64-v3.
///
/// # Safety
/// Only where [`has_x86_64_v3`] is true.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx,avx2,bmi1,bmi2,fma,lzcnt,movbe,popcnt")]
#[inline(never)]
pub(super) unsafe fn resume_v3<'p, 'a, 's>(
    pyr: &'p Pyramid<'a>,
    o: [f32; 3],
    d: [f32; 3],
    t: f32,
    level: usize,
    idx: [i32; 3],
    stack: &'s mut WalkStack,
) -> Option<Walker<'p, 'a, 's>> {
    // Scalars across this out-of-line call, not a tuple in memory (measured: passing the
    // point as one value cost local mode 39 M instructions in two frames).
    Walker::resume(pyr, o, d, (t, level, idx), stack)
}

/// [`Tracer::enter`] out of line, compiled for x86-64-v3.
///
/// # Safety
/// Only where [`has_x86_64_v3`] is true.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx,avx2,bmi1,bmi2,fma,lzcnt,movbe,popcnt")]
#[inline(never)]
pub(super) unsafe fn enter_v3(
    tracer: &Tracer<'_>,
    i: usize,
    j: usize,
    walk: &WalkPoint,
) -> Result<Entry, Miss> {
    tracer.enter_in::<true>(i, j, walk)
}

/// Lets renders use the tracing loop compiled for the x86-64-v3 instruction set where the
/// processor has it (`true`, the default), or keeps them to the baseline loop (`false`).
/// Both give bit-identical pictures (the same IEEE operations); this is for tests and
/// benchmarks that compare the two. Process-wide; renders already running are not changed.
/// The shear-warp renderer's compositing and warp follow the same switch.
pub fn use_wide_instructions(allowed: bool) {
    WIDE_ALLOWED.store(allowed, std::sync::atomic::Ordering::Relaxed);
}

/// The instruction set renders trace with now: `"x86-64-v3"` or `"baseline"` (see
/// [`use_wide_instructions`]).
pub fn tracing_instruction_set() -> &'static str {
    if has_x86_64_v3() {
        "x86-64-v3"
    } else {
        "baseline"
    }
}
