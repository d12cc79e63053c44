//! `load_remote_data` / `replace_remote_data` (semantics §8.1): the volume is read on the
//! renderers' ranks, each ray caster reading only its own part of the file (its brick and
//! the ghost layer), so that no rank holds or sends the whole volume.
//!
//! The top renderer's rank reads the file's description (its header) and answers with the
//! volume's shape; the session hands that shape to the tree, which has every ray caster
//! read its part; the session waits for every ray caster's answer, then sends the whole
//! volume's `G_max` (the largest of the parts') back down. If any ray caster cannot read
//! its part, the load fails naming that rank (`rank R: …`) and the tree is put back as it
//! was.

use super::{Session, SessionError};
use std::sync::Arc;
use vfleet::grid::BBox;
use vfleet::volume::{DataVolume, VolumeInfo};

impl Session {
    /// `load_remote_data` / `replace_remote_data` (semantics §8.1): every ray caster reads
    /// its own part of `file` on its MPI rank, so the voxels never pass through this
    /// process nor through any other rank; the session keeps the volume's shape (dims,
    /// box, name) for its list, the box rule and `data_info`. Only with renderers on other
    /// ranks (`mpirun -np K`, K ≥ 2, in a build with the `mpi` feature); otherwise it fails
    /// with the original's message. A rank that cannot read the file fails the load with
    /// the original's message and the reason, naming the rank (`rank 2: …`).
    pub fn load_remote_data(
        &mut self,
        file: &str,
        which: Option<usize>,
    ) -> Result<(), SessionError> {
        let verb = if which.is_some() { "replace" } else { "load" };
        let fail = |reason: Option<String>| SessionError::RemoteLoad {
            verb,
            name: file.to_string(),
            reason,
        };
        self.log(format!("Loading {file} remotely..."));
        let bbox = self.volumes.first().map_or(BBox::UNIT, |v| v.grid.bbox);
        let (vol, info) = self.open_remote(file, bbox).map_err(|e| {
            if let Some(e) = &e {
                self.log(e.clone());
            } else {
                self.log("No remote renderer: the renderers run in this process.");
            }
            fail(e)
        })?;
        let replacing = which.filter(|&w| w < self.volumes.len());
        self.check_commensurate(&vol, replacing)
            .map_err(|e| fail(Some(e)))?;
        let slot = replacing.unwrap_or(self.volumes.len());
        self.renderer.set_volume(slot, vol.clone());
        if let Err(e) = self.await_remote_parts(&vol, slot) {
            // Back as it was: the ray casters that did read their part drop it (or read
            // the volume they replaced again).
            match replacing {
                Some(w) => {
                    let old = self.volumes[w].clone();
                    self.renderer.set_volume(w, old);
                }
                None => self.renderer.free_volume(slot),
            }
            self.log(e.clone());
            return Err(fail(Some(e)));
        }
        let name = vol.name.clone();
        self.record_volume(vol, info, replacing, &name);
        Ok(())
    }

    /// Asks the top renderer's rank to describe `file`: the volume's shape (no voxels) and
    /// description. `Err(None)`: there is no renderer on another rank.
    #[cfg(feature = "mpi")]
    fn open_remote(
        &self,
        file: &str,
        bbox: BBox,
    ) -> Result<(Arc<DataVolume>, VolumeInfo), Option<String>> {
        let t = vfleet_actors::mpi::transport()
            .filter(|t| t.size() > 1 && self.distributed)
            .ok_or(None)?;
        t.open_remote(file, bbox, super::render_timeout())
            .map_err(|e| Some(e.to_string()))
    }

    /// Without the `mpi` feature there is never a renderer on another rank.
    #[cfg(not(feature = "mpi"))]
    fn open_remote(
        &self,
        _file: &str,
        _bbox: BBox,
    ) -> Result<(Arc<DataVolume>, VolumeInfo), Option<String>> {
        Err(None)
    }

    /// Waits for every ray caster's answer to the read of `vol` (just handed to the tree
    /// at `slot`), logs what each rank holds, and sends the whole volume's `G_max` down.
    #[cfg(feature = "mpi")]
    fn await_remote_parts(&mut self, vol: &Arc<DataVolume>, slot: usize) -> Result<(), String> {
        let t = vfleet_actors::mpi::transport().ok_or("no MPI transport")?;
        let got = t
            .await_parts(vol, self.renderer.ray_casters(), super::render_timeout())
            .map_err(|e| e.to_string())?;
        self.renderer.set_max_gradient(slot, got.max_gradient);
        let whole = vol.grid.len() as u64;
        let mut ranks: Vec<i32> = got.parts.iter().map(|p| p.0).collect();
        ranks.sort_unstable();
        ranks.dedup();
        for r in ranks {
            let mine: Vec<_> = got.parts.iter().filter(|p| p.0 == r).collect();
            let bytes: u64 = mine.iter().map(|p| p.2.bytes).sum();
            self.log(format!(
                "rank {r} read {bytes} bytes of {} for {} ray caster(s); the whole volume is {whole} bytes",
                vol.name,
                mine.len()
            ));
        }
        Ok(())
    }

    /// Without the `mpi` feature nothing is read remotely ([`Session::open_remote`] fails
    /// first).
    #[cfg(not(feature = "mpi"))]
    fn await_remote_parts(&mut self, _vol: &Arc<DataVolume>, _slot: usize) -> Result<(), String> {
        Err("no renderer runs on another MPI rank".into())
    }
}
