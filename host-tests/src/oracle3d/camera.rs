//! The camera: `gluLookAt`, `gluPerspective`, symmetric `glOrtho`, the
//! viewport and the 16-bit depth mapping, in f64 (ARCHITECTURE.md, "Camera" and
//! "Depth").

use glam::{DMat4, DVec2, DVec3, DVec4};

use crate::oracle::round_half_up;

/// How view space is projected. NDC depth runs from -1 (near) to +1 (far).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    /// `gluPerspective(fov_y_deg, width / height, near, far)`.
    Perspective {
        /// Vertical field of view in degrees.
        fov_y_deg: f64,
        /// Distance of the near plane, > 0.
        near: f64,
        /// Distance of the far plane, > near.
        far: f64,
    },
    /// `glOrtho` symmetric about the axis, `height` high and
    /// `height * width / height` wide.
    Orthographic {
        /// Height of the view volume in view-space units.
        height: f64,
        /// Distance of the near plane.
        near: f64,
        /// Distance of the far plane, > near.
        far: f64,
    },
}

/// A camera in world space: `gluLookAt(eye, target, up)` and a projection.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Eye position.
    pub eye: DVec3,
    /// The point looked at.
    pub target: DVec3,
    /// The up direction (not parallel to `target - eye`).
    pub up: DVec3,
    /// The projection.
    pub projection: Projection,
}

impl Camera {
    /// The view matrix of `gluLookAt`: rows `s`, `u`, `-f` with
    /// `f = normalize(target - eye)`, `s = normalize(f x up)`, `u = s x f`,
    /// and the eye moved to the origin. View space is right-handed, looking
    /// down -z with y up.
    pub fn view(&self) -> DMat4 {
        let f = (self.target - self.eye).normalize();
        let s = f.cross(self.up).normalize();
        let u = s.cross(f);
        DMat4::from_cols(
            DVec4::new(s.x, u.x, -f.x, 0.0),
            DVec4::new(s.y, u.y, -f.y, 0.0),
            DVec4::new(s.z, u.z, -f.z, 0.0),
            DVec4::new(-s.dot(self.eye), -u.dot(self.eye), f.dot(self.eye), 1.0),
        )
    }

    /// The projection matrix for a viewport of aspect `width / height`.
    pub fn projection(&self, aspect: f64) -> DMat4 {
        match self.projection {
            Projection::Perspective {
                fov_y_deg,
                near,
                far,
            } => {
                // gluPerspective: f = cot(fov_y / 2).
                let f = 1.0 / (fov_y_deg.to_radians() / 2.0).tan();
                let depth = near - far;
                DMat4::from_cols(
                    DVec4::new(f / aspect, 0.0, 0.0, 0.0),
                    DVec4::new(0.0, f, 0.0, 0.0),
                    DVec4::new(0.0, 0.0, (far + near) / depth, -1.0),
                    DVec4::new(0.0, 0.0, 2.0 * far * near / depth, 0.0),
                )
            }
            Projection::Orthographic { height, near, far } => {
                // glOrtho(-r, r, -t, t, near, far) with t = height / 2.
                let t = height / 2.0;
                let r = t * aspect;
                DMat4::from_cols(
                    DVec4::new(1.0 / r, 0.0, 0.0, 0.0),
                    DVec4::new(0.0, 1.0 / t, 0.0, 0.0),
                    DVec4::new(0.0, 0.0, -2.0 / (far - near), 0.0),
                    DVec4::new(0.0, 0.0, -(far + near) / (far - near), 1.0),
                )
            }
        }
    }
}

/// The viewport: `x = (x_ndc + 1) / 2 * width`, `y = (1 - y_ndc) / 2 * height`,
/// in pixels, unsnapped.
pub fn viewport(ndc: DVec3, width: u16, height: u16) -> DVec2 {
    DVec2::new(
        (ndc.x + 1.0) / 2.0 * f64::from(width),
        (1.0 - ndc.y) / 2.0 * f64::from(height),
    )
}

/// The unrounded depth `(z_ndc + 1) / 2 * 65535`.
pub fn depth(z_ndc: f64) -> f64 {
    (z_ndc + 1.0) / 2.0 * 65535.0
}

/// A vertex's 16-bit Z: [`depth`] rounded half up, saturated to
/// `0..=65535`.
///
/// Near-plane clipping keeps `z_ndc >= -1`; the far plane is not clipped,
/// so a vertex beyond it (of a triangle that crosses it) saturates at 65535
/// (see [`crate::oracle3d`], "Rules where the contract is silent").
pub fn vertex_z(z_ndc: f64) -> u16 {
    // The clamp keeps the value in u16's range before the cast.
    round_half_up(depth(z_ndc)).clamp(0.0, 65535.0) as u16
}
