//! The 3D oracle against hand-computed expectations: projection of known
//! points, the illumination model's terms, culling, near-plane and
//! guard-band clipping, the three shading methods and the depth test.

use std::collections::BTreeSet;

use fixel_host_tests::oracle::{covered_samples, guard_band, snap_vertex};
use fixel_host_tests::oracle3d::{
    attenuation, averaged_normals, project, render_mesh, to_byte, vertex_z, viewport, Camera, Cull,
    Fragment, Frame, Light, Material, Mesh, Projection, Scene, Shading, Viewer,
};
use glam::{DMat4, DVec2, DVec3};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

const SHADINGS: [Shading; 3] = [Shading::Flat, Shading::Gouraud, Shading::Phong];

/// 90 degrees, near 1, far 9: `f = 1`, so `x_ndc = x / d` at distance `d`.
const PERSPECTIVE: Projection = Projection::Perspective {
    fov_y_deg: 90.0,
    near: 1.0,
    far: 9.0,
};

fn camera(eye: DVec3, target: DVec3, projection: Projection) -> Camera {
    Camera {
        eye,
        target,
        up: DVec3::Y,
        projection,
    }
}

/// The camera at (0, 0, 4) looking at the origin.
fn front_camera(projection: Projection) -> Camera {
    camera(DVec3::new(0.0, 0.0, 4.0), DVec3::ZERO, projection)
}

/// A 64 x 64 target, S = 4, no ambient light.
fn scene(camera: Camera, lights: Vec<Light>, viewer: Viewer) -> Scene {
    Scene {
        width: 64,
        height: 64,
        subpixel_bits: 4,
        camera,
        ambient: DVec3::ZERO,
        lights,
        viewer,
    }
}

/// A material with every coefficient 0 and white colors, opaque.
fn black() -> Material {
    Material {
        ka: 0.0,
        kd: 0.0,
        ks: 0.0,
        n: 1,
        ambient_color: DVec3::ONE,
        diffuse_color: DVec3::ONE,
        specular_color: DVec3::ONE,
        alpha: 1.0,
    }
}

/// A white light travelling down -z, towards the camera's scene.
fn head_on() -> Light {
    Light::Directional {
        direction: DVec3::new(0.0, 0.0, -1.0),
        color: DVec3::ONE,
    }
}

fn triangle(p: [DVec3; 3], n: [DVec3; 3], m: Material, shading: Shading, cull: Cull) -> Mesh {
    Mesh::new(p.to_vec(), n.to_vec(), vec![[0, 1, 2]], m, shading, cull)
}

