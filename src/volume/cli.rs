//! The legacy converters `bytestohdf`, `shortstohdf` and `floatstohdf` (semantics §3.7):
//! their command lines and what they do, kept here so the binaries stay thin and the
//! behaviour is testable.
//!
//! Command lines are POSIX `getopt` style: `-lLABEL -uUNITS -fFORMAT -cCOORDSYS -oOUTFILE`
//! (value glued to the letter or as the next argument), tool-specific options, then exactly
//! three integers `nx ny nz` (> 0). As GNU getopt does, options may also follow the
//! operands; `--` ends the options. Anything else is a usage error (exit status 255).
//!
//! Input is standard input in C order (x slowest, z fastest). Deviations from the original
//! (quirks C-21…C-24 fixed): input is read until exactly the needed amount has arrived or
//! the stream ends; short input is an error naming how much was expected and how much came,
//! and no output file is left behind (files are written to a temporary name and renamed);
//! `-M` and `-m` each work alone (the other end is then taken from the data);
//! `shortstohdf` rescales in 64-bit arithmetic, gives zeros for constant data and defaults
//! to `shorts.hdf` instead of `bytes.hdf`. Output names ending in `.h5` / `.hdf5` give HDF5.
//! Input after the data is ignored as the original ignored it, but no longer silently: a
//! note on stderr says how much came after (counted up to [`LEFTOVER_CAP`]).

use super::convert::{data_range, ValueRange};
use super::error::LoadError;
use super::write::{write_array, DataStrings};
use std::io::Read;
use std::path::{Path, PathBuf};

/// Which converter.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Tool {
    /// `bytestohdf`: raw bytes → uint8 dataset.
    Bytes,
    /// `shortstohdf`: native-endian uint16 → rescaled uint16 dataset.
    Shorts,
    /// `floatstohdf`: ASCII or native-endian binary float32 → float32 dataset.
    Floats,
}

