//! The Session: the "user interface" state of a VFleet run, held by the interpreter as
//! its context (the original's main window and dialogs).
//!
//! It owns the list of data volumes (1-based in Tcl, as `replace_data` counts), the
//! transfer function, the camera and camera list, the model orientation, the render
//! settings, the image size and the last image, and it talks to the root renderer only
//! through messages ([`LocalRenderer`]).

use glam::Vec3;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Duration;
use vfleet::camera::{Camera, Orientation};
use vfleet::grid::BBox;
use vfleet::image::{Image, ImageFormat};
use vfleet::primitives::{Primitive, PrimitiveError, PrimitiveId, Primitives};
use vfleet::render::{RenderSettings, View};
use vfleet::slice::{SliceAxis, SliceMode};
use vfleet::tfun::TransferFunction;
use vfleet::volume::{DataVolume, VolumeInfo};
use vfleet_actors::local::RenderError;
use vfleet_actors::{LocalRenderer, RendererConfig};

mod remote;

/// How long `render` waits for the renderer before giving up, unless
/// `VFLEET_RENDER_TIMEOUT` (seconds) says otherwise (see [`render_timeout`]).
pub const RENDER_TIMEOUT: Duration = Duration::from_secs(600);

/// How long `render` (and a remote read) waits: `VFLEET_RENDER_TIMEOUT` seconds if set to
/// a positive number, else [`RENDER_TIMEOUT`].
pub fn render_timeout() -> Duration {
    std::env::var("VFLEET_RENDER_TIMEOUT")
        .ok()
        .and_then(|s| s.parse::<f64>().ok())
        .filter(|s| *s > 0.0)
        .map_or(RENDER_TIMEOUT, Duration::from_secs_f64)
}

/// Why a session operation failed; the Display text is the Tcl error message.
#[derive(Debug, thiserror::Error)]
pub enum SessionError {
    /// `load_data` / `replace_data` failed.
    #[error("Data load failed on {name}: {reason}")]
    DataLoad {
        /// The file as the user named it.
        name: String,
        /// What went wrong.
        reason: String,
    },
    /// `load_remote_data` / `replace_remote_data` failed: the original's message, with
    /// the reason when there is one beyond local mode.
    #[error("Remote data {verb} failed on {name}{}", reason.as_ref().map(|r| format!(": {r}")).unwrap_or_default())]
    RemoteLoad {
        /// `load` or `replace`.
        verb: &'static str,
        /// The path as the user gave it.
        name: String,
        /// What went wrong (`None` in local mode, where it always fails).
        reason: Option<String>,
    },
    /// `load_tfun` failed.
    #[error("tfun load failed on {name}: {reason}")]
    TfunLoad {
        /// The file as the user named it.
        name: String,
        /// What went wrong.
        reason: String,
    },
    /// A render was asked for with nothing to render.
    #[error("cannot render: {0}")]
    NotReady(&'static str),
    /// The renderer failed.
    #[error("render failed: {0}")]
    Render(#[from] RenderError),
    /// The render was interrupted (Ctrl-C); the partial image is kept as the last image.
    #[error("render aborted")]
    Aborted,
    /// `save_image` with no image yet.
    #[error("No image to save!")]
    NoImage,
    /// Writing an image failed; the message names the file.
    #[error("{0}")]
    Save(String),
    /// `save_slice` could not compute the slice.
    #[error("cannot make slice: {0}")]
    Slice(String),
}

/// The file format chosen in *Open Data File* (`load_data -format`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum DataFormat {
    /// Whatever the file's signature says (HDF4 or HDF5): the scripted default.
    #[default]
    Auto,
    /// HDF4 only.
    Hdf4,
    /// HDF5 only.
    Hdf5,
    /// A headerless array, laid out as [`LoadOptions::raw`] says.
    Raw,
}

impl DataFormat {
    /// The container an explicit HDF choice requires.
    fn container(self) -> Option<vfleet::volume::FileFormat> {
        match self {
            DataFormat::Hdf4 => Some(vfleet::volume::FileFormat::Hdf4),
            DataFormat::Hdf5 => Some(vfleet::volume::FileFormat::Hdf5),
            _ => None,
        }
    }
}

/// The choices of the *Open Data File* dialog beyond the file name.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LoadOptions {
    /// The format (default: by signature).
    pub format: DataFormat,
    /// The raw layout, for [`DataFormat::Raw`].
    pub raw: Option<vfleet::volume::raw::RawSpec>,
    /// Physical X, Y, Z lengths (world units): the box `[−X/2, X/2] × …` (semantics §3.4).
    /// Only the first volume may choose them; a later one must give the first one's.
    /// `None`: the unit cube for the first volume, the first one's box for the others.
    pub lengths: Option<Vec3>,
}

