//! Decoding script and file bytes as tclsh 8.6 does, and Tcl's POSIX-style I/O error
//! messages.

use std::path::Path;

/// Decodes a script's bytes as tclsh 8.6 does in a UTF-8 system encoding: valid UTF-8 as
/// such, and each byte that is not part of a valid sequence as the Latin-1 character of
/// that byte. A legacy Latin-1 file (`360°` written as the byte `0xB0`) so reads as
/// Latin-1, and a UTF-8 file as UTF-8.
pub fn decode_system(bytes: &[u8]) -> String {
    let mut out = String::with_capacity(bytes.len());
    let mut rest = bytes;
    loop {
        match std::str::from_utf8(rest) {
            Ok(s) => {
                out.push_str(s);
                return out;
            }
            Err(e) => {
                let (good, bad) = rest.split_at(e.valid_up_to());
                // The bytes before `valid_up_to` are valid UTF-8.
                out.push_str(std::str::from_utf8(good).unwrap_or_default());
                // The offending bytes (all that is left, for a sequence cut short at the
                // end), one Latin-1 character each.
                let n = e.error_len().unwrap_or(bad.len());
                out.extend(bad[..n].iter().map(|&b| char::from(b)));
                rest = &bad[n..];
            }
        }
    }
}

/// Decodes `bytes` in the Tcl encoding `name` (`utf-8`, as [`decode_system`], or
/// `iso8859-1`); `None` for another name.
pub fn decode_in(name: &str, bytes: &[u8]) -> Option<String> {
    match name {
        "utf-8" => Some(decode_system(bytes)),
        "iso8859-1" => Some(bytes.iter().map(|&b| char::from(b)).collect()),
        _ => None,
    }
}

/// Reads a script file as tclsh does ([`decode_system`]): a file that is not valid UTF-8
/// is read, not refused.
pub fn read_script_file(path: impl AsRef<Path>) -> std::io::Result<String> {
    Ok(decode_system(&std::fs::read(path)?))
}

/// The POSIX-style message Tcl uses for an I/O error.
pub fn posix_msg(e: &std::io::Error) -> String {
    match e.kind() {
        std::io::ErrorKind::NotFound => "no such file or directory".into(),
        std::io::ErrorKind::PermissionDenied => "permission denied".into(),
        std::io::ErrorKind::AlreadyExists => "file already exists".into(),
        _ => {
            let s = e.to_string();
            let s = s.split(" (os error").next().unwrap_or("").to_string();
            s.to_lowercase()
        }
    }
}
