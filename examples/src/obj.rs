//! Wavefront OBJ files read into [`MeshData`], with [`tobj`].
//!
//! [`load`] triangulates every face (polygons as fans from their first
//! corner, as tobj does), merges vertices at the same position, and takes
//! the normals from the file when every face corner names one (`v//vn` or
//! `v/vt/vn`); otherwise every vertex gets the area-weighted average of the
//! normals of the faces around it, computed by the core from the `I16F16`
//! positions ([`fixel::surface::average_normals_scratch`]: exact sums,
//! within 3 LSB of `I2F30` of the normalized sum), so a file with no or
//! only some normals is smooth-shaded across every shared position. Texture coordinates, materials, groups and objects
//! are ignored (all objects of a file make one mesh).
//!
//! # Vertices
//!
//! A vertex is a distinct position (compared exactly, after parsing) when
//! the normals are averaged, and a distinct pair of position and normal when
//! they come from the file: a hard edge written with two normals at one
//! position stays hard. Positions are rounded to `I16F16`, normals
//! normalized to unit `I2F30`. Positions and normals no face uses are
//! dropped. Triangles keep the file's winding (counter-clockwise seen from
//! the front, as OBJ writes them).
//!
//! # Errors
//!
//! Each [`ObjError`] names the file; those about one line name it too:
//! a file that cannot be read ([`ObjError::NotFound`], [`ObjError::Read`]),
//! one tobj cannot parse ([`ObjError::Parse`], the line found by parsing
//! ever shorter prefixes of the file, since tobj does not report it), a
//! coordinate outside `I16F16`, a zero normal, more than
//! [`MAX_VERTICES`] vertices, or no face at all.

use std::collections::HashMap;
use std::fmt;
use std::io::{self, BufReader};
use std::path::{Path, PathBuf};

use fixel::fixed::types::{I16F16, I2F30};
use fixel::mesh::MAX_VERTICES;
use fixel::surface::average_normals_scratch;

use crate::mesh::{normalize, position, F64Mesh, MeshData, AXES};

/// Why an OBJ file could not be loaded.
#[derive(Clone, Debug, PartialEq)]
pub enum ObjError {
    /// The file does not exist.
    NotFound {
        /// The path as given.
        path: PathBuf,
    },
    /// The file exists but cannot be read as text.
    Read {
        /// The path as given.
        path: PathBuf,
        /// The system's message.
        message: String,
    },
    /// tobj refuses the file.
    Parse {
        /// The path as given.
        path: PathBuf,
        /// The first line (from 1) at which the file's prefix fails to
        /// parse, when one does (errors found only at the end of the file
        /// have none).
        line: Option<usize>,
        /// tobj's error.
        error: tobj::LoadError,
    },
    /// A coordinate of a `v` line is outside `I16F16` (or not finite).
    Coordinate {
        /// The path as given.
        path: PathBuf,
        /// The line, from 1.
        line: usize,
        /// The axis, 0 to 2 for x, y, z.
        axis: usize,
        /// The value.
        value: f64,
    },
    /// A normal of the file is zero, or the faces around a vertex have no
    /// area or cancel, so its averaged normal is zero.
    ZeroNormal {
        /// The path as given.
        path: PathBuf,
        /// The position of the vertex.
        position: [f64; 3],
        /// Whether the normal is the file's (`true`) or averaged.
        from_file: bool,
    },
    /// More vertices than a mesh indexes.
    TooManyVertices {
        /// The path as given.
        path: PathBuf,
        /// The vertices after merging.
        count: usize,
    },
    /// [`Normals::File`] asks for the file's normals, but a face corner
    /// names none.
    NoNormals {
        /// The path as given.
        path: PathBuf,
    },
    /// The file has no face.
    NoFaces {
        /// The path as given.
        path: PathBuf,
    },
}

impl ObjError {
    /// The path of the file the error is about.
    pub fn path(&self) -> &Path {
        match self {
            Self::NotFound { path }
            | Self::Read { path, .. }
            | Self::Parse { path, .. }
            | Self::Coordinate { path, .. }
            | Self::ZeroNormal { path, .. }
            | Self::TooManyVertices { path, .. }
            | Self::NoNormals { path }
            | Self::NoFaces { path } => path,
        }
    }
}

