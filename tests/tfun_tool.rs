//! End-to-end runs of the `tfntool` binary.

use std::process::Command;

fn tool(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_tfntool"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

#[test]
fn check_tree_and_fmt_on_the_legacy_files() {
    let Some(sample) = vfleet::shared::shared_file("legacy/sample.tfn") else {
        return;
    };
    let s = sample.to_str().unwrap();
    let (rc, out, _) = tool(&["check", s]);
    assert_eq!(rc, 0);
    assert_eq!(out, format!("{s}: ok (Sum of 2, ndata 1)\n"));

    let (rc, out, _) = tool(&["fmt", s]);
    assert_eq!(rc, 0);
    assert_eq!(
        out.as_bytes(),
        std::fs::read(&sample).unwrap(),
        "fmt reproduces sample.tfn byte for byte"
    );

    let (rc, out, _) = tool(&["tree", s]);
    assert_eq!(rc, 0);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "Sum (type 2, ndata 1): 2 children");
    assert!(
        lines[1].starts_with(
            "  [1] weight 1.000000 Table (type 3, ndata 1): dvol 0, alpha > 0 in slots 74..=255"
        ),
        "{out}"
    );
    assert_eq!(lines[2], "  [2] weight 1.000000 BoundBox (type 1, ndata 0)");

    if let Some(test) = vfleet::shared::shared_file("legacy/test.tfn") {
        let (rc, out, _) = tool(&["tree", test.to_str().unwrap()]);
        assert_eq!(rc, 0);
        assert!(out.contains(
            "  [3] weight 1.000000 Block (type 10, ndata 0): box (0.000000, 0.000000, 0.000000) - \
             (0.510638, 0.510638, 0.510638), colour (234,25,37,50), inside"
        ), "{out}");
    }
    if let Some(mask) = vfleet::shared::shared_file("legacy/default_mask_tfun.tfn") {
        let m = mask.to_str().unwrap();
        let (rc, out, _) = tool(&["check", m]);
        assert_eq!(rc, 0);
        assert!(
            out.contains("ok (Mask lacking mask and input children, ndata 0)"),
            "{out}"
        );
        let (rc, out, err) = tool(&["fmt", m]);
        assert_eq!(rc, 1);
        assert!(out.is_empty());
        assert!(
            err.contains("cannot write transfer function") && err.contains("C-14"),
            "{err}"
        );
    }
}

#[test]
fn errors_and_usage() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.tfn");
    std::fs::write(&bad, "2 1 SumTransferFunction\n2 \n1.0 x\n").unwrap();
    let b = bad.to_str().unwrap();
    let good = dir.path().join("good.tfn");
    std::fs::write(&good, "1 0 BoundBoxTransferFunction").unwrap();
    let g = good.to_str().unwrap();

    let (rc, out, err) = tool(&["check", g, b]);
    assert_eq!(rc, 1);
    assert_eq!(out, format!("{g}: ok (BoundBox, ndata 0)\n"));
    assert_eq!(
        err,
        format!("{b}:3:5: expected Sum weight 2 of 2 (a real number), found \"x\"\n")
    );

    let odd = dir.path().join("odd.tfn");
    std::fs::write(&odd, "1 3 BoundBoxTransferFunction").unwrap();
    let o = odd.to_str().unwrap();
    let (rc, out, err) = tool(&["check", o]);
    assert_eq!(rc, 0);
    assert_eq!(out, format!("{o}: ok (BoundBox, ndata 0)\n"));
    assert_eq!(
        err,
        format!(
            "{o}:1:3: warning: NDATA says 3 but this BoundBox consumes 0 data volumes; using 0\n"
        )
    );

    let (rc, _, err) = tool(&["fmt", b]);
    assert_eq!(rc, 1);
    assert!(err.starts_with(&format!("tfntool: {b}:3:5:")), "{err}");
    let (rc, out, _) = tool(&["fmt", g]);
    assert_eq!((rc, out.as_str()), (0, "1 0 BoundBoxTransferFunction\n"));

    let (rc, _, err) = tool(&["tree", dir.path().join("nope.tfn").to_str().unwrap()]);
    assert_eq!(rc, 1);
    assert!(err.contains("nope.tfn"), "{err}");

    let (rc, _, err) = tool(&[]);
    assert_eq!(rc, 2);
    assert!(err.contains("Usage"), "{err}");
    let (rc, _, err) = tool(&["frobnicate", g]);
    assert_eq!(rc, 2);
    assert!(err.contains("unrecognized subcommand"), "{err}");
    let (rc, _, _) = tool(&["check"]);
    assert_eq!(rc, 2);
}

