//! A straightforward `f32` rasterizer: the one a newcomer writes from a
//! textbook, held by the host tests so the report can set fixel beside it.
//!
//! # What it does
//!
//! - Vertices: `V M p` and `P V M p` with glam's `Mat4` in `f32`, normals
//!   by the inverse transpose of `V M`, renormalized; Gouraud lights the
//!   vertices there.
//! - Clipping: a triangle with all three vertices outside one plane of the
//!   view volume is dropped; the others are clipped against the near plane
//!   only (Sutherland–Hodgman in clip space, every attribute lerped) and
//!   fanned. The screen edges are handled by the bounding box.
//! - Screen: perspective divide, the viewport
//!   `x = (x_ndc + 1) / 2 W`, `y = (1 - y_ndc) / 2 H`, depth
//!   `(z_ndc + 1) / 2` in `0..=1`. No snapping to a subpixel grid.
//! - Culling on the sign of the screen-space area: front faces are
//!   counter-clockwise as seen by the camera, as in the oracle.
//! - Coverage: the bounding box clamped to the target, the three `f32`
//!   edge functions `(b - a) x (p - a)` at each pixel centre
//!   `(x + 1/2, y + 1/2)`, a pixel covered when all three have the sign of
//!   the area **or are zero**. There is no top-left rule: most tutorials
//!   write the inclusive test, and this rasterizer is meant to be the
//!   common first one, not a careful one. So a centre exactly on a shared
//!   edge is drawn by both triangles, and near a shared edge the two `f32`
//!   evaluations (from different start vertices) need not be exact
//!   negations, which can leave a hole or draw a pixel twice: the report
//!   counts both.
//! - Interpolation: the barycentric weights (edge functions over the area)
//!   interpolate depth, Gouraud intensities, and Phong's normal and
//!   view-space position linearly in screen space, as the oracle does.
//! - Depth: an `f32` buffer cleared to 1, a fragment drawn when its depth
//!   is strictly less.
//! - Colour: the oracle's Phong model in `f32` ([`Lights32::intensity`]),
//!   flat per face (its face normal lit at its centroid), Gouraud per
//!   vertex, Phong per pixel, each channel `round(I * 255)`.

mod light;

pub use light::{
    projection_matrix, rgba, view_matrix, Lights32, Material32, Mesh32, Scene32, Transforms32,
};

use glam::{Vec2, Vec3, Vec4};

use crate::oracle3d::{Cull, Shading};

/// An RGBA frame with an `f32` depth buffer.
#[derive(Clone, Debug, PartialEq)]
pub struct Target32 {
    /// Width in pixels.
    pub width: u16,
    /// Height in pixels.
    pub height: u16,
    /// R, G, B, A, row after row.
    pub color: Vec<[u8; 4]>,
    /// Depth in `0..=1`, 1 where nothing was drawn.
    pub depth: Vec<f32>,
}

impl Target32 {
    /// A cleared frame.
    pub fn new(width: u16, height: u16) -> Self {
        let n = usize::from(width) * usize::from(height);
        Self {
            width,
            height,
            color: vec![[0; 4]; n],
            depth: vec![1.0; n],
        }
    }

    /// Colour to transparent black, depth to 1.
    pub fn clear(&mut self) {
        self.color.fill([0; 4]);
        self.depth.fill(1.0);
    }
}

/// A vertex after the vertex stage.
#[derive(Clone, Copy, Debug)]
struct Vert {
    clip: Vec4,
    view: Vec3,
    normal: Vec3,
    intensity: Vec3,
}

impl Vert {
    fn lerp(&self, o: &Self, t: f32) -> Self {
        Self {
            clip: self.clip.lerp(o.clip, t),
            view: self.view.lerp(o.view, t),
            normal: self.normal.lerp(o.normal, t),
            intensity: self.intensity.lerp(o.intensity, t),
        }
    }
}

/// What one triangle is shaded with.
struct Shade<'a> {
    mesh: &'a Mesh32,
    lights: &'a Lights32,
    flat: Vec3,
    /// The triangle's index over all meshes, in order.
    face: u32,
}

/// What an untimed run records besides the frame: per pixel, how many
/// drawn (not culled) triangles cover it, counted before the depth test
/// and saturating at 255, and which triangle (its index over all meshes,
/// in order) won the depth test, [`NO_FACE`] where none.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Probe {
    /// Triangles covering each pixel.
    pub counts: Vec<u8>,
    /// The winning triangle of each pixel.
    pub faces: Vec<u32>,
}

/// [`Probe::faces`] where nothing was drawn.
pub const NO_FACE: u32 = u32::MAX;

impl Probe {
    /// An empty probe of `pixels` pixels.
    pub fn new(pixels: usize) -> Self {
        Self {
            counts: vec![0; pixels],
            faces: vec![NO_FACE; pixels],
        }
    }
}

