//! Namespaces: `namespace`, `variable`, and the resolution of qualified command and
//! variable names.
//!
//! molt has no namespaces, so they are emulated on top of its flat command table and
//! variable scopes:
//!
//! * **Names.** The command `::a::b::cmd` is the molt command `a::b::cmd` (a global command
//!   `::cmd` is just `cmd`); every procedure and builtin is also registered under its
//!   `::`-qualified name so that `::a::b::cmd` and `::set` can be called. The variable `::a::x` is the molt global
//!   variable `a::x`. molt's parser does not read `$a::x`, so script text is rewritten to
//!   `[::set a::x]` ([`crate::rewrite_globals`]), and `set`, `info exists`, `expr` etc. resolve
//!   qualified names (relative ones first in the current namespace, as Tcl does).
//! * **Current namespace.** A stack of namespaces, pushed by `namespace eval`, the call of
//!   a procedure defined in a namespace, `namespace inscope` and `uplevel` (to the
//!   namespace of the target level).
//! * **Command resolution.** When the current namespace changes to `::ns`, every command of
//!   `::ns` and of its children is *activated*: also registered under its name relative to
//!   `::ns` (`cmd`, `child::cmd`), shadowing (temporarily renaming) a global command of the
//!   same name; the commands of the namespaces in `namespace path` follow. Leaving the
//!   namespace removes those aliases and restores what they shadowed. So an unqualified
//!   name resolves first in the current namespace, then in the global one.
//! * **Variables.** A procedure's `variable x` (and `namespace upvar`) links the local `x`
//!   to `ns::x` with the emulated `upvar` aliases of differing names (copied in, written
//!   back at the frame's end, around calls and `::name` accesses). The body of a
//!   `namespace eval` runs in a frame of its own (one level up, as in Tcl) in which every
//!   global variable is visible and every variable of the namespace shadows the global of
//!   the same name; a variable that it creates which is neither becomes a namespace
//!   variable (Tcl 8.6's rules) — before the next procedure call or qualified access.
//! * **Frames.** A `namespace eval` body is one Tcl level up (`info level`, `uplevel`),
//!   `global` does nothing in it and it has no `info locals`, as in Tcl.
//! * **Introspection.** `info commands`/`procs`/`vars` with a qualified pattern list that
//!   namespace's members fully qualified; unqualified, those of the current namespace and
//!   the global ones (`info procs`: the current namespace's only). `namespace children`
//!   and a namespace's commands and variables are listed in Tcl's hash-table order.
//!
//! Limits: the shadowing aliases work for procedures, imported procedures and ensembles
//! (a builtin renamed into a namespace is only reachable by its qualified name); `variable`
//! and `namespace upvar` links are copies (as renamed `upvar` aliases are), so a command
//! that reaches the namespace variable by another route in the middle of a procedure sees
//! the value as of the last procedure call or `::name` access; in a `namespace eval` body,
//! a global that a later `variable` (one not written literally in the body) declares
//! stays the global; `$ns::name` in a braced text that is never evaluated is rewritten
//! too; the global namespace's `info commands`/`procs`/`vars` list in name order, not
//! Tcl's hash order (a namespace's commands and variables follow Tcl's order, as far as
//! their creation order is known: variables made by a `namespace eval` body count as
//! created in name order); `upvar` into a `namespace eval` frame is allowed where Tcl
//! refuses it; ensembles' `-parameters` and `-unknown` are kept but not used; traces,
//! `namespace unknown` and `-errorstack` are not implemented.
//!
//! This file holds the namespace table (the namespaces, the current-namespace stack,
//! imports, exports, paths, ensembles and the simulated hash tables that give Tcl's
//! listing order) and the resolution of namespace names; `commands` resolves and
//! activates commands, `variables` handles namespace variables, `ensembles` the
//! ensembles and `subcommands` the `namespace` command itself.

use super::*;
use std::collections::BTreeSet;

mod commands;
mod ensembles;
mod subcommands;
#[cfg(test)]
mod tests;
mod variables;

pub use commands::*;
pub use ensembles::*;
pub use subcommands::*;
pub use variables::*;

/// The prefix of the molt name under which a shadowed global command waits.
const STASH: &str = "\u{1}ns-shadowed\u{1}";

/// Simulated Tcl hash tables of one kind of entry (namespaces' children, commands or
/// variables), one per namespace, for the order Tcl lists them in (see [`hash_order`]).
#[derive(Default)]
struct HashLog {
    /// Per table (the members' common prefix, `::a::` or `a::`): its buckets of tails
    /// (each chain from its head) and its number of entries.
    tables: HashMap<String, (Vec<Vec<String>>, usize)>,
    /// The names that exist now.
    alive: BTreeSet<String>,
}

