//! The `.tfn` reader and writer against the legacy sample files (semantics §1.6), the
//! failure situations of §1.4 (with exact locations) and the looseness the original
//! accepted in well-formed files.

use vfleet::color::Rgba8;
use vfleet::shared_or_skip;
use vfleet::tfun::{
    parse_tfn, parse_tfn_with_warnings, read_tfn, save_tfn, write_tfn, Block, Mask, Table,
    TfnError, TfnWarning, TransferFunction, Weighted,
};

fn legacy(name: &str) -> Option<(String, TransferFunction)> {
    let p = vfleet::shared::shared_file(&format!("legacy/{name}"))?;
    let text = std::fs::read_to_string(&p).unwrap();
    let tf = read_tfn(&p).unwrap_or_else(|e| panic!("{name}: {e}"));
    Some((text, tf))
}

fn children(tf: &TransferFunction) -> &[Weighted] {
    match tf {
        TransferFunction::Sum(c) | TransferFunction::SSum(c) => c,
        other => panic!("not a Sum: {other:?}"),
    }
}

fn table(tf: &TransferFunction) -> &Table {
    match tf {
        TransferFunction::Table(t) | TransferFunction::GradTable(t) => t,
        other => panic!("not a table: {other:?}"),
    }
}

fn weights(tf: &TransferFunction) -> Vec<f32> {
    children(tf).iter().map(|w| w.weight).collect()
}

/// The sample ramp shared by sample.tfn and tmp.tfn (semantics §1.6, and read off the
/// file by eye).
fn check_sample_ramp(t: &Table) {
    assert_eq!(t.dvol, 0);
    assert_eq!(t.entries.len(), 256);
    assert_eq!(t.entries[0], Rgba8::new(0, 0, 0, 0));
    assert_eq!(t.entries[1], Rgba8::new(255, 0, 253, 0));
    for i in 2..=131 {
        let e = t.entries[i];
        assert_eq!((e.r(), e.g(), e.b()), (0, 0, 253), "slot {i}");
        if i <= 73 {
            assert_eq!(e.a(), 0, "slot {i}");
        }
    }
    // Alpha starts rising in GUI-quantised steps at slot 74.
    assert_eq!([74, 75, 76, 77].map(|i| t.entries[i].a()), [2, 2, 5, 7]);
    for i in 145..=185 {
        let e = t.entries[i];
        assert_eq!((e.r(), e.g(), e.b()), (0, 253, 0), "slot {i}");
    }
    for i in 197..=255 {
        assert!(
            t.entries[i].r() >= 253 && t.entries[i].b() == 0,
            "slot {i} red"
        );
    }
    assert!(t.entries[..253].iter().all(|e| e.a() < 255));
    assert_eq!(t.entries[253].a(), 255);
    assert_eq!(t.entries[255], Rgba8::new(255, 0, 0, 255));
    // Alpha never decreases along the ramp.
    assert!(t.entries.windows(2).all(|w| w[0].a() <= w[1].a()));
}

fn check_default_white_table(t: &Table) {
    assert_eq!(t.dvol, 0);
    for (i, e) in t.entries.iter().enumerate() {
        let want = if i < 20 {
            Rgba8::CLEAR
        } else {
            Rgba8::new(255, 255, 255, i as u8)
        };
        assert_eq!(*e, want, "slot {i}");
    }
}

#[test]
fn sample_tfn() {
    let Some((text, tf)) = legacy("sample.tfn") else {
        return;
    };
    assert_eq!(tf.ndata(), 1);
    assert_eq!(weights(&tf), [1.0, 1.0]);
    let c = children(&tf);
    assert!(matches!(c[0].tfun, TransferFunction::Table(_)));
    check_sample_ramp(table(&c[0].tfun));
    assert_eq!(c[1].tfun, TransferFunction::BoundBox);
    assert_eq!(write_tfn(&tf).unwrap(), text, "byte-exact rewrite");
}

