//! `tfntool` — check, inspect and reformat VFleet `.tfn` transfer-function files.
//!
//! ```text
//! tfntool check FILE...   parse strictly; "FILE: ok (Sum of 2, ndata 1)", or the syntax error,
//!                         or every colour value outside 0..=255, every type name that is
//!                         not its type code's and every negative weight (exit 1); a wrong
//!                         NDATA (accepted and recomputed) is warned about on stderr.
//!                         With --original, also rejects this VFleet's extension kinds
//!                         (VectorMagnitude, CurlMagnitude, RgbDirect), naming the kind:
//!                         whether the original VFleet could read the file
//! tfntool tree FILE       an indented outline of the tree
//! tfntool fmt FILE        the canonical text, byte for byte as VFleet writes it, on stdout
//!                         (what it corrected, as `check` reports it, is warned about on stderr)
//! ```
//!
//! Errors name the file, line and column, e.g.
//! `sample.tfn:12:5: expected ':' after table index, found "5 :"`.

use clap::{Parser, Subcommand};
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use vfleet::color::Rgba8;
use vfleet::tfun::tfn::c_fmt_f;
use vfleet::tfun::{
    read_tfn, read_tfn_checked, read_tfn_dialect, write_tfn, Table, TfnDialect, TransferFunction,
};

/// Check, inspect and reformat VFleet `.tfn` transfer-function files.
#[derive(Parser)]
#[command(
    name = "tfntool",
    version,
    about = "Check, inspect and reformat VFleet .tfn transfer-function files"
)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Parse each file strictly and report "ok", the first syntax error, or every colour
    /// value out of range, every misspelled type name and every negative weight, as
    /// FILE:LINE:COL (exit status 1 if any file fails).
    Check {
        /// Accept only the original VFleet's seven kinds (reject this VFleet's extensions,
        /// naming the kind).
        #[arg(long)]
        original: bool,
        /// The `.tfn` files.
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
    /// Print an indented outline: types, data-volume counts, weights, tables, blocks.
    Tree {
        /// The `.tfn` file.
        file: PathBuf,
    },
    /// Print the canonical text (what VFleet's Save writes) to standard output.
    Fmt {
        /// The `.tfn` file.
        file: PathBuf,
    },
}

/// "Sum of 2", "Table", "Mask (mask, input)".
fn short(tf: &TransferFunction) -> String {
    match tf {
        TransferFunction::Sum(c) | TransferFunction::SSum(c) => {
            format!("{} of {}", tf.kind_name(), c.len())
        }
        TransferFunction::Mask(m) => match (&m.mask, &m.input) {
            (Some(_), Some(_)) => "Mask".into(),
            (None, None) => "Mask lacking mask and input children".into(),
            (None, _) => "Mask lacking mask child".into(),
            _ => "Mask lacking input child".into(),
        },
        _ => tf.kind_name().into(),
    }
}

fn table_summary(t: &Table) -> String {
    format!("dvol {}, {}", t.dvol, entries_summary(&t.entries))
}

/// "alpha > 0 in slots …, max alpha …, slot 0 (r,g,b,a), slot 128 …, slot 255 …".
fn entries_summary(entries: &[Rgba8]) -> String {
    let alphas: Vec<u8> = entries.iter().map(|e| e.a()).collect();
    let e = |i: usize| {
        let c = entries[i];
        format!("({},{},{},{})", c.r(), c.g(), c.b(), c.a())
    };
    format!(
        "{}, slot 0 {}, slot 128 {}, slot 255 {}",
        alpha_summary(&alphas),
        e(0),
        e(128),
        e(255)
    )
}

/// "alpha > 0 in slots LO..=HI (N slots), max alpha M" of a table's opacities.
fn alpha_summary(alphas: &[u8]) -> String {
    let nz: Vec<usize> = (0..alphas.len()).filter(|&i| alphas[i] != 0).collect();
    let alpha = match (nz.first(), nz.last()) {
        (Some(lo), Some(hi)) => format!("alpha > 0 in slots {lo}..={hi} ({} slots)", nz.len()),
        _ => "alpha 0 everywhere".into(),
    };
    let max_a = alphas.iter().copied().max().unwrap_or(0);
    format!("{alpha}, max alpha {max_a}")
}