impl fmt::Display for ObjError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let path = self.path().display();
        match self {
            Self::NotFound { .. } => write!(f, "`{path}`: no such file"),
            Self::Read { message, .. } => write!(f, "cannot read `{path}`: {message}"),
            Self::Parse { line, error, .. } => match line {
                Some(line) => write!(f, "`{path}`, line {line}: {error}"),
                None => write!(f, "`{path}`: {error}"),
            },
            Self::Coordinate {
                line, axis, value, ..
            } => write!(
                f,
                "`{path}`, line {line}: {} = {value} is outside the range of positions \
                 (I16F16): -32768 <= {} < 32768",
                AXES[*axis], AXES[*axis]
            ),
            Self::ZeroNormal {
                position,
                from_file: true,
                ..
            } => write!(f, "`{path}`: a zero normal at the vertex {position:?}"),
            Self::ZeroNormal { position, .. } => write!(
                f,
                "`{path}`: the averaged normal at the vertex {position:?} is zero (the faces \
                 around it have no area or cancel); give normals in the file"
            ),
            Self::TooManyVertices { count, .. } => write!(
                f,
                "`{path}`: {count} vertices, at most {MAX_VERTICES} allowed"
            ),
            Self::NoNormals { .. } => write!(
                f,
                "`{path}`: not every face corner names a normal (`v//vn` or `v/vt/vn`)"
            ),
            Self::NoFaces { .. } => write!(f, "`{path}`: no faces"),
        }
    }
}

impl std::error::Error for ObjError {}

/// Which normals [`load_with`] gives the vertices.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Normals {
    /// The file's when every face corner names one, else averaged.
    #[default]
    FileOrAveraged,
    /// The file's; [`ObjError::NoNormals`] when a face corner names none.
    File,
    /// Averaged, whatever the file gives.
    Averaged,
}

/// Loads an OBJ file: the file's normals when every face corner names
/// one, else averaged normals (see the [module docs](self)).
///
/// ```
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/octahedron.obj");
/// let mesh = fixel_examples::obj::load(path)?;
/// assert_eq!((mesh.positions.len(), mesh.indices.len()), (6, 8));
/// # Ok::<(), fixel_examples::obj::ObjError>(())
/// ```
///
/// # Errors
///
/// See [`ObjError`].
pub fn load(path: impl AsRef<Path>) -> Result<MeshData, ObjError> {
    load_with(path, Normals::FileOrAveraged)
}

/// Loads an OBJ file with the normals chosen by `normals`.
///
/// # Errors
///
/// See [`ObjError`].
pub fn load_with(path: impl AsRef<Path>, normals: Normals) -> Result<MeshData, ObjError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| match e.kind() {
        io::ErrorKind::NotFound => ObjError::NotFound { path: path.into() },
        _ => ObjError::Read {
            path: path.into(),
            message: e.to_string(),
        },
    })?;
    parse(&text, path, normals)
}

/// What tobj is asked for: triangles, each model's own indices for
/// positions and normals (merged across models here), no points or lines.
const OPTIONS: tobj::LoadOptions = tobj::LoadOptions {
    single_index: false,
    triangulate: true,
    ignore_points: true,
    ignore_lines: true,
};

fn tobj_load(text: &str) -> tobj::LoadResult {
    // Materials are ignored: a missing `mtllib` file is not an error.
    tobj::load_obj_buf(&mut BufReader::new(text.as_bytes()), &OPTIONS, |_| {
        Err(tobj::LoadError::OpenFileFailed)
    })
}

/// The first line whose prefix of the file fails to parse, by bisection
/// over the line count (a prefix that fails stays failing as lines are
/// added, for the errors of single lines).
fn error_line(text: &str) -> Option<usize> {
    let ends: Vec<usize> = text
        .match_indices('\n')
        .map(|(i, _)| i + 1)
        .chain((!text.ends_with('\n')).then_some(text.len()))
        .collect();
    let fails = |lines: usize| tobj_load(&text[..ends[lines - 1]]).is_err();
    let (mut lo, mut hi) = (1, ends.len());
    if ends.is_empty() || !fails(hi) {
        return None;
    }
    while lo < hi {
        let mid = lo + (hi - lo) / 2;
        if fails(mid) {
            hi = mid;
        } else {
            lo = mid + 1;
        }
    }
    Some(lo)
}

/// The lines of the file as OBJ reads them: `#` starts a comment.
fn statements(text: &str) -> impl Iterator<Item = (usize, Vec<&str>)> {
    text.lines().enumerate().map(|(i, line)| {
        let line = line.split('#').next().unwrap_or_default();
        (i + 1, line.split_whitespace().collect())
    })
}

/// Checks what tobj does not report by line: every `v` coordinate in
/// `I16F16`. Returns whether every face corner names a normal.
fn scan(text: &str, path: &Path) -> Result<bool, ObjError> {
    let mut all_normals = true;
    for (line, words) in statements(text) {
        match words.first() {
            Some(&"v") => {
                // `v x y z [w]`: tobj divides by w when it is given alone
                // (with three more numbers they are a color).
                let numbers: Option<Vec<f64>> =
                    words.iter().skip(1).map(|w| w.parse().ok()).collect();
                // Words that are not numbers are tobj's to report.
                let Some(numbers) = numbers else { continue };
                let w = match numbers.len() {
                    4 if numbers[3] != 0.0 => numbers[3],
                    _ => 1.0,
                };
                for (axis, &c) in numbers.iter().take(3).enumerate() {
                    let value = c / w;
                    if position(value).is_none() {
                        return Err(ObjError::Coordinate {
                            path: path.into(),
                            line,
                            axis,
                            value,
                        });
                    }
                }
            }
            Some(&"f") => {
                all_normals &= words
                    .iter()
                    .skip(1)
                    .all(|corner| corner.split('/').nth(2).is_some_and(|n| !n.is_empty()));
            }
            _ => {}
        }
    }
    Ok(all_normals)
}