/// The triangle (-1, -1, 0), (1, -1, 0), (0, 1, 0), counter-clockwise seen
/// from +z, normals +z. From [`front_camera`] with [`PERSPECTIVE`] on 64 x 64
/// (8 pixels per unit at distance 4) it lands on (24, 40), (40, 40), (32, 24).
fn facing(m: Material, shading: Shading, cull: Cull) -> Mesh {
    triangle(
        [
            DVec3::new(-1.0, -1.0, 0.0),
            DVec3::new(1.0, -1.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
        ],
        [DVec3::Z; 3],
        m,
        shading,
        cull,
    )
}

const FACING_ON_SCREEN: [DVec2; 3] = [
    DVec2::new(24.0, 40.0),
    DVec2::new(40.0, 40.0),
    DVec2::new(32.0, 24.0),
];

/// Depth of a point at distance 4 with near 1, far 9:
/// `z_ndc = (f + n) / (f - n) - 2 f n / ((f - n) d) = 1.25 - 0.5625`, so
/// `(z_ndc + 1) / 2 * 65535 = 0.84375 * 65535 = 55295.15625`.
const Z_AT_4: u16 = 55295;

fn pixels(f: &[Fragment]) -> Vec<(u16, u16)> {
    f.iter().map(|f| (f.x, f.y)).collect()
}

fn assert_rgb(f: &Fragment, want: [f64; 3]) {
    for (c, (got, want)) in f.rgb.iter().zip(want).enumerate() {
        assert!(
            (got - want).abs() < 1e-9,
            "({}, {}) channel {c}: {got} want {want}",
            f.x,
            f.y,
        );
    }
}

/// A point through the camera's matrices, divide and viewport: screen
/// position and Z.
fn screen_point(s: &Scene, p: DVec3) -> (DVec2, u16) {
    let clip = s.camera.projection(s.aspect()) * s.camera.view() * p.extend(1.0);
    let ndc = clip.truncate() / clip.w;
    (viewport(ndc, s.width, s.height), vertex_z(ndc.z))
}

fn assert_near(a: DVec2, b: DVec2) {
    assert!((a - b).abs().max_element() < 1e-12, "{a} want {b}");
}

#[test]
fn perspective_projects_known_points() {
    let s = scene(front_camera(PERSPECTIVE), vec![], Viewer::Local);
    let (center, z) = screen_point(&s, DVec3::ZERO);
    assert_near(center, DVec2::new(32.0, 32.0));
    assert_eq!(z, Z_AT_4);
    // One unit right or up at distance 4 is x_ndc = 1/4: 8 pixels.
    assert_near(screen_point(&s, DVec3::X).0, DVec2::new(40.0, 32.0));
    assert_near(screen_point(&s, DVec3::Y).0, DVec2::new(32.0, 24.0));
    // At distance 6: x_ndc = 1/6.
    let (p, _) = screen_point(&s, DVec3::new(1.0, 0.0, -2.0));
    assert_near(p, DVec2::new(32.0 * (1.0 + 1.0 / 6.0), 32.0));
    // The near plane is Z 0, the far plane 65535.
    assert_eq!(screen_point(&s, DVec3::new(0.0, 0.0, 3.0)).1, 0);
    assert_eq!(screen_point(&s, DVec3::new(0.0, 0.0, -5.0)).1, 65535);
    // Aspect 2: x_ndc = x / (d * 2).
    let wide = Scene {
        width: 128,
        ..s.clone()
    };
    assert_near(screen_point(&wide, DVec3::X).0, DVec2::new(72.0, 32.0));
    // The look-at from +x: world -z is screen right, +y is up.
    let side = Scene {
        camera: camera(DVec3::new(4.0, 0.0, 0.0), DVec3::ZERO, PERSPECTIVE),
        ..s.clone()
    };
    assert_near(screen_point(&side, DVec3::ZERO).0, DVec2::new(32.0, 32.0));
    assert_near(screen_point(&side, -DVec3::Z).0, DVec2::new(40.0, 32.0));
    assert_near(screen_point(&side, DVec3::Y).0, DVec2::new(32.0, 24.0));
    // A 60 degree field of view: f = cot(30) = sqrt(3).
    let narrow = Scene {
        camera: front_camera(Projection::Perspective {
            fov_y_deg: 60.0,
            near: 1.0,
            far: 9.0,
        }),
        ..s
    };
    let (p, _) = screen_point(&narrow, DVec3::Y);
    assert!((p.y - 32.0 * (1.0 - 3f64.sqrt() / 4.0)).abs() < 1e-12);
}

#[test]
fn orthographic_ignores_distance() {
    let ortho = Projection::Orthographic {
        height: 2.0,
        near: 1.0,
        far: 9.0,
    };
    let s = scene(front_camera(ortho), vec![], Viewer::Local);
    // Height 2 on 64 pixels: 32 pixels per unit at any distance.
    assert_near(screen_point(&s, DVec3::X).0, DVec2::new(64.0, 32.0));
    assert_near(
        screen_point(&s, DVec3::new(1.0, 0.0, -2.0)).0,
        DVec2::new(64.0, 32.0),
    );
    assert_near(
        screen_point(&s, DVec3::new(0.5, 0.5, 0.0)).0,
        DVec2::new(48.0, 16.0),
    );
    // Depth is linear: z_ndc = -2 z / (f - n) - (f + n) / (f - n) = 1 - 1.25
    // at z = -4, so 0.375 * 65535 = 24575.625.
    assert_eq!(screen_point(&s, DVec3::ZERO).1, 24576);
    assert_eq!(screen_point(&s, DVec3::new(0.0, 0.0, 3.0)).1, 0);
    assert_eq!(screen_point(&s, DVec3::new(0.0, 0.0, -5.0)).1, 65535);
    // Perspective puts the same farther point closer to the center.
    let p = scene(front_camera(PERSPECTIVE), vec![], Viewer::Local);
    assert!(screen_point(&p, DVec3::new(1.0, 0.0, -2.0)).0.x < 38.0);
}

#[test]
fn head_on_directional_light_gives_kd_exactly() {
    let m = Material {
        kd: 0.5,
        diffuse_color: DVec3::new(1.0, 0.5, 0.25),
        alpha: 0.5,
        ..black()
    };
    let s = scene(front_camera(PERSPECTIVE), vec![head_on()], Viewer::Local);
    let want = covered_samples(FACING_ON_SCREEN, 64, 64);
    assert!(want.len() > 100);
    for shading in SHADINGS {
        let mesh = facing(m, shading, Cull::Back);
        let prims = project(&s, &mesh).unwrap();
        assert_eq!(prims.len(), 1);
        let snapped = prims[0].vertices.map(|v| v.snapped);
        for k in 0..3 {
            assert_eq!(snapped[k], FACING_ON_SCREEN[k]);
            assert_eq!(prims[0].vertices[k].z, Z_AT_4);
        }
        let frags = render_mesh(&s, &mesh).unwrap();
        let at: Vec<_> = want.iter().map(|s| (s.x, s.y)).collect();
        assert_eq!(pixels(&frags), at, "{shading:?}");
        for f in &frags {
            assert_rgb(f, [127.5, 63.75, 31.875]);
            assert_eq!(f.z, f64::from(Z_AT_4));
            assert_eq!(f.alpha, 127.5);
            assert_eq!(f.rounded_color(), [128, 64, 32, 128]);
        }
    }
    // The light's direction need not be a unit vector.
    let long = Light::Directional {
        direction: DVec3::new(0.0, 0.0, -5.0),
        color: DVec3::ONE,
    };
    let s = scene(front_camera(PERSPECTIVE), vec![long], Viewer::Local);
    for f in render_mesh(&s, &facing(m, Shading::Phong, Cull::Back)).unwrap() {
        assert_rgb(&f, [127.5, 63.75, 31.875]);
    }
}

#[test]
fn ambient_only_and_clamping() {
    let m = Material {
        ka: 0.5,
        ambient_color: DVec3::new(1.0, 0.5, 0.0),
        ..black()
    };
    let mut s = scene(front_camera(PERSPECTIVE), vec![], Viewer::Infinite);
    s.ambient = DVec3::splat(0.8);
    for shading in SHADINGS {
        let frags = render_mesh(&s, &facing(m, shading, Cull::Back)).unwrap();
        assert!(!frags.is_empty());
        for f in &frags {
            assert_rgb(f, [102.0, 51.0, 0.0]);
        }
    }
    // I_a k_a O_a = 3 * 0.5 * (1, 0.5, 0): red clamps to 1.
    s.ambient = DVec3::splat(3.0);
    for shading in SHADINGS {
        for f in render_mesh(&s, &facing(m, shading, Cull::Back)).unwrap() {
            assert_rgb(&f, [255.0, 191.25, 0.0]);
        }
    }
}

#[test]
fn specular_peaks_where_the_reflection_meets_the_eye() {
    let m = Material {
        kd: 0.5,
        ks: 0.3,
        n: 16,
        diffuse_color: DVec3::new(1.0, 0.0, 0.0),
        ..black()
    };
    // Light from 45 degrees in x-z: V_l = (1, 0, 1) / sqrt 2, so
    // V_r = 2 (n . V_l) n - V_l = (-1, 0, 1) / sqrt 2.
    let oblique = Light::Directional {
        direction: DVec3::new(-1.0, 0.0, -1.0),
        color: DVec3::ONE,
    };
    let s = scene(front_camera(PERSPECTIVE), vec![oblique], Viewer::Local);
    let lights = s.view_lights();
    let cos = 0.5f64.sqrt();
    // At p = (1, 0, -1) the eye lies along V_r: cos(psi) = 1.
    let peak = lights.intensity_unclamped(&m, DVec3::Z, DVec3::new(1.0, 0.0, -1.0));
    assert!(
        (peak - DVec3::new(0.5 * cos + 0.3, 0.3, 0.3))
            .abs()
            .max_element()
            < 1e-12
    );
    // At p = (0, 0, -1), V_e = (0, 0, 1): cos(psi) = cos 45.
    let off = lights.intensity_unclamped(&m, DVec3::Z, -DVec3::Z);
    let spec = 0.3 * cos.powi(16);
    assert!(
        (off - DVec3::new(0.5 * cos + spec, spec, spec))
            .abs()
            .max_element()
            < 1e-12
    );
    // The infinite viewer sees the same as the local one at (0, 0, -1).
    let inf = scene(front_camera(PERSPECTIVE), vec![oblique], Viewer::Infinite).view_lights();
    let at = inf.intensity_unclamped(&m, DVec3::Z, DVec3::new(1.0, 0.0, -1.0));
    assert!((at - off).abs().max_element() < 1e-12);
    // Light behind the surface: no diffuse, no specular.
    let behind = lights.intensity_unclamped(&m, -DVec3::Z, DVec3::new(1.0, 0.0, -1.0));
    assert_eq!(behind, DVec3::ZERO);
}

#[test]
fn phong_highlight_under_a_local_viewer() {
    // Head-on light, local viewer: V_r = (0, 0, 1) everywhere and
    // cos(psi) = 4 / |p| at the view-space point p = ((x - 32) / 8,
    // (32 - y) / 8, -4) seen at sample (x, y).
    let m = Material {
        kd: 0.25,
        ks: 0.75,
        n: 64,
        diffuse_color: DVec3::new(1.0, 0.0, 0.0),
        specular_color: DVec3::new(1.0, 1.0, 0.0),
        ..black()
    };
    let s = scene(front_camera(PERSPECTIVE), vec![head_on()], Viewer::Local);
    let frags = render_mesh(&s, &facing(m, Shading::Phong, Cull::Back)).unwrap();
    let mut best = (0.0, (0, 0));
    for f in &frags {
        let p = DVec3::new(
            (f64::from(f.x) + 0.5 - 32.0) / 8.0,
            (32.0 - f64::from(f.y) - 0.5) / 8.0,
            -4.0,
        );
        let spec = 0.75 * (4.0 / p.length()).powi(64);
        let want = [(0.25 + spec).min(1.0), spec, 0.0].map(|i| i * 255.0);
        assert_rgb(f, want);
        if f.rgb[1] > best.0 {
            best = (f.rgb[1], (f.x, f.y));
        }
    }
    // The brightest samples are the four around the axis; (31, 31) is the
    // first of them in row-major order.
    assert_eq!(best.1, (31, 31));
    // Gouraud only sees the vertices: at distance sqrt 18, sqrt 18 and
    // sqrt 17 the highlight has faded.
    for f in render_mesh(&s, &facing(m, Shading::Gouraud, Cull::Back)).unwrap() {
        assert!(f.rgb[1] < 0.75 * (4.0 / 17f64.sqrt()).powi(64) * 255.0 + 1e-9);
    }
}

#[test]
fn point_light_attenuation() {
    assert_eq!(attenuation([1.0, 0.1, 0.01], 2.0), 1.0 / 1.24);
    assert_eq!(attenuation([0.5, 0.0, 0.0], 3.0), 1.0);
    assert_eq!(attenuation([0.0, 0.0, 0.0], 3.0), 1.0);
    assert_eq!(attenuation([0.0, 0.0, 0.25], 4.0), 0.25);
    // A point light at world (0, 0, 2), 2 above the triangle's plane: with
    // Phong shading each sample at view p sees V_l = ((0, 0, -2) - p) / d.
    let c = [0.5, 0.25, 0.125];
    let light = Light::Point {
        position: DVec3::new(0.0, 0.0, 2.0),
        color: DVec3::new(1.0, 0.5, 1.0),
        attenuation: c,
    };
    let m = Material { kd: 1.0, ..black() };
    let s = scene(front_camera(PERSPECTIVE), vec![light], Viewer::Infinite);
    let frags = render_mesh(&s, &facing(m, Shading::Phong, Cull::Back)).unwrap();
    assert!(!frags.is_empty());
    for f in &frags {
        let (x, y) = (
            (f64::from(f.x) + 0.5 - 32.0) / 8.0,
            (32.0 - f64::from(f.y) - 0.5) / 8.0,
        );
        let d = (x * x + y * y + 4.0).sqrt();
        let f_att = (1.0 / (c[0] + c[1] * d + c[2] * d * d)).min(1.0);
        let i = f_att * 2.0 / d;
        assert_rgb(f, [i * 255.0, i * 127.5, i * 255.0]);
    }
}

#[test]
fn flat_uses_the_face_normal_and_gouraud_interpolates_vertex_intensities() {
    let m = Material { kd: 0.8, ..black() };
    let s = scene(front_camera(PERSPECTIVE), vec![head_on()], Viewer::Local);
    // Vertex normals: facing the light, sideways (cos 0), and tilted (cos 0.8).
    let normals = [DVec3::Z, DVec3::X, DVec3::new(0.0, 0.6, 0.8)];
    let mut mesh = facing(m, Shading::Flat, Cull::Back);
    mesh.normals = normals.to_vec();
    for f in render_mesh(&s, &mesh).unwrap() {
        assert_rgb(&f, [0.8 * 255.0; 3]);
    }
    mesh.shading = Shading::Gouraud;
    let frags = render_mesh(&s, &mesh).unwrap();
    assert!(!frags.is_empty());
    let [a, b, c] = FACING_ON_SCREEN;
    for f in &frags {
        // Barycentric weights of the sample in the snapped triangle.
        let p = DVec2::new(f64::from(f.x) + 0.5, f64::from(f.y) + 0.5);
        let det = (b - a).perp_dot(c - a);
        let wb = (p - a).perp_dot(c - a) / det;
        let wc = (b - a).perp_dot(p - a) / det;
        let wa = 1.0 - wb - wc;
        let i = 0.8 * (wa + 0.8 * wc) * 255.0;
        assert_rgb(f, [i; 3]);
    }
}

#[test]
fn culling_on_both_windings() {
    let m = Material { kd: 1.0, ..black() };
    let s = scene(front_camera(PERSPECTIVE), vec![head_on()], Viewer::Local);
    let front = pixels(&render_mesh(&s, &facing(m, Shading::Gouraud, Cull::None)).unwrap());
    assert!(front.len() > 100);
    let draws = |mesh: &Mesh| pixels(&render_mesh(&s, mesh).unwrap());
    for cull in [Cull::Back, Cull::Front, Cull::None] {
        let ccw = facing(m, Shading::Gouraud, cull);
        let mut cw = ccw.clone();
        cw.indices = vec![[0, 2, 1]];
        let (want_ccw, want_cw) = match cull {
            Cull::Back => (front.clone(), vec![]),
            Cull::Front => (vec![], front.clone()),
            Cull::None => (front.clone(), front.clone()),
        };
        assert_eq!(draws(&ccw), want_ccw, "{cull:?} counter-clockwise");
        assert_eq!(draws(&cw), want_cw, "{cull:?} clockwise");
    }
    // Seen from behind, the counter-clockwise triangle is a back face. Drawn
    // anyway, its face normal points away from the camera: a light from the
    // camera's side leaves it black, the head-on light (now behind it, on
    // the normal's side) lights it fully.
    let from_camera = Light::Directional {
        direction: DVec3::Z,
        color: DVec3::ONE,
    };
    for (light, want) in [(from_camera, 0.0), (head_on(), 255.0)] {
        let behind = scene(
            camera(DVec3::new(0.0, 0.0, -4.0), DVec3::ZERO, PERSPECTIVE),
            vec![light],
            Viewer::Local,
        );
        assert!(render_mesh(&behind, &facing(m, Shading::Flat, Cull::Back))
            .unwrap()
            .is_empty());
        let drawn = render_mesh(&behind, &facing(m, Shading::Flat, Cull::None)).unwrap();
        assert_eq!(drawn.len(), front.len());
        for f in &drawn {
            assert_rgb(f, [want; 3]);
        }
    }
}

/// The samples of a 64 x 64 target through which the camera at the origin
/// looking down -z (90 degrees) sees the floor `y = floor` inside the convex
/// polygon `xz` (points `(x, z)`) and at least 1 in front of the eye (the
/// near plane): ray casting, no projection of the polygon at all.
///
/// # Panics
///
/// If a sample lies within `1e-9` of the polygon's boundary or of the near
/// plane, where the answer would hang on rounding.
fn floor_seen(floor: f64, xz: &[DVec2]) -> BTreeSet<(u16, u16)> {
    let mut out = BTreeSet::new();
    let orient = (xz[1] - xz[0]).perp_dot(xz[2] - xz[0]).signum();
    for j in 0..64u16 {
        for i in 0..64u16 {
            let x_ndc = (f64::from(i) + 0.5) / 32.0 - 1.0;
            let y_ndc = 1.0 - (f64::from(j) + 0.5) / 32.0;
            if y_ndc * floor <= 0.0 {
                continue;
            }
            // The ray t (x_ndc, y_ndc, -1) meets the floor at t = floor / y_ndc.
            let t = floor / y_ndc;
            let hit = DVec2::new(t * x_ndc, -t);
            assert!((t - 1.0).abs() > 1e-9, "({i}, {j}) on the near plane");
            let mut inside = t > 1.0;
            for k in 0..xz.len() {
                let (a, b) = (xz[k], xz[(k + 1) % xz.len()]);
                let e = orient * (b - a).perp_dot(hit - a) / (b - a).length();
                assert!(e.abs() > 1e-9, "({i}, {j}) on an edge");
                inside &= e > 0.0;
            }
            if inside {
                out.insert((i, j));
            }
        }
    }
    out
}

/// The camera at the origin looking down -z.
fn origin_camera(projection: Projection) -> Camera {
    camera(DVec3::ZERO, -DVec3::Z, projection)
}

/// A light shining straight down, so the floor gets `kd` exactly.
fn from_above() -> Light {
    Light::Directional {
        direction: -DVec3::Y,
        color: DVec3::ONE,
    }
}

fn on_floor(floor: f64, xz: [(f64, f64); 3]) -> [DVec3; 3] {
    xz.map(|(x, z)| DVec3::new(x, floor, z))
}

#[test]
fn a_triangle_crossing_the_near_plane_becomes_two() {
    // A floor triangle at y = -0.5 from behind the eye (z = 2) to z = -4,
    // counter-clockwise seen from above. Its edges from (0, 2) meet the near
    // plane z = -1 half way, at x = 1 and x = -1: on screen (64, 48) and
    // (0, 48) at Z 0. The far vertices (+-2, -0.5, -4) land on (48, 36) and
    // (16, 36) at Z 55295.
    let s = scene(
        origin_camera(PERSPECTIVE),
        vec![from_above()],
        Viewer::Local,
    );
    let xz = [(0.0, 2.0), (2.0, -4.0), (-2.0, -4.0)];
    let m = Material {
        kd: 0.75,
        ..black()
    };
    for shading in SHADINGS {
        let mesh = triangle(on_floor(-0.5, xz), [DVec3::Y; 3], m, shading, Cull::Back);
        let prims = project(&s, &mesh).unwrap();
        // Sutherland-Hodgman from vertex 0 gives (I01, v1, v2, I20), fanned.
        let want = [
            [
                ((64.0, 48.0), 0),
                ((48.0, 36.0), Z_AT_4),
                ((16.0, 36.0), Z_AT_4),
            ],
            [((64.0, 48.0), 0), ((16.0, 36.0), Z_AT_4), ((0.0, 48.0), 0)],
        ];
        assert_eq!(prims.len(), 2);
        // The new vertices interpolate every attribute in clip space: half
        // way along (0, -0.5, 2) - (2, -0.5, -4) and (-2, -0.5, -4) - (0, -0.5, 2).
        let (i01, i20) = (prims[0].vertices[0], prims[1].vertices[2]);
        assert_eq!(i01.view, DVec3::new(1.0, -0.5, -1.0));
        assert_eq!(i20.view, DVec3::new(-1.0, -0.5, -1.0));
        assert_eq!((i01.normal, i20.normal), (DVec3::Y, DVec3::Y));
        for (prim, want) in prims.iter().zip(want) {
            assert_eq!(prim.triangle, 0);
            for (v, ((x, y), z)) in prim.vertices.iter().zip(want) {
                assert_eq!(v.snapped, DVec2::new(x, y));
                assert_eq!(v.z, z);
            }
        }
        let frags = render_mesh(&s, &mesh).unwrap();
        let seen: BTreeSet<_> = pixels(&frags).into_iter().collect();
        assert_eq!(seen.len(), frags.len(), "a sample drawn twice");
        let floor = floor_seen(-0.5, &xz.map(|(x, z)| DVec2::new(x, z)));
        assert!(floor.len() > 300);
        assert_eq!(seen, floor, "{shading:?}");
        for f in &frags {
            // Z runs linearly on screen from 0 at y = 48 to 55295 at y = 36.
            let z = f64::from(Z_AT_4) * (48.0 - f64::from(f.y) - 0.5) / 12.0;
            assert!((f.z - z).abs() < 1e-9, "({}, {}) z {}", f.x, f.y, f.z);
            assert_rgb(f, [0.75 * 255.0; 3]);
        }
    }
    // Wholly behind the eye, or wholly beyond the far plane: nothing.
    for z in [[1.0, 2.0, 3.0], [-10.0, -11.0, -12.0]] {
        let p = [(0.0, z[0]), (1.0, z[1]), (-1.0, z[2])];
        let mesh = triangle(
            on_floor(-0.5, p),
            [DVec3::Y; 3],
            m,
            Shading::Flat,
            Cull::None,
        );
        assert!(project(&s, &mesh).unwrap().is_empty());
    }
}

#[test]
fn a_quad_split_across_the_near_plane_stays_watertight() {
    // The diagonal (-2, 2) - (2, -4) crosses the near plane; both triangles
    // cut it at the same point, and together they cover each sample of the
    // visible floor once.
    let s = scene(
        origin_camera(PERSPECTIVE),
        vec![from_above()],
        Viewer::Local,
    );
    let xz = [(-2.0, 2.0), (2.0, 2.0), (2.0, -4.0), (-2.0, -4.0)];
    let positions = xz.map(|(x, z)| DVec3::new(x, -0.5, z)).to_vec();
    let mesh = Mesh::new(
        positions,
        vec![DVec3::Y; 4],
        vec![[0, 1, 2], [0, 2, 3]],
        Material { kd: 1.0, ..black() },
        Shading::Gouraud,
        Cull::Back,
    );
    let prims = project(&s, &mesh).unwrap();
    let frags = render_mesh(&s, &mesh).unwrap();
    let seen: BTreeSet<_> = pixels(&frags).into_iter().collect();
    assert_eq!(seen.len(), frags.len(), "a sample drawn twice");
    assert_eq!(seen, floor_seen(-0.5, &xz.map(|(x, z)| DVec2::new(x, z))));
    // The near-plane point of the diagonal, made by each triangle.
    let on_near = |k: usize| -> Vec<DVec2> {
        prims
            .iter()
            .filter(|p| p.triangle == k)
            .flat_map(|p| p.vertices)
            .filter(|v| v.z == 0 && v.pos.x > 1.0 && v.pos.x < 63.0)
            .map(|v| v.pos)
            .collect()
    };
    let (a, b) = (on_near(0), on_near(1));
    assert!(!a.is_empty() && !b.is_empty());
    assert!(a.iter().all(|p| b.contains(p)) && b.iter().all(|p| a.contains(p)));
}

#[test]
fn triangles_beyond_the_guard_band_are_clipped_not_lost() {
    let ortho = Projection::Orthographic {
        height: 2.0,
        near: 1.0,
        far: 9.0,
    };
    let m = Material { ka: 1.0, ..black() };
    for bits in [4, 8] {
        // Orthographic, 32 pixels per unit: +-100 units is +-3200 pixels,
        // far beyond the band (1024 pixels at S = 4, 64 at S = 8).
        let mut s = scene(front_camera(ortho), vec![], Viewer::Local);
        s.subpixel_bits = bits;
        s.ambient = DVec3::ONE;
        let cfg = s.config();
        let huge = [(-100.0, -100.0), (100.0, -100.0), (0.0, 100.0)];
        // The vertical edge x = 0.3 is 41.6 pixels, snapped to 41.625 (S = 4)
        // or 41.6015625 (S = 8): columns 0..=41 are left of it.
        let half = [(0.3, -100.0), (0.3, 100.0), (-100.0, 0.0)];
        for (p, columns) in [(huge, 64), (half, 42)] {
            let mesh = triangle(
                p.map(|(x, y)| DVec3::new(x, y, 0.0)),
                [DVec3::Z; 3],
                m,
                Shading::Flat,
                Cull::Back,
            );
            let prims = project(&s, &mesh).unwrap();
            assert!(prims.len() > 1, "S = {bits}: not cut");
            for v in prims.iter().flat_map(|p| p.vertices) {
                assert!(
                    guard_band(v.snapped, &cfg),
                    "S = {bits}: {} outside",
                    v.snapped
                );
            }
            let frags = render_mesh(&s, &mesh).unwrap();
            let seen: BTreeSet<_> = pixels(&frags).into_iter().collect();
            assert_eq!(seen.len(), frags.len(), "a sample drawn twice");
            let want: BTreeSet<_> = (0..64u16)
                .flat_map(|y| (0..columns).map(move |x| (x, y)))
                .collect();
            assert_eq!(seen, want, "S = {bits}");
            for f in &frags {
                assert_rgb(f, [255.0; 3]);
                assert_eq!(f.z, 24576.0);
            }
        }
        // In perspective, a floor 600 units wide from behind the eye to
        // z = -4 crosses the near plane and the band at once.
        s.camera = origin_camera(PERSPECTIVE);
        let xz = [(0.0, 2.0), (300.0, -4.0), (-300.0, -4.0)];
        let mesh = triangle(
            on_floor(-0.5, xz),
            [DVec3::Y; 3],
            m,
            Shading::Phong,
            Cull::Back,
        );
        for v in project(&s, &mesh).unwrap().iter().flat_map(|p| p.vertices) {
            assert!(guard_band(v.snapped, &cfg));
        }
        let frags = render_mesh(&s, &mesh).unwrap();
        let seen: BTreeSet<_> = pixels(&frags).into_iter().collect();
        assert_eq!(seen.len(), frags.len(), "a sample drawn twice");
        assert_eq!(seen, floor_seen(-0.5, &xz.map(|(x, z)| DVec2::new(x, z))));
    }
}

#[test]
fn the_frame_keeps_the_nearest_fragment() {
    let s = scene(front_camera(PERSPECTIVE), vec![], Viewer::Local);
    let tinted = |c: DVec3| Material {
        ka: 1.0,
        ambient_color: c,
        ..black()
    };
    let mut s = s;
    s.ambient = DVec3::ONE;
    let far = facing(tinted(DVec3::X), Shading::Gouraud, Cull::Back);
    // The same triangle moved 1 towards the eye by its model transform: at
    // distance 3, z_ndc = 1.25 - 2.25 / 3 = 0.5, Z = round(0.75 * 65535).
    let mut near = facing(tinted(DVec3::Y), Shading::Gouraud, Cull::Back);
    near.model = DMat4::from_translation(DVec3::Z);
    let mut frames = Vec::new();
    for order in [[&far, &near], [&near, &far]] {
        let mut frame = Frame::new(&s, [0, 0, 255, 255]);
        for mesh in order {
            frame.draw(&s, mesh).unwrap();
        }
        let center = frame.pixel(32, 32);
        assert_eq!(center.color, [0, 255, 0, 255]);
        assert_eq!(center.z, 49151);
        assert_eq!(frame.pixel(0, 0).color, [0, 0, 255, 255]);
        assert_eq!(frame.pixel(0, 0).z, 65535);
        frames.push(frame);
    }
    assert_eq!(frames[0], frames[1]);
    // Equal Z does not pass: the first of two coincident triangles stays.
    let mut frame = Frame::new(&s, [0; 4]);
    let mut again = far.clone();
    again.material = tinted(DVec3::Y);
    frame.draw(&s, &far).unwrap();
    frame.draw(&s, &again).unwrap();
    assert_eq!(frame.pixel(32, 32).color, [255, 0, 0, 255]);
    assert_eq!(frame.pixel(32, 32).z, Z_AT_4);
}

/// A cube of half side `s` about the origin: 8 shared corners, 12 triangles
/// counter-clockwise seen from outside, averaged normals.
fn cube(s: f64, shading: Shading, cull: Cull) -> Mesh {
    let corners: Vec<DVec3> = (0..8)
        .map(|k| {
            let c = |bit: u32| if k & (1 << bit) != 0 { s } else { -s };
            DVec3::new(c(0), c(1), c(2))
        })
        .collect();
    let mut indices = Vec::new();
    for axis in 0..3 {
        for side in [0u32, 1] {
            let bit = |k: u32, b: u32| (k >> b) & 1;
            // The face's corners in order around it, then wound outwards.
            let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
            let at = |a: u32, b: u32| (side << axis) | (a << u) | (b << v);
            let mut quad = [at(0, 0), at(1, 0), at(1, 1), at(0, 1)];
            let p = quad.map(|k| corners[k as usize]);
            let outward = (p[1] - p[0]).cross(p[2] - p[0]).dot(p[0]) > 0.0;
            if !outward {
                quad.reverse();
            }
            debug_assert!(quad.iter().all(|&k| bit(k, axis) == side));
            indices.push([quad[0], quad[1], quad[2]]);
            indices.push([quad[0], quad[2], quad[3]]);
        }
    }
    let normals = averaged_normals(&corners, &indices);
    let m = Material { ka: 1.0, ..black() };
    Mesh::new(corners, normals, indices, m, shading, cull)
}

/// Over random cameras around a cube (often far larger than the guard band,
/// often cut by the near plane), the front faces and the back faces each
/// cover a sample at most once; when the near plane cuts nothing, both cover
/// exactly the silhouette. Clipping keeps shared edges watertight.
#[test]
fn a_closed_cube_is_watertight_from_random_cameras() {
    let mut rng = Pcg64::seed_from_u64(0x3d0_c0be);
    let (mut cut, mut whole, mut banded, mut samples) = (0, 0, 0, 0);
    for _ in 0..400 {
        let s = rng.random_range(0.5..60.0);
        let dir = DVec3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        )
        .normalize_or(DVec3::Z);
        // From just outside a corner (3^(1/2) s) to far away.
        // Close cameras with a small near distance see the cube spill far
        // beyond the guard band without the near plane cutting it.
        let close = rng.random_bool(0.3);
        let eye = dir * s * rng.random_range(1.75..if close { 2.0 } else { 5.0 });
        let target = DVec3::new(
            rng.random_range(-s..s),
            rng.random_range(-s..s),
            rng.random_range(-s..s),
        ) * 0.5;
        let near = s * if close {
            rng.random_range(0.005..0.05)
        } else {
            rng.random_range(0.02..1.5)
        };
        let projection = if rng.random_bool(0.8) {
            Projection::Perspective {
                fov_y_deg: rng.random_range(10.0..120.0),
                near,
                far: 20.0 * s,
            }
        } else {
            Projection::Orthographic {
                height: s * rng.random_range(0.2..4.0),
                near,
                far: 20.0 * s,
            }
        };
        let f = (target - eye).normalize();
        let up = if f.y.abs() > 0.9 { DVec3::X } else { DVec3::Y };
        let camera = Camera {
            eye,
            target,
            up,
            projection,
        };
        let mut sc = scene(camera, vec![], Viewer::Local);
        sc.width = rng.random_range(16..=64);
        sc.height = rng.random_range(16..=64);
        sc.subpixel_bits = if rng.random_bool(0.5) { 4 } else { 8 };
        sc.ambient = DVec3::ONE;
        let covered = |cull| -> BTreeSet<(u16, u16)> {
            let frags = render_mesh(&sc, &cube(s, Shading::Flat, cull)).unwrap();
            let set: BTreeSet<_> = pixels(&frags).into_iter().collect();
            assert_eq!(set.len(), frags.len(), "{cull:?}: a sample covered twice");
            set
        };
        let (front, back) = (covered(Cull::Back), covered(Cull::Front));
        let mesh = cube(s, Shading::Flat, Cull::None);
        let view = sc.camera.view();
        if mesh
            .positions
            .iter()
            .any(|&p| -view.transform_point3(p).z < near)
        {
            cut += 1;
        } else {
            whole += 1;
            assert_eq!(front, back, "silhouettes differ: {sc:?}");
            let cfg = sc.config();
            if mesh.positions.iter().any(|&p| {
                let (at, _) = screen_point(&sc, p);
                !guard_band(snap_vertex(at, cfg.subpixel_bits), &cfg)
            }) {
                banded += 1;
            }
        }
        samples += front.len();
    }
    println!("cube scenes: {cut} cut by the near plane, {whole} whole ({banded} clipped to the band), {samples} front samples");
    assert!(cut >= 30 && whole >= 30 && banded >= 30 && samples > 100_000);
}