fn tree(tf: &TransferFunction, depth: usize, label: &str, out: &mut String) {
    let pad = "  ".repeat(depth);
    let head = format!(
        "{pad}{label}{} (type {}, ndata {})",
        tf.kind_name(),
        tf.type_code(),
        tf.ndata()
    );
    match tf {
        TransferFunction::BoundBox => out.push_str(&format!("{head}\n")),
        TransferFunction::Table(t) | TransferFunction::GradTable(t) => {
            out.push_str(&format!("{head}: {}\n", table_summary(t)))
        }
        TransferFunction::VectorMagnitude(v) | TransferFunction::CurlMagnitude(v) => {
            let [dx, dy, dz] = v.dvols;
            let range = if v.is_auto() {
                "automatic".to_string()
            } else {
                format!("{} to {}", c_fmt_f(v.range[0]), c_fmt_f(v.range[1]))
            };
            out.push_str(&format!(
                "{head}: dvols ({dx}, {dy}, {dz}), range {range}, {}\n",
                entries_summary(&v.entries)
            ))
        }
        TransferFunction::RgbDirect(r) => {
            let [dr, dg, db] = r.dvols;
            let index = match r.alpha_dvol {
                Some(da) => format!("opacity indexed by dvol {da}"),
                None => "opacity indexed by the brightest channel".to_string(),
            };
            out.push_str(&format!(
                "{head}: colour dvols ({dr}, {dg}, {db}), {index}, {}\n",
                alpha_summary(&r.alpha)
            ))
        }
        TransferFunction::Block(b) => {
            let f = |v: &[f32; 3]| v.map(c_fmt_f).join(", ");
            let c = b.color;
            out.push_str(&format!(
                "{head}: box ({}) - ({}), colour ({},{},{},{}), {}\n",
                f(&b.min),
                f(&b.max),
                c.r(),
                c.g(),
                c.b(),
                c.a(),
                if b.inside { "inside" } else { "outside" }
            ));
        }
        TransferFunction::Sum(c) | TransferFunction::SSum(c) => {
            out.push_str(&format!("{head}: {} children\n", c.len()));
            for (i, w) in c.iter().enumerate() {
                tree(
                    &w.tfun,
                    depth + 1,
                    &format!("[{}] weight {} ", i + 1, c_fmt_f(w.weight)),
                    out,
                );
            }
        }
        TransferFunction::Mask(m) => {
            out.push_str(&format!(
                "{head}: mask weight {}, input weight {}\n",
                c_fmt_f(m.mask_weight),
                c_fmt_f(m.input_weight)
            ));
            for (name, child) in [("mask", &m.mask), ("input", &m.input)] {
                match child {
                    Some(t) => tree(t, depth + 1, &format!("{name}: "), out),
                    None => out.push_str(&format!(
                        "{pad}  {name}: (absent: renders transparent, cannot be saved)\n"
                    )),
                }
            }
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.cmd {
        Cmd::Check { original, files } => {
            let dialect = if original {
                TfnDialect::Original
            } else {
                TfnDialect::Extended
            };
            let mut failed = false;
            for f in files {
                match read_tfn_dialect(&f, dialect) {
                    Ok(c) => {
                        for w in &c.warnings {
                            eprintln!("{}:{w}", f.display());
                        }
                        for p in &c.problems {
                            eprintln!("{}:{}:{}: {}", f.display(), p.line, p.column, p.message);
                        }
                        if c.problems.is_empty() {
                            let tf = &c.tfun;
                            println!("{}: ok ({}, ndata {})", f.display(), short(tf), tf.ndata())
                        } else {
                            failed = true;
                        }
                    }
                    Err(e) => {
                        eprintln!("{e}");
                        failed = true;
                    }
                }
            }
            if failed {
                ExitCode::FAILURE
            } else {
                ExitCode::SUCCESS
            }
        }
        Cmd::Tree { file } => match read_tfn(&file) {
            Ok(tf) => {
                let mut out = String::new();
                tree(&tf, 0, "", &mut out);
                print!("{out}");
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("tfntool: {e}");
                ExitCode::FAILURE
            }
        },
        Cmd::Fmt { file } => match read_tfn_checked(&file).and_then(|c| {
            for p in &c.problems {
                eprintln!("{}:{p}", file.display());
            }
            write_tfn(&c.tfun)
        }) {
            Ok(text) => {
                let mut so = std::io::stdout().lock();
                if so
                    .write_all(text.as_bytes())
                    .and_then(|_| so.flush())
                    .is_err()
                {
                    return ExitCode::FAILURE;
                }
                ExitCode::SUCCESS
            }
            Err(e @ vfleet::tfun::TfnError::Unwritable { .. }) => {
                eprintln!("tfntool: {}: {e}", file.display());
                ExitCode::FAILURE
            }
            Err(e) => {
                eprintln!("tfntool: {e}");
                ExitCode::FAILURE
            }
        },
    }
}