impl Tool {
    /// The program name.
    pub fn name(self) -> &'static str {
        match self {
            Tool::Bytes => "bytestohdf",
            Tool::Shorts => "shortstohdf",
            Tool::Floats => "floatstohdf",
        }
    }

    /// The usage line.
    pub fn usage(self) -> String {
        let common = "[-lLABEL] [-uUNITS] [-fFORMAT] [-cCOORDSYS] [-oOUTFILE]";
        match self {
            Tool::Bytes => format!("usage: bytestohdf {common} [-sSKIP] nx ny nz"),
            Tool::Shorts => format!("usage: shortstohdf {common} nx ny nz"),
            Tool::Floats => {
                format!("usage: floatstohdf {common} [-b[F]] [-sSKIP] [-Mmax] [-mmin] nx ny nz")
            }
        }
    }

    /// The program described for `--help` and `--version` (see [`crate::cli`]); the
    /// command line itself is read by [`run`], getopt style.
    pub fn command(self) -> clap::Command {
        use crate::cli::{operand, option};
        let (about, input) = match self {
            Tool::Bytes => (
                "Converts raw bytes to a VFleet volume file (uint8)",
                "Standard input: nx·ny·nz bytes, x slowest, z fastest. The stored range is the \
                 bytes' own minimum and maximum. Input after the last voxel is not read.",
            ),
            Tool::Shorts => (
                "Converts native-endian 16-bit integers to a VFleet volume file (uint16)",
                "Standard input: 2·nx·ny·nz bytes of native-endian uint16, x slowest, z \
                 fastest. Every value is rescaled to 0..65535 over the data's range, which is \
                 stored as the original minimum and maximum.",
            ),
            Tool::Floats => (
                "Converts floating-point numbers to a VFleet volume file (float32)",
                "Standard input: nx·ny·nz numbers, x slowest, z fastest: ASCII text separated \
                 by any white space, or with -b native-endian float32. The stored range is the \
                 data's minimum and maximum unless -M or -m gives an end.",
            ),
        };
        let mut cmd = clap::Command::new(self.name())
            .version(env!("CARGO_PKG_VERSION"))
            .about(about)
            .override_usage(self.usage().trim_start_matches("usage: ").to_string())
            .disable_help_flag(true)
            .disable_version_flag(true)
            .arg(option('l', "LABEL", "The dataset's label"))
            .arg(option('u', "UNITS", "The dataset's units"))
            .arg(option('f', "FORMAT", "The dataset's format string"))
            .arg(option('c', "COORDSYS", "The dataset's coordinate system"))
            .arg(option(
                'o',
                "OUTFILE",
                match self {
                    Tool::Bytes => "The file to write (default bytes.hdf; .h5 or .hdf5: HDF5)",
                    Tool::Shorts => "The file to write (default shorts.hdf; .h5 or .hdf5: HDF5)",
                    Tool::Floats => "The file to write (default floats.hdf; .h5 or .hdf5: HDF5)",
                },
            ));
        match self {
            Tool::Bytes => cmd = cmd.arg(option('s', "SKIP", "Header bytes to skip first")),
            Tool::Shorts => {}
            Tool::Floats => {
                cmd = cmd
                    .arg(
                        option(
                            'b',
                            "F",
                            "Binary float32 input; -bF: Fortran (one 4-byte record marker \
                             skipped, dimensions written reversed)",
                        )
                        .num_args(0..=1),
                    )
                    .arg(option(
                        's',
                        "SKIP",
                        "Header bytes to skip first (binary C input)",
                    ))
                    .arg(option('M', "MAX", "The top of the stored range"))
                    .arg(option('m', "MIN", "The bottom of the stored range"))
            }
        }
        cmd.arg(operand("nx", "Voxels along x (positive)"))
            .arg(operand("ny", "Voxels along y (positive)"))
            .arg(operand("nz", "Voxels along z (positive)"))
            .arg(
                clap::Arg::new("help")
                    .short('h')
                    .long("help")
                    .action(clap::ArgAction::Help)
                    .help("Print help"),
            )
            .arg(
                clap::Arg::new("version")
                    .short('V')
                    .long("version")
                    .action(clap::ArgAction::Version)
                    .help("Print version"),
            )
            .after_help(input)
    }

    /// The default output file.
    pub fn default_output(self) -> &'static str {
        match self {
            Tool::Bytes => "bytes.hdf",
            Tool::Shorts => "shorts.hdf",
            Tool::Floats => "floats.hdf",
        }
    }

    fn optstring(self) -> &'static str {
        match self {
            Tool::Bytes => "l:u:f:c:o:s:",
            Tool::Shorts => "l:u:f:c:o:",
            Tool::Floats => "l:u:f:c:o:s:M:m:b::",
        }
    }
}

/// A converter failure: a bad command line (print the usage, exit 255) or a failure to
/// convert (print the message, exit 1).
#[derive(Debug, thiserror::Error)]
pub enum ToolError {
    /// The command line does not fit the usage.
    #[error("{0}")]
    Usage(String),
    /// Reading, converting or writing failed.
    #[error(transparent)]
    Failed(#[from] anyhow::Error),
}

/// Parsed options: `(letter, value)` in order (value empty for flags without one), and
/// the operands.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Parsed {
    /// Options in the order given.
    pub opts: Vec<(char, String)>,
    /// Non-option arguments.
    pub operands: Vec<String>,
}

