//! The RayCaster: one ray per pixel through the sample volume's oct-pyramid, front to back
//! (semantics §5.1–5.6, §5.8), multithreaded over bands of image rows with rayon.
//!
//! Every pixel is independent and no lighting state is filled while tracing, so the image
//! is bit-identical for any number of threads.
//!
//! # Fidelity notes (measured against `shared/reference/`, share of pixels within 2 levels
//! in every channel)
//!
//! * The walk is an exact floating-point traversal, but its **start point is floored to a
//!   grid of `N/32768` leaf voxels** (the original's walker holds positions in 15-bit fixed
//!   point over the extended box and truncates). Without it the pictures show one-pixel
//!   lines along projected voxel faces: sample.tfn unlit 97.9 % → 99.2 % with it, test.tfn
//!   unlit 97.8 % → 99.0 % (a grid of `N/32767` gave 98.4 %, rounding instead of flooring
//!   worse).
//! * Fast lighting: see [`FastLightCache`]; the default picture matches 96.5 %.
//! * Every pixel whose ray meets the box is traced (quirk C-11 fixed), the background is
//!   transparent black (C-30), yon is tested per cell (C-34), the Opacity-Limit rescale
//!   happens only before a further cell (C-40); a walk ends where its ray leaves the real
//!   voxels (coarse cells entered in the +face padding are not visited: §5.5's "if the ray
//!   leaves the volume right after crossing the limit, no rescale happens"; the reference
//!   matches did not change).
//! * 3D mipmapping (§5.7) and trilinear mode (§5.9, the accuracy test still applies:
//!   quirk C-35 kept) have a walk of their own; with both options off (the default)
//!   the walk is the basic one and its pictures are unchanged. Trilinear corners come from
//!   the original's per-ray corner cache, stale corners in the low faces included (quirk
//!   T-1, see `corners`): the trilinear reference matches 99.6 % with it, 93.9 % without.
//!   Mipmapping has no reference picture; it is held to the analytic cases of
//!   `tests/render_modes.rs`.
//! * In a split renderer each piece walks the full volume's pyramid (a piece keeps the
//!   full lattice's cells that meet its brick, [`SampleVolume::level_origin`]) and hands
//!   each ray's walk to the piece behind where it pauses ([`RayState::walk`]), so the pieces
//!   continued front to back give the unsplit picture bit for bit once their straddling
//!   cells are installed ([`SampleVolume::install_straddling`]): basic walk and trilinear
//!   mode alike (trilinear corners beyond a piece's faces come from its halo,
//!   [`SampleVolume::interp_leaf`]). With 3D mipmapping the blend factor grows along the
//!   ray and is not handed on, and coarse corners are clamped to the piece: a split
//!   volume's mipmapped picture is close to, not equal to, the whole one's.
//! * The mode walks skip no empty space beyond what the accuracy test accepts (a
//!   trilinear leaf next to an empty cell interpolates into it, and mipmapping blends
//!   coarse colours into empty cells), so they visit more cells than the basic walk.

use super::first_come::{self, FirstComeTable};
use super::light::{fast_bin, FastLight, Light};
use super::settings::{
    AccuracyRule, FastLightCache, MipmapBlend, RenderSettings, TrilinearCorners, View,
};
use super::traverse::{AxisTables, CoarseClasses, PausePoint, Pyramid, WalkStack, Walker};
use crate::camera::{CameraError, PixelRays};
use crate::color::{b2f, clamp01, min1, trn8, Rgba8};
use crate::image::Image;
use crate::primitives::Primitives;
use crate::sample::{Cell, SampleVolume};
use glam::{Mat3, Vec3};
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

mod corners;
mod cpu;
mod entry;
mod modes;
mod prims;
mod shade;
mod split;
mod state;
#[cfg(test)]
mod tests;
mod tiles;
mod walk;

