//! *Save session as script* (not in the original): the session's state written as a Tcl
//! script that `vfleet FILE` replays to the same picture.
//!
//! The script sets, in this order: the image size, the renderer options and opacity
//! scale, the quality settings, the image type, the data volumes (absolute paths, in list
//! order), the transfer function (written beside the script as a `.tfn` file and loaded
//! from there, found through `info script`), the camera list, the camera, the exact
//! model orientation (`set_orientation` with shortest round-trip numbers), the geometric
//! primitives when there are any (`geometry clear`, then one `geometry` command each; their
//! ids are renumbered from where the replaying session stands), and ends with
//! `render`; given an argument (`vfleet session.tcl out.tiff`) it also saves the image.
//! Numbers are written so that they parse back to the same 32-bit floats, so the replayed
//! render is bit for bit the session's.

use crate::session::Session;
use std::fmt::Write as _;
use vfleet::camera::Camera;

/// A word for a Tcl script: braced when it holds anything Tcl would interpret.
pub fn tcl_word(s: &str) -> String {
    let plain = !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "/._-+:,=@%".contains(c));
    if plain {
        s.to_string()
    } else if !s.contains(['{', '}', '\\']) {
        format!("{{{s}}}")
    } else {
        // Backslash-escape every special character.
        let mut out = String::new();
        for c in s.chars() {
            if "{}[]$\"\\; \t\n".contains(c) {
                out.push('\\');
            }
            out.push(c);
        }
        out
    }
}

fn camera_lines(out: &mut String, c: &Camera) {
    let v = |v: glam::Vec3| format!("{} {} {}", v.x, v.y, v.z);
    let _ = writeln!(out, "camera set_from {}", v(c.from));
    let _ = writeln!(out, "camera set_at {}", v(c.at));
    let _ = writeln!(out, "camera set_up {}", v(c.up));
    let _ = writeln!(out, "camera set_fovea {}", c.fovea_deg);
    let _ = writeln!(out, "camera set_hither_yon {} {}", c.hither, c.yon);
    let _ = writeln!(
        out,
        "camera {}",
        if c.parallel {
            "parallel"
        } else {
            "perspective"
        }
    );
}

/// The script for `session`. `tfn_name` is the file name (beside the script) that the
/// transfer function is saved to by the caller; it is only referred to when the session
/// has one. Volumes loaded remotely are loaded remotely again.
pub fn session_script(session: &Session, tfn_name: &str) -> String {
    let mut out = String::new();
    out.push_str("# A VFleet session, written by save_session.\n");
    out.push_str("# Replay it with: vfleet THIS_FILE ?IMAGE_FILE?\n");
    let (w, h) = session.size;
    let _ = writeln!(out, "resize_image {w} {h}");
    let o = &session.settings.options;
    for (key, on) in [
        ("use_light", o.use_light),
        ("fast_light", o.fast_light),
        ("specular", o.specular),
        ("trilin", o.trilinear),
        ("mipmap", o.mipmap),
    ] {
        let _ = writeln!(out, "set_control {key} {}", on as u8);
    }
    let _ = writeln!(
        out,
        "set_control opacity {}",
        session.settings.opacity_scale
    );
    if let Some((name, _)) = crate::commands::control::LIGHT_CACHES
        .iter()
        .find(|(_, c)| *c == session.settings.fast_light_cache)
    {
        let _ = writeln!(out, "set_control light_cache {name}");
    }
    if session.settings.renderer != vfleet::render::Renderer::default() {
        let _ = writeln!(
            out,
            "set_control renderer {}",
            session.settings.renderer.name()
        );
    }
    if session.settings.trilinear_corners != vfleet::render::TrilinearCorners::default() {
        if let Some((name, _)) = crate::commands::control::CORNERS
            .iter()
            .find(|(_, c)| *c == session.settings.trilinear_corners)
        {
            let _ = writeln!(out, "set_control corners {name}");
        }
    }
    let q = session.settings.quality;
    let slider = |b: u8| tcl86::format::tcl_double((b as f64 / 255.0 * 100.0).round() / 100.0);
    let _ = writeln!(out, "set_quality opacity_limit {}", slider(q.opacity_limit));
    let _ = writeln!(
        out,
        "set_quality color_comp_error {}",
        slider(q.color_comp_error)
    );
    let _ = writeln!(out, "set_quality opacity_minimum {}", q.opacity_min);
    if let Some(t) = session.image_type {
        let _ = writeln!(out, "set_image_type {}", t.name());
    }
    for (vol, info) in session.volumes().iter().zip(session.infos()) {
        let path = std::path::absolute(&info.path).unwrap_or_else(|_| info.path.clone());
        let verb = if vol.data.is_empty() {
            "load_remote_data"
        } else {
            "load_data"
        };
        let _ = writeln!(out, "{verb} {}", tcl_word(&path.to_string_lossy()));
    }
    if session.tfun().is_some() {
        let _ = writeln!(
            out,
            "load_tfun [file join [file dirname [info script]] {}]",
            tcl_word(tfn_name)
        );
    }
    out.push_str("camera clear_list\n");
    for c in &session.camera_list {
        camera_lines(&mut out, c);
        out.push_str("camera add_cam_to_list\n");
    }
    camera_lines(&mut out, &session.camera);
    let rows = session.orientation.rows();
    let nums: Vec<String> = rows.iter().flatten().map(|x| x.to_string()).collect();
    let _ = writeln!(out, "set_orientation {}", nums.join(" "));
    if !session.primitives().is_empty() {
        out.push_str("geometry clear\n");
        for line in vfleet::primitives::script(session.primitives()).lines() {
            if !line.starts_with('#') {
                let _ = writeln!(out, "{line}");
            }
        }
    }
    if session.volumes().is_empty() || session.tfun().is_none() {
        out.push_str("# (nothing to render: no data or no transfer function when saved)\n");
    } else {
        out.push_str("render\n");
        out.push_str("if {$argc > 0} { save_image [lindex $argv 0] }\n");
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_are_quoted_only_when_needed() {
        assert_eq!(tcl_word("/data/vortices.hdf"), "/data/vortices.hdf");
        assert_eq!(tcl_word("/my data/a b.hdf"), "{/my data/a b.hdf}");
        assert_eq!(tcl_word("a$b"), "{a$b}");
        assert_eq!(tcl_word("a{b"), "a\\{b");
        assert_eq!(tcl_word(""), "{}");
    }
}
