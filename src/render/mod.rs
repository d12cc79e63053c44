//! The ray caster: rays from the camera walk the sample volume's oct-pyramid front to back
//! (semantics §5).
//!
//! * [`settings`] — [`RenderOptions`], [`Quality`], [`RenderSettings`], [`View`];
//! * [`light`] — the fixed directional light, diffuse/specular shading, fast lighting;
//! * `first_come` — the original's fast-lighting bins, filled in its trace order;
//! * `traverse` — the hierarchical walk through the pyramid;
//! * [`raycaster`] — [`RayCaster`] and [`render`]: rays, clipping, the walk's acceptance
//!   rules, ray splatting and the final pixel, multithreaded over image tiles;
//! * [`shearwarp`] — the alternative renderer, [`ShearWarp`]: shear-warp factorization,
//!   run-length encoded slices composited front to back, the 2-D warp.
//!
//! Spaces: the camera lives in world space; rays are mapped into the volume's object space
//! with `Mᵀ` (the model rotation's transpose), where the sample volume's grid box is.
//! Images are premultiplied RGBA, row 0 at the top.

mod first_come;
pub mod light;
pub mod raycaster;
pub mod settings;
pub mod shearwarp;
mod traverse;

pub use raycaster::{
    render, screen_rows, tracing_instruction_set, use_wide_instructions, PassOutput, RayCaster,
    RayState, RayStates, RenderError, RenderOutput, RenderStats, ScreenRect, WalkPhase, WalkPoint,
    TILE_ROWS,
};
pub use settings::{
    AccuracyRule, FastLightCache, MipmapBlend, Quality, RenderOptions, RenderSettings, Renderer,
    TrilinearCorners, View,
};
pub use shearwarp::{ShearWarp, ShearWarpError};