pub use corners::CornerCache;
pub(crate) use cpu::has_x86_64_v3;
pub use cpu::{tracing_instruction_set, use_wide_instructions};
pub use entry::screen_rows;
use entry::{floor_in, screen_window, Entry, Miss};
pub use state::{RayState, RayStates, WalkPhase, WalkPoint};

/// Image rows per unit of parallel work (a "tile"); the abort flag is checked before each.
pub const TILE_ROWS: usize = 4;

/// The checks every renderer makes before a render (the ray caster's and the shear-warp
/// renderer's): the camera's rays, a finite model rotation, a well-formed sample volume
/// and a usable opacity scale. Returns the view's pixel rays.
pub(crate) fn check_inputs(
    sv: &SampleVolume,
    view: &View,
    settings: &RenderSettings,
) -> Result<PixelRays, RenderError> {
    let rays = view.camera.rays(view.width, view.height)?;
    if !view.model.is_finite() {
        return Err(RenderError::NotFiniteModel);
    }
    if sv.levels.len() != sv.depth + 1 || sv.levels.iter().any(|l| l.dims().contains(&0)) {
        return Err(RenderError::EmptyVolume);
    }
    if !(settings.opacity_scale.is_finite() && settings.opacity_scale >= 0.0) {
        return Err(RenderError::BadOpacityScale(settings.opacity_scale));
    }
    Ok(rays)
}

/// Why a render could not start.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RenderError {
    /// The camera cannot produce rays.
    #[error("invalid camera: {0}")]
    Camera(#[from] CameraError),
    /// The model rotation has an entry that is NaN or infinite.
    #[error("the model orientation is not finite")]
    NotFiniteModel,
    /// The sample volume has no cells, or its levels do not match its depth.
    #[error("the sample volume is empty or malformed")]
    EmptyVolume,
    /// The opacity scale is negative or not finite.
    #[error("opacity scale {0} must be a finite number ≥ 0")]
    BadOpacityScale(f32),
    /// The ray states passed on are not of the view's size.
    #[error("ray states of {width}×{height} do not fit the view")]
    StatesSize {
        /// Their width.
        width: usize,
        /// Their height.
        height: usize,
    },
}

/// A rectangle of image pixels: columns `x0..x1`, rows `y0..y1` (half-open, row 0 = top).
#[derive(Copy, Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct ScreenRect {
    /// First column.
    pub x0: usize,
    /// First row (from the top).
    pub y0: usize,
    /// One past the last column.
    pub x1: usize,
    /// One past the last row.
    pub y1: usize,
}

impl ScreenRect {
    /// The smallest rectangle holding both (either may be absent).
    pub fn union(a: Option<ScreenRect>, b: Option<ScreenRect>) -> Option<ScreenRect> {
        match (a, b) {
            (Some(a), Some(b)) => Some(ScreenRect {
                x0: a.x0.min(b.x0),
                y0: a.y0.min(b.y0),
                x1: a.x1.max(b.x1),
                y1: a.y1.max(b.y1),
            }),
            (a, None) => a,
            (None, b) => b,
        }
    }
}

/// Counters of one render (sums over all threads; deterministic).
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct RenderStats {
    /// Rays that met the volume box within `[hither, yon]` and were walked.
    pub rays_traced: u64,
    /// Rays stopped by the Opacity Limit (and rescaled to full opacity).
    pub rays_terminated: u64,
    /// Cells yielded by the walker (accepted or descended).
    pub cells_visited: u64,
    /// Accepted cells integrated into a ray (the Opacity-Minimum skips excluded).
    pub cells_integrated: u64,
}

impl RenderStats {
    fn add(&mut self, o: &RenderStats) {
        self.rays_traced += o.rays_traced;
        self.rays_terminated += o.rays_terminated;
        self.cells_visited += o.cells_visited;
        self.cells_integrated += o.cells_integrated;
    }
}

