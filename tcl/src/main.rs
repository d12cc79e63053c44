//! The `vfleet` binary: runs a Tcl script or an interactive session.

fn main() {
    eprintln!("vfleet: the Tcl host is not built yet");
    std::process::exit(2);
}
