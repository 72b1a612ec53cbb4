//! Rendering a checked scene with the core, into memory: screen-space
//! [`Scene`]s with the rasterizer ([`render`]), 3D [`World`]s with the 3D
//! pipeline ([`render_world`]), either through [`render_any`].

use std::fmt;
use std::str::FromStr;

use fixel::{Exact, Fast, FrameBuf, Interpolation, RasterError, Rasterizer, RgbaZ, Target};

mod world;

pub use world::draw_options;

use crate::scene::{AnyScene, Scene, SceneError, World};

/// Subpixel bits of the grid vertices snap to: 1/16 pixel, the minimum of the
/// contract, which gives the widest guard band.
pub const SUBPIXEL_BITS: u32 = 4;

/// Half the side of the guard band in pixels at [`SUBPIXEL_BITS`]: 1024.
pub const GUARD_BAND: i32 = Rasterizer::<Exact, SUBPIXEL_BITS>::GUARD_BAND;

/// The largest width or height the rasterizer accepts: a target whose half
/// side, rounded up, exceeds the guard band is refused. 2048 pixels.
// GUARD_BAND is 2^(14 - S) <= 2^10, so twice it fits u16.
pub const MAX_SIDE: u16 = 2 * GUARD_BAND as u16;

/// How attributes are interpolated: the core's two modes.
///
/// The default is `Fast`: the report of run time against error
/// (`cargo run --release -p fixel-host-tests --bin report`, ARCHITECTURE.md)
/// measures it 5 to 20% faster than `Exact` for flat and Gouraud shading
/// at the same largest error against the f64 oracle. `Exact` is the
/// reference the firmware's hashes and the oracle's rounding are compared
/// with.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Mode {
    /// Correctly rounded interpolants ([`fixel::Exact`]).
    Exact,
    /// Fixed-point stepping, within 1 of the exact value ([`fixel::Fast`]).
    #[default]
    Fast,
}

impl Mode {
    /// The name used on the command line: `exact` or `fast`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Exact => "exact",
            Self::Fast => "fast",
        }
    }
}

impl FromStr for Mode {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "exact" => Ok(Self::Exact),
            "fast" => Ok(Self::Fast),
            _ => Err(format!("unknown mode `{s}`, expected `exact` or `fast`")),
        }
    }
}

impl fmt::Display for Mode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A rendered frame of runtime size, owning its pixels row after row.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Rendered {
    width: u16,
    height: u16,
    pixels: Vec<RgbaZ>,
}

impl Rendered {
    /// A frame of `width x height` pixels given row after row, or `None`
    /// when their number is not `width * height`.
    pub fn from_pixels(width: u16, height: u16, pixels: Vec<RgbaZ>) -> Option<Self> {
        (pixels.len() == usize::from(width) * usize::from(height)).then_some(Self {
            width,
            height,
            pixels,
        })
    }

    /// All pixels, row after row.
    pub fn pixels(&self) -> &[RgbaZ] {
        &self.pixels
    }
}

impl Target for Rendered {
    fn width(&self) -> u16 {
        self.width
    }

    fn height(&self) -> u16 {
        self.height
    }

    fn row(&self, y: u16) -> &[RgbaZ] {
        let w = usize::from(self.width);
        &self.pixels[usize::from(y) * w..][..w]
    }

    fn row_mut(&mut self, y: u16) -> &mut [RgbaZ] {
        let w = usize::from(self.width);
        &mut self.pixels[usize::from(y) * w..][..w]
    }
}

/// Renders a checked scene of either kind.
pub fn render_any(scene: &AnyScene, mode: Mode) -> Result<Rendered, SceneError> {
    match scene {
        AnyScene::Screen(scene) => render(scene, mode),
        AnyScene::World(world) => render_world(world, mode),
    }
}