/// The result of a render.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderOutput {
    /// The full-view image (premultiplied, row 0 at the top); untouched pixels are
    /// transparent black.
    pub image: Image,
    /// The pixels whose rays met the volume box or a primitive, or `None` if none did.
    pub rect: Option<ScreenRect>,
    /// Counters.
    pub stats: RenderStats,
    /// Whether the abort flag stopped the render; the image then holds what was finished
    /// (quirk C-37: partial images are still delivered).
    pub aborted: bool,
}

/// The result of continuing rays through one piece ([`RayCaster::render_continue`]).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct PassOutput {
    /// The pixels whose rays met this piece's box or a primitive drawn here, or `None`
    /// if none did.
    pub rect: Option<ScreenRect>,
    /// Counters.
    pub stats: RenderStats,
    /// Whether the abort flag stopped the pass (the states then hold what was finished).
    pub aborted: bool,
}

/// The ray caster. It keeps the fast-lighting tables between renders while the light and
/// view direction in object space stay the same.
#[derive(Default)]
pub struct RayCaster {
    cache: Option<(FastKey, Arc<FastLight>)>,
    /// The geometric primitives drawn with the volume ([`RayCaster::set_primitives`]).
    primitives: Arc<Primitives>,
    /// The last render's pyramid axis tables, used again while the sample volume's levels
    /// keep their shapes (a tree's piece renders each frame in many bands of rows).
    axis_tables: Option<Arc<AxisTables>>,
    /// The last render's classes of the whole volume's coarse cells, used again while the
    /// summary and the settings they depend on stay the same.
    coarse_classes: Option<Arc<CoarseClasses>>,
}

#[derive(Copy, Clone, Debug, PartialEq)]
struct FastKey {
    dir: Vec3,
    view: Vec3,
    specular: bool,
}

/// Everything a ray needs, prepared once per render (all object space).
struct Tracer<'a> {
    pyr: Pyramid<'a>,
    /// The sample volume (for trilinear corners).
    sv: &'a SampleVolume,
    rays: PixelRays,
    /// `Mᵀ`: world → object.
    to_object: Mat3,
    bmin: Vec3,
    bmax: Vec3,
    /// `1/spacing` per axis: object units → leaf-voxel units.
    inv_spacing: Vec3,
    size_scale: f32,
    opacity_limit: f32,
    tolerance: f32,
    loosen: bool,
    opacity_min: u8,
    lighting: Lighting,
    specular: bool,
    /// Fixed-point grid of the start position: cells of `N/32768` leaf voxels of the full
    /// volume (whose pyramid has `N` voxels per axis).
    fixed_scale: f32,
    /// The full volume's minimum corner (object space), where that lattice starts.
    lattice_min: Vec3,
    /// The full volume's box when this sample volume is a piece of it (object space).
    full_box: Option<(Vec3, Vec3)>,
    /// For a piece: its brick `[lo, hi)` in the full volume's leaf-voxel units (the walk
    /// runs in the full volume's lattice).
    brick: Option<([f32; 3], [f32; 3])>,
    /// For a piece in a tree: the bounds a fresh walk's start must lie in, per axis, for
    /// its start leaf to be this piece's ([`split::FreshBounds`]).
    fresh: split::FreshBounds,
    /// Full-volume voxel index of this sample volume's leaf `(0, 0, 0)`.
    origin: [i32; 3],
    /// A piece rendered on its own ([`RayCaster::render`]): rays start where they enter
    /// it, not where they enter the full volume.
    alone: bool,
    /// For a piece: the pixels its box can cover, `[i0, i1, j0, j1]` (columns `i0..i1`,
    /// rows-from-bottom `j0..j1`, with a margin); the rays outside it miss the piece.
    window: Option<[usize; 4]>,
    hither: f32,
    yon: f32,
    /// Trilinear mode (§5.9).
    trilinear: bool,
    /// Trilinear corners from the original's cache (quirk T-1).
    original_corners: bool,
    /// The full volume's level dimensions (cells per axis, level 0 = root).
    full_level_dims: Vec<[usize; 3]>,
    /// 3D mipmapping (§5.7).
    mipmap: bool,
    /// Mean leaf-voxel edge `S₀ = (dx + dy + dz)/3` of the full volume (world units).
    mip_s0: f32,
    /// Pyramid depth `L` of the full volume (the levels mipmapping counts in).
    full_depth: usize,
    /// Start value of the mipmap blend factor (quirk C-2).
    mip_blend: MipmapBlend,
    /// Trilinear refinement tolerance `E/255 + 0.001`.
    tri_tol: f32,
    /// The geometric primitives, when there are any (and this is not a piece rendered on
    /// its own, which draws none).
    scene: Option<prims::Scene>,
    /// Whether the x86-64-v3 code runs this render ([`cpu::has_x86_64_v3`]).
    v3: bool,
    /// Offset in leaf cells from a leaf to the one the next ray of the same image row most
    /// likely meets at the same depth: one cell along the object axis closest to the
    /// image's column direction ([`prefetch_next_ray`]).
    next_ray_stride: isize,
}

