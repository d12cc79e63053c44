//! `load_data`, `replace_data`, `load_remote_data`, `replace_remote_data`, `free_data`
//! and `data_info`.

use super::{session, to_tcl, usage};
use crate::args::{expect_args, float, int, tcl_error};
use molt::types::{ContextID, Exception, MoltResult, Value};
use molt::Interp;

/// The 0-based volume a `replace_data`-style INDEX (1-based) names: `None` (append) for an
/// index ≤ 0 (quirk C-20, kept), an error for one past the `loaded` volumes.
fn replace_index(
    index: &Value,
    loaded: usize,
    cmd: &str,
) -> Result<Option<usize>, molt::types::Exception> {
    let index = int(index)?;
    if index <= 0 {
        Ok(None)
    } else if index as usize <= loaded {
        Ok(Some(index as usize - 1))
    } else {
        Err(tcl_error(format!(
            "{cmd}: no data volume {index} to replace ({loaded} loaded)"
        )))
    }
}

/// The options of `load_data`, with their arguments, for errors and `help`.
pub const LOAD_OPTIONS: &[(&str, &str)] = &[
    ("-format", "auto|hdf4|hdf5|raw"),
    ("-size", "x y z"),
    ("-dims", "nx ny nz"),
    ("-type", "u8|u16|f32"),
    ("-order", "native|little|big"),
    ("-header", "bytes"),
];

/// Reads the options of `load_data ?-option value ...? filename`: what the original's
/// *Open Data File* dialog chose (semantics §3.4). `-format` picks the container (by
/// default the file's signature decides); a raw file needs `-dims` and `-type`, and may
/// give `-order` and `-header`; `-size` gives the physical X, Y, Z lengths, so the box is
/// `[−X/2, X/2] × …` (only for the first volume; a later one must match it).
pub fn load_options(words: &[Value]) -> Result<crate::session::LoadOptions, Exception> {
    use crate::session::{DataFormat, LoadOptions};
    use vfleet::volume::raw::{ByteOrder, RawSpec, RawType};
    let mut o = LoadOptions::default();
    let (mut dims, mut ty, mut order, mut header) = (None, None, ByteOrder::Native, 0u64);
    let mut i = 0;
    while i < words.len() {
        let opt = words[i].as_str();
        let Some((name, sig)) = LOAD_OPTIONS.iter().find(|(n, _)| *n == opt) else {
            let names: Vec<&str> = LOAD_OPTIONS.iter().map(|(n, _)| *n).collect();
            return Err(tcl_error(format!(
                "bad option \"{opt}\": must be {}",
                names.join(", ")
            )));
        };
        let n = sig.split_whitespace().count();
        let args = words
            .get(i + 1..i + 1 + n)
            .ok_or_else(|| tcl_error(format!("option \"{name}\" needs {sig}")))?;
        let bad = |what: &str| {
            tcl_error(format!(
                "bad {} \"{}\": must be {what}",
                &name[1..],
                args[0].as_str()
            ))
        };
        match *name {
            "-format" => {
                o.format = match args[0].as_str() {
                    "auto" => DataFormat::Auto,
                    "hdf4" => DataFormat::Hdf4,
                    "hdf5" => DataFormat::Hdf5,
                    "raw" => DataFormat::Raw,
                    _ => return Err(bad("auto, hdf4, hdf5, or raw")),
                }
            }
            "-size" => {
                let l = glam::Vec3::new(float(&args[0])?, float(&args[1])?, float(&args[2])?);
                if !(l.is_finite() && l.min_element() > 0.0) {
                    return Err(tcl_error(format!(
                        "bad size \"{} {} {}\": must be three positive lengths",
                        args[0].as_str(),
                        args[1].as_str(),
                        args[2].as_str()
                    )));
                }
                o.lengths = Some(l);
            }
            "-dims" => {
                let mut d = [0usize; 3];
                for (k, a) in args.iter().enumerate() {
                    let v = int(a)?;
                    if v < 1 {
                        return Err(tcl_error(format!(
                            "bad dims \"{}\": must be positive integers",
                            a.as_str()
                        )));
                    }
                    d[k] = v as usize;
                }
                dims = Some(d);
            }
            "-type" => {
                ty = Some(match args[0].as_str() {
                    "u8" => RawType::U8,
                    "u16" => RawType::U16,
                    "f32" => RawType::F32,
                    _ => return Err(bad("u8, u16, or f32")),
                })
            }
            "-order" => {
                order = match args[0].as_str() {
                    "native" => ByteOrder::Native,
                    "little" => ByteOrder::Little,
                    "big" => ByteOrder::Big,
                    _ => return Err(bad("native, little, or big")),
                }
            }
            _ => {
                let v = int(&args[0])?;
                if v < 0 {
                    return Err(bad("a byte count of 0 or more"));
                }
                header = v as u64;
            }
        }
        i += 1 + n;
    }
    match (o.format, dims, ty) {
        (DataFormat::Raw, Some(d), Some(t)) => {
            let mut spec = RawSpec::new(d, t);
            spec.order = order;
            spec.header = header;
            o.raw = Some(spec);
        }
        (DataFormat::Raw, _, _) => {
            return Err(tcl_error(
                "a raw file needs -dims nx ny nz and -type u8|u16|f32",
            ))
        }
        (_, None, None) => {}
        _ => return Err(tcl_error("-dims and -type go with -format raw")),
    }
    Ok(o)
}

