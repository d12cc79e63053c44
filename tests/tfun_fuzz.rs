//! Deterministic fuzzing of the `.tfn` reader and writer: random trees are written and
//! must parse back equal; the texts are then mutated (byte flips, truncations,
//! insertions, token swaps, token duplications/deletions) and fed to the reader, which
//! must never panic and, whenever it accepts a mutant, must accept its canonical rewrite
//! and reproduce it exactly.
//!
//! A fixed-seed generator keeps the test reproducible; a failure prints the seed-derived
//! case number and the offending input.

use vfleet::color::Rgba8;
use vfleet::tfun::{
    parse_tfn, write_tfn, Block, Mask, RgbDirect, Table, TfnError, TransferFunction, VectorTable,
    Weighted,
};

/// SplitMix64: small, fast, deterministic.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn chance(&mut self, percent: usize) -> bool {
        self.below(100) < percent
    }
}

/// A float that survives `%f` exactly: a multiple of 1/64 (at most six decimals).
fn weight(r: &mut Rng) -> f32 {
    match r.below(10) {
        0 => 1.0,
        1 => 0.0,
        2 => "0.510638".parse().unwrap(),
        3 => -(r.below(200) as f32) / 64.0,
        _ => r.below(400) as f32 / 64.0,
    }
}

fn table(r: &mut Rng) -> Table {
    let mut t = Table::new(r.below(5) as i32 - 1);
    let n = r.below(6);
    for _ in 0..n {
        let i = r.below(256);
        t.entries[i] = Rgba8::new(
            r.below(256) as u8,
            r.below(256) as u8,
            r.below(256) as u8,
            r.below(256) as u8,
        );
    }
    t
}

/// One of this VFleet's extension kinds (VectorMagnitude, CurlMagnitude, RgbDirect with
/// or without an opacity volume), or a BoundBox half the time (their tables are long).
fn extension(r: &mut Rng) -> TransferFunction {
    if r.chance(50) {
        return TransferFunction::BoundBox;
    }
    let dvols = [
        r.below(5) as i32 - 1,
        r.below(5) as i32 - 1,
        r.below(5) as i32 - 1,
    ];
    match r.below(3) {
        0 | 1 => {
            let t = table(r);
            let v = VectorTable {
                dvols,
                range: [weight(r), weight(r)],
                entries: t.entries,
            };
            if r.chance(50) {
                TransferFunction::VectorMagnitude(v)
            } else {
                TransferFunction::CurlMagnitude(v)
            }
        }
        _ => {
            let mut n = RgbDirect::new(dvols);
            n.alpha_dvol = r.chance(50).then(|| r.below(5) as i32 - 1);
            for _ in 0..r.below(4) {
                let i = r.below(256);
                n.alpha[i] = r.below(256) as u8;
            }
            TransferFunction::RgbDirect(n)
        }
    }
}

fn tree(r: &mut Rng, depth: usize) -> TransferFunction {
    let leaf = depth >= 3 || r.chance(45);
    let kind = if leaf { r.below(5) } else { 5 + r.below(3) };
    match kind {
        0 => TransferFunction::BoundBox,
        // Tables are long (256 rows); keep them a minority so the test stays fast.
        1 if r.chance(40) => TransferFunction::Table(table(r)),
        1 => TransferFunction::BoundBox,
        2 if r.chance(30) => TransferFunction::GradTable(table(r)),
        2 | 3 => TransferFunction::Block(Block {
            min: [weight(r), weight(r), weight(r)],
            max: [weight(r), weight(r), weight(r)],
            color: Rgba8::new(
                r.below(256) as u8,
                r.below(256) as u8,
                r.below(256) as u8,
                r.below(256) as u8,
            ),
            inside: r.chance(50),
        }),
        4 => extension(r),
        5 | 6 => {
            let n = r.below(4);
            let c = (0..n)
                .map(|_| Weighted {
                    weight: weight(r),
                    tfun: tree(r, depth + 1),
                })
                .collect();
            if kind == 5 {
                TransferFunction::Sum(c)
            } else {
                TransferFunction::SSum(c)
            }
        }
        _ => TransferFunction::Mask(Mask {
            mask_weight: weight(r),
            input_weight: weight(r),
            mask: Some(Box::new(tree(r, depth + 1))),
            input: Some(Box::new(tree(r, depth + 1))),
        }),
    }
}

/// Byte ranges of the whitespace-separated tokens of `s`.
fn tokens(s: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < s.len() {
        while i < s.len() && s[i].is_ascii_whitespace() {
            i += 1;
        }
        let st = i;
        while i < s.len() && !s[i].is_ascii_whitespace() {
            i += 1;
        }
        if i > st {
            out.push((st, i));
        }
    }
    out
}

const INSERTS: &[&str] = &[
    " ",
    "\n",
    ":",
    "-",
    "+",
    ".",
    "e",
    "0",
    "9",
    "-1",
    "256",
    "nan",
    "inf",
    "0x1p3",
    "1e",
    "(",
    "é",
    "\u{0}",
    "99999999999",
    " 2 0 S 1 1 ",
    "11",
    "12",
    "13",
];