#[test]
fn tmp_tfn() {
    let Some((text, tf)) = legacy("tmp.tfn") else {
        return;
    };
    assert!(matches!(tf, TransferFunction::Table(_)));
    assert_eq!(tf.ndata(), 1);
    check_sample_ramp(table(&tf));
    if let Some((_, sample)) = legacy("sample.tfn") {
        assert_eq!(&tf, &children(&sample)[0].tfun, "same table as sample.tfn");
    }
    assert_eq!(write_tfn(&tf).unwrap(), text);
}

#[test]
fn default_tfun_tfn() {
    let Some((text, tf)) = legacy("default_tfun.tfn") else {
        return;
    };
    assert_eq!(tf.ndata(), 1);
    assert_eq!(weights(&tf), [1.0, 1.0]);
    let c = children(&tf);
    let t = table(&c[0].tfun);
    assert!(matches!(c[0].tfun, TransferFunction::Table(_)));
    assert_eq!(t.dvol, 0);
    for (i, e) in t.entries.iter().enumerate() {
        if i < 20 {
            assert_eq!(*e, Rgba8::CLEAR, "slot {i}");
        } else {
            assert_eq!((e.r(), e.g(), e.b()), (255, 255, 255), "slot {i}");
        }
    }
    assert_eq!(t.entries[20].a(), 20);
    assert!(t.entries[250..].iter().all(|e| e.a() == 255));
    assert!(t.entries[..250].iter().all(|e| e.a() < 255));
    assert!(t.entries.windows(2).all(|w| w[0].a() <= w[1].a()));
    assert_eq!(c[1].tfun, TransferFunction::BoundBox);
    assert_eq!(write_tfn(&tf).unwrap(), text);
}

#[test]
fn test_tfn() {
    let Some((text, tf)) = legacy("test.tfn") else {
        return;
    };
    assert_eq!(tf.ndata(), 1);
    assert_eq!(weights(&tf), [1.0, 1.0, 1.0]);
    let c = children(&tf);
    let t = table(&c[0].tfun);
    assert_eq!(t.dvol, 0);
    assert_eq!(t.entries[0], Rgba8::CLEAR);
    // "darker blues": 225 instead of the sample's 253.
    assert_eq!(t.entries[1], Rgba8::new(255, 0, 225, 0));
    assert_eq!(t.entries[2], Rgba8::new(0, 0, 225, 0));
    assert_eq!(c[1].tfun, TransferFunction::BoundBox);
    let f = "0.510638".parse::<f32>().unwrap();
    assert_eq!(
        c[2].tfun,
        TransferFunction::Block(Block {
            min: [0.0; 3],
            max: [f; 3],
            color: Rgba8::new(234, 25, 37, 50),
            inside: true,
        })
    );
    // 0.510638 is the f32 nearest 24/47, what the GUI produced (semantics §10.3).
    assert!((f - 24.0 / 47.0).abs() < 1e-6);
    assert_eq!(write_tfn(&tf).unwrap(), text);
}

/// The hand-written defaults parse as §1.6 says, and rewrite to the canonical form, which
/// re-parses to the same tree.
fn canonical(name: &str, want: TransferFunction, canonical_text: Option<&str>) {
    let Some((text, tf)) = legacy(name) else {
        return;
    };
    assert_eq!(tf, want, "{name}");
    let out = write_tfn(&tf).unwrap();
    assert_ne!(out, text, "{name} is not in canonical form");
    if let Some(c) = canonical_text {
        assert_eq!(out, c, "{name}");
    }
    assert_eq!(
        parse_tfn(&out).unwrap(),
        tf,
        "{name} canonical form re-parses"
    );
}

