//! `help ?command? ?subcommand?`: what each VFleet command does, with every key, range
//! and default, written for this program (the usage lines come from [`super::USAGE`] and
//! the subcommand tables, so they cannot drift from what the commands check).

use super::{camera, control, data, geometry, tfun, USAGE};

/// What each command of [`USAGE`] does (and `help`): a sentence, then its details.
pub const COMMANDS: &[(&str, &str)] = &[
    (
        "load_data",
        "Appends a data volume read from FILENAME. An HDF4 or HDF5 file is recognised by its \
signature; a headerless raw file needs -format raw with its layout. The first volume fills \
the unit cube [-0.5, 0.5]³ (or the box -size gives); every later volume must have the first \
one's dimensions and takes its box. The camera is placed to see the first volume's box.\n\
options:\n\
\x20 -format auto|hdf4|hdf5|raw   the container (default auto: by the file's signature)\n\
\x20 -size x y z                  physical lengths, positive (first volume only): the box is\n\
\x20                              [-x/2, x/2] × [-y/2, y/2] × [-z/2, z/2]\n\
\x20 -dims nx ny nz               raw only: voxels along x, y, z (positive integers; x slowest)\n\
\x20 -type u8|u16|f32             raw only: the number type of a voxel\n\
\x20 -order native|little|big     raw only: byte order (default native)\n\
\x20 -header bytes                raw only: bytes to skip before the data (default 0)\n\
Values other than bytes are mapped to 0..255 over the file's stored range, or over the \
data's own minimum and maximum.",
    ),
    (
        "replace_data",
        "Replaces data volume INDEX (1-based, as data_info counts) with the volume read from \
FILENAME, which must have the same dimensions. An INDEX of 0 or less appends instead (as the \
original did); an INDEX past the last volume is an error.",
    ),
    (
        "load_remote_data",
        "Appends a data volume read on the renderers' MPI ranks: each ray caster reads only \
its own part of the file, so that the voxels never pass through this process and no rank \
holds the whole volume. Only under mpirun with renderers on other ranks (a build with the \
mpi feature); otherwise it fails. PATH is a path on the renderers' machines; a rank that \
cannot read it fails the load, naming the rank.",
    ),
    (
        "replace_remote_data",
        "As replace_data, with the volume read on the renderers' MPI ranks, each ray caster \
its own part (see load_remote_data).",
    ),
    (
        "load_tfun",
        "Makes the .tfn file FILENAME the transfer function, replacing the current one. A \
data volume must be loaded first. Colour values outside 0..255 are clamped and a misspelled \
type name is read as its type code says, as the original did; each such correction is a \
warning in the log (tfntool check reports them all).",
    ),
    (
        "render",
        "Renders the loaded data through the transfer function with the current camera, \
orientation and settings at the image size (resize_image), and waits for the picture. The \
sample volume is rebuilt first when the data or the transfer function changed. With no data \
or no transfer function it is an error. Ctrl-C (or the GUI's Abort) stops it: the result is \
the error \"render aborted\" and the partial picture is kept (save_image needs -partial \
to write it).",
    ),
    (
        "save_image",
        "Writes the last rendered picture to FILENAME, written to a temporary file and renamed \
(a link is followed; an existing file keeps its mode; a device or FIFO is written directly). \
The format: the one chosen with set_image_type if any, whatever the extension; otherwise the \
extension: .tif/.tiff TIFF, .ps/.eps PostScript, .png PNG, .ppm PPM, .jpg/.jpeg JPEG; \
otherwise TIFF. Pixels are RGBA with premultiplied alpha (PPM and JPEG drop alpha).\n\
options:\n\
\x20 -partial   write the picture of an aborted render too (refused without it)",
    ),
    (
        "rotate",
        "Turns the model by ANGLE degrees about the world axis (AXIS_X, AXIS_Y, AXIS_Z), on \
top of its current orientation (M ← R(axis, angle)·M). Numbers must be finite. A zero axis \
means the z axis, with a warning in the log. Takes effect at the next render; the sample \
volume is not rebuilt.",
    ),
    (
        "orient",
        "Sets the model's orientation to a turn of ANGLE degrees about the world axis (AXIS_X, \
AXIS_Y, AXIS_Z), forgetting earlier turns (M ← R(axis, angle)). Numbers must be finite; a \
zero axis means the z axis, with a warning in the log. \"orient 0 0 0 1\" is the start-up \
orientation.",
    ),
    (
        "resize_image",
        "Sets the size in pixels of the pictures later renders make: WIDTH and HEIGHT are \
integers from 1 to 16384. Default 300 × 300.",
    ),
    (
        "set_control",
        "Sets a rendering option. KEY matches when it starts with one of the names below \
(so use_lighting is use_light). A boolean is 1/0, true/false, yes/no or on/off.\n\
keys:\n\
\x20 use_light BOOLEAN    shade with the fixed white light from above and in front (ambient\n\
\x20                      0.6); off: the transfer function's colours unshaded (default 1)\n\
\x20 fast_light BOOLEAN   lighting from precomputed tables instead of per cell (default 1)\n\
\x20 trilin BOOLEAN       integrate the cells that fail the quality test with trilinear\n\
\x20                      interpolation (smoother, slower) (default 0)\n\
\x20 specular BOOLEAN     add specular highlights to lit cells (default 0)\n\
\x20 mipmap BOOLEAN       3D mipmapping: coarser levels where rays diverge (default 0)\n\
\x20 opacity REAL         opacity scale, a finite number ≥ 0, also for sample volumes built\n\
\x20                      later (default 1.0)\n\
\x20 progress VALUE       a spinner on the terminal during long renders and a line per saved\n\
\x20                      image: a boolean, or the number of frames a script will save, to\n\
\x20                      show N/TOTAL (default 0)\n\
\x20 light_cache NAME     how fast lighting caches its light: gradient (each gradient's own,\n\
\x20                      the default: the same picture for every -n), first (the original's\n\
\x20                      32768 bins, each filled by its first gradient in the original's\n\
\x20                      trace order: its pictures in local mode; with specular, one\n\
\x20                      thread), or centre (each bin at its centre gradient)\n\
\x20 renderer NAME        raycast (the default: the original's ray caster) or shearwarp (the\n\
\x20                      shear-warp renderer, for fast previews: same sample volume,\n\
\x20                      lighting and opacity; not for views from inside the volume whose\n\
\x20                      rays go every way)\n\
\x20 corners NAME         trilinear mode's corners: original (the default: the original's\n\
\x20                      cache, whose stale corners dim the box lines in the volume's low\n\
\x20                      faces, quirk T-1) or exact (the eight cells around each sample)",
    ),
    (
        "camera",
        "Reads or changes the camera, and keeps a list of cameras. Every change goes through \
the Camera Controls dialog's rounding: positions and distances to 3 decimals, the field of \
view to a whole number of degrees from 1 to 90. The camera starts looking at the first data \
volume's box from +z. \"help camera SUBCOMMAND\" for one.",
    ),
    (
        "tfun",
        "Edits the transfer function as the GUI's editor does. A node is named by its PATH, a \
list of 0-based child indices from the root ({} is the root; in a Mask, 0 is the mask child \
and 1 the input child). A failed edit changes nothing; a successful one makes the next \
render rebuild the sample volume. Kinds: Table, GradTable, Sum, SSum, Mask, Block, BoundBox. \
\"help tfun SUBCOMMAND\" for one.",
    ),
    (
        "set_orientation",
        "Sets the model orientation M (object to world) to the nine row-major entries given, \
exactly as given, or to one list of nine (set_orientation [get_orientation] restores it bit \
for bit). The matrix must be finite, orthonormal (M·Mᵀ within 0.001 of the identity) and a \
rotation (determinant > 0). The start-up orientation is 1 0 0 0 1 0 0 0 1.",
    ),
    (
        "get_orientation",
        "Returns the model orientation M (object to world) as a list of its nine row-major \
entries, each the shortest text that reads back as the same single-precision number.",
    ),
    (
        "quit_vfleet",
        "Shuts the renderers down and ends the program with status 0.",
    ),
    (
        "get_control",
        "Returns the value of a set_control KEY (any key set_control takes): 1 or 0 for the \
options, the opacity scale, or the progress setting.",
    ),
    (
        "set_quality",
        "Sets a quality setting of the original's Quality dialog.\n\
keys:\n\
\x20 opacity_limit REAL      0..1, 2 decimals: a ray stops once its accumulated opacity\n\
\x20                         reaches it (default 0.9)\n\
\x20 color_comp_error REAL   0..1, 2 decimals: how much colour error a coarse cell may\n\
\x20                         carry and still be used whole; 0 walks the finest cells\n\
\x20                         (default 0.05)\n\
\x20 opacity_minimum INT     1..100: cells whose opacity byte (0..255) is below it are\n\
\x20                         skipped as empty (default 3)",
    ),
    (
        "get_quality",
        "Returns a set_quality KEY's value as set_quality takes it (opacity_limit, \
color_comp_error or opacity_minimum).",
    ),
    (
        "free_data",
        "Removes data volume INDEX (1-based); the later volumes move up one place. Table nodes \
that named a volume past the new end use volume 1. Removing the last volume also discards \
the transfer function.",
    ),
    (
        "data_info",
        "Returns a dict describing data volume INDEX (1-based): name, file, dims {nx ny nz}, \
type (the file's number type), range {min max} (mapped to bytes 0..255), range_stored (1 when \
the range came from the file) and box {xmin ymin zmin xmax ymax zmax}.",
    ),
    (
        "save_tfun",
        "Writes the whole transfer function to FILENAME in the .tfn format (to a temporary \
file, then renamed).",
    ),
    (
        "set_image_type",
        "Chooses the format save_image and save_slice write, whatever the file name's \
extension (the log says when they disagree): tiff, ps, png, ppm or jpeg; auto (the start-up \
state) chooses by extension again.",
    ),
    (
        "save_slice",
        "Writes the slice image of plane INDEX (1 to the volume's size along AXIS) \
perpendicular to AXIS (x, y or z), computed from the data volumes through the transfer \
function, to FILENAME (format as save_image). By default the colour is shown opaque.\n\
options:\n\
\x20 -alpha_scaled   colours weighted by their opacity, opacity kept as alpha",
    ),
    (
        "render_preview",
        "Renders a WIDTH × HEIGHT preview (each 1 to 1024) as if \"rotate ANGLE AXIS_X AXIS_Y \
AXIS_Z\" had been applied, without changing the orientation, the image size or the last \
picture (the GUI's trackball drag). Returns WIDTHxHEIGHT.",
    ),
    (
        "save_session",
        "Writes a Tcl script to FILENAME that replays this session to the same picture (data, \
camera, orientation, settings, image size; run it with \"vfleet FILENAME ?IMAGE?\"). The \
transfer function goes beside it, named as the script with the extension .tfn.",
    ),
    (
        "geometry",
        "Draws geometric primitives with the volume: spheres, polygons and line segments, \
each in an RGBA colour (0..1), in the data volume's model frame (-0.5 .. 0.5 on each axis \
for a volume loaded with default dimensions), so they turn with it. Opaque ones hide what \
lies behind them; translucent ones blend with the volume in depth order (a primitive inside \
a cell lies behind that cell's sample). Surfaces are lit like the volume when lighting is \
on. \"help geometry SUBCOMMAND\" for one.",
    ),
    (
        "help",
        "Lists the VFleet commands, or describes one: \"help COMMAND\", and \"help camera \
SUBCOMMAND\" or \"help tfun SUBCOMMAND\" for a subcommand.",
    ),
];