fn mutate(r: &mut Rng, text: &str) -> Vec<u8> {
    let mut b = text.as_bytes().to_vec();
    let rounds = 1 + r.below(3);
    for _ in 0..rounds {
        if b.is_empty() {
            b.extend_from_slice(INSERTS[r.below(INSERTS.len())].as_bytes());
            continue;
        }
        match r.below(7) {
            0 => {
                // Flip a byte to a random one (may produce invalid UTF-8: then lossily
                // repaired below, as a reader of bytes would have to).
                let p = r.below(b.len());
                b[p] = r.below(256) as u8;
            }
            1 => {
                let p = r.below(b.len() + 1);
                b.truncate(p);
            }
            2 => {
                let p = r.below(b.len() + 1);
                let ins = INSERTS[r.below(INSERTS.len())].as_bytes();
                b.splice(p..p, ins.iter().copied());
            }
            3 | 4 => {
                // Swap two tokens.
                let t = tokens(&b);
                if t.len() >= 2 {
                    let (x, y) = (r.below(t.len()), r.below(t.len()));
                    let (x, y) = (x.min(y), x.max(y));
                    if x != y {
                        let (a, bb) = (t[x], t[y]);
                        let ta = b[a.0..a.1].to_vec();
                        let tb = b[bb.0..bb.1].to_vec();
                        b.splice(bb.0..bb.1, ta);
                        b.splice(a.0..a.1, tb);
                    }
                }
            }
            5 => {
                // Delete a token.
                let t = tokens(&b);
                if !t.is_empty() {
                    let (s, e) = t[r.below(t.len())];
                    b.drain(s..e);
                }
            }
            _ => {
                // Duplicate a token.
                let t = tokens(&b);
                if !t.is_empty() {
                    let (s, e) = t[r.below(t.len())];
                    let tok = b[s..e].to_vec();
                    b.splice(e..e, std::iter::once(b' ').chain(tok));
                }
            }
        }
    }
    b
}

/// Checks one mutant; returns whether the reader accepted it.
fn check_mutant(case: usize, bytes: &[u8]) -> bool {
    let text = String::from_utf8_lossy(bytes);
    let result = std::panic::catch_unwind(|| parse_tfn(&text));
    let parsed = match result {
        Ok(p) => p,
        Err(_) => panic!("case {case}: parser panicked on {text:?}"),
    };
    let accepted = parsed.is_ok();
    match parsed {
        Ok(tf) => match write_tfn(&tf) {
            Ok(out) => {
                let again = parse_tfn(&out).unwrap_or_else(|e| {
                    panic!("case {case}: canonical rewrite rejected: {e}\n{out}")
                });
                let out2 = write_tfn(&again).unwrap();
                assert_eq!(
                    out2, out,
                    "case {case}: rewrite not stable for input {text:?}"
                );
            }
            // A mutated presence flag can leave a Mask without a child.
            Err(TfnError::Unwritable { .. }) => {}
            Err(e) => panic!("case {case}: unexpected write error {e}"),
        },
        Err(e) => {
            // Errors render and point inside (or just past) the text.
            let (line, col) = e.location().expect("syntax errors carry a location");
            assert!(line >= 1 && col >= 1);
            assert!(
                line <= text.lines().count() + 1,
                "case {case}: line {line} past the end"
            );
            let _ = e.to_string();
        }
    }
    accepted
}

#[test]
fn generated_trees_round_trip_and_mutants_never_panic() {
    let mut r = Rng(0x005e_ed19_977f_1ee7);
    let trees = 20_000;
    let mutants_per_tree = 5;
    let mut accepted = 0usize;
    let mut rejected = 0usize;
    for case in 0..trees {
        let tf = tree(&mut r, 0);
        let text = write_tfn(&tf).unwrap_or_else(|e| panic!("case {case}: {e}"));
        let back = parse_tfn(&text).unwrap_or_else(|e| panic!("case {case}: {e}\n{text}"));
        assert_eq!(back, tf, "case {case}: round trip\n{text}");
        assert_eq!(back.ndata(), tf.ndata());
        for m in 0..mutants_per_tree {
            let bytes = mutate(&mut r, &text);
            let n = case * mutants_per_tree + m;
            if check_mutant(n, &bytes) {
                accepted += 1;
            } else {
                rejected += 1;
            }
        }
    }
    assert_eq!(accepted + rejected, trees * mutants_per_tree);
    assert!(accepted + rejected >= 100_000);
    // Both outcomes must be well represented, or the mutator is not doing its job.
    assert!(
        accepted > 5_000 && rejected > 20_000,
        "accepted {accepted}, rejected {rejected}"
    );
}

#[test]
fn random_token_soup_never_panics() {
    let mut r = Rng(42);
    const WORDS: &[&str] = &[
        "0", "1", "2", "3", "7", "8", "9", "10", "-1", "4", "1.0", "0.5", "nan", ":", "5:", "0:",
        "255:", "S", "\n", "1e3", "x", "11", "12", "13",
    ];
    for case in 0..20_000 {
        let n = r.below(40);
        let s: Vec<&str> = (0..n).map(|_| WORDS[r.below(WORDS.len())]).collect();
        check_mutant(case, s.join(" ").as_bytes());
    }
}
