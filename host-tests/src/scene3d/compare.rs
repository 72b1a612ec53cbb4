//! The core's 3D pipeline against the oracle's, on one scene.
//!
//! As the contract says, projection is judged on its own (each snapped
//! vertex against the f64 projection, each vertex Z against the f64 depth),
//! and coverage and shading are judged from the core's snapped vertices
//! and vertex depths, so a last-bit difference in projection is not taken
//! for a rasterization error. The oracle lights from the scene's values
//! alone.

use fixel::pipeline::{DrawOptions, DrawStats, MeshPass, Primitive};
use fixel::{FrameBuf, Interpolation, Rasterizer, Rgba, RgbaZ, Target, Z_FAR};
use glam::DVec2;

use super::{Scene3d, LIGHTS};
use crate::oracle3d::{project, shade, Fragment, Shader, Shading};

/// Errors of one shading method's colors at the pixels both frames cover
/// with the same Z.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MethodErrors {
    /// Channel values compared (R, G, B of each pixel).
    pub samples: usize,
    /// Largest `|core - oracle|` of a channel, in 8-bit steps, against the
    /// oracle's unrounded value.
    pub max: f64,
    /// Sum of the errors, for the mean.
    pub sum: f64,
}

impl MethodErrors {
    /// The mean error.
    pub fn mean(&self) -> f64 {
        if self.samples == 0 {
            0.0
        } else {
            self.sum / self.samples as f64
        }
    }

    /// Both sets together.
    pub fn merge(&mut self, other: &Self) {
        self.samples += other.samples;
        self.max = self.max.max(other.max);
        self.sum += other.sum;
    }

    fn add(&mut self, e: f64) {
        self.samples += 1;
        self.max = self.max.max(e);
        self.sum += e;
    }
}

/// What [`compare`] found.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Comparison {
    /// Primitives the core made, over all meshes.
    pub primitives: usize,
    /// The core's counts, summed over the meshes.
    pub stats: DrawStats,
    /// Primitives of the oracle that the core lacks (and that the oracle
    /// draws), or the other way round.
    pub primitive_mismatches: usize,
    /// Largest distance of a core snapped vertex from the f64 projection,
    /// per axis, in subpixel units.
    pub max_position: f64,
    /// Largest `|core vertex Z - f64 depth|`, the depth saturated to
    /// `0..=65535`.
    pub max_vertex_z: f64,
    /// Pixels covered in one frame and not in the other.
    pub coverage_mismatches: usize,
    /// Pixels covered by both.
    pub covered: usize,
    /// Covered pixels whose Z differs.
    pub z_mismatches: usize,
    /// Largest Z difference at a covered pixel.
    pub max_z: u16,
    /// Covered pixels whose alpha differs from the material's.
    pub alpha_mismatches: usize,
    /// Color errors per method, indexed by [`method_index`].
    pub colors: [MethodErrors; 3],
}

/// Flat 0, Gouraud 1, Phong 2.
pub fn method_index(s: Shading) -> usize {
    match s {
        Shading::Flat => 0,
        Shading::Gouraud => 1,
        Shading::Phong => 2,
    }
}

/// The winning fragment at a pixel, with its method.
#[derive(Clone, Copy)]
struct Won {
    z: u16,
    fragment: Fragment,
    method: usize,
}

/// Draws `s` with the core (`Rasterizer<M, S>` at the scene's subpixel
/// bits, 4 or 6) and with the oracle, and compares.
///
/// # Panics
///
/// If the core refuses the scene (a test's scenes are valid).
pub fn compare<M: Interpolation>(s: &Scene3d) -> Comparison {
    match s.scene.subpixel_bits {
        4 => compare_at::<M, 4>(s),
        6 => compare_at::<M, 6>(s),
        b => panic!("no comparison for {b} subpixel bits"),
    }
}

fn compare_at<M: Interpolation, const S: u32>(s: &Scene3d) -> Comparison {
    compare_tuned::<M, S, 3, 0>(s)
}

/// [`compare`] at `S` subpixel bits (the scene's own are not read), the
/// core's shader tuned to `STEPS` Newton steps and a `cos^n` table of
/// `TABLE` entries (`0`: none), as [`MeshPass::new_tuned`] takes them.
///
/// # Panics
///
/// If the core refuses the scene.
pub fn compare_tuned<M: Interpolation, const S: u32, const STEPS: u32, const TABLE: usize>(
    s: &Scene3d,
) -> Comparison {
    compare_with::<M, S, STEPS, TABLE>(s, DrawOptions::DEFAULT)
}

