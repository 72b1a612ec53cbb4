//! An open cylinder in f64: the classic surface for Mach bands.

use std::f64::consts::PI;

use glam::DVec3;

use crate::oracle3d::{Cull, Material, Mesh, Shading};

/// The side of a cylinder around the y axis, radius `radius`, from
/// `y = -height / 2` to `height / 2`, of `slices` sectors (at least 3) and
/// `stacks` bands (at least 1), with the analytic normals (radial,
/// horizontal); no caps.
///
/// Vertices: `stacks + 1` rings of `slices` from the bottom up, vertex `j`
/// of a ring at azimuth `2 pi j / slices` from +z towards +x (as
/// [`super::uv_sphere`]); the seam is shared. Triangles: `2 slices stacks`,
/// counter-clockwise seen from outside; each quad is planar, so its
/// diagonal is no polygon edge.
pub fn cylinder(
    radius: f64,
    height: f64,
    slices: u32,
    stacks: u32,
    material: Material,
    shading: Shading,
) -> Mesh {
    assert!(slices >= 3 && stacks >= 1, "too few slices or stacks");
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    for i in 0..=stacks {
        let y = height * (f64::from(i) / f64::from(stacks) - 0.5);
        for j in 0..slices {
            let phi = 2.0 * PI * f64::from(j) / f64::from(slices);
            let n = DVec3::new(phi.sin(), 0.0, phi.cos());
            positions.push(n * radius + DVec3::Y * y);
            normals.push(n);
        }
    }
    let at = |i: u32, j: u32| i * slices + j % slices;
    let mut indices = Vec::new();
    for i in 0..stacks {
        for j in 0..slices {
            let (a, b) = (at(i, j), at(i, j + 1));
            let (c, d) = (at(i + 1, j), at(i + 1, j + 1));
            // Seen from outside, +x lies to the right of +z.
            indices.push([a, b, d]);
            indices.push([a, d, c]);
        }
    }
    Mesh::new(positions, normals, indices, material, shading, Cull::Back)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn faces_point_outwards_and_the_count_is_right() {
        let m = crate::scene3d::material(0.1, 0.5, 0.5, 8, DVec3::ONE);
        let c = cylinder(1.0, 2.0, 10, 3, m, Shading::Gouraud);
        assert_eq!(c.indices.len(), 60);
        assert_eq!(c.positions.len(), 40);
        for t in &c.indices {
            let p = t.map(|i| c.positions[i as usize]);
            let n = (p[1] - p[0]).cross(p[2] - p[0]);
            let centre = (p[0] + p[1] + p[2]) / 3.0;
            let outward = DVec3::new(centre.x, 0.0, centre.z);
            assert!(n.dot(outward) > 0.0, "triangle {t:?} faces inwards");
            assert!(n.y.abs() < 1e-12, "side faces are vertical");
        }
    }
}
