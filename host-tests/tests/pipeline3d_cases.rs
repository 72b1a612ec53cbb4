//! The primitive stage's cases against the oracle, one scene each:
//! triangles crossing the near plane, triangles crossing the screen edges
//! and the guard band, and the culling rules.

use fixel::Exact;
use fixel_host_tests::oracle3d::{Camera, Cull, Light, Mesh, Projection, Scene, Shading, Viewer};
use fixel_host_tests::scene3d::{compare, material, uv_sphere, Comparison, Scene3d};
use glam::DVec3;

fn scene(eye: DVec3, target: DVec3, viewer: Viewer) -> Scene {
    Scene {
        width: 96,
        height: 64,
        subpixel_bits: 4,
        camera: Camera {
            eye,
            target,
            up: DVec3::Y,
            projection: Projection::Perspective {
                fov_y_deg: 60.0,
                near: 0.5,
                far: 50.0,
            },
        },
        ambient: DVec3::splat(0.3),
        lights: vec![
            Light::Directional {
                direction: DVec3::new(-0.3, -1.0, -0.5),
                color: DVec3::ONE,
            },
            Light::Point {
                position: DVec3::new(1.0, 0.5, -2.0),
                color: DVec3::new(0.8, 0.8, 0.5),
                attenuation: [1.0, 0.2, 0.05],
            },
        ],
        viewer,
    }
}

/// Compares in exact mode and checks the contract's bounds.
fn check(name: &str, s: &Scene3d) -> Comparison {
    let c = compare::<Exact>(s);
    println!(
        "{name}: {:?}; colors max {:?}",
        c.stats,
        c.colors.map(|m| m.max)
    );
    assert_eq!(c.primitive_mismatches, 0, "{name}");
    assert_eq!(c.coverage_mismatches, 0, "{name}");
    assert_eq!(c.z_mismatches, 0, "{name}");
    assert_eq!(c.z_unexplained, 0, "{name}");
    c.assert_projection_rounds_to_nearest(name);
    for (k, m) in c.colors.iter().enumerate() {
        assert!(m.max <= if k == 2 { 2.0 } else { 1.0 }, "{name}: {}", m.max);
    }
    c
}

/// A floor at `y = -1` from `z = -40` to `z = 40`, two triangles.
fn floor(shading: Shading) -> Mesh {
    let p = [(-8.0, -40.0), (8.0, -40.0), (8.0, 40.0), (-8.0, 40.0)]
        .map(|(x, z)| DVec3::new(x, -1.0, z))
        .to_vec();
    let m = material(0.2, 0.7, 0.6, 16, DVec3::new(0.4, 0.8, 0.3));
    // Counter-clockwise seen from above.
    Mesh::new(
        p,
        vec![DVec3::Y; 4],
        vec![[0, 3, 2], [0, 2, 1]],
        m,
        shading,
        Cull::Back,
    )
}

#[test]
fn a_floor_under_the_camera_is_cut_by_the_near_plane() {
    for shading in [Shading::Flat, Shading::Gouraud, Shading::Phong] {
        let s = Scene3d::new(
            scene(DVec3::ZERO, DVec3::new(0.0, -0.2, -1.0), Viewer::Local),
            vec![floor(shading)],
        );
        let c = check(&format!("floor {shading:?}"), &s);
        // Both triangles reach behind the camera: each is cut, and the
        // pieces cover the lower part of the screen up to the horizon.
        assert_eq!(c.stats.clipped, 2);
        assert!(c.primitives > 2);
        assert!(c.covered > 96 * 20, "{} pixels", c.covered);
    }
}

#[test]
fn a_huge_triangle_is_clipped_to_the_guard_band_and_fills_the_screen() {
    for shading in [Shading::Flat, Shading::Gouraud, Shading::Phong] {
        let p = vec![
            DVec3::new(-500.0, -300.0, -5.0),
            DVec3::new(500.0, -300.0, -5.0),
            DVec3::new(0.0, 600.0, -5.0),
        ];
        let m = material(0.3, 0.6, 0.5, 64, DVec3::new(0.2, 0.4, 0.9));
        let tri = Mesh::new(
            p,
            vec![DVec3::Z; 3],
            vec![[0, 1, 2]],
            m,
            shading,
            Cull::Back,
        );
        let s = Scene3d::new(
            scene(DVec3::ZERO, DVec3::new(0.0, 0.0, -1.0), Viewer::Infinite),
            vec![tri],
        );
        let c = check(&format!("huge {shading:?}"), &s);
        assert_eq!(c.stats.clipped, 1);
        assert_eq!(c.covered, 96 * 64);
    }
}

#[test]
fn a_sphere_crossing_the_screen_edges_and_the_near_plane() {
    // The eye stands just outside a large sphere: the near plane cuts a
    // hole into it, through which its inside shows (nothing is culled), and
    // its silhouette leaves the screen on every side.
    let m = material(0.2, 0.6, 0.8, 128, DVec3::new(0.9, 0.6, 0.2));
    for shading in [Shading::Flat, Shading::Gouraud, Shading::Phong] {
        let mut sphere = uv_sphere(2.0, 12, 24, m, shading);
        sphere.cull = Cull::None;
        let s = Scene3d::new(
            scene(DVec3::new(0.3, 0.2, 2.3), DVec3::ZERO, Viewer::Local),
            vec![sphere],
        );
        let c = check(&format!("close sphere {shading:?}"), &s);
        assert!(c.stats.clipped > 0);
        assert_eq!(c.covered, 96 * 64);
    }
}

#[test]
fn culling_back_front_and_none() {
    let m = material(0.2, 0.6, 0.5, 8, DVec3::new(0.7, 0.7, 0.9));
    let mut covered = Vec::new();
    for cull in [Cull::Back, Cull::Front, Cull::None] {
        let mut sphere = uv_sphere(1.0, 10, 20, m, Shading::Gouraud);
        sphere.cull = cull;
        let s = Scene3d::new(
            scene(DVec3::new(0.0, 0.5, 4.0), DVec3::ZERO, Viewer::Infinite),
            vec![sphere],
        );
        let c = check(&format!("cull {cull:?}"), &s);
        let visible = c.stats.drawn;
        covered.push((c.covered, visible, c.stats.culled));
    }
    let [(back, back_drawn, back_culled), (front, front_drawn, front_culled), (none, none_drawn, none_culled)] =
        covered[..]
    else {
        unreachable!()
    };
    // A closed sphere: front and back faces cover the same silhouette; each
    // rule keeps about half of the triangles, `None` keeps all.
    assert_eq!(back, front);
    assert_eq!(back, none);
    assert_eq!(back_drawn + back_culled, none_drawn + none_culled);
    assert_eq!(none_culled, 0);
    assert!(back_culled > 0 && front_culled > 0);
    assert_eq!(back_drawn + front_drawn, none_drawn);
}
