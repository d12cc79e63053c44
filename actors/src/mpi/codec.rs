//! Compact byte codecs for the two bulky fields of the wire: a patch's ray states and an
//! image patch's pixels. Serde's field-by-field path costs a visitor call per field
//! (measured: 0.11 ms to encode and 0.24 ms to decode one 512 × 8 tile of 4 096 rays,
//! which at `-n 2` over three ranks is about 7 ms of the root rank's time a frame); these
//! write one byte string with a tight loop each way, and postcard carries it as a length
//! and the raw bytes.
//!
//! A ray state is, in order: a flag byte (bit 0 the Opacity Limit stopped it, bits 1–2
//! its walk's phase: 0 fresh, 1 paused, 2 ended; bit 3 a corner cache follows), its four
//! channels as IEEE bits (little-endian, so −0 and every NaN travel exactly), the walk's
//! level, its parameter `t` (IEEE bits), the three cell indices as LEB128 varints, then
//! the corner cache, if any, as postcard writes it. A pixel is its four bytes.

use serde::de::{Error as _, Visitor};
use serde::{Deserializer, Serializer};
use vfleet::color::Rgba8;
use vfleet::render::raycaster::CornerCache;
use vfleet::render::{RayState, WalkPhase, WalkPoint};

/// `#[serde(with = "codec::rays")]`: a `Vec<RayState>` as one byte string.
pub mod rays {
    use super::*;

    /// Writes `states` as one byte string.
    pub fn serialize<S: Serializer>(states: &[RayState], s: S) -> Result<S::Ok, S::Error> {
        s.serialize_bytes(&encode(states))
    }

    /// Reads the byte string [`serialize`] wrote.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<RayState>, D::Error> {
        d.deserialize_bytes(BytesOf(decode))
    }
}

/// `#[serde(with = "codec::pixels")]`: a `Vec<Rgba8>` as one byte string.
pub mod pixels {
    use super::*;

    /// Writes `pixels` as one byte string, four bytes a pixel.
    pub fn serialize<S: Serializer>(pixels: &[Rgba8], s: S) -> Result<S::Ok, S::Error> {
        let bytes: Vec<u8> = pixels.iter().flat_map(|p| p.0).collect();
        s.serialize_bytes(&bytes)
    }

    /// Reads the byte string [`serialize`] wrote.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Rgba8>, D::Error> {
        d.deserialize_bytes(BytesOf(|b: &[u8]| {
            if b.len() % 4 != 0 {
                return Err(format!("{} pixel bytes are not whole pixels", b.len()));
            }
            Ok(b.chunks_exact(4)
                .map(|c| Rgba8([c[0], c[1], c[2], c[3]]))
                .collect())
        }))
    }
}

/// A visitor that hands the byte string to a decoding function.
struct BytesOf<F>(F);

impl<'de, T, F: FnOnce(&[u8]) -> Result<T, String>> Visitor<'de> for BytesOf<F> {
    type Value = T;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a byte string")
    }

    fn visit_bytes<E: serde::de::Error>(self, v: &[u8]) -> Result<T, E> {
        (self.0)(v).map_err(E::custom)
    }

    fn visit_byte_buf<E: serde::de::Error>(self, v: Vec<u8>) -> Result<T, E> {
        self.visit_bytes(&v)
    }

    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<T, A::Error> {
        // Formats without a byte-string type hand the bytes one by one.
        let mut v = Vec::new();
        while let Some(b) = seq.next_element::<u8>()? {
            v.push(b);
        }
        (self.0)(&v).map_err(A::Error::custom)
    }
}

const TERMINATED: u8 = 1;
const PHASE_SHIFT: u8 = 1;
const HAS_CORNERS: u8 = 8;

/// The bytes of `states` (see the module docs).
pub fn encode(states: &[RayState]) -> Vec<u8> {
    let mut out = Vec::with_capacity(states.len() * 26);
    for s in states {
        let phase = match s.walk.phase {
            WalkPhase::Fresh => 0u8,
            WalkPhase::Paused => 1,
            WalkPhase::Ended => 2,
        };
        let flags = (s.terminated as u8)
            | (phase << PHASE_SHIFT)
            | if s.corners.is_some() { HAS_CORNERS } else { 0 };
        // One record on the stack, then one copy: the longest is 22 + 3 × 5 bytes.
        let mut rec = [0u8; 37];
        rec[0] = flags;
        for (k, c) in s.rgba.iter().enumerate() {
            rec[1 + 4 * k..5 + 4 * k].copy_from_slice(&c.to_bits().to_le_bytes());
        }
        rec[17] = s.walk.level;
        rec[18..22].copy_from_slice(&s.walk.t.to_bits().to_le_bytes());
        let mut len = 22;
        for i in s.walk.idx {
            len += leb128(&mut rec[len..], i);
        }
        out.extend_from_slice(&rec[..len]);
        if let Some(c) = &s.corners {
            // Postcard writes into a Vec without failing for this plain struct.
            out.extend(postcard::to_stdvec(c).expect("a corner cache serialises"));
        }
    }
    out
}