/// The state of one VFleet session.
pub struct Session {
    renderer: LocalRenderer,
    volumes: Vec<Arc<DataVolume>>,
    infos: Vec<VolumeInfo>,
    tfun: Option<TransferFunction>,
    tfun_dirty: bool,
    /// The current camera (already quantised as the Camera Controls dialog would).
    pub camera: Camera,
    camera_from_data: bool,
    /// Cameras appended with `camera add_cam_to_list`.
    pub camera_list: Vec<Camera>,
    /// The model rotation `M` (object → world).
    pub orientation: Orientation,
    /// Options, quality and opacity scale.
    pub settings: RenderSettings,
    /// The geometric primitives drawn with the volume (`geometry`).
    primitives: Arc<Primitives>,
    /// Image size in pixels (width, height).
    pub size: (usize, usize),
    last_image: Option<Image>,
    /// The image type chosen with `set_image_type`, if any; see [`Session::format_for`].
    pub image_type: Option<ImageFormat>,
    /// `set_control progress` and the frame count it reports.
    pub progress: crate::progress::Progress,
    /// `-n N` with N > 0 (distributed mode); without it, local mode.
    #[cfg_attr(not(feature = "mpi"), allow(dead_code))]
    distributed: bool,
    /// `-n N` as given (0: local mode).
    procs: usize,
    /// Counts the images made by `render` (aborted ones too), so that a client can tell
    /// a new last image from the one it has.
    image_serial: u64,
    /// How long the last `render` took, from the request to the image.
    render_time: Option<Duration>,
    /// Whether the last `render` was aborted (its partial image is the last image).
    last_aborted: bool,
    /// The last drag preview (`render_preview`), until a client takes it.
    preview: Option<Image>,
    /// Told after every `render` (see [`Session::set_render_observer`]).
    render_observer: Option<RenderObserver>,
}

/// What [`Session::set_render_observer`] takes: called with the session after a render.
pub type RenderObserver = Box<dyn Fn(&Session)>;

impl Session {
    /// A session with the start-up defaults (semantics Appendix B) and its renderer.
    pub fn new(config: RendererConfig) -> std::io::Result<Self> {
        let distributed = config.procs > 0;
        let procs = config.procs;
        let renderer = LocalRenderer::start(config)?;
        // The prompt and the script runner wait for this logger before they print.
        crate::progress::set_log_flusher(Box::new(renderer.log_flusher()));
        Ok(Session {
            distributed,
            procs,
            image_serial: 0,
            render_time: None,
            last_aborted: false,
            preview: None,
            render_observer: None,
            renderer,
            volumes: Vec::new(),
            infos: Vec::new(),
            tfun: None,
            tfun_dirty: true,
            camera: Camera::default(),
            camera_from_data: false,
            camera_list: Vec::new(),
            orientation: Orientation::default(),
            settings: RenderSettings::default(),
            primitives: Arc::new(Primitives::new()),
            size: (300, 300),
            last_image: None,
            image_type: None,
            progress: Default::default(),
        })
    }

    /// Stops the renderer tree (its threads end); the session renders no more.
    pub fn shutdown(&mut self) {
        self.renderer.shutdown();
        crate::progress::drain_log();
    }

