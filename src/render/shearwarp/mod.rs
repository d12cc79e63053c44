//! The shear-warp renderer (Lacroute & Levoy, SIGGRAPH 1994): the alternative to the ray
//! caster, for fast previews. It works from the same classified sample volume — the
//! leaves of the [`SampleVolume`] the ray caster walks — with the same transfer function,
//! lighting ([`crate::render::light`]), opacity scale and extinction model.
//!
//! * `factor` — the view factored into a per-slice shear (and scale, in
//!   perspective) onto the base plane and a 2-D warp to the final image;
//! * `encode` — the run-length encoding of the voxels along one principal axis;
//! * `shade` — lighting and the opacity correction of one slice step;
//! * `scanline` — a voxel scanline held for compositing, and where its taps come from;
//! * `composite` — front-to-back compositing of the slices into the intermediate image,
//!   skipping transparent voxels and opaque pixels, in parallel bands of scanlines;
//! * `warp` — the intermediate image resampled into the final one.
//!
//! # Encodings: built lazily, kept within a memory budget
//!
//! An encoding serves the views whose principal axis is its axis. [`ShearWarp`] builds
//! the one a view needs when it first needs it and keeps it for later frames; it keeps
//! the encodings of other axes too while their sum stays within **2× the sample volume's
//! own cost** ([`SampleVolume::cell_bytes`]), dropping the least recently used first (the
//! one in use is always kept). An encoding costs 4 bytes per stored voxel and 8 per
//! distinct classification (colour, opacity and gradient) where voxels share
//! classifications (at least 4 voxels a classification on average), else 8 bytes per
//! stored voxel and no table; and 4 per run, 16 per scanline and 8 per group of
//! neighbouring scanlines holding runs ([`ShearWarp::encoding_bytes`]). For a dense volume
//! that is between about 4 and 10 bytes per voxel against the sample volume's 9.2, so at
//! least one encoding fits, usually two; for a mostly transparent one all three do.
//! Measured (`shearwarp_bench`): 0.19 bytes per voxel on synth256 against its sample
//! volume's 1.45, 0.23 against 1.03 on the 256³ demo, 0.18 against 0.64 on the 512³ demo.
//!
//! # The quality settings
//!
//! * **Opacity Minimum**: voxels whose alpha byte is below it are transparent (left out of
//!   the runs), as the ray caster skips such cells;
//! * **Opacity Limit**: an intermediate pixel that reaches it takes no more samples and is
//!   made opaque (divided by its opacity), as the ray caster's rays are;
//! * **Color Comp Error** and the accuracy rule have no meaning here: there is no
//!   hierarchy of cells to accept or descend. Mipmapping has none either (each slice is
//!   resampled at intermediate-pixel spacing); trilinear is what the method does anyway
//!   (bilinear within a slice, slices composited along the ray).
//! * Fast lighting's `FirstCome` bins depend on the ray caster's trace order: here they
//!   are the per-gradient factors (`PerGradient`).
//!
//! # Limits
//!
//! The opacity correction uses one slice-step length per image (the central ray's in
//! perspective). In perspective, from inside the volume, only views whose rays all travel
//! the same way along one of its axes can be factored; otherwise
//! [`ShearWarpError::InsideView`] says to use the ray caster.

mod composite;
mod encode;
mod factor;
mod scanline;
mod segment;
mod shade;
mod warp;

use crate::image::Image;
use crate::render::light::{FastLight, Light};
use crate::render::RenderError;
use crate::render::{FastLightCache, RenderOutput, RenderSettings, RenderStats, View};
use crate::sample::SampleVolume;
use encode::Encoding;
use factor::{FactorError, Factorization};
use shade::{Lighting, Shader};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

