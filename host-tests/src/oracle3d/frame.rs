//! A frame of lit meshes with the contract's depth test.

use super::mesh::Mesh;
use super::pipeline::render_mesh;
use super::scene::Scene;
use crate::oracle::Reject;

/// One pixel: R, G, B, A and Z.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Pixel {
    /// R, G, B, A.
    pub color: [u8; 4],
    /// Depth.
    pub z: u16,
}

/// A frame drawn by the 3D oracle: fragments rounded half up, and a
/// fragment writes R, G, B, A and Z when its Z is strictly less than the
/// stored Z.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Frame {
    width: u16,
    height: u16,
    pixels: Vec<Pixel>,
}

impl Frame {
    /// A frame of `scene`'s size cleared to `background` at Z = 65535.
    pub fn new(scene: &Scene, background: [u8; 4]) -> Self {
        let clear = Pixel {
            color: background,
            z: u16::MAX,
        };
        Self {
            width: scene.width,
            height: scene.height,
            pixels: vec![clear; usize::from(scene.width) * usize::from(scene.height)],
        }
    }

    /// Draws `mesh` with the depth test.
    ///
    /// # Errors
    ///
    /// [`Reject::TargetTooLarge`] when the target does not fit the guard
    /// band; nothing is drawn then.
    ///
    /// # Panics
    ///
    /// If `scene`'s size differs from the frame's.
    pub fn draw(&mut self, scene: &Scene, mesh: &Mesh) -> Result<(), Reject> {
        assert_eq!(
            (scene.width, scene.height),
            (self.width, self.height),
            "scene and frame sizes differ"
        );
        for f in render_mesh(scene, mesh)? {
            let i = usize::from(f.y) * usize::from(self.width) + usize::from(f.x);
            let z = f.rounded_z();
            if z < self.pixels[i].z {
                self.pixels[i] = Pixel {
                    color: f.rounded_color(),
                    z,
                };
            }
        }
        Ok(())
    }

    /// The pixel at `(x, y)`.
    ///
    /// # Panics
    ///
    /// If `(x, y)` lies outside the frame.
    pub fn pixel(&self, x: u16, y: u16) -> Pixel {
        assert!(
            x < self.width && y < self.height,
            "({x}, {y}) outside the frame"
        );
        self.pixels[usize::from(y) * usize::from(self.width) + usize::from(x)]
    }

    /// All pixels, row after row.
    pub fn pixels(&self) -> &[Pixel] {
        &self.pixels
    }
}
