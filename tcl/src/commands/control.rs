//! `set_control`, `get_control`, `set_quality`, `get_quality` and `quit_vfleet`.

use super::{session, usage};
use crate::args::{boolean, expect_args, finite_float, float, tcl_error};
use molt::types::{ContextID, MoltResult, Value};
use molt::Interp;

/// The `set_control` keys in the order the original tests them; a key matches when the
/// word *starts with* one of these (so `use_lighting` is `use_light`).
pub const CONTROL_KEYS: &[&str] = &[
    "use_light",
    "fast_light",
    "trilin",
    "specular",
    "mipmap",
    "opacity",
    "progress",
    "light_cache",
    "renderer",
    "corners",
];

/// The names `set_control corners` takes, with the trilinear corners each means.
pub const CORNERS: &[(&str, vfleet::render::TrilinearCorners)] = &[
    ("original", vfleet::render::TrilinearCorners::Original),
    ("exact", vfleet::render::TrilinearCorners::Exact),
];

/// The names `set_control light_cache` takes, with the cache each means.
pub const LIGHT_CACHES: &[(&str, vfleet::render::FastLightCache)] = &[
    ("gradient", vfleet::render::FastLightCache::PerGradient),
    ("first", vfleet::render::FastLightCache::FirstCome),
    ("centre", vfleet::render::FastLightCache::BinCentre),
];

/// `set_control key value`: a rendering option (Tcl boolean) or the opacity scale (real).
/// The opacity scale is remembered for sample volumes built later (quirk C-16 fixed).
/// `progress` (not in the original) takes a boolean or a frame count: see
/// [`crate::progress::ProgressMode::parse`]. `light_cache` (not in the original) picks
/// the fast-lighting cache by a name of [`LIGHT_CACHES`]
/// ([`vfleet::render::FastLightCache`]). `renderer` (not in the original) picks the
/// renderer: `raycast` (the default) or `shearwarp` ([`vfleet::render::Renderer`]).
/// `corners` (not in the original) picks trilinear mode's corners: `original` (the
/// default, the original's cache with its stale low-face corners, quirk T-1) or `exact`
/// ([`vfleet::render::TrilinearCorners`]).
pub fn cmd_set_control(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    expect_args(argv, 3, usage("set_control"))?;
    let key = argv[1].as_str();
    let matched = control_key(key)?;
    let s = session(interp, ctx)?;
    let o = &mut s.settings.options;
    match matched {
        "use_light" => o.use_light = boolean(&argv[2])?,
        "fast_light" => o.fast_light = boolean(&argv[2])?,
        "trilin" => o.trilinear = boolean(&argv[2])?,
        "specular" => o.specular = boolean(&argv[2])?,
        "mipmap" => o.mipmap = boolean(&argv[2])?,
        "light_cache" => {
            let name = argv[2].as_str();
            s.settings.fast_light_cache = LIGHT_CACHES
                .iter()
                .find(|(n, _)| *n == name)
                .map(|(_, c)| *c)
                .ok_or_else(|| {
                    tcl_error(format!(
                        "bad light cache \"{name}\": must be gradient, first, or centre"
                    ))
                })?;
        }
        "renderer" => {
            let name = argv[2].as_str();
            s.settings.renderer = vfleet::render::Renderer::from_name(name).ok_or_else(|| {
                tcl_error(format!(
                    "bad renderer \"{name}\": must be raycast or shearwarp"
                ))
            })?;
        }
        "corners" => {
            let name = argv[2].as_str();
            s.settings.trilinear_corners = CORNERS
                .iter()
                .find(|(n, _)| *n == name)
                .map(|(_, c)| *c)
                .ok_or_else(|| {
                    tcl_error(format!("bad corners \"{name}\": must be original or exact"))
                })?;
        }
        "progress" => match crate::progress::ProgressMode::parse(&argv[2]) {
            Some(mode) => s.progress.set_mode(mode),
            None => {
                return Err(tcl_error(format!(
                    "bad progress \"{}\": must be a boolean or a number of frames",
                    argv[2].as_str()
                )))
            }
        },
        _ => {
            let v = finite_float(&argv[2])?;
            if v < 0.0 {
                return Err(tcl_error(format!(
                    "bad opacity scale \"{}\": must be a non-negative number",
                    argv[2].as_str()
                )));
            }
            s.settings.opacity_scale = v;
        }
    }
    Ok(Value::empty())
}

