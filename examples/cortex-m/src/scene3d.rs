//! The firmware's 3D scene, and its hashes.
//!
//! Like [`crate::scene`], this file uses nothing but `core`, `fixel` and the
//! [`Fnv1a`] of `scene.rs`, so the same source runs on the microcontroller
//! (`main.rs` declares it as a module) and on the host
//! (`host-tests/tests/firmware_checksum.rs` includes it with `#[path]`).
//!
//! The scene: a UV sphere of radius 1 ([`STACKS`] x [`SLICES`], 86 vertices,
//! 168 triangles, built at run time by `fixel::surface::uv_sphere`) seen
//! through a 45-degree perspective camera from `(1, 1.5, 3.5)`, lit by one
//! white directional light and a dim ambient light, in an orange material
//! with a white highlight of specular exponent 32. It is drawn in
//! [`Method::Flat`], [`Method::Gouraud`] and [`Method::Phong`] into a
//! [`WIDTH`] x [`HEIGHT`] frame, one [`Band`] of [`BAND_ROWS`] rows at a time
//! (64 x 8 x 6 = 3,072 bytes instead of the full frame's 18,432, which a
//! micro:bit's 16 KiB of RAM cannot hold), its triangles binned by rows and
//! each primitive set up once a frame ([`Binning`]).
//! Each band is hashed in raster order as it is finished, so the hash of a
//! method is the FNV-1a of the full frame (R, G, B, A, Z little-endian per
//! pixel, row after row), which the host test checks against a full-frame
//! render.
//!
//! RAM: the mesh is 86 x 12 (positions) + 86 x 12 (normals) + 168 x 6
//! (indices) = 3,072 bytes, the band 3,072 bytes, both on the stack of
//! [`Hashes3d::compute`], and [`banded_hash`]'s first rows (336 bytes) and
//! active list ([`SPHERE_ACTIVE_SLOTS`] slots of about 200 bytes) and vertex
//! cache ([`SPHERE_CACHE_SLOTS`] of 16 bytes, fewer than the mesh's
//! vertices: one evicted is projected and lit again when a later triangle
//! needs it).
//!
//! Every constant is written as raw fixed-point bits: no floating point, in
//! the firmware or at compile time.

use fixel::camera::{look_at, Projection};
use fixel::fixed::types::{I16F16, I2F30, I32F32};
use fixel::geom::Affine;
use fixel::light::{Light, Lights, Material, Viewer};
use fixel::mesh::Mesh;
use fixel::pipeline::{
    ActiveList, ActiveSlot, Camera, DrawError, DrawOptions, MeshDraw, MeshPass, Method, VertexSlot,
};
use fixel::surface::{uv_sphere, uv_sphere_counts, Counts, MeshBuf};
use fixel::target::band::Band;
use fixel::{Cull, Exact, Fast, Interpolation, Rasterizer, Rgba, RgbaZ};

use crate::scene::Fnv1a;

/// Width of the 3D scene's frame in pixels.
pub const WIDTH: u16 = 64;
/// Height of the 3D scene's frame in pixels.
pub const HEIGHT: u16 = 48;
/// Rows of one band: 64 x 8 x 6 = 3,072 bytes.
pub const BAND_ROWS: u16 = 8;
/// Pixels of one band's storage.
pub const BAND_PIXELS: usize = WIDTH as usize * BAND_ROWS as usize;

/// The sphere's stacks (bands of latitude).
pub const STACKS: u16 = 8;
/// The sphere's slices (sectors of longitude).
pub const SLICES: u16 = 12;
/// The sphere's vertex and triangle counts: 86 and 168.
pub const COUNTS: Counts = uv_sphere_counts(STACKS, SLICES);

/// Background of each cleared band.
pub const BACKGROUND: Rgba = Rgba::new(8, 8, 24, 255);

/// FNV-1a of the frame drawn with [`Method::Flat`].
pub const EXPECTED_FLAT: u32 = 0xf997_16f7;
/// FNV-1a of the frame drawn with [`Method::Gouraud`].
pub const EXPECTED_GOURAUD: u32 = 0x139e_dc46;
/// FNV-1a of the frame drawn with [`Method::Phong`].
pub const EXPECTED_PHONG: u32 = 0x543f_3724;