/// `load_data ?-option value ...? filename`: appends a data volume read from an HDF4,
/// HDF5 or raw file; the options are those of [`load_options`] (a legacy script gives the
/// file name alone).
pub fn cmd_load_data(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 {
        return Err(crate::args::wrong_args(usage("load_data")));
    }
    let options = load_options(&argv[1..argv.len() - 1])?;
    session(interp, ctx)?
        .load_data_with(
            &crate::args::file_name(&argv[argv.len() - 1]),
            None,
            &options,
        )
        .map_err(to_tcl)?;
    Ok(Value::empty())
}

/// `replace_data index filename`: replaces volume `index` (1-based). An index ≤ 0 appends,
/// as in the original (quirk C-20, kept and documented); an index past the end is an
/// error (the original appended silently, hiding typos in scripts).
pub fn cmd_replace_data(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    expect_args(argv, 3, usage("replace_data"))?;
    let s = session(interp, ctx)?;
    let which = replace_index(&argv[1], s.volumes().len(), "replace_data")?;
    s.load_data(&crate::args::file_name(&argv[2]), which)
        .map_err(to_tcl)?;
    Ok(Value::empty())
}

/// `load_remote_data path`: appends a data volume read on the renderers' MPI ranks, each
/// ray caster reading its own part (semantics §8.1; fails in local mode).
pub fn cmd_load_remote_data(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    expect_args(argv, 2, usage("load_remote_data"))?;
    session(interp, ctx)?
        .load_remote_data(&crate::args::file_name(&argv[1]), None)
        .map_err(to_tcl)?;
    Ok(Value::empty())
}

/// `replace_remote_data index path`: as `replace_data`, read on the renderers' ranks.
pub fn cmd_replace_remote_data(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    expect_args(argv, 3, usage("replace_remote_data"))?;
    let s = session(interp, ctx)?;
    let which = replace_index(&argv[1], s.volumes().len(), "replace_remote_data")?;
    // `Some(past the end)` appends but is still a replace for the message.
    s.load_remote_data(
        &crate::args::file_name(&argv[2]),
        Some(which.unwrap_or(usize::MAX)),
    )
    .map_err(to_tcl)?;
    Ok(Value::empty())
}

/// `free_data index`: removes data volume `index` (1-based).
pub fn cmd_free_data(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    expect_args(argv, 2, usage("free_data"))?;
    let index = int(&argv[1])?;
    let s = session(interp, ctx)?;
    if index < 1 {
        return Err(tcl_error(format!(
            "free_data: no data volume {index} ({} loaded)",
            s.volumes().len()
        )));
    }
    s.free_data(index as usize - 1)
        .map_err(|e| tcl_error(format!("free_data: {e}")))?;
    Ok(Value::empty())
}

/// `data_info index`: a Tcl dict describing data volume `index` (1-based): name, file,
/// dims, source type, the range used for the conversion to bytes, whether it was stored in
/// the file, and the world box `{xmin ymin zmin xmax ymax zmax}`.
pub fn cmd_data_info(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    use tcl86::format::tcl_double;
    expect_args(argv, 2, usage("data_info"))?;
    let index = int(&argv[1])?;
    let s = session(interp, ctx)?;
    let n = s.volumes().len();
    if index < 1 || index as usize > n {
        return Err(tcl_error(format!(
            "data_info: no data volume {index} ({n} loaded)"
        )));
    }
    let (v, info) = (
        &s.volumes()[index as usize - 1],
        &s.infos()[index as usize - 1],
    );
    let [nx, ny, nz] = v.dims();
    let b = v.grid.bbox;
    let r = |x: f32| tcl_double(format!("{x}").parse().unwrap_or(x as f64));
    let list = |items: &[String]| {
        Value::from(
            items
                .iter()
                .map(|i| Value::from(i.as_str()))
                .collect::<Vec<_>>(),
        )
    };
    let entries: Vec<Value> = vec![
        Value::from("name"),
        Value::from(v.name.as_str()),
        Value::from("file"),
        Value::from(info.path.display().to_string()),
        Value::from("dims"),
        list(&[nx.to_string(), ny.to_string(), nz.to_string()]),
        Value::from("type"),
        Value::from(info.source_type.to_string()),
        Value::from("range"),
        list(&[tcl_double(info.range.min), tcl_double(info.range.max)]),
        Value::from("range_stored"),
        Value::from(info.range_is_stored() as i64),
        Value::from("box"),
        list(&[
            r(b.min.x),
            r(b.min.y),
            r(b.min.z),
            r(b.max.x),
            r(b.max.y),
            r(b.max.z),
        ]),
    ];
    Ok(Value::from(entries))
}