/// A ray's accumulated colour: premultiplied `(r, g, b)` and alpha `A`.
type Acc = [f32; 4];

/// How cells are shaded in one render.
enum Lighting {
    /// Cell colours used unchanged.
    Off,
    /// Exact diffuse (and specular with each ray's direction).
    Exact(Light),
    /// Fast lighting, [`FastLightCache::PerGradient`]: exact factors stored as bytes;
    /// specular with one object-space view direction.
    FastPerGradient(Light, Vec3),
    /// Fast lighting, [`FastLightCache::BinCentre`].
    FastBins(Arc<FastLight>),
    /// Fast lighting, [`FastLightCache::FirstCome`]: bins filled by their first gradient,
    /// during a render traced in the original's order on one thread.
    FastFirstCome(Light, Vec3, FirstComeTable),
}

/// The outcome of one ray.
struct RayResult {
    hit: bool,
    /// A primitive was composited into the ray (whether or not it met the box).
    drawn: bool,
    terminated: bool,
    visited: u32,
    integrated: u32,
}

impl RayResult {
    /// A ray that did not meet the box.
    const MISS: RayResult = RayResult {
        hit: false,
        drawn: false,
        terminated: false,
        visited: 0,
        integrated: 0,
    };
}

impl RayCaster {
    /// A ray caster with an empty lighting cache.
    pub fn new() -> Self {
        RayCaster::default()
    }

    /// Sets the geometric primitives drawn with the volume from now on (object space;
    /// see [`crate::primitives`]). An empty set (the default) leaves the renders as
    /// without primitives, bit for bit and at the same speed.
    pub fn set_primitives(&mut self, primitives: Arc<Primitives>) {
        self.primitives = primitives;
    }

    /// The geometric primitives drawn with the volume.
    pub fn primitives(&self) -> &Arc<Primitives> {
        &self.primitives
    }

    /// Renders `sv` (whose grid box is in object space) as seen by `view` into a
    /// full-view `view.width × view.height` image, using the current rayon thread pool.
    /// `abort` is checked before each tile of [`TILE_ROWS`] rows.
    pub fn render(
        &mut self,
        sv: &SampleVolume,
        view: &View,
        settings: &RenderSettings,
        abort: &AtomicBool,
    ) -> Result<RenderOutput, RenderError> {
        let mut tracer = self.tracer(sv, view, settings)?;
        tracer.alone = true;
        if tracer.brick.is_some() {
            // A piece on its own cannot tell which of the pieces draws a hit.
            tracer.scene = None;
        }
        let (w, h) = (view.width, view.height);
        let mut image = Image::new(w, h);
        let (stats, rect, aborted) = tracer.render_tiles(&mut image.pixels, abort);
        Ok(RenderOutput {
            image,
            rect,
            stats,
            aborted,
        })
    }

