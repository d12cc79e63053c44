//! VolPack (Lacroute's shear-warp library, Debian's `libvolpack1-dev`) driven on the
//! classified volume our renderers use, for the shear-warp comparison: the same leaf
//! colours, lit once for the view by our lighting (fast lighting, per-gradient factors),
//! and the same opacities (each voxel's opacity over one voxel of path,
//! `1 − exp(−a·opacity_scale·N·spacing)`, which VolPack corrects for the viewing angle
//! itself). Parallel projection only (VolPack's), cubic volumes over `[-0.5, 0.5]³` (the
//! unit cube VolPack scales every volume into), the camera along +z with up +y.

use std::os::raw::{c_double, c_float, c_int, c_void};
use vfleet::color::{b2f, min1, trn8};
use vfleet::image::Image;
use vfleet::render::light::Light;
use vfleet::render::{RenderSettings, View};
use vfleet::sample::SampleVolume;

#[allow(non_camel_case_types)]
type vpContext = c_void;

#[link(name = "volpack")]
extern "C" {
    fn vpCreateContext() -> *mut vpContext;
    fn vpDestroyContext(vpc: *mut vpContext);
    fn vpSetVolumeSize(vpc: *mut vpContext, x: c_int, y: c_int, z: c_int) -> c_int;
    fn vpSetVoxelSize(
        vpc: *mut vpContext,
        bytes: c_int,
        fields: c_int,
        shade_fields: c_int,
        clsfy_fields: c_int,
    ) -> c_int;
    fn vpSetVoxelField(
        vpc: *mut vpContext,
        num: c_int,
        size: c_int,
        offset: c_int,
        max: c_int,
    ) -> c_int;
    fn vpSetRawVoxels(
        vpc: *mut vpContext,
        voxels: *mut c_void,
        size: c_int,
        xs: c_int,
        ys: c_int,
        zs: c_int,
    ) -> c_int;
    fn vpSetClassifierTable(
        vpc: *mut vpContext,
        param: c_int,
        field: c_int,
        table: *mut c_float,
        size: c_int,
    ) -> c_int;
    fn vpClassifyVolume(vpc: *mut vpContext) -> c_int;
    fn vpSetLookupShader(
        vpc: *mut vpContext,
        channels: c_int,
        materials: c_int,
        color_field: c_int,
        color_table: *mut c_float,
        color_size: c_int,
        weight_field: c_int,
        weight_table: *mut c_float,
        weight_size: c_int,
    ) -> c_int;
    fn vpSetd(vpc: *mut vpContext, option: c_int, value: c_double) -> c_int;
    fn vpCurrentMatrix(vpc: *mut vpContext, m: c_int) -> c_int;
    fn vpIdentityMatrix(vpc: *mut vpContext) -> c_int;
    fn vpSetMatrix(vpc: *mut vpContext, m: *const [c_double; 4]) -> c_int;
    fn vpWindow(
        vpc: *mut vpContext,
        kind: c_int,
        l: c_double,
        r: c_double,
        b: c_double,
        t: c_double,
        n: c_double,
        f: c_double,
    ) -> c_int;
    fn vpSetImage(
        vpc: *mut vpContext,
        image: *mut u8,
        w: c_int,
        h: c_int,
        scan: c_int,
        kind: c_int,
    ) -> c_int;
    fn vpRenderClassifiedVolume(vpc: *mut vpContext) -> c_int;
    fn vpGetErrorString(code: c_int) -> *const std::os::raw::c_char;
}

const VP_MIN_VOXEL_OPACITY: c_int = 1014;
const VP_MAX_RAY_OPACITY: c_int = 1043;
const VP_MODEL: c_int = 0;
const VP_VIEW: c_int = 1;
const VP_PROJECT: c_int = 2;
const VP_PARALLEL: c_int = 2400;
const VP_RGBA: c_int = 5004;

fn check(what: &str, code: c_int) -> anyhow::Result<()> {
    if code == 0 {
        return Ok(());
    }
    // SAFETY: VolPack returns a static string for every code.
    let text = unsafe { std::ffi::CStr::from_ptr(vpGetErrorString(code)) };
    anyhow::bail!("VolPack {what}: {}", text.to_string_lossy())
}

/// A VolPack context holding one classified volume, lit for one model rotation.
pub struct Volpack {
    vpc: *mut vpContext,
    _voxels: Vec<u8>,
    _opacity: Vec<c_float>,
    _colors: Vec<c_float>,
    image: Vec<u8>,
    size: usize,
}

impl Drop for Volpack {
    fn drop(&mut self) {
        // SAFETY: the context was created by vpCreateContext and is destroyed once.
        unsafe { vpDestroyContext(self.vpc) }
    }
}