    /// Logs a line from the user interface.
    pub fn log(&self, text: impl Into<String>) {
        self.renderer.log(text);
    }

    /// The loaded data volumes, in list order.
    pub fn volumes(&self) -> &[Arc<DataVolume>] {
        &self.volumes
    }

    /// What was read for each volume (file, type, range, strings), in list order.
    pub fn infos(&self) -> &[VolumeInfo] {
        &self.infos
    }

    /// Removes volume `index` (0-based). Later volumes move up one place; indices of Table
    /// nodes past the new end reset to 0; removing the last volume discards the transfer
    /// function too (semantics §3.6).
    pub fn free_data(&mut self, index: usize) -> Result<(), String> {
        if index >= self.volumes.len() {
            return Err(format!(
                "no data volume {} ({} loaded)",
                index + 1,
                self.volumes.len()
            ));
        }
        let v = self.volumes.remove(index);
        self.infos.remove(index);
        self.renderer.free_volume(index);
        if self.volumes.is_empty() {
            self.tfun = None;
        } else if let Some(tf) = self.tfun.as_mut() {
            tf.reset_stale_indices(self.volumes.len());
        }
        self.tfun_dirty = true;
        self.log(format!("Freed data volume {}", v.name));
        Ok(())
    }

    /// Writes the transfer function to `file` in the `.tfn` format (whole tree).
    pub fn save_tfun(&self, file: &str) -> Result<(), String> {
        let tf = self.tfun.as_ref().ok_or("no transfer function loaded")?;
        vfleet::tfun::save_tfn(Path::new(file), tf).map_err(|e| e.to_string())?;
        self.log(format!("Tfun saved to {file}"));
        Ok(())
    }

    /// The geometric primitives, in order of creation.
    pub fn primitives(&self) -> &Primitives {
        &self.primitives
    }

    /// Adds a geometric primitive (checked); its id.
    pub fn add_primitive(&mut self, p: Primitive) -> Result<PrimitiveId, PrimitiveError> {
        Arc::make_mut(&mut self.primitives).add(p)
    }

    /// Removes primitive `id`; whether there was one.
    pub fn delete_primitive(&mut self, id: PrimitiveId) -> bool {
        self.primitives.get(id).is_some() && Arc::make_mut(&mut self.primitives).remove(id)
    }

    /// Removes every primitive.
    pub fn clear_primitives(&mut self) {
        if !self.primitives.is_empty() {
            Arc::make_mut(&mut self.primitives).clear();
        }
    }

    /// Writes the script that recreates the primitives to `file`, atomically (a temporary
    /// file beside it, then a rename; an existing file keeps its mode).
    pub fn save_primitives(&self, file: &str) -> Result<(), String> {
        let text = vfleet::primitives::script(&self.primitives);
        vfleet::atomic::write_atomically(Path::new(file), text.as_bytes())
            .map_err(|e| format!("cannot write {file}: {e}"))?;
        self.log(format!("Geometry saved to {file}"));
        Ok(())
    }

    /// The current transfer function, if any.
    pub fn tfun(&self) -> Option<&TransferFunction> {
        self.tfun.as_ref()
    }

    /// The transfer function for editing (the editor's *Set*, *Add*, *Delete*): any
    /// access through here sets the "transfer function changed" flag (semantics §10.1), so
    /// the next render rebuilds the sample volume from the edited tree.
    pub fn tfun_mut(&mut self) -> Option<&mut TransferFunction> {
        self.tfun_dirty = true;
        self.tfun.as_mut()
    }

    /// Replaces the whole transfer function (`None` discards it), setting the "changed"
    /// flag. Fails when no data volume is loaded: a transfer function is only possible
    /// after a data volume (semantics §10.2).
    pub fn set_tfun(&mut self, tfun: Option<TransferFunction>) -> Result<(), SessionError> {
        if tfun.is_some() && self.volumes.is_empty() {
            return Err(SessionError::NotReady("no data volume loaded"));
        }
        self.tfun = tfun;
        self.tfun_dirty = true;
        Ok(())
    }