    /// Continues every ray of `states` (the rays of `view`, as they left the pieces in
    /// front of this one) through `sv`, a piece of a split volume, updating them in place.
    /// Rays already stopped by the Opacity Limit, and rays that miss the piece, are left
    /// as they are. Continuing [`RayStates::new`] through the whole volume and converting
    /// with [`RayStates::to_image`] gives [`RayCaster::render`]'s image.
    ///
    /// Errors as [`RayCaster::render`], and [`RenderError::StatesSize`] when `states` is not
    /// of the view's size.
    pub fn render_continue(
        &mut self,
        sv: &SampleVolume,
        view: &View,
        settings: &RenderSettings,
        abort: &AtomicBool,
        states: &mut RayStates,
    ) -> Result<PassOutput, RenderError> {
        if (states.width, states.height) != (view.width, view.height)
            || states.states.len() != view.width * view.height
        {
            return Err(RenderError::StatesSize {
                width: states.width,
                height: states.height,
            });
        }
        let tracer = self.tracer(sv, view, settings)?;
        let (stats, rect, aborted) = tracer.render_tiles(&mut states.states, abort);
        Ok(PassOutput {
            rect,
            stats,
            aborted,
        })
    }

    /// Continues only image rows `y0 .. y0 + states.len() / view.width` (row 0 at the
    /// top) of `view`: `states` holds those rows' rays, row-major, as they left the pieces
    /// in front of this one. Every ray takes exactly the steps [`RayCaster::render_continue`]
    /// gives it (rays stopped by the Opacity Limit are skipped at the cost of one flag
    /// test), so continuing the bands of an image one by one, in any order, leaves the
    /// same states as one call for the whole view. The one exception is
    /// [`FastLightCache::FirstCome`], whose bins depend on the order of the whole image:
    /// a band is then traced on its own in the original's order (rows from the bottom)
    /// with bins of its own, the whole view as [`RayCaster::render_continue`]. The
    /// returned rectangle is in whole-image pixels; `abort` is checked before every
    /// [`TILE_ROWS`] rows.
    ///
    /// Errors as [`RayCaster::render_continue`]; [`RenderError::StatesSize`] (with the
    /// band's width and height) when `states` is not whole rows inside the view.
    pub fn render_continue_rows(
        &mut self,
        sv: &SampleVolume,
        view: &View,
        settings: &RenderSettings,
        abort: &AtomicBool,
        y0: usize,
        states: &mut [RayState],
    ) -> Result<PassOutput, RenderError> {
        let w = view.width;
        let rows = states.len().checked_div(w).unwrap_or(0);
        if w == 0 || rows * w != states.len() || y0 + rows > view.height {
            return Err(RenderError::StatesSize {
                width: w,
                height: rows,
            });
        }
        let tracer = self.tracer(sv, view, settings)?;
        let (stats, rect, aborted) = tracer.render_rows(y0, states, abort);
        Ok(PassOutput {
            rect,
            stats,
            aborted,
        })
    }

