//! The 3D pipeline: meshes through the vertex stage, the primitive stage
//! (trivial rejection, near-plane and guard-band clipping, perspective
//! divide, snapping, culling) and the rasterizer, shaded flat, Gouraud or
//! Phong with the illumination model of [`crate::light`].
//!
//! The rules where the contract is silent (the order of the stages, the
//! guard-band planes, clipping, culling on the snapped triangle, lighting
//! in view space) are those of `ARCHITECTURE.md`, "3D pipeline rules",
//! which the host's f64 oracle implements too.
//!
//! ```
//! use fixel::camera::{look_at, Projection};
//! use fixel::fixed::types::{I16F16, I2F30, I32F32};
//! use fixel::light::{Light, Lights, Material, Viewer};
//! use fixel::mesh::Mesh;
//! use fixel::pipeline::{draw_mesh, Camera, MeshDraw, Method};
//! use fixel::{geom::Affine, Cull, Exact, Frame, Rasterizer, Rgba, Target};
//!
//! let v32 = |x: f32, y: f32, z: f32| [x, y, z].map(I32F32::from_num);
//! let v16 = |x: f32, y: f32, z: f32| [x, y, z].map(I16F16::from_num);
//! // One triangle facing the camera, normals towards it.
//! let positions = [v16(-1.0, -1.0, 0.0), v16(1.0, -1.0, 0.0), v16(0.0, 1.0, 0.0)];
//! let normals = [[I2F30::ZERO, I2F30::ZERO, I2F30::ONE]; 3];
//! let mesh = Mesh::new(&positions, Some(&normals), &[[0, 1, 2]]).unwrap();
//! let camera = Camera {
//!     view: look_at(v32(0.0, 0.0, 4.0), v32(0.0, 0.0, 0.0), v32(0.0, 1.0, 0.0)).unwrap(),
//!     projection: Projection::Perspective {
//!         focal: I32F32::from_num(2.414_213_5),
//!         near: I32F32::ONE,
//!         far: I32F32::from_num(10),
//!     },
//! };
//! let white = [I16F16::ONE; 3];
//! let light = Light::Directional { direction: v32(0.0, 0.0, -1.0), color: white };
//! let lights = Lights::<1>::new(white, &[light], Viewer::Infinite, &camera.view).unwrap();
//! let material = Material {
//!     ka: I16F16::from_num(0.1),
//!     kd: I16F16::from_num(0.8),
//!     ks: I16F16::ZERO,
//!     n: 1,
//!     ambient_color: [I16F16::ONE, I16F16::ZERO, I16F16::ZERO],
//!     diffuse_color: [I16F16::ONE, I16F16::ZERO, I16F16::ZERO],
//!     specular_color: white,
//!     alpha: 255,
//! };
//! let draw = MeshDraw { mesh, model: Affine::IDENTITY, material, method: Method::Gouraud, cull: Cull::Back };
//! let mut frame = Frame::<32, 24>::new(Rgba::BLACK);
//! let stats = draw_mesh(&Rasterizer::<Exact, 4>::new(), &mut frame, &camera, &lights, &draw).unwrap();
//! assert_eq!(stats.drawn, 1);
//! // Lit head-on: (0.1 + 0.8) * 255 = 229.5 in red.
//! let centre = frame.pixel(16, 12).unwrap();
//! assert!((229..=230).contains(&centre.color.r) && centre.color.g == 0);
//! ```

mod active;
mod bin;
mod clip;
mod corner;
mod first_row;
mod options;
#[cfg(feature = "phong")]
mod phong;
mod row;
mod screen;
mod screen_map;
mod shade;
mod strip;
#[cfg(all(feature = "phong", feature = "gouraud", feature = "specialize"))]
mod swap;
mod vertex;

use fixed::types::I16F16;

use crate::camera::{CameraError, Projection};
use crate::geom::Affine;
use crate::light::{LightError, Lights, Material, Shader};
use crate::mesh::Mesh;
use crate::num::mul_u32;
use crate::raster::{Biased, Channels, Cull, Interpolation, Position, RasterError, Rasterizer};
use crate::target::band::RowWindow;
use crate::target::Target;

pub use active::{ActiveList, ActiveSlot, BAND_CACHE};
pub use bin::RowSpan;
use clip::{clip_polygon_to, guard_band_planes};
pub use corner::VertexSlot;
use corner::{Corner, GridCorners, CLIP_MASK, VIEW_MASK};
pub use first_row::FirstRow;
pub use options::{DrawOptions, Skips};
use screen::snap_in_band;
use screen_map::ScreenMap;
use shade::shade_primitive;
pub use strip::{draw_band, sample_rows, BandStats};
use vertex::{ClipVertex, Needs, PhongVertex, Transforms};

/// The camera: the view transform (world to view space, e.g. from
/// [`crate::camera::look_at`]) and the projection.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Camera {
    /// World to view space.
    pub view: Affine,
    /// View to clip space.
    pub projection: Projection,
}

/// How a mesh is shaded (the contract's "Illumination").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Method {
    /// One face normal per triangle, lit once at its centroid.
    Flat,
    /// The model evaluated at the vertices, the intensities interpolated.
    #[default]
    Gouraud,
    /// Normals (and view-space positions where the lights or the viewer
    /// need them) interpolated, the normal renormalized and the model
    /// evaluated per sample.
    Phong,
}

impl Method {
    /// Whether this build carries the method (its cargo feature, `flat`,
    /// `gouraud` or `phong`, is on).
    pub const fn is_enabled(self) -> bool {
        match self {
            Self::Flat => cfg!(feature = "flat"),
            Self::Gouraud => cfg!(feature = "gouraud"),
            Self::Phong => cfg!(feature = "phong"),
        }
    }
}