/// Why the shear-warp renderer could not render a view.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ShearWarpError {
    /// A camera, model rotation, sample volume or opacity scale no renderer can use (the
    /// ray caster's checks).
    #[error(transparent)]
    Inputs(#[from] RenderError),
    /// A perspective view from inside the volume that the method cannot factor.
    #[error(
        "the shear-warp renderer cannot draw this view: the eye is inside the volume and \
         the image's rays do not all travel the same way along one of the volume's axes, \
         so some slices would lie behind the eye (narrow the fovea or look along an axis, \
         or use the ray caster: set_control renderer raycast)"
    )]
    InsideView,
    /// A scanline is longer than the encoding's 16-bit run lengths.
    #[error("the shear-warp renderer handles at most 65535 voxels per axis, not {0}")]
    TooLong(usize),
}

/// The shear-warp renderer: the run-length encodings it has built (see the module
/// documentation), kept between renders of the same sample volume.
#[derive(Default)]
pub struct ShearWarp {
    /// The encodings, most recently used last.
    encodings: Vec<Arc<Encoding>>,
    /// Which sample volume they encode: its leaves' address, cell count and dims.
    source: Option<(usize, usize, [usize; 3])>,
    /// The last render's intermediate image, whose memory the next one reuses (16 bytes
    /// per intermediate pixel: about 1.5 MB for a 256³ volume).
    scratch: Vec<[f32; 4]>,
}

impl ShearWarp {
    /// A renderer with no encodings yet.
    pub fn new() -> Self {
        ShearWarp::default()
    }

    /// Drops the encodings. Call it after changing a sample volume in place (a new or
    /// regenerated sample volume at another address is noticed by itself).
    pub fn forget(&mut self) {
        self.encodings.clear();
        self.source = None;
    }

    /// Bytes held by the encodings kept.
    pub fn encoding_bytes(&self) -> usize {
        self.encodings.iter().map(|e| e.bytes()).sum()
    }

    /// Principal axes (0 = x, 1 = y, 2 = z of object space) of the encodings kept, least
    /// recently used first.
    pub fn encoded_axes(&self) -> Vec<usize> {
        self.encodings.iter().map(|e| e.axis).collect()
    }

    /// Renders `sv` (whose grid box is in object space) as seen by `view` into a full-view
    /// `view.width × view.height` image (premultiplied, row 0 at the top), using the
    /// current rayon thread pool; the image is the same for any thread count. `abort` is
    /// checked before each band of intermediate scanlines.
    ///
    /// The output's rectangle holds every pixel drawn (all others are transparent black).
    /// Its counters mean: `rays_traced` intermediate pixels that took a sample,
    /// `rays_terminated` those stopped by the Opacity Limit, `cells_visited` voxels
    /// shaded, `cells_integrated` samples composited.
    pub fn render(
        &mut self,
        sv: &SampleVolume,
        view: &View,
        settings: &RenderSettings,
        abort: &AtomicBool,
    ) -> Result<RenderOutput, ShearWarpError> {
        let (f, inter) = self.intermediate(sv, view, settings, abort)?;
        let mut image = Image::new(view.width, view.height);
        let Some(inter) = inter else {
            let rect = warp::warp(&f, &[], None, &Default::default(), &mut image);
            return Ok(RenderOutput {
                image,
                rect,
                stats: RenderStats::default(),
                aborted: false,
            });
        };
        let (counts, aborted) = (inter.counts, inter.aborted);
        let rect = warp::warp(&f, &inter.pixels, inter.drawn, &inter.runs, &mut image);
        self.scratch = inter.pixels;
        Ok(RenderOutput {
            image,
            rect,
            stats: RenderStats {
                rays_traced: counts.pixels_hit,
                rays_terminated: counts.pixels_terminated,
                cells_visited: counts.voxels_shaded,
                cells_integrated: counts.samples,
            },
            aborted,
        })
    }