/// `x` as exact bits, so positions are merged only when equal.
fn key(p: [f64; 3]) -> [u64; 3] {
    p.map(f64::to_bits)
}

fn parse(text: &str, path: &Path, normals: Normals) -> Result<MeshData, ObjError> {
    let all_normals = scan(text, path)?;
    let (models, _materials) = tobj_load(text).map_err(|error| ObjError::Parse {
        path: path.into(),
        line: error_line(text),
        error,
    })?;
    let file_normals = match normals {
        Normals::Averaged => false,
        Normals::FileOrAveraged => all_normals,
        Normals::File if all_normals => true,
        Normals::File => return Err(ObjError::NoNormals { path: path.into() }),
    };
    let mut positions: Vec<[f64; 3]> = Vec::new();
    let mut given: Vec<[f64; 3]> = Vec::new();
    let mut indices: Vec<[u32; 3]> = Vec::new();
    let mut vertices: HashMap<([u64; 3], [u64; 3]), u32> = HashMap::new();
    for model in &models {
        let m = &model.mesh;
        let triple = |v: &[f64], i: u32| {
            let i = 3 * i as usize;
            [v[i], v[i + 1], v[i + 2]]
        };
        let mut corners = Vec::with_capacity(3);
        for (k, &pi) in m.indices.iter().enumerate() {
            let p = triple(&m.positions, pi);
            let n = if file_normals {
                // Every corner names a normal: tobj gives one index a corner.
                triple(&m.normals, m.normal_indices[k])
            } else {
                [0.0; 3]
            };
            let next = positions.len();
            let index = *vertices.entry((key(p), key(n))).or_insert_with(|| {
                positions.push(p);
                given.push(n);
                next as u32
            });
            corners.push(index);
            if corners.len() == 3 {
                indices.push([corners[0], corners[1], corners[2]]);
                corners.clear();
            }
        }
    }
    if indices.is_empty() {
        return Err(ObjError::NoFaces { path: path.into() });
    }
    if positions.len() > MAX_VERTICES {
        return Err(ObjError::TooManyVertices {
            path: path.into(),
            count: positions.len(),
        });
    }
    if file_normals {
        if let Some((&p, _)) = positions
            .iter()
            .zip(&given)
            .find(|(_, n)| normalize(**n).is_none())
        {
            return Err(ObjError::ZeroNormal {
                path: path.into(),
                position: p,
                from_file: true,
            });
        }
        let mesh = F64Mesh {
            positions,
            normals: given,
            indices,
        };
        // Positions were checked line by line, normals and the count above,
        // and every index is below the count: the conversion cannot fail.
        return MeshData::from_f64(&mesh).map_err(|e| ObjError::Read {
            path: path.into(),
            message: e.to_string(),
        });
    }
    averaged(path, &positions, &indices)
}

/// The mesh with the core's area-weighted normals
/// ([`fixel::surface::average_normals_scratch`]: exact sums of the
/// fixed-point face normals, normalized within 3 LSB of `I2F30`).
fn averaged(
    path: &Path,
    positions: &[[f64; 3]],
    indices: &[[u32; 3]],
) -> Result<MeshData, ObjError> {
    // Every coordinate was checked by `scan`, and there are at most
    // MAX_VERTICES positions, so every index fits u16.
    let fixed: Vec<[I16F16; 3]> = positions
        .iter()
        .map(|p| p.map(|c| position(c).unwrap_or(I16F16::ZERO)))
        .collect();
    let narrow: Vec<[u16; 3]> = indices
        .iter()
        .map(|t| t.map(|i| u16::try_from(i).unwrap_or(u16::MAX)))
        .collect();
    let mut scratch = vec![[0i128; 3]; fixed.len()];
    let mut normals = vec![[I2F30::ZERO; 3]; fixed.len()];
    average_normals_scratch(&fixed, &narrow, &mut scratch, &mut normals).map_err(|e| {
        ObjError::Read {
            path: path.into(),
            message: e.to_string(),
        }
    })?;
    // Every vertex is in a triangle: a zero normal is one whose faces have
    // no area or cancel.
    if let Some(k) = normals.iter().position(|n| *n == [I2F30::ZERO; 3]) {
        return Err(ObjError::ZeroNormal {
            path: path.into(),
            position: positions[k],
            from_file: false,
        });
    }
    Ok(MeshData {
        positions: fixed,
        normals,
        indices: narrow,
    })
}