impl Volpack {
    /// Classifies `sv` (cubic) for `view` (parallel, camera on +z looking at the centre,
    /// up +y) and `settings` (fast lighting or none; Opacity Minimum and Limit).
    pub fn new(sv: &SampleVolume, view: &View, settings: &RenderSettings) -> anyhow::Result<Self> {
        let leaves = sv.leaves();
        let [nx, ny, nz] = leaves.dims();
        anyhow::ensure!(
            nx == ny && ny == nz,
            "VolPack comparison needs a cubic volume"
        );
        let light = Light::for_model(&view.model);
        // The palette of lit colours (bytes), index 0 for transparent voxels.
        let mut palette: Vec<[u8; 3]> = vec![[0, 0, 0]];
        let mut index = std::collections::HashMap::new();
        let mut voxels = vec![0u8; nx * ny * nz * 4];
        for ([i, j, k], c) in leaves.iter() {
            let a = c.rgba.a();
            if a == 0 {
                continue;
            }
            let f = if settings.options.use_light {
                b2f(trn8(light.diffuse_grad(c.grad)))
            } else {
                1.0
            };
            let [r, g, b, _] = c.rgba.0;
            let lit = [r, g, b].map(|x| trn8(min1(b2f(x) * f)));
            let n = *index.entry(lit).or_insert_with(|| {
                palette.push(lit);
                palette.len() - 1
            });
            anyhow::ensure!(n <= u16::MAX as usize, "more than 65535 lit colours");
            let at = ((k * ny + j) * nx + i) * 4;
            voxels[at..at + 2].copy_from_slice(&(n as u16).to_ne_bytes());
            voxels[at + 2] = a;
        }
        let tau = settings.opacity_scale * sv.grid.spacing().max_element() * nx as f32;
        let opacity: Vec<c_float> = (0..256)
            .map(|a| 1.0 - (-b2f(a as u8) * tau).exp())
            .collect();
        let colors: Vec<c_float> = palette
            .iter()
            .flat_map(|c| c.map(|x| x as c_float))
            .collect();
        let size = view.width;
        let image = vec![0u8; size * size * 4];
        // SAFETY: every pointer handed to VolPack stays alive (owned by the returned
        // value) as long as the context.
        unsafe {
            let vpc = vpCreateContext();
            anyhow::ensure!(!vpc.is_null(), "VolPack: no context");
            let min = settings.quality.opacity_min.max(1) as usize;
            let threshold = 0.5 * (opacity[min - 1] + opacity[min]) as f64;
            let palette_max = (palette.len() - 1) as c_int;
            let mut me = Volpack {
                vpc,
                _voxels: voxels,
                _opacity: opacity,
                _colors: colors,
                image,
                size,
            };
            let (voxels, opacity, colors) = (&mut me._voxels, &mut me._opacity, &mut me._colors);
            check(
                "size",
                vpSetVolumeSize(vpc, nx as c_int, ny as c_int, nz as c_int),
            )?;
            check("voxel", vpSetVoxelSize(vpc, 4, 2, 1, 1))?;
            check("field 0", vpSetVoxelField(vpc, 0, 2, 0, palette_max))?;
            check("field 1", vpSetVoxelField(vpc, 1, 1, 2, 255))?;
            check(
                "voxels",
                vpSetRawVoxels(
                    vpc,
                    voxels.as_mut_ptr().cast(),
                    voxels.len() as c_int,
                    4,
                    (4 * nx) as c_int,
                    (4 * nx * ny) as c_int,
                ),
            )?;
            check(
                "classifier",
                vpSetClassifierTable(vpc, 0, 1, opacity.as_mut_ptr(), (256 * 4) as c_int),
            )?;
            check("min opacity", vpSetd(vpc, VP_MIN_VOXEL_OPACITY, threshold))?;
            check(
                "max opacity",
                vpSetd(
                    vpc,
                    VP_MAX_RAY_OPACITY,
                    (settings.quality.opacity_limit as f64 - 0.5) / 255.0,
                ),
            )?;
            check("classify", vpClassifyVolume(vpc))?;
            check(
                "shader",
                vpSetLookupShader(
                    vpc,
                    3,
                    1,
                    0,
                    colors.as_mut_ptr(),
                    (colors.len() * 4) as c_int,
                    0,
                    std::ptr::null_mut(),
                    0,
                ),
            )?;
            // The model rotation; the view looks along −z (the camera on +z).
            let m = view.model;
            let rows: [[c_double; 4]; 4] = [
                [m.x_axis.x as f64, m.y_axis.x as f64, m.z_axis.x as f64, 0.0],
                [m.x_axis.y as f64, m.y_axis.y as f64, m.z_axis.y as f64, 0.0],
                [m.x_axis.z as f64, m.y_axis.z as f64, m.z_axis.z as f64, 0.0],
                [0.0, 0.0, 0.0, 1.0],
            ];
            check("model", vpCurrentMatrix(vpc, VP_MODEL))?;
            check("model", vpSetMatrix(vpc, rows.as_ptr()))?;
            check("view", vpCurrentMatrix(vpc, VP_VIEW))?;
            check("view", vpIdentityMatrix(vpc))?;
            let rays = view.camera.rays(size, size)?;
            let half = rays.pitch().0 as f64 * size as f64 / 2.0;
            check("projection", vpCurrentMatrix(vpc, VP_PROJECT))?;
            check("projection", vpIdentityMatrix(vpc))?;
            check(
                "window",
                vpWindow(vpc, VP_PARALLEL, -half, half, -half, half, -10.0, 10.0),
            )?;
            check(
                "image",
                vpSetImage(
                    vpc,
                    me.image.as_mut_ptr(),
                    size as c_int,
                    size as c_int,
                    (size * 4) as c_int,
                    VP_RGBA,
                ),
            )?;
            Ok(me)
        }
    }

    /// Renders one frame (VolPack's classified-volume renderer, one thread).
    pub fn render(&mut self) -> anyhow::Result<()> {
        // SAFETY: the context and everything it points at are alive.
        check("render", unsafe { vpRenderClassifiedVolume(self.vpc) })
    }

    /// The last frame as our image (premultiplied RGBA, row 0 at the top); `flip` turns
    /// VolPack's rows over (its row 0 is the bottom).
    pub fn image(&self, flip: bool) -> Image {
        let mut img = Image::new(self.size, self.size);
        for y in 0..self.size {
            let src = if flip { self.size - 1 - y } else { y };
            for x in 0..self.size {
                let p = &self.image[(src * self.size + x) * 4..][..4];
                img.set(x, y, vfleet::color::Rgba8([p[0], p[1], p[2], p[3]]));
            }
        }
        img
    }
}
