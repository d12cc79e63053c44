//! The `.tfn` transfer-function file format (semantics §1): a strict reader and the
//! original's byte-exact writer.
//!
//! # Reading
//!
//! The original read `.tfn` files with C `fscanf`, so the format is a *token stream*:
//! line breaks mean nothing, integers are `%d` (optional sign, decimal digits), reals are
//! `%f` (C floating-point syntax, including exponents, hexadecimal floats and the
//! `inf`/`infinity`/`nan` spellings glibc accepts (any case); stored as `f32`), and the
//! type-name word after the two leading integers is any run of non-whitespace characters,
//! which is skipped (the type code decides; a name that is not the code's is reported, see
//! below). Table rows are `IDX:R G B A` with the colon immediately
//! after the index digits. Text after the last token of the top-level function is never
//! read.
//!
//! Where the original silently misbehaved (semantics §1.4: an unknown type, a missing
//! field, a bad table row, a failing child, a negative child count, a truncated file, …)
//! this reader rejects the whole file with a [`TfnError`] giving the line and column
//! (1-based, in characters) of the offending token and what was expected there.
//!
//! Decisions where the original is loose:
//!
//! * `NDATA` is never trusted: it is read (it must be an integer) and then ignored; the
//!   tree's [`TransferFunction::ndata`] is what the writer emits.
//! * Table and Block colour components go through [`sat8`]: values above 255 saturate to
//!   255, negative values wrap modulo 256 (`-1` → 255), exactly as the original did.
//!   Each such value, each misspelled type name, and each negative weight (of a Sum's or
//!   SSum's child, or a Mask's MASKW and INPUTW; read as it is) is reported with its line
//!   and column by [`read_tfn_checked`] ([`TfnChecked::problems`]): `tfntool check`
//!   rejects the file, VFleet's `load_tfun` loads it and logs a warning for each.
//! * A table row is named in errors by the file's own label (`IDX:`); a row whose label
//!   cannot be read is "the row after the one labelled N".
//! * Integers must fit a C `int` (32 bits); larger ones are an error (overflow was
//!   undefined in the original).
//! * An exponent marker without digits (`1e`, `2.5e+`) is an error, as in glibc's `scanf`
//!   (it consumes the marker and then fails to match).
//! * `nan` is read as glibc's `scanf` reads it: the three letters only, so a C99 payload
//!   `nan(123)` leaves `(123)` behind, which then fails to parse.
//! * Nesting deeper than [`MAX_DEPTH`] levels is rejected (the original had no limit; a
//!   hostile file could exhaust the stack).
//! * The Mask follows the GUI loader: a presence flag of 0 leaves that child absent.
//!
//! # This VFleet's extensions
//!
//! Three kinds beyond the original's seven ([`super::code`]: 11, 12, 13), each a leaf:
//!
//! ```text
//! body(11) VectorMagnitude := NAME DX DY DZ  MIN MAX  row × 256      (3 ints, 2 reals)
//! body(12) CurlMagnitude   := NAME DX DY DZ  MIN MAX  row × 256
//! body(13) RgbDirect       := NAME DR DG DB  ALPHAP [DA]  arow × 256 (ALPHAP int; DA
//!                                                                    present iff ALPHAP≠0)
//! row  := IDX ':' R G B A        (as a Table's)
//! arow := IDX ':' A
//! ```
//!
//! `DX DY DZ` are the data-volume positions of the x, y, z components, `MIN MAX` the
//! magnitude range mapped to bytes 0 … 255 (`MAX ≤ MIN`: automatic, see
//! [`super::vector`]); `DR DG DB` the colour volumes, `DA` the opacity volume and the
//! `arow`s the opacity table ([`super::rgb`]). NDATA is 3, or 4 for an RgbDirect with an
//! opacity volume. They are written as
//!
//! ```text
//! 11␠3␠VectorMagnitudeTransferFunction⏎ DX␠DY␠DZ␠⏎ %f␠%f⏎ then 256 rows as Table
//! 12␠3␠CurlMagnitudeTransferFunction⏎   (the same)
//! 13␠N␠RgbDirectTransferFunction⏎ DR␠DG␠DB␠ALPHAP[␠DA]␠⏎ then for i=0..255: i:␠A␠⏎
//! ```
//!
//! Files of the seven kinds read and write exactly as before. [`TfnDialect::Original`]
//! reads as the original VFleet would: a file using an extension is rejected with an error
//! that names the kind (`type code 12 is CurlMagnitude, an extension of this VFleet that
//! the original does not read`).
//!
//! # Writing
//!
//! [`write_tfn`] reproduces the original's `save` output byte for byte (semantics §1.5),
//! so every file the GUI wrote (`sample.tfn`, `default_tfun.tfn`, `test.tfn`, `tmp.tfn`)
//! is reproduced exactly. A Mask that lacks a child cannot be written: the original left a
//! truncated file behind (quirk C-14); this writer returns an error instead. [`save_tfn`]
//! writes through a temporary file in the target directory and renames it into place, so
//! a failed save never leaves a half-written file.