/// The three methods, in the order they are drawn and hashed.
pub const METHODS: [Method; 3] = [Method::Flat, Method::Gouraud, Method::Phong];

/// `I16F16` from raw bits (resolution 2^-16).
const fn q16(bits: i32) -> I16F16 {
    I16F16::from_bits(bits)
}

/// `I32F32` of `num / 16` exactly (whole sixteenths; `|num| < 2^27`).
const fn sixteenths(num: i64) -> I32F32 {
    I32F32::from_bits(num << 28)
}

/// The sphere's storage: positions, unit normals and triangles.
pub struct Sphere {
    /// Vertex positions, `I16F16`, within radius 1.
    pub positions: [[I16F16; 3]; COUNTS.vertices],
    /// Unit vertex normals, `I2F30`.
    pub normals: [[I2F30; 3]; COUNTS.vertices],
    /// Triangles as index triples.
    pub indices: [[u16; 3]; COUNTS.triangles],
}

impl Sphere {
    /// The UV sphere of radius 1 with [`STACKS`] x [`SLICES`].
    ///
    /// # Errors
    ///
    /// None for these parameters; `uv_sphere`'s error otherwise.
    pub fn new() -> Result<Self, fixel::surface::SurfaceError> {
        let mut s = Self {
            positions: [[I16F16::ZERO; 3]; COUNTS.vertices],
            normals: [[I2F30::ZERO; 3]; COUNTS.vertices],
            indices: [[0; 3]; COUNTS.triangles],
        };
        let out = MeshBuf {
            positions: &mut s.positions,
            normals: &mut s.normals,
            indices: &mut s.indices,
        };
        uv_sphere(I16F16::ONE, STACKS, SLICES, out)?;
        Ok(s)
    }

    /// The sphere as a mesh with its normals.
    ///
    /// # Errors
    ///
    /// None for a sphere from [`Sphere::new`].
    pub fn mesh(&self) -> Result<Mesh<'_>, fixel::mesh::MeshError> {
        Mesh::new(&self.positions, Some(&self.normals), &self.indices)
    }
}

/// Why a 3D scene could not be drawn (never, for the firmware's constants).
#[derive(Clone, Copy, Debug)]
pub enum SceneError {
    /// The sphere.
    Surface(fixel::surface::SurfaceError),
    /// The mesh.
    Mesh(fixel::mesh::MeshError),
    /// The camera.
    Camera(fixel::camera::CameraError),
    /// The lights.
    Light(fixel::light::LightError),
    /// The band.
    Band(fixel::target::band::BandError),
    /// The pipeline.
    Draw(DrawError),
    /// The caller's frame storage has too few pixels.
    Storage,
}

impl core::fmt::Display for SceneError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Surface(e) => write!(f, "sphere: {e:?}"),
            Self::Mesh(e) => write!(f, "mesh: {e:?}"),
            Self::Camera(e) => write!(f, "camera: {e:?}"),
            Self::Light(e) => write!(f, "lights: {e:?}"),
            Self::Band(e) => write!(f, "band: {e:?}"),
            Self::Draw(e) => write!(f, "pipeline: {e:?}"),
            Self::Storage => write!(f, "frame storage too small"),
        }
    }
}

/// The camera: eye `(1, 1.5, 3.5)` looking at the origin, y up;
/// `gluPerspective(45 degrees, 4 / 3, 1, 10)`.
///
/// # Errors
///
/// None for these constants.
pub fn camera() -> Result<Camera, SceneError> {
    let eye = [sixteenths(16), sixteenths(24), sixteenths(56)];
    let view = look_at(
        eye,
        [I32F32::ZERO; 3],
        [I32F32::ZERO, I32F32::ONE, I32F32::ZERO],
    )
    .map_err(SceneError::Camera)?;
    Ok(Camera {
        view,
        projection: Projection::Perspective {
            // cot(22.5 degrees) = 1 + sqrt(2) = 2.414213562...: round(x 2^32).
            focal: I32F32::from_bits(10_368_968_296),
            near: I32F32::ONE,
            far: sixteenths(160),
        },
    })
}

