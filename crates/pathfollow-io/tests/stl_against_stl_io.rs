//! The STL reader against the `stl_io` crate, an independent writer and reader: binary
//! files `stl_io` writes, and ASCII files `stl_io` reads, give the same triangles here.

use pathfollow_io::Model;

/// The triangles of a UV sphere (the benchmarks' mesh), as `stl_io` writes them.
fn sphere_triangles(n: u32) -> Vec<stl_io::Triangle> {
    let mesh = pathfollow_core::mesh::Mesh::uv_sphere(n);
    mesh.indices
        .chunks_exact(3)
        .map(|t| {
            let v = |i: u32| {
                let p = mesh.positions[i as usize];
                stl_io::Vertex::new([p.x, p.y, p.z])
            };
            stl_io::Triangle {
                normal: stl_io::Normal::new([0.0, 0.0, 0.0]),
                vertices: [v(t[0]), v(t[1]), v(t[2])],
            }
        })
        .collect()
}

fn corners(model: &Model) -> Vec<[f32; 3]> {
    model
        .mesh
        .indices
        .iter()
        .map(|&i| model.mesh.positions[i as usize].to_array())
        .collect()
}

#[test]
fn binary_files_stl_io_writes_read_the_same() {
    let triangles = sphere_triangles(24);
    let mut bytes = Vec::new();
    stl_io::write_stl(&mut bytes, triangles.iter()).unwrap();
    let ours = Model::parse_stl_bytes(&bytes, "sphere.stl").unwrap();
    assert_eq!(ours.mesh.triangle_count(), triangles.len());
    let theirs: Vec<[f32; 3]> = triangles
        .iter()
        .flat_map(|t| t.vertices.iter().map(|v| [v[0], v[1], v[2]]))
        .collect();
    assert_eq!(corners(&ours), theirs);
    // every normal a unit vector, all on the same side of the sphere (the winding's)
    let sides: Vec<bool> = ours
        .mesh
        .indices
        .chunks_exact(3)
        .map(|t| {
            let n = ours.mesh.normals[t[0] as usize];
            assert!((n.length() - 1.0).abs() < 1e-5);
            let centre = t
                .iter()
                .map(|&i| ours.mesh.positions[i as usize])
                .sum::<glam::Vec3>();
            centre.dot(n) > 0.0
        })
        .collect();
    assert!(
        sides.iter().all(|&s| s == sides[0]),
        "consistent winding gives one side"
    );
}

#[test]
fn ascii_files_read_as_stl_io_reads_them() {
    let triangles = sphere_triangles(8);
    let mut text = String::from("solid sphere\n");
    for t in &triangles {
        text += "  facet normal 0 0 0\n    outer loop\n";
        for v in &t.vertices {
            text += &format!("      vertex {:e} {:e} {:e}\n", v[0], v[1], v[2]);
        }
        text += "    endloop\n  endfacet\n";
    }
    text += "endsolid sphere\n";
    let ours = Model::parse_stl_bytes(text.as_bytes(), "sphere.stl").unwrap();
    let theirs = stl_io::read_stl(&mut std::io::Cursor::new(text.as_bytes())).unwrap();
    let theirs: Vec<[f32; 3]> = theirs
        .faces
        .iter()
        .flat_map(|f| {
            f.vertices.iter().map(|&i| {
                let v = theirs.vertices[i];
                [v[0], v[1], v[2]]
            })
        })
        .collect();
    assert_eq!(corners(&ours), theirs);
}