/// `quit_vfleet`: shuts the renderers down and exits with status 0.
pub fn cmd_quit_vfleet(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    expect_args(argv, 1, usage("quit_vfleet"))?;
    session(interp, ctx)?.shutdown();
    crate::exit(0)
}

fn control_key(key: &str) -> Result<&'static str, molt::types::Exception> {
    CONTROL_KEYS
        .iter()
        .copied()
        .find(|k| key.starts_with(*k))
        .ok_or_else(|| {
            tcl_error(format!(
            "bad key \"{key}\": must be use_light, fast_light, trilin, specular, mipmap, opacity, progress, light_cache, renderer, or corners"
        ))
        })
}

/// `get_control key`: the current value of a `set_control` setting (`1`/`0`, or the
/// opacity scale).
pub fn cmd_get_control(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    expect_args(argv, 2, usage("get_control"))?;
    let key = control_key(argv[1].as_str())?;
    let s = session(interp, ctx)?;
    let o = &s.settings.options;
    let flag = |b: bool| Ok(Value::from(b as i64));
    match key {
        "use_light" => flag(o.use_light),
        "fast_light" => flag(o.fast_light),
        "trilin" => flag(o.trilinear),
        "specular" => flag(o.specular),
        "mipmap" => flag(o.mipmap),
        "progress" => Ok(Value::from(s.progress.mode.value())),
        "renderer" => Ok(Value::from(s.settings.renderer.name())),
        "corners" => Ok(Value::from(
            CORNERS
                .iter()
                .find(|(_, c)| *c == s.settings.trilinear_corners)
                .map_or("original", |(n, _)| *n),
        )),
        "light_cache" => Ok(Value::from(
            LIGHT_CACHES
                .iter()
                .find(|(_, c)| *c == s.settings.fast_light_cache)
                .map_or("gradient", |(n, _)| *n),
        )),
        _ => Ok(Value::from(tcl86::format::tcl_double(
            format!("{}", s.settings.opacity_scale)
                .parse()
                .unwrap_or(0.0),
        ))),
    }
}

/// The quality settings of the original's Quality dialog, scriptable here.
pub const QUALITY_KEYS: &[&str] = &["opacity_limit", "color_comp_error", "opacity_minimum"];

fn quality_key(key: &str) -> Result<&'static str, molt::types::Exception> {
    QUALITY_KEYS
        .iter()
        .copied()
        .find(|k| key.starts_with(*k))
        .ok_or_else(|| {
            tcl_error(format!(
                "bad key \"{key}\": must be opacity_limit, color_comp_error, or opacity_minimum"
            ))
        })
}

/// `set_quality key value`: `opacity_limit` and `color_comp_error` are reals 0..1 (the
/// dialog's sliders, 2 decimals, stored as bytes `rnd8(v)`: 0.90 → 230), `opacity_minimum`
/// an integer 1..100 compared with cell alpha bytes.
pub fn cmd_set_quality(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    expect_args(argv, 3, usage("set_quality"))?;
    let key = quality_key(argv[1].as_str())?;
    let bad = |range: &str| {
        tcl_error(format!(
            "bad {key} \"{}\": must be {range}",
            argv[2].as_str()
        ))
    };
    let q = &mut session(interp, ctx)?.settings.quality;
    match key {
        "opacity_minimum" => {
            let v = crate::args::int(&argv[2])?;
            if !(1..=100).contains(&v) {
                return Err(bad("an integer from 1 to 100"));
            }
            q.opacity_min = v as u8;
        }
        _ => {
            let v = float(&argv[2])?;
            if !(0.0..=1.0).contains(&v) {
                return Err(bad("a number from 0 to 1"));
            }
            let byte = vfleet::color::rnd8((v * 100.0).round() / 100.0);
            if key == "opacity_limit" {
                q.opacity_limit = byte;
            } else {
                q.color_comp_error = byte;
            }
        }
    }
    Ok(Value::empty())
}

/// `get_quality key`: the current quality value, as `set_quality` takes it.
pub fn cmd_get_quality(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    expect_args(argv, 2, usage("get_quality"))?;
    let key = quality_key(argv[1].as_str())?;
    let q = session(interp, ctx)?.settings.quality;
    let slider = |b: u8| {
        let v = (b as f64 / 255.0 * 100.0).round() / 100.0;
        Value::from(tcl86::format::tcl_double(v))
    };
    Ok(match key {
        "opacity_limit" => slider(q.opacity_limit),
        "color_comp_error" => slider(q.color_comp_error),
        _ => Value::from(q.opacity_min as i64),
    })
}
