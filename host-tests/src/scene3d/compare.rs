//! The core's 3D pipeline against the oracle's, on one scene.
//!
//! As the contract says, projection is judged on its own (each snapped
//! vertex against the f64 projection, each vertex Z against the f64 depth),
//! and coverage and shading are judged from the core's snapped vertices
//! and vertex depths, so a last-bit difference in projection is not taken
//! for a rasterization error. The oracle lights from the scene's values
//! alone.
//!
//! Projection: the contract snaps by rounding to nearest, so every snapped
//! coordinate must lie within `1/2 +` [`POSITION_EPSILON`] subpixel units of
//! the f64 projection, and equal its rounding (half up) wherever the f64
//! value is not within [`POSITION_EPSILON`] of a tie; vertex Z likewise
//! against `(z_ndc + 1) / 2 * 65535` with [`VERTEX_Z_EPSILON`]. A
//! truncating snapper is off by up to one unit and fails both.
//!
//! Fast mode: a pixel's Z may differ from the exact rounding by one where
//! the unrounded value lies within [`fast_z_slack`] of a tie, and the depth
//! test may then keep another fragment than the oracle's. Every covered
//! pixel's Z must be one the fast stepper can give some fragment there, no
//! fragment may be surely nearer, and its colour is judged against that
//! fragment's (the nearest in colour where several could have won).

use std::any::TypeId;

use fixel::pipeline::{DrawOptions, DrawStats, MeshPass, Primitive};
use fixel::{Fast, FrameBuf, Interpolation, Rasterizer, Rgba, RgbaZ, Target, Z_FAR};
use glam::DVec2;

use super::{Scene3d, LIGHTS};
use crate::oracle::round_half_up;
use crate::oracle3d::{project, shade, Fragment, Shader, Shading};

/// How far, in subpixel units, the core's unrounded projection of a vertex
/// may lie from the f64 one: the core divides by `w` through a reciprocal
/// good to `2^-30` relative (`X` within `2^-15` units of its own exact
/// value, ARCHITECTURE.md, "Snapping"), and its clip coordinates carry the
/// `I32F32` roundings of the look-at (entries within `2.6 x 2^-30`), the
/// model and projection matrices and the near-plane crossing parameter
/// (`2^-32`), which the viewport's scale `K = W 2^(S-1) <= 2^14` magnifies.
/// `2^-10` units is a wide margin over what the random scenes reach (a
/// coordinate off the f64 rounding at most `3.7e-6` units from a tie, over
/// 3,900 scenes; the tests print it); rounding to nearest is then asserted
/// everywhere but within `2^-10` of a tie.
pub const POSITION_EPSILON: f64 = 1.0 / 1024.0;

/// [`POSITION_EPSILON`] for vertex Z, in units of the 16-bit Z: the core's
/// `65535 (z / w + 1) / 2` is within `2^-14` of its own exact value, its
/// clip `z` and `w` carry the same `I32F32` roundings, magnified by
/// `65535 / 2` over `w` (measured: a Z off the f64 rounding at most
/// `5.7e-6` from a tie).
pub const VERTEX_Z_EPSILON: f64 = 1.0 / 1024.0;