impl HashLog {
    /// Splits a name into its table's prefix and its tail.
    fn split(name: &str) -> (&str, &str) {
        match name.rfind("::") {
            Some(p) => (&name[..p + 2], &name[p + 2..]),
            None => ("", name),
        }
    }

    /// A new entry goes to the head of its bucket; the table grows four times when it
    /// holds three entries a bucket, and never shrinks (Tcl's rules).
    fn created(&mut self, name: &str) {
        if self.alive.contains(name) {
            return;
        }
        self.alive.insert(name.to_string());
        let (prefix, tail) = Self::split(name);
        let (buckets, count) = self
            .tables
            .entry(prefix.to_string())
            .or_insert_with(|| (vec![Vec::new(); 4], 0));
        let n = buckets.len();
        buckets[(tcl_hash(tail) as usize) & (n - 1)].insert(0, tail.to_string());
        *count += 1;
        if *count >= buckets.len() * 3 {
            let mut nb: Vec<Vec<String>> = vec![Vec::new(); buckets.len() * 4];
            let m = nb.len() - 1;
            for chain in buckets.iter() {
                for k in chain {
                    nb[(tcl_hash(k) as usize) & m].insert(0, k.clone());
                }
            }
            *buckets = nb;
        }
    }

    fn deleted(&mut self, name: &str) {
        if !self.alive.remove(name) {
            return;
        }
        let (prefix, tail) = Self::split(name);
        if let Some((buckets, count)) = self.tables.get_mut(prefix) {
            let n = buckets.len();
            let b = &mut buckets[(tcl_hash(tail) as usize) & (n - 1)];
            if let Some(p) = b.iter().position(|x| x == tail) {
                b.remove(p);
                *count -= 1;
            }
        }
    }
}

struct NsState {
    /// Existing namespaces (`::a::b`), in creation order.
    spaces: Vec<String>,
    /// The current namespace stack: (namespace, Tcl level at entry).
    stack: Vec<(String, usize)>,
    /// The namespace whose aliases are registered, and the aliases (alias, stashed?).
    active: Option<(String, Vec<(String, bool)>)>,
    /// Imported commands: molt key of the import → molt key of the original.
    imports: HashMap<String, String>,
    /// Export patterns per namespace.
    exports: HashMap<String, Vec<String>>,
    /// `namespace path` per namespace.
    paths: HashMap<String, Vec<String>>,
    /// Ensembles: molt key of the command → its configuration.
    ensembles: HashMap<String, Ensemble>,
    /// Variables declared with `variable name` (no value): molt keys.
    declared: BTreeSet<String>,
    /// Simulated hash tables of namespaces, of the commands made through this module and
    /// of namespace variables (as far as seen here), for the order Tcl lists them in.
    ns_table: HashLog,
    cmd_table: HashLog,
    var_table: HashLog,
    /// The molt scope levels of the `namespace eval` frames in progress.
    eval_levels: Vec<usize>,
    /// Bumped whenever commands are created, renamed or deleted through this module.
    generation: u64,
    /// The aliases of a namespace, as of a generation: (alias, command function).
    alias_cache: HashMap<String, (u64, Vec<(String, molt::CommandFunc)>)>,
}

impl Default for NsState {
    fn default() -> Self {
        NsState {
            // The namespaces every tclsh has.
            spaces: vec!["::tcl".into(), "::oo".into(), "::zlib".into()],
            stack: Vec::new(),
            active: None,
            imports: HashMap::new(),
            exports: HashMap::new(),
            paths: HashMap::new(),
            ensembles: HashMap::new(),
            declared: BTreeSet::new(),
            ns_table: {
                let mut log = HashLog::default();
                for n in ["::tcl", "::oo", "::zlib"] {
                    log.created(n);
                }
                log
            },
            cmd_table: HashLog::default(),
            var_table: HashLog::default(),
            eval_levels: Vec::new(),
            generation: 0,
            alias_cache: HashMap::new(),
        }
    }
}

thread_local! {
    static NS: RefCell<NsState> = RefCell::new(NsState::default());
}

fn with_ns_state<T>(f: impl FnOnce(&mut NsState) -> T) -> T {
    NS.with(|s| f(&mut s.borrow_mut()))
}

/// The current namespace (`::` or `::a::b`).
pub fn current_namespace() -> String {
    with_ns_state(|s| {
        s.stack
            .last()
            .map(|(n, _)| n.clone())
            .unwrap_or_else(|| "::".into())
    })
}

/// The molt key prefix of a namespace's members: `""` for `::`, `a::b::` for `::a::b`.
fn member_prefix(ns: &str) -> String {
    if ns == "::" {
        String::new()
    } else {
        format!("{}::", &ns[2..])
    }
}