use super::{code, Block, Mask, RgbDirect, Table, TransferFunction, VectorTable, Weighted};
use crate::color::{sat8, Rgba8};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The deepest nesting of transfer functions the reader accepts (the top level is depth 1).
pub const MAX_DEPTH: usize = 64;

/// Which kinds a reader accepts.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, Default)]
pub enum TfnDialect {
    /// The original's seven kinds and this VFleet's extensions (what VFleet loads).
    #[default]
    Extended,
    /// The original's seven kinds only: what the original VFleet could read. An
    /// extension's type code is an error naming the kind.
    Original,
}

/// Why a `.tfn` file could not be read or a transfer function could not be written.
#[derive(Debug, thiserror::Error)]
pub enum TfnError {
    /// The text does not follow the `.tfn` grammar (every failure situation of semantics
    /// §1.4, and non-UTF-8 bytes).
    #[error("{prefix}{line}:{column}: expected {expected}, found {found}", prefix = file_prefix(.file))]
    Syntax {
        /// The file being parsed, when reading a file ([`read_tfn`]); `None` for
        /// [`parse_tfn`] on a string.
        file: Option<PathBuf>,
        /// 1-based line of the offending token (or of the end of the file).
        line: usize,
        /// 1-based column, counted in characters, of the offending token.
        column: usize,
        /// What the grammar required at that point.
        expected: String,
        /// What the file holds there: the offending text quoted, or `end of file`.
        found: String,
    },
    /// The file could not be read or written.
    #[error("{}: {source}", .file.display())]
    Io {
        /// The file concerned.
        file: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The tree cannot be represented in a `.tfn` file (a Mask lacking a child — the
    /// original wrote a truncated file, quirk C-14 — or a table without 256 entries).
    #[error("cannot write transfer function: {node}: {reason}")]
    Unwritable {
        /// Where in the tree: e.g. `top-level Sum > child 2 (Mask)`.
        node: String,
        /// What is wrong with it.
        reason: String,
    },
}

fn file_prefix(file: &Option<PathBuf>) -> String {
    match file {
        Some(f) => format!("{}:", f.display()),
        None => String::new(),
    }
}

impl TfnError {
    /// `(line, column)` of a syntax error, 1-based; `None` for other errors.
    pub fn location(&self) -> Option<(usize, usize)> {
        match self {
            TfnError::Syntax { line, column, .. } => Some((*line, *column)),
            _ => None,
        }
    }

    /// The "expected" part of a syntax error.
    pub fn expected(&self) -> Option<&str> {
        match self {
            TfnError::Syntax { expected, .. } => Some(expected),
            _ => None,
        }
    }

    fn with_file(self, path: &Path) -> Self {
        match self {
            TfnError::Syntax {
                file: None,
                line,
                column,
                expected,
                found,
            } => TfnError::Syntax {
                file: Some(path.to_path_buf()),
                line,
                column,
                expected,
                found,
            },
            e => e,
        }
    }
}

/// C `isspace` in the "C" locale.
fn is_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\n' | 0x0b | 0x0c | b'\r')
}

/// A harmless irregularity the reader accepted and corrected (the original printed a
/// warning or silently ignored it): at present, an `NDATA` that differs from the number
/// of data volumes the subtree really consumes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TfnWarning {
    /// 1-based line of the offending token.
    pub line: usize,
    /// 1-based column (in characters) of the offending token.
    pub column: usize,
    /// What was found and what was done about it.
    pub message: String,
}

impl std::fmt::Display for TfnWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}:{}: warning: {}",
            self.line, self.column, self.message
        )
    }
}

/// A `.tfn` file read with everything the reader noticed ([`read_tfn_checked`]).
#[derive(Clone, Debug, PartialEq)]
pub struct TfnChecked {
    /// The transfer function, as [`read_tfn`] gives it.
    pub tfun: TransferFunction,
    /// The irregularities corrected as the original corrected them ([`TfnWarning`]: a
    /// wrong NDATA).
    pub warnings: Vec<TfnWarning>,
    /// What the original accepted without a word but a strict check rejects, in file
    /// order: a colour value outside 0..=255 (read as the original read it: above 255
    /// as 255, below 0 modulo 256), and a type name that is not the one of its type code
    /// (`TableTransferFuntion` for code 3; the code decides, the name is read past).
    pub problems: Vec<TfnWarning>,
}

struct Parser<'a> {
    src: &'a str,
    b: &'a [u8],
    pos: usize,
    warnings: Vec<TfnWarning>,
    problems: Vec<TfnWarning>,
    dialect: TfnDialect,
}

type PResult<T> = Result<T, TfnError>;

impl<'a> Parser<'a> {
    fn new(src: &'a str) -> Self {
        Parser {
            src,
            b: src.as_bytes(),
            pos: 0,
            warnings: Vec::new(),
            problems: Vec::new(),
            dialect: TfnDialect::Extended,
        }
    }

    /// Records a [`TfnChecked::problems`] entry at byte offset `pos`.
    fn problem(&mut self, pos: usize, message: String) {
        let (line, column) = self.loc(pos);
        self.problems.push(TfnWarning {
            line,
            column,
            message,
        });
    }