/// What each `geometry` subcommand does.
pub const GEOMETRY: &[(&str, &str)] = &[
    (
        "sphere",
        "Adds a sphere of centre (X, Y, Z) and RADIUS (> 0) in RGBA colour (each 0..1); \
returns its id. Both its near and its far surface are drawn.",
    ),
    (
        "polygon",
        "Adds a planar polygon of three or more vertices (concave ones are filled by the \
even-odd rule) in RGBA colour; returns its id.",
    ),
    (
        "line",
        "Adds the line segment from (X1, Y1, Z1) to (X2, Y2, Z2), WIDTH pixels wide at its \
depth (> 0), unlit, in RGBA colour; returns its id.",
    ),
    ("delete", "Removes primitive ID."),
    ("clear", "Removes every primitive."),
    (
        "list",
        "Returns one element per primitive, in order of creation: ID KIND ARGS..., the \
arguments as the creating subcommand takes them.",
    ),
    (
        "save",
        "Writes a Tcl script to FILENAME that recreates the primitives (one geometry command \
each, with exact numbers), atomically.",
    ),
];

/// What each `camera` subcommand does.
pub const CAMERA: &[(&str, &str)] = &[
    (
        "set_from",
        "Moves the eye to (X, Y, Z), rounded to 3 decimals; it must differ from the look-at \
point.",
    ),
    (
        "set_at",
        "Sets the look-at point to (X, Y, Z), rounded to 3 decimals.",
    ),
    (
        "set_up",
        "Sets the up vector (X, Y, Z), rounded to 3 decimals; it must not be zero or along \
the viewing direction.",
    ),
    (
        "set_fovea",
        "Sets the field of view in DEGREES across the smaller image side: truncated to an \
integer and clamped to 1..90, as the dialog's slider did (default 15).",
    ),
    (
        "set_hither_yon",
        "Sets the near and far clipping distances along the ray, from the eye (perspective) \
or from the image plane through the eye (parallel): rounded to 3 decimals, YON ≥ 0 and \
HITHER from 0 to YON. \
The camera placed for a volume uses 0.01 and 1.5 times the eye's distance.",
    ),
    (
        "parallel",
        "Parallel projection: the view is 2·D·tan(fovea/2) wide across the smaller side, D \
the eye's distance to the look-at point.",
    ),
    ("perspective", "Perspective projection (the default)."),
    (
        "add_cam_to_list",
        "Appends the current camera to the camera list.",
    ),
    (
        "get",
        "Returns the camera as a dict: from, at, up, fovea, hither, yon, projection.",
    ),
    (
        "dolly",
        "Moves the eye AMOUNT world units towards the look-at point (negative: away); the \
look-at point moves too when AMOUNT is not less than their distance.",
    ),
    (
        "twist",
        "Turns the up vector DEGREES about the viewing direction.",
    ),
    (
        "save_list",
        "Writes the camera list to FILENAME as a Tcl script of camera commands.",
    ),
    ("list_size", "Returns the number of cameras in the list."),
    (
        "choose",
        "Makes camera INDEX of the list (1-based) the current camera.",
    ),
    ("clear_list", "Empties the camera list."),
    (
        "load_list",
        "Empties the camera list, then runs FILENAME (such as save_list writes), which \
rebuilds it; the current camera is left at the last one the file set.",
    ),
    (
        "shift",
        "Drags the view: DX and DY are fractions of the larger image side (y up); the \
look-at point moves (at), or the eye and the look-at point together (both).",
    ),
];

