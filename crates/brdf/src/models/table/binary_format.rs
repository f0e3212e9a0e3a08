//! The binary table format: large tables, little-endian, read and written bit for bit.
//!
//! # Layout of a file (version 1)
//!
//! All integers are unsigned little-endian, all reals IEEE-754 binary64 little-endian. `k` is
//! the number of axes: 4 for the full layout, 3 for the isotropic one.
//!
//! | offset | size | type | field |
//! |---|---|---|---|
//! | 0 | 8 | bytes | magic `89 42 52 44 46 54 42 4C` (`\x89BRDFTBL`) |
//! | 8 | 4 | u32 | version, 1 |
//! | 12 | 4 | u32 | layout: 1 = full (θi, φi, θo, φo), 2 = isotropic (θi, θo, Δφ) |
//! | 16 | 4 | u32 | channels: 1 (grey) or 3 (RGB) |
//! | 20 | 4·k | u32 × k | node count of each axis, in storage order |
//! | 20 + 4k | 16·k | (f64, f64) × k | range `[lo, hi]` of each axis: θ axes `(0, π/2)`, nodes at both ends; φ and Δφ axes `(0, 2π)`, periodic, nodes at `lo + j(hi − lo)/n` |
//! | 20 + 20k | 4 | u32 | `L`, the length in bytes of the source description |
//! | 24 + 20k | L | UTF-8 | the source description (free text, may be empty) |
//! | 24 + 20k + L | 8 | u64 | `N`, the number of values: the product of the node counts × channels |
//! | 32 + 20k + L | 8·N | f64 × N | the values in storage order: last axis fastest, channel fastest of all |
//!
//! The file ends right after the values. Version 1 accepts only the ranges above, written as
//! the `f64` nearest to π/2 and 2π; they are in the file so that it describes its own grid.
//! The magic's first byte is not ASCII, so a text file is never mistaken for a table.
//!
//! The reader never panics and never allocates more than the file's size: the node counts and
//! `N` are checked against each other and against the bytes left before anything is read.
//! Every error names the file and the byte offset of the field at fault.

use std::io::Write;
use std::path::Path;

use super::grid::{Grid, Layout};
use super::{Channels, Table};
use crate::BrdfError;

/// The first 8 bytes of every binary table file.
pub const MAGIC: [u8; 8] = *b"\x89BRDFTBL";

/// The version of the format this build reads and writes.
pub const VERSION: u32 = 1;

const LAYOUT_FULL: u32 = 1;
const LAYOUT_ISOTROPIC: u32 = 2;

/// Writes the table in the binary format to `w` (see [`Table::write`] for writing a file
/// atomically).
pub fn write(table: &Table, w: &mut dyn Write) -> std::io::Result<()> {
    w.write_all(&to_header(table))?;
    // Values in chunks, so that a large table is not copied whole into a second buffer.
    let mut buf = Vec::with_capacity(8 * 4096);
    for chunk in table.values().chunks(4096) {
        buf.clear();
        for v in chunk {
            buf.extend_from_slice(&v.to_le_bytes());
        }
        w.write_all(&buf)?;
    }
    Ok(())
}

/// The whole file as bytes.
pub fn to_bytes(table: &Table) -> Vec<u8> {
    let mut out = Vec::with_capacity(64 + table.source().len() + 8 * table.values().len());
    // Writing to a Vec cannot fail.
    let _ = write(table, &mut out);
    out
}

fn to_header(table: &Table) -> Vec<u8> {
    let grid = &table.grid;
    let mut h = Vec::new();
    h.extend_from_slice(&MAGIC);
    h.extend_from_slice(&VERSION.to_le_bytes());
    let layout = if grid.layout.is_isotropic() { LAYOUT_ISOTROPIC } else { LAYOUT_FULL };
    h.extend_from_slice(&layout.to_le_bytes());
    h.extend_from_slice(&(grid.channels as u32).to_le_bytes());
    for axis in grid.axes() {
        h.extend_from_slice(&(axis.nodes as u32).to_le_bytes());
    }
    for axis in grid.axes() {
        for end in axis.kind.range() {
            h.extend_from_slice(&end.to_le_bytes());
        }
    }
    h.extend_from_slice(&(table.source().len() as u32).to_le_bytes());
    h.extend_from_slice(table.source().as_bytes());
    h.extend_from_slice(&(table.values().len() as u64).to_le_bytes());
    h
}

