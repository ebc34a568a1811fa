//! Reading back the VTK XML files that `io::vtk` writes: the `Float64` arrays of a `.vtr`
//! rectilinear grid (cell data and coordinates) or a `.vtp` point set (point data and points),
//! stored as raw appended binary, each block a little-endian `UInt64` byte count followed by the
//! values. This is a reader for `settle`'s own snapshots, not for VTK files in general: base64,
//! compressed or big-endian data is refused with the reason.

use std::collections::BTreeMap;
use std::path::Path;

/// One `Float64` array: `components` values per cell or point.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadArray {
    pub components: usize,
    pub values: Vec<f64>,
}

/// The `Float64` arrays of one file, keyed by section and name: `CellData/stress_invariant`,
/// `Coordinates/x`, `PointData/diameter`, `Points/` (the unnamed point coordinates).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct VtkArrays {
    pub arrays: BTreeMap<String, ReadArray>,
}

impl VtkArrays {
    /// The array `name` of `section`, or an error naming both.
    pub fn get(&self, section: &str, name: &str) -> Result<&ReadArray, String> {
        self.arrays
            .get(&format!("{section}/{name}"))
            .ok_or_else(|| format!("has no {section} array named {name:?}"))
    }
}

/// Reads every `Float64` array of the file at `path`.
pub fn read_vtk_arrays(path: &Path) -> Result<VtkArrays, String> {
    let bytes = std::fs::read(path).map_err(|e| e.to_string())?;
    parse(&bytes)
}

const MARKER: &[u8] = b"<AppendedData encoding=\"raw\">";

fn parse(bytes: &[u8]) -> Result<VtkArrays, String> {
    let marker =
        find(bytes, MARKER).ok_or("is not a settle VTK file: it has no raw appended data block")?;
    let header =
        std::str::from_utf8(&bytes[..marker]).map_err(|_| "has a header that is not UTF-8")?;
    if !header.contains(r#"byte_order="LittleEndian""#)
        || !header.contains(r#"header_type="UInt64""#)
    {
        return Err("is not little-endian with UInt64 block sizes".into());
    }
    let data = marker + MARKER.len();
    if bytes.get(data) != Some(&b'_') {
        return Err("has no '_' before its appended data".into());
    }
    let data = &bytes[data + 1..];
    let mut section = String::new();
    let mut out = VtkArrays::default();
    for tag in header.split('<').skip(1) {
        let name = tag.split([' ', '>', '/']).next().unwrap_or("");
        match name {
            "CellData" | "PointData" | "Coordinates" | "Points" | "Verts" => {
                section = name.to_string();
            }
            "DataArray" => {
                if attribute(tag, "type") != Some("Float64") {
                    continue;
                }
                if attribute(tag, "format") != Some("appended") {
                    return Err(format!("has a {section} array that is not appended"));
                }
                let label = attribute(tag, "Name").unwrap_or("");
                let offset: usize = attribute(tag, "offset")
                    .and_then(|o| o.parse().ok())
                    .ok_or_else(|| format!("has a {section} array {label:?} without an offset"))?;
                let components = attribute(tag, "NumberOfComponents")
                    .map(|c| c.parse::<usize>())
                    .transpose()
                    .map_err(|_| format!("has a bad NumberOfComponents in {label:?}"))?
                    .unwrap_or(1);
                let values = block(data, offset)
                    .ok_or_else(|| format!("has a truncated data block for {label:?}"))?;
                out.arrays.insert(
                    format!("{section}/{label}"),
                    ReadArray { components, values },
                );
            }
            _ => {}
        }
    }
    Ok(out)
}

/// The `Float64` values of the block at `offset` of the appended data.
fn block(data: &[u8], offset: usize) -> Option<Vec<f64>> {
    let size = u64::from_le_bytes(data.get(offset..offset + 8)?.try_into().ok()?) as usize;
    let body = data.get(offset + 8..offset + 8 + size)?;
    (size % 8 == 0).then(|| {
        body.chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().expect("chunks of 8")))
            .collect()
    })
}

/// The value of `key="…"` in one tag's text.
fn attribute<'a>(tag: &'a str, key: &str) -> Option<&'a str> {
    let start = tag.find(&format!(" {key}=\""))? + key.len() + 3;
    let end = start + tag[start..].find('"')?;
    Some(&tag[start..end])
}

fn find(haystack: &[u8], needle: &[u8]) -> Option<usize> {
    haystack.windows(needle.len()).position(|w| w == needle)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::{write_points, write_rectilinear, VtkArray};

    #[test]
    fn a_written_grid_and_point_set_read_back_exactly() {
        let dir = tempfile::tempdir().unwrap();
        let grid = dir.path().join("g.vtr");
        let x = [0.0, 0.5, 1.25];
        let y = [0.0, 1.0];
        let z = [-1.0, 0.0, 2.0, 3.0];
        let cells: Vec<f64> = (0..6).map(|i| i as f64 * 0.1 - 0.2).collect();
        let vectors: Vec<f64> = (0..18).map(|i| i as f64 / 7.0).collect();
        write_rectilinear(
            &grid,
            [&x, &y, &z],
            &[
                VtkArray {
                    name: "velocity",
                    components: 3,
                    values: &vectors,
                },
                VtkArray {
                    name: "stress_invariant",
                    components: 1,
                    values: &cells,
                },
            ],
        )
        .unwrap();
        let read = read_vtk_arrays(&grid).unwrap();
        assert_eq!(read.get("Coordinates", "z").unwrap().values, z);
        assert_eq!(
            read.get("CellData", "stress_invariant").unwrap().values,
            cells
        );
        let velocity = read.get("CellData", "velocity").unwrap();
        assert_eq!((velocity.components, &velocity.values), (3, &vectors));
        assert!(read.get("CellData", "pressure").is_err());

        let points = dir.path().join("p.vtp");
        write_points(
            &points,
            &[[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]],
            &[VtkArray {
                name: "diameter",
                components: 1,
                values: &[0.1, 0.2],
            }],
        )
        .unwrap();
        let read = read_vtk_arrays(&points).unwrap();
        assert_eq!(
            read.get("Points", "").unwrap().values,
            [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
        );
        assert_eq!(
            read.get("PointData", "diameter").unwrap().values,
            [0.1, 0.2]
        );
    }

    #[test]
    fn a_file_without_raw_appended_data_is_refused_with_the_reason() {
        let error = parse(b"<?xml version=\"1.0\"?><VTKFile></VTKFile>").unwrap_err();
        assert!(error.contains("no raw appended data"), "{error}");
        let mut truncated = Vec::new();
        truncated.extend_from_slice(
            br#"<VTKFile byte_order="LittleEndian" header_type="UInt64"><CellData><DataArray type="Float64" Name="a" format="appended" offset="0"/></CellData>"#,
        );
        truncated.extend_from_slice(MARKER);
        truncated.push(b'_');
        truncated.extend_from_slice(&16u64.to_le_bytes());
        truncated.extend_from_slice(&1.0f64.to_le_bytes());
        let error = parse(&truncated).unwrap_err();
        assert!(error.contains("truncated data block for \"a\""), "{error}");
    }
}