    /// A colour component (`%d`, then [`sat8`] as the original did), recording a problem
    /// when it lies outside 0..=255; `what` names it for both messages.
    fn color(&mut self, what: &dyn Fn() -> String) -> PResult<u8> {
        let (v, pos) = self.int(what)?;
        let byte = sat8(v as i64);
        if !(0..=255).contains(&v) {
            self.problem(
                pos,
                format!("{} is {v}, outside 0..=255 (read as {byte})", what()),
            );
        }
        Ok(byte)
    }

    fn skip_ws(&mut self) {
        while self.pos < self.b.len() && is_space(self.b[self.pos]) {
            self.pos += 1;
        }
    }

    fn peek(&self, at: usize) -> Option<u8> {
        self.b.get(at).copied()
    }

    /// 1-based (line, column in characters) of byte offset `pos`.
    fn loc(&self, pos: usize) -> (usize, usize) {
        let pos = pos.min(self.b.len());
        let before = &self.b[..pos];
        let line = before.iter().filter(|&&c| c == b'\n').count() + 1;
        let start = before
            .iter()
            .rposition(|&c| c == b'\n')
            .map_or(0, |p| p + 1);
        // `pos` is always at a char boundary: every position the parser stops at follows
        // an ASCII byte or is the start of a token.
        let column = self
            .src
            .get(start..pos)
            .map_or(pos - start, |s| s.chars().count())
            + 1;
        (line, column)
    }

    /// The token at `pos` (a maximal non-whitespace run, shortened), quoted; or
    /// `end of file`.
    fn found_at(&self, pos: usize) -> String {
        if pos >= self.b.len() {
            return "end of file".to_string();
        }
        let end = (pos..self.b.len())
            .find(|&p| is_space(self.b[p]))
            .unwrap_or(self.b.len());
        let tok = &self.src[pos..end];
        let mut short: String = tok.chars().take(24).collect();
        if short.len() < tok.len() {
            short.push('…');
        }
        format!("{short:?}")
    }

    fn err_found(&self, pos: usize, expected: impl Into<String>, found: String) -> TfnError {
        let (line, column) = self.loc(pos);
        TfnError::Syntax {
            file: None,
            line,
            column,
            expected: expected.into(),
            found,
        }
    }

    fn err(&self, pos: usize, expected: impl Into<String>) -> TfnError {
        self.err_found(pos, expected, self.found_at(pos))
    }

    /// `%d`: returns the value and the byte offset where the number starts.
    fn int(&mut self, what: &dyn Fn() -> String) -> PResult<(i32, usize)> {
        self.skip_ws();
        let start = self.pos;
        let mut p = start;
        if matches!(self.peek(p), Some(b'+' | b'-')) {
            p += 1;
        }
        let digits = p;
        while self.peek(p).is_some_and(|c| c.is_ascii_digit()) {
            p += 1;
        }
        if p == digits {
            return Err(self.err(start, what()));
        }
        match self.src[start..p].parse::<i32>() {
            Ok(v) => {
                self.pos = p;
                Ok((v, start))
            }
            Err(_) => Err(self.err_found(
                start,
                format!("{} (a 32-bit integer)", what()),
                format!("{:?}", &self.src[start..p]),
            )),
        }
    }

    /// `%f`: a C floating-point number as glibc's `scanf` accepts it, stored as `f32`.
    fn real(&mut self, what: &dyn Fn() -> String) -> PResult<f32> {
        self.skip_ws();
        let start = self.pos;
        match self.scan_real(start) {
            Some((v, end)) => {
                self.pos = end;
                Ok(v)
            }
            None => Err(self.err(start, what())),
        }
    }

    /// A weight (`%f`), recording a problem when it is negative (read as it is, as the
    /// original did); `what` names it for both messages, its words before " (" for the
    /// problem.
    fn weight(&mut self, what: &dyn Fn() -> String) -> PResult<f32> {
        self.skip_ws();
        let start = self.pos;
        let v = self.real(what)?;
        if v < 0.0 {
            let text = &self.src[start..self.pos];
            let name = what();
            let name = name.split(" (").next().unwrap_or_default().to_string();
            self.problem(
                start,
                format!("{name} is {text}, a negative weight (read as it is)"),
            );
        }
        Ok(v)
    }

    fn starts_with_ci(&self, at: usize, word: &str) -> bool {
        self.b
            .get(at..at + word.len())
            .is_some_and(|s| s.eq_ignore_ascii_case(word.as_bytes()))
    }