/// Parses `args` (program name excluded) against a getopt option string: `x` a flag,
/// `x:` an option with a required value (glued or next argument), `x::` an optional value
/// (glued only). Flags may be grouped (`-bx`) only where they take no value.
pub fn getopt(args: &[String], optstring: &str) -> Result<Parsed, String> {
    let spec = |c: char| -> Option<usize> {
        let i = optstring.find(c)?;
        let rest = &optstring[i + c.len_utf8()..];
        Some(if rest.starts_with("::") {
            2
        } else if rest.starts_with(':') {
            1
        } else {
            0
        })
    };
    let mut p = Parsed::default();
    let mut it = args.iter();
    while let Some(a) = it.next() {
        if a == "--" {
            p.operands.extend(it.by_ref().cloned());
            break;
        }
        if !a.starts_with('-') || a == "-" {
            p.operands.push(a.clone());
            continue;
        }
        for (pos, c) in a[1..].char_indices() {
            let kind = spec(c)
                .filter(|_| c != ':')
                .ok_or_else(|| format!("invalid option -- '{c}'"))?;
            let glued = &a[1 + pos + c.len_utf8()..];
            match kind {
                0 => p.opts.push((c, String::new())),
                1 => {
                    let v = if !glued.is_empty() {
                        glued.to_string()
                    } else {
                        it.next()
                            .cloned()
                            .ok_or_else(|| format!("option requires an argument -- '{c}'"))?
                    };
                    p.opts.push((c, v));
                    break;
                }
                _ => {
                    p.opts.push((c, glued.to_string()));
                    break;
                }
            }
        }
    }
    Ok(p)
}

/// Reads until `want` bytes arrived or the stream ended; returns what came.
pub fn read_up_to(r: &mut dyn Read, want: usize) -> std::io::Result<Vec<u8>> {
    let mut buf = Vec::with_capacity(want.min(1 << 30));
    r.take(want as u64).read_to_end(&mut buf)?;
    Ok(buf)
}

fn stdin_path() -> PathBuf {
    PathBuf::from("<stdin>")
}

fn read_exact_or_short(r: &mut dyn Read, want: usize, what: &str) -> anyhow::Result<Vec<u8>> {
    let b = read_up_to(r, want).map_err(|e| anyhow::anyhow!("reading standard input: {e}"))?;
    if b.len() < want {
        let e = LoadError::Short {
            path: stdin_path(),
            want: want as u64,
            got: b.len() as u64,
            unit: "bytes",
        };
        return Err(anyhow::Error::new(e).context(format!("reading {what}")));
    }
    Ok(b)
}

fn parse_dims(ops: &[String]) -> Option<[usize; 3]> {
    if ops.len() != 3 {
        return None;
    }
    let mut d = [0usize; 3];
    for (o, s) in d.iter_mut().zip(ops) {
        *o = s
            .parse()
            .ok()
            .filter(|&v: &usize| v > 0 && v <= i32::MAX as usize)?;
    }
    Some(d)
}

/// What a converter did.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Converted {
    /// The file written.
    pub path: PathBuf,
    /// A note for the user, when input after the data was ignored ([`leftover_note`]).
    pub note: Option<String>,
}

/// Runs a converter on `args` (program name excluded), reading `input`.
pub fn run(tool: Tool, args: &[String], input: &mut dyn Read) -> Result<Converted, ToolError> {
    let usage = || ToolError::Usage(tool.usage());
    let p = getopt(args, tool.optstring())
        .map_err(|e| ToolError::Usage(format!("{}: {e}\n{}", tool.name(), tool.usage())))?;
    let dims = parse_dims(&p.operands).ok_or_else(usage)?;
    let mut strings = DataStrings::default();
    let mut out = PathBuf::from(tool.default_output());
    let mut skip = 0usize;
    let (mut binary, mut fortran) = (false, false);
    let (mut max, mut min): (Option<f32>, Option<f32>) = (None, None);
    for (c, v) in &p.opts {
        match c {
            'l' => strings.label = v.clone(),
            'u' => strings.units = v.clone(),
            'f' => strings.format = v.clone(),
            'c' => strings.coordsys = v.clone(),
            'o' => out = PathBuf::from(v),
            's' => skip = v.parse().map_err(|_| usage())?,
            'M' => max = Some(v.parse().map_err(|_| usage())?),
            'm' => min = Some(v.parse().map_err(|_| usage())?),
            'b' => {
                binary = true;
                fortran = v.starts_with('F');
            }
            _ => return Err(usage()),
        }
    }
    let n: usize = dims.iter().product();
    let result = match tool {
        Tool::Bytes => bytes(&out, dims, &strings, skip, n, input),
        Tool::Shorts => shorts(&out, dims, &strings, n, input),
        Tool::Floats => floats(
            &out,
            dims,
            &strings,
            FloatMode {
                binary,
                fortran,
                skip,
                max,
                min,
            },
            n,
            input,
        ),
    };
    result
        .map(|leftover| Converted {
            path: out,
            note: leftover.map(|(l, data)| leftover_note(tool, l, &data)),
        })
        .map_err(ToolError::Failed)
}

