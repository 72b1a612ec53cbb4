//! Meshes that tile a polygon: grids, fans, strips. Each keeps its outer
//! boundary so the pixels it must cover can be found from the outline alone.
//!
//! Shared vertices are stored once and indexed, so neighbouring triangles
//! see bit-identical coordinates, as a real mesh gives them.

use std::f64::consts::PI;

use fixel::fixed::types::I16F16;
use rand::Rng;
use rand_pcg::Pcg64;

/// A vertex position in pixels, as the rasterizer takes it.
pub type Point = (I16F16, I16F16);

/// Triangles over shared vertices, and the polygon they tile.
#[derive(Clone, Debug)]
pub struct Mesh {
    /// What the mesh is, for failure messages.
    pub name: String,
    /// The vertices.
    pub points: Vec<Point>,
    /// The triangles, as indices into `points`.
    pub tris: Vec<[usize; 3]>,
    /// The outer boundary, indices into `points` in order around it
    /// (either orientation), closed implicitly.
    pub outline: Vec<usize>,
}

/// `(x, y)` rounded to the nearest `I16F16`, as the host side converts.
pub fn at(x: f64, y: f64) -> Point {
    (I16F16::from_num(x), I16F16::from_num(y))
}

/// Uniform in `-r..=r` (`0` for `r == 0`).
fn jitter(rng: &mut Pcg64, r: f64) -> f64 {
    if r > 0.0 {
        rng.random_range(-r..=r)
    } else {
        0.0
    }
}

/// How each grid cell is split into two triangles.
#[derive(Clone, Copy, Debug)]
pub enum Diagonals {
    /// Every cell from its top-left to its bottom-right corner.
    Same,
    /// Alternating like a checkerboard.
    Alternate,
    /// Chosen at random per cell.
    Random,
}

/// A grid of `cols x rows` cells of `cell` pixels from `origin`, each vertex
/// moved by up to `jitter` of a cell on each axis.
#[derive(Clone, Copy, Debug)]
pub struct Grid {
    /// The top-left vertex before jitter, in pixels.
    pub origin: (f64, f64),
    /// Cell width and height in pixels.
    pub cell: (f64, f64),
    /// Cells across.
    pub cols: usize,
    /// Cells down.
    pub rows: usize,
    /// Largest vertex move on each axis, as a fraction of the cell: below
    /// 1/4, every cell stays convex (the cross product at a corner is at
    /// least `(1 - 2r)^2 - (2r)^2 = 1 - 4r` cell areas), so either diagonal
    /// splits it into two triangles that tile it.
    pub jitter: f64,
    /// How cells are split.
    pub diagonals: Diagonals,
}

impl Grid {
    /// The mesh, drawing jitter and diagonals from `rng`.
    pub fn mesh(&self, name: &str, rng: &mut Pcg64) -> Mesh {
        assert!(self.jitter < 0.25, "jitter {} can fold a cell", self.jitter);
        let (nx, ny) = (self.cols + 1, self.rows + 1);
        let (jx, jy) = (self.jitter * self.cell.0, self.jitter * self.cell.1);
        let mut points = Vec::with_capacity(nx * ny);
        for r in 0..ny {
            for c in 0..nx {
                let x = self.origin.0 + c as f64 * self.cell.0 + jitter(rng, jx);
                let y = self.origin.1 + r as f64 * self.cell.1 + jitter(rng, jy);
                points.push(at(x, y));
            }
        }
        let id = |c: usize, r: usize| r * nx + c;
        let mut tris = Vec::with_capacity(2 * self.cols * self.rows);
        for r in 0..self.rows {
            for c in 0..self.cols {
                let (a, b, cc, d) = (id(c, r), id(c + 1, r), id(c + 1, r + 1), id(c, r + 1));
                let main = match self.diagonals {
                    Diagonals::Same => true,
                    Diagonals::Alternate => (r + c) % 2 == 0,
                    Diagonals::Random => rng.random_bool(0.5),
                };
                if main {
                    tris.extend([[a, b, cc], [a, cc, d]]);
                } else {
                    tris.extend([[a, b, d], [b, cc, d]]);
                }
            }
        }
        let mut outline = Vec::new();
        outline.extend((0..self.cols).map(|c| id(c, 0)));
        outline.extend((0..self.rows).map(|r| id(self.cols, r)));
        outline.extend((1..=self.cols).rev().map(|c| id(c, self.rows)));
        outline.extend((1..=self.rows).rev().map(|r| id(0, r)));
        Mesh {
            name: name.to_owned(),
            points,
            tris,
            outline,
        }
    }
}