    /// Everything a render of `sv` by `view` needs, checked.
    fn tracer<'a>(
        &mut self,
        sv: &'a SampleVolume,
        view: &View,
        settings: &RenderSettings,
    ) -> Result<Tracer<'a>, RenderError> {
        let rays = check_inputs(sv, view, settings)?;
        let to_object = view.model.transpose();
        let opts = settings.options;
        let view_dir = (to_object * rays.basis.look).normalize();
        let lighting = if !opts.use_light {
            Lighting::Off
        } else {
            let light = Light::for_model(&view.model);
            match (opts.fast_light, settings.fast_light_cache) {
                (false, _) => Lighting::Exact(light),
                (true, FastLightCache::PerGradient) => Lighting::FastPerGradient(light, view_dir),
                (true, FastLightCache::FirstCome) => Lighting::FastFirstCome(
                    light,
                    view_dir,
                    FirstComeTable::new(view.height.div_ceil(TILE_ROWS).max(1)),
                ),
                (true, FastLightCache::BinCentre) => {
                    let key = FastKey {
                        dir: light.dir,
                        view: view_dir,
                        specular: opts.specular,
                    };
                    match &self.cache {
                        Some((k, f)) if *k == key => Lighting::FastBins(f.clone()),
                        _ => {
                            let f = Arc::new(FastLight::new(&light, view_dir, opts.specular));
                            self.cache = Some((key, f.clone()));
                            Lighting::FastBins(f)
                        }
                    }
                }
            }
        };
        // A piece of a split volume renders with the full volume's spacing and on its
        // fixed-point lattice, so that the pieces' pictures composite to the whole's.
        let full = sv.placement.full;
        let spacing = full.spacing();
        let inv_spacing = Vec3::ONE / spacing;
        let full_depth = SampleVolume::level_dims(full.dims).0;
        let scene = prims::Scene::new(
            &self.primitives,
            &rays,
            &to_object,
            opts.use_light.then(|| Light::for_model(&view.model)),
            opts.specular,
        );
        let tracer = Tracer {
            // The beyond pass's forced descent (`Tracer::walk_beyond`).
            pyr: Pyramid::with_tables(
                sv,
                &mut self.axis_tables,
                &mut self.coarse_classes,
                (
                    settings.quality.color_comp_error as f32 as u8,
                    settings.quality.opacity_min.max(1),
                ),
            ),
            sv,
            rays,
            to_object,
            bmin: sv.grid.bbox.min,
            bmax: sv.grid.bbox.max,
            inv_spacing,
            size_scale: settings.opacity_scale * inv_spacing.max_element(),
            opacity_limit: settings.quality.opacity_limit as f32,
            tolerance: settings.quality.color_comp_error as f32,
            loosen: settings.accuracy == AccuracyRule::Loosen,
            opacity_min: settings.quality.opacity_min.max(1),
            lighting,
            specular: opts.specular,
            fixed_scale: 32768.0 / (1u64 << full_depth.min(62)) as f32,
            lattice_min: full.bbox.min,
            full_box: (!sv.placement.is_whole(sv.grid.dims))
                .then_some((full.bbox.min, full.bbox.max)),
            brick: (!sv.placement.is_whole(sv.grid.dims)).then(|| {
                let o = sv.placement.origin;
                (
                    o.map(|x| x as f32),
                    [0, 1, 2].map(|a| (o[a] + sv.grid.dims[a]) as f32),
                )
            }),
            fresh: split::FreshBounds::of_brick(sv.placement.origin, sv.grid.dims, full.dims),
            origin: sv.placement.origin.map(|x| x as i32),
            alone: false,
            // With primitives every piece sees every ray: a ray that misses the volume
            // gets its hits from the first piece it meets.
            window: if sv.placement.is_whole(sv.grid.dims) || scene.is_some() {
                None
            } else {
                screen_window(&rays, &view.model, &sv.grid.bbox)
            },
            hither: view.camera.hither,
            yon: view.camera.yon,
            trilinear: opts.trilinear,
            original_corners: settings.trilinear_corners == TrilinearCorners::Original,
            full_level_dims: SampleVolume::level_dims(full.dims).1,
            mipmap: opts.mipmap,
            mip_s0: (spacing.x + spacing.y + spacing.z) / 3.0,
            full_depth,
            mip_blend: settings.mipmap_blend,
            tri_tol: settings.quality.color_comp_error as f32 / 255.0 + 0.001,
            next_ray_stride: next_ray_stride(&rays, &to_object, inv_spacing),
            scene,
            v3: cpu::has_x86_64_v3(),
        };
        Ok(tracer)
    }
}