/// What was ignored after the data, and how the data is named in the note.
type Ignored = Option<(Leftover, String)>;

fn bytes(
    out: &Path,
    dims: [usize; 3],
    s: &DataStrings,
    skip: usize,
    n: usize,
    input: &mut dyn Read,
) -> anyhow::Result<Ignored> {
    read_exact_or_short(input, skip, "the header (-s)")?;
    let data = read_exact_or_short(input, n, &format!("{n} data bytes"))?;
    let leftover = count_leftover_bytes(input);
    let range = data_range(&data).unwrap_or(ValueRange::new(0.0, 0.0));
    write_array(out, dims, s, Some(range), &data)?;
    Ok(leftover.map(|l| (l, format!("{n} data bytes"))))
}

/// `65535·(v − min) div (max − min)` in 64-bit integers; zero when `max == min`.
pub fn rescale_u16(v: u16, min: u16, max: u16) -> u16 {
    if max <= min {
        return 0;
    }
    let v = v.clamp(min, max);
    (65535u64 * (v - min) as u64 / (max - min) as u64) as u16
}

fn shorts(
    out: &Path,
    dims: [usize; 3],
    s: &DataStrings,
    n: usize,
    input: &mut dyn Read,
) -> anyhow::Result<Ignored> {
    let raw = read_exact_or_short(input, 2 * n, &format!("{n} native-endian uint16 values"))?;
    let leftover = count_leftover_bytes(input);
    let vals: Vec<u16> = raw
        .chunks_exact(2)
        .map(|c| u16::from_ne_bytes([c[0], c[1]]))
        .collect();
    let range = data_range(&vals).unwrap_or(ValueRange::new(0.0, 0.0));
    let (lo, hi) = (range.min as u16, range.max as u16);
    let scaled: Vec<u16> = vals.iter().map(|&v| rescale_u16(v, lo, hi)).collect();
    write_array(out, dims, s, Some(range), &scaled)?;
    Ok(leftover.map(|l| (l, format!("{n} uint16 values"))))
}

struct FloatMode {
    binary: bool,
    fortran: bool,
    skip: usize,
    max: Option<f32>,
    min: Option<f32>,
}

/// Parses exactly `n` whitespace-separated floats from `r`, streaming.
pub fn read_ascii_floats(r: &mut dyn Read, n: usize) -> anyhow::Result<Vec<f32>> {
    read_ascii_floats_counting(r, n).map(|(v, _)| v)
}

/// What came after the data: how much, counted up to [`LEFTOVER_CAP`] bytes.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Leftover {
    /// This many bytes (binary input).
    Bytes(u64),
    /// This many more values (text input), within the first [`LEFTOVER_CAP`] bytes.
    Values(u64),
    /// More than [`LEFTOVER_CAP`] bytes.
    AtLeast(u64),
}

/// How far past the data the converters look to tell what they ignored.
pub const LEFTOVER_CAP: u64 = 16 << 20;

/// Counts the bytes left in `r` (up to [`LEFTOVER_CAP`]); `None` when there are none.
pub fn count_leftover_bytes(r: &mut dyn Read) -> Option<Leftover> {
    let k = std::io::copy(&mut r.take(LEFTOVER_CAP + 1), &mut std::io::sink()).unwrap_or(0);
    match k {
        0 => None,
        k if k > LEFTOVER_CAP => Some(Leftover::AtLeast(LEFTOVER_CAP)),
        k => Some(Leftover::Bytes(k)),
    }
}

