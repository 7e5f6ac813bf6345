//! Reading a mesh from an STL file, ASCII or binary, with `stl_io`.

use super::{TriMesh, mesh_error};
use crate::{Real, Result, Vec3};
use std::collections::HashMap;
use std::io::Cursor;
use std::path::Path;

/// Most bytes of a mesh file (STL) gbpm reads: 1 GiB, 20 million binary triangles, far
/// beyond any wall a run can afford to test every sphere against.
pub const MAX_MESH_FILE_BYTES: u64 = 1 << 30;

impl TriMesh {
    /// Reads an ASCII or binary STL file, its coordinates multiplied by `scale`.
    ///
    /// Vertices that are bitwise equal as read (STL repeats each vertex for every facet) are
    /// welded into one, -0 and +0 alike; nothing else is merged, so a crack in the file stays a
    /// crack. The stored facet normals are ignored: normals follow the vertex order. A binary
    /// file whose header happens to begin with `solid` (some exporters write that) is read as
    /// binary when its size is exactly that of its facet count.
    ///
    /// Errors, each naming the file and, where there is one, the triangle (0-based, in file
    /// order): the file unreadable or not STL, no triangle, a non-finite coordinate, a
    /// degenerate (zero-area) triangle, a `scale` not finite and > 0.
    pub fn from_stl(path: impl AsRef<Path>, scale: Real) -> Result<TriMesh> {
        let path = path.as_ref();
        if !(scale.is_finite() && scale > 0.0) {
            return Err(mesh_error(
                path,
                None,
                format!("scale {scale} must be finite and > 0"),
            ));
        }
        let mut bytes = crate::fs::read_regular(path, MAX_MESH_FILE_BYTES, "mesh file")?;
        if is_binary_with_solid_header(&bytes) {
            // stl_io takes any file beginning with "solid " for ASCII; the binary reader
            // ignores the header, so blank it.
            bytes[..5].fill(0);
        }
        let mut cursor = Cursor::new(bytes);
        let reader = stl_io::create_stl_reader(&mut cursor)
            .map_err(|e| mesh_error(path, None, format!("not an ASCII or binary STL file: {e}")))?;

        let mut weld: HashMap<[u32; 3], u32> = HashMap::new();
        let mut vertices = Vec::new();
        let mut triangles = Vec::new();
        for (t, facet) in reader.enumerate() {
            let facet = facet.map_err(|e| {
                mesh_error(
                    path,
                    Some(t),
                    format!("unreadable facet (malformed or truncated file): {e}"),
                )
            })?;
            let mut triangle = [0u32; 3];
            for (k, v) in facet.vertices.iter().enumerate() {
                if !v.0.iter().all(|x| x.is_finite()) {
                    return Err(mesh_error(
                        path,
                        Some(t),
                        format!(
                            "vertex {k} has a non-finite coordinate ({}, {}, {})",
                            v.0[0], v.0[1], v.0[2]
                        ),
                    ));
                }
                // Adding +0 turns -0 into +0, so both weld.
                let key = v.0.map(|x| (x + 0.0).to_bits());
                triangle[k] = *weld.entry(key).or_insert_with(|| {
                    let [x, y, z] = v.0.map(|x| x as Real * scale);
                    vertices.push(Vec3::new(x, y, z));
                    vertices.len() as u32 - 1
                });
            }
            triangles.push(triangle);
        }
        TriMesh::build(vertices, triangles, path)
    }
}

/// A binary STL whose 80-byte header begins with "solid": its size is exactly 84 bytes plus 50
/// per facet of its count. (An ASCII file would need a size of gigabytes to match: the count
/// read from its text bytes 80..84 is at least 0x09090909.)
fn is_binary_with_solid_header(bytes: &[u8]) -> bool {
    if bytes.len() < 84 || !bytes.starts_with(b"solid") {
        return false;
    }
    let count = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as u64;
    bytes.len() as u64 == 84 + 50 * count
}