/// One mesh to draw, with everything that says how.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MeshDraw<'a> {
    /// The triangles; Gouraud and Phong shading need its normals.
    pub mesh: Mesh<'a>,
    /// Model to world space.
    pub model: Affine,
    /// The material.
    pub material: Material,
    /// The shading method.
    pub method: Method,
    /// Which faces are dropped, decided on the snapped screen triangle.
    pub cull: Cull,
}

/// Why a mesh could not be drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DrawError {
    /// The target is larger than the guard band admits, or the projection
    /// is invalid for it.
    Camera(CameraError),
    /// The material does not fit the lighting formats.
    Light(LightError),
    /// The rasterizer refused the target.
    Raster(RasterError),
    /// Gouraud and Phong shading need vertex normals; the mesh has none.
    MissingNormals,
    /// This build does not carry the shading method (its cargo feature
    /// is off).
    MethodDisabled(Method),
    /// The vertex cache has no slot (for a mesh with vertices), or fewer
    /// slots than the mesh has vertices where each needs one of its own
    /// ([`MeshPass::for_each_cached`]).
    CacheTooSmall {
        /// The slots needed.
        needed: usize,
    },
    /// The row bins have fewer entries than the mesh has triangles.
    BinsTooSmall {
        /// The entries needed.
        needed: usize,
    },
    /// The first rows' word ([`FirstRow`]) does not hold every row of the
    /// frame (a `u8` holds frames of at most 254 rows).
    RowsTooMany {
        /// The frame's height.
        height: u16,
    },
    /// A transformed coordinate left `I32F32` (the triangles before it
    /// were drawn).
    OutOfRange {
        /// The triangle's position in the mesh.
        triangle: usize,
    },
}

impl core::fmt::Display for DrawError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Camera(e) => write!(f, "camera: {e}"),
            Self::Light(e) => write!(f, "lighting: {e}"),
            Self::Raster(e) => write!(f, "rasterizer: {e}"),
            Self::MissingNormals => f.write_str("the shading method needs vertex normals"),
            Self::MethodDisabled(m) => write!(f, "this build has no {m:?} shading"),
            Self::CacheTooSmall { needed } => {
                write!(f, "the vertex cache needs {needed} slots")
            }
            Self::BinsTooSmall { needed } => {
                write!(f, "the row bins need {needed} entries")
            }
            Self::RowsTooMany { height } => {
                write!(f, "the first rows' word does not hold {height} rows")
            }
            Self::OutOfRange { triangle } => {
                write!(f, "triangle {triangle} leaves the I32F32 range")
            }
        }
    }
}

impl core::error::Error for DrawError {}

impl From<CameraError> for DrawError {
    fn from(e: CameraError) -> Self {
        Self::Camera(e)
    }
}

impl From<LightError> for DrawError {
    fn from(e: LightError) -> Self {
        Self::Light(e)
    }
}

impl From<RasterError> for DrawError {
    fn from(e: RasterError) -> Self {
        Self::Raster(e)
    }
}

/// What happened to a mesh's triangles.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DrawStats {
    /// Mesh triangles processed.
    pub triangles: usize,
    /// Triangles dropped whole by trivial rejection.
    pub rejected: usize,
    /// Triangles cut by the near plane or the guard band.
    pub clipped: usize,
    /// Primitives (triangles or pieces of them) culled or of zero area.
    pub culled: usize,
    /// Primitives handed to the rasterizer's pixel loop.
    pub drawn: usize,
}

/// `floor((2 (a + b + c) + 3) / 6) = floor((a + b + c + 1) / 3)`, the
/// mean of three `i32` rounded to nearest (ties up), exactly, in 32-bit
/// words and one `u32 x u32 -> u64` product (a 64-bit division is a long
/// software one on a Cortex-M0). With `w = a + b + c + 1 + 3 2^31` in `1
/// ..= 3 2^32 - 2` (non-negative, and the offset a multiple of 3) and `2^32
/// = 3 T + 1` (`T = floor(2^32 / 3)`): `w = w_h 2^32 + w_l` gives
/// `floor(w / 3) = w_h T + floor((w_h + w_l) / 3)`, and the same once
/// more for `z = w_h + w_l <= 2^32 + 2` (`z_h <= 1`, `z_l <= 2` when `z_h =
/// 1`) leaves a `u32` to divide by 3, `floor(x 0xAAAA_AAAB 2^-33)` for
/// every `u32 x`. The mean is `floor(w / 3) - 2^31`, below `2^32 - 2^31`.
///
/// Inlined: a call a coordinate of each face the flat method lights (the
/// M0's flat reference frame 9 K instructions cheaper).
#[inline(always)]
fn centroid(v: [i32; 3]) -> i32 {
    // floor(2^32 / 3).
    const THIRD: u32 = 1_431_655_765;
    let div3 = |x: u32| (mul_u32(x, 0xAAAA_AAAB) >> 33) as u32;
    // |a + b + c + 1| <= 3 2^31: the offset sum lies in 1..=3 2^32 - 2.
    let w = (i64::from(v[0]) + i64::from(v[1]) + i64::from(v[2]) + 1 + (3 << 31)) as u64;
    let (wh, wl) = ((w >> 32) as u32, w as u32);
    let z = u64::from(wh) + u64::from(wl);
    let (zh, zl) = ((z >> 32) as u32, z as u32);
    // floor(w / 3) < 2^32: each part, and their sum, a u32.
    let q = wh * THIRD + zh * THIRD + div3(zh + zl);
    q.wrapping_sub(1 << 31) as i32
}