#[test]
fn default_table_and_grad_tfun() {
    let mut t = Table::new(0);
    for i in 20..256 {
        t.entries[i] = Rgba8::new(255, 255, 255, i as u8);
    }
    canonical(
        "default_table_tfun.tfn",
        TransferFunction::Table(t.clone()),
        None,
    );
    canonical(
        "default_grad_tfun.tfn",
        TransferFunction::GradTable(t),
        None,
    );
    if let Some((text, tf)) = legacy("default_table_tfun.tfn") {
        check_default_white_table(table(&tf));
        assert_eq!(tf.ndata(), 1);
        // The only difference from the canonical form is `0⏎` for `0␠⏎`.
        assert_eq!(write_tfn(&tf).unwrap(), text.replacen("\n0\n", "\n0 \n", 1));
    }
    if let Some((text, tf)) = legacy("default_grad_tfun.tfn") {
        assert!(matches!(tf, TransferFunction::GradTable(_)));
        check_default_white_table(table(&tf));
        assert_eq!(write_tfn(&tf).unwrap(), text.replacen("\n0\n", "\n0 \n", 1));
    }
}

#[test]
fn default_small_tfuns() {
    canonical(
        "default_sum_tfun.tfn",
        TransferFunction::Sum(vec![]),
        Some("2 0 SumTransferFunction\n0 \n\n"),
    );
    canonical(
        "default_ssum_tfun.tfn",
        TransferFunction::SSum(vec![]),
        Some("8 0 SSumTransferFunction\n0 \n\n"),
    );
    canonical(
        "default_bbox_tfun.tfn",
        TransferFunction::BoundBox,
        Some("1 0 BoundBoxTransferFunction\n"),
    );
    canonical(
        "default_block_tfun.tfn",
        TransferFunction::Block(Block { min: [0.0; 3], max: [0.5; 3], color: Rgba8::new(255, 255, 255, 255), inside: true }),
        Some("10 0 BlockTransferFunction\n0.000000 0.000000 0.000000 0.500000 0.500000 0.500000\n255 255 255 255 1\n"),
    );
}

#[test]
fn default_mask_tfun_parses_but_cannot_be_written() {
    let Some((_, tf)) = legacy("default_mask_tfun.tfn") else {
        return;
    };
    assert_eq!(
        tf,
        TransferFunction::Mask(Mask {
            mask_weight: 1.0,
            input_weight: 1.0,
            mask: None,
            input: None
        })
    );
    assert_eq!(tf.ndata(), 0);
    let e = write_tfn(&tf).unwrap_err();
    assert!(matches!(e, TfnError::Unwritable { .. }), "{e}");
    assert!(
        e.to_string()
            .contains("Mask has no mask and input children"),
        "{e}"
    );
}

#[test]
fn every_legacy_file_parses() {
    let dir = shared_or_skip!("legacy");
    let mut n = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let p = entry.unwrap().path();
        if p.extension().is_some_and(|e| e == "tfn") {
            let tf = read_tfn(&p).unwrap_or_else(|e| panic!("{e}"));
            if let Ok(out) = write_tfn(&tf) {
                assert_eq!(parse_tfn(&out).unwrap(), tf, "{}", p.display());
                assert_eq!(write_tfn(&parse_tfn(&out).unwrap()).unwrap(), out);
            }
            n += 1;
        }
    }
    assert!(n >= 11, "found only {n} legacy .tfn files");
}

// ---------------------------------------------------------------------------------------
// Accepted looseness (semantics §1.2–1.4: "accept everything the original accepts").

fn rows(f: impl Fn(usize) -> String) -> String {
    (0..256).map(f).collect::<Vec<_>>().join("\n")
}

