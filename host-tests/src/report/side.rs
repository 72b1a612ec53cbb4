//! fixel side by side with `euc` and the host tests' straightforward `f32`
//! rasterizer ([`crate::f32raster`]) on the benchmark sphere: each timed the
//! same way ([`median_ms`]) and judged against the f64 oracle
//! ([`judge`]).
//!
//! # euc
//!
//! `euc` 0.5 draws on one thread (it has no parallel feature). Its shaders
//! evaluate the oracle's Phong model in `f32` ([`Lights32`]): Gouraud in
//! the vertex shader, Phong in the fragment shader, flat from a face
//! intensity per triangle computed before the draw call. The vertex shader
//! returns the position already divided by `w` (with `w = 1`), so that
//! `euc`'s homogeneous rasterizer interpolates depth and attributes
//! linearly in screen space, as the oracle's contract does; with the clip
//! `w` it would interpolate perspective-correctly and differ from the
//! oracle by the model, not by its precision. `euc` does not clip, so only
//! scenes in front of the near plane are drawn right (the benchmark sphere
//! is). It culls back faces itself (clockwise in NDC); a mesh culled
//! `Front` is handed over with its triangles reversed. Its coverage test is
//! inclusive (every barycentric weight in `0..=1`), without a top-left
//! rule, and its depth test `<=`.
//!
//! # Holes and overlaps
//!
//! For a scene of one closed mesh with back faces culled (the reference
//! sphere), every pixel inside the oracle's coverage should be covered by
//! exactly one front face. Counted per pixel, before any depth test: the
//! `f32` rasterizer counts during rasterization ([`f32raster::render`]
//! with a [`Probe`]); `euc` draws the scene a second time, untimed, without a
//! depth buffer (so every fragment reaches the target) into a target that
//! counts its writes. A hole is a pixel the oracle covers that no triangle
//! covers; an overlap a pixel covered twice or more.
//!
//! # Judging
//!
//! Against [`oracle_reference`], the oracle's winning fragment of each
//! pixel from its own projection. Coverage: pixels drawn by one and not
//! the other. Colour: at pixels both draw with the same triangle, the
//! channel errors against the oracle's unrounded values (coverage judged
//! apart from shading, as [`crate::scene3d::compare`] does); pixels where
//! the neighbouring triangle won (unsnapped vertices move shared edges
//! across pixel centres) are counted as face mismatches, and the errors
//! over every pixel both draw are kept too ([`Judgement::colors_any`]).
//! Which triangle won comes from an untimed run of each renderer.

use std::collections::HashMap;
use std::time::Instant;

use euc::buffer::Buffer2d;
use euc::rasterizer::{BackfaceCullingDisabled, BackfaceCullingEnabled, Triangles};
use euc::{Pipeline, Target};
use glam::{Mat4, Vec3};

use super::{Record, SceneResult};
use crate::f32raster::{
    self, face_id, rgba, Lights32, Mesh32, Probe, Scene32, Target32, Transforms32, NO_FACE,
};
use crate::oracle3d::{project, shade, Cull, Fragment, Mesh, Shader, Shading};
use crate::scene3d::{method_index, MethodErrors, Scene3d};

/// A frame as the judge reads it: colour, and the 16-bit depth equivalent
/// where something was drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Width in pixels.
    pub width: u16,
    /// Height in pixels.
    pub height: u16,
    /// R, G, B, A, row after row.
    pub color: Vec<[u8; 4]>,
    /// `round(depth * 65535)` with depth in `0..=1`, `None` where nothing
    /// was drawn.
    pub z: Vec<Option<u16>>,
    /// The triangle drawn at each pixel, by its index over all meshes in
    /// order ([`NO_FACE`] where none), from an untimed run.
    pub faces: Vec<u32>,
}

/// `d` in `0..=1` on the 16-bit scale; 1 (the cleared value) is nothing
/// drawn.
fn z16(d: f32) -> Option<u16> {
    // d < 1 lies in 0..65535 after scaling; the clamp keeps u16's range.
    (d < 1.0).then(|| (f64::from(d) * 65535.0).round().clamp(0.0, 65535.0) as u16)
}

impl Frame {
    /// The frame of the `f32` rasterizer, with the faces of `probe`.
    pub fn from_f32(t: &Target32, probe: &Probe) -> Self {
        Self {
            width: t.width,
            height: t.height,
            color: t.color.clone(),
            z: t.depth.iter().map(|&d| z16(d)).collect(),
            faces: probe.faces.clone(),
        }
    }
}