/// One primitive ready for the rasterizer: a mesh triangle, or a piece of
/// one cut by clipping, snapped to the screen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Primitive {
    /// The mesh triangle it comes from.
    pub triangle: usize,
    /// Its snapped positions and vertex depths, in the mesh triangle's
    /// winding.
    pub positions: [Position; 3],
    /// What the mesh's method shades it with.
    shading: Shading,
    /// Whether it is a piece of a clipped triangle (its normals are
    /// interpolants, not unit).
    clipped: bool,
}

impl Primitive {
    /// Whether its walk can be paused between bands
    /// ([`MeshPass::draw_band_active`]): flat and Gouraud primitives (the
    /// Phong walk's per-sample state is not paused).
    fn is_pausable(&self) -> bool {
        matches!(self.shading, Shading::Flat(_) | Shading::Gouraud(_))
    }
}

/// What a primitive is shaded with, by its mesh's method: only what that
/// method reads is built and copied. Its tag a word, so that each payload
/// starts word-aligned: the Gouraud intensities' 18 bytes are cleared by
/// five stores, not a call of `memset` on the M0 (at offset 2 they took
/// nine halfword stores, beyond the compiler's inline limit).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u32)]
#[cfg_attr(
    not(all(feature = "flat", feature = "gouraud", feature = "phong")),
    allow(dead_code)
)]
enum Shading {
    /// The mesh triangle's intensity, shared by its pieces.
    Flat([u16; 3]),
    /// The vertex intensities, clipped and biased for the rasterizer.
    Gouraud(Channels),
    /// The vertex normals and view-space positions.
    Phong([PhongVertex; 3]),
}

/// One mesh prepared for one target: its transforms, its material's
/// lighting and the target's guard band.
///
/// [`draw_mesh`] is [`MeshPass::for_each`] with [`MeshPass::draw`]; the
/// two steps are open so that a caller can sort, bin (strip rendering) or
/// inspect the primitives between them.
#[derive(Debug)]
pub struct MeshPass<'a, const L: usize, const STEPS: u32 = 3, const TABLE: usize = 0> {
    draw: &'a MeshDraw<'a>,
    shader: Shader<'a, L, STEPS, TABLE>,
    needs: Needs,
    tf: Transforms,
    /// The 32-bit path from mesh positions to snapped corners, where the
    /// transform allows it (else `None`: the 64-bit path, `Corner::set`).
    map: Option<ScreenMap>,
    width: u16,
    height: u16,
    subpixel_bits: u32,
    options: DrawOptions,
    /// The terms of the model the shader's kernel keeps under `options`
    /// (`shade::kernel`), derived once a pass.
    kernel: [bool; 3],
}

impl<'a, const L: usize> MeshPass<'a, L> {
    /// Prepares `draw` for a `width x height` target and the rasterizer
    /// `Rasterizer<M, S>`, with the accurate ends of the shader's knobs
    /// (see [`MeshPass::new_tuned`]).
    ///
    /// # Errors
    ///
    /// [`DrawError`] except [`DrawError::OutOfRange`].
    pub fn new<M: Interpolation, const S: u32>(
        raster: &Rasterizer<M, S>,
        camera: &Camera,
        lights: &'a Lights<L>,
        draw: &'a MeshDraw<'a>,
        width: u16,
        height: u16,
    ) -> Result<Self, DrawError> {
        Self::new_tuned(raster, camera, lights, draw, width, height)
    }
}

impl<'a, const L: usize, const STEPS: u32, const TABLE: usize> MeshPass<'a, L, STEPS, TABLE> {
    /// [`MeshPass::new`] with a [`Shader`] of `STEPS` Newton steps for its
    /// reciprocal square roots (also used for Phong's per-sample normals)
    /// and a `cos^n` table of `TABLE` entries (`0`: none), the knobs that
    /// trade accuracy for run time ([`Lights::shader_tuned`]).
    ///
    /// # Errors
    ///
    /// As [`MeshPass::new`].
    pub fn new_tuned<M: Interpolation, const S: u32>(
        _raster: &Rasterizer<M, S>,
        camera: &Camera,
        lights: &'a Lights<L>,
        draw: &'a MeshDraw<'a>,
        width: u16,
        height: u16,
    ) -> Result<Self, DrawError> {
        let band = Rasterizer::<M, S>::GUARD_BAND;
        if (i32::from(width) + 1) / 2 > band || (i32::from(height) + 1) / 2 > band {
            return Err(RasterError::TargetTooLarge.into());
        }
        if !draw.method.is_enabled() {
            return Err(DrawError::MethodDisabled(draw.method));
        }
        let shader = lights.shader_tuned::<STEPS, TABLE>(&draw.material)?;
        let needs = match draw.method {
            Method::Flat => Needs::Position,
            Method::Gouraud => Needs::Intensity,
            Method::Phong => Needs::Normal,
        };
        if needs != Needs::Position && draw.mesh.normals().is_none() {
            return Err(DrawError::MissingNormals);
        }
        let clip_map = camera.projection.clip_map(width.max(1), height.max(1))?;
        let model_view = draw
            .model
            .then(&camera.view)
            .ok_or(CameraError::OutOfRange)?;
        let options = DrawOptions::DEFAULT;
        let kernel = shade::kernel(&shader, options.skips.kernels);
        Ok(Self {
            draw,
            shader,
            needs,
            map: ScreenMap::new(&model_view, &clip_map, width, height, S),
            tf: Transforms::new(model_view, clip_map),
            width,
            height,
            subpixel_bits: S,
            options,
            kernel,
        })
    }