#[test]
fn free_whitespace_names_and_row_order() {
    // Reverse order, tabs, no space after the colon, arbitrary names, several rows on one
    // line, name glued to NDATA.
    let body = (0..256)
        .rev()
        .map(|i| format!("{i}:{}\t{} {} {}", i, 0, 0, 255 - i))
        .collect::<Vec<_>>()
        .join("  ");
    let text = format!("\n\n  3\t5Foo\r\n\n7 {body}   trailing garbage that is never read 9 9 9");
    let tf = parse_tfn(&text).unwrap();
    let t = table(&tf);
    assert_eq!(t.dvol, 7, "DVOL kept raw");
    assert_eq!(t.entries[10], Rgba8::new(10, 0, 0, 245));
    assert_eq!(tf.ndata(), 1, "NDATA 5 is not trusted");
    assert!(write_tfn(&tf)
        .unwrap()
        .starts_with("3 1 TableTransferFunction\n7 \n0: 0 0 0 255 \n"));
}

#[test]
fn duplicate_rows_last_wins_and_missing_slots_stay_clear() {
    let text = format!(
        "3 1 T 0 {}",
        rows(|i| if i < 128 {
            format!("5: {i} 1 1 1")
        } else {
            format!("{i}: 9 9 9 9")
        })
    );
    let t = parse_tfn(&text).unwrap();
    let t = table(&t);
    assert_eq!(t.entries[5], Rgba8::new(127, 1, 1, 1));
    assert_eq!(t.entries[0], Rgba8::CLEAR);
    assert_eq!(t.entries[127], Rgba8::CLEAR);
    assert_eq!(t.entries[128], Rgba8::new(9, 9, 9, 9));
}

#[test]
fn component_values_saturate_high_and_wrap_low() {
    let text = format!("7 1 G 0 {}", rows(|i| format!("{i}: 300 -1 -256 +17")));
    let tf = parse_tfn(&text).unwrap();
    assert!(matches!(tf, TransferFunction::GradTable(_)));
    assert_eq!(table(&tf).entries[3], Rgba8::new(255, 255, 0, 17));
    let b = parse_tfn("10 0 B 0 0 0 1 1 1 256 -2 3 4 0").unwrap();
    let TransferFunction::Block(b) = b else {
        panic!()
    };
    assert_eq!(b.color, Rgba8::new(255, 254, 3, 4));
    assert!(!b.inside);
}

#[test]
fn c_float_syntax() {
    let text = "2 0 S 9 1e0 -2.5E-1 .5 5. +0x1.8p1 inf -Infinity NaN 1 \
                1 0 B 1 0 B 1 0 B 1 0 B 1 0 B 1 0 B 1 0 B 1 0 B 1 0 B";
    let w = weights(&parse_tfn(text).unwrap());
    assert_eq!(
        w[..7],
        [1.0, -0.25, 0.5, 5.0, 3.0, f32::INFINITY, f32::NEG_INFINITY]
    );
    assert!(w[7].is_nan());
    assert_eq!(w[8], 1.0);
    let tf = parse_tfn(text).unwrap();
    assert_eq!(
        write_tfn(&tf).unwrap().lines().nth(2).unwrap(),
        "1.000000 -0.250000 0.500000 5.000000 3.000000 inf -inf nan 1.000000 "
    );
    // glibc reads only the letters of "nan(...)"; the payload then fails as a weight.
    fails("2 0 S 2 nan(1) 1 1 0 B 1 0 B", 1, 12, "Sum weight 2 of 2");
    // Integers in real fields are fine; %d stops at a '.', so 1.5 is not an integer.
    assert!(parse_tfn("10 0 B 0 0 0 1 1 1 1 2 3 4 1.5").is_ok());
    assert!(parse_tfn("10 0 B 0 0 0 1 1 1 1 2 3 4.5 1").is_err());
}