    /// The most recent image.
    pub fn last_image(&self) -> Option<&Image> {
        self.last_image.as_ref()
    }

    /// Loads `file` as a data volume at 0-based position `which` (`None`, or a position at
    /// or past the end, appends — `replace_data 0 f` appends too, quirk C-20 kept), with
    /// the box rule of semantics §3.4: the first volume gets the unit cube, every later one
    /// the first one's box, and all must share dims.
    pub fn load_data(&mut self, file: &str, which: Option<usize>) -> Result<(), SessionError> {
        self.load_data_with(file, which, &LoadOptions::default())
    }

    /// [`Session::load_data`] with the choices of the original's *Open Data File* dialog
    /// ([`LoadOptions`]): the file format, the raw layout, and the physical lengths.
    pub fn load_data_with(
        &mut self,
        file: &str,
        which: Option<usize>,
        options: &LoadOptions,
    ) -> Result<(), SessionError> {
        let fail = |reason: String| SessionError::DataLoad {
            name: file.to_string(),
            reason,
        };
        if file.ends_with('/') {
            return Err(fail(format!("{file} not a valid datafile!")));
        }
        let name = Path::new(file)
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        self.log(format!("Loading {name}..."));
        let first = match which {
            Some(0) if self.volumes.len() == 1 => None,
            _ => self.volumes.first(),
        };
        let bbox = match (options.lengths, first) {
            (None, Some(v)) => v.grid.bbox,
            (None, None) => BBox::UNIT,
            (Some(l), _) => {
                if !(l.is_finite() && l.min_element() > 0.0) {
                    return Err(fail(format!(
                        "physical lengths must be positive numbers, not {} {} {}",
                        l.x, l.y, l.z
                    )));
                }
                BBox::new(-l / 2.0, l / 2.0)
            }
        };
        if let (Some(f), Some(l)) = (first, options.lengths) {
            if f.grid.bbox != bbox {
                let e = f.grid.bbox.max - f.grid.bbox.min;
                return Err(fail(format!(
                    "incommensurate with the loaded data: physical lengths {} {} {}, the first volume has {} {} {}",
                    l.x, l.y, l.z, e.x, e.y, e.z
                )));
            }
        }
        let path = Path::new(file);
        let loaded = match (&options.format, &options.raw) {
            (DataFormat::Raw, Some(spec)) => vfleet::volume::load_raw(path, spec, bbox),
            (DataFormat::Raw, None) => {
                return Err(fail(
                    "a raw file needs its dimensions and number type".into(),
                ))
            }
            (_, _) => vfleet::volume::load_with_bbox(path, bbox),
        };
        let (vol, info) = loaded.map_err(|e| fail(e.to_string()))?;
        if let Some(want) = options.format.container() {
            if want != info.format {
                let name = |f| match f {
                    vfleet::volume::FileFormat::Hdf4 => "HDF4",
                    vfleet::volume::FileFormat::Hdf5 => "HDF5",
                    vfleet::volume::FileFormat::Raw => "raw",
                };
                return Err(fail(format!(
                    "not an {} file (it is {})",
                    name(want),
                    name(info.format)
                )));
            }
        }
        let replacing = which.filter(|&w| w < self.volumes.len());
        self.check_commensurate(&vol, replacing).map_err(fail)?;
        self.store_volume(Arc::new(vol), info, replacing, &name);
        Ok(())
    }

    /// Whether `vol` may join the loaded volumes (at `replacing`, or appended): every
    /// volume must share the first one's grid, unless it replaces the only one.
    pub(crate) fn check_commensurate(
        &self,
        vol: &DataVolume,
        replacing: Option<usize>,
    ) -> Result<(), String> {
        let reference = match replacing {
            Some(0) if self.volumes.len() == 1 => None,
            _ => self.volumes.first(),
        };
        match reference {
            Some(first) if first.grid != vol.grid => Err(format!(
                "incommensurate with the loaded data: {:?} voxels, first volume has {:?}",
                vol.dims(),
                first.dims()
            )),
            _ => Ok(()),
        }
    }