/// A fan of triangles `(center, ring[k], ring[k + 1])` closing around
/// `center`; `ring` must run around the center in angular order with steps
/// below half a turn, so the fan tiles the star-shaped polygon `ring`.
pub fn fan(name: &str, center: Point, ring: &[Point]) -> Mesh {
    let n = ring.len();
    let mut points = vec![center];
    points.extend_from_slice(ring);
    Mesh {
        name: name.to_owned(),
        points,
        tris: (0..n).map(|k| [0, 1 + k, 1 + (k + 1) % n]).collect(),
        outline: (1..=n).collect(),
    }
}

/// A fan from the first corner of a convex polygon:
/// `(p[0], p[k], p[k + 1])` for `k` in `1..n - 1`.
pub fn corner_fan(name: &str, polygon: &[Point]) -> Mesh {
    let n = polygon.len();
    Mesh {
        name: name.to_owned(),
        points: polygon.to_vec(),
        tris: (1..n - 1).map(|k| [0, k, k + 1]).collect(),
        outline: (0..n).collect(),
    }
}

/// `n` points around `center` at radii in `r` and angles `k / n` of a turn
/// (plus `phase`), each angle moved by up to `angle_jitter` of a step.
pub fn ring(
    rng: &mut Pcg64,
    center: (f64, f64),
    n: usize,
    r: (f64, f64),
    phase: f64,
    angle_jitter: f64,
) -> Vec<Point> {
    assert!(
        angle_jitter < 0.5,
        "steps must stay below half a turn and in order"
    );
    let step = 2.0 * PI / n as f64;
    (0..n)
        .map(|k| {
            let a = phase + step * (k as f64 + jitter(rng, angle_jitter));
            let radius = if r.0 < r.1 {
                rng.random_range(r.0..r.1)
            } else {
                r.0
            };
            at(center.0 + radius * a.cos(), center.1 + radius * a.sin())
        })
        .collect()
}

/// A triangle strip: triangle `k` is `(v[k], v[k + 1], v[k + 2])`, so its
/// windings alternate. The even vertices run along one side, the odd ones
/// along the other, so the outline is the even side forwards and the odd side
/// backwards.
pub fn strip(name: &str, points: Vec<Point>) -> Mesh {
    let n = points.len();
    assert!(n >= 3);
    let mut outline: Vec<usize> = (0..n).step_by(2).collect();
    outline.extend((1..n).step_by(2).rev());
    Mesh {
        name: name.to_owned(),
        tris: (0..n - 2).map(|k| [k, k + 1, k + 2]).collect(),
        points,
        outline,
    }
}

/// A strip along an arc of the annulus `r` around `center`, from angle `a0`
/// over `sweep` radians in `steps` steps, inner and outer vertices
/// alternating, each coordinate moved by up to `j` pixels.
pub fn arc_strip(
    rng: &mut Pcg64,
    center: (f64, f64),
    r: (f64, f64),
    (a0, sweep): (f64, f64),
    steps: usize,
    j: f64,
) -> Vec<Point> {
    let mut v = Vec::with_capacity(2 * steps + 2);
    for k in 0..=steps {
        let a = a0 + sweep * k as f64 / steps as f64;
        for radius in [r.0, r.1] {
            let x = center.0 + radius * a.cos() + jitter(rng, j);
            let y = center.1 + radius * a.sin() + jitter(rng, j);
            v.push(at(x, y));
        }
    }
    v
}

/// A zigzag strip between the rows `y = top` and `y = bottom`: top vertices
/// at `x0 + k * step`, bottom ones half a step later, each coordinate moved
/// by up to `jx` and `jy` pixels.
pub fn zigzag(
    rng: &mut Pcg64,
    (x0, step, count): (f64, f64, usize),
    (top, bottom): (f64, f64),
    (jx, jy): (f64, f64),
) -> Vec<Point> {
    (0..2 * count)
        .map(|k| {
            let x = x0 + step * (k as f64) / 2.0 + jitter(rng, jx);
            let y = if k % 2 == 0 { top } else { bottom } + jitter(rng, jy);
            at(x, y)
        })
        .collect()
}

/// `apex` followed by `n` points at angles evenly from `a0` to `a1` (radians,
/// `a1 - a0` below half a turn) around it, at radii drawn from `r`: fanned
/// from the apex with [`corner_fan`], thin triangles as long as the radius.
pub fn wedge(
    rng: &mut Pcg64,
    apex: (f64, f64),
    r: (f64, f64),
    (a0, a1): (f64, f64),
    n: usize,
) -> Vec<Point> {
    assert!(n >= 2 && (a1 - a0).abs() < PI);
    let mut v = vec![at(apex.0, apex.1)];
    v.extend((0..n).map(|k| {
        let a = a0 + (a1 - a0) * k as f64 / (n - 1) as f64;
        let radius = if r.0 < r.1 {
            rng.random_range(r.0..r.1)
        } else {
            r.0
        };
        at(apex.0 + radius * a.cos(), apex.1 + radius * a.sin())
    }));
    v
}
