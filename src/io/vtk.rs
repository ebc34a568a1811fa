//! VTK XML output that ParaView opens: rectilinear-grid snapshots (`.vtr`) with cell data,
//! point sets (`.vtp` poly data, one vertex per particle) with point data, and the `.pvd`
//! collection that orders them in time, fields as part 0 and particles as part 1.
//!
//! Arrays are written as raw appended binary (little-endian `Float64`, each block preceded by
//! its `UInt64` byte count), which is compact and read by every VTK XML reader.

use super::write_atomic;
use std::fmt::Write as _;
use std::path::Path;

/// A named array, `components` values per cell (x fastest) or per point.
pub struct VtkArray<'a> {
    pub name: &'a str,
    pub components: usize,
    pub values: &'a [f64],
}

/// Writes a `.vtr` file for a grid with vertex coordinates `coordinates` (n + 1 per axis).
pub fn write_rectilinear(
    path: &Path,
    coordinates: [&[f64]; 3],
    arrays: &[VtkArray],
) -> std::io::Result<()> {
    let n = coordinates.map(|c| c.len().saturating_sub(1));
    let cells: usize = n.iter().product();
    let extent = format!("0 {} 0 {} 0 {}", n[0], n[1], n[2]);
    let mut xml = String::new();
    let mut blocks: Vec<&[f64]> = Vec::new();
    let mut offset = 0usize;
    writeln!(xml, r#"<?xml version="1.0"?>"#).unwrap();
    writeln!(
        xml,
        r#"<VTKFile type="RectilinearGrid" version="1.0" byte_order="LittleEndian" header_type="UInt64">"#
    )
    .unwrap();
    writeln!(xml, r#"  <RectilinearGrid WholeExtent="{extent}">"#).unwrap();
    writeln!(xml, r#"    <Piece Extent="{extent}">"#).unwrap();
    writeln!(xml, r#"      <CellData>"#).unwrap();
    for array in arrays {
        declare_array(&mut xml, array, cells, offset)?;
        offset += 8 + 8 * array.values.len();
        blocks.push(array.values);
    }
    writeln!(xml, r#"      </CellData>"#).unwrap();
    writeln!(xml, r#"      <Coordinates>"#).unwrap();
    for (axis, c) in coordinates.iter().enumerate() {
        writeln!(
            xml,
            r#"        <DataArray type="Float64" Name="{}" format="appended" offset="{offset}"/>"#,
            ["x", "y", "z"][axis]
        )
        .unwrap();
        offset += 8 + 8 * c.len();
        blocks.push(c);
    }
    writeln!(xml, r#"      </Coordinates>"#).unwrap();
    writeln!(xml, r#"    </Piece>"#).unwrap();
    writeln!(xml, r#"  </RectilinearGrid>"#).unwrap();
    write!(xml, r#"  <AppendedData encoding="raw">"#).unwrap();
    let mut bytes = xml.into_bytes();
    bytes.push(b'_');
    for block in blocks {
        bytes.extend_from_slice(&((8 * block.len()) as u64).to_le_bytes());
        for v in block {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
    }
    bytes.extend_from_slice(b"\n  </AppendedData>\n</VTKFile>\n");
    write_atomic(path, &bytes)
}

/// Writes the `<DataArray>` declaration of `array` (appended at `offset`), after checking it holds
/// `components` values for each of `items` cells or points.
fn declare_array(
    xml: &mut String,
    array: &VtkArray,
    items: usize,
    offset: usize,
) -> std::io::Result<()> {
    if array.values.len() != items * array.components {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            format!(
                "array {} has {} values, expected {}",
                array.name,
                array.values.len(),
                items * array.components
            ),
        ));
    }
    writeln!(
        xml,
        r#"        <DataArray type="Float64" Name="{}" NumberOfComponents="{}" format="appended" offset="{offset}"/>"#,
        array.name, array.components
    )
    .unwrap();
    Ok(())
}

/// Writes a `.vtp` file of `points` (one vertex each) with per-point `arrays`.
pub fn write_points(path: &Path, points: &[[f64; 3]], arrays: &[VtkArray]) -> std::io::Result<()> {
    let n = points.len();
    let mut xml = String::new();
    let mut blocks: Vec<Vec<u8>> = Vec::new();
    let mut offset = 0usize;
    let mut block = |values: Vec<u8>, offset: &mut usize| {
        *offset += 8 + values.len();
        blocks.push(values);
    };
    let floats = |v: &[f64]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>();
    writeln!(xml, r#"<?xml version="1.0"?>"#).unwrap();
    writeln!(
        xml,
        r#"<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian" header_type="UInt64">"#
    )
    .unwrap();
    writeln!(xml, "  <PolyData>").unwrap();
    writeln!(
        xml,
        r#"    <Piece NumberOfPoints="{n}" NumberOfVerts="{n}" NumberOfLines="0" NumberOfStrips="0" NumberOfPolys="0">"#
    )
    .unwrap();
    writeln!(xml, "      <PointData>").unwrap();
    for array in arrays {
        declare_array(&mut xml, array, n, offset)?;
        block(floats(array.values), &mut offset);
    }
    writeln!(xml, "      </PointData>").unwrap();
    writeln!(xml, "      <Points>").unwrap();
    writeln!(
        xml,
        r#"        <DataArray type="Float64" NumberOfComponents="3" format="appended" offset="{offset}"/>"#
    )
    .unwrap();
    block(floats(points.as_flattened()), &mut offset);
    writeln!(xml, "      </Points>").unwrap();
    writeln!(xml, "      <Verts>").unwrap();
    let ids: Vec<u8> = (0..n as i64).flat_map(|i| i.to_le_bytes()).collect();
    let offsets: Vec<u8> = (1..=n as i64).flat_map(|i| i.to_le_bytes()).collect();
    writeln!(
        xml,
        r#"        <DataArray type="Int64" Name="connectivity" format="appended" offset="{offset}"/>"#
    )
    .unwrap();
    block(ids, &mut offset);
    writeln!(
        xml,
        r#"        <DataArray type="Int64" Name="offsets" format="appended" offset="{offset}"/>"#
    )
    .unwrap();
    block(offsets, &mut offset);
    writeln!(xml, "      </Verts>").unwrap();
    writeln!(xml, "    </Piece>").unwrap();
    writeln!(xml, "  </PolyData>").unwrap();
    write!(xml, r#"  <AppendedData encoding="raw">"#).unwrap();
    let mut bytes = xml.into_bytes();
    bytes.push(b'_');
    for block in blocks {
        bytes.extend_from_slice(&(block.len() as u64).to_le_bytes());
        bytes.extend_from_slice(&block);
    }
    bytes.extend_from_slice(b"\n  </AppendedData>\n</VTKFile>\n");
    write_atomic(path, &bytes)
}

/// One file of a `.pvd` collection: its time, its part (0 fields, 1 particles) and its path
/// relative to the collection.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PvdEntry {
    pub time: f64,
    pub part: usize,
    pub file: String,
}

/// Writes a `.pvd` collection of `entries`.
pub fn write_pvd(path: &Path, entries: &[PvdEntry]) -> std::io::Result<()> {
    let mut xml = String::new();
    writeln!(xml, r#"<?xml version="1.0"?>"#).unwrap();
    writeln!(
        xml,
        r#"<VTKFile type="Collection" version="1.0" byte_order="LittleEndian">"#
    )
    .unwrap();
    writeln!(xml, "  <Collection>").unwrap();
    for PvdEntry { time, part, file } in entries {
        writeln!(
            xml,
            r#"    <DataSet timestep="{time:e}" group="" part="{part}" file="{file}"/>"#
        )
        .unwrap();
    }
    writeln!(xml, "  </Collection>").unwrap();
    writeln!(xml, "</VTKFile>").unwrap();
    write_atomic(path, xml.as_bytes())
}