/// A cursor over the file's bytes that names the offset of whatever it fails to read.
struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
    path: &'a Path,
}

impl<'a> Reader<'a> {
    fn error(&self, offset: usize, message: impl std::fmt::Display) -> BrdfError {
        BrdfError::format(self.path, format!("byte {offset}: {message}"))
    }

    fn take(&mut self, n: usize, what: &str) -> Result<(usize, &'a [u8]), BrdfError> {
        let start = self.pos;
        let left = self.bytes.len() - start;
        if n > left {
            return Err(self
                .error(start, format!("file ends inside {what} ({n} bytes needed, {left} left)")));
        }
        self.pos += n;
        Ok((start, &self.bytes[start..start + n]))
    }

    fn u32(&mut self, what: &str) -> Result<(usize, u32), BrdfError> {
        let (at, b) = self.take(4, what)?;
        Ok((at, u32::from_le_bytes([b[0], b[1], b[2], b[3]])))
    }

    fn u64(&mut self, what: &str) -> Result<(usize, u64), BrdfError> {
        let (at, b) = self.take(8, what)?;
        let mut a = [0; 8];
        a.copy_from_slice(b);
        Ok((at, u64::from_le_bytes(a)))
    }

    fn f64(&mut self, what: &str) -> Result<(usize, f64), BrdfError> {
        let (at, v) = self.u64(what)?;
        Ok((at, f64::from_bits(v)))
    }
}