/// The fully qualified name of a molt key (`a::b` → `::a::b`, `x` → `::x`).
fn qualify_key(key: &str) -> String {
    format!("::{key}")
}

/// Normalises a fully qualified name: runs of colons become `::`, trailing `::` dropped.
fn normalize(name: &str) -> String {
    let parts: Vec<&str> = name.split("::").map(|p| p.trim_matches(':')).collect();
    let parts: Vec<&str> = parts.into_iter().filter(|p| !p.is_empty()).collect();
    if parts.is_empty() {
        "::".into()
    } else {
        format!("::{}", parts.join("::"))
    }
}

/// `ns` joined with a relative name.
fn join(ns: &str, rel: &str) -> String {
    if ns == "::" {
        normalize(&format!("::{rel}"))
    } else {
        normalize(&format!("{ns}::{rel}"))
    }
}

/// Whether a namespace exists.
fn ns_exists(ns: &str) -> bool {
    ns == "::" || with_ns_state(|s| s.spaces.iter().any(|n| n == ns))
}

/// Creates a namespace and its parents.
fn create_ns(ns: &str) {
    if ns == "::" {
        return;
    }
    let parent = tcl_qualifiers(ns);
    if !parent.is_empty() {
        create_ns(&normalize(&parent));
    }
    with_ns_state(|s| {
        if !s.spaces.iter().any(|n| n == ns) {
            s.spaces.push(ns.to_string());
            s.ns_table.created(ns);
        }
    });
}

/// Resolves the name of an existing namespace: a relative name first in the current
/// namespace, then in the global one.
fn find_ns(name: &str) -> Option<String> {
    if name.starts_with("::") {
        let n = normalize(name);
        return ns_exists(&n).then_some(n);
    }
    let cur = current_namespace();
    let n = join(&cur, name);
    if ns_exists(&n) {
        return Some(n);
    }
    let g = join("::", name);
    ns_exists(&g).then_some(g)
}

/// The name of a namespace to create or enter: relative to the current namespace.
fn target_ns(name: &str) -> String {
    if name.starts_with("::") {
        normalize(name)
    } else {
        join(&current_namespace(), name)
    }
}

/// `namespace qualifiers`, as Tcl computes it.
fn tcl_qualifiers(name: &str) -> String {
    let c: Vec<char> = name.chars().collect();
    let mut p = c.len();
    while p > 0 && !(c[p - 1] == ':' && p >= 2 && c[p - 2] == ':') {
        p -= 1;
    }
    if p == 0 {
        return String::new();
    }
    // p is just past a "::"; drop all the colons before it.
    let mut q = p;
    while q > 0 && c[q - 1] == ':' {
        q -= 1;
    }
    c[..q].iter().collect()
}

/// `namespace tail`, as Tcl computes it.
fn tcl_tail(name: &str) -> String {
    let c: Vec<char> = name.chars().collect();
    let mut p = c.len();
    while p > 0 && !(c[p - 1] == ':' && p >= 2 && c[p - 2] == ':') {
        p -= 1;
    }
    c[p..].iter().collect()
}

/// The members `present` (tails) of the table `prefix` (a namespace's children, commands
/// or variables) in the order Tcl's hash table lists them (see [`HashLog`]); members it
/// does not know come last, in name order.
fn hash_order(log: &HashLog, prefix: &str, present: Vec<String>) -> Vec<String> {
    let mut out: Vec<String> = match log.tables.get(prefix) {
        Some((buckets, _)) => buckets
            .iter()
            .flatten()
            .filter(|t| present.contains(t))
            .cloned()
            .collect(),
        None => Vec::new(),
    };
    let mut rest: Vec<String> = present.into_iter().filter(|t| !out.contains(t)).collect();
    rest.sort();
    out.extend(rest);
    out
}

/// The namespace of a lambda term (`apply`): its third element, relative to the global
/// namespace; it is created if need be.
pub(super) fn lambda_namespace(ns: Option<&str>) -> Result<String, Exception> {
    let ns = match ns {
        None | Some("") => return Ok("::".into()),
        Some(n) if n.starts_with("::") => normalize(n),
        Some(n) => join("::", n),
    };
    create_ns(&ns);
    Ok(ns)
}

/// A qualified `info` pattern split into the namespace it names (`None` when that does
/// not exist; `::x*` names the global one) and its last part, the pattern proper.
fn pattern_namespace(p: &str) -> (Option<String>, String) {
    let q = tcl_qualifiers(p);
    let ns = if q.is_empty() && p.starts_with("::") {
        Some("::".to_string())
    } else {
        find_ns(&q)
    };
    (ns, tcl_tail(p).to_string())
}