/// The fast Z stepper's error before its final rounding on a `w x h`
/// target: below `(W + H - 1) 2^-13` (ARCHITECTURE.md, "Interpolation":
/// `F = 12` fraction bits in `i32` words, 13 in `i64`), plus `2^-20` for
/// the oracle's f64 interpolant. A pixel's Z can differ from the correctly
/// rounded value only where that value lies within this of a tie.
pub fn fast_z_slack(w: u16, h: u16) -> f64 {
    f64::from(u32::from(w) + u32::from(h) - 1) * 2f64.powi(-13) + 2f64.powi(-20)
}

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
    /// Snapped vertices compared (each with its x, y and Z).
    pub vertices: usize,
    /// Snapped coordinates (x or y) that are not the f64 projection rounded
    /// to nearest (half up).
    pub position_misrounded: usize,
    /// The largest distance of the f64 projection from a rounding tie
    /// among [`Self::position_misrounded`], in subpixel units (0 when there
    /// are none).
    pub position_misrounded_tie: f64,
    /// Vertex Z values that are not the f64 depth rounded half up.
    pub vertex_z_misrounded: usize,
    /// The largest distance of the f64 depth from a tie among
    /// [`Self::vertex_z_misrounded`] (0 when there are none).
    pub vertex_z_misrounded_tie: f64,
    /// Pixels covered in one frame and not in the other.
    pub coverage_mismatches: usize,
    /// Pixels covered by both.
    pub covered: usize,
    /// Covered pixels whose Z differs from the oracle's nearest fragment's
    /// rounded Z.
    pub z_mismatches: usize,
    /// Largest Z difference at a covered pixel.
    pub max_z: u16,
    /// Covered pixels whose Z no fragment of the oracle there explains: in
    /// exact mode any Z but the nearest fragment's rounded value; in fast
    /// mode a Z farther than `1/2 +` [`fast_z_slack`] from every fragment's
    /// unrounded Z, or one that a fragment surely nearer would have beaten.
    pub z_unexplained: usize,
    /// Fast mode: the sum over covered pixels of `2` [`fast_z_slack`], the
    /// expected number of [`Self::z_mismatches`] if the unrounded Z values'
    /// fractions were spread evenly (a Z can differ only within the slack
    /// of a tie, on either side of it). 0 in exact mode.
    pub z_mismatch_allowance: f64,
    /// Fast mode: pixels covered in one frame only because a fragment's Z
    /// lies within [`fast_z_slack`] of 65534.5, so that the fast stepper may
    /// give it 65535 (never drawn) where the exact value is 65534, or the
    /// other way round (the far plane is not clipped). Counted with
    /// [`Self::covered`] when the core drew them, their colours judged.
    pub far_plane_flips: usize,
    /// Fast mode: covered pixels where more than one fragment could have
    /// won the depth test (the colour is judged against the nearest of
    /// them in colour).
    pub ambiguous: usize,
    /// Covered pixels whose alpha differs from the winning fragment's.
    pub alpha_mismatches: usize,
    /// Color errors per method, indexed by [`method_index`], at every
    /// covered pixel.
    pub colors: [MethodErrors; 3],
    /// The part of [`Self::colors`] at the pixels whose Z differs
    /// ([`Self::z_mismatches`]).
    pub z_mismatch_colors: [MethodErrors; 3],
}

impl Comparison {
    /// Both comparisons together: counts added, maxima taken.
    pub fn merge(&mut self, o: &Self) {
        self.primitives += o.primitives;
        self.stats.triangles += o.stats.triangles;
        self.stats.rejected += o.stats.rejected;
        self.stats.clipped += o.stats.clipped;
        self.stats.culled += o.stats.culled;
        self.stats.drawn += o.stats.drawn;
        self.primitive_mismatches += o.primitive_mismatches;
        self.max_position = self.max_position.max(o.max_position);
        self.max_vertex_z = self.max_vertex_z.max(o.max_vertex_z);
        self.vertices += o.vertices;
        self.position_misrounded += o.position_misrounded;
        self.position_misrounded_tie = self.position_misrounded_tie.max(o.position_misrounded_tie);
        self.vertex_z_misrounded += o.vertex_z_misrounded;
        self.vertex_z_misrounded_tie = self.vertex_z_misrounded_tie.max(o.vertex_z_misrounded_tie);
        self.coverage_mismatches += o.coverage_mismatches;
        self.covered += o.covered;
        self.z_mismatches += o.z_mismatches;
        self.max_z = self.max_z.max(o.max_z);
        self.z_unexplained += o.z_unexplained;
        self.z_mismatch_allowance += o.z_mismatch_allowance;
        self.ambiguous += o.ambiguous;
        self.far_plane_flips += o.far_plane_flips;
        self.alpha_mismatches += o.alpha_mismatches;
        for k in 0..3 {
            self.colors[k].merge(&o.colors[k]);
            self.z_mismatch_colors[k].merge(&o.z_mismatch_colors[k]);
        }
    }

    /// Asserts the contract's snapping: every snapped coordinate within
    /// `1/2 +` [`POSITION_EPSILON`] subpixel units of the f64 projection and
    /// equal to its rounding to nearest unless the f64 value lies within
    /// [`POSITION_EPSILON`] of a tie; every vertex Z likewise with
    /// [`VERTEX_Z_EPSILON`].
    ///
    /// # Panics
    ///
    /// When one of them fails, naming `what`.
    pub fn assert_projection_rounds_to_nearest(&self, what: &str) {
        assert!(
            self.max_position <= 0.5 + POSITION_EPSILON,
            "{what}: a snapped vertex {} subpixel units from the f64 projection",
            self.max_position
        );
        assert!(
            self.position_misrounded_tie <= POSITION_EPSILON,
            "{what}: {} snapped coordinates are not the f64 projection rounded to nearest, \
             one {} units from a tie",
            self.position_misrounded,
            self.position_misrounded_tie
        );
        assert!(
            self.max_vertex_z <= 0.5 + VERTEX_Z_EPSILON,
            "{what}: a vertex Z {} from the f64 depth",
            self.max_vertex_z
        );
        assert!(
            self.vertex_z_misrounded_tie <= VERTEX_Z_EPSILON,
            "{what}: {} vertex Z values are not the f64 depth rounded, one {} from a tie",
            self.vertex_z_misrounded,
            self.vertex_z_misrounded_tie
        );
    }
}