#[test]
fn sum_with_no_children_and_mask_with_absent_children() {
    assert_eq!(
        parse_tfn("2 7 SumTransferFunction 0").unwrap(),
        TransferFunction::Sum(vec![])
    );
    let tf =
        parse_tfn(&("9 3 M 0 0.5 1 2.0 3 1 T 0 ".to_string() + &rows(|i| format!("{i}: 1 2 3 4"))))
            .unwrap();
    let TransferFunction::Mask(m) = &tf else {
        panic!()
    };
    assert!(m.mask.is_none());
    assert_eq!((m.mask_weight, m.input_weight), (0.5, 2.0));
    assert_eq!(
        table(m.input.as_ref().unwrap()).entries[9],
        Rgba8::new(1, 2, 3, 4)
    );
    assert_eq!(tf.ndata(), 1);
    // Mask child first, then input.
    let tf = parse_tfn("9 0 M 1 1 1 1 1 0 B 10 0 B 0 0 0 1 1 1 1 2 3 4 1").unwrap();
    let TransferFunction::Mask(m) = &tf else {
        panic!()
    };
    assert_eq!(**m.mask.as_ref().unwrap(), TransferFunction::BoundBox);
    assert!(matches!(
        **m.input.as_ref().unwrap(),
        TransferFunction::Block(_)
    ));
    assert_eq!(
        write_tfn(&tf).unwrap(),
        "9 0 MaskTransferFunction\n1 1.000000 1 1.000000\n1 0 BoundBoxTransferFunction\n\
         10 0 BlockTransferFunction\n0.000000 0.000000 0.000000 1.000000 1.000000 1.000000\n1 2 3 4 1\n"
    );
}

// ---------------------------------------------------------------------------------------
// Failure situations of §1.4, each with its exact location.

#[track_caller]
fn fails(text: &str, line: usize, column: usize, expected_contains: &str) -> TfnError {
    let e = parse_tfn(text).expect_err("must be rejected");
    assert_eq!(e.location(), Some((line, column)), "{e}");
    assert!(e.expected().unwrap().contains(expected_contains), "{e}");
    e
}

/// A Table whose row `n` (0-based) is replaced by `row`; row `n` is on line `n + 3`.
fn table_with_row(n: usize, row: &str) -> String {
    format!(
        "3 1 TableTransferFunction\n0 \n{}\n",
        rows(|i| if i == n {
            row.to_string()
        } else {
            format!("{i}: 0 0 0 0 ")
        })
    )
}

#[test]
fn bad_first_integer() {
    let e = fails("Foo 0 X", 1, 1, "type code");
    assert_eq!(
        e.to_string(),
        "1:1: expected a transfer-function type code, found \"Foo\""
    );
    let e = fails("", 1, 1, "type code");
    assert!(e.to_string().ends_with("found end of file"), "{e}");
    fails("  \n\t\n", 3, 1, "type code");
    fails("+ 1 0 B", 1, 1, "type code");
}

#[test]
fn unknown_types() {
    for t in ["0", "4", "5", "6", "14", "-1", "+99"] {
        let e = fails(
            &format!("\n  {t} 0 SomethingTransferFunction\n"),
            2,
            3,
            "loadable transfer-function type code",
        );
        assert!(
            e.to_string()
                .contains(&format!("found \"{}\"", t.trim_start_matches('+'))),
            "{e}"
        );
    }
    fails("99999999999 0 X", 1, 1, "32-bit integer");
}

#[test]
fn missing_ndata_or_name() {
    fails("1 BoundBoxTransferFunction", 1, 3, "NDATA");
    fails("1", 1, 2, "NDATA");
    fails("1 0\n", 2, 1, "type name");
}

