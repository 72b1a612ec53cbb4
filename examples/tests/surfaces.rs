//! The mesh kinds made by the core's generators: each is exactly what the
//! generator writes (moved, turned or re-averaged as documented), with its
//! default culling, and bad values name their key.

use fixel::fixed::types::{I16F16, I2F30};
use fixel::surface::{
    average_normals, cone, cone_counts, cylinder, cylinder_counts, teapot, teapot_counts, torus,
    torus_counts, uv_sphere, uv_sphere_counts, Counts, MeshBuf, SurfaceError,
};
use fixel::{Cull, Target, Z_FAR};
use fixel_examples::mesh::MeshData;
use fixel_examples::render::{render_world, Mode};
use fixel_examples::scene::{MeshSpec, World};

fn scene(mesh: &str) -> String {
    format!(
        r#"{{ "width": 64, "height": 48,
        "camera": {{ "eye": [0, 1, 8], "target": [0, 0, 0],
                    "perspective": {{ "fov_y_deg": 45, "near": 1, "far": 30 }} }},
        "ambient": [1, 1, 1],
        "lights": [ {{ "directional": {{ "direction": [-1, -1, -1], "color": [1, 1, 1] }} }} ],
        "materials": {{ "m": {{ "ka": 0.2, "kd": 0.7, "ks": 0.5, "n": 16 }} }},
        "meshes": [ {{ {mesh}, "material": "m" }} ] }}"#
    )
}

fn mesh(text: &str) -> MeshSpec {
    let world = World::from_json(&scene(text)).unwrap_or_else(|e| panic!("{text}: {e}"));
    // Every kind is drawn, in both modes.
    for mode in [Mode::Exact, Mode::Fast] {
        let frame = render_world(&world, mode).unwrap();
        assert!(
            frame.pixels().iter().any(|p| p.z < Z_FAR),
            "{text}: nothing drawn"
        );
        assert_eq!(frame.width(), 64);
    }
    world.meshes.into_iter().next().unwrap()
}

fn refused(text: &str, path: &str, message: &str) {
    let err = World::from_json(&scene(text)).unwrap_err();
    assert_eq!(err.path(), path, "{err}");
    assert!(err.message().contains(message), "{err}");
}

