//! A scene drawn by the core alone, with chosen draw options.

use fixel::pipeline::{DrawOptions, MeshPass};
use fixel::{FrameBuf, Interpolation, Rasterizer, Rgba, RgbaZ};

use super::{Scene3d, LIGHTS};

/// What [`render`] drew: the frame and how many primitives were shaded
/// with Gouraud in place of Phong.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Rendered {
    /// The frame, row by row.
    pub pixels: Vec<RgbaZ>,
    /// Primitives of Phong meshes shaded with Gouraud.
    pub swapped: usize,
    /// Primitives handed to the rasterizer.
    pub drawn: usize,
    /// Primitives with a vertex at the far plane (Z = 65535), which the
    /// depth test never draws there.
    pub at_far_plane: usize,
}

/// Draws every mesh of `s` in order through [`MeshPass`] with `options`
/// (`Rasterizer<M, S>`) into a frame cleared to `clear`.
///
/// # Panics
///
/// If the core refuses the scene (a test's scenes are valid).
pub fn render<M: Interpolation, const S: u32>(
    s: &Scene3d,
    options: DrawOptions,
    clear: Rgba,
) -> Rendered {
    let (w, h) = (s.scene.width, s.scene.height);
    let raster = Rasterizer::<M, S>::new();
    let camera = s.camera().expect("valid camera");
    let lights = s.lights(&camera).expect("valid lights");
    let mut pixels = vec![RgbaZ::cleared(clear); usize::from(w) * usize::from(h)];
    let mut frame = FrameBuf::new(&mut pixels, w, h).expect("frame fits");
    let (mut swapped, mut drawn, mut at_far_plane) = (0, 0, 0);
    for (k, spec) in s.meshes.iter().enumerate() {
        let storage = spec.storage();
        let draw = s.draw(k, &storage).expect("valid mesh");
        let pass = MeshPass::<'_, LIGHTS>::new(&raster, &camera, &lights, &draw, w, h)
            .expect("valid draw")
            .with_options(options);
        let stats = pass
            .for_each(|p| {
                swapped += usize::from(pass.shades_as_gouraud(p));
                at_far_plane += usize::from(p.positions.iter().any(|v| v.z == u16::MAX));
                pass.draw(&raster, &mut frame, p)
            })
            .expect("in range");
        drawn += stats.drawn;
    }
    Rendered {
        pixels,
        swapped,
        drawn,
        at_far_plane,
    }
}
