//! Rendering a checked [`World`] with the core's 3D pipeline.

use fixel::pipeline::{DrawOptions, MeshDraw, MeshPass, VertexSlot};
use fixel::{Cull, FrameBuf, Interpolation, Rasterizer, RgbaZ, Target};
use zerocopy::FromZeros;

use super::{Rendered, SUBPIXEL_BITS};
use crate::scene::{SceneError, World};

/// The pixel operations mesh `i` of `world` needs, chosen from the scene
/// ([`DrawOptions::for_mesh`]): no depth test for a convex mesh drawn
/// alone with its back faces culled, no alpha writes for Gouraud and Phong
/// meshes where the background and the material are opaque. The image is
/// the one [`DrawOptions::DEFAULT`] draws, bit for bit.
pub fn draw_options(world: &World, i: usize) -> DrawOptions {
    let Some(m) = world.meshes.get(i) else {
        return DrawOptions::DEFAULT;
    };
    let alone = world.meshes.len() == 1 && m.convex && m.cull == Cull::Back;
    let opaque = world.background.a == 255 && m.material.core().alpha == 255;
    DrawOptions::for_mesh(alone, opaque, m.method.core())
}

/// Draws every mesh of `world`, in order, with the depth test, into a frame
/// cleared to its background; `options` gives each mesh's draw options
/// (from its index). Each vertex is transformed and lit once a mesh, through
/// a vertex cache of one slot a vertex of the largest mesh (the frame is the
/// uncached pass's, bit for bit).
pub(super) fn render_world_with<M: Interpolation>(
    world: &World,
    options: impl Fn(usize) -> DrawOptions,
) -> Result<Rendered, SceneError> {
    let (width, height) = (world.width, world.height);
    // Zeroed by the allocator (fresh pages cost no stores), then cleared
    // by the core's word fill, as a firmware clears its frame: a vector
    // of cleared pixels would be stored pixel by pixel.
    let n = usize::from(width) * usize::from(height);
    let mut pixels = RgbaZ::new_vec_zeroed(n)
        .map_err(|_| SceneError::new("", format!("no memory for {n} pixels")))?;
    let mut frame = FrameBuf::new(&mut pixels, width, height)
        .map_err(|e| SceneError::new("", e.to_string()))?;
    frame.clear(world.background);
    let camera = world
        .core_camera()
        .map_err(|e| SceneError::new("camera", e.to_string()))?;
    let lights = world
        .core_lights(&camera.view)
        .map_err(|e| SceneError::new("lights", e.to_string()))?;
    let raster = Rasterizer::<M, SUBPIXEL_BITS>::new();
    let mut cache = Vec::new();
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
        let pass = MeshPass::new(&raster, &camera, &lights, &draw, width, height)
            .map_err(|e| SceneError::new(path(), e.to_string()))?
            .with_options(options(i));
        let vertices = draw.mesh.positions().len();
        if cache.len() < vertices {
            cache.resize(vertices, VertexSlot::EMPTY);
        }
        pass.for_each_cached(&mut cache, |prim| pass.draw(&raster, &mut frame, prim))
            .map_err(|e| SceneError::new(path(), e.to_string()))?;
    }
    Ok(Rendered {
        width,
        height,
        pixels,
    })
}