    /// The pass drawing with `options` instead of [`DrawOptions::DEFAULT`].
    pub fn with_options(mut self, options: DrawOptions) -> Self {
        self.set_options(options);
        self
    }

    /// Draws from now on with `options`: [`MeshPass::with_options`] in
    /// place, for a pass borrowed where it was made.
    pub fn set_options(&mut self, options: DrawOptions) {
        self.kernel = shade::kernel(&self.shader, options.skips.kernels);
        self.options = options;
    }

    /// The options the pass draws with.
    pub fn options(&self) -> &DrawOptions {
        &self.options
    }

    /// Calls `visit` with every primitive of the mesh that can show, in
    /// triangle order, the pieces of a clipped triangle in fan order;
    /// `visit` returns whether the primitive was drawn (`false`: culled).
    ///
    /// Triangles that need no clipping are culled here, on the snapped
    /// positions the rasterizer would use, before their vertices are lit.
    /// Every vertex is transformed for each triangle that uses it; see
    /// [`MeshPass::for_each_cached`] to do it once.
    ///
    /// # Errors
    ///
    /// [`DrawError::OutOfRange`] for the first triangle whose transformed
    /// coordinates leave `I32F32`; the primitives before it were visited.
    pub fn for_each(
        &self,
        visit: impl FnMut(&Primitive) -> Result<bool, DrawError>,
    ) -> Result<DrawStats, DrawError> {
        self.run(&mut Uncached(None), |_| false, |_, _| true, visit)
    }

    /// [`MeshPass::for_each`], transforming and lighting each vertex once:
    /// `cache` holds one slot a mesh vertex (its contents on entry do not
    /// matter; they are cleared).
    ///
    /// # Errors
    ///
    /// [`DrawError::CacheTooSmall`] when `cache` has fewer slots than the
    /// mesh has vertices; else as [`MeshPass::for_each`].
    pub fn for_each_cached(
        &self,
        cache: &mut [VertexSlot],
        visit: impl FnMut(&Primitive) -> Result<bool, DrawError>,
    ) -> Result<DrawStats, DrawError> {
        let n = self.draw.mesh.positions().len();
        let cache = cache
            .get_mut(..n)
            .ok_or(DrawError::CacheTooSmall { needed: n })?;
        VertexSlot::clear(cache);
        self.run(&mut self.cached(cache)?, |_| false, |_, _| true, visit)
    }