    /// Puts a loaded volume at `replacing` (0-based) or appends it, sends it to the
    /// renderer, takes the first volume's box for the camera, and marks the transfer
    /// function for sending again; logs `Dataset NAME loaded`.
    fn store_volume(
        &mut self,
        vol: Arc<DataVolume>,
        info: VolumeInfo,
        replacing: Option<usize>,
        name: &str,
    ) {
        let slot = replacing.unwrap_or(self.volumes.len());
        self.renderer.set_volume(slot, vol.clone());
        self.record_volume(vol, info, replacing, name);
    }

    /// [`Session::store_volume`] of a volume the renderer already has at its slot.
    pub(crate) fn record_volume(
        &mut self,
        vol: Arc<DataVolume>,
        info: VolumeInfo,
        replacing: Option<usize>,
        name: &str,
    ) {
        if info.other_datasets > 0 {
            // The original read the first volume and ignored the rest without a word
            // (semantics §3.6): the same volume is loaded, and the user is told.
            let n = info.other_datasets;
            self.log(format!(
                "{name} holds {} volumes; the first, \"{}\", is loaded and the other {n} {} ignored, as the original did",
                n + 1,
                info.dataset,
                if n == 1 { "is" } else { "are" }
            ));
        }
        match replacing {
            Some(w) => {
                self.volumes[w] = vol.clone();
                self.infos[w] = info;
            }
            None => {
                self.volumes.push(vol.clone());
                self.infos.push(info);
            }
        }
        if !self.camera_from_data {
            self.camera = Camera::for_bbox(&vol.grid.bbox);
            self.camera_from_data = true;
        }
        if let Some(tf) = self.tfun.as_mut() {
            tf.reset_stale_indices(self.volumes.len());
        }
        self.tfun_dirty = true;
        self.log(format!("Dataset {name} loaded"));
    }

    /// Loads a `.tfn` file as the transfer function (a data volume must be loaded). What
    /// the reader corrects as the original did (a colour value outside 0..=255, a type
    /// name that is not its code's, a wrong NDATA) is logged, one warning each.
    pub fn load_tfun(&mut self, file: &str) -> Result<(), SessionError> {
        let fail = |reason: String| SessionError::TfunLoad {
            name: file.to_string(),
            reason,
        };
        if self.volumes.is_empty() {
            self.log(format!("Datavol not loaded; Tfun load of {file} failed!"));
            return Err(fail("no data volume loaded".into()));
        }
        match vfleet::tfun::read_tfn_checked(Path::new(file)) {
            Ok(checked) => {
                // Loaded as the original loaded it; what it changed without a word (a
                // colour value clamped, a misspelled type name) is said in the log.
                for p in checked.warnings.iter().chain(&checked.problems) {
                    self.log(format!("Tfun {file}:{p}"));
                }
                self.tfun = Some(checked.tfun);
                self.tfun_dirty = true;
                self.log(format!("Tfun {file} loaded"));
                Ok(())
            }
            Err(e) => {
                self.log(format!("Tfun load of {file} failed!"));
                Err(fail(e.to_string()))
            }
        }
    }

    /// The view the next render uses.
    pub fn view(&self) -> View {
        View {
            camera: self.camera,
            model: self.orientation.matrix,
            width: self.size.0,
            height: self.size.1,
        }
    }

    /// Renders the current state and waits for the image. `poll` is called while waiting;
    /// returning true aborts the render.
    pub fn render(&mut self, poll: impl FnMut() -> bool) -> Result<&Image, SessionError> {
        let start = std::time::Instant::now();
        let (image, aborted) = self.render_view(self.view(), poll)?;
        self.last_image = Some(image);
        self.image_serial += 1;
        self.render_time = Some(start.elapsed());
        self.last_aborted = aborted;
        if let Some(observe) = self.render_observer.take() {
            observe(self);
            self.render_observer = Some(observe);
        }
        if aborted {
            return Err(SessionError::Aborted);
        }
        Ok(self.last_image.as_ref().expect("just set"))
    }