/// What each `tfun` subcommand does.
pub const TFUN: &[(&str, &str)] = &[
    (
        "new",
        "Replaces the transfer function with a new node of KIND (its defaults); a data \
volume must be loaded.",
    ),
    (
        "add",
        "Adds a new node of KIND (its defaults) to the node at PATH: appended with weight 1 \
to a Sum or SSum, or put in a Mask's first empty slot (mask, then input); returns the new \
node's path.",
    ),
    (
        "add_file",
        "Adds the transfer function of the .tfn file FILENAME to the node at PATH, as add \
does; returns the new node's path.",
    ),
    (
        "delete",
        "Deletes the node at PATH with its children; deleting the root leaves no transfer \
function.",
    ),
    (
        "set_entries",
        "Sets CHANNEL (r, g, b or a) of the Table or GradTable at PATH from entry FIRST \
(0..255) on to the VALUEs given, each 0..255.",
    ),
    (
        "set_volume",
        "Makes the Table or GradTable at PATH read data volume INDEX (1-based) (the vector \
kinds and RgbDirect: set_param volumes).",
    ),
    (
        "set_weight",
        "Sets the WEIGHT (a finite number) of the node at PATH within its Sum or SSum \
parent; the root and a Mask's children have no weight of their own.",
    ),
    (
        "set_param",
        "Sets a parameter of the node at PATH.\n\
keys:\n\
\x20 mask_weight W     Mask: the weight of the mask child\n\
\x20 input_weight W    Mask: the weight of the input child\n\
\x20 min FX FY FZ      Block: the low corner, fractions of the box, clamped to 0..1\n\
\x20 max FX FY FZ      Block: the high corner, likewise (min and max swap if crossed)\n\
\x20 color R G B A     Block: its colour, each 0..255\n\
\x20 inside BOOLEAN    Block: 1 colours inside the block, 0 outside it\n\
\x20 volumes X Y Z     VectorMagnitude, CurlMagnitude: the component data volumes (1-based);\n\
\x20                   RgbDirect: the red, green and blue volumes\n\
\x20 range LO HI       VectorMagnitude, CurlMagnitude: the magnitudes mapped to bytes 0 and\n\
\x20                   255 (HI <= LO: automatic, 0 to the whole volume's largest)\n\
\x20 alpha_volume I    RgbDirect: the opacity volume (1-based; 0: none, the opacity table\n\
\x20                   is indexed by the brightest channel)",
    ),
    (
        "get",
        "Returns the node at PATH (default: the whole transfer function) in the .tfn format.",
    ),
    (
        "save",
        "Writes the node at PATH to FILENAME in the .tfn format.",
    ),
];