    /// The view's factorization and its intermediate image (`None` when no slice or no
    /// intermediate pixel is in view): the render up to the warp.
    fn intermediate(
        &mut self,
        sv: &SampleVolume,
        view: &View,
        settings: &RenderSettings,
        abort: &AtomicBool,
    ) -> Result<(Factorization, Option<composite::Intermediate>), ShearWarpError> {
        let rays = crate::render::raycaster::check_inputs(sv, view, settings)?;
        // A piece of a split volume renders with the full volume's spacing.
        let spacing = sv.placement.full.spacing();
        let f = Factorization::new(
            rays,
            &view.model,
            sv.leaves().dims(),
            sv.grid.bbox.min,
            spacing,
            view.camera.hither,
            view.camera.yon,
        )
        .map_err(|e| match e {
            FactorError::InsideView => ShearWarpError::InsideView,
        })?;
        if f.slices.is_empty() || f.width == 0 {
            return Ok((f, None));
        }
        let enc = self.encoding(sv, f.axis, settings.quality.opacity_min.max(1))?;
        let shader = shader(view, settings, spacing, f.step_len, &enc);
        let limit = settings.quality.opacity_limit;
        let scratch = std::mem::take(&mut self.scratch);
        let inter = composite::composite(&enc, &f, &shader, limit, abort, scratch);
        Ok((f, Some(inter)))
    }

    /// The encoding of `sv` along `axis` with transparency threshold `threshold`: kept, or
    /// built now (and kept within the budget).
    fn encoding(
        &mut self,
        sv: &SampleVolume,
        axis: usize,
        threshold: u8,
    ) -> Result<Arc<Encoding>, ShearWarpError> {
        let leaves = sv.leaves();
        let key = (
            leaves.cells().as_ptr() as usize,
            leaves.cells().len(),
            leaves.dims(),
        );
        if self.source != Some(key) {
            self.forget();
            self.source = Some(key);
        }
        if let Some(at) = self
            .encodings
            .iter()
            .position(|e| e.axis == axis && e.threshold == threshold)
        {
            let e = self.encodings.remove(at);
            self.encodings.push(e.clone());
            return Ok(e);
        }
        let e =
            Arc::new(Encoding::new(sv, axis, threshold).map_err(|t| ShearWarpError::TooLong(t.0))?);
        self.encodings.retain(|o| o.threshold == threshold);
        self.encodings.push(e.clone());
        let budget = 2 * sv.cell_bytes();
        while self.encodings.len() > 1 && self.encoding_bytes() > budget {
            self.encodings.remove(0);
        }
        Ok(e)
    }
}

/// The shading of a render: the ray caster's lighting for the view's model rotation, its
/// `size_scale` (opacity scale per leaf voxel of the largest inverse spacing) over one
/// slice step of `step_len` world units, for the voxels of `enc`.
fn shader(
    view: &View,
    settings: &RenderSettings,
    spacing: glam::Vec3,
    step_len: f32,
    enc: &Encoding,
) -> Shader {
    let opts = settings.options;
    let view_dir = (view.model.transpose() * view.camera.basis().map_or(glam::Vec3::Z, |b| b.look))
        .normalize_or_zero();
    let lighting = if !opts.use_light {
        Lighting::Off
    } else {
        let light = Light::for_model(&view.model);
        match (opts.fast_light, settings.fast_light_cache) {
            (false, _) => Lighting::Exact(light),
            (true, FastLightCache::BinCentre) => {
                Lighting::FastBins(FastLight::new(&light, view_dir, opts.specular))
            }
            (true, _) => Lighting::FastPerGradient(light),
        }
    };
    let size_scale = settings.opacity_scale * (glam::Vec3::ONE / spacing).max_element();
    Shader::new(
        lighting,
        opts.specular,
        view_dir,
        size_scale * step_len,
        enc.tabled().then_some(&enc.classes[..]),
    )
}

