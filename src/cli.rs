//! `--help` and `--version` in clap's conventions for the programs that read their command
//! lines by hand, as the originals did (the converters `bytestohdf`, `shortstohdf`,
//! `floatstohdf`, `hdftobytes`, and `vfleet-tclsh`): their own command lines keep working
//! unchanged, and a first word `-h`/`--help` or `-V`/`--version` is answered from a
//! [`clap::Command`] that describes the program.

/// Prints the help (`-h`, `--help`) or the version (`-V`, `--version`) of
/// `cmd` when the first word of `args` (the arguments after the program name) asks for it,
/// and returns true; the caller then exits with status 0. Any other command line gives
/// false and is the program's to read.
pub fn help_or_version(mut cmd: clap::Command, args: &[String]) -> bool {
    let shown = match args.first().map(String::as_str) {
        Some("-h" | "--help") => cmd.print_help(),
        Some("-V" | "--version") => {
            print!("{}", cmd.render_version());
            Ok(())
        }
        _ => return false,
    };
    let _ = shown;
    true
}

/// A positional argument described for the help only.
pub fn operand(name: &'static str, help: &'static str) -> clap::Arg {
    clap::Arg::new(name).value_name(name).help(help)
}

/// An option `-L VALUE` described for the help only (the programs also take the value
/// glued to the letter, `-LVALUE`, as getopt does).
pub fn option(letter: char, value: &'static str, help: &'static str) -> clap::Arg {
    clap::Arg::new(value)
        .short(letter)
        .value_name(value)
        .help(help)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_a_first_help_or_version_word_is_answered() {
        let cmd = || clap::Command::new("t").version("1.0");
        let a = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        assert!(!help_or_version(cmd(), &a(&[])));
        assert!(!help_or_version(cmd(), &a(&["-lx", "--help"])));
        assert!(!help_or_version(cmd(), &a(&["4", "5", "6"])));
        assert!(help_or_version(cmd(), &a(&["--version"])));
        assert!(help_or_version(cmd(), &a(&["-V"])));
    }
}
