//! The f64 oracle of the 3D contract (ARCHITECTURE.md, "Camera", "Depth",
//! "Illumination"), written from the contract alone, without the core's
//! code. The screen-space part is [`crate::oracle`]'s coverage.
//!
//! # Stages
//!
//! 1. [`Transforms::vertex`]: `V M p` to view space, `P V M p` to clip
//!    space, normals by the inverse transpose of `V M` and renormalized;
//!    Gouraud vertices lit there ([`ViewLights::intensity`], clamped).
//! 2. [`clip_triangle`]: trivial rejection against the view volume, then
//!    Sutherland–Hodgman against the near plane and the guard band, fanned.
//! 3. [`ScreenVertex::new`]: perspective divide, [`viewport`], snapping to
//!    the `2^-S` grid, vertex Z = `round((z_ndc + 1) / 2 * 65535)`.
//! 4. [`shade`]: culling on the snapped triangle, coverage by
//!    [`crate::oracle::covered_samples`], flat, Gouraud or Phong shading per
//!    sample; [`Fragment`]s keep Z, R, G, B and A unrounded (8-bit scale).
//! 5. [`Frame`]: the depth test (strictly less) on rounded values.
//!
//! [`project`] runs stages 1 to 3 for a mesh, [`render_mesh`] all but the
//! frame.
//!
//! # Rules where the contract is silent
//!
//! - Lighting is done in view space: light directions and positions are
//!   moved there by the view matrix; the local viewer's `V_e` is
//!   `normalize(-p)`, the infinite viewer's `(0, 0, 1)`.
//! - Normals: mesh normals go to view space by the inverse transpose of
//!   `V M` and are renormalized at the vertices. Phong interpolates these
//!   unit vertex normals (unnormalized in between) and renormalizes per
//!   sample. Flat uses the face normal of the mesh triangle, in vertex
//!   order, lit at its centroid, for all its clipped pieces.
//! - Trivial rejection: a triangle whose three clip-space vertices are all
//!   outside one plane of `-w <= x, y, z <= w` is dropped (this includes
//!   triangles wholly beyond the far plane).
//! - Clipping: only the near plane `z >= -w` and the guard band are
//!   clipped, in that order, in clip space, Sutherland–Hodgman from vertex
//!   0 (see [`clip_polygon`]: emit an inside vertex, then the intersection
//!   on an edge that crosses, computed from the inside vertex towards the
//!   outside one, every attribute interpolated linearly in clip space),
//!   then fanned from the first output vertex, keeping the winding. A
//!   triangle crossing only the near plane becomes at most two.
//! - The guard band: the foundation rejects a triangle with a snapped
//!   vertex outside `-2^(14-S) <= x - floor(W/2) < 2^(14-S)` (and y). The
//!   3D oracle instead clips every triangle, in clip space after the near
//!   plane, against the four planes `x = floor(W/2) - 2^(14-S)`,
//!   `x = floor(W/2) + 2^(14-S) - 2^-S` and the same in y (in screen
//!   pixels, see [`guard_band_planes`]). The planes lie on the subpixel
//!   grid, so new vertices snap onto them and inside the band; they lie
//!   outside every sample center, so clipping changes no coverage; and a
//!   triangle inside the band is not changed at all. So no triangle is
//!   rejected for the band.
//! - The far plane is not clipped: a vertex beyond it (of a triangle not
//!   trivially rejected) gets Z saturated at 65535, and the interpolated Z
//!   follows the saturated vertex values.
//! - Culling is decided per primitive on the snapped screen triangle: front
//!   (counter-clockwise as seen by the camera) is a negative
//!   [`crate::oracle::edge_function`] with y down. A zero-area primitive
//!   covers nothing whatever the rule.
//! - Gouraud intensities are interpolated unrounded (the core may round
//!   them to 8 bits at the vertices; that is part of its 1 LSB).
//! - Alpha is the material's, `alpha * 255`, at every fragment.

mod camera;
mod clip;
mod frame;
mod light;
mod mesh;
mod normals;
mod pipeline;
mod scene;
mod screen;
mod shade;
mod vertex;

pub use camera::{depth, vertex_z, viewport, Camera, Projection};
pub use clip::{
    clip_polygon, clip_triangle, fan, guard_band_planes, trivially_rejected, Plane, NEAR,
};
pub use frame::{Frame, Pixel};
pub use light::{attenuation, to_255, to_byte, Light, Material, ViewLights, Viewer};
pub use mesh::{Cull, Mesh, Shading};
pub use normals::averaged_normals;
pub use pipeline::{flat_intensity, project, render_mesh, Primitive};
pub use scene::Scene;
pub use screen::ScreenVertex;
pub use shade::{is_front, shade, Fragment, Shader};
pub use vertex::{ClipVertex, Transforms};
