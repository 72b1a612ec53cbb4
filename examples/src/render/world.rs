//! Rendering a checked [`World`] with the core's 3D pipeline.

use fixel::pipeline::{draw_mesh, MeshDraw};
use fixel::{FrameBuf, Interpolation, Rasterizer, RgbaZ};

use super::{Rendered, SUBPIXEL_BITS};
use crate::scene::{SceneError, World};

/// Draws every mesh of `world`, in order, with the depth test, into a frame
/// cleared to its background.
pub(super) fn render_world_with<M: Interpolation>(world: &World) -> Result<Rendered, SceneError> {
    let (width, height) = (world.width, world.height);
    let mut pixels =
        vec![RgbaZ::cleared(world.background); usize::from(width) * usize::from(height)];
    let mut frame = FrameBuf::new(&mut pixels, width, height)
        .map_err(|e| SceneError::new("", e.to_string()))?;
    let camera = world
        .core_camera()
        .map_err(|e| SceneError::new("camera", e.to_string()))?;
    let lights = world
        .core_lights(&camera.view)
        .map_err(|e| SceneError::new("lights", e.to_string()))?;
    let raster = Rasterizer::<M, SUBPIXEL_BITS>::new();
    for (i, m) in world.meshes.iter().enumerate() {
        let path = || format!("meshes[{i}]");
        let mesh = m
            .data
            .mesh()
            .map_err(|e| SceneError::new(path(), e.to_string()))?;
        let draw = MeshDraw {
            mesh,
            model: m
                .model
                .core()
                .ok_or_else(|| SceneError::new(path(), "the model transform is outside I32F32"))?,
            material: m.material.core(),
            method: m.method.core(),
            cull: m.cull,
        };
        draw_mesh(&raster, &mut frame, &camera, &lights, &draw)
            .map_err(|e| SceneError::new(path(), e.to_string()))?;
    }
    Ok(Rendered {
        width,
        height,
        pixels,
    })
}
