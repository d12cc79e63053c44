//! Shared helpers for the VFleet benchmark binaries.

use vfleet::tfun::TransferFunction;

/// CPU seconds (user + system) used by the whole process so far.
pub fn cpu_seconds() -> f64 {
    // SAFETY: getrusage only writes into the zeroed struct we pass.
    let mut u: libc::rusage = unsafe { std::mem::zeroed() };
    unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut u) };
    let tv = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    tv(u.ru_utime) + tv(u.ru_stime)
}

/// CPU seconds the machine's hypervisor has taken from this machine's processors so far
/// (the `steal` column of `/proc/stat`'s total line), and the number of processors that
/// total is over; `None` where that is not known (not Linux, or no such column). On a
/// shared virtual machine a benchmark whose run saw much steal timed the host's other
/// tenants as much as itself.
pub fn steal_seconds() -> Option<(f64, usize)> {
    let stat = std::fs::read_to_string("/proc/stat").ok()?;
    let line = stat.lines().find(|l| l.starts_with("cpu "))?;
    let cpus = stat
        .lines()
        .filter(|l| {
            l.strip_prefix("cpu")
                .is_some_and(|r| r.starts_with(|c: char| c.is_ascii_digit()))
        })
        .count();
    // cpu user nice system idle iowait irq softirq steal …, in clock ticks.
    let ticks: f64 = line.split_whitespace().nth(8)?.parse().ok()?;
    // SAFETY: sysconf only reads a configuration value.
    let hz = unsafe { libc::sysconf(libc::_SC_CLK_TCK) };
    (hz > 0 && cpus > 0).then(|| (ticks / hz as f64, cpus))
}

/// A line saying how much CPU the hypervisor took during a run that began when
/// [`steal_seconds`] read `before` and lasted `wall` seconds, as a share of the
/// processors' time; with a warning from 5 % on, since the times printed then measure the
/// host's load as much as the code. Empty where steal is not known.
pub fn steal_line(before: Option<(f64, usize)>, wall: f64) -> String {
    let (Some((b, cpus)), Some((a, _))) = (before, steal_seconds()) else {
        return String::new();
    };
    let share = 100.0 * (a - b) / (wall * cpus as f64).max(1e-9);
    let warn = if share >= 5.0 {
        ": the host was busy, these times are not worth comparing"
    } else {
        ""
    };
    format!("host steal during the run: {share:.1} % of the processors' time{warn}")
}

/// The median of `v` (the upper one for an even count); `v` must not be empty.
pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

/// The transfer function of the synthetic benchmark volumes: a ramp table (values below
/// 40 clear) plus a BoundBox.
pub fn synthetic_tfun() -> TransferFunction {
    let t = vfleet::demo::ramp_table(40, 160, 4);
    TransferFunction::sum_of([TransferFunction::Table(t), TransferFunction::BoundBox])
}

/// The largest difference of any channel of any pixel between two images of one size.
pub fn max_channel_difference(a: &vfleet::image::Image, b: &vfleet::image::Image) -> u8 {
    a.pixels
        .iter()
        .zip(&b.pixels)
        .flat_map(|(p, q)| (0..4).map(move |c| p.0[c].abs_diff(q.0[c])))
        .max()
        .unwrap_or(0)
}

/// A renderer tree of `procs` ray casters (0: local mode) on `threads` threads, quiet,
/// holding `vol` with [`synthetic_tfun`], default settings and the default camera at
/// `size × size` pixels.
pub fn synthetic_renderer(
    vol: &std::sync::Arc<vfleet::volume::DataVolume>,
    procs: usize,
    threads: usize,
    size: usize,
) -> std::io::Result<vfleet_actors::LocalRenderer> {
    synthetic_renderer_logged(vol, procs, threads, size, None)
}

