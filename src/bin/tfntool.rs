//! `tfntool` — check, inspect and reformat VFleet `.tfn` transfer-function files.
//!
//! ```text
//! tfntool check FILE...   parse strictly; "FILE: ok (Sum of 2, ndata 1)", or the syntax error,
//!                         or every colour value outside 0..=255, every type name that is
//!                         not its type code's and every negative weight (exit 1); a wrong
//!                         NDATA (accepted and recomputed) is warned about on stderr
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
use vfleet::tfun::tfn::c_fmt_f;
use vfleet::tfun::{read_tfn, read_tfn_checked, write_tfn, Table, TransferFunction};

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
    let nz: Vec<usize> = (0..t.entries.len())
        .filter(|&i| t.entries[i].a() != 0)
        .collect();
    let alpha = match (nz.first(), nz.last()) {
        (Some(lo), Some(hi)) => format!("alpha > 0 in slots {lo}..={hi} ({} slots)", nz.len()),
        _ => "alpha 0 everywhere".into(),
    };
    let max_a = t.entries.iter().map(|e| e.a()).max().unwrap_or(0);
    let e = |i: usize| {
        let c = t.entries[i];
        format!("({},{},{},{})", c.r(), c.g(), c.b(), c.a())
    };
    format!(
        "dvol {}, {alpha}, max alpha {max_a}, slot 0 {}, slot 128 {}, slot 255 {}",
        t.dvol,
        e(0),
        e(128),
        e(255)
    )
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
        Cmd::Check { files } => {
            let mut failed = false;
            for f in files {
                match read_tfn_checked(&f) {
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
