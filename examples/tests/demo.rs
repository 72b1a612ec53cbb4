//! `fixel-demo` writes every picture it announces, as the renderer draws it,
//! and the gallery's figures.

use std::fs;
use std::path::Path;
use std::process::Command;

use fixel::Target;
use fixel_examples::gallery::{render_figure, FIGURES};
use fixel_examples::png_out::{color_png, depth_png};
use fixel_examples::render::{render, render_world, Mode};
use fixel_examples::scene::World;
use fixel_examples::showcase::showcase;

#[test]
fn the_demo_writes_the_scenes_and_the_showcase() {
    let out = std::env::temp_dir().join(format!("fixel-demo-{}", std::process::id()));
    let _ = fs::remove_dir_all(&out);
    let run = Command::new(env!("CARGO_BIN_EXE_fixel-demo"))
        .arg("--out")
        .arg(&out)
        .output()
        .expect("run fixel-demo");
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let stdout = String::from_utf8_lossy(&run.stdout);
    let mut names = Vec::new();
    for scene in [
        "design-flat",
        "design-gouraud",
        "design",
        "fan",
        "obj",
        "oled",
        "overlap",
        "reference-flat",
        "reference-gouraud",
        "reference-phong",
        "shading",
        "triangles",
        "showcase-exact",
        "showcase-fast",
    ] {
        names.push(format!("{scene}.png"));
        names.push(format!("{scene}-depth.png"));
    }
    for figure in FIGURES {
        names.push(format!("gallery/{}.png", figure.name));
    }
    let written: Vec<&str> = stdout.lines().filter(|l| l.starts_with("wrote ")).collect();
    assert_eq!(written.len(), names.len(), "{stdout}");
    for (line, name) in written.iter().zip(&names) {
        let path = out.join(name);
        assert!(
            line.starts_with(&format!("wrote {}", path.display())),
            "{line}"
        );
        assert!(path.is_file(), "{name} missing");
    }
    // The 3D scenes, in exact mode, as the library renders them.
    for name in [
        "design-flat",
        "design-gouraud",
        "design",
        "oled",
        "reference-flat",
        "reference-gouraud",
        "reference-phong",
    ] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("scenes/{name}.json"));
        let world = World::from_json(&fs::read_to_string(path).unwrap()).unwrap();
        let frame = render_world(&world, Mode::Exact).unwrap();
        assert!(
            fs::read(out.join(format!("{name}.png"))).unwrap() == color_png(&frame).unwrap(),
            "{name}.png differs"
        );
    }
    let scene = showcase();
    for mode in [Mode::Exact, Mode::Fast] {
        let frame = render(&scene, mode).unwrap();
        assert_eq!((frame.width(), frame.height()), (320, 240));
        let color = fs::read(out.join(format!("showcase-{mode}.png"))).unwrap();
        let depth = fs::read(out.join(format!("showcase-{mode}-depth.png"))).unwrap();
        assert!(
            color == color_png(&frame).unwrap(),
            "showcase-{mode}.png differs"
        );
        assert!(
            depth == depth_png(&frame).unwrap(),
            "showcase-{mode}-depth.png differs"
        );
    }
    assert!(
        stdout.contains("fast and exact modes differ in"),
        "{stdout}"
    );
    // The gallery's figures, as the library composes them.
    for figure in FIGURES {
        let frame = render_figure(figure, Mode::Exact).unwrap();
        let png = fs::read(out.join(format!("gallery/{}.png", figure.name))).unwrap();
        assert!(
            png == color_png(&frame).unwrap(),
            "{}.png differs",
            figure.name
        );
    }
    assert!(
        stdout.contains("highlight: peak specular (red, 0..=255): highlight-gouraud-208 0,"),
        "{stdout}"
    );
    let _ = fs::remove_dir_all(Path::new(&out));
}
