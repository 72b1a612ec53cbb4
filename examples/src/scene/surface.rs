//! The mesh kinds the core's generators make ([`fixel::surface`]):
//! `sphere`, `cylinder`, `cone`, `torus` and `teapot`, each checked against
//! the key that holds the value before the generator runs.

use fixel::fixed::types::{I16F16, I2F30};
use fixel::mesh::MAX_VERTICES;
use fixel::surface::{
    average_normals_scratch, cone, cone_counts, cylinder, cylinder_counts, teapot, teapot_counts,
    torus, torus_counts, uv_sphere, uv_sphere_counts, Counts, MeshBuf, SurfaceError, MAX_LENGTH,
    TEAPOT_MAX_SEGMENTS,
};

use super::file3d::{ConeFile, CylinderFile, NormalsFile, SphereFile, TeapotFile, TorusFile};
use super::SceneError;
use crate::mesh::{position, MeshData, AXES};

/// The largest radius, height or torus `major + minor`: the core's
/// [`MAX_LENGTH`], `2^14`.
pub const MAX_SIZE: f64 = 16384.0;

/// A length of a surface: positive and at most [`MAX_SIZE`], rounded to
/// the nearest `I16F16` (and still positive).
fn length(path: &str, x: f64, what: &str) -> Result<I16F16, SceneError> {
    match position(x) {
        Some(v) if x > 0.0 && v > I16F16::ZERO && v <= MAX_LENGTH => Ok(v),
        _ => Err(SceneError::new(
            path,
            format!("{what} must be positive and at most {MAX_SIZE} (2^14), found {x}"),
        )),
    }
}

/// A count of at least `min`, as the core's `u16`.
fn count(path: &str, n: u32, min: u32) -> Result<u16, SceneError> {
    if n < min {
        return Err(SceneError::new(
            path,
            format!("must be at least {min}, found {n}"),
        ));
    }
    // Counts beyond u16 make far more than MAX_VERTICES vertices; the
    // message says so.
    u16::try_from(n).map_err(|_| {
        SceneError::new(
            path,
            format!("{n} is too many: a mesh has at most {MAX_VERTICES} vertices"),
        )
    })
}

/// Refuses a surface of more vertices than a mesh indexes; `formula`
/// spells out how the count is made.
fn budget(path: &str, counts: Counts, formula: &str) -> Result<(), SceneError> {
    if counts.vertices > MAX_VERTICES {
        return Err(SceneError::new(
            path,
            format!(
                "{formula} = {} vertices, at most {MAX_VERTICES} allowed",
                counts.vertices
            ),
        ));
    }
    Ok(())
}

