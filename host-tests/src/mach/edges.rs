//! The polygon edges of a mesh as the camera sees them: where Gouraud's
//! interpolated intensity may change slope.

use std::collections::HashMap;

use glam::{DVec2, DVec3};

use super::image::Channel;
use crate::oracle3d::{is_front, Mesh, Scene, ScreenVertex, Transforms};

/// One edge between two visible, front-facing triangles that do not lie in
/// one plane, on the screen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScreenEdge {
    /// One end, snapped to the subpixel grid (pixels, y down).
    pub a: DVec2,
    /// The other end.
    pub b: DVec2,
    /// The mesh vertices at its ends.
    pub vertices: [u32; 2],
    /// The angle between the two faces' normals, in radians.
    pub dihedral: f64,
    /// Gouraud meshes: the oracle's clamped intensity at each end, as luma
    /// on the 8-bit scale (0 for the other methods).
    pub intensity: [f64; 2],
}

impl ScreenEdge {
    /// Points along the edge, about `step` pixels apart, both ends
    /// included.
    pub fn points(&self, step: f64) -> impl Iterator<Item = DVec2> + '_ {
        let n = ((self.b - self.a).length() / step).ceil().max(1.0) as usize;
        (0..=n).map(move |i| self.a.lerp(self.b, i as f64 / n as f64))
    }
}

/// The angle below which two faces count as one polygon: the diagonal of a
/// planar quad (a UV sphere's or a cylinder's) is no edge of the surface,
/// whatever the rounding of its corners to `I16F16` tilts it by.
pub const COPLANAR: f64 = 1e-3;

/// The polygon edges of `mesh` in `scene`: every edge shared by two
/// triangles that both face the camera, lie wholly inside the view volume
/// and meet at more than `min_angle` radians, with its ends where the
/// pipeline puts them (projected, mapped to the viewport and snapped).
///
/// Silhouette edges (one face turned away) and the mesh's open borders are
/// not polygon edges inside the silhouette, so they are left out. Whether
/// another part of the scene hides an edge is not examined: the analysis
/// scenes are single convex meshes, where every front face is seen.
pub fn polygon_edges(scene: &Scene, mesh: &Mesh, min_angle: f64) -> Vec<ScreenEdge> {
    let cfg = scene.config();
    let lights = scene.view_lights();
    let tf = Transforms::new(scene, mesh);
    let screen: Vec<Option<ScreenVertex>> = (0..mesh.positions.len() as u32)
        .map(|i| {
            let v = tf.vertex(mesh, &lights, i);
            let c = v.clip;
            let inside = c.w > 0.0 && [c.x, c.y, c.z].iter().all(|q| q.abs() <= c.w);
            inside.then(|| ScreenVertex::new(&v, &cfg))
        })
        .collect();
    let face = |t: &[u32; 3]| -> DVec3 {
        let p = t.map(|i| mesh.positions[i as usize]);
        (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero()
    };
    let visible = |t: &[u32; 3]| -> bool {
        match t.map(|i| screen[i as usize]) {
            [Some(a), Some(b), Some(c)] => is_front(&[a, b, c]),
            _ => false,
        }
    };
    let mut shared: HashMap<(u32, u32), Vec<usize>> = HashMap::new();
    for (k, t) in mesh.indices.iter().enumerate() {
        for e in 0..3 {
            let (i, j) = (t[e], t[(e + 1) % 3]);
            shared.entry((i.min(j), i.max(j))).or_default().push(k);
        }
    }
    let mut edges: Vec<ScreenEdge> = shared
        .into_iter()
        .filter_map(|((i, j), tris)| {
            let [t0, t1] = tris[..] else { return None };
            let (f0, f1) = (&mesh.indices[t0], &mesh.indices[t1]);
            if !(visible(f0) && visible(f1)) {
                return None;
            }
            let dihedral = face(f0).dot(face(f1)).clamp(-1.0, 1.0).acos();
            if dihedral <= min_angle {
                return None;
            }
            let (a, b) = (screen[i as usize]?, screen[j as usize]?);
            let luma = |v: ScreenVertex| Channel::Luma.of((v.intensity * 255.0).to_array());
            Some(ScreenEdge {
                a: a.snapped,
                b: b.snapped,
                vertices: [i, j],
                dihedral,
                intensity: [luma(a), luma(b)],
            })
        })
        .collect();
    edges.sort_by_key(|e| e.vertices);
    edges
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use super::*;
    use crate::mach::cylinder_scene;
    use crate::oracle3d::{Cull, Shading};
    use crate::scene3d::material;

    #[test]
    fn a_cylinders_edges_are_its_vertical_sides_not_its_diagonals() {
        let s = cylinder_scene(8, Shading::Gouraud, 0);
        let edges = polygon_edges(s.oracle(), &s.meshes[0].mesh, COPLANAR);
        // Four facets face the camera: three edges between them.
        assert_eq!(edges.len(), 3, "{edges:?}");
        for e in &edges {
            assert!((e.dihedral - PI / 4.0).abs() < 1e-4, "{e:?}");
            assert!((e.a.x - e.b.x).abs() <= 1.0 / 16.0, "{e:?} is not vertical");
            assert!((e.a.y - e.b.y).abs() > 100.0, "{e:?} is no side");
            assert!((e.intensity[0] - e.intensity[1]).abs() < 1e-9);
        }
    }

    #[test]
    fn a_planar_quad_has_none() {
        let s = cylinder_scene(8, Shading::Gouraud, 0);
        let quad = Mesh::new(
            vec![
                DVec3::new(-1.0, -1.0, 0.0),
                DVec3::new(1.0, -1.0, 0.0),
                DVec3::new(1.0, 1.0, 0.0),
                DVec3::new(-1.0, 1.0, 0.0),
            ],
            vec![DVec3::Z; 4],
            vec![[0, 1, 2], [0, 2, 3]],
            material(0.1, 0.9, 0.0, 1, DVec3::ONE),
            Shading::Gouraud,
            Cull::Back,
        );
        assert!(polygon_edges(s.oracle(), &quad, COPLANAR).is_empty());
        // Folded along its diagonal, it has one.
        let mut folded = quad;
        folded.positions[3].z = 0.5;
        let edges = polygon_edges(s.oracle(), &folded, COPLANAR);
        assert_eq!(edges.len(), 1);
        assert_eq!(edges[0].vertices, [0, 2]);
    }
}
