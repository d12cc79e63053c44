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
    std::fs::write(&good, "1 0 BoundBox").unwrap();
    let g = good.to_str().unwrap();

    let (rc, out, err) = tool(&["check", g, b]);
    assert_eq!(rc, 1);
    assert_eq!(out, format!("{g}: ok (BoundBox, ndata 0)\n"));
    assert_eq!(
        err,
        format!("{b}:3:5: expected Sum weight 2 of 2 (a real number), found \"x\"\n")
    );

    let odd = dir.path().join("odd.tfn");
    std::fs::write(&odd, "1 3 BoundBox").unwrap();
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