    fn scan_real(&self, start: usize) -> Option<(f32, usize)> {
        let mut p = start;
        let neg = match self.peek(p) {
            Some(b'-') => {
                p += 1;
                true
            }
            Some(b'+') => {
                p += 1;
                false
            }
            _ => false,
        };
        let sign = |v: f32| if neg { -v } else { v };
        if self.starts_with_ci(p, "inf") {
            p += 3;
            // "infinity" may follow; a partial "infin" is a matching failure in glibc.
            let rest = b"inity";
            let n = (0..rest.len())
                .take_while(|&i| {
                    self.peek(p + i)
                        .is_some_and(|c| c.eq_ignore_ascii_case(&rest[i]))
                })
                .count();
            return match n {
                0 => Some((sign(f32::INFINITY), p)),
                5 => Some((sign(f32::INFINITY), p + 5)),
                _ => None,
            };
        }
        if self.starts_with_ci(p, "nan") {
            // glibc's scanf collects only the three letters; a "(payload)" is left for
            // the next directive (and so fails wherever a number or row follows).
            return Some((sign(f32::NAN), p + 3));
        }
        if self.peek(p) == Some(b'0') && matches!(self.peek(p + 1), Some(b'x' | b'X')) {
            return self.scan_hex(p + 2).map(|(v, e)| (sign(v), e));
        }
        let mant = p;
        let mut ndig = 0;
        while self.peek(p).is_some_and(|c| c.is_ascii_digit()) {
            p += 1;
            ndig += 1;
        }
        if self.peek(p) == Some(b'.') {
            p += 1;
            while self.peek(p).is_some_and(|c| c.is_ascii_digit()) {
                p += 1;
                ndig += 1;
            }
        }
        if ndig == 0 {
            return None;
        }
        if matches!(self.peek(p), Some(b'e' | b'E')) {
            p += 1;
            if matches!(self.peek(p), Some(b'+' | b'-')) {
                p += 1;
            }
            let d = p;
            while self.peek(p).is_some_and(|c| c.is_ascii_digit()) {
                p += 1;
            }
            if p == d {
                return None;
            }
        }
        // Rust's parser rounds correctly to f32, as glibc's strtof does. It rejects a
        // mantissa like "5." only in older versions; normalise to be safe.
        let text = &self.src[mant..p];
        let v = text
            .parse::<f32>()
            .ok()
            .or_else(|| text.replace(".e", ".0e").parse::<f32>().ok())?;
        Some((sign(v), p))
    }

    /// Hexadecimal float after the `0x`: hex digits, optional `.` and hex digits, optional
    /// binary exponent `p[+-]digits`.
    fn scan_hex(&self, mut p: usize) -> Option<(f32, usize)> {
        let mut mant: u64 = 0;
        let mut exp: i64 = 0;
        let mut sticky = false;
        let mut ndig = 0;
        let mut frac = false;
        loop {
            match self.peek(p) {
                Some(c) if c.is_ascii_hexdigit() => {
                    let d = (c as char).to_digit(16).unwrap_or(0) as u64;
                    if mant >> 56 == 0 {
                        mant = (mant << 4) | d;
                        if frac {
                            exp -= 4;
                        }
                    } else {
                        sticky |= d != 0;
                        if !frac {
                            exp += 4;
                        }
                    }
                    ndig += 1;
                }
                Some(b'.') if !frac => frac = true,
                _ => break,
            }
            p += 1;
        }
        if ndig == 0 {
            return None;
        }
        if matches!(self.peek(p), Some(b'p' | b'P')) {
            let mut q = p + 1;
            let eneg = match self.peek(q) {
                Some(b'-') => {
                    q += 1;
                    true
                }
                Some(b'+') => {
                    q += 1;
                    false
                }
                _ => false,
            };
            let d = q;
            let mut e: i64 = 0;
            while let Some(c) = self.peek(q).filter(u8::is_ascii_digit) {
                e = (e * 10 + (c - b'0') as i64).min(1 << 20);
                q += 1;
            }
            if q == d {
                return None;
            }
            exp += if eneg { -e } else { e };
            p = q;
        }
        // The sticky bit only matters for exact ties; fold it into the lowest bit.
        let m = if sticky { mant | 1 } else { mant };
        let v = (m as f64) * 2f64.powi(exp.clamp(-2000, 2000) as i32);
        Some((v as f32, p))
    }

    /// `%*s`: one run of non-whitespace characters, discarded; a problem is recorded
    /// when it is not `want`, the name of the type code read before it.
    fn name(&mut self, want: &str, code: i32) -> PResult<()> {
        self.skip_ws();
        if self.pos >= self.b.len() {
            return Err(self.err(
                self.pos,
                "the type name (any word, e.g. TableTransferFunction)",
            ));
        }
        let start = self.pos;
        while self.pos < self.b.len() && !is_space(self.b[self.pos]) {
            self.pos += 1;
        }
        let word = &self.src[start..self.pos];
        if word != want {
            let word = format!("{word:?}");
            self.problem(
                start,
                format!("type code {code} is {want}, but the type name is {word} (read as {want})"),
            );
        }
        Ok(())
    }