/// Renders with a fresh [`ShearWarp`] (no encodings kept); see [`ShearWarp::render`].
pub fn render(
    sv: &SampleVolume,
    view: &View,
    settings: &RenderSettings,
    abort: &AtomicBool,
) -> Result<RenderOutput, ShearWarpError> {
    ShearWarp::new().render(sv, view, settings, abort)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::Camera;
    use crate::render::{ScreenRect, View};

    /// The views the warp's tests draw `sv` from (181 × 163 pixels, whether in parallel
    /// projection first): the start-up camera in parallel projection and in perspective,
    /// each with the model unturned, turned about `z`, and turned about `y` and `x`.
    pub(super) fn test_views(sv: &SampleVolume) -> Vec<(bool, View)> {
        let mut views = Vec::new();
        for parallel in [true, false] {
            for model in [
                glam::Mat3::IDENTITY,
                glam::Mat3::from_rotation_z(0.3),
                glam::Mat3::from_rotation_y(0.5) * glam::Mat3::from_rotation_x(0.35),
            ] {
                let mut cam = Camera::for_bbox(&sv.grid.bbox);
                cam.parallel = parallel;
                let mut view = View::new(cam, 181, 163);
                view.model = model;
                views.push((parallel, view));
            }
        }
        views
    }

    /// The warp visits only the final pixels whose taps can reach a drawn run of the
    /// intermediate image; warping every pixel instead gives the same bits.
    #[test]
    fn the_warp_narrowed_to_the_drawn_runs_draws_the_same_picture() {
        let sv = crate::sample::tests::sparse_demo([90, 76, 84]);
        let settings = RenderSettings::default();
        let abort = AtomicBool::new(false);
        let mut sw = ShearWarp::new();
        let mut several = false;
        for (parallel, view) in test_views(&sv) {
            let model = view.model;
            let (f, inter) = sw.intermediate(&sv, &view, &settings, &abort).unwrap();
            let inter = inter.expect("in view");
            several |= (0..inter.runs.rows()).any(|v| inter.runs.row(v).len() > 1);
            let mut narrowed = Image::new(view.width, view.height);
            let mut every = Image::new(view.width, view.height);
            let r = warp::warp(&f, &inter.pixels, inter.drawn, &inter.runs, &mut narrowed);
            let all = ScreenRect {
                x0: 0,
                y0: 0,
                x1: f.width,
                y1: f.height,
            };
            warp::warp(
                &f,
                &inter.pixels,
                Some(all),
                &Default::default(),
                &mut every,
            );
            assert!(r.is_some());
            assert!(
                narrowed.pixels == every.pixels,
                "parallel {parallel}, {model}"
            );
        }
        assert!(several, "some intermediate row holds more than one run");
    }

    /// The bands of intermediate scanlines cover the image once, in order, at most as
    /// many as asked, each of at least `BAND_ROWS` scanlines.
    #[test]
    fn the_bands_cover_the_intermediate_image_once() {
        let sv = crate::sample::tests::sparse_demo([90, 76, 84]);
        let settings = RenderSettings::default();
        let abort = AtomicBool::new(false);
        let mut sw = ShearWarp::new();
        for parallel in [true, false] {
            let mut cam = Camera::for_bbox(&sv.grid.bbox);
            cam.parallel = parallel;
            let mut view = View::new(cam, 181, 163);
            view.model = glam::Mat3::from_rotation_y(0.5) * glam::Mat3::from_rotation_x(0.35);
            let (f, _) = sw.intermediate(&sv, &view, &settings, &abort).unwrap();
            let enc = sw.encoding(&sv, f.axis, 1).unwrap();
            for n in 1..=24 {
                let starts = composite::band_starts(&enc, &f, n);
                assert_eq!(starts.first(), Some(&0));
                assert_eq!(starts.last(), Some(&f.height));
                assert!(starts.len() - 1 <= n, "{n} bands asked, {starts:?}");
                assert!(
                    starts
                        .windows(2)
                        .all(|b| b[1] >= b[0] + composite::BAND_ROWS),
                    "{starts:?}"
                );
            }
        }
    }
}