/// Flat 0, Gouraud 1, Phong 2.
pub fn method_index(s: Shading) -> usize {
    match s {
        Shading::Flat => 0,
        Shading::Gouraud => 1,
        Shading::Phong => 2,
    }
}

/// A fragment of the oracle at a pixel, with its method.
#[derive(Clone, Copy)]
struct Won {
    z: u16,
    fragment: Fragment,
    method: usize,
}

/// The oracle's fragments at one pixel: the winner (the first of the
/// smallest rounded Z, as the exact depth test keeps it) and, in fast mode,
/// every fragment within 2 of its rounded Z (a farther one cannot win).
#[derive(Clone, Default)]
struct PixelFragments {
    winner: Option<Won>,
    near: Vec<Won>,
}

impl PixelFragments {
    fn add(&mut self, won: Won, keep_near: bool) {
        if won.z < self.winner.map_or(Z_FAR, |w| w.z) {
            self.winner = Some(won);
        }
        if keep_near {
            let best = self.winner.map_or(Z_FAR, |w| w.z);
            self.near.retain(|f| f.z <= best.saturating_add(2));
            if won.z <= best.saturating_add(2) {
                self.near.push(won);
            }
        }
    }
}

/// Whether the fast stepper can give a fragment of unrounded Z `z` the
/// value `k`: `|k - z| <= 1/2 + slack`.
fn can_give(z: f64, k: u16, slack: f64) -> bool {
    (f64::from(k) - z).abs() <= 0.5 + slack
}

/// The distance of `v` from the nearest rounding tie `j + 1/2`.
fn tie_distance(v: f64) -> f64 {
    (v - v.floor() - 0.5).abs()
}

/// Draws `s` with the core (`Rasterizer<M, S>` at the scene's subpixel
/// bits, 4 to 8) and with the oracle, and compares.
///
/// # Panics
///
/// If the core refuses the scene (a test's scenes are valid).
pub fn compare<M: Interpolation + 'static>(s: &Scene3d) -> Comparison {
    match s.scene.subpixel_bits {
        4 => compare_at::<M, 4>(s),
        5 => compare_at::<M, 5>(s),
        6 => compare_at::<M, 6>(s),
        7 => compare_at::<M, 7>(s),
        8 => compare_at::<M, 8>(s),
        b => panic!("no comparison for {b} subpixel bits"),
    }
}

fn compare_at<M: Interpolation + 'static, const S: u32>(s: &Scene3d) -> Comparison {
    compare_tuned::<M, S, 3, 0>(s)
}

/// [`compare`] at `S` subpixel bits (the scene's own are not read), the
/// core's shader tuned to `STEPS` Newton steps and a `cos^n` table of
/// `TABLE` entries (`0`: none), as [`MeshPass::new_tuned`] takes them.
///
/// # Panics
///
/// If the core refuses the scene.
pub fn compare_tuned<
    M: Interpolation + 'static,
    const S: u32,
    const STEPS: u32,
    const TABLE: usize,
>(
    s: &Scene3d,
) -> Comparison {
    compare_with::<M, S, STEPS, TABLE>(s, DrawOptions::DEFAULT)
}

/// [`compare_tuned`] with the core drawing with `options`.
///
/// # Panics
///
/// If the core refuses the scene.
pub fn compare_with<
    M: Interpolation + 'static,
    const S: u32,
    const STEPS: u32,
    const TABLE: usize,