/// Runs a generator into storage of `counts` and keeps what it wrote; with
/// `averaged`, replaces the generator's normals by the core's area-weighted
/// averages ([`average_normals_scratch`]).
fn generate(
    path: &str,
    counts: Counts,
    averaged: bool,
    run: impl FnOnce(MeshBuf<'_>) -> Result<Counts, SurfaceError>,
) -> Result<MeshData, SceneError> {
    let mut positions = vec![[I16F16::ZERO; 3]; counts.vertices];
    let mut normals = vec![[I2F30::ZERO; 3]; counts.vertices];
    let mut indices = vec![[0u16; 3]; counts.triangles];
    let wrote = run(MeshBuf {
        positions: &mut positions,
        normals: &mut normals,
        indices: &mut indices,
    })
    // Every parameter was checked above: the core's message is a last
    // resort.
    .map_err(|e| SceneError::new(path, e.to_string()))?;
    positions.truncate(wrote.vertices);
    normals.truncate(wrote.vertices);
    indices.truncate(wrote.triangles);
    if averaged {
        let mut scratch = vec![[0i128; 3]; positions.len()];
        average_normals_scratch(&positions, &indices, &mut scratch, &mut normals)
            .map_err(|e| SceneError::new(path, e.to_string()))?;
    }
    Ok(MeshData {
        positions,
        normals,
        indices,
    })
}

/// Whether `normals` asks for averaged ones; `"analytic"` (the default) is
/// what the generator computes.
fn averaged(normals: Option<NormalsFile>) -> bool {
    matches!(normals, Some(NormalsFile::Averaged))
}

/// `sphere`: [`uv_sphere`] about the origin, then moved to `center`.
pub(super) fn sphere(
    path: &str,
    s: SphereFile,
    normals: Option<NormalsFile>,
) -> Result<MeshData, SceneError> {
    for (k, &c) in s.center.iter().enumerate() {
        if position(c).is_none() {
            return Err(SceneError::new(
                format!("{path}.center[{k}]"),
                format!(
                    "{c} is outside the range of positions (I16F16): -32768 <= {} < 32768",
                    AXES[k]
                ),
            ));
        }
    }
    let radius = length(&format!("{path}.radius"), s.radius, "the radius")?;
    let center = s.center.map(|c| position(c).unwrap_or(I16F16::ZERO));
    for (k, &c) in center.iter().enumerate() {
        // The generator's positions are within 5 LSB of +-radius (its
        // bound for radii up to 2^14): refuse a center whose sphere could
        // reach past I16F16.
        let slack = I16F16::from_bits(5);
        let reach = radius.checked_add(slack);
        let fits = reach.is_some_and(|r| c.checked_add(r).is_some() && c.checked_sub(r).is_some());
        if !fits {
            return Err(SceneError::new(
                format!("{path}.radius"),
                format!(
                    "{} reaches {} = {} .. {}, outside the range of positions (I16F16): \
                     -32768 <= {} < 32768",
                    s.radius,
                    AXES[k],
                    s.center[k] - s.radius,
                    s.center[k] + s.radius,
                    AXES[k]
                ),
            ));
        }
    }
    let stacks = count(&format!("{path}.stacks"), s.stacks, 2)?;
    let slices = count(&format!("{path}.slices"), s.slices, 3)?;
    let counts = uv_sphere_counts(stacks, slices);
    budget(
        path,
        counts,
        &format!("{stacks} stacks x {slices} slices make 2 + (stacks - 1) slices"),
    )?;
    let mut data = generate(path, counts, averaged(normals), |out| {
        uv_sphere(radius, stacks, slices, out)
    })?;
    for p in &mut data.positions {
        for k in 0..3 {
            // Checked above: within range by the generator's bound.
            p[k] = p[k].saturating_add(center[k]);
        }
    }
    Ok(data)
}

/// `cylinder`: [`cylinder`] about the y axis, from `-height/2` to
/// `height/2`.
pub(super) fn cylinder_mesh(
    path: &str,
    c: CylinderFile,
    normals: Option<NormalsFile>,
) -> Result<MeshData, SceneError> {
    let radius = length(&format!("{path}.radius"), c.radius, "the radius")?;
    let height = length(&format!("{path}.height"), c.height, "the height")?;
    let slices = count(&format!("{path}.slices"), c.slices, 3)?;
    let stacks = count(&format!("{path}.stacks"), c.stacks, 1)?;
    let counts = cylinder_counts(slices, stacks, c.caps);
    let caps = if c.caps { " + 2 (slices + 1)" } else { "" };
    budget(
        path,
        counts,
        &format!("{slices} slices x {stacks} stacks make (stacks + 1) slices{caps}"),
    )?;
    generate(path, counts, averaged(normals), |out| {
        cylinder(radius, height, slices, stacks, c.caps, out)
    })
}

/// `cone`: [`cone`] about the y axis, apex at `height/2`.
pub(super) fn cone_mesh(
    path: &str,
    c: ConeFile,
    normals: Option<NormalsFile>,
) -> Result<MeshData, SceneError> {
    let radius = length(&format!("{path}.radius"), c.radius, "the radius")?;
    let height = length(&format!("{path}.height"), c.height, "the height")?;
    let slices = count(&format!("{path}.slices"), c.slices, 3)?;
    let counts = cone_counts(slices, c.caps);
    let formula = if c.caps { "3 slices + 1" } else { "2 slices" };
    budget(path, counts, &format!("{slices} slices make {formula}"))?;
    generate(path, counts, averaged(normals), |out| {
        cone(radius, height, slices, c.caps, out)
    })
}

/// `torus`: [`torus`] about the y axis.
pub(super) fn torus_mesh(
    path: &str,
    t: TorusFile,
    normals: Option<NormalsFile>,
) -> Result<MeshData, SceneError> {
    let major = length(&format!("{path}.major"), t.major, "the major radius")?;
    let minor = length(&format!("{path}.minor"), t.minor, "the minor radius")?;
    if minor >= major {
        return Err(SceneError::new(
            format!("{path}.minor"),
            format!(
                "{} must be below major = {} (a horn or spindle torus intersects itself)",
                t.minor, t.major
            ),
        ));
    }
    if major.checked_add(minor).is_none_or(|s| s > MAX_LENGTH) {
        return Err(SceneError::new(
            format!("{path}.major"),
            format!(
                "major + minor = {} must be at most {MAX_SIZE} (2^14)",
                t.major + t.minor
            ),
        ));
    }
    let rings = count(&format!("{path}.rings"), t.rings, 3)?;
    let sides = count(&format!("{path}.sides"), t.sides, 3)?;
    let counts = torus_counts(rings, sides);
    budget(
        path,
        counts,
        &format!("{rings} rings x {sides} sides make rings sides"),
    )?;
    generate(path, counts, averaged(normals), |out| {
        torus(major, minor, rings, sides, out)
    })
}

/// `teapot`: the Utah teapot ([`teapot`]) turned y-up, `(x, y, z) -> (x, z,
/// -y)` (exact: a swap and a negation of `I16F16` values, a rotation by -90
/// degrees about x that keeps the winding): bottom at `y = 0`, the lid's
/// knob at `y = 3.15`, the spout towards +x.
pub(super) fn teapot_mesh(
    path: &str,
    t: TeapotFile,
    normals: Option<NormalsFile>,
) -> Result<MeshData, SceneError> {
    let key = format!("{path}.segments");
    let n = count(&key, t.segments, 1)?;
    if n > TEAPOT_MAX_SEGMENTS {
        return Err(SceneError::new(
            key,
            format!(
                "{n} segments make 32 (segments + 1)^2 = {} vertices, at most {MAX_VERTICES} \
                 allowed (segments <= {TEAPOT_MAX_SEGMENTS})",
                teapot_counts(n).vertices
            ),
        ));
    }
    let mut data = generate(path, teapot_counts(n), false, |out| teapot(n, out))?;
    // -y of an I16F16 from the data (|y| <= 2) cannot overflow; nor can a
    // unit normal's I2F30 component (|y| <= 1).
    for p in &mut data.positions {
        *p = [p[0], p[2], -p[1]];
    }
    for v in &mut data.normals {
        *v = [v[0], v[2], -v[1]];
    }
    if averaged(normals) {
        let mut scratch = vec![[0i128; 3]; data.positions.len()];
        average_normals_scratch(
            &data.positions,
            &data.indices,
            &mut scratch,
            &mut data.normals,
        )
        .map_err(|e| SceneError::new(path, e.to_string()))?;
    }
    Ok(data)
}