    /// `cache` as this pass's vertex cache: one slot a mesh vertex when it
    /// has as many, else `2^k` slots (the most it has), vertex `i` in slot
    /// `i mod 2^k`.
    fn cached<'c>(&self, cache: &'c mut [VertexSlot]) -> Result<Cached<'c>, DrawError> {
        let n = self.draw.mesh.positions().len();
        let len = cache.len();
        let mask = if len >= n {
            usize::MAX
        } else if len > 0 {
            // 2^ilog2(len) <= len: every masked index is in the cache.
            (1 << len.ilog2()) - 1
        } else {
            return Err(DrawError::CacheTooSmall { needed: 1 });
        };
        Ok(Cached { slots: cache, mask })
    }

    /// `run` with the corners of [`BAND_CACHE`] slots of its own, for a
    /// band loop or first rows given no cache. Never inlined: the slots are
    /// in this call's frame, not in that of a caller given a cache, below
    /// which the span loops run.
    #[inline(never)]
    fn with_own_cache<R>(
        &self,
        run: impl FnOnce(&mut Cached<'_>) -> Result<R, DrawError>,
    ) -> Result<R, DrawError> {
        let mut own = [VertexSlot::EMPTY; BAND_CACHE];
        run(&mut self.cached(&mut own)?)
    }

    /// The guard band's four planes, which the 64-bit path's outcodes test
    /// and the clipper cuts by: a few shifts, formed where needed rather
    /// than kept in the pass (128 bytes of every band loop's stack).
    fn planes(&self) -> [clip::Plane; 4] {
        guard_band_planes(self.width, self.height, self.subpixel_bits)
    }

    /// Mesh vertex `i` projected, unlit (normal and intensity zero).
    fn project(&self, i: usize) -> Option<ClipVertex> {
        self.tf.project(*self.draw.mesh.positions().get(i)?)
    }

    /// Puts mesh vertex `i`, projected, into the cache slot `slot`.
    /// Never inlined: the projected vertex stays in this frame, read where
    /// it lies (moving it out of its `Option` copies 80 bytes twice on the
    /// M0).
    #[inline(never)]
    fn fill(&self, slot: &mut VertexSlot, i: usize) -> Option<()> {
        self.set_corner(&mut slot.corner, i, None)?;
        // Mesh indices are `u16`: so is every vertex used.
        slot.vertex = u16::try_from(i).ok()?;
        Some(())
    }

    /// The screen corner of projected vertex `v`.
    /// The corner of mesh vertex `i`, projected as `v`: the 32-bit path's
    /// where the pass has one, as [`MeshPass::fill`] makes it.
    fn corner(&self, i: usize, v: &ClipVertex) -> Option<Corner> {
        let mut c = Corner::EMPTY;
        self.set_corner(&mut c, i, Some(v))?;
        Some(c)
    }

    /// Makes `c` the corner of mesh vertex `i`: the 32-bit path's where
    /// the pass has one and it snaps the vertex, else the 64-bit path's of
    /// `v`, the vertex projected (projected here for none).
    #[inline(always)]
    fn set_corner(&self, c: &mut Corner, i: usize, v: Option<&ClipVertex>) -> Option<()> {
        let p = self.position(i)?;
        if let Some(s) = self.map.as_ref().and_then(|m| m.snap(&p)) {
            c.set_snapped(&s);
            return Some(());
        }
        let projected;
        let v = match v {
            Some(v) => v,
            None => {
                projected = self.project(i)?;
                &projected
            }
        };
        c.set(
            v,
            &self.planes(),
            self.width,
            self.height,
            self.subpixel_bits,
        );
        Some(())
    }

    /// Projected vertex `v` of mesh vertex `i` lit as the method needs
    /// (its normal, and its intensity for Gouraud); `None` when its
    /// lighting point leaves `I32F32`.
    fn light(&self, v: &mut ClipVertex, i: usize) -> Option<()> {
        if self.needs == Needs::Position {
            return Some(());
        }
        v.normal = self.unit_normal(i);
        if self.needs == Needs::Intensity {
            v.intensity = self.intensity_at(i, v.normal)?;
        }
        Some(())
    }

    /// The view-space unit normal of mesh vertex `i`.
    fn unit_normal(&self, i: usize) -> [i32; 3] {
        let n = self.draw.mesh.normals().and_then(|n| n.get(i).copied());
        self.tf.unit_normal(n)
    }

    /// Mesh vertex `i`'s raw position.
    fn position(&self, i: usize) -> Option<[i32; 3]> {
        Some(self.draw.mesh.positions().get(i)?.map(I16F16::to_bits))
    }

    /// The Gouraud intensity of mesh vertex `i` with view-space unit normal
    /// `n`, at its lighting point ([`Transforms::light_point`]); `None`
    /// when that leaves `I32F32`.
    fn intensity_at(&self, i: usize, n: [i32; 3]) -> Option<[u16; 3]> {
        let p = self.tf.light_point(&self.position(i)?)?;
        Some(shade::intensity(&self.shader, self.kernel, n, p))
    }

    /// The Gouraud intensity of mesh vertex `i`, as [`MeshPass::light`]
    /// computes it.
    fn intensity(&self, i: usize) -> Option<[u16; 3]> {
        self.intensity_at(i, self.unit_normal(i))
    }

    /// The flat intensity of the triangle of mesh vertices `idx`: its face
    /// normal ([`Transforms::face_normal`]) lit at its centroid (the mesh
    /// positions' mean, rounded to `I16F16`, at its lighting point); `None`
    /// when that leaves `I32F32`.
    fn flat(&self, idx: [usize; 3]) -> Option<[u16; 3]> {
        let p = [
            self.position(idx[0])?,
            self.position(idx[1])?,
            self.position(idx[2])?,
        ];
        let n = self.tf.face_normal(&p);
        let c = core::array::from_fn(|k| centroid([p[0][k], p[1][k], p[2][k]]));
        let c = self.tf.light_point(&c)?;
        Some(shade::intensity(&self.shader, self.kernel, n, c))
    }

    /// The per-vertex shading of a primitive with vertices `v`, lit.
    fn vertex_shading(&self, v: &[ClipVertex; 3], flat: [u16; 3]) -> Shading {
        match self.draw.method {
            Method::Flat => Shading::Flat(flat),
            Method::Gouraud => Shading::Gouraud(Channels::of(&v.map(|v| v.intensity))),
            Method::Phong => Shading::Phong(v.each_ref().map(PhongVertex::of)),
        }
    }

    /// Lights the projected vertices `v` of mesh vertices `idx` as the
    /// method needs, and returns the flat intensity of their triangle for
    /// flat shading (zero for the other methods); `None` when a view-space
    /// edge leaves `I32F32`.
    fn light_triangle(&self, v: &mut [ClipVertex; 3], idx: [usize; 3]) -> Option<[u16; 3]> {
        for (v, i) in v.iter_mut().zip(idx) {
            self.light(v, i)?;
        }
        match self.draw.method {
            Method::Flat => self.flat(idx),
            _ => Some([0; 3]),
        }
    }

    /// The primitive stage over the mesh's triangles, the vertices from
    /// `corners`.
    ///
    /// `skip` sees each triangle's index first: `true` passes over it
    /// unseen and uncounted (binned strip rendering skips the triangles
    /// whose rows miss the band). `wanted` sees the index and snapped
    /// positions of each triangle that needs no clipping once it has passed
    /// culling, before its vertices are lit: `false` skips it as if `visit`
    /// had drawn it (strip rendering drops a band's other triangles there,
    /// so it lights only its own).
    fn run(
        &self,
        corners: &mut impl Corners<L, STEPS, TABLE>,
        skip: impl Fn(usize) -> bool,
        wanted: impl Fn(usize, &[Position; 3]) -> bool,
        visit: impl FnMut(&Primitive) -> Result<bool, DrawError>,
    ) -> Result<DrawStats, DrawError> {
        let all = 0..self.draw.mesh.indices().len();
        self.run_range(corners, all, skip, wanted, visit)
    }

    /// [`MeshPass::run`] over the triangles `tris` of the mesh (those past
    /// its end left out).
    fn run_range(
        &self,
        corners: &mut impl Corners<L, STEPS, TABLE>,
        tris: core::ops::Range<usize>,
        skip: impl Fn(usize) -> bool,
        wanted: impl Fn(usize, &[Position; 3]) -> bool,
        mut visit: impl FnMut(&Primitive) -> Result<bool, DrawError>,
    ) -> Result<DrawStats, DrawError> {
        let mut stats = DrawStats::default();
        if self.width == 0 || self.height == 0 {
            return Ok(stats);
        }
        let indices = self.draw.mesh.indices();
        let tris = tris.start.min(indices.len())..tris.end.min(indices.len());
        let first = tris.start;
        for (j, idx) in indices.get(tris).unwrap_or(&[]).iter().enumerate() {
            let k = first + j;
            if skip(k) {
                continue;
            }
            stats.triangles += 1;
            let out_of_range = DrawError::OutOfRange { triangle: k };
            let idx = idx.map(usize::from);
            let (out, grid) = corners.screen(self, idx).ok_or(out_of_range)?;
            let [a, b, c] = out;
            let early = self.options.skips.early_reject;
            if early && a & b & c & VIEW_MASK != 0 {
                stats.rejected += 1;
                continue;
            }
            // Without the early rejection a triangle wholly outside goes
            // through the clipper, which leaves nothing of it.
            let clipped = (a | b | c) & CLIP_MASK != 0 || (!early && a & b & c & VIEW_MASK != 0);
            if !clipped {
                let area = grid.area2();
                if early && (area == 0 || self.draw.cull.drops(area)) {
                    stats.culled += 1;
                    continue;
                }
            }
            // Positions only for the triangles not culled (most of a closed
            // mesh's are).
            let pos = grid.positions(self.width, self.height, self.subpixel_bits);
            if !clipped && !wanted(k, &pos) {
                stats.drawn += 1;
                continue;
            }
            if !clipped {
                // The common path: Gouraud from the corners' intensities,
                // lit once; flat and Phong from the vertices recomputed.
                // The primitive is made first and its intensities written
                // where it holds them: moving a whole `Shading` (120 bytes)
                // into it is a call of `memcpy` a triangle on the M0.
                let mut prim = Primitive {
                    triangle: k,
                    positions: pos,
                    shading: Shading::Gouraud(Channels::ZERO),
                    clipped: false,
                };
                match (self.draw.method, &mut prim.shading) {
                    (Method::Gouraud, Shading::Gouraud(rgb)) => {
                        corners.intensities(self, idx, rgb).ok_or(out_of_range)?;
                    }
                    // The face from the mesh positions alone, as
                    // light_triangle finds it (flat lights no vertex).
                    (Method::Flat, shading) => {
                        *shading = Shading::Flat(self.flat(idx).ok_or(out_of_range)?);
                    }
                    // Phong, the remaining method (a Gouraud primitive
                    // starts with its Gouraud shading).
                    (_, shading) => {
                        self.phong_vertices(corners, idx, shading)
                            .ok_or(out_of_range)?;
                    }
                }
                if visit(&prim)? {
                    stats.drawn += 1;
                } else {
                    stats.culled += 1;
                }
                continue;
            }
            stats.clipped += 1;
            let unclipped = out.map(|o| o & CLIP_MASK == 0);
            self.run_clipped(corners, k, idx, (unclipped, pos), &mut stats, &mut visit)?;
        }
        Ok(stats)
    }

    /// Phong's shading of the unclipped triangle of mesh vertices `idx`,
    /// into `shading`: the vertices' view-space positions and unit normals
    /// (as `light_triangle` and `vertex_shading` make them for a clipped
    /// piece), written where the primitive holds them. Never inlined: the
    /// vertices stay out of the triangle loop's stack frame, which the band
    /// paths keep while the primitive is drawn.
    #[inline(never)]
    fn phong_vertices(
        &self,
        corners: &mut impl Corners<L, STEPS, TABLE>,
        idx: [usize; 3],
        shading: &mut Shading,
    ) -> Option<()> {
        let views = corners.unclipped(self, idx)?;
        *shading = Shading::Phong([PhongVertex::ZERO; 3]);
        if let Shading::Phong(p) = shading {
            for k in 0..3 {
                p[k].view = views[k];
                p[k].normal = self.unit_normal(idx[k]);
            }
        }
        Some(())
    }

    /// [`MeshPass::run_range`]'s triangle `k` (mesh vertices `idx`) that
    /// needs clipping: its pieces visited and counted into `stats`. A
    /// vertex of the triangle that is a vertex of a piece keeps its corner's
    /// snapped position where it has one (`snapped`: whether it does, and
    /// the positions), as its unclipped neighbours draw it. Never
    /// inlined: the clipped polygon (up to nine whole vertices, 80 bytes
    /// each, and their copies) stays out of the hot loop's stack frame,
    /// which the band paths keep while they draw.
    #[inline(never)]
    fn run_clipped(
        &self,
        corners: &mut impl Corners<L, STEPS, TABLE>,
        k: usize,
        idx: [usize; 3],
        (unclipped, pos): ([bool; 3], [Position; 3]),
        stats: &mut DrawStats,
        visit: &mut impl FnMut(&Primitive) -> Result<bool, DrawError>,
    ) -> Result<(), DrawError> {
        let out_of_range = DrawError::OutOfRange { triangle: k };
        let mut v = corners.vertices(self, idx).ok_or(out_of_range)?;
        let flat = self.light_triangle(&mut v, idx).ok_or(out_of_range)?;
        let original = v.map(|v| v.clip);
        let poly = clip_polygon_to(v, &self.planes());
        let snap = |c: &ClipVertex| {
            // A piece's vertex with the clip coordinates of a vertex of the
            // triangle is that vertex (the clipper copies the ones it keeps).
            match (0..3).find(|&n| unclipped[n] && original[n] == c.clip) {
                Some(n) => Some(pos[n]),
                None => snap_in_band(&c.clip, self.width, self.height, self.subpixel_bits),
            }
        };
        for j in 1..poly.len().saturating_sub(1) {
            let vertices = [poly[0], poly[j], poly[j + 1]];
            let snapped = vertices.each_ref().map(snap);
            let [Some(p0), Some(p1), Some(p2)] = snapped else {
                // w <= 0 cannot survive near-plane clipping; a piece
                // that somehow does is dropped rather than drawn wrapped.
                stats.culled += 1;
                continue;
            };
            let prim = Primitive {
                triangle: k,
                positions: [p0, p1, p2],
                shading: self.vertex_shading(&vertices, flat),
                clipped: true,
            };
            if visit(&prim)? {
                stats.drawn += 1;
            } else {
                stats.culled += 1;
            }
        }
        Ok(())
    }

    /// Rasterizes one primitive of this pass with the mesh's method and
    /// culling rule; `Ok(false)` when it is culled or of zero area.
    ///
    /// # Errors
    ///
    /// The rasterizer's, for a target of another size than the pass's.
    pub fn draw<T, M, const S: u32>(
        &self,
        raster: &Rasterizer<M, S>,
        target: &mut T,
        prim: &Primitive,
    ) -> Result<bool, DrawError>
    where
        T: RowWindow + ?Sized,
        M: Interpolation,
    {
        Ok(shade_primitive(
            raster,
            target,
            prim,
            self.draw,
            &self.shader,
            self.kernel,
            &self.options,
        )?)
    }
}

