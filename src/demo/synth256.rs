//! The synthetic 256³ float volume of the original's reference renders
//! (`shared/reference/make_synth256.py`): three Gaussian tubes, float32 with the stored
//! range [0, 1], over the unit cube. The formula is the fact; this computes the same values
//! and converts them to bytes as the loaders convert a float dataset with that range, so
//! tests and benches need no generated file.

use crate::grid::BBox;
use crate::volume::convert::convert;
use crate::volume::{DataVolume, ValueRange};

/// Edge of the volume in voxels.
pub const N: usize = 256;

/// The volume (x slowest, z fastest; voxel `i` at normalised `2(i + ½)/N − 1` per axis).
pub fn synth256() -> DataVolume {
    let c = |i: usize| ((i as f64 + 0.5) / N as f64) * 2.0 - 1.0;
    let mut vals = Vec::with_capacity(N * N * N);
    for i in 0..N {
        let u = c(i);
        for j in 0..N {
            let v = c(j);
            for k in 0..N {
                let w = c(k);
                let d1 = (((u * u + v * v).sqrt() - 0.55).powi(2) + w * w).sqrt();
                let d2 = ((((v - 0.1).powi(2) + w * w).sqrt() - 0.35).powi(2) + (u - 0.2).powi(2))
                    .sqrt();
                let d3 = ((v - 0.3 * (3.0 * u).sin()).powi(2) + (w + 0.3).powi(2)).sqrt();
                let f = (1.0 * (-d1 * d1 / (2.0 * 0.06 * 0.06)).exp())
                    .max(0.8 * (-d2 * d2 / (2.0 * 0.05 * 0.05)).exp())
                    .max(0.6 * (-d3 * d3 / (2.0 * 0.04 * 0.04)).exp());
                vals.push(f.clamp(0.0, 1.0) as f32);
            }
        }
    }
    let bytes = convert(&vals, ValueRange::new(0.0, 1.0));
    DataVolume::from_bytes("synth256", [N; 3], BBox::UNIT, bytes).expect("a 256³ volume")
}