/// One white directional light travelling along `(-1, -1.5, -1)` (from the
/// upper left, in front), ambient 0.25 gray, infinite viewer.
///
/// # Errors
///
/// None for these constants.
pub fn lights(camera: &Camera) -> Result<Lights<1>, SceneError> {
    let light = Light::Directional {
        direction: [sixteenths(-16), sixteenths(-24), sixteenths(-16)],
        color: [I16F16::ONE; 3],
    };
    Lights::new([q16(0x4000); 3], &[light], Viewer::Infinite, &camera.view)
        .map_err(SceneError::Light)
}

/// Orange, `ka = 0.25`, `kd = 0.75`, `ks = 0.5`, white highlight, `n = 32`.
pub const MATERIAL: Material = Material {
    ka: q16(0x4000),
    kd: q16(0xc000),
    ks: q16(0x8000),
    n: 32,
    ambient_color: [q16(0x1_0000), q16(0x8000), q16(0x2000)],
    diffuse_color: [q16(0x1_0000), q16(0x8000), q16(0x2000)],
    specular_color: [I16F16::ONE; 3],
    alpha: 255,
};

/// The draw of `mesh` with `method`: no model transform, back faces culled.
pub fn mesh_draw(mesh: Mesh<'_>, method: Method) -> MeshDraw<'_> {
    sphere_draw(mesh, MATERIAL, method)
}

/// A sphere's draw in `material` with `method`, as every firmware scene
/// draws one: no model transform, back faces culled.
pub fn sphere_draw(mesh: Mesh<'_>, material: Material, method: Method) -> MeshDraw<'_> {
    MeshDraw {
        mesh,
        model: Affine::IDENTITY,
        material,
        method,
        cull: Cull::Back,
    }
}

/// The rasterizer: exact interpolation, 1/16 pixel subpixel grid.
pub const RASTER: Rasterizer<Exact, 4> = Rasterizer::<Exact, 4>::new();

/// The rasterizer of the fast mode, on the same grid: what `fixel-render
/// --mode fast` (its default) draws with.
pub const RASTER_FAST: Rasterizer<Fast, 4> = Rasterizer::<Fast, 4>::new();

/// Slots of the active lists of the reference scene ([`Binning`]): the
/// most primitives of it any row crosses at 320 x 240 is 30
/// (`examples/tests/firmware_reference.rs` checks that a list of this size
/// never fills), so every one is set up once a frame.
pub const ACTIVE_SLOTS: usize = 32;

/// Slots of this scene's active lists: 4, what the micro:bit's stack holds
/// beside the mesh and the band. The most primitives held at once in its
/// 8-row bands is 9 (`host-tests/tests/firmware_checksum.rs` measures it);
/// the others are set up again in each band they cross.
pub const SPHERE_ACTIVE_SLOTS: usize = 4;

/// Slots of this scene's vertex cache: 32 of its 86 vertices, two rings
/// and a half of the sphere's, 512 bytes.
pub const SPHERE_CACHE_SLOTS: usize = 32;

/// How a frame drawn in bands finds each band's triangles: each triangle's
/// first row found first (one `u16` a triangle), each primitive set up once
/// a frame, in the band where its triangle's first row lies, and
/// resumed in the bands below from an active list in `slots`
/// (`MeshPass::draw_band_active`; a primitive the list has no room for is
/// set up again in the next band, so any number of slots draws the same
/// frame), the vertices kept in `cache` between the first rows and the
/// bands (any number of slots from one: the same frame, each vertex the
/// cache does not keep computed again). Always a cache: the core's
/// uncached copies of the banded paths would not fit in the LM3S6965's
/// flash beside the cached ones.
///
/// The core's other banded paths (`MeshPass::draw_band`, which projects the
/// whole mesh for every band, and `MeshPass::draw_band_binned`, which sets a
/// triangle up again in every band it crosses) are left out of the
/// firmware: the micro:bit's 256 KiB of flash do not hold them beside this
/// one. The host tests draw every path.
#[derive(Debug)]
pub struct Binning<'b, M: Interpolation> {
    /// One a triangle of the mesh (`MeshPass::first_rows`), a byte each:
    /// every frame here has fewer than 255 rows.
    pub firsts: &'b mut [u8],
    /// The active list's storage.
    pub slots: &'b mut [ActiveSlot<M>],
    /// The vertex cache's storage, at least one slot.
    pub cache: &'b mut [VertexSlot],
}

/// What a frame drawn in bands shows: one mesh draw seen by a camera under
/// lights, on a background, and the frame's size.
#[derive(Debug)]
pub struct BandedScene<'a, const L: usize> {
    /// The camera.
    pub camera: Camera,
    /// The lights, in the camera's view space.
    pub lights: Lights<L>,
    /// The mesh, its material and method.
    pub draw: MeshDraw<'a>,
    /// The pixel operations the mesh is drawn with.
    pub options: DrawOptions,
    /// The color every band is cleared to.
    pub background: Rgba,
    /// The frame's width and height in pixels.
    pub size: (u16, u16),
}