/// The oracle's winning fragment at a pixel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Won {
    /// The fragment, unrounded.
    pub fragment: Fragment,
    /// Its method's [`method_index`].
    pub method: usize,
    /// Its triangle's index over all meshes, in order.
    pub face: u32,
}

/// The oracle's winning fragment of every pixel (strictly less rounded Z
/// wins, meshes in order, as [`crate::oracle3d::Frame`] draws), row after
/// row.
///
/// # Panics
///
/// If the oracle refuses the scene (the report's scenes are valid).
pub fn oracle_reference(s: &Scene3d) -> Vec<Option<Won>> {
    let scene = s.oracle();
    let cfg = scene.config();
    let lights = scene.view_lights();
    let w = usize::from(scene.width);
    let mut won: Vec<Option<Won>> = vec![None; w * usize::from(scene.height)];
    let mut first_face = 0;
    for spec in &s.meshes {
        let mesh = &spec.mesh;
        let method = method_index(mesh.shading);
        for prim in project(scene, mesh).expect("the target fits the guard band") {
            let shader = Shader {
                shading: mesh.shading,
                cull: mesh.cull,
                material: &mesh.material,
                lights: &lights,
                flat: prim.flat,
            };
            let face = face_id(first_face + prim.triangle);
            // Guard-band clipping keeps the snapped vertices in the band.
            for f in shade(&prim.vertices, &shader, &cfg).expect("vertices in the band") {
                let i = usize::from(f.y) * w + usize::from(f.x);
                if won[i].is_none_or(|o| f.rounded_z() < o.fragment.rounded_z()) {
                    won[i] = Some(Won {
                        fragment: f,
                        method,
                        face,
                    });
                }
            }
        }
        first_face += mesh.indices.len();
    }
    won
}

/// Every directed edge of `m` has its reverse exactly once: a closed,
/// consistently wound surface.
pub fn is_closed(m: &Mesh) -> bool {
    let mut edges: HashMap<(u32, u32), i32> = HashMap::new();
    for t in &m.indices {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            *edges.entry((a, b)).or_default() += 1;
        }
    }
    edges
        .iter()
        .all(|(&(a, b), &n)| n == 1 && edges.get(&(b, a)) == Some(&1))
}

/// Whether holes and overlaps mean something for `s`: one closed mesh,
/// back faces culled.
pub fn counts_holes(s: &Scene3d) -> bool {
    matches!(&s.meshes[..], [m] if m.mesh.cull == Cull::Back && is_closed(&m.mesh))
}

/// A frame judged against the oracle.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Judgement {
    /// Pixels the oracle covers.
    pub oracle_covered: usize,
    /// Pixels both cover.
    pub covered: usize,
    /// Pixels covered by one of the frame and the oracle but not the other.
    pub coverage_mismatches: usize,
    /// Pixels both cover where a different triangle won: on an edge that
    /// the unsnapped vertices (or the missing top-left rule) give to the
    /// neighbour.
    pub face_mismatches: usize,
    /// Largest `|Z - oracle Z|` at a pixel both cover with the same
    /// triangle.
    pub max_z: u16,
    /// Colour errors against the oracle's unrounded values at the pixels
    /// both cover with the same triangle (so coverage is judged apart from
    /// shading, as [`crate::scene3d::compare`] does), per method
    /// ([`method_index`]).
    pub colors: [MethodErrors; 3],
    /// Colour errors at every pixel both cover, whichever triangle won.
    pub colors_any: MethodErrors,
    /// Pixels the oracle covers that no triangle covers, where counted.
    pub holes: Option<usize>,
    /// Pixels covered by two triangles or more, where counted.
    pub overlaps: Option<usize>,
}

impl Judgement {
    /// The colour errors of all methods together, at pixels of the same
    /// triangle.
    pub fn errors(&self) -> MethodErrors {
        let mut all = MethodErrors::default();
        for e in &self.colors {
            all.merge(e);
        }
        all
    }
}

fn add(e: &mut MethodErrors, d: f64) {
    e.samples += 1;
    e.max = e.max.max(d);
    e.sum += d;
}