#[test]
fn normals_follow_the_model_transform_by_its_inverse_transpose() {
    // The plane z = y (normal (0, -1, 1) / sqrt 2) stretched by 2 in y
    // becomes z = y / 2, of normal (0, -1, 2) / sqrt 5: lit head-on,
    // cos(alpha) = 2 / sqrt 5 for every method.
    let m = Material { kd: 1.0, ..black() };
    let s = scene(front_camera(PERSPECTIVE), vec![head_on()], Viewer::Local);
    let want = 255.0 * 2.0 / 5f64.sqrt();
    for shading in SHADINGS {
        let mut mesh = triangle(
            [
                DVec3::new(-1.0, -1.0, -1.0),
                DVec3::new(1.0, -1.0, -1.0),
                DVec3::new(0.0, 1.0, 1.0),
            ],
            [DVec3::new(0.0, -1.0, 1.0).normalize(); 3],
            m,
            shading,
            Cull::Back,
        );
        mesh.model = DMat4::from_scale(DVec3::new(1.0, 2.0, 1.0));
        let frags = render_mesh(&s, &mesh).unwrap();
        assert!(frags.len() > 100, "{shading:?}");
        for f in &frags {
            assert_rgb(f, [want; 3]);
            assert_eq!(f.rounded_color(), [228, 228, 228, 255]);
        }
    }
    assert_eq!(to_byte(2.0 / 5f64.sqrt()), 228);
}