/// A table of (name, text) pairs.
type Table = &'static [(&'static str, &'static str)];

fn find(table: &[(&str, &'static str)], name: &str) -> Option<&'static str> {
    table.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

fn sub_line(cmd: &str, sub: &str, args: &str) -> String {
    if args.is_empty() {
        format!("{cmd} {sub}")
    } else {
        format!("{cmd} {sub} {args}")
    }
}

/// `text` with its prose lines word-wrapped at 88 columns, every line after `indent`;
/// lines that start with a space (the rows of a key table) are kept as they are.
fn wrap(text: &str, indent: &str) -> String {
    const WIDTH: usize = 88;
    let mut out = Vec::new();
    for line in text.lines() {
        if line.starts_with(' ') {
            out.push(format!("{indent}{line}"));
            continue;
        }
        let mut cur = String::from(indent);
        for word in line.split(' ') {
            if cur.len() > indent.len() && cur.chars().count() + 1 + word.chars().count() > WIDTH {
                out.push(std::mem::replace(&mut cur, String::from(indent)));
            }
            if cur.len() > indent.len() {
                cur.push(' ');
            }
            cur.push_str(word);
        }
        out.push(cur);
    }
    out.join("\n")
}

/// The help for `help WORDS…`: `None` when the words name no VFleet command or
/// subcommand (the error then lists what does exist).
pub fn text(command: &str, sub: Option<&str>) -> Option<String> {
    let (subs, described): (Table, Table) = match command {
        "camera" => (camera::SUBCOMMANDS, CAMERA),
        "tfun" => (tfun::SUBCOMMANDS, TFUN),
        "geometry" => (geometry::SUBCOMMANDS, GEOMETRY),
        _ => (&[], &[]),
    };
    if let Some(sub) = sub {
        let (_, args) = subs.iter().find(|(n, _)| *n == sub)?;
        return Some(format!(
            "usage: {}\n{}",
            sub_line(command, sub, args),
            wrap(find(described, sub)?, "")
        ));
    }
    let usage = match command {
        "help" => "help ?command? ?subcommand?",
        _ => super::usage(command),
    };
    if usage.is_empty() {
        return None;
    }
    let mut out = format!("usage: {usage}\n{}", wrap(find(COMMANDS, command)?, ""));
    if !subs.is_empty() {
        out.push_str("\nsubcommands:");
        for (n, a) in subs {
            out.push_str(&format!(
                "\n  {}\n{}",
                sub_line(command, n, a),
                wrap(find(described, n).unwrap_or(""), "      ")
            ));
        }
    }
    Some(out)
}

/// The overview `help` gives alone: every command's usage, the subcommands and keys.
pub fn overview() -> String {
    let mut text = String::from("VFleet commands (help COMMAND for one):\n");
    for (_, u) in USAGE {
        text.push_str(&format!("  {u}\n"));
    }
    text.push_str("camera subcommands (help camera SUBCOMMAND):\n");
    for (n, a) in camera::SUBCOMMANDS {
        text.push_str(&format!("  {}\n", sub_line("camera", n, a)));
    }
    text.push_str("tfun subcommands (help tfun SUBCOMMAND):\n");
    for (n, a) in tfun::SUBCOMMANDS {
        text.push_str(&format!("  {}\n", sub_line("tfun", n, a)));
    }
    text.push_str("geometry subcommands (help geometry SUBCOMMAND):\n");
    for (n, a) in geometry::SUBCOMMANDS {
        text.push_str(&format!("  {}\n", sub_line("geometry", n, a)));
    }
    text.push_str(&format!(
        "set_control keys: {}\nset_quality keys: {}\nload_data options: {}",
        control::CONTROL_KEYS.join(" "),
        control::QUALITY_KEYS.join(" "),
        data::LOAD_OPTIONS
            .iter()
            .map(|(n, _)| *n)
            .collect::<Vec<_>>()
            .join(" ")
    ));
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_command_and_subcommand_has_its_help() {
        for (name, usage) in USAGE {
            let t = text(name, None).unwrap_or_else(|| panic!("no help for {name}"));
            assert!(t.starts_with(&format!("usage: {usage}\n")), "{t}");
            // At least a sentence of its own beyond the usage.
            let body = &t[t.find('\n').unwrap() + 1..];
            assert!(body.len() > 40 && body.contains('.'), "{name}: {body}");
        }
        assert!(text("help", None).unwrap().contains("help camera"));
        for (cmd, subs, described) in [
            ("camera", camera::SUBCOMMANDS, CAMERA),
            ("tfun", tfun::SUBCOMMANDS, TFUN),
            ("geometry", geometry::SUBCOMMANDS, GEOMETRY),
        ] {
            assert_eq!(subs.len(), described.len(), "{cmd}");
            let whole = text(cmd, None).unwrap();
            for (sub, args) in subs {
                let t = text(cmd, Some(sub)).unwrap_or_else(|| panic!("{cmd} {sub}"));
                assert!(t.starts_with(&format!("usage: {}\n", sub_line(cmd, sub, args))));
                assert!(whole.contains(&sub_line(cmd, sub, args)), "{cmd} {sub}");
            }
        }
        assert_eq!(text("camera", Some("nope")), None);
        assert_eq!(text("nope", None), None);
    }

    #[test]
    fn keys_and_options_are_explained_with_their_ranges_and_defaults() {
        let t = text("set_control", None).unwrap();
        for key in control::CONTROL_KEYS {
            let line = t
                .lines()
                .position(|l| l.trim_start().starts_with(&format!("{key} ")))
                .unwrap_or_else(|| panic!("set_control {key}"));
            // The default is on the key's line or the next ones of its entry.
            let entry: String = t.lines().skip(line).take(4).collect();
            assert!(entry.contains("default"), "set_control {key}: {entry}");
        }
        let q = text("set_quality", None).unwrap();
        for (key, range, default) in [
            ("opacity_limit", "0..1", "default 0.9"),
            ("color_comp_error", "0..1", "default 0.05"),
            ("opacity_minimum", "1..100", "default 3"),
        ] {
            assert!(control::QUALITY_KEYS.contains(&key));
            let at = q.find(&format!("  {key} ")).expect(key);
            let entry = &q[at..];
            assert!(entry.contains(range) && entry.contains(default), "{key}");
        }
        let l = text("load_data", None).unwrap();
        for (opt, args) in data::LOAD_OPTIONS {
            assert!(l.contains(&format!("{opt} {args}")), "load_data {opt}");
        }
        let p = text("tfun", Some("set_param")).unwrap();
        for (key, args) in tfun::PARAM_KEYS {
            assert!(p.contains(&format!("{key} ")), "set_param {key} {args}");
        }
        let r = text("resize_image", None).unwrap();
        assert!(r.contains("1 to 16384") && r.contains("300 × 300"));
        assert!(text("camera", Some("set_fovea")).unwrap().contains("1..90"));
        let o = overview();
        for (_, u) in USAGE {
            assert!(o.contains(u));
        }
    }

    #[test]
    fn the_help_command_answers_for_every_command() {
        let session = crate::Session::new(vfleet_actors::RendererConfig {
            threads: 1,
            quiet: true,
            log_tap: None,
            procs: 0,
            fault: None,
        })
        .unwrap();
        let mut interp = crate::interpreter(session);
        let mut eval = |s: &str| match interp.eval(s) {
            Ok(v) => Ok(v.as_str().to_string()),
            Err(e) => Err(e.value().as_str().to_string()),
        };
        for (name, usage) in USAGE {
            let t = eval(&format!("help {name}")).unwrap();
            assert_eq!(Some(t.clone()), text(name, None), "{name}");
            assert!(t.contains(usage));
        }
        for (sub, _) in camera::SUBCOMMANDS {
            assert_eq!(
                Some(eval(&format!("help camera {sub}")).unwrap()),
                text("camera", Some(sub))
            );
        }
        let t = eval("help set_control").unwrap();
        assert!(
            t.contains("use_light BOOLEAN") && t.contains("(default 1.0)"),
            "{t}"
        );
        assert_eq!(eval("help").unwrap(), overview());
        assert_eq!(
            eval("help nope").unwrap_err(),
            "no help for \"nope\": not a VFleet command (help lists them)"
        );
        assert_eq!(
            eval("help camera nope").unwrap_err(),
            "no help for \"camera nope\": not a subcommand of camera (help camera lists them)"
        );
        assert_eq!(
            eval("help a b c").unwrap_err(),
            "wrong # args: should be \"help ?command? ?subcommand?\""
        );
    }
}