/// `frame` against the oracle's reference (from [`oracle_reference`]);
/// with `counts` (triangles covering each pixel), holes and overlaps too.
///
/// # Panics
///
/// If the sizes differ.
pub fn judge(frame: &Frame, oracle: &[Option<Won>], counts: Option<&[u8]>) -> Judgement {
    assert_eq!(frame.z.len(), oracle.len(), "frame and oracle sizes differ");
    assert_eq!(frame.faces.len(), oracle.len(), "faces and oracle differ");
    let mut out = Judgement::default();
    let pixels = frame.z.iter().zip(&frame.color).zip(&frame.faces);
    for (((z, color), face), won) in pixels.zip(oracle) {
        let (z, won) = match (z, won) {
            (None, None) => continue,
            (Some(z), Some(won)) => (z, won),
            _ => {
                out.coverage_mismatches += 1;
                continue;
            }
        };
        out.covered += 1;
        let same = *face == won.face;
        if same {
            out.max_z = out.max_z.max(z.abs_diff(won.fragment.rounded_z()));
        } else {
            out.face_mismatches += 1;
        }
        for (c, o) in color.iter().zip(won.fragment.rgb) {
            let d = (f64::from(*c) - o).abs();
            add(&mut out.colors_any, d);
            if same {
                add(&mut out.colors[won.method], d);
            }
        }
    }
    out.oracle_covered = oracle.iter().filter(|w| w.is_some()).count();
    if let Some(c) = counts {
        assert_eq!(c.len(), oracle.len(), "counts and oracle sizes differ");
        let holes = c.iter().zip(oracle).filter(|(&n, w)| n == 0 && w.is_some());
        out.holes = Some(holes.count());
        out.overlaps = Some(c.iter().filter(|&&n| n >= 2).count());
    }
    out
}

/// The median of `repeats` (at least one) timings of `frame`, in
/// milliseconds, after one untimed warm-up run.
pub fn median_ms(repeats: usize, mut frame: impl FnMut()) -> f64 {
    frame();
    let mut t: Vec<f64> = (0..repeats.max(1))
        .map(|_| {
            let start = Instant::now();
            frame();
            start.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    t.sort_by(f64::total_cmp);
    let n = t.len();
    if n % 2 == 1 {
        t[n / 2]
    } else {
        (t[n / 2 - 1] + t[n / 2]) / 2.0
    }
}

/// A vertex as `euc` is handed it: an index into the mesh and the index of
/// its triangle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EucVertex {
    index: u32,
    triangle: u32,
}

/// `euc`'s vertex list of `m`: three vertices a triangle, reversed for a
/// mesh culled `Front`.
fn euc_vertices(m: &Mesh32) -> Vec<EucVertex> {
    let mut out = Vec::with_capacity(m.indices.len() * 3);
    for (t, idx) in m.indices.iter().enumerate() {
        let triangle = u32::try_from(t).expect("fewer than 2^32 triangles");
        let order = if m.cull == Cull::Front {
            [idx[2], idx[1], idx[0]]
        } else {
            *idx
        };
        out.extend(order.map(|index| EucVertex { index, triangle }));
    }
    out
}

type V3 = (f32, f32, f32);

fn tuple(v: Vec3) -> V3 {
    (v.x, v.y, v.z)
}

fn vec(t: V3) -> Vec3 {
    Vec3::new(t.0, t.1, t.2)
}

/// One mesh's shaders.
struct EucShader<'a> {
    mesh: &'a Mesh32,
    tf: Transforms32,
    lights: &'a Lights32,
    /// Flat: the intensity of each triangle.
    flats: Vec<Vec3>,
    /// The index of the mesh's first triangle over all meshes.
    first_face: usize,
}

impl Pipeline for EucShader<'_> {
    type Vertex = EucVertex;
    /// Flat and Gouraud: the intensity, and zeros. Phong: the view-space
    /// normal and position.
    type VsOut = (V3, V3);
    type Pixel = [u8; 4];

    fn vert(&self, v: &EucVertex) -> ([f32; 4], (V3, V3)) {
        let i = v.index as usize;
        let view = self.tf.model_view.transform_point3(self.mesh.positions[i]);
        let clip = self.tf.projection * view.extend(1.0);
        let normal = || (self.tf.normal * self.mesh.normals[i]).normalize();
        let out = match self.mesh.shading {
            Shading::Flat => (tuple(self.flats[v.triangle as usize]), tuple(Vec3::ZERO)),
            Shading::Gouraud => {
                let i = self.lights.intensity(&self.mesh.material, normal(), view);
                (tuple(i), tuple(Vec3::ZERO))
            }
            Shading::Phong => (tuple(normal()), tuple(view)),
        };
        let ndc = clip.truncate() / clip.w;
        ([ndc.x, ndc.y, ndc.z, 1.0], out)
    }

    fn frag(&self, (a, b): &(V3, V3)) -> [u8; 4] {
        let m = &self.mesh.material;
        let i = match self.mesh.shading {
            Shading::Flat | Shading::Gouraud => vec(*a).clamp(Vec3::ZERO, Vec3::ONE),
            Shading::Phong => self
                .lights
                .intensity(m, vec(*a).normalize_or_zero(), vec(*b)),
        };
        rgba(i, m.alpha)
    }
}