/// [`synthetic_renderer`], copying every log line (those of other MPI ranks too) to `tap`.
pub fn synthetic_renderer_logged(
    vol: &std::sync::Arc<vfleet::volume::DataVolume>,
    procs: usize,
    threads: usize,
    size: usize,
    tap: Option<crossbeam_channel::Sender<String>>,
) -> std::io::Result<vfleet_actors::LocalRenderer> {
    let mut r = vfleet_actors::LocalRenderer::start(vfleet_actors::RendererConfig {
        threads,
        quiet: true,
        procs,
        log_tap: tap,
        ..Default::default()
    })?;
    r.set_volume(0, vol.clone());
    r.set_transfer_function(synthetic_tfun());
    r.set_settings(vfleet::render::RenderSettings::default());
    let camera = vfleet::camera::Camera::for_bbox(&vfleet::grid::BBox::UNIT);
    r.set_view(vfleet::render::View::new(camera, size, size));
    Ok(r)
}

/// What the `pipeline:` log lines of a split tree's frames say (see the compositor module
/// of vfleet-actors): per ray caster (`raycaster i/N`, in order) its busy (tracing) wall
/// time in each frame, in seconds, and over all compositors the tiles that passed them and
/// those stopped early by occlusion.
#[derive(Clone, Debug, Default)]
pub struct PipelineLog {
    /// `(ray caster, busy seconds of each frame, in order)`.
    pub busy: Vec<(String, Vec<f64>)>,
    /// `(ray caster, CPU seconds (user + system) of its process while it traced, each
    /// frame)`, from the `render complete` lines: with one ray caster per rank, what it
    /// got of the processor in its busy time.
    pub cpu: Vec<(String, Vec<f64>)>,
    /// Tiles that entered a compositor, over all compositors and frames.
    pub tiles: usize,
    /// Of those, the tiles stopped early (not sent to the part behind).
    pub stopped: usize,
    /// Visits of a compositor's child that a tile outside the child's rows saved (over
    /// all compositors and frames).
    pub passed_by: usize,
}

impl PipelineLog {
    /// Reads the `pipeline:` lines among `lines` (with or without a `[rank r] ` prefix).
    pub fn read<'a>(lines: impl IntoIterator<Item = &'a str>) -> PipelineLog {
        let mut out = PipelineLog::default();
        for line in lines {
            if let Some(at) = line.find("] render complete: ") {
                let who = line[..at].rsplit('[').next().unwrap_or("").to_string();
                let secs: f64 = line[at + "] render complete: ".len()..]
                    .split_whitespace()
                    .filter_map(|w| w.trim_end_matches(['u', 's']).parse::<f64>().ok())
                    .sum();
                match out.cpu.iter_mut().find(|(w, _)| *w == who) {
                    Some((_, v)) => v.push(secs),
                    None => out.cpu.push((who, vec![secs])),
                }
                continue;
            }
            let Some(at) = line.find("] pipeline: ") else {
                continue;
            };
            let who = line[..at].rsplit('[').next().unwrap_or("").to_string();
            let rest = &line[at + "] pipeline: ".len()..];
            let word = |i: usize| rest.split([' ', ',']).filter(|s| !s.is_empty()).nth(i);
            if who.starts_with("raycaster") {
                // `T tiles traced, busy 0.123WC`
                let busy = word(4)
                    .and_then(|w| w.trim_end_matches("WC").parse::<f64>().ok())
                    .unwrap_or(0.0);
                match out.busy.iter_mut().find(|(w, _)| *w == who) {
                    Some((_, v)) => v.push(busy),
                    None => out.busy.push((who, vec![busy])),
                }
            } else {
                // `T tiles, S stopped early, P child visits passed by`
                out.tiles += word(0).and_then(|w| w.parse::<usize>().ok()).unwrap_or(0);
                out.stopped += word(2).and_then(|w| w.parse::<usize>().ok()).unwrap_or(0);
                out.passed_by += word(5).and_then(|w| w.parse::<usize>().ok()).unwrap_or(0);
            }
        }
        let leaf = |w: &String| {
            w.split([' ', '/'])
                .nth(1)
                .and_then(|i| i.parse::<usize>().ok())
                .unwrap_or(0)
        };
        out.busy.sort_by_key(|(w, _)| leaf(w));
        out.cpu.sort_by_key(|(w, _)| leaf(w));
        out
    }
}

#[cfg(feature = "volpack")]
pub mod volpack;

/// The reference's synthetic 256³ float volume ([`vfleet::demo::synth256`]).
pub fn synth256() -> vfleet::volume::DataVolume {
    vfleet::demo::synth256::synth256()
}
