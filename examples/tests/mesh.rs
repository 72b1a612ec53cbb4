//! Host-side meshes: the UV sphere's layout, counts, winding and normals,
//! area-weighted averaged normals, and the conversion to the core's formats.

use std::collections::HashMap;

use fixel_examples::mesh::{
    averaged_normals, cross, dot, normalize, uv_sphere, uv_sphere_triangles, uv_sphere_vertices,
    ConvertError, F64Mesh, MeshData,
};

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[test]
fn the_reference_sphere_has_960_triangles_and_482_vertices() {
    assert_eq!(uv_sphere_triangles(16, 32), 960);
    assert_eq!(uv_sphere_vertices(16, 32), 482);
    for (stacks, slices) in [(2, 3), (3, 4), (16, 32), (7, 11)] {
        let s = uv_sphere([0.0; 3], 1.0, stacks, slices);
        assert_eq!(s.positions.len() as u64, uv_sphere_vertices(stacks, slices));
        assert_eq!(s.normals.len(), s.positions.len());
        assert_eq!(
            s.indices.len() as u64,
            u64::from(stacks * slices * 2 - 2 * slices)
        );
    }
}

#[test]
fn the_sphere_follows_its_documented_layout() {
    let (stacks, slices) = (16u32, 32u32);
    let c = [0.5, -2.0, 3.0];
    let r = 1.5;
    let s = uv_sphere(c, r, stacks, slices);
    assert_eq!(s.positions[0], [0.5, -0.5, 3.0]);
    assert_eq!(*s.positions.last().unwrap(), [0.5, -3.5, 3.0]);
    for i in 1..stacks {
        for j in 0..slices {
            let theta = std::f64::consts::PI * f64::from(i) / f64::from(stacks);
            let phi = std::f64::consts::TAU * f64::from(j) / f64::from(slices);
            let d = [
                theta.sin() * phi.sin(),
                theta.cos(),
                theta.sin() * phi.cos(),
            ];
            let k = (1 + (i - 1) * slices + j) as usize;
            for a in 0..3 {
                assert!((s.positions[k][a] - (c[a] + r * d[a])).abs() < 1e-12);
                assert!((s.normals[k][a] - d[a]).abs() < 1e-12);
            }
        }
    }
}

#[test]
fn the_sphere_is_closed_and_counter_clockwise_from_outside() {
    let c = [1.0, 2.0, -1.0];
    let s = uv_sphere(c, 2.0, 16, 32);
    // Every directed edge once, and its reverse once: a closed, consistently
    // oriented surface.
    let mut edges: HashMap<(u32, u32), usize> = HashMap::new();
    for t in &s.indices {
        for k in 0..3 {
            *edges.entry((t[k], t[(k + 1) % 3])).or_default() += 1;
        }
        let p = t.map(|i| s.positions[i as usize]);
        let face = cross(sub(p[1], p[0]), sub(p[2], p[0]));
        let centroid = [0, 1, 2].map(|a| (p[0][a] + p[1][a] + p[2][a]) / 3.0);
        // Counter-clockwise from outside: the face normal points away from
        // the center.
        assert!(dot(face, sub(centroid, c)) > 0.0, "{t:?}");
    }
    assert!(edges.values().all(|&n| n == 1));
    assert!(edges.keys().all(|&(a, b)| edges.contains_key(&(b, a))));
    // Analytic normals are unit radius directions.
    for (p, n) in s.positions.iter().zip(&s.normals) {
        let d = normalize(sub(*p, c)).unwrap();
        assert!((dot(d, *n) - 1.0).abs() < 1e-12);
    }
}

#[test]
fn averaged_normals_weight_faces_by_area() {
    // Vertex 0 is shared by a unit right triangle in z = 0 (normal +z, area
    // 1/2) and one in x = 0 of area 2 (normal +x): the sum is (4, 0, 1).
    let p = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 2.0, 0.0],
        [0.0, 0.0, 2.0],
    ];
    let n = averaged_normals(&p, &[[0, 1, 2], [0, 3, 4]]);
    let expected = normalize([4.0, 0.0, 1.0]).unwrap();
    assert_eq!(n[0], Some(expected));
    assert_eq!(n[1], Some([0.0, 0.0, 1.0]));
    assert_eq!(n[3], Some([1.0, 0.0, 0.0]));
    // Unused vertex: none.
    assert_eq!(averaged_normals(&p, &[[0, 1, 2]])[4], None);
}

#[test]
fn averaged_normals_of_the_sphere_approach_the_analytic_ones() {
    let s = uv_sphere([0.0; 3], 1.0, 16, 32);
    let avg = averaged_normals(&s.positions, &s.indices);
    let mut worst: f64 = 1.0;
    for (a, n) in avg.iter().zip(&s.normals) {
        worst = worst.min(dot(a.unwrap(), *n));
    }
    // Within 2.5 degrees of the radius direction (measured: 1.93 degrees,
    // on the rings next to the poles, where the one-triangle cap cells
    // above a vertex weigh less than the two-triangle cells below it).
    let degrees = worst.acos().to_degrees();
    assert!(degrees < 2.5, "{degrees}");
    // The poles are exact by symmetry.
    assert!((avg[0].unwrap()[1] - 1.0).abs() < 1e-12);
}

#[test]
fn conversion_rounds_to_the_core_formats_and_refuses_what_does_not_fit() {
    let s = uv_sphere([0.0; 3], 1.0, 16, 32);
    let data = MeshData::from_f64(&s).unwrap();
    let mesh = data.mesh().unwrap();
    assert_eq!(mesh.len(), 960);
    for (p, q) in s.positions.iter().zip(&data.positions) {
        for a in 0..3 {
            assert!((q[a].to_num::<f64>() - p[a]).abs() <= 0.5 / 65536.0);
        }
    }
    for (n, q) in s.normals.iter().zip(&data.normals) {
        for a in 0..3 {
            assert!((q[a].to_num::<f64>() - n[a]).abs() <= 0.5 / f64::from(1u32 << 30) + 1e-15);
        }
    }
    let far = F64Mesh {
        positions: vec![[0.0, 40000.0, 0.0]],
        normals: vec![[0.0, 0.0, 1.0]],
        indices: vec![],
    };
    assert_eq!(
        MeshData::from_f64(&far),
        Err(ConvertError::Position {
            vertex: 0,
            axis: 1,
            value: 40000.0
        })
    );
    let zero = F64Mesh {
        normals: vec![[0.0; 3]],
        positions: vec![[0.0; 3]],
        indices: vec![],
    };
    assert_eq!(
        MeshData::from_f64(&zero),
        Err(ConvertError::Normal { vertex: 0 })
    );
}