/// Draws every mesh of `world`, in order, into a frame cleared to its
/// background.
///
/// A world from [`World::from_json`] renders unless a transformed
/// coordinate leaves the core's `I32F32` range; the error then names the
/// mesh (`meshes[2]`).
///
/// ```
/// use fixel::{Target, Z_FAR};
/// use fixel_examples::{render::{render_world, Mode}, scene::World};
///
/// let world = World::from_json(r#"{ "width": 32, "height": 24,
///     "camera": { "eye": [0, 0, 4], "target": [0, 0, 0],
///                 "perspective": { "fov_y_deg": 45, "near": 1, "far": 10 } },
///     "ambient": [1, 1, 1],
///     "materials": { "grey": { "ka": 0.5, "kd": 0, "ks": 0, "n": 1 } },
///     "meshes": [ { "sphere": { "center": [0, 0, 0], "radius": 1, "stacks": 8, "slices": 12 },
///                   "material": "grey" } ] }"#)?;
/// let frame = render_world(&world, Mode::Exact)?;
/// // Ambient only: 0.5 * 255 = 127.5, rounded up.
/// assert_eq!(frame.pixel(16, 12).unwrap().color.to_array(), [128, 128, 128, 255]);
/// assert_eq!(frame.pixel(0, 0).unwrap().z, Z_FAR);
/// # Ok::<(), fixel_examples::scene::SceneError>(())
/// ```
pub fn render_world(world: &World, mode: Mode) -> Result<Rendered, SceneError> {
    render_world_with(world, mode, |i| draw_options(world, i))
}

/// [`render_world`] with mesh `i` drawn with `options(i)` instead of the
/// options [`draw_options`] picks from the scene (for comparing them with
/// the general path, [`fixel::pipeline::DrawOptions::DEFAULT`] without
/// skips).
///
/// # Errors
///
/// As [`render_world`].
pub fn render_world_with(
    world: &World,
    mode: Mode,
    options: impl Fn(usize) -> fixel::pipeline::DrawOptions,
) -> Result<Rendered, SceneError> {
    match mode {
        Mode::Exact => world::render_world_with::<Exact>(world, options),
        Mode::Fast => world::render_world_with::<Fast>(world, options),
    }
}

/// Draws every triangle of `scene`, in order, into a frame cleared to its
/// background.
///
/// A scene from [`Scene::from_json`] always renders; one built by hand may
/// not, and the error then names the target side or the triangle the
/// rasterizer refused, as the parser would have.
///
/// ```
/// use fixel::{Target, Z_FAR};
/// use fixel_examples::{render::{render, Mode}, scene::Scene};
///
/// let scene = Scene::from_json(r#"{ "width": 3, "height": 2, "background": [9, 8, 7, 6], "triangles": [] }"#)?;
/// let frame = render(&scene, Mode::Exact)?;
/// assert_eq!(frame.pixel(2, 1).unwrap().color.to_array(), [9, 8, 7, 6]);
/// assert_eq!(frame.pixel(2, 1).unwrap().z, Z_FAR);
/// # Ok::<(), fixel_examples::scene::SceneError>(())
/// ```
pub fn render(scene: &Scene, mode: Mode) -> Result<Rendered, SceneError> {
    match mode {
        Mode::Exact => render_with::<Exact>(scene),
        Mode::Fast => render_with::<Fast>(scene),
    }
}

fn render_with<M: Interpolation>(scene: &Scene) -> Result<Rendered, SceneError> {
    let (width, height) = (scene.width, scene.height);
    let mut pixels =
        vec![RgbaZ::cleared(scene.background); usize::from(width) * usize::from(height)];
    let mut frame = FrameBuf::new(&mut pixels, width, height)
        .map_err(|e| SceneError::new("", e.to_string()))?;
    let raster = Rasterizer::<M, SUBPIXEL_BITS>::new();
    for (i, t) in scene.triangles.iter().enumerate() {
        raster
            .draw(&mut frame, &t.vertices, t.shading)
            .map_err(|e| match e {
                RasterError::TargetTooLarge => {
                    let key = if width > MAX_SIDE { "width" } else { "height" };
                    SceneError::new(key, format!("{e}: at most {MAX_SIDE} pixels"))
                }
                RasterError::OutsideGuardBand => SceneError::new(
                    format!("triangles[{i}]"),
                    format!("{e} ({GUARD_BAND} pixels around the target's center)"),
                ),
                RasterError::ShadingDisabled => {
                    SceneError::new(format!("triangles[{i}].shading"), e.to_string())
                }
            })?;
    }
    Ok(Rendered {
        width,
        height,
        pixels,
    })
}