/// Where [`MeshPass::run`] gets a triangle's vertices from.
trait Corners<const L: usize, const STEPS: u32, const TABLE: usize> {
    /// The outcodes and snapped corners of mesh vertices `idx`, meaningful
    /// when no outcode has a clipping bit.
    fn screen(
        &mut self,
        pass: &MeshPass<'_, L, STEPS, TABLE>,
        idx: [usize; 3],
    ) -> Option<([u16; 3], GridCorners)>;
    /// The Gouraud intensities of the same vertices, into `rgb` (where
    /// the caller's primitive holds them: an 18-byte, 2-aligned value
    /// returned is a call of `memcpy` on the M0); called after
    /// [`Corners::screen`] with the same `idx`.
    fn intensities(
        &mut self,
        pass: &MeshPass<'_, L, STEPS, TABLE>,
        idx: [usize; 3],
        rgb: &mut Channels,
    ) -> Option<()>;
    /// The same vertices projected, unlit (for clipping); called after
    /// [`Corners::screen`] with the same `idx`. Projected again from the
    /// mesh (the same functions as the first time, so the same bits).
    fn vertices(
        &mut self,
        pass: &MeshPass<'_, L, STEPS, TABLE>,
        idx: [usize; 3],
    ) -> Option<[ClipVertex; 3]> {
        all3(idx.map(|i| pass.project(i)))
    }
    /// The view-space positions of [`Corners::vertices`], for a triangle
    /// that needs no clipping (Phong, their only reader, reads nothing
    /// else of them).
    fn unclipped(
        &mut self,
        pass: &MeshPass<'_, L, STEPS, TABLE>,
        idx: [usize; 3],
    ) -> Option<[[i64; 3]; 3]> {
        Some(self.vertices(pass, idx)?.map(|v| v.view))
    }
}

