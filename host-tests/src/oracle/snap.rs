//! Snapping to the subpixel grid and the guard band, in f64.

use glam::DVec2;

use super::Config;

/// `v` rounded to the nearest multiple of `2^-s` pixel, ties towards
/// positive infinity: `floor(v * 2^s + 1/2) / 2^s`.
///
/// Exact in f64 for I16F16 inputs: `v * 2^s` is a multiple of `2^(s-16)`
/// below `2^23`, so the scaling, the half added and the floor lose nothing.
pub fn snap(v: f64, s: u32) -> f64 {
    let scale = f64::from(1u32 << s);
    (v * scale + 0.5).floor() / scale
}

/// Both coordinates of `p` snapped with [`snap`].
pub fn snap_vertex(p: DVec2, s: u32) -> DVec2 {
    DVec2::new(snap(p.x, s), snap(p.y, s))
}

/// Half the guard band's side in pixels, `2^(14 - S)`.
fn half_side(s: u32) -> f64 {
    f64::from(1u32 << (14 - s))
}

/// Whether the snapped point `p` lies in the guard band:
/// `-2^(14-S) <= x - floor(W/2) < 2^(14-S)`, and the same for y with `H`.
pub fn guard_band(p: DVec2, cfg: &Config) -> bool {
    let g = half_side(cfg.subpixel_bits);
    let inside = |v: f64, size: u16| {
        let rel = v - f64::from(size / 2);
        -g <= rel && rel < g
    };
    inside(p.x, cfg.width) && inside(p.y, cfg.height)
}

/// Whether the target is small enough for the guard band:
/// `ceil(W/2) <= 2^(14-S)` and `ceil(H/2) <= 2^(14-S)`.
pub fn target_fits(cfg: &Config) -> bool {
    let g = half_side(cfg.subpixel_bits);
    let fits = |size: u16| f64::from(size.div_ceil(2)) <= g;
    fits(cfg.width) && fits(cfg.height)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn snaps_to_nearest_with_ties_up() {
        assert_eq!(snap(1.0, 4), 1.0);
        assert_eq!(snap(1.03125, 4), 1.0625);
        assert_eq!(snap(1.03125 - 1.0 / 65536.0, 4), 1.0);
        assert_eq!(snap(-1.03125, 4), -1.0);
        assert_eq!(snap(-1.03125 - 1.0 / 65536.0, 4), -1.0625);
        assert_eq!(snap(0.5 / 256.0, 8), 1.0 / 256.0);
    }

    #[test]
    fn guard_band_is_half_open_around_the_center() {
        let cfg = Config {
            subpixel_bits: 4,
            width: 33,
            height: 17,
        };
        // cx = 16, cy = 8, band 1024 pixels.
        assert!(guard_band(DVec2::new(16.0 - 1024.0, 8.0), &cfg));
        assert!(!guard_band(DVec2::new(16.0 - 1024.0 - 0.0625, 8.0), &cfg));
        assert!(guard_band(
            DVec2::new(16.0 + 1024.0 - 0.0625, 8.0 + 1024.0 - 0.0625),
            &cfg
        ));
        assert!(!guard_band(DVec2::new(16.0, 8.0 + 1024.0), &cfg));
    }

    #[test]
    fn target_size_limit() {
        let cfg = |w, h, s| Config {
            subpixel_bits: s,
            width: w,
            height: h,
        };
        assert!(target_fits(&cfg(2048, 2048, 4)));
        assert!(!target_fits(&cfg(2049, 16, 4)));
        assert!(target_fits(&cfg(128, 128, 8)));
        assert!(!target_fits(&cfg(128, 129, 8)));
    }
}