impl<const L: usize> BandedScene<'_, L> {
    /// Draws the frame one band of `rows` rows at a time in `storage` (at
    /// least `width x rows` pixels), calling `each` with every band once it
    /// is drawn, top to bottom. One pass for all bands.
    ///
    /// `binning` says how each band finds its triangles; either way a band
    /// lights only its own triangles, and the frame is the same.
    ///
    /// # Errors
    ///
    /// Any error of the band or the pipeline.
    pub fn draw_bands(
        &self,
        rows: u16,
        storage: &mut [RgbaZ],
        binning: Binning<'_, Exact>,
        each: impl FnMut(&mut Band<'_>),
    ) -> Result<(), SceneError> {
        self.draw_bands_with(&RASTER, rows, storage, binning, each)
    }

    /// [`BandedScene::draw_bands`] with the rasterizer `raster` ([`RASTER`]
    /// or [`RASTER_FAST`]).
    ///
    /// # Errors
    ///
    /// Any error of the band or the pipeline.
    pub fn draw_bands_with<M: Interpolation>(
        &self,
        raster: &Rasterizer<M, 4>,
        rows: u16,
        storage: &mut [RgbaZ],
        binning: Binning<'_, M>,
        mut each: impl FnMut(&mut Band<'_>),
    ) -> Result<(), SceneError> {
        let (width, height) = self.size;
        let mut made = MeshPass::new(
            raster,
            &self.camera,
            &self.lights,
            &self.draw,
            width,
            height,
        );
        // Borrowed where it was made: moving it out of the `Result` would
        // put a second copy of its 600-odd bytes on the stack.
        let pass = match &mut made {
            Ok(pass) => {
                pass.set_options(self.options);
                &*pass
            }
            Err(e) => return Err(SceneError::Draw(*e)),
        };
        let Binning {
            firsts,
            slots,
            cache,
        } = binning;
        pass.clear_cache(cache).map_err(SceneError::Draw)?;
        pass.first_rows(firsts, Some(&mut *cache))
            .map_err(SceneError::Draw)?;
        let mut active = ActiveList::new(slots);
        for y0 in (0..height).step_by(usize::from(rows.max(1))) {
            let mut band = Band::new(storage, width, height, y0, rows).map_err(SceneError::Band)?;
            band.clear(self.background);
            pass.draw_band_active(raster, &mut band, firsts, &mut active, Some(&mut *cache))
                .map_err(SceneError::Draw)?;
            each(&mut band);
        }
        Ok(())
    }

    /// The FNV-1a of the frame drawn in bands of `rows` rows
    /// ([`BandedScene::draw_bands`]): R, G, B, A, Z of every pixel in
    /// raster order, each band hashed as soon as it is drawn.
    ///
    /// # Errors
    ///
    /// As [`BandedScene::draw_bands`].
    pub fn hash_bands(
        &self,
        rows: u16,
        storage: &mut [RgbaZ],
        binning: Binning<'_, Exact>,
    ) -> Result<u32, SceneError> {
        self.hash_bands_with(&RASTER, rows, storage, binning)
    }

    /// [`BandedScene::hash_bands`] with the rasterizer `raster`.
    ///
    /// # Errors
    ///
    /// As [`BandedScene::draw_bands`].
    pub fn hash_bands_with<M: Interpolation>(
        &self,
        raster: &Rasterizer<M, 4>,
        rows: u16,
        storage: &mut [RgbaZ],
        binning: Binning<'_, M>,
    ) -> Result<u32, SceneError> {
        let mut hash = Fnv1a::new();
        self.draw_bands_with(raster, rows, storage, binning, |band| {
            for y in band.rows() {
                hash.pixels(band.row(y).unwrap_or(&[]));
            }
        })?;
        Ok(hash.value())
    }
}

/// This scene drawn with `method`.
///
/// # Errors
///
/// Any error of the camera or lights (none for this scene).
// Never inlined: its camera and lights are built in the caller's scene
// directly, not in temporaries of the caller's stack frame that stay there
// while the frame is drawn.
#[inline(never)]
pub fn banded_scene(mesh: Mesh<'_>, method: Method) -> Result<BandedScene<'_, 1>, SceneError> {
    let camera = camera()?;
    Ok(BandedScene {
        lights: lights(&camera)?,
        camera,
        draw: mesh_draw(mesh, method),
        options: DrawOptions::DEFAULT,
        background: BACKGROUND,
        size: (WIDTH, HEIGHT),
    })
}

/// The hash of the frame drawn with `method` in bands of [`BAND_ROWS`] in
/// `storage`, binned, with an active list of [`SPHERE_ACTIVE_SLOTS`].
///
/// # Errors
///
/// Any error of the camera, lights, band or pipeline (none for this scene).
pub fn banded_hash(
    mesh: Mesh<'_>,
    method: Method,
    storage: &mut [RgbaZ],
) -> Result<u32, SceneError> {
    let mut firsts = [0u8; COUNTS.triangles];
    let mut slots = [ActiveSlot::EMPTY; SPHERE_ACTIVE_SLOTS];
    let mut cache = [VertexSlot::EMPTY; SPHERE_CACHE_SLOTS];
    let binning = Binning {
        firsts: &mut firsts,
        slots: &mut slots,
        cache: &mut cache,
    };
    // Borrowed where it was made, not moved out of the `Result` (a second
    // copy on the stack while the frame is drawn).
    match &banded_scene(mesh, method) {
        Ok(scene) => scene.hash_bands(BAND_ROWS, storage, binning),
        Err(e) => Err(*e),
    }
}

/// The 3D scene's hashes, one per method.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Hashes3d {
    /// [`Method::Flat`].
    pub flat: u32,
    /// [`Method::Gouraud`].
    pub gouraud: u32,
    /// [`Method::Phong`].
    pub phong: u32,
}

impl Hashes3d {
    /// Builds the sphere and draws it in the three methods, in bands.
    ///
    /// # Errors
    ///
    /// Any error of [`Sphere::new`], [`Sphere::mesh`] or [`banded_hash`]
    /// (none for this scene).
    pub fn compute() -> Result<Self, SceneError> {
        let sphere = Sphere::new().map_err(SceneError::Surface)?;
        let mesh = sphere.mesh().map_err(SceneError::Mesh)?;
        let mut storage = [RgbaZ::default(); BAND_PIXELS];
        let [flat, gouraud, phong] = [
            banded_hash(mesh, METHODS[0], &mut storage)?,
            banded_hash(mesh, METHODS[1], &mut storage)?,
            banded_hash(mesh, METHODS[2], &mut storage)?,
        ];
        Ok(Self {
            flat,
            gouraud,
            phong,
        })
    }

    /// The hashes as an array, flat, Gouraud, Phong.
    pub const fn to_array(self) -> [u32; 3] {
        [self.flat, self.gouraud, self.phong]
    }

    /// Whether these are the values pinned in this file.
    pub fn as_expected(&self) -> bool {
        self.to_array() == [EXPECTED_FLAT, EXPECTED_GOURAUD, EXPECTED_PHONG]
    }
}

/// The one number the firmware prints as `checksum=`: FNV-1a over the 2D
/// scene's exact and fast hashes and the 3D scene's flat, Gouraud and Phong
/// hashes, each as 4 bytes little-endian, in that order.
pub fn combined(exact: u32, fast: u32, hashes: &Hashes3d) -> u32 {
    let mut h = Fnv1a::new();
    for v in [exact, fast].into_iter().chain(hashes.to_array()) {
        for b in v.to_le_bytes() {
            h.byte(b);
        }
    }
    h.value()
}