/// [`read_ascii_floats`], and how many further values the input holds (counted within
/// the next [`LEFTOVER_CAP`] bytes).
pub fn read_ascii_floats_counting(
    r: &mut dyn Read,
    n: usize,
) -> anyhow::Result<(Vec<f32>, Option<Leftover>)> {
    let mut out = Vec::with_capacity(n.min(1 << 28));
    let mut br = std::io::BufReader::with_capacity(1 << 16, r);
    let mut tok: Vec<u8> = Vec::new();
    let mut buf = [0u8; 1 << 16];
    let push = |tok: &mut Vec<u8>, out: &mut Vec<f32>| -> anyhow::Result<()> {
        if tok.is_empty() {
            return Ok(());
        }
        let s = String::from_utf8_lossy(tok);
        let v: f32 = s.parse().map_err(|_| {
            anyhow::anyhow!("<stdin>: value {} is not a number: {s:?}", out.len() + 1)
        })?;
        out.push(v);
        tok.clear();
        Ok(())
    };
    // After the data: further tokens seen, bytes looked at, inside a token.
    let (mut extra, mut looked, mut in_token) = (0u64, 0u64, false);
    let mut done = n == 0;
    loop {
        let k = match br.read(&mut buf) {
            Ok(k) => k,
            // Past the data, a read error only ends the count of what was left over.
            Err(_) if done => 0,
            Err(e) => return Err(anyhow::anyhow!("reading standard input: {e}")),
        };
        if k == 0 {
            if !done {
                push(&mut tok, &mut out)?;
            }
            break;
        }
        for &b in &buf[..k] {
            if done {
                looked += 1;
                if looked > LEFTOVER_CAP {
                    return Ok((out, Some(Leftover::AtLeast(LEFTOVER_CAP))));
                }
                let ws = b.is_ascii_whitespace();
                if !ws && !in_token {
                    extra += 1;
                }
                in_token = !ws;
                continue;
            }
            if b.is_ascii_whitespace() {
                push(&mut tok, &mut out)?;
                if out.len() == n {
                    done = true;
                }
            } else {
                tok.push(b);
            }
        }
    }
    if out.len() < n {
        return Err(LoadError::Short {
            path: stdin_path(),
            want: n as u64,
            got: out.len() as u64,
            unit: "values",
        }
        .into());
    }
    out.truncate(n);
    Ok((out, (extra > 0).then_some(Leftover::Values(extra))))
}

/// The note a converter prints when it ignored input after the data (the original
/// ignored it silently; the file written is the same).
pub fn leftover_note(tool: Tool, leftover: Leftover, data: &str) -> String {
    let what = match leftover {
        Leftover::Bytes(k) => format!("{k} more byte{}", if k == 1 { "" } else { "s" }),
        Leftover::Values(k) => format!("{k} more value{}", if k == 1 { "" } else { "s" }),
        Leftover::AtLeast(k) => format!("more than {} MiB", k >> 20),
    };
    format!(
        "{}: note: the input goes on after the {data}: {what} ignored, as the original did (are nx ny nz right?)",
        tool.name()
    )
}