/// The shaders of the untimed pass that records which triangle wins each
/// pixel: [`EucShader`]'s positions, the triangle's index as the pixel.
struct FaceShader<'a>(EucShader<'a>);

impl Pipeline for FaceShader<'_> {
    type Vertex = EucVertex;
    /// The triangle's index over all meshes, the same at its three vertices
    /// (exact in `f32` below `2^24`).
    type VsOut = f32;
    type Pixel = u32;

    fn vert(&self, v: &EucVertex) -> ([f32; 4], f32) {
        let face = face_id(self.0.first_face + v.triangle as usize);
        (self.0.vert(v).0, face as f32)
    }

    fn frag(&self, face: &f32) -> u32 {
        // The weights sum to 1 within an ulp or so: rounding recovers it.
        face.round() as u32
    }
}

/// A target that counts the fragments written to each pixel.
struct Counter {
    size: [usize; 2],
    counts: Vec<u8>,
}

impl Target for Counter {
    type Item = [u8; 4];

    fn size(&self) -> [usize; 2] {
        self.size
    }

    unsafe fn set(&mut self, [x, y]: [usize; 2], _: [u8; 4]) {
        let c = &mut self.counts[y * self.size[0] + x];
        *c = c.saturating_add(1);
    }

    unsafe fn get(&self, _: [usize; 2]) -> [u8; 4] {
        [0; 4]
    }

    fn clear(&mut self, _: [u8; 4]) {
        self.counts.fill(0);
    }
}

/// A scene ready for `euc`: its `f32` form and each mesh's vertex list.
pub struct EucScene {
    scene: Scene32,
    vertices: Vec<Vec<EucVertex>>,
}

impl EucScene {
    /// `s` converted once.
    pub fn new(s: &Scene3d) -> Self {
        let scene = Scene32::new(s);
        let vertices = scene.meshes.iter().map(euc_vertices).collect();
        Self { scene, vertices }
    }

    /// Clears the buffers and draws every mesh. Without `depth` there is no
    /// depth test.
    pub fn render<T: Target<Item = [u8; 4]>>(
        &self,
        color: &mut T,
        depth: Option<&mut Buffer2d<f32>>,
    ) {
        color.clear([0; 4]);
        let setup = self.scene.frame_setup();
        self.draw(&setup, |s| s, color, depth);
    }

    /// Draws every mesh with the pipeline `pipe` makes of its shaders,
    /// clearing `depth` first.
    fn draw<'s, P, T>(
        &'s self,
        (view, projection, lights): &'s (Mat4, Mat4, Lights32),
        pipe: impl Fn(EucShader<'s>) -> P,
        target: &mut T,
        mut depth: Option<&mut Buffer2d<f32>>,
    ) where
        P: Pipeline<Vertex = EucVertex>,
        T: Target<Item = P::Pixel>,
    {
        if let Some(d) = depth.as_deref_mut() {
            d.clear(1.0);
        }
        let mut first_face = 0;
        for (mesh, vertices) in self.scene.meshes.iter().zip(&self.vertices) {
            let tf = Transforms32::new(*view, *projection, mesh);
            let flats = match mesh.shading {
                Shading::Flat => mesh
                    .indices
                    .iter()
                    .map(|t| {
                        let p =
                            t.map(|i| tf.model_view.transform_point3(mesh.positions[i as usize]));
                        lights.flat(&mesh.material, p)
                    })
                    .collect(),
                Shading::Gouraud | Shading::Phong => Vec::new(),
            };
            let shader = pipe(EucShader {
                mesh,
                tf,
                lights,
                flats,
                first_face,
            });
            first_face += mesh.indices.len();
            let d = depth.as_deref_mut();
            if mesh.cull == Cull::None {
                shader.draw::<Triangles<'_, Buffer2d<f32>, BackfaceCullingDisabled>, _>(
                    vertices, target, d,
                );
            } else {
                shader.draw::<Triangles<'_, Buffer2d<f32>, BackfaceCullingEnabled>, _>(
                    vertices, target, d,
                );
            }
        }
    }

    /// The fragments each pixel receives without a depth test.
    pub fn counts(&self) -> Vec<u8> {
        let size = self.size();
        let mut counter = Counter {
            size,
            counts: vec![0; size[0] * size[1]],
        };
        self.render(&mut counter, None);
        counter.counts
    }

    /// The triangle that wins each pixel's depth test, [`NO_FACE`] where
    /// none.
    pub fn faces(&self) -> Vec<u32> {
        let mut faces = Buffer2d::new(self.size(), NO_FACE);
        let (_, mut depth) = self.buffers();
        let setup = self.scene.frame_setup();
        self.draw(&setup, FaceShader, &mut faces, Some(&mut depth));
        faces.as_ref().to_vec()
    }

    fn size(&self) -> [usize; 2] {
        [
            usize::from(self.scene.width),
            usize::from(self.scene.height),
        ]
    }

    /// The colour and depth buffers of the scene's size.
    pub fn buffers(&self) -> (Buffer2d<[u8; 4]>, Buffer2d<f32>) {
        let size = self.size();
        (Buffer2d::new(size, [0; 4]), Buffer2d::new(size, 1.0))
    }

    /// The judge's frame of `euc`'s buffers (depth from NDC `-1..=1`), with
    /// the faces of an untimed run.
    pub fn frame(&self, color: &Buffer2d<[u8; 4]>, depth: &Buffer2d<f32>) -> Frame {
        Frame {
            width: self.scene.width,
            height: self.scene.height,
            color: color.as_ref().to_vec(),
            z: depth
                .as_ref()
                .iter()
                .map(|&d| z16((d + 1.0) / 2.0))
                .collect(),
            faces: self.faces(),
        }
    }
}