#[test]
fn bad_table_rows() {
    let e = parse_tfn(&table_with_row(9, "    9 : 0 0 0 0")).unwrap_err();
    assert_eq!(
        e.to_string(),
        "12:5: expected ':' after table index, found \"9 :\""
    );
    fails(
        &table_with_row(0, "0 0 0 0 0"),
        3,
        1,
        "':' after table index",
    );
    fails(
        &table_with_row(200, "200: 1 2 x 4"),
        203,
        10,
        "blue value of Table row 200",
    );
    fails(
        &table_with_row(255, "255: 1 2 3"),
        259,
        1,
        "alpha value of Table row 255",
    );
    fails(
        &table_with_row(17, ":5 1 2 3 4"),
        20,
        1,
        // The row after the one labelled 16 (the 18th): named by the file's labels.
        "the Table row after the one labelled 16 (of 256)",
    );
    // Only 255 rows.
    let short = format!(
        "7 1 GradTableTransferFunction\n0 \n{}\n",
        (0..255)
            .map(|i| format!("{i}: 0 0 0 0 \n"))
            .collect::<String>()
    );
    let e = fails(
        &short,
        259,
        1,
        "the GradTable row after the one labelled 254 (of 256)",
    );
    assert!(e.to_string().ends_with("found end of file"));
    let e = fails("3 1 T\n0\n7", 3, 1, "':' after table index");
    assert!(
        e.to_string().ends_with("found \"7\" then end of file"),
        "{e}"
    );
}

#[test]
fn table_index_out_of_range() {
    let e = fails(&table_with_row(4, "256: 0 0 0 0"), 7, 1, "index 0..=255");
    assert!(e.to_string().ends_with("found \"256\""), "{e}");
    fails(&table_with_row(4, "  -1: 0 0 0 0"), 7, 3, "index 0..=255");
}

#[test]
fn missing_dvol() {
    fails(
        "3 1 TableTransferFunction\n",
        2,
        1,
        "data-volume index DVOL",
    );
    fails(
        "7 1 GradTableTransferFunction\n0: 0 0 0 0",
        2,
        2,
        "the first GradTable row (of 256, labelled 0..=255)",
    );
    fails("3 1 TableTransferFunction x", 1, 27, "DVOL");
}

#[test]
fn unreadable_weights_and_negative_count() {
    fails(
        "2 1 SumTransferFunction\n2 \n1.000000 abc\n",
        3,
        10,
        "Sum weight 2 of 2",
    );
    fails(
        "8 1 SSumTransferFunction\n2 \n1.0 1e+\n",
        3,
        5,
        "SSum weight 2 of 2",
    );
    fails(
        "2 1 SumTransferFunction\n2 \n1.0 infin\n",
        3,
        5,
        "Sum weight 2 of 2",
    );
    // "nan" is a whole weight for glibc; the "(x" left behind then fails as the first child.
    fails(
        "2 1 SumTransferFunction\n2 \n1.0 nan(x\n",
        3,
        8,
        "type code",
    );
    fails(
        "2 1 SumTransferFunction\n2 \n1.0",
        3,
        4,
        "Sum weight 2 of 2",
    );
    let e = fails("2 0 Sum -1", 1, 9, "non-negative Sum child count");
    assert!(e.to_string().ends_with("found \"-1\""));
    fails("8 0 SSum\n-3 1 1 1", 2, 1, "non-negative SSum child count");
    fails("2 0 Sum\n", 2, 1, "Sum child count");
}

#[test]
fn failing_child_rejects_the_file() {
    fails(
        "2 1 Sum\n2\n1 1\n1 0 BoundBox\n4 0 Method\n",
        5,
        1,
        "loadable",
    );
    fails("2 1 Sum\n2\n1 1\n1 0 BoundBox\n", 5, 1, "type code");
    fails(
        &format!("2 1 S 1 1.0 {}", table_with_row(3, "3 : 0 0 0 0")),
        6,
        1,
        "':'",
    );
    fails("9 0 M 1 1 1 1 1 0 B 6 0 C", 1, 21, "loadable");
    fails("9 0 M 1 1 1 1 1 0 B", 1, 20, "type code");
}

#[test]
fn too_few_block_numbers() {
    // Five reals: the first colour value is taken as the sixth real, so INSIDE is missing.
    fails(
        "10 0 BlockTransferFunction\n0.0 0.0 0.0 0.5 0.5\n255 255 255 255 1",
        3,
        18,
        "Block INSIDE flag",
    );
    fails(
        "10 0 BlockTransferFunction\n0.0 0.0 0.0 0.5 0.5 0.5\n255 255 255 255\n",
        4,
        1,
        "Block INSIDE flag",
    );
    fails("10 0 BlockTransferFunction\n0.0 0.0 x", 2, 9, "FZMIN");
}

