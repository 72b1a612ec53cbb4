//! How a mesh pass draws: the pixel operations the scene allows and the
//! skips of work the scene does not need.
//!
//! Every skip is exact (the image is the one the general path draws, bit
//! for bit) except [`Skips::phong_to_gouraud`], which stays within the
//! Phong error bound; each can be turned off, so tests compare a draw with
//! and without it and the benchmarks time the difference.

use super::Method;
use crate::num::ARMV6M;
use crate::raster::{DepthMode, PixelOps};

/// The skips a pass may take where the scene allows them: the exact ones
/// by default ([`Skips::EXACT`]), every one with [`Skips::ALL`], none for
/// the general path ([`Skips::NONE`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Skips {
    /// The illumination model evaluated by a kernel compiled for the
    /// shader: no specular term where no light has one (`k_s = 0` or a
    /// black specular color), no attenuation where every light is
    /// directional, the constant eye vector `(0, 0, 1)` for the infinite
    /// viewer. Exact.
    pub kernels: bool,
    /// Triangles wholly outside the view volume, back-facing (under the
    /// cull rule) or of zero area after snapping are dropped before their
    /// vertices are lit and before triangle setup; off, they are lit,
    /// clipped and handed to the rasterizer, which draws nothing of them.
    /// Exact.
    pub early_reject: bool,
    /// The pixel loop compiled for the draw's [`PixelOps`] instead of the
    /// general loop that checks them per pixel. Exact.
    pub pixel_loops: bool,
    /// A Phong triangle on which the bound of
    /// [`crate::light::Shader::gouraud_bound`] shows the interpolated
    /// intensities within [`Skips::PHONG_TO_GOURAUD_BUDGET`] of per-pixel
    /// lighting (no highlight on it, normals nearly parallel) is shaded
    /// with Gouraud: within the Phong error bound, not exact, so off by
    /// default (a frame then hashes the same with and without the
    /// `specialize` feature, on every core). Needs the `specialize`,
    /// `gouraud` and `phong` features; without them it is never taken.
    pub phong_to_gouraud: bool,
}

impl Skips {
    /// Every exact skip: the default.
    pub const EXACT: Self = Self {
        kernels: true,
        early_reject: true,
        pixel_loops: true,
        phong_to_gouraud: false,
    };

    /// Every skip, [`Skips::phong_to_gouraud`] included.
    pub const ALL: Self = Self {
        kernels: true,
        early_reject: true,
        pixel_loops: true,
        phong_to_gouraud: true,
    };

    /// None: the general path, the reference of every skip.
    pub const NONE: Self = Self {
        kernels: false,
        early_reject: false,
        pixel_loops: false,
        phong_to_gouraud: false,
    };

    /// The largest difference between Gouraud and per-pixel lighting,
    /// in 8.8 units of the 8-bit scale (256 = one step), that
    /// [`Skips::phong_to_gouraud`] accepts on a triangle. With the
    /// rasterizer's own rounding (at most 0.504 of a step for Gouraud) a
    /// swapped triangle stays within 1.51 steps of the oracle's Phong
    /// value, inside Phong's bound of 2.
    pub const PHONG_TO_GOURAUD_BUDGET: u32 = 256;
}

impl Default for Skips {
    fn default() -> Self {
        Self::EXACT
    }
}

/// What a pass may do at the pixels and which skips it takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DrawOptions {
    /// The depth test and Z writes ([`DepthMode::Test`] by default).
    /// [`DepthMode::Write`] gives the image of `Test` when no two kept
    /// primitives cover a sample and the target was cleared to the far
    /// plane: one convex mesh with back faces culled, drawn first. The
    /// pass keeps `Test` for a primitive with a vertex at the far plane.
    pub depth: DepthMode,
    /// Whether A is written; `false` for an opaque target, where the
    /// material's alpha equals the stored one (255).
    pub write_alpha: bool,
    /// The skips.
    pub skips: Skips,
}

impl DrawOptions {
    /// The contract's pixel stage (depth test, every channel written)
    /// with every exact skip.
    pub const DEFAULT: Self = Self {
        depth: DepthMode::Test,
        write_alpha: true,
        skips: Skips::EXACT,
    };

    /// The cheapest options that draw the image [`DrawOptions::DEFAULT`]
    /// draws, bit for bit, for one mesh shaded with `method`:
    ///
    /// - no depth test ([`DepthMode::Write`]) when the mesh is `alone`:
    ///   convex, its back faces culled and the only mesh drawn into a
    ///   cleared frame. Its kept triangles do not overlap, so each sample
    ///   is written once, as the test would write it;
    /// - no alpha writes when the frame's background and the material are
    ///   `opaque` (255 would be written over 255), except for
    ///   [`Method::Flat`], whose span stores a pixel's four channels in one
    ///   write (leaving alpha out would make that three), but on the
    ///   Cortex-M0, which stores the four bytes of the 2-aligned pixel apart
    ///   anyway (its full flat frame 3.82 M -> 3.77 M instructions; on the
    ///   M4F it would cost 2 % more, on x86-64 1.3 instructions a pixel).
    ///
    /// Every skip of [`Skips::EXACT`] is kept. A build with the feature
    /// `specialize-default` but not `specialize` carries the specialized
    /// loops of the default operations and of [`PixelOps::SOLE_OPAQUE`]
    /// (no test, alpha not written) alone, and would run any other by the
    /// general loop: there a mesh `alone` and `opaque` gets the latter
    /// whatever its method (a flat one too: on the Cortex-M0 its loop
    /// without the test costs less than the default's, although its
    /// pixels take three stores; the micro:bit's flat frame 5.11 M -> 4.99
    /// M instructions), any other [`DrawOptions::DEFAULT`].
    ///
    /// ```
    /// use fixel::pipeline::{DrawOptions, Method};
    /// use fixel::raster::DepthMode;
    ///
    /// let o = DrawOptions::for_mesh(true, true, Method::Gouraud);
    /// assert_eq!((o.depth, o.write_alpha), (DepthMode::Write, false));
    /// assert_eq!(DrawOptions::for_mesh(true, true, Method::Flat).write_alpha, true);
    /// assert_eq!(DrawOptions::for_mesh(false, false, Method::Phong), DrawOptions::DEFAULT);
    /// ```
    pub const fn for_mesh(alone: bool, opaque: bool, method: Method) -> Self {
        let flat = matches!(method, Method::Flat);
        // A build with the two specialized loops of `specialize-default`
        // alone: the sole opaque mesh's, whatever its method, or the
        // default's.
        let lean = cfg!(all(
            feature = "specialize-default",
            not(feature = "specialize")
        ));
        if lean && !(alone && opaque) {
            return Self::DEFAULT;
        }
        Self {
            depth: if alone {
                DepthMode::Write
            } else {
                DepthMode::Test
            },
            write_alpha: !opaque || (flat && !ARMV6M && !lean),
            skips: Skips::EXACT,
        }
    }

    /// The pixel operations for one primitive whose vertex depths are `z`.
    #[inline(always)]
    pub(super) fn pixel_ops(&self, z: [u16; 3]) -> PixelOps {
        // A sample at the far plane fails the test against the clear value;
        // only the test draws such a primitive as the contract does.
        let depth = match self.depth {
            DepthMode::Write if z.contains(&u16::MAX) => DepthMode::Test,
            d => d,
        };
        PixelOps {
            depth,
            write_alpha: self.write_alpha,
            specialized: self.skips.pixel_loops,
        }
    }
}

impl Default for DrawOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}