>(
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
    let fast = TypeId::of::<M>() == TypeId::of::<Fast>();
    let slack = if fast { fast_z_slack(w, h) } else { 0.0 };
    let mut oracle: Vec<PixelFragments> = vec![PixelFragments::default(); pixels_len(w, h)];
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
                out.vertices += 1;
                // Rounded to nearest: the f64 projection in subpixel units,
                // rounded half up, is the snapped coordinate (exact in f64:
                // both are below 2^16 units with S <= 8 fraction bits).
                for (got, exact) in [(snapped.x, v.pos.x), (snapped.y, v.pos.y)] {
                    let exact = exact * unit;
                    if got * unit != round_half_up(exact) {
                        out.position_misrounded += 1;
                        out.position_misrounded_tie =
                            out.position_misrounded_tie.max(tie_distance(exact));
                    }
                }
                // The far plane is not clipped: the depth saturates.
                let depth = v.depth.clamp(0.0, 65535.0);
                out.max_vertex_z = out.max_vertex_z.max((f64::from(p.z) - depth).abs());
                if f64::from(p.z) != round_half_up(depth) {
                    out.vertex_z_misrounded += 1;
                    out.vertex_z_misrounded_tie =
                        out.vertex_z_misrounded_tie.max(tie_distance(depth));
                }
                v.snapped = snapped;
                v.z = p.z;
            }
            for f in shade(&prim.vertices, &shader, &cfg).expect("core vertices in the band") {
                let i = usize::from(f.y) * usize::from(w) + usize::from(f.x);
                let won = Won {
                    z: f.rounded_z(),
                    fragment: f,
                    method,
                };
                oracle[i].add(won, fast);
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
            let at = &oracle[usize::from(y) * usize::from(w) + usize::from(x)];
            match (core.z < Z_FAR, at.winner) {
                (false, None) => {}
                (true, Some(winner)) => {
                    out.covered += 1;
                    out.z_mismatch_allowance += 2.0 * slack;
                    let dz = core.z.abs_diff(winner.z);
                    out.max_z = out.max_z.max(dz);
                    if dz != 0 {
                        out.z_mismatches += 1;
                    }
                    let rgb = [core.color.r, core.color.g, core.color.b].map(f64::from);
                    let channel_errors =
                        |f: &Won| [0, 1, 2].map(|k| (rgb[k] - f.fragment.rgb[k]).abs());
                    let judged = if fast {
                        // The fragments the fast stepper could have given
                        // this Z, if none surely nearer exists.
                        let beaten = at
                            .near
                            .iter()
                            .any(|f| f64::from(core.z) > f.fragment.z + 0.5 + slack);
                        let mut could: Vec<&Won> = at
                            .near
                            .iter()
                            .filter(|f| can_give(f.fragment.z, core.z, slack))
                            .collect();
                        if beaten || could.is_empty() {
                            out.z_unexplained += 1;
                            continue;
                        }
                        if could.len() > 1 {
                            out.ambiguous += 1;
                        }
                        let worst = |f: &&Won| channel_errors(f).into_iter().fold(0.0, f64::max);
                        could.sort_by(|a, b| worst(a).total_cmp(&worst(b)));
                        *could[0]
                    } else {
                        if dz != 0 {
                            out.z_unexplained += 1;
                            continue;
                        }
                        winner
                    };
                    for e in channel_errors(&judged) {
                        out.colors[judged.method].add(e);
                        if dz != 0 {
                            out.z_mismatch_colors[judged.method].add(e);
                        }
                    }
                    if core.color.a != judged.fragment.rounded_color()[3] {
                        out.alpha_mismatches += 1;
                    }
                }
                (true, None)
                    if fast
                        && at
                            .near
                            .iter()
                            .any(|f| can_give(f.fragment.z, core.z, slack)) =>
                {
                    // A fragment at the far plane: its Z rounds to 65535,
                    // which never passes the test, but the fast stepper
                    // gave it 65534.
                    out.covered += 1;
                    out.far_plane_flips += 1;
                    out.z_mismatch_allowance += 2.0 * slack;
                    let worst = |f: &&Won| {
                        [0, 1, 2]
                            .map(|k| {
                                (f64::from(core.color.to_array()[k]) - f.fragment.rgb[k]).abs()
                            })
                            .into_iter()
                            .fold(0.0, f64::max)
                    };
                    let judged = at
                        .near
                        .iter()
                        .filter(|f| can_give(f.fragment.z, core.z, slack))
                        .min_by(|a, b| worst(a).total_cmp(&worst(b)))
                        .expect("one fragment at least");
                    for k in 0..3 {
                        let e =
                            (f64::from(core.color.to_array()[k]) - judged.fragment.rgb[k]).abs();
                        out.colors[judged.method].add(e);
                        out.z_mismatch_colors[judged.method].add(e);
                    }
                    if core.color.a != judged.fragment.rounded_color()[3] {
                        out.alpha_mismatches += 1;
                    }
                }
                (false, Some(_))
                    if fast && at.near.iter().all(|f| can_give(f.fragment.z, Z_FAR, slack)) =>
                {
                    // The other way round: every fragment here may get
                    // 65535 from the fast stepper and be dropped.
                    out.far_plane_flips += 1;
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