/// [`compare_tuned`] with the core drawing with `options`.
///
/// # Panics
///
/// If the core refuses the scene.
pub fn compare_with<M: Interpolation, const S: u32, const STEPS: u32, const TABLE: usize>(
    s: &Scene3d,
    options: DrawOptions,
) -> Comparison {
    let scene = &s.scene;
    let cfg = scene.config();
    let (w, h) = (scene.width, scene.height);
    let raster = Rasterizer::<M, S>::new();
    let camera = s.camera().expect("valid camera");
    let lights = s.lights(&camera).expect("valid lights");
    let view_lights = scene.view_lights();
    let background = Rgba::new(0, 0, 0, 0);
    let mut pixels = vec![RgbaZ::cleared(background); usize::from(w) * usize::from(h)];
    let mut frame = FrameBuf::new(&mut pixels, w, h).expect("frame fits");
    let mut oracle: Vec<Option<Won>> = vec![None; pixels_len(w, h)];
    let mut out = Comparison::default();
    let unit = f64::from(1u32 << S);
    for (k, spec) in s.meshes.iter().enumerate() {
        let storage = spec.storage();
        let draw = s.draw(k, &storage).expect("valid mesh");
        let pass =
            MeshPass::<'_, LIGHTS, STEPS, TABLE>::new_tuned(&raster, &camera, &lights, &draw, w, h)
                .expect("valid draw")
                .with_options(options);
        let mut prims: Vec<Primitive> = Vec::new();
        let stats = pass
            .for_each(|p| {
                prims.push(*p);
                Ok(true)
            })
            .expect("in range");
        out.stats.triangles += stats.triangles;
        out.stats.rejected += stats.rejected;
        out.stats.clipped += stats.clipped;
        let reference = project(scene, &spec.mesh).expect("target fits");
        out.primitives += prims.len();
        out.stats.culled += stats.culled;
        let method = method_index(spec.mesh.shading);
        let mut group = vec![0usize; spec.mesh.indices.len()];
        for r in &reference {
            group[r.triangle] += 1;
        }
        let mut cores = prims.iter().peekable();
        for mut prim in reference {
            let shader = Shader {
                shading: spec.mesh.shading,
                cull: spec.mesh.cull,
                material: &spec.mesh.material,
                lights: &view_lights,
                flat: prim.flat,
            };
            let Some(core) = cores.next_if(|c| c.triangle == prim.triangle) else {
                // The core culled this triangle before rasterizing it: it
                // must be unclipped, and the oracle must draw nothing of it
                // from its own snapped vertices.
                let shows = !shade(&prim.vertices, &shader, &cfg)
                    .expect("oracle vertices in the band")
                    .is_empty();
                if group[prim.triangle] != 1 || shows {
                    out.primitive_mismatches += 1;
                }
                continue;
            };
            for (v, p) in prim.vertices.iter_mut().zip(&core.positions) {
                let snapped = DVec2::new(p.x.to_num(), p.y.to_num());
                let d = (snapped - v.pos).abs() * unit;
                out.max_position = out.max_position.max(d.x).max(d.y);
                // The far plane is not clipped: the depth saturates.
                let depth = v.depth.clamp(0.0, 65535.0);
                out.max_vertex_z = out.max_vertex_z.max((f64::from(p.z) - depth).abs());
                v.snapped = snapped;
                v.z = p.z;
            }
            for f in shade(&prim.vertices, &shader, &cfg).expect("core vertices in the band") {
                let i = usize::from(f.y) * usize::from(w) + usize::from(f.x);
                let z = f.rounded_z();
                if z < oracle[i].map_or(Z_FAR, |won| won.z) {
                    oracle[i] = Some(Won {
                        z,
                        fragment: f,
                        method,
                    });
                }
            }
            let drawn = pass
                .draw(&raster, &mut frame, core)
                .expect("core draws its own primitive");
            if drawn {
                out.stats.drawn += 1;
            } else {
                out.stats.culled += 1;
            }
        }
        if cores.next().is_some() {
            out.primitive_mismatches += 1;
        }
    }
    for y in 0..h {
        let row = frame.row(y);
        for x in 0..w {
            let core = row[usize::from(x)];
            let won = oracle[usize::from(y) * usize::from(w) + usize::from(x)];
            match (core.z < Z_FAR, won) {
                (false, None) => {}
                (true, Some(won)) => {
                    out.covered += 1;
                    let dz = core.z.abs_diff(won.z);
                    out.max_z = out.max_z.max(dz);
                    if dz != 0 {
                        out.z_mismatches += 1;
                        continue;
                    }
                    let rgb = [core.color.r, core.color.g, core.color.b];
                    for (c, o) in rgb.iter().zip(won.fragment.rgb) {
                        out.colors[won.method].add((f64::from(*c) - o).abs());
                    }
                    if core.color.a != won.fragment.rounded_color()[3] {
                        out.alpha_mismatches += 1;
                    }
                }
                _ => out.coverage_mismatches += 1,
            }
        }
    }
    out
}

fn pixels_len(w: u16, h: u16) -> usize {
    usize::from(w) * usize::from(h)
}