    fn tfun(&mut self, depth: usize) -> PResult<TransferFunction> {
        let (ty, tpos) = self.int(&|| "a transfer-function type code".into())?;
        if depth > MAX_DEPTH {
            return Err(self.err_found(
                tpos,
                format!("at most {MAX_DEPTH} levels of nested transfer functions"),
                "a deeper one".to_string(),
            ));
        }
        let original = code::ORIGINAL.contains(&ty);
        let extension = code::EXTENDED.contains(&ty);
        if self.dialect == TfnDialect::Original && extension {
            let kind = code::kind_name(ty).unwrap_or("?");
            return Err(self.err_found(
                tpos,
                "a transfer-function type code the original VFleet reads (1, 2, 3, 7, 8, 9 or 10)",
                format!(
                    "{:?}: type code {ty} is {kind}, an extension of this VFleet that the original does not read",
                    ty.to_string()
                ),
            ));
        }
        if !original && !extension {
            return Err(self.err_found(
                tpos,
                "a loadable transfer-function type code (1, 2, 3, 7, 8, 9 or 10, or this VFleet's 11, 12 or 13)",
                format!("{:?}", ty.to_string()),
            ));
        }
        let (ndata, npos) =
            self.int(&|| "NDATA (the data-volume count) after the type code".into())?;
        let kind = code::kind_name(ty).unwrap_or("Mask");
        self.name(&format!("{kind}TransferFunction"), ty)?;
        let tf = match ty {
            code::BOUND_BOX => TransferFunction::BoundBox,
            code::SUM => TransferFunction::Sum(self.weighted("Sum", depth)?),
            code::SSUM => TransferFunction::SSum(self.weighted("SSum", depth)?),
            code::TABLE => TransferFunction::Table(self.table("Table")?),
            code::GRAD_TABLE => TransferFunction::GradTable(self.table("GradTable")?),
            code::BLOCK => TransferFunction::Block(self.block()?),
            code::VECTOR_MAGNITUDE => {
                TransferFunction::VectorMagnitude(self.vector_table("VectorMagnitude")?)
            }
            code::CURL_MAGNITUDE => {
                TransferFunction::CurlMagnitude(self.vector_table("CurlMagnitude")?)
            }
            code::RGB_DIRECT => TransferFunction::RgbDirect(self.rgb_direct()?),
            _ => TransferFunction::Mask(self.mask(depth)?),
        };
        let real = tf.ndata();
        if i64::from(ndata) != real as i64 {
            let (line, column) = self.loc(npos);
            self.warnings.push(TfnWarning {
                line,
                column,
                message: format!(
                    "NDATA says {ndata} but this {} consumes {real} data volume{}; using {real}",
                    tf.kind_name(),
                    if real == 1 { "" } else { "s" }
                ),
            });
        }
        Ok(tf)
    }

    fn weighted(&mut self, kind: &str, depth: usize) -> PResult<Vec<Weighted>> {
        let (n, npos) = self.int(&|| format!("the {kind} child count N"))?;
        if n < 0 {
            return Err(self.err(npos, format!("a non-negative {kind} child count")));
        }
        let n = n as usize;
        let mut weights = Vec::new();
        for i in 0..n {
            weights
                .push(self.weight(&|| format!("{kind} weight {} of {n} (a real number)", i + 1))?);
        }
        let mut out = Vec::with_capacity(n);
        for weight in weights {
            out.push(Weighted {
                weight,
                tfun: self.tfun(depth + 1)?,
            });
        }
        Ok(out)
    }

    fn table(&mut self, kind: &str) -> PResult<Table> {
        let (dvol, _) = self.int(&|| format!("the {kind} data-volume index DVOL"))?;
        let mut t = Table::new(dvol);
        self.rows(kind, &["red", "green", "blue", "alpha"], |idx, c| {
            t.entries[idx] = Rgba8([c[0], c[1], c[2], c[3]])
        })?;
        Ok(t)
    }

    /// 256 rows `IDX: V…` of `channels.len()` colour values each, handing each row's
    /// index and values to `set`.
    fn rows(
        &mut self,
        kind: &str,
        channels: &[&str],
        mut set: impl FnMut(usize, &[u8]),
    ) -> PResult<()> {
        // Rows are named by the file's own labels (`IDX:`): a row whose label cannot be
        // read is "the row after the one labelled N".
        let mut previous: Option<i32> = None;
        for _ in 0..256 {
            let row = match previous {
                None => format!("the first {kind} row (of 256, labelled 0..=255)"),
                Some(p) => format!("the {kind} row after the one labelled {p} (of 256)"),
            };
            let (idx, ipos) = self.int(&|| format!("{row}: an index 0..=255"))?;
            if self.peek(self.pos) != Some(b':') {
                let found = if self.pos >= self.b.len() {
                    format!("{:?} then end of file", &self.src[ipos..self.pos])
                } else {
                    let mut q = self.pos;
                    while q < self.b.len() && is_space(self.b[q]) {
                        q += 1;
                    }
                    let end = self.src[q..].chars().next().map_or(q, |c| q + c.len_utf8());
                    format!("{:?}", &self.src[ipos..end])
                };
                return Err(self.err_found(ipos, "':' after table index", found));
            }
            if !(0..=255).contains(&idx) {
                return Err(self.err_found(
                    ipos,
                    format!("{row}: an index 0..=255"),
                    format!("{:?}", idx.to_string()),
                ));
            }
            previous = Some(idx);
            self.pos += 1;
            let mut c = [0u8; 4];
            for (ch, name) in c.iter_mut().zip(channels) {
                *ch = self.color(&|| format!("the {name} value of {kind} row {idx}"))?;
            }
            set(idx as usize, &c[..channels.len()]);
        }
        Ok(())
    }

