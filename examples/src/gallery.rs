//! The gallery: the classic comparisons of shading methods, each figure a
//! grid of panels rendered from the scene files in `examples/scenes/gallery/`
//! and composed side by side into one picture.
//!
//! `fixel-demo` writes every figure of [`FIGURES`] to
//! `out/gallery/NAME.png`; the README shows them from `docs/gallery/`.
//! Each panel is an ordinary scene file, so `fixel-render` draws it alone.

use std::fmt;
use std::path::{Path, PathBuf};

use fixel::{Rgba, RgbaZ, Target, Z_FAR};

use crate::render::{render_world, Mode, Rendered};
use crate::scene::{AnyScene, SceneError, World};

/// One figure: rows of panels, each the stem of a scene file in
/// [`scenes_dir`].
#[derive(Clone, Copy, Debug)]
pub struct Figure {
    /// The file name without `.png`.
    pub name: &'static str,
    /// One line saying what the figure shows.
    pub caption: &'static str,
    /// The panels, row after row, left to right.
    pub rows: &'static [&'static [&'static str]],
}

/// The figures, in the order the README shows them.
pub const FIGURES: &[Figure] = &[
    Figure {
        name: "spheres",
        caption: "Flat, Gouraud and Phong shading of a UV sphere of 208 triangles \
                  (9 x 13, top) and of 960 (16 x 32, bottom), n = 32.",
        rows: &[
            &["sphere-208-flat", "sphere-208-gouraud", "sphere-208-phong"],
            &["sphere-960-flat", "sphere-960-gouraud", "sphere-960-phong"],
        ],
    },
    Figure {
        name: "highlight",
        caption: "A highlight of exponent n = 256: Gouraud on 208, 960 and 9,024 \
                  triangles, then Phong on the 208.",
        rows: &[HIGHLIGHT],
    },
    Figure {
        name: "cylinder",
        caption: "A cylinder of 10 slices lit from the side: flat facets, Gouraud's \
                  creases where the interpolated intensity changes slope at every \
                  edge, and Phong.",
        rows: &[&[
            "cylinder-10-flat",
            "cylinder-10-gouraud",
            "cylinder-10-phong",
        ]],
    },
    Figure {
        name: "teapot",
        caption: "The Utah teapot, 32 Bezier patches of 6 x 6 segments (2,304 \
                  triangles), Gouraud and Phong.",
        rows: &[&["teapot-gouraud", "teapot-phong"]],
    },
];

/// The panels of the highlight figure: Gouraud on ever finer spheres, and
/// Phong on the coarsest; their material has no red in its ambient and
/// diffuse colors, so the red channel is the specular term alone.
pub const HIGHLIGHT: &[&str] = &[
    "highlight-gouraud-208",
    "highlight-gouraud-960",
    "highlight-gouraud-9024",
    "highlight-phong-208",
];

/// Pixels between panels.
pub const GAP: u16 = 4;

/// The color between panels.
pub const GAP_COLOR: Rgba = Rgba::new(0, 0, 0, 255);

/// The directory of the gallery's scene files, `examples/scenes/gallery`.
pub fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/gallery")
}

/// Why a figure could not be made.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum GalleryError {
    /// A panel's file cannot be read.
    Read {
        /// The file.
        path: PathBuf,
        /// The system's message.
        message: String,
    },
    /// A panel's scene is refused (or is not a 3D scene).
    Scene {
        /// The file.
        path: PathBuf,
        /// Why.
        error: SceneError,
    },
    /// The panels of a row differ in height, or the figure is empty or
    /// wider or higher than a frame side (`u16`).
    Layout(String),
}

impl fmt::Display for GalleryError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Read { path, message } => {
                write!(f, "cannot read `{}`: {message}", path.display())
            }
            Self::Scene { path, error } => write!(f, "{}: {error}", path.display()),
            Self::Layout(message) => f.write_str(message),
        }
    }
}

impl std::error::Error for GalleryError {}

