//! `metrics.json` and `metrics.md`: the sweep's rows as data and as
//! tables.

use std::fmt::Write as _;

use fixel_host_tests::mach::Row;
use fixel_host_tests::report::write::significant;

use crate::sweep::exponents;

/// `metrics.json`: every row, pretty-printed.
pub fn json(rows: &[Row]) -> serde_json::Result<String> {
    let mut text = serde_json::to_string_pretty(rows)?;
    text.push('\n');
    Ok(text)
}

/// A number with 3 significant digits, `-` where none was measured.
pub fn number(v: Option<f64>) -> String {
    v.map_or_else(|| "-".to_owned(), |v| significant(v, 3))
}

/// One Markdown table row.
fn line(out: &mut String, cells: &[String]) {
    out.push('|');
    for c in cells {
        let _ = write!(out, " {c} |");
    }
    out.push('\n');
}

/// A table's header and alignment row; numbers from column `first_number`
/// on, aligned right.
fn header(out: &mut String, names: &[&str], first_number: usize) {
    line(
        out,
        &names.iter().map(|n| (*n).to_owned()).collect::<Vec<_>>(),
    );
    let rule: Vec<String> = (0..names.len())
        .map(|i| if i < first_number { "---" } else { "---:" }.to_owned())
        .collect();
    line(out, &rule);
}

/// `metrics.md`: the cylinder's rows, then the sphere's, one table per
/// exponent.
pub fn markdown(rows: &[Row], turns: u32) -> String {
    let mut out = String::from("# Mach bands and lost highlights\n\n");
    out.push_str(
        "Mach-band strength: the mean LoG response (sigma 3) at the polygon edges of the \
         core's frame, above its surround, in 8-bit steps a pixel squared, weighted by the \
         edges' length (`mach_mean`), and the strongest edge's (`mach_max`); on the sphere, \
         of the same sphere grey, without the specular term and lit from the front (the same \
         at every n). Highlight lost: the f64 oracle's per-pixel Phong peak of the red \
         (specular) channel minus the frame's peak, in 8-bit steps. Each row is the mean \
         over the orientations. Numbers to 3 significant digits.\n",
    );
    let _ = writeln!(
        out,
        "\n## Cylinder, Mach bands (mean over {turns} orientations)\n"
    );
    header(
        &mut out,
        &[
            "Slices",
            "Triangles",
            "Method",
            "Mach mean",
            "Mach max",
            "Edge samples",
        ],
        3,
    );
    for r in rows.iter().filter(|r| r.surface == "cylinder") {
        line(
            &mut out,
            &[&mach_cells(r)[..], &[r.edge_samples.to_string()]].concat(),
        );
    }
    for n in exponents(rows) {
        let _ = writeln!(
            out,
            "\n## Sphere, n = {n} (mean over {turns} orientations)\n"
        );
        header(
            &mut out,
            &[
                "Stacks",
                "Triangles",
                "Method",
                "Mach mean",
                "Mach max",
                "Reference peak",
                "Peak",
                "Highlight lost",
            ],
            3,
        );
        for r in rows.iter().filter(|r| r.surface == "sphere" && r.n == n) {
            line(
                &mut out,
                &[
                    &mach_cells(r)[..],
                    &[
                        number(r.reference_peak),
                        number(r.peak),
                        number(r.highlight_lost),
                    ],
                ]
                .concat(),
            );
        }
    }
    out
}

/// The cells every table starts a row with: level, triangles, method and
/// the Mach-band strength.
fn mach_cells(r: &Row) -> [String; 5] {
    [
        r.level.to_string(),
        r.triangles.to_string(),
        r.method.to_owned(),
        number(r.mach_mean),
        number(r.mach_max),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(surface: &'static str, level: u32, n: u32, method: &'static str, mach: f64) -> Row {
        let sphere = surface == "sphere";
        Row {
            surface,
            level,
            triangles: 2 * level as usize,
            n,
            method,
            mach_mean: Some(mach),
            mach_max: Some(mach * 2.0),
            edge_samples: 100,
            reference_peak: sphere.then_some(229.0149),
            peak: sphere.then_some(201.0),
            highlight_lost: sphere.then_some(28.0149),
        }
    }

    #[test]
    fn markdown_tables() {
        let rows = [
            row("cylinder", 6, 1, "flat", 12.3456),
            row("cylinder", 6, 1, "phong", 0.0012345),
            row("sphere", 4, 128, "gouraud", 1.0),
            row("sphere", 4, 8, "gouraud", 0.5),
        ];
        let md = markdown(&rows, 8);
        assert!(
            md.contains(
                "| Slices | Triangles | Method | Mach mean | Mach max | Edge samples |\n\
             | --- | --- | --- | ---: | ---: | ---: |\n\
             | 6 | 12 | flat | 12.3 | 24.7 | 100 |\n\
             | 6 | 12 | phong | 0.00123 | 0.00247 | 100 |\n"
            ),
            "{md}"
        );
        // One table per exponent, in increasing order.
        let n8 = md
            .find("## Sphere, n = 8 (mean over 8 orientations)")
            .unwrap();
        let n128 = md.find("## Sphere, n = 128").unwrap();
        assert!(n8 < n128);
        assert!(md.contains("| 4 | 8 | gouraud | 0.500 | 1.00 | 229 | 201 | 28.0 |\n"));
        assert_eq!(number(None), "-");
    }

    #[test]
    fn json_holds_every_row() {
        let rows = [
            row("cylinder", 6, 1, "flat", 1.5),
            row("sphere", 4, 8, "phong", 0.25),
        ];
        let v: serde_json::Value = serde_json::from_str(&json(&rows).unwrap()).unwrap();
        let a = v.as_array().unwrap();
        assert_eq!(a.len(), 2);
        assert_eq!(a[0].as_object().unwrap().len(), 11);
        assert_eq!(a[0]["mach_mean"], 1.5);
        assert!(a[0]["peak"].is_null());
        assert_eq!(a[1]["method"], "phong");
    }
}
