//! The `fixel-footprint` report: exact byte counts, JSON, exit codes and the
//! reading of `arm-none-eabi-size -A` output.

use std::process::Command;

use fixel::pipeline::RowSpan;
use fixel_examples::footprint::{
    footprint, grouped, parse_args, parse_size_a, run, ArgError, Config, ConfigError, Flash,
    FlashError, SIZES,
};

const BIN: &str = env!("CARGO_BIN_EXE_fixel-footprint");

/// `arm-none-eabi-size -A` of the firmware (`examples/cortex-m`, thumbv6m
/// release build), captured so that the reading is tested on every host.
const SIZE_A_SAMPLE: &str = "\
/tmp/target-fw/thumbv6m-none-eabi/release/fixel-cortex-m  :
section              size        addr
.vector_table         192           0
.text              167624         192
.rodata              7108      167816
.data                   0   536870912
.gnu.sgstubs            0      174944
.bss                    8   536870912
.uninit                 0   536870920
.debug_abbrev       23061           0
.debug_info        424203           0
.debug_aranges      11888           0
.debug_ranges      172664           0
.debug_str         767505           0
.comment               74           0
.ARM.attributes        44           0
.debug_frame        45268           0
.debug_line        456328           0
Total             2075967


";

/// The reference sphere in RAM: 482 x (12 + 12) + 960 x 6 bytes.
const SPHERE_MESH: u64 = 482 * 24 + 960 * 6;

#[test]
fn core_type_sizes_are_the_documented_ones() {
    assert_eq!(SIZES.rgbaz, 6);
    assert_eq!(SIZES.rgba, 4);
    assert_eq!(SIZES.position, 12);
    assert_eq!(SIZES.normal, 12);
    assert_eq!(SIZES.triangle, 6);
    assert_eq!(SIZES.row_span, std::mem::size_of::<RowSpan>());
    assert_eq!(SIZES.row_span, 4);
    assert_eq!(
        SIZES.vertex_slot,
        std::mem::size_of::<fixel::pipeline::VertexSlot>()
    );
}

#[test]
fn full_frame_320x240_is_460800_bytes() {
    let f = footprint(&Config::new(320, 240)).unwrap();
    assert_eq!(f.frame, 460_800);
    assert_eq!(f.front, 0);
    assert_eq!(f.cache, 0);
    assert_eq!(f.mesh, SPHERE_MESH);
    assert_eq!(f.mesh, 17_328);
    let lights = std::mem::size_of::<fixel::light::Lights<1>>() as u64;
    assert_eq!(f.lights, lights);
    assert_eq!(f.total, 460_800 + 17_328 + lights);
}

#[test]
fn band_320x16_is_30720_bytes_and_options_add_up() {
    let c = Config {
        band: Some(16),
        cache: true,
        double_buffer: true,
        ..Config::new(320, 240)
    };
    let f = footprint(&c).unwrap();
    assert_eq!(f.frame, 30_720);
    // The front plane covers the whole frame, 4 bytes a pixel.
    assert_eq!(f.front, 307_200);
    assert_eq!(f.cache, 482 * SIZES.vertex_slot as u64);
    assert_eq!(f.bins, 0);
    assert_eq!(f.total, f.frame + f.front + f.cache + f.mesh + f.lights);
    let flash = footprint(&Config {
        mesh_in_flash: true,
        ..c
    })
    .unwrap();
    assert_eq!(flash.mesh, 0);
    let flat = footprint(&Config {
        normals: false,
        ..c
    })
    .unwrap();
    assert_eq!(flat.mesh, 482 * 12 + 960 * 6);
}

/// The micro:bit's reference scene, as its firmware draws it: 320 x 240 in
/// 1-row bands, binned, the mesh in flash.
const MICROBIT: Config = Config {
    band: Some(1),
    bins: true,
    mesh_in_flash: true,
    ..Config::new(320, 240)
};

#[test]
fn row_bins_are_one_row_span_a_triangle() {
    let c = MICROBIT;
    let f = footprint(&c).unwrap();
    assert_eq!(f.frame, 320 * 6);
    assert_eq!(f.bins, 960 * std::mem::size_of::<RowSpan>() as u64);
    assert_eq!(f.bins, 3_840);
    assert_eq!(f.cache, 0);
    assert_eq!(f.mesh, 0);
    let lights = std::mem::size_of::<fixel::light::Lights<1>>() as u64;
    assert_eq!(f.total, 1_920 + 3_840 + lights);
    // The bins follow the triangle count, not the vertices or the band.
    let other = footprint(&Config {
        triangles: 100,
        vertices: 7,
        band: Some(16),
        ..c
    })
    .unwrap();
    assert_eq!(other.bins, 100 * std::mem::size_of::<RowSpan>() as u64);
    // And cost nothing when off.
    let off = footprint(&Config { bins: false, ..c }).unwrap();
    assert_eq!(off.bins, 0);
    assert_eq!(off.total, f.total - f.bins);
}