fn floats(
    out: &Path,
    dims: [usize; 3],
    s: &DataStrings,
    m: FloatMode,
    n: usize,
    input: &mut dyn Read,
) -> anyhow::Result<Ignored> {
    let leftover;
    let (vals, dims) = if m.binary {
        if m.fortran {
            read_exact_or_short(input, 4, "the Fortran record marker")?;
        } else {
            read_exact_or_short(input, m.skip, "the header (-s)")?;
        }
        let raw = read_exact_or_short(input, 4 * n, &format!("{n} native-endian float32 values"))?;
        leftover = count_leftover_bytes(input).map(|l| (l, format!("{n} float32 values")));
        let v: Vec<f32> = raw
            .chunks_exact(4)
            .map(|c| f32::from_ne_bytes([c[0], c[1], c[2], c[3]]))
            .collect();
        // Fortran order (x fastest): store the dimensions reversed, as the original did.
        (
            v,
            if m.fortran {
                [dims[2], dims[1], dims[0]]
            } else {
                dims
            },
        )
    } else {
        let (v, l) = read_ascii_floats_counting(input, n)?;
        leftover = l.map(|l| (l, format!("{n} values")));
        (v, dims)
    };
    let data = data_range(&vals);
    let min = m.min.map(f64::from).or(data.map(|r| r.min)).unwrap_or(0.0);
    let max = m.max.map(f64::from).or(data.map(|r| r.max)).unwrap_or(0.0);
    write_array(out, dims, s, Some(ValueRange::new(min, max)), &vals)?;
    Ok(leftover)
}

/// The `main` of a converter binary: runs it on the process arguments and standard input,
/// prints the usage line (exit 255) or the error (exit 1).
pub fn main_for(tool: Tool) -> ! {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if crate::cli::help_or_version(tool.command(), &args) {
        std::process::exit(0);
    }
    let stdin = std::io::stdin();
    let mut lock = stdin.lock();
    match run(tool, &args, &mut lock) {
        Ok(done) => {
            if let Some(note) = done.note {
                eprintln!("{note}");
            }
            std::process::exit(0)
        }
        Err(ToolError::Usage(u)) => {
            eprintln!("{u}");
            std::process::exit(255)
        }
        Err(ToolError::Failed(e)) => {
            eprintln!("{}: {e:#}", tool.name());
            std::process::exit(1)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn a(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn getopt_glued_and_separate_values() {
        let p = getopt(
            &a(&["-lvort", "-u", "1/s", "-bF", "4", "5", "-o", "x.hdf", "6"]),
            "l:u:o:b::",
        )
        .unwrap();
        assert_eq!(
            p.opts,
            vec![
                ('l', "vort".into()),
                ('u', "1/s".into()),
                ('b', "F".into()),
                ('o', "x.hdf".into())
            ]
        );
        assert_eq!(p.operands, a(&["4", "5", "6"]));
        let p = getopt(&a(&["-b", "1", "--", "-2"]), "b::").unwrap();
        assert_eq!(p.opts, vec![('b', String::new())]);
        assert_eq!(p.operands, a(&["1", "-2"]));
        assert!(getopt(&a(&["-x"]), "l:").is_err());
        assert!(getopt(&a(&["-l"]), "l:").is_err());
    }

    #[test]
    fn bad_command_lines_are_usage_errors() {
        for args in [
            &["1", "2"][..],
            &["1", "2", "3", "4"],
            &["1", "x", "3"],
            &["0", "1", "1"],
            &["-q", "1", "1", "1"],
        ] {
            let r = run(Tool::Bytes, &a(args), &mut &[][..]);
            assert!(matches!(r, Err(ToolError::Usage(_))), "{args:?}");
        }
    }

    #[test]
    fn rescale_is_64_bit_and_zero_for_constant() {
        assert_eq!(rescale_u16(40000, 0, 60000), 43690);
        assert_eq!(rescale_u16(60000, 0, 60000), 65535);
        assert_eq!(rescale_u16(7, 7, 7), 0);
    }

    #[test]
    fn ascii_floats_stream_and_short_input() {
        let v = read_ascii_floats(&mut &b" 1.5\n-2e1\t3 4 5"[..], 4).unwrap();
        assert_eq!(v, vec![1.5, -20.0, 3.0, 4.0]);
        let e = read_ascii_floats(&mut &b"1 2"[..], 3)
            .unwrap_err()
            .to_string();
        assert!(e.contains("expected 3 values, got 2"), "{e}");
        assert!(read_ascii_floats(&mut &b"1 zz 3"[..], 3).is_err());
    }
}