/// Every triangle's vertices computed afresh (no storage): the view-space
/// positions of the last triangle's vertices, which Phong reads (Gouraud
/// and flat lighting take their points from the mesh positions, by
/// [`Transforms::light_point`]). A triangle to clip projects its vertices again
/// (the same functions, so the same bits): clipping is rare, and a triangle
/// of three whole clip-space vertices is 240 bytes to copy.
struct Uncached(Option<[[i64; 3]; 3]>);

impl<const L: usize, const STEPS: u32, const TABLE: usize> Corners<L, STEPS, TABLE> for Uncached {
    fn screen(
        &mut self,
        pass: &MeshPass<'_, L, STEPS, TABLE>,
        idx: [usize; 3],
    ) -> Option<([u16; 3], GridCorners)> {
        self.0 = None;
        let mut views = [[0; 3]; 3];
        let mut out = [0; 3];
        let mut corners = GridCorners {
            grid: [[0; 2]; 3],
            z: [0; 3],
        };
        for k in 0..3 {
            let v = pass.project(idx[k])?;
            let c = pass.corner(idx[k], &v)?;
            (views[k], out[k]) = (v.view, c.out());
            (corners.grid[k], corners.z[k]) = (c.grid(), c.z());
        }
        self.0 = Some(views);
        Some((out, corners))
    }

    fn intensities(
        &mut self,
        pass: &MeshPass<'_, L, STEPS, TABLE>,
        idx: [usize; 3],
        rgb: &mut Channels,
    ) -> Option<()> {
        for (k, &i) in idx.iter().enumerate() {
            rgb.set(k, Biased::of(pass.intensity(i)?));
        }
        Some(())
    }

    fn unclipped(
        &mut self,
        _pass: &MeshPass<'_, L, STEPS, TABLE>,
        _idx: [usize; 3],
    ) -> Option<[[i64; 3]; 3]> {
        self.0
    }
}

/// Vertices kept in caller storage: vertex `i` in slot `i & mask` (`mask`
/// all ones when there is a slot a vertex, else `2^k - 1` for a cache of
/// at least `2^k` slots), which holds it until another vertex takes it.
struct Cached<'c> {
    slots: &'c mut [VertexSlot],
    mask: usize,
}

impl Cached<'_> {
    /// The slot of mesh vertex `i`.
    fn slot(&mut self, i: usize) -> Option<&mut VertexSlot> {
        self.slots.get_mut(i & self.mask)
    }
}