#[test]
fn row_bins_need_bands() {
    assert_eq!(
        footprint(&Config {
            bins: true,
            ..Config::new(320, 240)
        }),
        Err(ConfigError::BinsWithoutBand)
    );
    assert_eq!(
        parse_args(["--width", "320", "--height", "240", "--bins"]),
        Err(ArgError::NeedsBand("--bins"))
    );
    assert_eq!(parse_args(["--bins"]), Err(ArgError::NeedsBand("--bins")));
    let out = run(["--width", "320", "--height", "240", "--bins"]);
    assert_eq!(out.code, 2);
    assert!(out.stdout.is_empty());
    assert!(
        out.stderr
            .starts_with("fixel-footprint: --bins needs --band (row bins serve bands only)\n"),
        "{}",
        out.stderr
    );
    assert!(out.stderr.contains("usage: fixel-footprint"));
    let ok = parse_args(["--width", "320", "--height", "240", "--band", "2", "--bins"]).unwrap();
    assert!(ok.configs[0].bins);
}

#[test]
fn bad_configurations_are_refused() {
    let c = Config::new(320, 240);
    let band = |band| {
        footprint(&Config {
            band: Some(band),
            ..c
        })
    };
    assert_eq!(
        band(0),
        Err(ConfigError::Band {
            band: 0,
            height: 240
        })
    );
    assert_eq!(
        band(241),
        Err(ConfigError::Band {
            band: 241,
            height: 240
        })
    );
    assert!(band(240).is_ok());
    assert_eq!(
        footprint(&Config { lights: 17, ..c }),
        Err(ConfigError::Lights(17))
    );
    assert_eq!(
        footprint(&Config {
            vertices: 65_537,
            ..c
        }),
        Err(ConfigError::Vertices(65_537))
    );
    assert_eq!(
        footprint(&Config { width: 0, ..c }),
        Err(ConfigError::EmptyTarget)
    );
}

#[test]
fn default_run_prints_the_documented_table() {
    let out = Command::new(BIN).output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8(out.stdout).unwrap();
    let rows: Vec<&str> = text.lines().filter(|l| l.starts_with("| ")).collect();
    // A header and 3 sizes x (2 renderings x 2 cache settings + 1 binned).
    assert_eq!(rows.len(), 16, "{text}");
    assert!(text.contains("RowSpan 4,"));
    assert!(
        text.contains("| 320 x 240 | full frame | 1 | 482 / 960 | 460,800 | - | - | - | 17,328 |")
    );
    assert!(
        text.contains("| 320 x 240 | 16-row bands | 1 | 482 / 960 | 30,720 | - | - | - | 17,328 |")
    );
    assert!(text.contains(
        "| 320 x 240 | 1-row bands, binned | 1 | 482 / 960, in flash | 1,920 | - | - | 3,840 | 0 |"
    ));
    assert!(text.contains(
        "| 128 x 64 | 1-row bands, binned | 1 | 482 / 960, in flash | 768 | - | - | 3,840 | 0 |"
    ));
    assert!(text.contains("| 128 x 64 | full frame | 1 | 482 / 960 | 49,152 |"));
    assert!(text.contains("| 240 x 240 | 16-row bands | 1 | 482 / 960 | 23,040 |"));
    assert!(text.contains("4 bytes (Rgba) a pixel"));
}