/// The states [`encode`] wrote; an error names what is wrong with the bytes.
pub fn decode(mut b: &[u8]) -> Result<Vec<RayState>, String> {
    let mut out = Vec::with_capacity(b.len() / 26);
    while !b.is_empty() {
        let n = out.len();
        let short = || format!("ray {n}: the bytes end inside it");
        if b.len() < 22 {
            return Err(short());
        }
        let flags = b[0];
        let word =
            |k: usize| f32::from_bits(u32::from_le_bytes([b[k], b[k + 1], b[k + 2], b[k + 3]]));
        let rgba = [word(1), word(5), word(9), word(13)];
        let level = b[17];
        let t = word(18);
        b = &b[22..];
        let mut idx = [0u32; 3];
        for i in &mut idx {
            *i = read_leb128(&mut b).ok_or_else(|| format!("ray {n}: a bad cell index"))?;
        }
        let phase = match (flags >> PHASE_SHIFT) & 3 {
            0 => WalkPhase::Fresh,
            1 => WalkPhase::Paused,
            2 => WalkPhase::Ended,
            _ => return Err(format!("ray {n}: walk phase 3 does not exist")),
        };
        if flags & !(TERMINATED | (3 << PHASE_SHIFT) | HAS_CORNERS) != 0 {
            return Err(format!("ray {n}: unknown flags {flags:#04x}"));
        }
        let corners = if flags & HAS_CORNERS != 0 {
            let (c, rest) = postcard::take_from_bytes::<CornerCache>(b)
                .map_err(|e| format!("ray {n}: its corner cache: {e}"))?;
            b = rest;
            Some(c)
        } else {
            None
        };
        out.push(RayState {
            rgba,
            terminated: flags & TERMINATED != 0,
            walk: WalkPoint {
                phase,
                level,
                idx,
                t,
            },
            corners,
        });
    }
    Ok(out)
}

/// Writes `v` as an unsigned LEB128 varint (7 bits a byte, low first) at the front of
/// `out` (at least 5 bytes); returns the bytes written.
fn leb128(out: &mut [u8], mut v: u32) -> usize {
    let mut n = 0;
    while v >= 0x80 {
        out[n] = (v as u8) | 0x80;
        v >>= 7;
        n += 1;
    }
    out[n] = v as u8;
    n + 1
}

/// Reads an unsigned LEB128 varint of at most 32 bits from the front of `b`.
fn read_leb128(b: &mut &[u8]) -> Option<u32> {
    let mut v = 0u32;
    for k in 0..5 {
        let byte = *b.get(k)?;
        let bits = (byte & 0x7f) as u32;
        if k == 4 && bits > 0x0f {
            return None;
        }
        v |= bits << (7 * k);
        if byte & 0x80 == 0 {
            *b = &b[k + 1..];
            return Some(v);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn samples() -> Vec<RayState> {
        let mut v = vec![RayState::CLEAR];
        for (n, idx) in [[0u32, 1, 127], [128, 300, 70_000], [u32::MAX, 5, 16_384]]
            .into_iter()
            .enumerate()
        {
            v.push(RayState {
                rgba: [-0.0, f32::NAN, f32::from_bits(0x7fc0_1234), 0.25 + n as f32],
                terminated: n == 1,
                walk: WalkPoint {
                    phase: [WalkPhase::Fresh, WalkPhase::Paused, WalkPhase::Ended][n],
                    level: 3 + n as u8,
                    idx,
                    t: f32::from_bits(0x3e80_0001 + n as u32),
                },
                corners: (n == 2).then(CornerCache::default),
            });
        }
        v
    }

    /// Every field comes back bit for bit: NaN payloads, −0, large and small indices, the
    /// three phases, a corner cache.
    #[test]
    fn ray_states_round_trip_bit_for_bit() {
        let v = samples();
        let back = decode(&encode(&v)).unwrap();
        assert_eq!(back.len(), v.len());
        for (a, b) in v.iter().zip(&back) {
            assert_eq!(a.rgba.map(f32::to_bits), b.rgba.map(f32::to_bits));
            assert_eq!(a.walk.t.to_bits(), b.walk.t.to_bits());
            assert_eq!(
                (a.terminated, a.walk.phase, a.walk.level, a.walk.idx),
                (b.terminated, b.walk.phase, b.walk.level, b.walk.idx)
            );
            assert_eq!(a.corners, b.corners);
        }
    }

    /// Cut or damaged bytes are an error naming the ray, never a panic.
    #[test]
    fn damaged_bytes_are_an_error() {
        let bytes = encode(&samples());
        for cut in 1..bytes.len() {
            if let Ok(v) = decode(&bytes[..cut]) {
                // A cut can only fall between whole rays.
                assert!(v.len() < samples().len());
            }
        }
        let mut bad = bytes.clone();
        bad[0] = 0x06; // phase 3
        assert!(decode(&bad).unwrap_err().contains("ray 0"));
        let mut bad = bytes;
        bad[0] = 0x40;
        assert!(decode(&bad).unwrap_err().contains("flags"));
    }
}
