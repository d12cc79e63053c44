//! I/O and OS commands: `puts open close gets read eof flush fconfigure tell seek file glob
//! pwd cd pid exec`.

mod chan_config;
mod channels;
mod encoding;
mod files;
mod paths;
mod process;
#[cfg(test)]
mod tests;

pub use chan_config::{cmd_fconfigure, cmd_seek, cmd_tell};
pub use channels::{
    cmd_close, cmd_eof, cmd_flush, cmd_gets, cmd_open, cmd_puts, cmd_read, flush_all,
};
pub use encoding::{decode_in, decode_system, posix_msg, read_script_file};
pub use files::{clock_format, cmd_cd, cmd_file, cmd_glob, cmd_pwd};
pub use paths::{expand_tilde, home_path, join_paths, split_path};
pub use process::{cmd_exec, cmd_pid};