#[test]
fn json_holds_the_same_numbers() {
    let out = Command::new(BIN)
        .args(["--json", "--width", "320", "--height", "240", "--cache"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let rows = v["configurations"].as_array().unwrap();
    assert_eq!(rows.len(), 1);
    let f = footprint(&Config {
        cache: true,
        ..Config::new(320, 240)
    })
    .unwrap();
    assert_eq!(rows[0]["frame"], 460_800);
    assert_eq!(rows[0]["cache"], f.cache);
    assert_eq!(rows[0]["mesh"], 17_328);
    assert_eq!(rows[0]["lights"], f.lights);
    assert_eq!(rows[0]["total"], f.total);
    assert_eq!(rows[0]["config"]["band"], serde_json::Value::Null);
    assert_eq!(rows[0]["config"]["bins"], false);
    assert_eq!(rows[0]["bins"], 0);
    assert_eq!(v["type_sizes"]["rgbaz"], 6);
    assert_eq!(v["type_sizes"]["row_span"], 4);
    assert_eq!(v["flash"], serde_json::Value::Null);

    let band = run([
        "--json", "--width", "320", "--height", "240", "--band", "16",
    ]);
    assert_eq!(band.code, 0);
    let v: serde_json::Value = serde_json::from_str(&band.stdout).unwrap();
    assert_eq!(v["configurations"][0]["frame"], 30_720);
    assert_eq!(v["configurations"][0]["config"]["band"], 16);

    let binned = run([
        "--json",
        "--width",
        "320",
        "--height",
        "240",
        "--band",
        "1",
        "--bins",
        "--mesh-in-flash",
    ]);
    assert_eq!(binned.code, 0);
    let v: serde_json::Value = serde_json::from_str(&binned.stdout).unwrap();
    let row = &v["configurations"][0];
    let f = footprint(&MICROBIT).unwrap();
    assert_eq!(row["config"]["bins"], true);
    assert_eq!(row["bins"], 3_840);
    assert_eq!(row["frame"], 1_920);
    assert_eq!(row["mesh"], 0);
    assert_eq!(row["total"], f.total);

    let all = run(["--json"]);
    let v: serde_json::Value = serde_json::from_str(&all.stdout).unwrap();
    let frames: Vec<u64> = v["configurations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["frame"].as_u64().unwrap())
        .collect();
    assert_eq!(
        frames,
        [
            49_152, 49_152, 12_288, 12_288, 768, 345_600, 345_600, 23_040, 23_040, 1_440, 460_800,
            460_800, 30_720, 30_720, 1_920
        ]
    );
}

#[test]
fn bad_arguments_exit_2_with_usage() {
    for args in [
        &["--frobnicate"][..],
        &["--width", "320"],
        &["--height", "240"],
        &["--band", "16"],
        &["--cache"],
        &["--bins"],
        &["--width", "320", "--height", "240", "--bins"],
        &["--width", "abc", "--height", "240"],
        &["--width", "70000", "--height", "240"],
        &["--width", "320", "--height", "240", "--band", "0"],
        &["--width", "320", "--height", "240", "--band", "300"],
        &["--width", "0", "--height", "240"],
        &["--lights", "17"],
        &["--vertices", "70000"],
        &["--lights", "1", "--lights", "2"],
        &["--json", "--json"],
        &["--elf"],
    ] {
        let out = Command::new(BIN).args(args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8(out.stderr).unwrap();
        assert!(err.starts_with("fixel-footprint: "), "{args:?}: {err}");
        assert!(err.contains("usage: fixel-footprint"), "{args:?}: {err}");
        assert!(out.stdout.is_empty(), "{args:?}");
    }
}

#[test]
fn help_exits_0() {
    let out = run(["--help"]);
    assert_eq!(out.code, 0);
    assert!(out.stdout.starts_with("usage: fixel-footprint"));
}

#[test]
fn missing_elf_exits_1_with_a_message() {
    let path = "/nonexistent/fixel-cortex-m.elf";
    let out = Command::new(BIN).args(["--elf", path]).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(
        err,
        format!("fixel-footprint: firmware ELF {path} does not exist\n")
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains(&format!(
        "Flash: not measured: firmware ELF {path} does not exist."
    )));
    // The RAM report is still there.
    assert!(text.contains("460,800"));

    let json = run(["--json", "--elf", path]);
    assert_eq!(json.code, 1);
    let v: serde_json::Value = serde_json::from_str(&json.stdout).unwrap();
    assert!(v["flash"]["error"]
        .as_str()
        .unwrap()
        .contains("does not exist"));
}

#[test]
fn size_a_output_is_read() {
    let f = parse_size_a(SIZE_A_SAMPLE).unwrap();
    assert_eq!(
        f,
        Flash {
            text: 167_624,
            rodata: 7_108,
            data: 0,
            bss: 8,
        }
    );
    assert_eq!(f.flash(), 174_732);
    assert_eq!(f.static_ram(), 8);
}

#[test]
fn unreadable_size_a_output_is_an_error() {
    assert!(matches!(
        parse_size_a("section size addr\n"),
        Err(FlashError::Parse(_))
    ));
    assert!(matches!(
        parse_size_a(".text 12x 0\n"),
        Err(FlashError::Parse(_))
    ));
    assert!(matches!(
        parse_size_a(".text 1 0\n.text 2 0\n"),
        Err(FlashError::Parse(_))
    ));
    // Only .text is required.
    assert_eq!(
        parse_size_a(".text 10 0\n").unwrap(),
        Flash {
            text: 10,
            rodata: 0,
            data: 0,
            bss: 0
        }
    );
}

#[test]
fn numbers_are_grouped_by_thousands() {
    assert_eq!(grouped(0), "0");
    assert_eq!(grouped(999), "999");
    assert_eq!(grouped(1_000), "1,000");
    assert_eq!(grouped(460_800), "460,800");
    assert_eq!(grouped(1_234_567), "1,234,567");
}
