//! How many ray casters this machine can run in one process.
//!
//! Every ray caster of a tree keeps a thread of its own (its engine, see
//! [`crate::raycaster`]), so `-n N` needs about `N` threads beside the few the program
//! always has. The kernel refuses a thread past the first of these limits to bind:
//!
//! * `vm.max_map_count`: each thread takes [`MAPS_PER_THREAD`] memory maps (its stack and
//!   guard page, and the signal stack and guard page Rust gives every thread);
//! * `kernel.threads-max`, less the tasks already running on the machine;
//! * the process limit (`ulimit -u`, `RLIMIT_NPROC`), less this process's threads (the
//!   other processes of the user count too; they are not counted here);
//! * the cgroup's `pids.max`, less its `pids.current`.
//!
//! [`max_ray_casters`] reads them (each that cannot be read is left out) and keeps
//! [`RESERVE_THREADS`] threads, and the tracing pool, aside.

/// Memory maps one thread takes (stack, its guard page, signal stack, its guard page).
pub const MAPS_PER_THREAD: u64 = 4;

/// Threads kept aside for the rest of the program (Tcl, actors, logger, GUI, progress).
pub const RESERVE_THREADS: u64 = 64;

/// The most ray casters the machine can run, whatever it says: a tree that large is far
/// past any use (each caster renders a piece of the volume).
pub const HARD_MAX: usize = 1 << 16;

/// The largest `-n` this machine can run, and which limit sets it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RayCasterLimit {
    /// The most ray casters (at least 1).
    pub max: usize,
    /// The limit that binds, in words (for instance `vm.max_map_count = 65530`).
    pub reason: String,
}

/// The most ray casters a tree in this process can have (see the module doc), with a
/// tracing pool of `pool_threads` threads (0: one per core).
pub fn max_ray_casters(pool_threads: usize) -> RayCasterLimit {
    let pool = if pool_threads == 0 {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    } else {
        pool_threads
    } as u64;
    let aside = RESERVE_THREADS + pool;
    let mut best = RayCasterLimit {
        max: HARD_MAX,
        reason: format!("VFleet's own limit of {HARD_MAX}"),
    };
    let mut consider = |threads: u64, reason: String| {
        let n = threads.saturating_sub(aside).max(1);
        if n < best.max as u64 {
            best = RayCasterLimit {
                max: n as usize,
                reason,
            };
        }
    };
    if let Some(maps) = read_number("/proc/sys/vm/max_map_count") {
        let used = std::fs::read_to_string("/proc/self/maps").map_or(0, |m| m.lines().count());
        consider(
            maps.saturating_sub(used as u64) / MAPS_PER_THREAD,
            format!("vm.max_map_count = {maps}, {MAPS_PER_THREAD} memory maps per thread"),
        );
    }
    if let Some(max) = read_number("/proc/sys/kernel/threads-max") {
        // The fourth field of /proc/loadavg is `running/total` tasks.
        let tasks = std::fs::read_to_string("/proc/loadavg")
            .ok()
            .and_then(|l| l.split_whitespace().nth(3)?.split('/').nth(1)?.parse().ok())
            .unwrap_or(0u64);
        consider(
            max.saturating_sub(tasks),
            format!("kernel.threads-max = {max}, {tasks} tasks running"),
        );
    }
    if let Some(nproc) = nproc_limit() {
        consider(
            nproc.saturating_sub(own_threads()),
            format!("the process limit (ulimit -u) of {nproc}"),
        );
    }
    if let Some((max, current)) = cgroup_pids() {
        consider(
            max.saturating_sub(current),
            format!("the cgroup's pids.max = {max}, {current} in use"),
        );
    }
    best
}

/// A whole number read from a one-line file.
fn read_number(path: &str) -> Option<u64> {
    std::fs::read_to_string(path).ok()?.trim().parse().ok()
}

/// The soft `RLIMIT_NPROC`, unless unlimited.
fn nproc_limit() -> Option<u64> {
    // SAFETY: getrlimit(2) writes the struct we pass and nothing else.
    let mut r: libc::rlimit = unsafe { std::mem::zeroed() };
    if unsafe { libc::getrlimit(libc::RLIMIT_NPROC, &mut r) } != 0 {
        return None;
    }
    (r.rlim_cur != libc::RLIM_INFINITY).then_some(r.rlim_cur)
}

/// This process's threads now.
fn own_threads() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find_map(|l| l.strip_prefix("Threads:"))
                .and_then(|n| n.trim().parse().ok())
        })
        .unwrap_or(1)
}

/// The `pids.max` and `pids.current` of this process's cgroup (v2, or v1's pids
/// controller), when it has a finite one.
fn cgroup_pids() -> Option<(u64, u64)> {
    let groups = std::fs::read_to_string("/proc/self/cgroup").ok()?;
    for line in groups.lines() {
        let mut f = line.splitn(3, ':');
        let (_, controllers, path) = (f.next()?, f.next()?, f.next()?);
        let dir = match controllers {
            "" => format!("/sys/fs/cgroup{path}"),
            c if c.split(',').any(|c| c == "pids") => format!("/sys/fs/cgroup/pids{path}"),
            _ => continue,
        };
        let max = read_number(&format!("{dir}/pids.max"));
        let current = read_number(&format!("{dir}/pids.current"));
        if let (Some(max), Some(current)) = (max, current) {
            return Some((max, current));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_limit_is_positive_and_named() {
        let l = max_ray_casters(2);
        assert!(l.max >= 1 && l.max <= HARD_MAX, "{l:?}");
        assert!(!l.reason.is_empty());
        // A larger pool leaves no more room.
        assert!(max_ray_casters(64).max <= l.max.max(1));
    }
}