/// Draws `scene` into `target` (which the caller clears), recording into
/// `probe` if given.
///
/// # Panics
///
/// If the target's size differs from the scene's, or the probe's from the
/// target's.
pub fn render(scene: &Scene32, target: &mut Target32, mut probe: Option<&mut Probe>) {
    assert_eq!((target.width, target.height), (scene.width, scene.height));
    if let Some(p) = probe.as_deref() {
        assert_eq!(p.counts.len(), target.color.len());
        assert_eq!(p.faces.len(), target.color.len());
    }
    let (view, projection, lights) = scene.frame_setup();
    let mut verts = Vec::new();
    let mut first_face = 0usize;
    for mesh in &scene.meshes {
        let tf = Transforms32::new(view, projection, mesh);
        verts.clear();
        verts.extend(mesh.positions.iter().zip(&mesh.normals).map(|(p, n)| {
            let view = tf.model_view.transform_point3(*p);
            let normal = (tf.normal * *n).normalize();
            let intensity = match mesh.shading {
                Shading::Gouraud => lights.intensity(&mesh.material, normal, view),
                Shading::Flat | Shading::Phong => Vec3::ZERO,
            };
            Vert {
                clip: tf.projection * view.extend(1.0),
                view,
                normal,
                intensity,
            }
        }));
        for (t, idx) in mesh.indices.iter().enumerate() {
            let tri = idx.map(|i| verts[i as usize]);
            if outside_one_plane(&tri) {
                continue;
            }
            let flat = match mesh.shading {
                Shading::Flat => lights.flat(&mesh.material, tri.map(|v| v.view)),
                Shading::Gouraud | Shading::Phong => Vec3::ZERO,
            };
            let shade = Shade {
                mesh,
                lights: &lights,
                flat,
                face: face_id(first_face + t),
            };
            let (poly, n) = clip_near(&tri);
            for k in 1..n.saturating_sub(1) {
                let piece = [poly[0], poly[k], poly[k + 1]];
                triangle(target, probe.as_deref_mut(), &piece, &shade);
            }
        }
        first_face += mesh.indices.len();
    }
}

/// Triangle `k` over all meshes as a [`Probe::faces`] value.
///
/// # Panics
///
/// From `2^32 - 1` triangles on (no scene has as many).
pub fn face_id(k: usize) -> u32 {
    u32::try_from(k)
        .ok()
        .filter(|&f| f != NO_FACE)
        .expect("fewer than 2^32 - 1 triangles")
}

/// All three vertices outside one plane of `-w <= x, y, z <= w`.
fn outside_one_plane(t: &[Vert; 3]) -> bool {
    (0..3).any(|axis| {
        t.iter().all(|v| v.clip[axis] < -v.clip.w) || t.iter().all(|v| v.clip[axis] > v.clip.w)
    })
}

/// The triangle clipped to `z >= -w`: at most four vertices.
fn clip_near(t: &[Vert; 3]) -> ([Vert; 4], usize) {
    let mut out = [t[0]; 4];
    let mut n = 0;
    let d = |v: &Vert| v.clip.z + v.clip.w;
    for i in 0..3 {
        let (a, b) = (&t[i], &t[(i + 1) % 3]);
        let (da, db) = (d(a), d(b));
        if da >= 0.0 {
            out[n] = *a;
            n += 1;
        }
        if (da >= 0.0) != (db >= 0.0) {
            out[n] = a.lerp(b, da / (da - db));
            n += 1;
        }
    }
    (out, n)
}

/// `(b - a) x (p - a)`.
fn edge(a: Vec2, b: Vec2, p: Vec2) -> f32 {
    (b - a).perp_dot(p - a)
}

/// Rasterizes one clipped triangle.
fn triangle(target: &mut Target32, mut probe: Option<&mut Probe>, t: &[Vert; 3], shade: &Shade) {
    let (w, h) = (f32::from(target.width), f32::from(target.height));
    let screen = t.map(|v| {
        let ndc = v.clip.truncate() / v.clip.w;
        (
            Vec2::new((ndc.x + 1.0) * 0.5 * w, (1.0 - ndc.y) * 0.5 * h),
            (ndc.z + 1.0) * 0.5,
        )
    });
    let [p0, p1, p2] = screen.map(|s| s.0);
    let area = edge(p0, p1, p2);
    if area == 0.0 {
        return;
    }
    // With y down, a counter-clockwise (front) triangle has a negative area.
    let front = area < 0.0;
    let drawn = match shade.mesh.cull {
        Cull::Back => front,
        Cull::Front => !front,
        Cull::None => true,
    };
    if !drawn {
        return;
    }
    let min = p0.min(p1).min(p2).floor().max(Vec2::ZERO);
    let max = p0.max(p1).max(p2).ceil().min(Vec2::new(w, h));
    // Both are clamped to 0..=W and 0..=H.
    let (x0, x1) = (min.x as usize, max.x as usize);
    let (y0, y1) = (min.y as usize, max.y as usize);
    let z = screen.map(|s| s.1);
    let stride = usize::from(target.width);
    let m = &shade.mesh.material;
    for y in y0..y1 {
        for x in x0..x1 {
            let p = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
            let e = [edge(p1, p2, p), edge(p2, p0, p), edge(p0, p1, p)];
            let inside = if area > 0.0 {
                e.iter().all(|&v| v >= 0.0)
            } else {
                e.iter().all(|&v| v <= 0.0)
            };
            if !inside {
                continue;
            }
            let i = y * stride + x;
            if let Some(p) = probe.as_deref_mut() {
                p.counts[i] = p.counts[i].saturating_add(1);
            }
            let b = e.map(|v| v / area);
            let depth = b[0] * z[0] + b[1] * z[1] + b[2] * z[2];
            if depth >= target.depth[i] {
                continue;
            }
            let lerp = |f: fn(&Vert) -> Vec3| b[0] * f(&t[0]) + b[1] * f(&t[1]) + b[2] * f(&t[2]);
            let intensity = match shade.mesh.shading {
                Shading::Flat => shade.flat,
                Shading::Gouraud => lerp(|v| v.intensity),
                Shading::Phong => {
                    let n = lerp(|v| v.normal).normalize_or_zero();
                    shade.lights.intensity(m, n, lerp(|v| v.view))
                }
            };
            target.depth[i] = depth;
            target.color[i] = rgba(intensity, m.alpha);
            if let Some(p) = probe.as_deref_mut() {
                p.faces[i] = shade.face;
            }
        }
    }
}