/// Reads a binary table; `path` is named in every error.
///
/// ```
/// use brdf::models::table::{binary_format, Channels, Layout, Table};
/// use std::path::Path;
/// let t = Table::new(Layout::Isotropic { theta_i: 2, theta_o: 2, delta_phi: 1 },
///                    Channels::Grey, vec![0.1, 0.2, 0.3, 0.4], "").unwrap();
/// let bytes = binary_format::to_bytes(&t);
/// assert_eq!(binary_format::from_bytes(&bytes, Path::new("t.bin")).unwrap(), t);
/// let e = binary_format::from_bytes(&bytes[..bytes.len() - 1], Path::new("t.bin")).unwrap_err();
/// assert!(e.to_string().starts_with("t.bin: byte "));
/// ```
pub fn from_bytes(bytes: &[u8], path: &Path) -> Result<Table, BrdfError> {
    let mut r = Reader { bytes, pos: 0, path };
    let (at, magic) = r.take(8, "the magic number")?;
    if magic != MAGIC {
        return Err(r.error(at, "not a brdfkit binary table (wrong magic number)"));
    }
    let (at, version) = r.u32("the version")?;
    if version != VERSION {
        return Err(r.error(at, format!("version {version}: this build reads version {VERSION}")));
    }
    let (layout_at, layout_code) = r.u32("the layout")?;
    let isotropic = match layout_code {
        LAYOUT_FULL => false,
        LAYOUT_ISOTROPIC => true,
        c => {
            return Err(r.error(
                layout_at,
                format!(
                    "layout {c}: must be {LAYOUT_FULL} (full) or {LAYOUT_ISOTROPIC} (isotropic)"
                ),
            ));
        }
    };
    let (at, channels) = r.u32("the channel count")?;
    let channels = Channels::from_count(channels.into())
        .ok_or_else(|| r.error(at, format!("{channels} channels: must be 1 (grey) or 3 (RGB)")))?;
    let axes = if isotropic { 3 } else { 4 };
    let counts_at = r.pos;
    let mut counts = Vec::with_capacity(axes);
    for _ in 0..axes {
        counts.push(r.u32("the node counts")?.1 as usize);
    }
    let layout = Layout::from_counts(isotropic, &counts)
        .map_err(|m| r.error(counts_at, format!("node counts {counts:?}: {m}")))?;
    let grid = Grid::new(layout, channels.count()).map_err(|m| r.error(counts_at, m))?;
    for (axis, name) in grid.axes().iter().zip(layout.axis_names()) {
        for (end, expect) in ["lower", "upper"].into_iter().zip(axis.kind.range()) {
            let (at, v) = r.f64("the axis ranges")?;
            if v.to_bits() != expect.to_bits() {
                return Err(r.error(
                    at,
                    format!("{name} range {end} end is {v}; version {VERSION} requires {expect}"),
                ));
            }
        }
    }
    let (at, len) = r.u32("the source length")?;
    let (_, text) = r.take(len as usize, "the source description")?;
    let source = std::str::from_utf8(text)
        .map_err(|e| r.error(at + 4 + e.valid_up_to(), "the source description is not UTF-8"))?;
    let (n_at, n) = r.u64("the value count")?;
    if n != grid.len as u64 {
        return Err(r.error(
            n_at,
            format!(
                "{n} values declared, but {} with {} channel(s) has {}",
                layout.describe(),
                grid.channels,
                grid.len
            ),
        ));
    }
    let data_at = r.pos;
    let left = bytes.len() - data_at;
    if left != 8 * grid.len {
        return Err(
            r.error(data_at, format!("{} bytes of values expected, {left} found", 8 * grid.len))
        );
    }
    let data: Vec<f64> = bytes[data_at..]
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]))
        .collect();
    if let Some((k, message)) = super::find_bad_value(&grid, &data) {
        return Err(r.error(data_at + 8 * k, message));
    }
    Table::new(layout, channels, data, source)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn sample_table() -> Table {
        let layout = Layout::Full { theta_i: 3, phi_i: 2, theta_o: 2, phi_o: 3 };
        let data: Vec<f64> =
            (0..3 * 2 * 2 * 3 * 3).map(|k| (k as f64 * 0.37).sin() * 0.5 + 0.1).collect();
        Table::new(layout, Channels::Rgb, data, "test table ✓").unwrap()
    }

    #[test]
    fn the_header_is_laid_out_as_documented() {
        let t = sample_table();
        let b = to_bytes(&t);
        let k = 4;
        assert_eq!(&b[0..8], b"\x89BRDFTBL");
        assert_eq!(b[8..12], 1u32.to_le_bytes());
        assert_eq!(b[12..16], 1u32.to_le_bytes());
        assert_eq!(b[16..20], 3u32.to_le_bytes());
        assert_eq!(b[20..36], [3u32, 2, 2, 3].map(u32::to_le_bytes).concat()[..]);
        assert_eq!(b[36..44], 0f64.to_le_bytes());
        assert_eq!(b[44..52], std::f64::consts::FRAC_PI_2.to_le_bytes());
        assert_eq!(b[60..68], std::f64::consts::TAU.to_le_bytes());
        let l = "test table ✓".len();
        assert_eq!(b[20 + 20 * k..24 + 20 * k], (l as u32).to_le_bytes());
        assert_eq!(&b[24 + 20 * k..24 + 20 * k + l], "test table ✓".as_bytes());
        let n = t.values().len();
        assert_eq!(b[24 + 20 * k + l..32 + 20 * k + l], (n as u64).to_le_bytes());
        assert_eq!(b.len(), 32 + 20 * k + l + 8 * n);
        assert_eq!(b[32 + 20 * k + l..40 + 20 * k + l], t.values()[0].to_le_bytes());
    }

    #[test]
    fn round_trip_is_bit_exact() {
        let t = sample_table();
        let back = from_bytes(&to_bytes(&t), Path::new("t.bin")).unwrap();
        assert_eq!(back, t);
        let bits = |t: &Table| t.values().iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&back), bits(&t));
        let odd = Table::new(
            Layout::Isotropic { theta_i: 2, theta_o: 2, delta_phi: 1 },
            Channels::Grey,
            vec![-0.0, 5e-324, -1e100, 1.0 / 3.0],
            "",
        )
        .unwrap();
        let back = from_bytes(&to_bytes(&odd), Path::new("t.bin")).unwrap();
        assert_eq!(bits(&back), bits(&odd));
        assert_eq!(back.negative_entries(), 1);
    }

    fn error(bytes: &[u8]) -> String {
        let e = match from_bytes(bytes, Path::new("d/t.bin")) {
            Ok(t) => panic!("{} bytes read as a valid table: {t:?}", bytes.len()),
            Err(e) => e.to_string(),
        };
        assert!(e.starts_with("d/t.bin: byte "), "{e}");
        e
    }

    #[test]
    fn every_header_field_is_checked_at_its_offset() {
        let good = to_bytes(&sample_table());
        let with = |at: usize, new: &[u8]| {
            let mut b = good.clone();
            b[at..at + new.len()].copy_from_slice(new);
            b
        };
        // The source "test table ✓" is 14 bytes: the value count is at 24 + 20·4 + 14 = 118
        // and the values start at 126.
        assert_eq!("test table ✓".len(), 14);
        let cases: Vec<(Vec<u8>, &str)> = vec![
            (with(0, b"BRDFTBL\n"), "byte 0: not a brdfkit binary table"),
            (with(8, &2u32.to_le_bytes()), "byte 8: version 2"),
            (with(12, &7u32.to_le_bytes()), "byte 12: layout 7"),
            (with(16, &2u32.to_le_bytes()), "byte 16: 2 channels"),
            (with(20, &1u32.to_le_bytes()), "byte 20: node counts [1, 2, 2, 3]"),
            (with(24, &0u32.to_le_bytes()), "`phi_i` = 0"),
            (with(20, &u32::MAX.to_le_bytes()), "byte 20"),
            (with(44, &1.5f64.to_le_bytes()), "byte 44: θi range upper end is 1.5"),
            (with(52, &f64::NAN.to_le_bytes()), "byte 52: φi range lower end is NaN"),
            (
                with(100, &1000u32.to_le_bytes()),
                "byte 104: file ends inside the source description",
            ),
            (with(104, &[0xff]), "byte 104: the source description is not UTF-8"),
            (with(118, &9u64.to_le_bytes()), "byte 118: 9 values declared"),
            (
                with(126 + 8 * 4, &f64::INFINITY.to_le_bytes()),
                "byte 158: entry θi[0] = 0°, φi[0] = 0°, θo[0] = 0°, φo[1] = 120°, channel 1 = inf",
            ),
            ([good.as_slice(), &[0]].concat(), "byte 126: 864 bytes of values expected, 865 found"),
            (good[..good.len() - 3].to_vec(), "861 found"),
            (good[..50].to_vec(), "byte 44: file ends inside the axis ranges"),
            (Vec::new(), "byte 0: file ends inside the magic number"),
        ];
        for (bytes, expect) in &cases {
            let e = error(bytes);

            assert!(e.contains(expect), "{e}\n (expected `{expect}`)");
        }
    }

    #[test]
    fn every_truncation_is_an_error() {
        let good = to_bytes(&sample_table());
        for n in 0..good.len() {
            error(&good[..n]);
        }
    }

    proptest! {
        #[test]
        fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..300)) {
            let _ = from_bytes(&bytes, Path::new("any.bin"));
            // With a valid magic and version the reader gets further into the header.
            let mut b = MAGIC.to_vec();
            b.extend_from_slice(&1u32.to_le_bytes());
            b.extend_from_slice(&bytes);
            let _ = from_bytes(&b, Path::new("any.bin"));
        }

        #[test]
        fn corrupted_files_never_panic(at in 0usize..1000, value in any::<u8>(), cut in 0usize..1000) {
            let mut b = to_bytes(&sample_table());
            let at = at % b.len();
            b[at] = value;
            b.truncate(b.len() - cut % 64);
            if let Err(e) = from_bytes(&b, Path::new("c.bin")) {
                prop_assert!(e.to_string().starts_with("c.bin: byte "));
            }
        }
    }
}