/// What a generator writes into storage of `counts`.
fn generated(
    counts: Counts,
    run: impl FnOnce(MeshBuf<'_>) -> Result<Counts, SurfaceError>,
) -> MeshData {
    let mut positions = vec![[I16F16::ZERO; 3]; counts.vertices];
    let mut normals = vec![[I2F30::ZERO; 3]; counts.vertices];
    let mut indices = vec![[0u16; 3]; counts.triangles];
    let wrote = run(MeshBuf {
        positions: &mut positions,
        normals: &mut normals,
        indices: &mut indices,
    })
    .unwrap();
    assert_eq!(wrote, counts);
    MeshData {
        positions,
        normals,
        indices,
    }
}

fn l(x: f64) -> I16F16 {
    I16F16::from_num(x)
}

#[test]
fn a_sphere_is_the_core_uv_sphere_moved_to_its_center() {
    let m = mesh(
        r#""sphere": { "center": [0.5, -0.25, 1], "radius": 1.5, "stacks": 6, "slices": 10 }"#,
    );
    let mut want = generated(uv_sphere_counts(6, 10), |o| uv_sphere(l(1.5), 6, 10, o));
    for p in &mut want.positions {
        *p = [p[0] + l(0.5), p[1] - l(0.25), p[2] + l(1.0)];
    }
    assert_eq!(m.data, want);
    assert_eq!((m.data.positions.len(), m.data.indices.len()), (52, 100));
    assert_eq!(m.cull, Cull::Back);
}

#[test]
fn cylinders_and_cones_with_and_without_caps() {
    let m = mesh(r#""cylinder": { "radius": 1, "height": 2, "slices": 10 }"#);
    let want = generated(cylinder_counts(10, 1, true), |o| {
        cylinder(l(1.0), l(2.0), 10, 1, true, o)
    });
    assert_eq!(m.data, want);
    // Two rings of the side, two caps of center and rim: 20 + 22.
    assert_eq!((m.data.positions.len(), m.data.indices.len()), (42, 40));
    assert_eq!(m.cull, Cull::Back);
    let m = mesh(
        r#""cylinder": { "radius": 1, "height": 2, "slices": 10, "stacks": 3, "caps": false }"#,
    );
    assert_eq!(
        m.data,
        generated(cylinder_counts(10, 3, false), |o| cylinder(
            l(1.0),
            l(2.0),
            10,
            3,
            false,
            o
        ))
    );
    assert_eq!(m.cull, Cull::None);
    let m = mesh(r#""cone": { "radius": 1, "height": 2, "slices": 12 }"#);
    assert_eq!(
        m.data,
        generated(cone_counts(12, true), |o| cone(l(1.0), l(2.0), 12, true, o))
    );
    assert_eq!(m.cull, Cull::Back);
    let m = mesh(r#""cone": { "radius": 1, "height": 2, "slices": 12, "caps": false }"#);
    assert_eq!((m.data.positions.len(), m.cull), (24, Cull::None));
}

#[test]
fn a_torus_is_closed() {
    let m = mesh(r#""torus": { "major": 1.5, "minor": 0.5, "rings": 16, "sides": 8 }"#);
    assert_eq!(
        m.data,
        generated(torus_counts(16, 8), |o| torus(l(1.5), l(0.5), 16, 8, o))
    );
    assert_eq!(
        (m.data.positions.len(), m.data.indices.len(), m.cull),
        (128, 256, Cull::Back)
    );
}

#[test]
fn the_teapot_stands_y_up() {
    let m = mesh(r#""teapot": { "segments": 4 }"#);
    let z_up = generated(teapot_counts(4), |o| teapot(4, o));
    assert_eq!(m.data.indices, z_up.indices);
    for (k, (p, q)) in m.data.positions.iter().zip(&z_up.positions).enumerate() {
        assert_eq!(*p, [q[0], q[2], -q[1]], "vertex {k}");
    }
    for (n, q) in m.data.normals.iter().zip(&z_up.normals) {
        assert_eq!(*n, [q[0], q[2], -q[1]]);
    }
    // The bottom at y = 0, the knob at 3.15, the spout's tip towards +x.
    let ys = m.data.positions.iter().map(|p| p[1].to_num::<f64>());
    let (lo, hi) = ys.fold((f64::MAX, f64::MIN), |(a, b), y| (a.min(y), b.max(y)));
    assert_eq!(lo, 0.0);
    assert!((hi - 3.15).abs() < 1e-4, "{hi}");
    let xs = m.data.positions.iter().map(|p| p[0].to_num::<f64>());
    let right = xs.fold(f64::MIN, f64::max);
    assert!((right - 3.43).abs() < 0.01, "{right}");
    // 32 patches of (4 + 1)^2 vertices; open, so nothing is culled.
    assert_eq!(
        (m.data.positions.len(), m.data.indices.len(), m.cull),
        (800, 1024, Cull::None)
    );
}

#[test]
fn averaged_normals_come_from_the_core() {
    let m = mesh(
        r#""torus": { "major": 2, "minor": 0.5, "rings": 12, "sides": 6 }, "normals": "averaged""#,
    );
    let mut want = vec![[I2F30::ZERO; 3]; m.data.positions.len()];
    average_normals(&m.data.positions, &m.data.indices, &mut want).unwrap();
    assert_eq!(m.data.normals, want);
    let analytic = mesh(r#""torus": { "major": 2, "minor": 0.5, "rings": 12, "sides": 6 }"#);
    assert_eq!(analytic.data.positions, m.data.positions);
    assert_ne!(analytic.data.normals, m.data.normals);
}

#[test]
fn bad_surface_parameters_name_their_key() {
    refused(
        r#""cylinder": { "radius": 0, "height": 2, "slices": 10 }"#,
        "meshes[0].cylinder.radius",
        "the radius must be positive and at most 16384 (2^14), found 0",
    );
    refused(
        r#""cylinder": { "radius": 1, "height": 16385, "slices": 10 }"#,
        "meshes[0].cylinder.height",
        "the height must be positive and at most 16384 (2^14), found 16385",
    );
    refused(
        r#""cylinder": { "radius": 1, "height": 1, "slices": 2 }"#,
        "meshes[0].cylinder.slices",
        "must be at least 3, found 2",
    );
    refused(
        r#""cylinder": { "radius": 1, "height": 1, "slices": 8, "stacks": 0 }"#,
        "meshes[0].cylinder.stacks",
        "must be at least 1, found 0",
    );
    refused(
        r#""cylinder": { "radius": 1, "height": 1, "slices": 300, "stacks": 300 }"#,
        "meshes[0].cylinder",
        "300 slices x 300 stacks make (stacks + 1) slices + 2 (slices + 1) = 90902 vertices, at most 65536 allowed",
    );
    refused(
        r#""cone": { "radius": 1, "height": 1, "slices": 70000 }"#,
        "meshes[0].cone.slices",
        "70000 is too many: a mesh has at most 65536 vertices",
    );
    refused(
        r#""cone": { "radius": 1, "height": 1, "slices": 30000 }"#,
        "meshes[0].cone",
        "30000 slices make 3 slices + 1 = 90001 vertices",
    );
    refused(
        r#""torus": { "major": 1, "minor": 1, "rings": 8, "sides": 8 }"#,
        "meshes[0].torus.minor",
        "1 must be below major = 1",
    );
    refused(
        r#""torus": { "major": 16000, "minor": 500, "rings": 8, "sides": 8 }"#,
        "meshes[0].torus.major",
        "major + minor = 16500 must be at most 16384 (2^14)",
    );
    refused(
        r#""torus": { "major": 2, "minor": 1, "rings": 2, "sides": 8 }"#,
        "meshes[0].torus.rings",
        "must be at least 3, found 2",
    );
    refused(
        r#""teapot": { "segments": 0 }"#,
        "meshes[0].teapot.segments",
        "must be at least 1, found 0",
    );
    refused(
        r#""teapot": { "segments": 45 }"#,
        "meshes[0].teapot.segments",
        "45 segments make 32 (segments + 1)^2 = 67712 vertices, at most 65536 allowed (segments <= 44)",
    );
    refused(
        r#""teapot": { "segments": 4, "lid": true }"#,
        "meshes[0].teapot.lid",
        "unknown field `lid`, expected `segments`",
    );
    refused(
        r#""teapot": { "segments": 4 }, "torus": { "major": 2, "minor": 1, "rings": 8, "sides": 8 }"#,
        "meshes[0].teapot",
        "give `torus` or `teapot`, not both",
    );
}
