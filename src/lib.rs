//! # VFleet core engine
//!
//! The synchronous, deterministic heart of VFleet: everything a volume renderer needs,
//! with no actors, no Tcl and no global state.
//!
//! The vocabulary is the original's:
//!
//! * [`volume::DataVolume`] — a 3-D grid of bytes read from HDF4, HDF5 or raw files;
//! * [`tfun::TransferFunction`] — the hierarchical map from data to colour and opacity,
//!   read from and written to `.tfn` files;
//! * [`sample::SampleVolume`] — the transfer function applied to the data, with its
//!   oct-pyramid of averaged cells;
//! * [`camera::Camera`] — the viewer, and the rays it implies;
//! * [`render`] — the ray caster that walks the oct-pyramid;
//! * [`partition`] — the recursive binary split of a volume among renderers;
//! * [`composite`] — the over operator that joins sub-images;
//! * [`primitives`] — spheres, polygons and lines drawn with the volume (the `geometry`
//!   command);
//! * [`image::Image`] — premultiplied RGBA pixels and their file formats;
//! * [`slice`](mod@slice) — slice images of the transfer function on one plane of the data.
//!
//! Coordinates: world space is right-handed; a data volume occupies an axis-aligned box
//! ([`grid::BBox`]) centred on the origin. Voxel `(i, j, k)` lies along `(x, y, z)`, and
//! a data volume's storage is x slowest, z fastest: linear index `(i*ny + j)*nz + k` (the
//! sample volume's levels are stored in 8³ bricks instead, see [`sample::Level`]).

pub mod atomic;
pub mod camera;
pub mod cli;
pub mod color;
pub mod composite;
pub mod demo;
pub mod grid;
pub mod image;
pub mod partition;
pub mod primitives;
pub mod render;
pub mod sample;
pub mod shared;
pub mod slice;
pub mod tfun;
pub mod volume;