/// A table of 256 rows `i: 0 0 0 0`, with `row` giving the text of chosen rows.
fn table_rows(row: impl Fn(usize) -> Option<String>) -> String {
    (0..256)
        .map(|i| row(i).unwrap_or_else(|| format!("{i}: 0 0 0 0")))
        .collect::<Vec<_>>()
        .join("\n")
}

/// `check` is strict: every colour value outside 0..=255 and every type name that is not
/// its type code's is reported as FILE:LINE:COL, the file fails (no "ok"), and every
/// problem of a file is listed, not only the first; `fmt` still writes what VFleet reads
/// (300 as 255) but says so on stderr.
#[test]
fn check_rejects_out_of_range_values_and_misspelled_type_names() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    // (file text, the problems expected on stderr, after "FILE:")
    let table = |rows: &str| format!("3 1 TableTransferFunction\n0\n{rows}\n");
    let corpus: Vec<(String, Vec<String>)> = vec![
        (
            // Row 5 (line 8): "5: 10 300 0 0", the 300 at column 7.
            table(&table_rows(|i| (i == 5).then(|| "5: 10 300 0 0".into()))),
            vec![
                "8:7: the green value of Table row 5 is 300, outside 0..=255 (read as 255)".into(),
            ],
        ),
        (
            "3 1 TableTransferFuntion\n0\n".to_string() + &table_rows(|_| None),
            vec![
                "1:5: type code 3 is TableTransferFunction, but the type name is \
                 \"TableTransferFuntion\" (read as TableTransferFunction)"
                    .into(),
            ],
        ),
        (
            // A Sum whose Table child has a negative alpha in row 255 and whose Block has a
            // red of 256; the child names are misspelled too.
            "2 1 SumTransferFunction\n3\n1.0 1.0 1.0\n".to_string()
                + "3 1 Table\n0\n"
                + &table_rows(|i| (i == 255).then(|| "255: 0 0 0 -1".into()))
                + "\n10 0 BlockTransferFunction\n0 0 0 1 1 1\n256 0 0 0 1\n"
                + "1 0 BoundBoxTransferFunction\n",
            vec![
                "4:5: type code 3 is TableTransferFunction, but the type name is \"Table\" \
                 (read as TableTransferFunction)"
                    .into(),
                "261:12: the alpha value of Table row 255 is -1, outside 0..=255 (read as 255)"
                    .into(),
                "264:1: the Block red value is 256, outside 0..=255 (read as 255)".into(),
            ],
        ),
    ];
    for (n, (text, want)) in corpus.iter().enumerate() {
        let f = write(&format!("bad{n}.tfn"), text);
        let (rc, out, err) = tool(&["check", &f]);
        assert_eq!(rc, 1, "{f}: {out}{err}");
        assert!(out.is_empty(), "{f}: {out}");
        let want: String = want.iter().map(|w| format!("{f}:{w}\n")).collect();
        assert_eq!(err, want, "{f}");
    }
    // fmt writes what VFleet loads, and warns.
    let f = dir.path().join("bad0.tfn");
    let (rc, out, err) = tool(&["fmt", f.to_str().unwrap()]);
    assert_eq!(rc, 0);
    assert!(out.contains("\n5: 10 255 0 0 \n"), "{out}");
    assert!(
        err.contains(":8:7: warning: the green value of Table row 5 is 300"),
        "{err}"
    );
}