    fn vector_table(&mut self, kind: &str) -> PResult<VectorTable> {
        let mut dvols = [0i32; 3];
        for (d, name) in dvols.iter_mut().zip(["DX", "DY", "DZ"]) {
            *d = self
                .int(&|| format!("the {kind} component data-volume index {name}"))?
                .0;
        }
        let lo = self.real(&|| format!("the {kind} range MIN (a real number)"))?;
        let hi = self.real(&|| format!("the {kind} range MAX (a real number)"))?;
        let mut t = VectorTable::new(dvols);
        t.range = [lo, hi];
        self.rows(kind, &["red", "green", "blue", "alpha"], |idx, c| {
            t.entries[idx] = Rgba8([c[0], c[1], c[2], c[3]])
        })?;
        Ok(t)
    }

    fn rgb_direct(&mut self) -> PResult<RgbDirect> {
        let mut dvols = [0i32; 3];
        for (d, name) in dvols.iter_mut().zip(["DR", "DG", "DB"]) {
            *d = self
                .int(&|| format!("the RgbDirect colour data-volume index {name}"))?
                .0;
        }
        let (alphap, _) = self.int(&|| "the RgbDirect opacity-volume flag ALPHAP".into())?;
        let alpha_dvol = if alphap != 0 {
            Some(
                self.int(&|| "the RgbDirect opacity data-volume index DA".into())?
                    .0,
            )
        } else {
            None
        };
        let mut r = RgbDirect::new(dvols);
        r.alpha_dvol = alpha_dvol;
        r.alpha = vec![0; 256];
        self.rows("RgbDirect", &["alpha"], |idx, c| r.alpha[idx] = c[0])?;
        Ok(r)
    }

    fn block(&mut self) -> PResult<Block> {
        let mut f = [0f32; 6];
        for (v, name) in f
            .iter_mut()
            .zip(["FXMIN", "FYMIN", "FZMIN", "FXMAX", "FYMAX", "FZMAX"])
        {
            *v = self.real(&|| format!("the Block fraction {name} (a real number)"))?;
        }
        let mut c = [0u8; 4];
        for (ch, name) in c.iter_mut().zip(["red", "green", "blue", "alpha"]) {
            *ch = self.color(&|| format!("the Block {name} value"))?;
        }
        let (inside, _) = self.int(&|| "the Block INSIDE flag".into())?;
        Ok(Block {
            min: [f[0], f[1], f[2]],
            max: [f[3], f[4], f[5]],
            color: Rgba8(c),
            inside: inside != 0,
        })
    }

    fn mask(&mut self, depth: usize) -> PResult<Mask> {
        let (maskp, _) = self.int(&|| "the Mask presence flag MASKP".into())?;
        let mask_weight = self.weight(&|| "the Mask weight MASKW (a real number)".into())?;
        let (inputp, _) = self.int(&|| "the Mask presence flag INPUTP".into())?;
        let input_weight =
            self.weight(&|| "the Mask input weight INPUTW (a real number)".into())?;
        let mask = if maskp != 0 {
            Some(Box::new(self.tfun(depth + 1)?))
        } else {
            None
        };
        let input = if inputp != 0 {
            Some(Box::new(self.tfun(depth + 1)?))
        } else {
            None
        };
        Ok(Mask {
            mask_weight,
            input_weight,
            mask,
            input,
        })
    }
}

/// Parses the text of a `.tfn` file (semantics §1.2–1.3). Text after the top-level
/// function is ignored. Errors carry the line and column but no file name (see
/// [`read_tfn`]).
pub fn parse_tfn(text: &str) -> Result<TransferFunction, TfnError> {
    parse_tfn_with_warnings(text).map(|(tf, _)| tf)
}

/// [`parse_tfn`], also returning the irregularities that were accepted and corrected
/// (see [`TfnWarning`]), in file order of the nodes' completion.
pub fn parse_tfn_with_warnings(
    text: &str,
) -> Result<(TransferFunction, Vec<TfnWarning>), TfnError> {
    parse_tfn_checked(text).map(|c| (c.tfun, c.warnings))
}

/// [`parse_tfn`], also returning the irregularities corrected and the problems a strict
/// check rejects ([`TfnChecked`]).
pub fn parse_tfn_checked(text: &str) -> Result<TfnChecked, TfnError> {
    parse_tfn_dialect(text, TfnDialect::Extended)
}

/// [`parse_tfn_checked`] accepting the kinds of `dialect` only.
pub fn parse_tfn_dialect(text: &str, dialect: TfnDialect) -> Result<TfnChecked, TfnError> {
    let mut p = Parser::new(text);
    p.dialect = dialect;
    let tfun = p.tfun(1)?;
    Ok(TfnChecked {
        tfun,
        warnings: p.warnings,
        problems: p.problems,
    })
}

/// Reads and parses a `.tfn` file. I/O failures and non-UTF-8 bytes are errors naming the
/// file, as are all syntax errors.
pub fn read_tfn(path: &Path) -> Result<TransferFunction, TfnError> {
    read_tfn_with_warnings(path).map(|(tf, _)| tf)
}