#[test]
fn mask_header_unreadable() {
    fails(
        "9 0 MaskTransferFunction\n1 x 0 1.0",
        2,
        3,
        "Mask weight MASKW",
    );
    fails("9 0 MaskTransferFunction\n0 1.0 0", 2, 8, "INPUTW");
    fails("9 0 MaskTransferFunction\nyes", 2, 1, "MASKP");
}

#[test]
fn truncated_sample_file_is_rejected_everywhere() {
    let Some((text, _)) = legacy("sample.tfn") else {
        return;
    };
    // Every prefix that ends before the final name token is rejected (one that ends inside
    // it is a complete file with a shorter name). Stride 3 keeps the test fast.
    let last = text.rfind("BoundBoxTransferFunction").unwrap();
    for cut in (0..=last).step_by(3).chain([last]) {
        let e = parse_tfn(&text[..cut]);
        let Err(e) = e else {
            panic!("prefix of {cut} bytes accepted")
        };
        assert!(e.location().is_some());
    }
}

#[test]
fn nesting_is_limited() {
    let deep = "2 0 S 1 1 ".repeat(100) + "1 0 B";
    fails(&deep, 1, 1 + 10 * 64, "at most 64 levels");
    let ok = "2 0 S 1 1 ".repeat(63) + "1 0 B";
    assert!(parse_tfn(&ok).is_ok());
}

// ---------------------------------------------------------------------------------------
// Files: names in errors, I/O errors, non-UTF-8, atomic save.

#[test]
fn file_errors_name_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("bad.tfn");
    std::fs::write(&p, table_with_row(9, "    9 : 0 0 0 0")).unwrap();
    let e = read_tfn(&p).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "{}:12:5: expected ':' after table index, found \"9 :\"",
            p.display()
        )
    );

    let p2 = dir.path().join("latin1.tfn");
    std::fs::write(&p2, b"1 0 Bound\n  Box\xe9\n").unwrap();
    let e = read_tfn(&p2).unwrap_err();
    assert_eq!(e.location(), Some((2, 6)));
    assert!(
        e.to_string()
            .starts_with(&format!("{}:2:6: expected UTF-8 text", p2.display())),
        "{e}"
    );

    let missing = dir.path().join("missing.tfn");
    let e = read_tfn(&missing).unwrap_err();
    assert!(matches!(e, TfnError::Io { .. }));
    assert!(e.to_string().contains("missing.tfn"), "{e}");
}

#[test]
fn columns_count_characters() {
    // "é" is two bytes but one column.
    fails("2 0 Sumé 1 x", 1, 12, "Sum weight 1 of 1");
}

#[test]
fn save_is_atomic_and_refuses_incomplete_masks() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("out.tfn");
    let tf = TransferFunction::Sum(vec![Weighted {
        weight: 0.5,
        tfun: TransferFunction::BoundBox,
    }]);
    save_tfn(&p, &tf).unwrap();
    assert_eq!(
        std::fs::read_to_string(&p).unwrap(),
        "2 0 SumTransferFunction\n1 \n0.500000 \n1 0 BoundBoxTransferFunction\n"
    );
    assert_eq!(read_tfn(&p).unwrap(), tf);

    let bad = TransferFunction::Sum(vec![Weighted {
        weight: 1.0,
        tfun: TransferFunction::Mask(Mask {
            mask_weight: 1.0,
            input_weight: 1.0,
            mask: Some(Box::new(TransferFunction::BoundBox)),
            input: None,
        }),
    }]);
    let e = save_tfn(&p, &bad).unwrap_err();
    assert_eq!(
        e.to_string(),
        "cannot write transfer function: top-level Sum > child 1 (Mask): the Mask has no input child; \
         a .tfn file cannot express that (the original wrote a truncated file, quirk C-14)"
    );
    // The earlier file is untouched and no temporary file is left behind.
    assert_eq!(read_tfn(&p).unwrap(), tf);
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 1, "{names:?}");

    let e = save_tfn(&dir.path().join("no/such/dir/x.tfn"), &tf).unwrap_err();
    assert!(matches!(e, TfnError::Io { .. }), "{e}");
}