/// One renderer's result on one scene: time and judgement.
#[derive(Clone, Debug, PartialEq)]
pub struct Measured {
    /// Median frame time in milliseconds.
    pub median_ms: f64,
    /// The frame against the oracle.
    pub judgement: Judgement,
}

/// `euc` on `s`: timed over `repeats` frames, then judged.
pub fn measure_euc(s: &Scene3d, oracle: &[Option<Won>], repeats: usize) -> Measured {
    let e = EucScene::new(s);
    let (mut color, mut depth) = e.buffers();
    let median_ms = median_ms(repeats, || e.render(&mut color, Some(&mut depth)));
    let counts = counts_holes(s).then(|| e.counts());
    Measured {
        median_ms,
        judgement: judge(&e.frame(&color, &depth), oracle, counts.as_deref()),
    }
}

/// The straightforward `f32` rasterizer on `s`: timed over `repeats`
/// frames, then judged.
pub fn measure_f32(s: &Scene3d, oracle: &[Option<Won>], repeats: usize) -> Measured {
    let scene = Scene32::new(s);
    let mut target = Target32::new(scene.width, scene.height);
    let median_ms = median_ms(repeats, || {
        target.clear();
        f32raster::render(&scene, &mut target, None);
    });
    let mut probe = Probe::new(target.color.len());
    let mut probed = Target32::new(scene.width, scene.height);
    f32raster::render(&scene, &mut probed, Some(&mut probe));
    assert_eq!(probed, target, "the probe does not change the frame");
    let frame = Frame::from_f32(&target, &probe);
    let counts = counts_holes(s).then_some(&probe.counts[..]);
    Measured {
        median_ms,
        judgement: judge(&frame, oracle, counts),
    }
}

fn scene_result(scene_name: &str, m: &Measured) -> SceneResult {
    let j = &m.judgement;
    let e = j.errors();
    SceneResult {
        scene: scene_name.into(),
        median_ms: m.median_ms,
        instructions: None,
        max_error: e.max,
        mean_error: e.mean(),
        samples: e.samples as u64,
        coverage_mismatches: j.coverage_mismatches as u64,
        holes_and_overlaps: j.holes.zip(j.overlaps).map(|(h, o)| (h + o) as u64),
    }
}

/// `euc` and the `f32` rasterizer drawing `s`, each timed over `repeats`
/// frames (the median, after a warm-up, clear included) and judged against
/// the oracle: the records `"euc"` and `"f32"` of method `method_label`,
/// one scene each. The colour errors are those at pixels drawn with the
/// oracle's triangle ([`Judgement::colors`]); holes and overlaps are
/// counted when `s` is one closed mesh with back faces culled.
pub fn side_by_side(
    scene_name: &str,
    s: &Scene3d,
    method_label: &str,
    repeats: usize,
) -> Vec<Record> {
    let oracle = oracle_reference(s);
    let euc = measure_euc(s, &oracle, repeats);
    let f32 = measure_f32(s, &oracle, repeats);
    [("euc", euc), ("f32", f32)]
        .iter()
        .map(|(name, m)| {
            Record::new(
                name,
                None,
                false,
                method_label,
                vec![scene_result(scene_name, m)],
            )
        })
        .collect()
}