    /// The drag preview: the current state rendered at `width × height` with the model
    /// rotation `R(axis, angle_deg)·M`, as `rotate` would make it, without changing the
    /// orientation, the image size or the last image. An aborted preview is an error.
    /// The renderers' log lines of a preview frame are dropped (a drag makes many).
    pub fn render_preview(
        &mut self,
        width: usize,
        height: usize,
        angle_deg: f32,
        axis: Vec3,
        poll: impl FnMut() -> bool,
    ) -> Result<Image, SessionError> {
        let mut turned = self.orientation;
        turned.rotate(angle_deg, axis);
        let view = View {
            model: turned.matrix,
            width,
            height,
            ..self.view()
        };
        self.renderer.mute_log(true);
        let r = self.render_view(view, poll);
        self.renderer.mute_log(false);
        match r? {
            (_, true) => Err(SessionError::Aborted),
            (image, false) => Ok(image),
        }
    }

    /// Calls `observer` after every `render`, finished or aborted, with the session as it
    /// then is (the GUI publishes the new picture from it, even in the middle of a long
    /// command).
    pub fn set_render_observer(&mut self, observer: RenderObserver) {
        self.render_observer = Some(observer);
    }

    /// Keeps `image` as the latest drag preview, for [`Session::take_preview`].
    pub fn keep_preview(&mut self, image: Image) {
        self.preview = Some(image);
    }

    /// The latest drag preview, taken (the next call gives `None` until another).
    pub fn take_preview(&mut self) -> Option<Image> {
        self.preview.take()
    }

    /// `-n N` as the session was started with (0: local mode, one ray caster).
    pub fn procs(&self) -> usize {
        self.procs
    }

    /// How many images `render` has made (aborted ones too).
    pub fn image_serial(&self) -> u64 {
        self.image_serial
    }

    /// How long the last `render` took, and whether it was aborted.
    pub fn last_render(&self) -> Option<(Duration, bool)> {
        self.render_time.map(|t| (t, self.last_aborted))
    }

    /// Whether `load_remote_data` can work: renderers on other MPI ranks.
    pub fn remote_available(&self) -> bool {
        self.open_remote_possible()
    }

    #[cfg(feature = "mpi")]
    fn open_remote_possible(&self) -> bool {
        self.distributed && vfleet_actors::mpi::transport().is_some_and(|t| t.size() > 1)
    }

    #[cfg(not(feature = "mpi"))]
    fn open_remote_possible(&self) -> bool {
        false
    }

    /// Sends what changed to the renderer and renders `view`: the image, and whether it
    /// was aborted.
    fn render_view(
        &mut self,
        view: View,
        poll: impl FnMut() -> bool,
    ) -> Result<(Image, bool), SessionError> {
        if self.volumes.is_empty() {
            return Err(SessionError::NotReady("no data volume loaded"));
        }
        let Some(tf) = self.tfun.as_ref() else {
            return Err(SessionError::NotReady("no transfer function loaded"));
        };
        if self.tfun_dirty {
            let mut tf = tf.clone();
            // A vector kind's automatic magnitude range becomes the whole volume's
            // (vfleet::tfun::vector), so every renderer of a split tree uses the same one.
            if tf.has_auto_range() && self.volumes.iter().all(|v| !v.data.is_empty()) {
                let vols: Vec<&DataVolume> = tf
                    .bind(self.volumes.len())
                    .into_iter()
                    .map(|p| &*self.volumes[p])
                    .collect();
                tf.resolve_ranges(&vols);
            }
            self.renderer.set_transfer_function(tf);
            self.tfun_dirty = false;
        }
        self.renderer.set_settings(self.settings);
        self.renderer.set_primitives(self.primitives.clone());
        self.renderer.set_view(view);
        let r = self.renderer.render(render_timeout(), poll)?;
        Ok((r.image, r.aborted))
    }