/// [`read_tfn`], also returning the accepted irregularities (see [`TfnWarning`]).
pub fn read_tfn_with_warnings(
    path: &Path,
) -> Result<(TransferFunction, Vec<TfnWarning>), TfnError> {
    read_tfn_checked(path).map(|c| (c.tfun, c.warnings))
}

/// [`read_tfn`], also returning the irregularities corrected and the problems a strict
/// check rejects ([`TfnChecked`]).
pub fn read_tfn_checked(path: &Path) -> Result<TfnChecked, TfnError> {
    read_tfn_dialect(path, TfnDialect::Extended)
}

/// [`read_tfn_checked`] accepting the kinds of `dialect` only.
pub fn read_tfn_dialect(path: &Path, dialect: TfnDialect) -> Result<TfnChecked, TfnError> {
    let bytes = std::fs::read(path).map_err(|source| TfnError::Io {
        file: path.to_path_buf(),
        source,
    })?;
    let text = match std::str::from_utf8(&bytes) {
        Ok(t) => t,
        Err(e) => {
            let good = e.valid_up_to();
            // The valid prefix is a str, so the location is computed on it.
            let prefix = std::str::from_utf8(&bytes[..good]).unwrap_or("");
            let p = Parser::new(prefix);
            let (line, column) = p.loc(good);
            return Err(TfnError::Syntax {
                file: Some(path.to_path_buf()),
                line,
                column,
                expected: "UTF-8 text".to_string(),
                found: format!("the byte 0x{:02x}", bytes[good]),
            });
        }
    };
    parse_tfn_dialect(text, dialect).map_err(|e| e.with_file(path))
}

/// C `printf("%f")` of a float: six decimals of the exact binary value; `inf`, `-inf`,
/// `nan` and `-nan` spelled as glibc does.
pub fn c_fmt_f(x: f32) -> String {
    if x.is_nan() {
        if x.is_sign_negative() { "-nan" } else { "nan" }.to_string()
    } else if x.is_infinite() {
        if x < 0.0 { "-inf" } else { "inf" }.to_string()
    } else {
        format!("{:.6}", x as f64)
    }
}

fn write_node(tf: &TransferFunction, path: &str, out: &mut String) -> Result<(), TfnError> {
    // Writing to a String cannot fail.
    let _ = write!(out, "{} {} ", tf.type_code(), tf.ndata());
    let unwritable = |reason: &str| TfnError::Unwritable {
        node: path.to_string(),
        reason: reason.to_string(),
    };
    match tf {
        TransferFunction::BoundBox => out.push_str("BoundBoxTransferFunction\n"),
        TransferFunction::Sum(c) | TransferFunction::SSum(c) => {
            out.push_str(if matches!(tf, TransferFunction::Sum(_)) {
                "SumTransferFunction\n"
            } else {
                "SSumTransferFunction\n"
            });
            let _ = writeln!(out, "{} ", c.len());
            for w in c {
                let _ = write!(out, "{} ", c_fmt_f(w.weight));
            }
            out.push('\n');
            for (i, w) in c.iter().enumerate() {
                let p = format!("{path} > child {} ({})", i + 1, w.tfun.kind_name());
                write_node(&w.tfun, &p, out)?;
            }
        }
        TransferFunction::Table(t) | TransferFunction::GradTable(t) => {
            if t.entries.len() != 256 {
                return Err(unwritable(&format!(
                    "the table has {} entries, not 256",
                    t.entries.len()
                )));
            }
            out.push_str(if matches!(tf, TransferFunction::Table(_)) {
                "TableTransferFunction\n"
            } else {
                "GradTableTransferFunction\n"
            });
            let _ = writeln!(out, "{} ", t.dvol);
            for (i, e) in t.entries.iter().enumerate() {
                let _ = writeln!(out, "{i}: {} {} {} {} ", e.r(), e.g(), e.b(), e.a());
            }
        }
        TransferFunction::VectorMagnitude(v) | TransferFunction::CurlMagnitude(v) => {
            if v.entries.len() != 256 {
                return Err(unwritable(&format!(
                    "the table has {} entries, not 256",
                    v.entries.len()
                )));
            }
            let _ = writeln!(out, "{}TransferFunction", tf.kind_name());
            let [dx, dy, dz] = v.dvols;
            let _ = writeln!(out, "{dx} {dy} {dz} ");
            let _ = writeln!(out, "{} {}", c_fmt_f(v.range[0]), c_fmt_f(v.range[1]));
            for (i, e) in v.entries.iter().enumerate() {
                let _ = writeln!(out, "{i}: {} {} {} {} ", e.r(), e.g(), e.b(), e.a());
            }
        }
        TransferFunction::RgbDirect(r) => {
            if r.alpha.len() != 256 {
                return Err(unwritable(&format!(
                    "the opacity table has {} entries, not 256",
                    r.alpha.len()
                )));
            }
            out.push_str("RgbDirectTransferFunction\n");
            let [dr, dg, db] = r.dvols;
            match r.alpha_dvol {
                Some(da) => {
                    let _ = writeln!(out, "{dr} {dg} {db} 1 {da} ");
                }
                None => {
                    let _ = writeln!(out, "{dr} {dg} {db} 0 ");
                }
            }
            for (i, a) in r.alpha.iter().enumerate() {
                let _ = writeln!(out, "{i}: {a} ");
            }
        }
        TransferFunction::Block(b) => {
            out.push_str("BlockTransferFunction\n");
            let f: Vec<String> = b.min.iter().chain(&b.max).map(|&x| c_fmt_f(x)).collect();
            let _ = writeln!(out, "{}", f.join(" "));
            let c = b.color;
            let _ = writeln!(
                out,
                "{} {} {} {} {}",
                c.r(),
                c.g(),
                c.b(),
                c.a(),
                b.inside as i32
            );
        }
        TransferFunction::Mask(m) => {
            let (Some(mask), Some(input)) = (&m.mask, &m.input) else {
                let which = match (&m.mask, &m.input) {
                    (None, None) => "mask and input children",
                    (None, _) => "mask child",
                    _ => "input child",
                };
                return Err(unwritable(&format!(
                    "the Mask has no {which}; a .tfn file cannot express that (the original wrote a truncated file, quirk C-14)"
                )));
            };
            out.push_str("MaskTransferFunction\n");
            let _ = writeln!(
                out,
                "1 {} 1 {}",
                c_fmt_f(m.mask_weight),
                c_fmt_f(m.input_weight)
            );
            write_node(mask, &format!("{path} > mask ({})", mask.kind_name()), out)?;
            write_node(
                input,
                &format!("{path} > input ({})", input.kind_name()),
                out,
            )?;
        }
    }
    Ok(())
}

