//! Unit tests of decoding, paths and `clock_format`.

use super::paths::{dirname, extension, rootname};
use super::*;

#[test]
fn scripts_decode_as_utf8_with_latin1_for_bad_bytes() {
    assert_eq!(decode_system("360° é".as_bytes()), "360° é");
    assert_eq!(decode_system(b"# 360\xb0\nputs ok\n"), "# 360°\nputs ok\n");
    // Mixed: valid UTF-8 kept, a stray byte as Latin-1, a cut sequence at the end too.
    assert_eq!(decode_system(b"\xc3\xa9 \xe9 \xc3"), "\u{e9} \u{e9} \u{c3}");
    assert_eq!(
        decode_in("iso8859-1", "é".as_bytes()).unwrap(),
        "\u{c3}\u{a9}"
    );
    assert_eq!(decode_in("utf-8", "é".as_bytes()).unwrap(), "é");
    assert_eq!(decode_in("koi8-r", b"x"), None);
}

#[test]
fn paths_and_clock() {
    // Verified with tclsh 8.6.13.
    assert_eq!(join_paths(&["a", "/b", "c"]), "/b/c");
    assert_eq!(dirname("vol.hdf"), ".");
    assert_eq!(rootname("archive.tar.gz"), "archive.tar");
    assert_eq!(extension("noext"), "");
    assert_eq!(
        clock_format(1_700_000_000, "%Y/%m/%d %H:%M"),
        "2023/11/14 22:13"
    );
}