    /// The format `save_image` and `save_slice` write `file` in, and whether that
    /// disagrees with the format the file's extension names.
    ///
    /// * An image type chosen with `set_image_type` always wins, whatever the extension
    ///   (the original ignored extensions; legacy scripts choose the type, then name files
    ///   freely). A different extension is reported as the second value, so the caller can
    ///   log it.
    /// * Otherwise the extension decides ([`ImageFormat::from_extension`]).
    /// * With neither, TIFF, the original's default.
    pub fn format_for(&self, file: &Path) -> (ImageFormat, Option<ImageFormat>) {
        let by_ext = ImageFormat::from_extension(file);
        match self.image_type {
            Some(t) => (t, by_ext.filter(|&e| e != t)),
            None => (by_ext.unwrap_or(ImageFormat::Tiff), None),
        }
    }

    /// Writes `img` to `file` in the format [`Session::format_for`] picks, logging a
    /// mismatch between the chosen type and the extension.
    fn write_image(&self, img: &Image, file: &str) -> Result<(), SessionError> {
        let path = PathBuf::from(file);
        let (format, ext) = self.format_for(&path);
        if let Some(ext) = ext {
            self.log(format!(
                "Writing {file} as {format} (set_image_type), not {ext} as its extension says"
            ));
        }
        img.save(&path, format)
            .map_err(|e| SessionError::Save(e.to_string()))
    }

    /// Writes the last image to `file` (format: [`Session::format_for`]).
    pub fn save_image(&self, file: &str) -> Result<(), SessionError> {
        let Some(img) = &self.last_image else {
            self.log("No image to save!");
            return Err(SessionError::NoImage);
        };
        self.write_image(img, file)?;
        self.log(format!("Saved image to {file}"));
        Ok(())
    }

    /// Writes the slice image of 0-based plane `plane` perpendicular to `axis` to `file`
    /// (format: [`Session::format_for`]), computed from the session's data volumes and
    /// transfer function as the original's slice views were (semantics §9.4; see
    /// [`vfleet::slice`]). Needs a data volume and a transfer function.
    pub fn save_slice(
        &self,
        axis: SliceAxis,
        plane: usize,
        mode: SliceMode,
        file: &str,
    ) -> Result<(), SessionError> {
        let not_ready = |what: &str| SessionError::Slice(format!("no {what} loaded"));
        if self.volumes.is_empty() {
            return Err(not_ready("data volume"));
        }
        let tf = self
            .tfun
            .as_ref()
            .ok_or_else(|| not_ready("transfer function"))?;
        if let Some(v) = self.volumes.iter().find(|v| v.data.is_empty()) {
            return Err(SessionError::Slice(format!(
                "{} was loaded remotely: its voxels are on the renderers' rank only",
                v.name
            )));
        }
        let vols: Vec<&DataVolume> = self.volumes.iter().map(|v| &**v).collect();
        let img = vfleet::slice::slice_image(tf, &vols, axis, plane, mode)
            .map_err(|e| SessionError::Slice(e.to_string()))?;
        self.write_image(&img, file)?;
        self.log(format!("Saved {axis} slice {} to {file}", plane + 1));
        Ok(())
    }

    /// `M ← R(axis, angle)·M` (cumulative, about a world axis). A zero axis means +z,
    /// with a warning in the log.
    pub fn rotate(&mut self, angle_deg: f32, axis: Vec3) {
        if self.orientation.rotate(angle_deg, axis) {
            self.log("rotate: zero axis replaced by (0,0,1)");
        }
    }

    /// `M ← R(axis, angle)` (absolute).
    pub fn orient(&mut self, angle_deg: f32, axis: Vec3) {
        if self.orientation.orient(angle_deg, axis) {
            self.log("orient: zero axis replaced by (0,0,1)");
        }
    }

    /// Sets the camera as the Camera Controls dialog would (quantised, semantics §6.5).
    pub fn set_camera(&mut self, cam: Camera) -> Result<(), String> {
        let q = cam.quantised();
        q.validate().map_err(|e| e.to_string())?;
        self.camera = q;
        Ok(())
    }
}
