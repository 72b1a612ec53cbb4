//! The UV sphere of the benchmark sphere and the report's scenes, in f64.

use std::f64::consts::PI;

use glam::DVec3;

use crate::oracle3d::{Cull, Material, Mesh, Shading};

/// A UV sphere of `stacks` bands (at least 2) and `slices` sectors (at
/// least 3) around the origin, radius `radius`, with the analytic normals
/// (the radius direction).
///
/// Vertices: the north pole (+y), then `stacks - 1` rings of `slices`
/// vertices from north to south (ring `i` at polar angle `i pi / stacks`,
/// vertex `j` at azimuth `2 pi j / slices` from +z towards +x), then the
/// south pole; the seam is shared, not duplicated, so the mesh is closed.
/// Triangles: `2 slices (stacks - 1)`, counter-clockwise seen from outside.
pub fn uv_sphere(
    radius: f64,
    stacks: u32,
    slices: u32,
    material: Material,
    shading: Shading,
) -> Mesh {
    assert!(stacks >= 2 && slices >= 3, "too few stacks or slices");
    let mut normals = vec![DVec3::Y];
    for i in 1..stacks {
        let theta = f64::from(i) * PI / f64::from(stacks);
        for j in 0..slices {
            let phi = 2.0 * PI * f64::from(j) / f64::from(slices);
            normals.push(DVec3::new(
                theta.sin() * phi.sin(),
                theta.cos(),
                theta.sin() * phi.cos(),
            ));
        }
    }
    normals.push(-DVec3::Y);
    let south = normals.len() as u32 - 1;
    let ring = |i: u32, j: u32| 1 + (i - 1) * slices + j % slices;
    let mut indices = Vec::new();
    for j in 0..slices {
        // Azimuth grows from +z towards +x: seen from outside, the next
        // vertex of a ring lies to the right on the northern side.
        indices.push([0, ring(1, j), ring(1, j + 1)]);
    }
    for i in 1..stacks - 1 {
        for j in 0..slices {
            let (a, b) = (ring(i, j), ring(i, j + 1));
            let (c, d) = (ring(i + 1, j), ring(i + 1, j + 1));
            indices.push([a, c, d]);
            indices.push([a, d, b]);
        }
    }
    for j in 0..slices {
        indices.push([south, ring(stacks - 1, j + 1), ring(stacks - 1, j)]);
    }
    let positions = normals.iter().map(|n| *n * radius).collect();
    Mesh::new(positions, normals, indices, material, shading, Cull::Back)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn faces_point_outwards_and_the_count_is_right() {
        let m = crate::scene3d::material(0.1, 0.5, 0.5, 8, DVec3::ONE);
        let s = uv_sphere(1.0, 16, 32, m, Shading::Gouraud);
        assert_eq!(s.indices.len(), 960);
        assert_eq!(s.positions.len(), 2 + 15 * 32);
        for t in &s.indices {
            let p = t.map(|i| s.positions[i as usize]);
            let n = (p[1] - p[0]).cross(p[2] - p[0]);
            let c = (p[0] + p[1] + p[2]) / 3.0;
            assert!(n.dot(c) > 0.0, "triangle {t:?} faces inwards");
        }
    }
}