/// `check` rejects every negative weight (a Sum's or SSum's child weights, a Mask's two
/// weights) as FILE:LINE:COL, with every other problem of the file; VFleet still reads
/// such a file as the original did.
#[test]
fn check_rejects_negative_weights() {
    let dir = tempfile::tempdir().unwrap();
    let text = "2 0 SumTransferFunction\n\
                2\n\
                1.0 -0.5\n\
                1 0 BoundBoxTransferFunction\n\
                8 0 SSumTransferFunction\n\
                1\n  -2e0\n\
                9 0 MaskTransferFunction\n\
                0 -1.0 0 0.25\n";
    let f = dir.path().join("neg.tfn");
    std::fs::write(&f, text).unwrap();
    let f = f.to_str().unwrap();
    let (rc, out, err) = tool(&["check", f]);
    assert_eq!(rc, 1, "{out}{err}");
    assert!(out.is_empty(), "{out}");
    assert_eq!(
        err,
        format!(
            "{f}:3:5: Sum weight 2 of 2 is -0.5, a negative weight (read as it is)\n\
             {f}:7:3: SSum weight 1 of 1 is -2e0, a negative weight (read as it is)\n\
             {f}:9:3: the Mask weight MASKW is -1.0, a negative weight (read as it is)\n"
        )
    );
    // Positive and zero weights pass.
    let ok = dir.path().join("ok.tfn");
    std::fs::write(
        &ok,
        "2 0 SumTransferFunction\n1\n0.0\n1 0 BoundBoxTransferFunction\n",
    )
    .unwrap();
    let (rc, out, err) = tool(&["check", ok.to_str().unwrap()]);
    assert_eq!(rc, 0, "{out}{err}");
    // The reader keeps the weights as written.
    let tf = vfleet::tfun::read_tfn(std::path::Path::new(f)).unwrap();
    let vfleet::tfun::TransferFunction::Sum(children) = tf else {
        panic!("a Sum")
    };
    assert_eq!(children[1].weight, -0.5);
}

/// The extension kinds: `check` knows them (and `--original` rejects them naming the
/// kind), `tree` outlines them, `fmt` reproduces their canonical text byte for byte.
#[test]
fn the_extension_kinds() {
    use vfleet::tfun::{write_tfn, RgbDirect, TransferFunction, VectorTable};
    let mut curl = VectorTable::new([0, 1, 2]);
    curl.range = [0.0, 6.5];
    curl.entries[200] = vfleet::color::Rgba8::new(255, 0, 0, 90);
    let mut rgb = RgbDirect::new([3, 4, 5]);
    rgb.alpha_dvol = Some(6);
    let tf = TransferFunction::sum_of([
        TransferFunction::CurlMagnitude(curl),
        TransferFunction::VectorMagnitude(VectorTable::new([0, 1, 2])),
        TransferFunction::RgbDirect(rgb),
    ]);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("vec.tfn");
    let text = write_tfn(&tf).unwrap();
    std::fs::write(&path, &text).unwrap();
    let p = path.to_str().unwrap();

    let (rc, out, err) = tool(&["check", p]);
    assert_eq!((rc, err.as_str()), (0, ""));
    assert_eq!(out, format!("{p}: ok (Sum of 3, ndata 10)\n"));

    let (rc, out, err) = tool(&["check", "--original", p]);
    assert_eq!(rc, 1);
    assert_eq!(out, "");
    assert!(
        err.contains(&format!(
            "{p}:4:1: expected a transfer-function type code the original VFleet reads"
        )) && err.contains("type code 12 is CurlMagnitude, an extension of this VFleet"),
        "{err}"
    );

    let (rc, out, _) = tool(&["fmt", p]);
    assert_eq!(rc, 0);
    assert_eq!(out, text, "fmt reproduces the file byte for byte");

    let (rc, out, _) = tool(&["tree", p]);
    assert_eq!(rc, 0);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "Sum (type 2, ndata 10): 3 children");
    assert!(
        lines[1].starts_with(
            "  [1] weight 1.000000 CurlMagnitude (type 12, ndata 3): dvols (0, 1, 2), range \
             0.000000 to 6.500000, alpha > 0 in slots 200..=200 (1 slots), max alpha 90"
        ),
        "{out}"
    );
    assert!(
        lines[2].starts_with(
            "  [2] weight 1.000000 VectorMagnitude (type 11, ndata 3): dvols (0, 1, 2), range automatic"
        ),
        "{out}"
    );
    assert_eq!(
        lines[3],
        "  [3] weight 1.000000 RgbDirect (type 13, ndata 4): colour dvols (3, 4, 5), opacity \
         indexed by dvol 6, alpha > 0 in slots 1..=255 (255 slots), max alpha 255"
    );
}
