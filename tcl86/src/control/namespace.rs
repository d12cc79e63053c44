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

use super::*;
use std::collections::BTreeSet;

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

/// An ensemble's configuration (`namespace ensemble create|configure`).
#[derive(Clone)]
struct Ensemble {
    /// Its namespace.
    ns: String,
    /// `-map`: subcommand → command prefix.
    map: Option<Vec<(String, Value)>>,
    /// `-subcommands`: the subcommands, if not the map's keys or the exports.
    subcommands: Option<Vec<String>>,
    /// `-prefixes`: whether unique prefixes are accepted.
    prefixes: bool,
    /// `-parameters` and `-unknown`, kept for `configure` only.
    parameters: Value,
    unknown: Value,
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

/// The molt key of the command a name resolves to from the current namespace, if any.
pub fn resolve_command(interp: &Interp, name: &str) -> Option<String> {
    if let Some(rest) = name.strip_prefix("::") {
        let key = normalize(&format!("::{rest}"))[2..].to_string();
        return interp.has_command(&key).then_some(key);
    }
    let cur = current_namespace();
    if cur != "::" {
        let key = format!("{}{}", member_prefix(&cur), name);
        if interp.has_command(&key) {
            return Some(key);
        }
        let path = with_ns_state(|s| s.paths.get(&cur).cloned().unwrap_or_default());
        for p in path {
            let key = format!("{}{}", member_prefix(&p), name);
            if interp.has_command(&key) {
                return Some(key);
            }
        }
    }
    if name.starts_with(STASH) || !interp.has_command(name) {
        return None;
    }
    // An active alias: its target.
    let target = with_ns_state(|s| {
        s.active.as_ref().and_then(|(ns, aliases)| {
            aliases
                .iter()
                .any(|(a, _)| a == name)
                .then(|| format!("{}{}", member_prefix(ns), name))
        })
    });
    match target {
        Some(t) if interp.has_command(&t) => Some(t),
        _ => Some(name.to_string()),
    }
}

/// The key of the procedure definition a call of `name` runs (following imports).
pub(super) fn proc_key(interp: &Interp, name: &str) -> String {
    let key =
        resolve_command(interp, name).unwrap_or_else(|| name.trim_start_matches("::").to_string());
    original_key(&key)
}

/// Follows imports to the original command's key.
fn original_key(key: &str) -> String {
    let mut key = key.to_string();
    for _ in 0..16 {
        match with_ns_state(|s| s.imports.get(&key).cloned()) {
            Some(k) => key = k,
            None => break,
        }
    }
    key
}

/// The namespace of a command key (`a::b::c` → `::a::b`).
pub(super) fn ns_of_key(key: &str) -> String {
    normalize(&tcl_qualifiers(&qualify_key(key)))
}

/// The command function of a command key we can alias (procedures, imports, ensembles).
fn alias_fn(key: &str) -> Option<molt::CommandFunc> {
    let k = original_key(key);
    if STATE.with(|s| s.borrow().procs.contains_key(&k)) {
        return Some(call_proc);
    }
    if with_ns_state(|s| s.ensembles.contains_key(&k)) {
        return Some(call_ensemble);
    }
    None
}

/// Removes the aliases of the active namespace, restoring what they shadowed.
fn deactivate(interp: &mut Interp) {
    let active = with_ns_state(|s| s.active.take());
    if let Some((_, aliases)) = active {
        for (alias, stashed) in aliases.into_iter().rev() {
            if interp.has_command(&alias) {
                interp.remove_command(&alias);
            }
            if stashed {
                interp.rename_command(&format!("{STASH}{alias}"), &alias);
            }
        }
    }
}

/// Registers the aliases of namespace `ns` (see the module documentation).
fn activate(interp: &mut Interp, ns: &str) {
    if with_ns_state(|s| {
        s.active
            .as_ref()
            .map(|(n, _)| n == ns)
            .unwrap_or(ns == "::")
    }) {
        return;
    }
    deactivate(interp);
    if ns == "::" {
        return;
    }
    let wanted = aliases_of(interp, ns);
    let mut aliases = Vec::new();
    for (rel, f) in wanted {
        let stashed = interp.has_command(&rel);
        if stashed {
            interp.rename_command(&rel, &format!("{STASH}{rel}"));
        }
        interp.add_command(&rel, f);
        aliases.push((rel, stashed));
    }
    with_ns_state(|s| s.active = Some((ns.to_string(), aliases)));
}

/// The aliases namespace `ns` needs (cached until commands change).
fn aliases_of(interp: &Interp, ns: &str) -> Vec<(String, molt::CommandFunc)> {
    let cached = with_ns_state(|s| {
        s.alias_cache
            .get(ns)
            .filter(|(g, _)| *g == s.generation)
            .map(|(_, v)| v.clone())
    });
    if let Some(v) = cached {
        return v;
    }
    let names: Vec<String> = interp
        .command_names()
        .iter()
        .map(|v| v.as_str().to_string())
        .filter(|n| !n.starts_with("::") && n.contains("::"))
        .collect();
    let mut wanted: Vec<(String, String)> = Vec::new();
    let prefix = member_prefix(ns);
    for n in &names {
        if let Some(rel) = n.strip_prefix(&prefix) {
            wanted.push((rel.to_string(), n.clone()));
        }
    }
    let path = with_ns_state(|s| s.paths.get(ns).cloned().unwrap_or_default());
    for p in path {
        let pp = member_prefix(&p);
        for n in &names {
            if let Some(rel) = n.strip_prefix(&pp) {
                if !rel.contains("::") && !wanted.iter().any(|(r, _)| r == rel) {
                    wanted.push((rel.to_string(), n.clone()));
                }
            }
        }
    }
    let v: Vec<(String, molt::CommandFunc)> = wanted
        .into_iter()
        .filter_map(|(rel, key)| alias_fn(&key).map(|f| (rel, f)))
        .collect();
    with_ns_state(|s| {
        let g = s.generation;
        s.alias_cache.insert(ns.to_string(), (g, v.clone()))
    });
    v
}

/// Notes that commands were created, renamed or deleted (the alias cache is stale).
fn commands_changed() {
    with_ns_state(|s| s.generation += 1);
}

/// Re-registers the aliases after commands were created, renamed or deleted.
pub(super) fn refresh(interp: &mut Interp) {
    commands_changed();
    deactivate(interp);
    let cur = current_namespace();
    activate(interp, &cur);
}

/// Runs `f` with the command table as it is without namespace aliases (to create, rename
/// or delete commands), then re-activates the current namespace.
pub(super) fn with_plain_commands<T>(interp: &mut Interp, f: impl FnOnce(&mut Interp) -> T) -> T {
    deactivate(interp);
    let r = f(interp);
    commands_changed();
    let cur = current_namespace();
    activate(interp, &cur);
    r
}

/// Runs `f` with `ns` as the current namespace (at Tcl level `level`).
pub(super) fn in_namespace<T>(
    interp: &mut Interp,
    ns: &str,
    level: usize,
    f: impl FnOnce(&mut Interp) -> T,
) -> T {
    let same = current_namespace() == ns;
    with_ns_state(|s| s.stack.push((ns.to_string(), level)));
    if !same {
        activate(interp, ns);
    }
    let r = f(interp);
    with_ns_state(|s| s.stack.pop());
    if !same {
        let cur = current_namespace();
        activate(interp, &cur);
    }
    r
}

/// The namespace that was current at Tcl level `level` (for `uplevel`).
pub(super) fn namespace_at_level(level: usize) -> String {
    with_ns_state(|s| {
        s.stack
            .iter()
            .rev()
            .find(|(_, l)| *l <= level)
            .map(|(n, _)| n.clone())
            .unwrap_or_else(|| "::".into())
    })
}

/// The molt key of the procedure a `proc` command defines, or its error.
pub(super) fn proc_definition_key(name: &str) -> Result<String, Exception> {
    let full = target_ns(name);
    let key = if full == "::" {
        String::new()
    } else {
        full[2..].to_string()
    };
    let ns = normalize(&tcl_qualifiers(&full));
    if !ns_exists(&ns) || key.is_empty() {
        return err(&format!(
            "can't create procedure \"{name}\": unknown namespace"
        ));
    }
    // The new command replaces an imported one of that name.
    with_ns_state(|s| s.imports.remove(&key));
    Ok(key)
}

/// The molt key a command renamed to `name` gets; its namespace is created if need be
/// (as Tcl's `rename` does).
pub(super) fn rename_target_key(name: &str) -> String {
    let full = target_ns(name);
    create_ns(&normalize(&tcl_qualifiers(&full)));
    with_ns_state(|s| s.imports.remove(full.trim_start_matches("::")));
    full.trim_start_matches("::").to_string()
}

/// Registers a command under its molt key and its `::`-qualified name.
pub(super) fn add_command_key(interp: &mut Interp, key: &str, f: molt::CommandFunc) {
    with_ns_state(|s| s.cmd_table.created(key));
    with_plain_commands(interp, |interp| {
        interp.add_command(key, f);
        interp.add_command(&qualify_key(key), f);
    });
}

/// Notes that the command `key` went away by a rename (for the listing order).
pub(super) fn command_gone(key: &str) {
    with_ns_state(|s| s.cmd_table.deleted(key));
}

/// Removes a command registered with [`add_command_key`] (and its `::` name).
pub(super) fn remove_command_key(interp: &mut Interp, key: &str) {
    with_plain_commands(interp, |interp| {
        if interp.has_command(key) {
            interp.remove_command(key);
        }
        let q = qualify_key(key);
        if interp.has_command(&q) {
            interp.remove_command(&q);
        }
    });
    with_ns_state(|s| {
        s.imports.remove(key);
        s.ensembles.remove(key);
        s.cmd_table.deleted(key);
        s.generation += 1;
    });
}

/// Whether a molt command name is one of this module's helper names (a `::`-qualified
/// duplicate, a shadowed command or an active alias of a nested command), which
/// `info commands` does not list.
fn hidden_command(name: &str) -> bool {
    name.starts_with("::") || name.starts_with(STASH)
}

/// The molt key of the variable a name refers to: `::a::x` → `a::x`, `::x` → `x`, a
/// relative qualified name first in the current namespace, then in the global one; an
/// unqualified name is returned as it is. The array index, if any, is kept.
pub fn var_key(name: &str) -> String {
    let (base, idx) = match name.find('(') {
        Some(p) if name.ends_with(')') => (&name[..p], &name[p..]),
        _ => (name, ""),
    };
    if !base.contains("::") {
        return name.to_string();
    }
    // The common `::name` of a global.
    if let Some(rest) = name.strip_prefix("::") {
        if !rest.is_empty() && !rest.split('(').next().unwrap_or(rest).contains(':') {
            return rest.to_string();
        }
    }
    let key = if base.starts_with("::") {
        let n = normalize_var(base);
        n[2..].to_string()
    } else {
        let cur = current_namespace();
        let local = normalize_var(&format!(
            "{}::{}",
            if cur == "::" { "" } else { &cur },
            base
        ));
        let ns = normalize(&tcl_qualifiers(&local));
        if cur != "::" && ns_exists(&ns) {
            local[2..].to_string()
        } else {
            normalize_var(&format!("::{base}"))[2..].to_string()
        }
    };
    format!("{key}{idx}")
}

/// [`normalize`] for a variable name, keeping an empty tail (`::a::` stays `::a::`).
fn normalize_var(name: &str) -> String {
    let q = normalize(&tcl_qualifiers(name));
    let t = tcl_tail(name);
    if q == "::" {
        format!("::{t}")
    } else {
        format!("{q}::{t}")
    }
}

/// The variables of namespace `ns` (tails), existing or declared.
fn ns_var_tails(interp: &Interp, ns: &str) -> Vec<String> {
    let prefix = member_prefix(ns);
    let mut out: Vec<String> = interp
        .vars_in_global_scope()
        .iter()
        .filter_map(|v| v.as_str().strip_prefix(&prefix).map(str::to_string))
        .filter(|t| !t.contains("::"))
        .collect();
    with_ns_state(|s| {
        for d in &s.declared {
            if let Some(t) = d.strip_prefix(&prefix) {
                if !t.contains("::") && !out.iter().any(|o| o == t) {
                    out.push(t.to_string());
                }
            }
        }
    });
    out.sort();
    out
}

/// Links local `local` of the current frame to the global variable `key` (a copy link
/// when the names differ, see the module documentation).
fn link_local(interp: &mut Interp, local: &str, key: &str) {
    if interp.scope_level() == 0 {
        return;
    }
    if local == key {
        interp.upvar(0, local);
        return;
    }
    let linked_elsewhere = interp.vars_in_scope().iter().any(|v| v.as_str() == local)
        && !interp
            .vars_in_local_scope()
            .iter()
            .any(|v| v.as_str() == local);
    if linked_elsewhere {
        // An `upvar`/`global` alias that molt cannot unlink: left as it is.
        return;
    }
    let s = target_snap(interp, 0, key);
    restore(interp, local, s, None);
    let level = interp.scope_level();
    STATE.with(|st| {
        if let Some(f) = st.borrow_mut().frames.last_mut() {
            if f.real == level {
                f.links.retain(|(l, _, _)| l != local);
                f.links.push((local.to_string(), 0, key.to_string()));
            }
        }
    });
}

/// Implements Tcl's `variable ?name value ...? name ?value?`.
pub fn cmd_variable(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    let cur = current_namespace();
    let mut i = 1;
    while i < argv.len() {
        let name = argv[i].as_str();
        if name.contains('(') && name.ends_with(')') {
            return err(&format!(
                "can't define \"{name}\": name refers to an element in an array"
            ));
        }
        let key = if name.contains("::") {
            var_key(name)
        } else {
            format!("{}{}", member_prefix(&cur), name)
        };
        note_ns_var(&key);
        if let Some(v) = argv.get(i + 1) {
            flush_links(interp);
            let v = v.clone();
            with_var_at(interp, 0, &key, |interp| interp.set_scalar(&key, v))?;
        } else {
            with_ns_state(|s| s.declared.insert(key.clone()));
        }
        link_local(interp, &tcl_tail(name), &key);
        i += 2;
    }
    Ok(Value::empty())
}

/// Runs `script` as the body of `namespace eval` (or `namespace inscope`) in `ns`.
fn eval_in_namespace(interp: &mut Interp, ns: &str, script: &Value, argv: &[Value]) -> MoltResult {
    let what = if argv.get(1).map(|v| v.as_str()) == Some("inscope") {
        "inscope"
    } else {
        "eval"
    };
    create_ns(ns);
    flush_links(interp);
    let caller_links = current_links(interp);
    let caller_vars: Vec<String> = interp
        .vars_in_scope()
        .iter()
        .map(|v| v.as_str().to_string())
        .collect();
    let logical = logical_level() + 1;
    // Globals are visible, except those that a namespace variable shadows or will
    // shadow (declared by a `variable` command of the script itself).
    let mut shadowed: Vec<String> = if ns == "::" {
        Vec::new()
    } else {
        ns_var_tails(interp, ns)
    };
    if ns != "::" {
        for words in errorinfo::top_level_commands(script.as_str()) {
            if words.first().map(String::as_str) == Some("variable") {
                for (k, w) in words.iter().enumerate().skip(1) {
                    if k % 2 == 1 && !w.contains(['$', '[', '\\', '"', '{']) {
                        shadowed.push(tcl_tail(w));
                    }
                }
            }
        }
    }
    interp.push_scope();
    let real = interp.scope_level();
    for g in interp.vars_in_global_scope() {
        let g = g.as_str();
        if !g.contains("::") && !shadowed.iter().any(|s| s == g) {
            interp.upvar(0, g);
        }
    }
    let mut links = Vec::new();
    if ns != "::" {
        for t in ns_var_tails(interp, ns) {
            let key = format!("{}{}", member_prefix(ns), t);
            let s = target_snap(interp, 0, &key);
            restore(interp, &t, s, None);
            links.push((t, 0usize, key));
        }
    }
    STATE.with(|s| {
        s.borrow_mut().frames.push(Frame {
            real,
            logical,
            call: argv.to_vec(),
            links,
            caller_vars,
        })
    });
    with_ns_state(|s| s.eval_levels.push(real));
    let prepared = runtime_script(script);
    let result = in_namespace(interp, ns, logical, |interp| interp.eval_value(&prepared));
    with_ns_state(|s| s.eval_levels.pop());
    let frame = STATE.with(|s| s.borrow_mut().frames.pop());
    let mut linked = Vec::new();
    if let Some(frame) = frame {
        copy_out_links(interp, &frame.links);
        linked = frame.links.into_iter().map(|(l, _, _)| l).collect();
    }
    // Variables the script created are namespace variables.
    let created: Vec<String> = interp
        .vars_in_local_scope()
        .iter()
        .map(|v| v.as_str().to_string())
        .filter(|n| !linked.contains(n))
        .collect();
    let mut created = created;
    created.sort();
    for n in &created {
        let key = format!("{}{}", member_prefix(ns), n);
        note_ns_var(&key);
        let s = snap(interp, n);
        with_var_at(interp, 0, &key, |interp| restore(interp, &key, s, None));
    }
    interp.pop_scope();
    for (local, level, target) in &caller_links {
        let sn = target_snap(interp, *level, target);
        restore(interp, local, sn, None);
    }
    match result {
        Err(e) if e.code() == ResultCode::Error => {
            let (mut e, line) = crate::control::errorinfo::locate(e, script.as_str());
            e.add_error_info(&format!(
                "    (in namespace {what} \"{ns}\" script line {line})"
            ));
            e.add_error_info("    invoked from within");
            e.add_error_info(&format!("\"{}\"", crate::tcl_list(argv).as_str()));
            Err(e)
        }
        r => r,
    }
}

/// The ensemble command (created by `namespace ensemble create`).
pub fn call_ensemble(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    let key = resolve_command(interp, argv[0].as_str())
        .unwrap_or_else(|| argv[0].as_str().trim_start_matches("::").to_string());
    let key = original_key(&key);
    let Some(ens) = with_ns_state(|s| s.ensembles.get(&key).cloned()) else {
        return err(&format!("invalid command name \"{}\"", argv[0].as_str()));
    };
    let ns = ens.ns.clone();
    let map = ens.map.clone();
    if argv.len() < 2 {
        return wrong_args(&format!("{} subcommand ?arg ...?", argv[0].as_str()));
    }
    let mut subs: Vec<String> = match (&ens.subcommands, &map) {
        (Some(sc), _) => sc.clone(),
        (None, Some(m)) => m.iter().map(|(k, _)| k.clone()).collect(),
        (None, None) => exported_commands(interp, &ns),
    };
    subs.sort();
    subs.dedup();
    let sub = argv[1].as_str();
    let chosen = if subs.iter().any(|s| s == sub) {
        Some(sub.to_string())
    } else if !ens.prefixes {
        None
    } else {
        let m: Vec<&String> = subs
            .iter()
            .filter(|s| s.starts_with(sub) && !sub.is_empty())
            .collect();
        (m.len() == 1).then(|| m[0].clone())
    };
    let Some(chosen) = chosen else {
        let list = match subs.len() {
            0 => String::new(),
            1 => subs[0].clone(),
            n => format!("{}, or {}", subs[..n - 1].join(", "), subs[n - 1]),
        };
        let what = if ens.prefixes {
            "unknown or ambiguous"
        } else {
            "unknown"
        };
        return err(&format!("{what} subcommand \"{sub}\": must be {list}"));
    };
    let target = map
        .as_ref()
        .and_then(|m| m.iter().find(|(k, _)| *k == chosen).map(|(_, v)| v.clone()));
    let mut words: Vec<Value> = match target {
        Some(target) => crate::lists::as_list(&target)?.to_vec(),
        None => vec![Value::from(format!(
            "{}::{}",
            if ns == "::" { "" } else { &ns },
            chosen
        ))],
    };
    words.extend(argv[2..].iter().cloned());
    let target = words[0].as_str().to_string();
    let in_ns = |interp: &mut Interp| resolve_command(interp, &target);
    let resolved = in_namespace(interp, &ns, logical_level(), in_ns);
    match resolved {
        Some(k) if STATE.with(|s| s.borrow().procs.contains_key(&original_key(&k))) => {
            let mut w = words.clone();
            w[0] = Value::from(qualify_key(&k));
            let r = call_proc(interp, ctx, &w);
            // Tcl reports the ensemble call as it was written.
            r.map_err(|mut e| {
                let usage = format!("wrong # args: should be \"{}", w[0].as_str());
                let msg = e.value().as_str().to_string();
                if e.code() == ResultCode::Error
                    && msg.starts_with(&usage)
                    && e.error_info().as_str() == msg
                {
                    let called = format!("{} {}", argv[0].as_str(), argv[1].as_str());
                    let msg = msg.replacen(w[0].as_str(), &called, 1);
                    return Exception::molt_err2(
                        e.error_data()
                            .map(|d| d.error_code())
                            .unwrap_or_else(|| Value::from("NONE")),
                        Value::from(msg),
                    );
                }
                if e.code() == ResultCode::Error {
                    let info = e.error_info().as_str().to_string();
                    let written = crate::tcl_list(&w[..]).as_str().to_string();
                    let suffix = format!("\n\"{written}\"");
                    if let Some(head) = info.strip_suffix(&suffix) {
                        e = Exception::molt_return_err(
                            e.value(),
                            0,
                            e.error_data().map(|d| d.error_code()),
                            Some(Value::from(format!(
                                "{head}\n\"{}\"",
                                crate::tcl_list(argv).as_str()
                            ))),
                        );
                    }
                }
                e
            })
        }
        _ => {
            let list = crate::tcl_list(&words[..]);
            in_namespace(interp, &ns, logical_level(), |interp| {
                interp.eval_value(&list)
            })
        }
    }
}

/// The commands of `ns` that match its export patterns (tails, sorted).
fn exported_commands(interp: &Interp, ns: &str) -> Vec<String> {
    let pats = with_ns_state(|s| s.exports.get(ns).cloned().unwrap_or_default());
    let mut v: Vec<String> = direct_commands(interp, ns)
        .into_iter()
        .filter(|t| pats.iter().any(|p| glob_match(p, t, false)))
        .collect();
    v.sort();
    v
}

/// [`direct_commands`] in the order Tcl's hash table of the namespace lists them (for a
/// namespace other than the global one, whose builtins' order is unknown: name order).
fn ordered_direct_commands(interp: &Interp, ns: &str) -> Vec<String> {
    let present = direct_commands(interp, ns);
    if ns == "::" {
        return present;
    }
    let prefix = member_prefix(ns);
    with_ns_state(|s| hash_order(&s.cmd_table, &prefix, present))
}

/// The commands directly in `ns` (tails).
fn direct_commands(interp: &Interp, ns: &str) -> Vec<String> {
    let prefix = member_prefix(ns);
    let mut v: Vec<String> = interp
        .command_names()
        .iter()
        .map(|n| n.as_str().to_string())
        .filter(|n| !hidden_command(n))
        .filter_map(|n| {
            if prefix.is_empty() {
                (!n.contains("::")).then_some(n)
            } else {
                n.strip_prefix(&prefix).map(str::to_string)
            }
        })
        .filter(|t| !t.contains("::"))
        .collect();
    if ns == "::" {
        // Shadowed globals and the aliases registered for the current namespace.
        let active = with_ns_state(|s| s.active.clone());
        if let Some((_, aliases)) = active {
            v.retain(|n| !aliases.iter().any(|(a, stashed)| a == n && !stashed));
        }
        for n in interp.command_names() {
            if let Some(t) = n.as_str().strip_prefix(STASH) {
                v.push(t.to_string());
            }
        }
    }
    v.sort();
    v.dedup();
    v
}

/// `info commands ?pattern?` with namespaces: a qualified pattern lists the matching
/// commands of that namespace, fully qualified; an unqualified one those of the current
/// namespace and the global ones.
pub(super) fn info_commands(interp: &Interp, pattern: Option<&Value>, procs_only: bool) -> Value {
    let is_proc = |key: &str| STATE.with(|s| s.borrow().procs.contains_key(&original_key(key)));
    let pat = pattern.map(|p| p.as_str().to_string());
    let mut out: Vec<String> = Vec::new();
    match &pat {
        Some(p) if p.contains("::") => {
            let q = tcl_qualifiers(p);
            let ns = if q.is_empty() && p.starts_with("::") {
                Some("::".to_string())
            } else {
                find_ns(&q)
            };
            let tail = tcl_tail(p);
            if let Some(ns) = ns {
                let prefix = member_prefix(&ns);
                for t in ordered_direct_commands(interp, &ns) {
                    if glob_match(&tail, &t, false)
                        && (!procs_only || is_proc(&format!("{prefix}{t}")))
                    {
                        out.push(format!("{}::{}", if ns == "::" { "" } else { &ns }, t));
                    }
                }
            }
        }
        _ => {
            let cur = current_namespace();
            let mut names = Vec::new();
            if cur != "::" {
                let prefix = member_prefix(&cur);
                for t in ordered_direct_commands(interp, &cur) {
                    if !procs_only || is_proc(&format!("{prefix}{t}")) {
                        names.push(t);
                    }
                }
            }
            // `info procs` lists the current namespace's procedures only.
            if cur == "::" || !procs_only {
                for t in direct_commands(interp, "::") {
                    if !procs_only || is_proc(&t) {
                        names.push(t);
                    }
                }
            }
            for t in names {
                if pat
                    .as_deref()
                    .map(|p| glob_match(p, &t, false))
                    .unwrap_or(true)
                    && !out.contains(&t)
                {
                    out.push(t);
                }
            }
        }
    }
    crate::tcl_list(out.into_iter().map(Value::from).collect::<Vec<_>>())
}

/// `info vars ::ns::pattern` (a qualified pattern): the matching variables of that
/// namespace, fully qualified. `None` for an unqualified pattern.
pub(super) fn info_vars_qualified(interp: &Interp, pattern: Option<&Value>) -> Option<Value> {
    let p = pattern?.as_str();
    if !p.contains("::") {
        return None;
    }
    let q = tcl_qualifiers(p);
    let ns = if q.is_empty() && p.starts_with("::") {
        Some("::".to_string())
    } else {
        find_ns(&q)
    };
    let tail = tcl_tail(p);
    let mut out = Vec::new();
    if let Some(ns) = ns {
        let names = if ns == "::" {
            let mut v: Vec<String> = interp
                .vars_in_global_scope()
                .iter()
                .map(|v| v.as_str().to_string())
                .filter(|n| !n.contains("::"))
                .collect();
            v.sort();
            v
        } else {
            let tails = ns_var_tails(interp, &ns);
            let prefix = member_prefix(&ns);
            with_ns_state(|s| hash_order(&s.var_table, &prefix, tails))
        };
        for t in names {
            if glob_match(&tail, &t, false) {
                out.push(Value::from(format!(
                    "{}::{}",
                    if ns == "::" { "" } else { &ns },
                    t
                )));
            }
        }
    }
    Some(crate::tcl_list(out))
}

/// Deletes namespace `ns`, its children, commands and variables.
fn delete_ns(interp: &mut Interp, ns: &str) {
    let prefix = member_prefix(ns);
    let children: Vec<String> = with_ns_state(|s| {
        s.spaces
            .iter()
            .filter(|n| n.as_str() == ns || n.starts_with(&format!("{ns}::")))
            .cloned()
            .collect()
    });
    let dangling: Vec<String> = with_ns_state(|s| {
        s.imports
            .iter()
            .filter(|(_, v)| v.starts_with(&prefix))
            .map(|(k, _)| k.clone())
            .collect()
    });
    let mut cmds: Vec<String> = interp
        .command_names()
        .iter()
        .map(|v| v.as_str().to_string())
        .filter(|n| n.starts_with(&prefix) || n.starts_with(&format!("::{prefix}")))
        .collect();
    for d in dangling {
        cmds.push(format!("::{d}"));
        cmds.push(d);
    }
    with_plain_commands(interp, |interp| {
        for c in &cmds {
            if interp.has_command(c) {
                interp.remove_command(c);
            }
        }
    });
    STATE.with(|s| s.borrow_mut().procs.retain(|k, _| !k.starts_with(&prefix)));
    let vars: Vec<String> = interp
        .vars_in_global_scope()
        .iter()
        .map(|v| v.as_str().to_string())
        .filter(|n| n.starts_with(&prefix))
        .collect();
    for v in vars {
        with_var_at(interp, 0, &v, |interp| interp.unset(&v));
    }
    with_ns_state(|s| {
        s.spaces.retain(|n| !children.contains(n));
        s.declared.retain(|k| !k.starts_with(&prefix));
        s.imports
            .retain(|k, v| !k.starts_with(&prefix) && !v.starts_with(&prefix));
        s.ensembles.retain(|k, _| !k.starts_with(&prefix));
        let gone: Vec<String> = s
            .cmd_table
            .alive
            .iter()
            .filter(|k| k.starts_with(&prefix))
            .cloned()
            .collect();
        for k in gone {
            s.cmd_table.deleted(&k);
        }
        let gone: Vec<String> = s
            .var_table
            .alive
            .iter()
            .filter(|k| k.starts_with(&prefix))
            .cloned()
            .collect();
        for k in gone {
            s.var_table.deleted(&k);
        }
        for c in &children {
            s.ns_table.deleted(c);
        }
        for c in &children {
            s.exports.remove(c);
            s.paths.remove(c);
        }
        s.generation += 1;
    });
    refresh(interp);
}

/// `namespace import ?-force? ?pattern ...?`.
fn import(interp: &mut Interp, argv: &[Value]) -> MoltResult {
    let mut i = 2;
    let mut force = false;
    if argv.get(i).map(|v| v.as_str()) == Some("-force") {
        force = true;
        i += 1;
    }
    let cur = current_namespace();
    if i == argv.len() {
        let prefix = member_prefix(&cur);
        let mut v: Vec<Value> = with_ns_state(|s| {
            s.imports
                .keys()
                .filter_map(|k| k.strip_prefix(&prefix).map(str::to_string))
                .filter(|t| !t.contains("::"))
                .map(Value::from)
                .collect()
        });
        v.sort_by(|a, b| a.as_str().cmp(b.as_str()));
        return Ok(crate::tcl_list(v));
    }
    for pat in &argv[i..] {
        let p = pat.as_str();
        let q = tcl_qualifiers(p);
        if q.is_empty() && !p.starts_with("::") {
            return err(&format!("no namespace specified in import pattern \"{p}\""));
        }
        let Some(ns) = (if q.is_empty() {
            Some("::".to_string())
        } else {
            find_ns(&q)
        }) else {
            return err(&format!("unknown namespace in import pattern \"{p}\""));
        };
        let tail = tcl_tail(p);
        let exported = exported_commands(interp, &ns);
        for t in direct_commands(interp, &ns) {
            if !glob_match(&tail, &t, false) || !exported.contains(&t) {
                continue;
            }
            let orig = format!("{}{}", member_prefix(&ns), t);
            let key = format!("{}{}", member_prefix(&cur), t);
            if key == orig {
                continue;
            }
            let exists = with_plain_commands(interp, |interp| interp.has_command(&key));
            let is_import = with_ns_state(|s| s.imports.contains_key(&key));
            if exists && !force && !is_import {
                return err(&format!("can't import command \"{t}\": already exists"));
            }
            let Some(f) = alias_fn(&orig) else { continue };
            with_ns_state(|s| s.imports.insert(key.clone(), orig.clone()));
            add_command_key(interp, &key, f);
        }
    }
    Ok(Value::empty())
}

/// `namespace ensemble create|exists ...`.
fn ensemble(interp: &mut Interp, argv: &[Value]) -> MoltResult {
    let Some(sub) = argv.get(2) else {
        return wrong_args("namespace ensemble subcommand ?arg ...?");
    };
    match sub.as_str() {
        "create" => {
            let cur = current_namespace();
            let mut name = cur.clone();
            let mut ens = Ensemble {
                ns: cur.clone(),
                map: None,
                subcommands: None,
                prefixes: true,
                parameters: Value::empty(),
                unknown: Value::empty(),
            };
            let mut i = 3;
            while i < argv.len() {
                let opt = argv[i].as_str();
                let Some(v) = argv.get(i + 1) else {
                    return wrong_args("namespace ensemble create ?option value ...?");
                };
                if opt == "-command" {
                    name = target_ns(v.as_str());
                } else {
                    ensemble_option(&mut ens, opt, v)?;
                }
                i += 2;
            }
            if name == "::" {
                return err("cannot create an ensemble for the global namespace");
            }
            let key = name[2..].to_string();
            with_ns_state(|s| s.ensembles.insert(key.clone(), ens));
            add_command_key(interp, &key, call_ensemble);
            Ok(Value::from(name))
        }
        "configure" => {
            let Some(n) = argv.get(3) else {
                return wrong_args(
                    "namespace ensemble configure cmdname ?-option value ...? ?arg ...?",
                );
            };
            let key = resolve_command(interp, n.as_str()).map(|k| original_key(&k));
            if key.is_none() {
                return err(&format!("unknown command \"{}\"", n.as_str()));
            }
            let Some((key, mut ens)) =
                key.and_then(|k| with_ns_state(|s| s.ensembles.get(&k).cloned()).map(|e| (k, e)))
            else {
                return err(&format!("\"{}\" is not an ensemble command", n.as_str()));
            };
            let list = |v: &Option<Vec<String>>| {
                crate::tcl_list(
                    v.iter()
                        .flatten()
                        .map(|s| Value::from(s.as_str()))
                        .collect::<Vec<_>>(),
                )
            };
            let map_value = |m: &Option<Vec<(String, Value)>>| {
                let mut kv = Vec::new();
                for (k, v) in m.iter().flatten() {
                    kv.push(Value::from(k.as_str()));
                    kv.push(v.clone());
                }
                crate::tcl_list(kv)
            };
            let get = |ens: &Ensemble, opt: &str| -> MoltResult {
                Ok(match opt {
                    "-map" => map_value(&ens.map),
                    "-namespace" => Value::from(ens.ns.as_str()),
                    "-parameters" => ens.parameters.clone(),
                    "-prefixes" => Value::from(if ens.prefixes { "1" } else { "0" }),
                    "-subcommands" => list(&ens.subcommands),
                    "-unknown" => ens.unknown.clone(),
                    _ => return err(&format!(
                        "bad option \"{opt}\": must be -map, -namespace, -parameters, -prefixes, -subcommands, or -unknown"
                    )),
                })
            };
            match argv.len() {
                4 => {
                    let mut out = Vec::new();
                    for o in [
                        "-map",
                        "-namespace",
                        "-parameters",
                        "-prefixes",
                        "-subcommands",
                        "-unknown",
                    ] {
                        out.push(Value::from(o));
                        out.push(get(&ens, o)?);
                    }
                    Ok(crate::tcl_list(out))
                }
                5 => get(&ens, argv[4].as_str()),
                _ => {
                    for pair in argv[4..].chunks(2) {
                        let Some(v) = pair.get(1) else {
                            return err(&format!("value for \"{}\" missing", pair[0].as_str()));
                        };
                        if pair[0].as_str() == "-namespace" {
                            return err("option -namespace is read-only");
                        }
                        ensemble_option(&mut ens, pair[0].as_str(), v)?;
                    }
                    with_ns_state(|s| s.ensembles.insert(key, ens));
                    Ok(Value::empty())
                }
            }
        }
        "exists" => {
            let Some(n) = argv.get(3) else {
                return wrong_args("namespace ensemble exists cmdname");
            };
            let k = resolve_command(interp, n.as_str());
            let yes = k
                .map(|k| original_key(&k))
                .map(|k| with_ns_state(|s| s.ensembles.contains_key(&k)))
                .unwrap_or(false);
            Ok(Value::from(if yes { "1" } else { "0" }))
        }
        other => err(&format!(
            "bad subcommand \"{other}\": must be configure, create, or exists"
        )),
    }
}

/// Implements Tcl's `namespace subcommand ?arg ...?`.
pub fn cmd_namespace(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 {
        return wrong_args("namespace subcommand ?arg ...?");
    }
    let arg = |i: usize| argv.get(i).map(|v| v.as_str()).unwrap_or("");
    let n = argv.len();
    match argv[1].as_str() {
        "eval" => {
            if n < 4 {
                return wrong_args("namespace eval name arg ?arg...?");
            }
            let ns = target_ns(arg(2));
            let script = if n == 4 {
                argv[3].clone()
            } else {
                crate::lists::concat_values(&argv[3..])
            };
            eval_in_namespace(interp, &ns, &script, argv)
        }
        "inscope" => {
            if n < 4 {
                return wrong_args("namespace inscope name arg ?arg...?");
            }
            let Some(ns) = find_ns(arg(2)) else {
                return err(&format!(
                    "namespace \"{}\" not found in \"{}\"",
                    arg(2),
                    current_namespace()
                ));
            };
            let script = if n == 4 {
                argv[3].clone()
            } else {
                let mut l = crate::lists::as_list(&argv[3])?.to_vec();
                l.extend(argv[4..].iter().cloned());
                crate::tcl_list(l)
            };
            eval_in_namespace(interp, &ns, &script, argv)
        }
        "current" => {
            if n != 2 {
                return wrong_args("namespace current");
            }
            Ok(Value::from(current_namespace()))
        }
        "qualifiers" => {
            if n != 3 {
                return wrong_args("namespace qualifiers string");
            }
            Ok(Value::from(tcl_qualifiers(arg(2))))
        }
        "tail" => {
            if n != 3 {
                return wrong_args("namespace tail string");
            }
            Ok(Value::from(tcl_tail(arg(2))))
        }
        "exists" => {
            if n != 3 {
                return wrong_args("namespace exists name");
            }
            Ok(Value::from(if find_ns(arg(2)).is_some() { "1" } else { "0" }))
        }
        "parent" => {
            if n > 3 {
                return wrong_args("namespace parent ?name?");
            }
            let ns = if n == 3 {
                match find_ns(arg(2)) {
                    Some(ns) => ns,
                    None => {
                        return err(&format!(
                            "namespace \"{}\" not found in \"{}\"",
                            arg(2),
                            current_namespace()
                        ))
                    }
                }
            } else {
                current_namespace()
            };
            if ns == "::" {
                return Ok(Value::empty());
            }
            Ok(Value::from(normalize(&tcl_qualifiers(&ns))))
        }
        "children" => {
            if n > 4 {
                return wrong_args("namespace children ?name? ?pattern?");
            }
            let ns = if n >= 3 {
                match find_ns(arg(2)) {
                    Some(ns) => ns,
                    None => {
                        return err(&format!(
                            "namespace \"{}\" not found in \"{}\"",
                            arg(2),
                            current_namespace()
                        ))
                    }
                }
            } else {
                current_namespace()
            };
            let pat = (n == 4).then(|| {
                let p = arg(3);
                if p.starts_with("::") {
                    p.to_string()
                } else if ns == "::" {
                    format!("::{p}")
                } else {
                    format!("{ns}::{p}")
                }
            });
            let kids: Vec<String> = with_ns_state(|s| {
                s.spaces
                    .iter()
                    .filter(|c| normalize(&tcl_qualifiers(c)) == ns && c.as_str() != "::")
                    .cloned()
                    .collect()
            });
            let prefix = if ns == "::" { "::".to_string() } else { format!("{ns}::") };
            let kids: Vec<Value> = with_ns_state(|s| {
                let tails: Vec<String> =
                    kids.iter().map(|k| k[prefix.len()..].to_string()).collect();
                hash_order(&s.ns_table, &prefix, tails)
            })
            .into_iter()
            .map(|t| format!("{prefix}{t}"))
                .filter(|c| pat.as_ref().map(|p| glob_match(p, c, false)).unwrap_or(true))
                .map(Value::from)
                .collect();
            Ok(crate::tcl_list(kids))
        }
        "delete" => {
            for name in &argv[2..] {
                if find_ns(name.as_str()).is_none() {
                    return err(&format!(
                        "unknown namespace \"{}\" in namespace delete command",
                        name.as_str()
                    ));
                }
            }
            for name in &argv[2..] {
                if let Some(ns) = find_ns(name.as_str()) {
                    if ns != "::" {
                        delete_ns(interp, &ns);
                    }
                }
            }
            Ok(Value::empty())
        }
        "which" => {
            let (kind, name) = match n {
                3 => ("-command", arg(2)),
                4 => (arg(2), arg(3)),
                _ => return wrong_args("namespace which ?-command? ?-variable? name"),
            };
            match kind {
                "-command" => Ok(Value::from(
                    resolve_command(interp, name)
                        .map(|k| qualify_key(&k))
                        .unwrap_or_default(),
                )),
                "-variable" => Ok(Value::from(which_variable(interp, name))),
                _ => wrong_args("namespace which ?-command? ?-variable? name"),
            }
        }
        "origin" => {
            if n != 3 {
                return wrong_args("namespace origin name");
            }
            match resolve_command(interp, arg(2)) {
                Some(k) => Ok(Value::from(qualify_key(&original_key(&k)))),
                None => err(&format!(
                    "invalid command name \"{}\"",
                    arg(2)
                )),
            }
        }
        "export" => {
            let cur = current_namespace();
            let mut i = 2;
            if arg(2) == "-clear" {
                with_ns_state(|s| s.exports.remove(&cur));
                i = 3;
            }
            if n == 2 {
                let v = with_ns_state(|s| s.exports.get(&cur).cloned().unwrap_or_default());
                return Ok(crate::tcl_list(v.into_iter().map(Value::from).collect::<Vec<_>>()));
            }
            for p in &argv[i..] {
                if p.as_str().contains("::") {
                    return err(&format!(
                        "invalid export pattern \"{}\": pattern can't specify a namespace",
                        p.as_str()
                    ));
                }
                with_ns_state(|s| {
                    let e = s.exports.entry(cur.clone()).or_default();
                    if !e.iter().any(|x| x == p.as_str()) {
                        e.push(p.as_str().to_string());
                    }
                });
            }
            Ok(Value::empty())
        }
        "import" => import(interp, argv),
        "forget" => {
            let cur = current_namespace();
            for p in &argv[2..] {
                let tail = tcl_tail(p.as_str());
                let keys: Vec<String> = with_ns_state(|s| {
                    s.imports
                        .keys()
                        .filter(|k| {
                            k.strip_prefix(&member_prefix(&cur))
                                .map(|t| !t.contains("::") && glob_match(&tail, t, false))
                                .unwrap_or(false)
                        })
                        .cloned()
                        .collect()
                });
                for k in keys {
                    remove_command_key(interp, &k);
                }
            }
            Ok(Value::empty())
        }
        "ensemble" => ensemble(interp, argv),
        "code" => {
            if n != 3 {
                return wrong_args("namespace code arg");
            }
            if arg(2).starts_with("::namespace inscope ") {
                return Ok(argv[2].clone());
            }
            Ok(crate::tcl_list(vec![
                Value::from("::namespace"),
                Value::from("inscope"),
                Value::from(current_namespace()),
                argv[2].clone(),
            ]))
        }
        "upvar" => {
            if n < 3 || n % 2 == 0 {
                return wrong_args("namespace upvar ns ?otherVar myVar ...?");
            }
            let Some(ns) = find_ns(arg(2)) else {
                return err(&format!(
                    "namespace \"{}\" not found in \"{}\"",
                    arg(2),
                    current_namespace()
                ));
            };
            let mut i = 3;
            while i + 1 < n {
                let other = arg(i);
                let key = if other.starts_with("::") {
                    var_key(other)
                } else {
                    var_key(&format!("{}::{}", if ns == "::" { "" } else { &ns }, other))
                };
                flush_links(interp);
                link_local(interp, arg(i + 1), &key);
                i += 2;
            }
            Ok(Value::empty())
        }
        "path" => {
            let cur = current_namespace();
            if n == 2 {
                let v = with_ns_state(|s| s.paths.get(&cur).cloned().unwrap_or_default());
                return Ok(crate::tcl_list(v.into_iter().map(Value::from).collect::<Vec<_>>()));
            }
            if n != 3 {
                return wrong_args("namespace path ?pathList?");
            }
            let mut list = Vec::new();
            for p in crate::lists::as_list(&argv[2])?.iter() {
                match find_ns(p.as_str()) {
                    Some(ns) => list.push(ns),
                    None => {
                        return err(&format!(
                            "namespace \"{}\" not found in \"{}\"",
                            p.as_str(),
                            cur
                        ))
                    }
                }
            }
            with_ns_state(|s| s.paths.insert(cur.clone(), list));
            refresh(interp);
            Ok(Value::empty())
        }
        other => err(&format!(
            "unknown or ambiguous subcommand \"{other}\": must be children, code, current, delete, ensemble, eval, exists, export, forget, import, inscope, origin, parent, path, qualifiers, tail, unknown, upvar, or which"
        )),
    }
}

/// `namespace which -variable name`: the fully qualified name of the namespace or global
/// variable `name` refers to, or empty.
fn which_variable(interp: &mut Interp, name: &str) -> String {
    let exists = |interp: &mut Interp, key: &str| {
        with_ns_state(|s| s.declared.contains(key))
            || with_var_at(interp, 0, key, |i| i.var_exists(&Value::from(key)))
    };
    if name.contains("::") {
        let key = var_key(name);
        return if exists(interp, &key) {
            qualify_key(&key)
        } else {
            String::new()
        };
    }
    flush_links(interp);
    let cur = current_namespace();
    let key = format!("{}{}", member_prefix(&cur), name);
    if exists(interp, &key) {
        return qualify_key(&key);
    }
    if exists(interp, name) {
        return qualify_key(name);
    }
    String::new()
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

/// The error of setting a qualified variable whose namespace does not exist (Tcl's
/// `can't set "a::x": parent namespace doesn't exist`), if it is one.
pub fn check_var_namespace(name: &str) -> Result<(), Exception> {
    let base = name.split('(').next().unwrap_or(name);
    if !base.contains("::") {
        return Ok(());
    }
    let key = var_key(base);
    let ns = ns_of_key(&key);
    if ns_exists(&ns) {
        return Ok(());
    }
    err(&format!(
        "can't set \"{name}\": parent namespace doesn't exist"
    ))
}

/// Runs [`crate::with_qualified`] for a variable access that may fail, so that the error
/// message names the variable as written (`can't read "::a::x": ...`), not its molt key.
pub fn with_qualified_named(
    interp: &mut Interp,
    name: &Value,
    f: impl FnOnce(&mut Interp, &Value) -> MoltResult,
) -> MoltResult {
    crate::with_qualified(interp, name, f).map_err(|e| {
        let written = name.as_str();
        let key = var_key(written);
        let msg = e.value().as_str().to_string();
        let from = format!("\"{key}\"");
        if key == written || e.code() != ResultCode::Error || !msg.contains(&from) {
            return e;
        }
        let msg = msg.replacen(&from, &format!("\"{written}\""), 1);
        Exception::molt_err2(
            e.error_data()
                .map(|d| d.error_code())
                .unwrap_or_else(|| Value::from("NONE")),
            Value::from(msg),
        )
    })
}

/// Whether the current scope is the frame of a `namespace eval` body (where `global` does
/// nothing and there are no local variables, as in Tcl).
pub fn in_namespace_eval_frame(interp: &Interp) -> bool {
    let level = interp.scope_level();
    with_ns_state(|s| s.eval_levels.last() == Some(&level))
}

/// `info locals`: the local variables of the current frame, less those linked to other
/// variables (`variable`, `upvar` with another name); none in a `namespace eval` body.
pub(super) fn local_names(interp: &Interp) -> Vec<String> {
    if in_namespace_eval_frame(interp) {
        return Vec::new();
    }
    let linked: Vec<String> = current_links(interp)
        .into_iter()
        .map(|(l, _, _)| l)
        .collect();
    interp
        .vars_in_local_scope()
        .iter()
        .map(|v| v.as_str().to_string())
        .filter(|n| !n.contains("::") && !linked.contains(n))
        .collect()
}

/// `info vars`: the names visible in the current frame — in a `namespace eval` body those
/// of the namespace's variables too (declared ones included), as in Tcl.
pub(super) fn visible_var_names(interp: &Interp) -> Vec<String> {
    let mut names: Vec<String> = interp
        .vars_in_scope()
        .iter()
        .map(|v| v.as_str().to_string())
        .filter(|n| !n.contains("::"))
        .collect();
    if in_namespace_eval_frame(interp) {
        for t in ns_var_tails(interp, &current_namespace()) {
            if !names.contains(&t) {
                names.push(t);
            }
        }
    }
    names
}

/// Sets one option of an ensemble (`-map`, `-subcommands`, `-prefixes`, `-parameters`,
/// `-unknown`).
fn ensemble_option(ens: &mut Ensemble, opt: &str, v: &Value) -> Result<(), Exception> {
    match opt {
        "-map" => {
            let l = crate::lists::as_list(v)?;
            if l.len() % 2 != 0 {
                return err("missing value to go with key");
            }
            // A target's command is qualified with the namespace current now, as Tcl does.
            let cur = current_namespace();
            let mut m: Vec<(String, Value)> = Vec::new();
            for pair in l.chunks(2) {
                let mut words = crate::lists::as_list(&pair[1])?.to_vec();
                if let Some(w) = words.first_mut() {
                    if !w.as_str().starts_with("::") {
                        *w = Value::from(join(&cur, w.as_str()));
                    }
                }
                let k = pair[0].as_str().to_string();
                let v = crate::tcl_list(words);
                match m.iter_mut().find(|(mk, _)| *mk == k) {
                    Some(e) => e.1 = v,
                    None => m.push((k, v)),
                }
            }
            ens.map = (!m.is_empty()).then_some(m);
        }
        "-subcommands" => {
            let l = crate::lists::as_list(v)?;
            ens.subcommands =
                (!l.is_empty()).then(|| l.iter().map(|s| s.as_str().to_string()).collect());
        }
        "-prefixes" => {
            ens.prefixes = match v.as_str() {
                "1" | "true" | "yes" | "on" => true,
                "0" | "false" | "no" | "off" => false,
                other => {
                    return err(&format!(
                        "expected boolean value but got \"{other}\""
                    ))
                }
            }
        }
        "-parameters" => ens.parameters = v.clone(),
        "-unknown" => ens.unknown = v.clone(),
        _ => {
            return err(&format!(
                "bad option \"{opt}\": must be -command, -map, -parameters, -prefixes, -subcommands, or -unknown"
            ))
        }
    }
    Ok(())
}

/// Registers `::dict`, `::break`, `::continue` and `::throw`, the global commands that
/// [`crate::install`] does not register itself under their `::` names (molt's own
/// `break`, `continue` and `throw` are private to molt, so these are equivalents).
pub fn install_qualified_builtins(interp: &mut Interp) {
    fn brk(_: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
        if argv.len() != 1 {
            return wrong_args("break");
        }
        Err(Exception::molt_break())
    }
    fn cont(_: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
        if argv.len() != 1 {
            return wrong_args("continue");
        }
        Err(Exception::molt_continue())
    }
    fn throw(_: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
        if argv.len() != 3 {
            return wrong_args("throw type message");
        }
        Err(Exception::molt_err2(argv[1].clone(), argv[2].clone()))
    }
    interp.add_command("::break", brk);
    interp.add_command("::continue", cont);
    interp.add_command("::throw", throw);
    if interp.has_command("dict") {
        interp.add_command("::dict", cmd_dict);
    }
}

/// Records that the namespace variable `key` (a molt key, array index dropped) exists now,
/// for the order `info vars` lists a namespace's variables in.
pub fn note_ns_var(key: &str) {
    let base = key.split('(').next().unwrap_or(key);
    if !base.contains("::") {
        return;
    }
    with_ns_state(|s| s.var_table.created(base));
}

/// Records that the namespace variable `key` was unset.
pub fn forget_ns_var(key: &str) {
    if !key.contains("::") || key.contains('(') {
        return;
    }
    with_ns_state(|s| {
        s.var_table.deleted(key);
        s.declared.remove(key);
    });
}

/// In a `namespace eval` body, the variables created since the body began (neither
/// globals nor known namespace variables) are namespace variables: links to them are
/// added so that the namespace variable is up to date before a procedure call or a
/// qualified access (see [`flush_links`]).
pub fn adopt_namespace_locals(interp: &mut Interp) {
    if !in_namespace_eval_frame(interp) {
        return;
    }
    let ns = current_namespace();
    let linked: Vec<String> = current_links(interp)
        .into_iter()
        .map(|(l, _, _)| l)
        .collect();
    let created: Vec<String> = interp
        .vars_in_local_scope()
        .iter()
        .map(|v| v.as_str().to_string())
        .filter(|n| !linked.contains(n))
        .collect();
    if created.is_empty() {
        return;
    }
    let level = interp.scope_level();
    let mut created = created;
    created.sort();
    for n in &created {
        note_ns_var(&format!("{}{}", member_prefix(&ns), n));
    }
    STATE.with(|st| {
        if let Some(f) = st.borrow_mut().frames.last_mut() {
            if f.real == level {
                for n in created {
                    let key = format!("{}{}", member_prefix(&ns), n);
                    f.links.push((n, 0, key));
                }
            }
        }
    });
}

#[cfg(test)]
mod tests {
    use super::{normalize, tcl_qualifiers, tcl_tail};

    fn run(script: &str) -> String {
        crate::run_for_test(script)
    }

    #[test]
    fn qualifiers_and_tails_match_tclsh() {
        // Verified with tclsh 8.6.13.
        for (name, q, t) in [
            ("::a::b::c", "::a::b", "c"),
            ("a::b", "a", "b"),
            ("::a", "", "a"),
            ("::", "", ""),
            ("a:::b::c", "a:::b", "c"),
            ("::a::b::", "::a::b", ""),
            ("path", "", "path"),
        ] {
            assert_eq!(tcl_qualifiers(name), q, "{name}");
            assert_eq!(tcl_tail(name), t, "{name}");
        }
        assert_eq!(normalize("::a:::b::"), "::a::b");
        assert_eq!(normalize("::"), "::");
    }

    #[test]
    fn commands_resolve_in_the_namespace_then_globally() {
        assert_eq!(
            run("proc h {} {return g}; namespace eval n {proc h {} {return n}; proc r {} {h}}; list [n::r] [h]"),
            "n g"
        );
        assert_eq!(
            run("namespace eval n {variable v 1; proc p {} {variable v; incr v}}; n::p; set n::v"),
            "2"
        );
        assert_eq!(run("namespace eval n {namespace current}"), "::n");
        assert_eq!(
            run("namespace delete nosuch"),
            "ERR unknown namespace \"nosuch\" in namespace delete command"
        );
    }
}