/// The leaf-cell offset of [`Tracer::next_ray_stride`]: the image's column step turned
/// into object space and leaf-voxel units; its largest component picks the axis, its sign
/// the direction. The offset is that of the neighbouring cell along that axis within an
/// 8³ brick (cells of a brick are x slowest, z fastest), right for seven cells in eight;
/// across a brick face it points into the same brick's other side, a harmless miss.
fn next_ray_stride(rays: &PixelRays, to_object: &Mat3, inv_spacing: Vec3) -> isize {
    let step = (*to_object * rays.screen_x) * inv_spacing;
    let abs = step.abs();
    let b = crate::sample::BRICK as isize;
    let strides = [b * b, b, 1];
    let a = if abs.x >= abs.y && abs.x >= abs.z {
        0
    } else if abs.y >= abs.z {
        1
    } else {
        2
    };
    if step[a] < 0.0 {
        -strides[a]
    } else {
        strides[a]
    }
}

/// Asks the processor to bring the leaf cell at `offset` cells from `cell` into cache: the
/// cell the next ray of the row will probably read. Neighbouring rays of a large volume are
/// a whole slab of cells apart, so each ray's leaves are otherwise a fresh miss to memory
/// on every cache line, taken one at a time along the ray. A hint only: the address is
/// never dereferenced (it may lie outside the level) and nothing else changes.
#[inline(always)]
fn prefetch_next_ray(cell: &Cell, offset: isize) {
    #[cfg(target_arch = "x86_64")]
    {
        let p = (cell as *const Cell).wrapping_offset(offset);
        // SAFETY: prefetching never faults and never touches memory as far as the program
        // can observe, whatever the address.
        unsafe { std::arch::x86_64::_mm_prefetch(p.cast::<i8>(), std::arch::x86_64::_MM_HINT_T0) };
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = (cell, offset);
}

/// Renders with a fresh [`RayCaster`] (no lighting cache kept); see [`RayCaster::render`].
pub fn render(
    sv: &SampleVolume,
    view: &View,
    settings: &RenderSettings,
    abort: &AtomicBool,
) -> Result<RenderOutput, RenderError> {
    RayCaster::new().render(sv, view, settings, abort)
}

/// What a render writes per pixel: an image pixel (each ray traced from nothing) or a
/// ray state (each ray continued through this piece of a split volume).
trait TracedPixel: Send {
    /// Whether tracing a pixel again gives its value afresh (an image pixel), rather than
    /// continuing from what the pixel holds (a ray state).
    const RESTARTABLE: bool;

    /// Traces the ray of pixel column `i`, row-from-bottom `j` into `out`, lending the
    /// walk `stack` (see [`Tracer::trace`]).
    fn trace_into(
        tracer: &Tracer<'_>,
        i: usize,
        j: usize,
        out: &mut Self,
        stack: &mut WalkStack,
    ) -> RayResult;
}

impl TracedPixel for Rgba8 {
    const RESTARTABLE: bool = true;

    #[inline(always)]
    fn trace_into(
        tracer: &Tracer<'_>,
        i: usize,
        j: usize,
        out: &mut Self,
        stack: &mut WalkStack,
    ) -> RayResult {
        let (st, res) = tracer.trace(i, j, RayState::CLEAR, stack);
        *out = st.to_pixel();
        res
    }
}

impl TracedPixel for RayState {
    const RESTARTABLE: bool = false;

    /// Rays already stopped by the Opacity Limit, or whose walk has ended, are left as
    /// they are.
    #[inline(always)]
    fn trace_into(
        tracer: &Tracer<'_>,
        i: usize,
        j: usize,
        out: &mut Self,
        stack: &mut WalkStack,
    ) -> RayResult {
        if out.terminated || out.walk.phase == WalkPhase::Ended {
            return RayResult::MISS;
        }
        let (st, res) = tracer.trace(i, j, *out, stack);
        *out = st;
        res
    }
}