/// The `.tfn` text of `tf`, byte for byte as the original's writer produced it
/// (semantics §1.5). Fails, writing nothing, for a Mask lacking a child (quirk C-14
/// fixed) or a table without 256 entries.
pub fn write_tfn(tf: &TransferFunction) -> Result<String, TfnError> {
    let mut out = String::new();
    write_node(tf, &format!("top-level {}", tf.kind_name()), &mut out)?;
    Ok(out)
}

/// Writes `tf` to `path` atomically: the text goes to a temporary file in the same
/// directory, which is then renamed over `path`. On any failure (including an unwritable
/// tree) `path` is left untouched and the temporary file removed.
pub fn save_tfn(path: &Path, tf: &TransferFunction) -> Result<(), TfnError> {
    let text = write_tfn(tf)?;
    crate::atomic::write_atomically(path, text.as_bytes()).map_err(|source| TfnError::Io {
        file: path.to_path_buf(),
        source,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn real(s: &str) -> Option<(f32, usize)> {
        Parser::new(s).scan_real(0)
    }

    #[test]
    fn c_real_syntax() {
        assert_eq!(real("1.5e3 "), Some((1500.0, 5)));
        assert_eq!(real("-.25"), Some((-0.25, 4)));
        assert_eq!(real("7."), Some((7.0, 2)));
        assert_eq!(real("+3x"), Some((3.0, 2)));
        assert_eq!(real("0x1.8p1"), Some((3.0, 7)));
        assert_eq!(real("0X.8"), Some((0.5, 4)));
        assert_eq!(real("-0x10"), Some((-16.0, 5)));
        assert_eq!(real("0x1p-149"), Some((f32::from_bits(1), 8)));
        assert_eq!(real("INF"), Some((f32::INFINITY, 3)));
        assert_eq!(real("-infinity,"), Some((f32::NEG_INFINITY, 9)));
        assert!(real("NaN(1)").is_some_and(|(v, e)| v.is_nan() && e == 3));
        assert!(real("-nan").is_some_and(|(v, _)| v.is_nan() && v.is_sign_negative()));
        assert_eq!(real("1e999"), Some((f32::INFINITY, 5)));
        for bad in [
            "", ".", "-", "e5", "1e", "1e+", "infi", "infinit", "0x", "0xg", "0x1p", "x1", "\u{e9}",
        ] {
            assert_eq!(real(bad), None, "{bad:?}");
        }
    }

    #[test]
    fn c_printf_f() {
        assert_eq!(c_fmt_f(1.0), "1.000000");
        assert_eq!(c_fmt_f(24.0 / 47.0), "0.510638");
        assert_eq!(c_fmt_f(-0.0), "-0.000000");
        assert_eq!(c_fmt_f(0.1), "0.100000");
        assert_eq!(c_fmt_f(1e-7), "0.000000");
        // The f32 nearest 2.5e-6 lies just below the tie: exact expansion, then rounding.
        assert_eq!(c_fmt_f(2.5e-6), "0.000002");
        assert_eq!(c_fmt_f(16777217.0), "16777216.000000");
        assert_eq!(c_fmt_f(f32::NEG_INFINITY), "-inf");
        assert_eq!(c_fmt_f(-f32::NAN), "-nan");
    }

    #[test]
    fn locations_are_one_based_characters() {
        let p = Parser::new("ab\n\u{e7}d x");
        assert_eq!(p.loc(0), (1, 1));
        assert_eq!(p.loc(3), (2, 1));
        assert_eq!(p.loc(7), (2, 4));
        assert_eq!(p.found_at(7), "\"x\"");
        assert_eq!(p.found_at(8), "end of file");
    }
}