/// Reads the panel `name` (`scenes_dir()/NAME.json`).
///
/// # Errors
///
/// A file that cannot be read, a scene that is refused or not 3D.
pub fn panel(name: &str) -> Result<World, GalleryError> {
    let dir = scenes_dir();
    let path = dir.join(format!("{name}.json"));
    let bytes = std::fs::read(&path).map_err(|e| GalleryError::Read {
        path: path.clone(),
        message: e.to_string(),
    })?;
    match AnyScene::from_json_bytes_in(&bytes, &dir) {
        Ok(AnyScene::World(world)) => Ok(world),
        Ok(AnyScene::Screen(_)) => Err(GalleryError::Scene {
            path,
            error: SceneError::new("", "a gallery panel is a 3D scene"),
        }),
        Err(error) => Err(GalleryError::Scene { path, error }),
    }
}

/// Renders the panel `name` in `mode`.
///
/// # Errors
///
/// As [`panel`], or a scene the pipeline refuses.
pub fn render_panel(name: &str, mode: Mode) -> Result<Rendered, GalleryError> {
    let world = panel(name)?;
    render_world(&world, mode).map_err(|error| GalleryError::Scene {
        path: scenes_dir().join(format!("{name}.json")),
        error,
    })
}

/// Renders every panel of `figure` in `mode` and composes them.
///
/// # Errors
///
/// As [`render_panel`] and [`compose`].
pub fn render_figure(figure: &Figure, mode: Mode) -> Result<Rendered, GalleryError> {
    let rows = figure
        .rows
        .iter()
        .map(|row| row.iter().map(|name| render_panel(name, mode)).collect())
        .collect::<Result<Vec<Vec<_>>, _>>()?;
    compose(&rows)
}

/// Places the frames of each row side by side, the rows one below the
/// other, [`GAP`] pixels of [`GAP_COLOR`] between them (at depth
/// [`Z_FAR`]); each frame's pixels are copied exactly. Rows narrower than
/// the widest are padded on the right.
///
/// # Errors
///
/// [`GalleryError::Layout`] when a row's frames differ in height, there is
/// no frame, or the figure's width or height exceeds `u16`.
pub fn compose(rows: &[Vec<Rendered>]) -> Result<Rendered, GalleryError> {
    let layout = |m: String| GalleryError::Layout(m);
    let mut heights = Vec::new();
    let mut width = 0usize;
    for (r, row) in rows.iter().enumerate() {
        let first = row
            .first()
            .ok_or_else(|| layout(format!("row {r} is empty")))?;
        if row.iter().any(|f| f.height() != first.height()) {
            return Err(layout(format!("the panels of row {r} differ in height")));
        }
        heights.push(usize::from(first.height()));
        let w: usize = row.iter().map(|f| usize::from(f.width())).sum::<usize>()
            + usize::from(GAP) * (row.len() - 1);
        width = width.max(w);
    }
    if heights.is_empty() {
        return Err(layout("a figure needs a panel".into()));
    }
    let height = heights.iter().sum::<usize>() + usize::from(GAP) * (heights.len() - 1);
    let (Ok(w16), Ok(h16)) = (u16::try_from(width), u16::try_from(height)) else {
        return Err(layout(format!("{width} x {height} pixels is too large")));
    };
    let gap = RgbaZ {
        color: GAP_COLOR,
        z: Z_FAR,
    };
    let mut pixels = vec![gap; width * height];
    let mut top = 0;
    for (row, h) in rows.iter().zip(&heights) {
        let mut left = 0;
        for frame in row {
            for y in 0..frame.height() {
                let start = (top + usize::from(y)) * width + left;
                pixels[start..start + usize::from(frame.width())].copy_from_slice(frame.row(y));
            }
            left += usize::from(frame.width()) + usize::from(GAP);
        }
        top += h + usize::from(GAP);
    }
    Rendered::from_pixels(w16, h16, pixels).ok_or_else(|| layout("pixel count".into()))
}

/// The largest red value of the pixels a mesh covers (`z < Z_FAR`): for
/// the [`HIGHLIGHT`] panels, the peak of the specular term
/// `255 ks cos(psi)^n` (for a white light of intensity 1), as drawn.
pub fn peak_red(frame: &Rendered) -> u8 {
    frame
        .pixels()
        .iter()
        .filter(|p| p.z < Z_FAR)
        .map(|p| p.color.r)
        .max()
        .unwrap_or(0)
}
