//! Links the reference HDF4 C library (Debian's `libhdf4-alt-dev`, or `libhdf4-dev`).
//!
//! The "alt" build renames the netCDF symbols so that it can live beside libnetcdf; the
//! SD (`SDstart`, ...) and DFSD (`DFSDadddata`, ...) entry points we call are the same.

fn main() {
    println!("cargo:rerun-if-env-changed=VFLEET_HDF4_LIB_DIR");
    let dirs = [
        "/usr/lib",
        "/usr/lib/x86_64-linux-gnu",
        "/usr/lib/aarch64-linux-gnu",
        "/usr/local/lib",
    ];
    let mut search: Vec<String> = Vec::new();
    if let Ok(d) = std::env::var("VFLEET_HDF4_LIB_DIR") {
        search.push(d);
    }
    search.extend(dirs.iter().map(|s| s.to_string()));
    let mut found = None;
    'outer: for d in &search {
        for (mf, df) in [("mfhdfalt", "dfalt"), ("mfhdf", "df")] {
            if std::path::Path::new(&format!("{d}/lib{mf}.so")).exists() {
                found = Some((d.clone(), mf, df));
                break 'outer;
            }
        }
    }
    match found {
        Some((dir, mf, df)) => {
            println!("cargo:rustc-link-search=native={dir}");
            println!("cargo:rustc-link-lib=dylib={mf}");
            println!("cargo:rustc-link-lib=dylib={df}");
        }
        None => {
            println!(
                "cargo:warning=libhdf4 not found (install libhdf4-alt-dev); linking -lmfhdfalt -ldfalt anyway"
            );
            println!("cargo:rustc-link-lib=dylib=mfhdfalt");
            println!("cargo:rustc-link-lib=dylib=dfalt");
        }
    }
}