impl<const L: usize, const STEPS: u32, const TABLE: usize> Corners<L, STEPS, TABLE> for Cached<'_> {
    /// Inlined into the triangle loop, which then reads the corners where
    /// the slots hold them instead of through a returned copy: every
    /// triangle's cost, culled or drawn (the reference frame's Gouraud
    /// 35 K instructions cheaper on the M0, 32 K on the M4F, 40 K on
    /// x86-64). [`Corners::intensities`] stays out of line: inlined, its
    /// lighting's state deepened the micro:bit's stack by 88 bytes.
    #[inline(always)]
    fn screen(
        &mut self,
        pass: &MeshPass<'_, L, STEPS, TABLE>,
        idx: [usize; 3],
    ) -> Option<([u16; 3], GridCorners)> {
        let mut out = [0; 3];
        let mut corners = GridCorners {
            grid: [[0; 2]; 3],
            z: [0; 3],
        };
        // A loop, not a closure a corner: each is read where it lies, not
        // copied out.
        for k in 0..3 {
            let i = idx[k];
            let slot = self.slot(i)?;
            if !slot.holds(i) {
                pass.fill(slot, i)?;
            }
            out[k] = slot.corner.out();
            (corners.grid[k], corners.z[k]) = (slot.corner.grid(), slot.corner.z());
        }
        Some((out, corners))
    }

    fn intensities(
        &mut self,
        pass: &MeshPass<'_, L, STEPS, TABLE>,
        idx: [usize; 3],
        rgb: &mut Channels,
    ) -> Option<()> {
        for (k, &i) in idx.iter().enumerate() {
            let slot = self.slot(i)?;
            let held = slot.holds(i);
            let c = match slot.corner.rgb() {
                Some(c) if held => c,
                _ => {
                    // Clipped and biased once, for every triangle around
                    // the vertex.
                    let c = Biased::of(pass.intensity(i)?);
                    // Kept unless another vertex of the triangle took the
                    // slot.
                    if held {
                        slot.corner.set_rgb(c);
                    }
                    c
                }
            };
            rgb.set(k, c);
        }
        Some(())
    }

    fn unclipped(
        &mut self,
        pass: &MeshPass<'_, L, STEPS, TABLE>,
        idx: [usize; 3],
    ) -> Option<[[i64; 3]; 3]> {
        // The view-space positions alone, by the projection's transform.
        all3(idx.map(|i| pass.tf.view(*pass.draw.mesh.positions().get(i)?)))
    }
}

/// All three, or `None` if one is missing.
fn all3<T: Copy>(v: [Option<T>; 3]) -> Option<[T; 3]> {
    match v {
        [Some(a), Some(b), Some(c)] => Some([a, b, c]),
        _ => None,
    }
}

/// Draws one mesh into `target`, with the depth test.
///
/// The mesh goes through the vertex stage (model-view transform, normals
/// by the inverse transpose, Gouraud intensities), trivial rejection,
/// clipping against the near plane and the guard band, the perspective
/// divide and snapping; each resulting primitive is culled on its snapped
/// screen triangle and rasterized with the shading method. Nothing is
/// drawn for a zero-sized target.
///
/// # Errors
///
/// [`DrawError`]: checked before any triangle is drawn, except
/// [`DrawError::OutOfRange`].
pub fn draw_mesh<T, M, const S: u32, const L: usize>(
    raster: &Rasterizer<M, S>,
    target: &mut T,
    camera: &Camera,
    lights: &Lights<L>,
    draw: &MeshDraw<'_>,
) -> Result<DrawStats, DrawError>
where
    T: Target + ?Sized,
    M: Interpolation,
{
    let pass = MeshPass::new(
        raster,
        camera,
        lights,
        draw,
        target.width(),
        target.height(),
    )?;
    pass.for_each(|prim| pass.draw(raster, target, prim))
}

/// [`draw_mesh`] with a vertex cache of one [`VertexSlot`] a mesh vertex,
/// so that each vertex is transformed and lit once however many triangles
/// share it (a closed mesh shares each about six times).
///
/// # Errors
///
/// As [`draw_mesh`], and [`DrawError::CacheTooSmall`].
pub fn draw_mesh_cached<T, M, const S: u32, const L: usize>(
    raster: &Rasterizer<M, S>,
    target: &mut T,
    camera: &Camera,
    lights: &Lights<L>,
    draw: &MeshDraw<'_>,
    cache: &mut [VertexSlot],
) -> Result<DrawStats, DrawError>
where
    T: Target + ?Sized,
    M: Interpolation,
{
    let pass = MeshPass::new(
        raster,
        camera,
        lights,
        draw,
        target.width(),
        target.height(),
    )?;
    pass.for_each_cached(cache, |prim| pass.draw(raster, target, prim))
}

#[cfg(test)]
mod tests {
    use super::centroid;

    /// The centroid is the i128 formula's, over signs, magnitudes and the
    /// ends of the range.
    #[test]
    fn centroids_are_exact() {
        let ends = [
            i32::MIN,
            i32::MIN + 1,
            i32::MIN + 2,
            -(1 << 30),
            -7,
            -6,
            -5,
            -3,
            -2,
            -1,
            0,
            1,
            2,
            3,
            5,
            6,
            7,
            1 << 30,
            i32::MAX - 2,
            i32::MAX - 1,
            i32::MAX,
        ];
        let mut rng = crate::test_rng::Rng(0x2545_f491_4f6c_dd1d);
        let mut values: heapless::Vec<i32, 64> = ends.iter().copied().collect();
        while !values.is_full() {
            let x = rng.next();
            let _ = values.push((x as i32) >> (x % 31));
        }
        for &a in &values {
            for &b in &values {
                for &c in &values {
                    let s = i128::from(a) + i128::from(b) + i128::from(c);
                    let want = (2 * s + 3).div_euclid(6) as i32;
                    assert_eq!(centroid([a, b, c]), want, "{a} {b} {c}");
                }
            }
        }
    }
}
