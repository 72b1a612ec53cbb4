//! The scene a frame is drawn from: target, camera, lights, viewer.

use glam::DVec3;

use super::camera::Camera;
use super::light::{Light, ViewLights, Viewer};
use crate::oracle::Config;

/// Everything but the meshes.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Target width in pixels.
    pub width: u16,
    /// Target height in pixels.
    pub height: u16,
    /// Subpixel bits `S`, 4..=8.
    pub subpixel_bits: u32,
    /// The camera.
    pub camera: Camera,
    /// The ambient light `I_a` per channel.
    pub ambient: DVec3,
    /// The lights, in world space.
    pub lights: Vec<Light>,
    /// Local or infinite viewer.
    pub viewer: Viewer,
}

impl Scene {
    /// The screen-space oracle's configuration for this target.
    pub fn config(&self) -> Config {
        Config {
            subpixel_bits: self.subpixel_bits,
            width: self.width,
            height: self.height,
        }
    }

    /// `width / height`.
    pub fn aspect(&self) -> f64 {
        f64::from(self.width) / f64::from(self.height)
    }

    /// The lights moved to view space.
    pub fn view_lights(&self) -> ViewLights {
        ViewLights::new(self.ambient, &self.lights, self.viewer, self.camera.view())
    }
}