#[test]
fn wrong_ndata_is_recomputed_with_a_warning() {
    let text = "2 5 Sum 2 1 1\n  3 0 T 0 ".to_string()
        + &rows(|i| format!("{i}: 0 0 0 0"))
        + "\n1 0 BoundBox";
    let (tf, w) = parse_tfn_with_warnings(&text).unwrap();
    assert_eq!(tf.ndata(), 1);
    assert_eq!(
        w,
        vec![
            TfnWarning {
                line: 2,
                column: 5,
                message: "NDATA says 0 but this Table consumes 1 data volume; using 1".into()
            },
            TfnWarning {
                line: 1,
                column: 3,
                message: "NDATA says 5 but this Sum consumes 1 data volume; using 1".into()
            },
        ]
    );
    assert_eq!(
        w[1].to_string(),
        "1:3: warning: NDATA says 5 but this Sum consumes 1 data volume; using 1"
    );
    assert!(write_tfn(&tf)
        .unwrap()
        .starts_with("2 1 SumTransferFunction\n"));
    // The legacy files are all consistent.
    for name in [
        "sample.tfn",
        "test.tfn",
        "default_tfun.tfn",
        "default_mask_tfun.tfn",
    ] {
        let Some(p) = vfleet::shared::shared_file(&format!("legacy/{name}")) else {
            return;
        };
        let (_, w) = vfleet::tfun::read_tfn_with_warnings(&p).unwrap();
        assert!(w.is_empty(), "{name}: {w:?}");
    }
}

#[test]
fn crlf_and_tab_separated_files_parse_the_same() {
    let Some((text, tf)) = legacy("sample.tfn") else {
        return;
    };
    assert_eq!(parse_tfn(&text.replace('\n', "\r\n")).unwrap(), tf);
    assert_eq!(
        parse_tfn(&text.replace(' ', "\t").replace('\n', " ")).unwrap(),
        tf
    );
    // A table row may put the colon's values on the next line.
    assert_eq!(parse_tfn(&text.replace(": ", ":\n")).unwrap(), tf);
}

/// Errors name a table row by the file's own labels (`IDX:`), not by a count of rows: the
/// row after a skipped label, or after rows out of order, is named by the label before it.
#[test]
fn row_errors_follow_the_files_labels() {
    // Labels 0..=9, then 11 (10 skipped), then a row whose label is unreadable: the 12th
    // row, after the one labelled 11 (a count would say row 12, or row 11 from 0).
    let text = format!(
        "3 1 TableTransferFunction\n0\n{}11: 0 0 0 0\nx: 0 0 0 0\n",
        (0..10)
            .map(|i| format!("{i}: 0 0 0 0\n"))
            .collect::<String>()
    );
    fails(
        &text,
        14,
        1,
        "the Table row after the one labelled 11 (of 256)",
    );
    // Out of order: 5 then 3; the row after the one labelled 3 has an index of 300.
    let e = fails(
        "3 1 TableTransferFunction\n0\n5: 0 0 0 0\n3: 1 1 1 1\n300: 0 0 0 0\n",
        5,
        1,
        "the Table row after the one labelled 3 (of 256): an index 0..=255",
    );
    assert!(e.to_string().ends_with("found \"300\""), "{e}");
    // A bad value inside a row names that row's label.
    fails(
        "3 1 TableTransferFunction\n0\n0: 0 0 0 0\n7: 1 1 x 1\n",
        4,
        8,
        "the blue value of Table row 7",
    );
}
