//! Vertex normals by area-weighted averaging of the face normals
//! (ARCHITECTURE.md, "Illumination": where no analytic normal is known).

use glam::DVec3;

/// One normal per position: the sum of the unnormalized face normals
/// `(p1 - p0) x (p2 - p0)` of the triangles around the vertex (each as long
/// as twice its triangle's area, so the sum is area-weighted), normalized.
/// A vertex in no triangle, or whose faces cancel, gets the zero vector.
///
/// # Panics
///
/// If an index is out of range.
pub fn averaged_normals(positions: &[DVec3], indices: &[[u32; 3]]) -> Vec<DVec3> {
    let mut sum = vec![DVec3::ZERO; positions.len()];
    for t in indices {
        let p = t.map(|i| positions[i as usize]);
        let face = (p[1] - p[0]).cross(p[2] - p[0]);
        for &i in t {
            sum[i as usize] += face;
        }
    }
    sum.into_iter().map(DVec3::normalize_or_zero).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_faces_by_area() {
        // Vertex 0 is shared by a unit right triangle in z = 0 (normal +z,
        // area 1/2) and one in x = 0 of area 2 (normal +x): the sum is
        // (4, 0, 1) before normalizing.
        let p = [
            DVec3::ZERO,
            DVec3::X,
            DVec3::Y,
            DVec3::new(0.0, 2.0, 0.0),
            DVec3::new(0.0, 0.0, 2.0),
        ];
        let n = averaged_normals(&p, &[[0, 1, 2], [0, 3, 4]]);
        assert_eq!(n[0], DVec3::new(4.0, 0.0, 1.0).normalize());
        assert_eq!(n[1], DVec3::Z);
        assert_eq!(n[3], DVec3::X);
    }
}
