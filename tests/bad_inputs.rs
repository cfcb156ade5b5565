//! The bad-input catalogue: a table of hostile or messy inputs run through the built
//! binary (`impasto render`), one row per case.
//!
//! Every case asserts the exit code (2: bad input, found before anything is written),
//! a phrase of the message, whether an output file exists afterwards (never, for a
//! refused input), and that the run ended within [`TIME_BOUND`]. Every child runs under
//! `prlimit --as` ([`MEMORY_BOUND`], or [`BUDGET_MEMORY_BOUND`] for the resource-budget
//! cases), so a regression that allocates without limit fails here instead of taking
//! the machine down.
//!
//! Classes: `[impasto]` and `[canvas.grain]` ranges, camera poses and the other scene
//! tables (all checked in preflight, with the key path); the resource budget
//! (`--max-particles`, `--max-memory`, `--threads`); the OBJ reader's tolerant and strict
//! cases (docs/getting-started.md); command-line options; messages (`replay`, OS errors,
//! output folders).

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Longest any case may run.
const TIME_BOUND: Duration = Duration::from_secs(30);
/// Address-space limit of every child, bytes.
const MEMORY_BOUND: u64 = 4 << 30;
/// Address-space limit of the resource-budget cases, bytes: a refusal allocates nothing
/// large.
const BUDGET_MEMORY_BOUND: u64 = 1 << 30;

/// A quad of side 2 in the plane z = 0 (area 4).
const QUAD: &str = "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3\nf 1 3 4\n";

/// One case of the table.
struct Case {
    name: &'static str,
    /// Extra files next to the scene (`mesh.obj` is [`QUAD`] unless given here).
    files: Vec<(&'static str, Vec<u8>)>,
    /// The scene file's text.
    scene: String,
    /// The command and its first arguments. Default `render scene.toml`.
    command: Vec<&'static str>,
    /// Arguments after the command.
    args: Vec<&'static str>,
    /// Expected exit code.
    code: i32,
    /// A phrase the message (stderr) must contain.
    phrase: &'static str,
    /// The phrase must appear exactly once (an OS error is not printed twice).
    once: bool,
    /// Whether a frame must be written (tolerant cases) or must not (refusals).
    writes: bool,
    /// Run under the tighter budget memory bound.
    budget: bool,
}

/// The scene, with `camera` as the `[camera]` table body, `object` appended to the
/// object table and `extra` appended at the end (further tables).
fn scene(camera: &str, object: &str, extra: &str) -> String {
    format!(
        "seed = 3\noutput = \"out/f.####.png\"\n[canvas]\nwidth = 64\nheight = 48\n\
         [frames]\nstart = 1\nend = 1\n[camera]\n{camera}\n\
         [[objects]]\nname = \"quad\"\nmesh = \"mesh.obj\"\nbrush = \"stamp\"\ndensity = 20\n\
         width = {{ mean = 0.1 }}\nlength = {{ mean = 0.2 }}\n{object}\n{extra}\n"
    )
}

const CAM: &str = "position = [0, 0, 4]";

/// [`scene`] on a 6000×6000 canvas: within the pixel limit, but its frame canvas (1.1
/// GiB of pigment alone) and preview raster do not fit under [`BUDGET_MEMORY_BOUND`].
fn big_canvas() -> String {
    scene(CAM, "", "")
        .replace("width = 64\n", "width = 6000\n")
        .replace("height = 48\n", "height = 6000\n")
}

/// A one-triangle glTF file whose node is `Tri`: `extra` goes before `"scene"`, `mode`
/// is the primitive mode, `uri` the buffer's (a data URI of the three positions).
fn tri_gltf(extra: &str, mode: u32, uri: &str) -> Vec<u8> {
    format!(
        r#"{{"asset":{{"version":"2.0"}},{extra}"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{{"name":"Tri","mesh":0}}],"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"mode":{mode}}}]}}],"accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[-1,-1,0],"max":[1,1,0]}}],"bufferViews":[{{"buffer":0,"byteLength":36}}],"buffers":[{{"byteLength":36,"uri":"{uri}"}}]}}"#
    )
    .into_bytes()
}

/// The triangle's positions as a data URI.
const TRI_URI: &str =
    "data:application/octet-stream;base64,AACAvwAAgL8AAAAAAACAPwAAgL8AAAAAAAAAAAAAgD8AAAAA";

/// A glTF object (`tri.gltf`, node `node`) refused, or rendered when `code` is 0.
fn gltf(name: &'static str, file: Vec<u8>, node: &str, code: i32, phrase: &'static str) -> Case {
    Case {
        files: vec![("tri.gltf", file)],
        code,
        writes: code == 0,
        ..refuse(
            name,
            scene(CAM, "", "").replace(
                "mesh = \"mesh.obj\"",
                &format!("gltf = \"tri.gltf\"\nnode = \"{node}\""),
            ),
            phrase,
        )
    }
}

/// A refusal: exit 2, nothing written.
fn refuse(name: &'static str, scene: String, phrase: &'static str) -> Case {
    Case {
        name,
        files: Vec::new(),
        scene,
        command: vec!["render", "scene.toml"],
        args: Vec::new(),
        code: 2,
        phrase,
        once: false,
        writes: false,
        budget: false,
    }
}

/// A scene refused for one `extra` table.
fn table(name: &'static str, extra: &str, phrase: &'static str) -> Case {
    refuse(name, scene(CAM, "", extra), phrase)
}

/// A camera refused.
fn camera(name: &'static str, cam: &str, phrase: &'static str) -> Case {
    refuse(name, scene(cam, "", ""), phrase)
}

/// A mesh refused (`obj` as `mesh.obj`).
fn mesh(name: &'static str, obj: &[u8], phrase: &'static str) -> Case {
    Case {
        files: vec![("mesh.obj", obj.to_vec())],
        ..refuse(name, scene(CAM, "", ""), phrase)
    }
}

/// A messy mesh that renders, with a warning.
fn tolerated(
    name: &'static str,
    files: Vec<(&'static str, Vec<u8>)>,
    phrase: &'static str,
) -> Case {
    Case {
        files,
        code: 0,
        writes: true,
        ..refuse(name, scene(CAM, "", ""), phrase)
    }
}

/// Options refused on the standard scene.
fn option(name: &'static str, args: &[&'static str], phrase: &'static str) -> Case {
    Case {
        args: args.to_vec(),
        ..refuse(name, scene(CAM, "", ""), phrase)
    }
}

/// `impasto replay rec.txt -o out/rec.png` of `script`, with `args` after it.
fn replay(
    name: &'static str,
    script: &[u8],
    args: &[&'static str],
    code: i32,
    phrase: &'static str,
) -> Case {
    Case {
        files: vec![("rec.txt", script.to_vec())],
        command: vec!["replay", "rec.txt", "-o", "out/rec.png"],
        args: args.to_vec(),
        code,
        writes: code == 0,
        ..refuse(name, String::new(), phrase)
    }
}

/// A resource-budget refusal, under the tight memory bound.
fn budget(name: &'static str, c: Case) -> Case {
    Case {
        name,
        budget: true,
        ..c
    }
}

fn cases() -> Vec<Case> {
    let quad = |extra: &str| format!("{QUAD}{extra}");
    vec![
        // [impasto]: every key's range, in preflight (docs/farm.md: exit 2).
        table("impasto elevation 0", "[impasto]\nelevation_deg = 0", "impasto.elevation_deg = 0"),
        table("impasto elevation 91", "[impasto]\nelevation_deg = 91", "impasto.elevation_deg = 91"),
        table("impasto strength NaN", "[impasto]\nstrength = nan", "impasto.strength = NaN"),
        table("impasto strength negative", "[impasto]\nstrength = -1", "impasto.strength = -1"),
        table("impasto grain_strength negative", "[impasto]\ngrain_strength = -0.5", "impasto.grain_strength"),
        table("impasto azimuth infinite", "[impasto]\nazimuth_deg = inf", "impasto.azimuth_deg"),
        table("impasto light_color negative", "[impasto]\nlight_color = [1, -1, 1]", "impasto.light_color = -1"),
        table("impasto ambient negative", "[impasto]\nambient = -1", "impasto.ambient = -1"),
        table("impasto diffuse NaN", "[impasto]\ndiffuse = nan", "impasto.diffuse"),
        table("impasto specular negative", "[impasto]\nspecular = -0.1", "impasto.specular"),
        table("impasto gloss below 1", "[impasto]\ngloss = 0.5", "impasto.gloss = 0.5"),
        table("impasto relief_smoothing 9", "[impasto]\nrelief_smoothing = 9", "impasto.relief_smoothing = 9"),
        table("impasto unknown kernel", "[impasto]\nkernel = \"prewitt\"", "prewitt"),
        table("impasto unknown key", "[impasto]\nshine = 1", "unknown field `shine`"),
        table(
            "impasto problems reported together",
            "[impasto]\nelevation_deg = 0\nstrength = nan\nambient = -1",
            "3 problems found before rendering",
        ),
        // [canvas.grain]: documented ranges.
        table("grain scale 0", "[canvas.grain]\nscale = 0", "canvas.grain.scale: 0 px is outside [1, 256]"),
        table("grain scale 300", "[canvas.grain]\nscale = 300", "canvas.grain.scale: 300"),
        table("grain scale NaN", "[canvas.grain]\nscale = nan", "canvas.grain.scale: NaN"),
        table("grain strength 5", "[canvas.grain]\nstrength = 5", "canvas.grain.strength: 5 is outside [0, 1]"),
        table("grain strength negative", "[canvas.grain]\nstrength = -0.1", "canvas.grain.strength"),
        table("grain unknown kind", "[canvas.grain]\nkind = \"burlap\"", "burlap"),
        table("grain unknown key", "[canvas.grain]\nsize = 3", "unknown field `size`"),
        table(
            "grain and impasto together",
            "[canvas.grain]\nscale = 0\n[impasto]\ngloss = 0",
            "2 problems found before rendering",
        ),
        // The camera: a pose with no view basis.
        camera("camera at its look_at", "position = [0, 0, 0]", "camera.look_at: [0.0, 0.0, 0.0] is the camera position"),
        camera("camera up parallel", "position = [0, 0, 4]\nup = [0, 0, 1]", "camera.up: [0.0, 0.0, 1.0] is zero or parallel"),
        camera("camera up zero", "position = [0, 0, 4]\nup = [0, 0, 0]", "camera.up"),
        camera(
            "camera key at its look_at",
            "[[camera.keys]]\nframe = 1\nposition = [0, 0, 4]\n[[camera.keys]]\nframe = 2\nposition = [0, 0, 0]",
            "camera.keys[1].look_at",
        ),
        camera(
            "camera key up parallel",
            "[[camera.keys]]\nframe = 1\nposition = [0, 3, 0]\nup = [0, 1, 0]",
            "camera.keys[0].up",
        ),
        Case {
            args: vec!["--frames", "1-3"],
            scene: scene(
                "interpolation = \"linear\"\n[[camera.keys]]\nframe = 1\nposition = [0, 0, 4]\n[[camera.keys]]\nframe = 3\nposition = [0, 0, -4]",
                "",
                "",
            )
            .replace("end = 1", "end = 3"),
            ..camera(
                "keyed camera through its look_at",
                "interpolation = \"linear\"\n[[camera.keys]]\nframe = 1\nposition = [0, 0, 4]\n[[camera.keys]]\nframe = 3\nposition = [0, 0, -4]",
                "at frame 2",
            )
        },
        Case {
            scene: scene(
                "up = [1, 0, 0]\n[camera.orbit]\nradius = 4\nstart_angle = 0\ndegrees_per_frame = 90",
                "",
                "",
            )
            .replace("end = 1", "end = 2"),
            ..camera(
                "orbit up parallel",
                "up = [1, 0, 0]\n[camera.orbit]\nradius = 4\nstart_angle = 0\ndegrees_per_frame = 90",
                "at frame 2; choose an up vector across the view",
            )
        },
        camera("camera fov 0", "position = [0, 0, 4]\nfov = 0", "camera.fov"),
        camera("camera near 0", "position = [0, 0, 4]\nnear = 0", "camera.near"),
        camera("camera position NaN", "position = [nan, 0, 4]", "camera.position"),
        camera("camera orbit radius 0", "[camera.orbit]\nradius = 0", "camera.orbit.radius"),
        // The other tables.
        table("light zero direction", "[[lights]]\nkind = \"directional\"\ndirection = [0, 0, 0]", "lights[0].direction"),
        table("light negative intensity", "[[lights]]\nkind = \"point\"\nintensity = -1", "lights[0].intensity"),
        table("render stroke_points 1", "[render]\nstroke_points = 1", "render.stroke_points"),
        table("render ambient 9", "[render]\nambient = 9", "render.ambient"),
        refuse(
            "canvas width 0",
            scene(CAM, "", "").replace("width = 64", "width = 0"),
            "canvas.width: 0 px",
        ),
        refuse(
            "canvas over the pixel limit",
            scene(CAM, "", "").replace("width = 64\nheight = 48", "width = 16384\nheight = 16384"),
            "exceeds the limit",
        ),
        refuse(
            "frames end before start",
            scene(CAM, "", "").replace("end = 1", "end = 0"),
            "frames: end 0 is before start 1",
        ),
        refuse(
            "frames fps 0",
            scene(CAM, "", "").replace("end = 1", "end = 1\nfps = 0"),
            "frames.fps",
        ),
        refuse(
            "unknown top-level key",
            format!("colour = 1\n{}", scene(CAM, "", "")),
            "unknown field `colour`",
        ),
        refuse("unknown brush", scene(CAM, "", "").replace("\"stamp\"", "\"crayon\""), "crayon"),
        refuse("negative density", scene(CAM, "", "").replace("density = 20", "density = -1"), "density"),
        refuse(
            "missing mesh",
            scene(CAM, "", "").replace("mesh.obj", "nothere.obj"),
            "nothere.obj",
        ),
        refuse(
            "color_source texture without UVs",
            scene(CAM, "color_source = \"texture\"", ""),
            "has no texture coordinates",
        ),
        // Options.
        option("bad frame list", &["--frames", "1-x"], "--frames"),
        option("tile size 0", &["--tile-size", "0"], "--tile-size: 0 is out of range"),
        option("unknown brush model", &["--brush-model", "crayon"], "unknown brush model `crayon`"),
        option("zero threads", &["--threads", "0"], "--threads: must be at least 1"),
        Case {
            scene: scene(CAM, "", "").replace("end = 1", "end = 2"),
            ..option("frames without a frame field", &["--frames", "1-2", "-o", "out/one.png"], "has no frame field")
        },
        option("frames outside the scene's range", &["--frames", "1-3"], "--frames: frame 2 and 1 more are outside the scene's frames 1-1"),
        option("unknown max-memory unit", &["--max-memory", "4X"], "unknown unit `X`"),
        option("zero max-memory", &["--max-memory", "0"], "must be a positive size"),
        Case {
            code: 0,
            writes: true,
            ..option("absurd thread count capped", &["--threads", "10000"], "warning: --threads 10000 is more than 4 per core")
        },
        // The resource budget: refused before anything large is allocated.
        budget(
            "density 1e9",
            refuse("", scene(CAM, "", "").replace("density = 20", "density = 1e9"), "4.0 G particles"),
        ),
        budget(
            "one huge triangle",
            mesh("", b"v -1e6 -1e6 0\nv 1e6 -1e6 0\nv 0 1e6 0\nf 1 2 3\n", "raise --max-particles"),
        ),
        budget(
            "max-particles below the estimate",
            option("", &["--max-particles", "10"], "about 80 particles (object `quad`: 80), over the limit of 10"),
        ),
        budget(
            "max-memory below the estimate",
            option("", &["--max-memory", "100K"], "over the memory limit of 100 KiB (--max-memory)"),
        ),
        // A budget set above what the process may map: the frame canvas's reservation
        // fails and says so (exit 2, nothing written) instead of aborting.
        budget(
            "max-memory above the address space",
            Case {
                args: vec!["--max-memory", "100G"],
                ..refuse(
                    "",
                    big_canvas(),
                    "cannot allocate the frame canvas pigment (1.1 GiB): out of memory",
                )
            },
        ),
        // The preview applies the budget before it starts, and reserves its raster.
        budget(
            "preview over the memory budget",
            Case {
                command: vec!["preview", "scene.toml"],
                args: vec!["-o", "out/p.png"],
                ..refuse(
                    "",
                    big_canvas(),
                    "(80 particles, a 6000×6000 canvas), over the memory limit of",
                )
            },
        ),
        budget(
            "preview raster above the address space",
            Case {
                command: vec!["preview", "scene.toml"],
                args: vec!["-o", "out/p.png", "--max-memory", "100G"],
                ..refuse(
                    "",
                    big_canvas(),
                    "cannot allocate the preview raster",
                )
            },
        ),
        budget(
            "preview over the particle budget",
            Case {
                command: vec!["preview", "scene.toml"],
                args: vec!["-o", "out/p.png", "--max-particles", "10"],
                ..option("", &[], "about 80 particles (object `quad`: 80), over the limit of 10")
            },
        ),
        // So does export-painter (strokes and script text, no canvas).
        budget(
            "export-painter over the particle budget",
            Case {
                command: vec!["export-painter", "scene.toml"],
                args: vec!["--frames", "1", "--out", "out/s.####.txt", "--max-particles", "10"],
                ..option("", &[], "over the limit of 10; lower the objects' density or raise --max-particles")
            },
        ),
        budget(
            "export-painter over the memory budget",
            Case {
                command: vec!["export-painter", "scene.toml"],
                args: vec!["--frames", "1", "--out", "out/s.####.txt", "--max-memory", "100K"],
                ..option("", &[], "budget: exporting a frame needs about")
            },
        ),
        budget(
            "export-painter density 1e9",
            Case {
                command: vec!["export-painter", "scene.toml"],
                args: vec!["--frames", "1", "--out", "out/s.####.txt"],
                ..refuse("", scene(CAM, "", "").replace("density = 20", "density = 1e9"), "4.0 G particles")
            },
        ),
        budget(
            "address-space limit",
            refuse("", scene(CAM, "", "").replace("density = 20", "density = 2e7"), "(the address-space limit (ulimit -v))"),
        ),
        budget(
            "painter new_3 over the memory budget",
            Case {
                files: vec![(
                    "rec.txt",
                    b"variant \"Painter Brushes\" \"F-X\" \"Big Wet Luscious\"\nnew_3 \"a\" width 16384 height 16384\nstroke_start\npnt x 1 y 1\nstroke_end\n".to_vec(),
                )],
                command: vec!["replay", "rec.txt", "-o", "out/rec.png"],
                ..refuse("", String::new(), "budget: the new_3 canvas 16384×16384 needs about 37.0 GiB")
            },
        ),
        // Messages.
        Case {
            once: true,
            ..refuse(
                "OS error printed once",
                scene(CAM, "", "").replace("mesh.obj", "nothere.obj"),
                "(os error 2)",
            )
        },
        replay("replay negative new_3 width", b"new_3 \"a\" width -5 height 10\n", &[], 2, "new_3 width -5 is out of range: expected 1 to 16384 pixels"),
        replay(
            "replay lenient oversized new_3",
            b"new_3 \"a\" width 20000 height 10\nstroke_start\npnt x 1 y 1\nstroke_end\n",
            &["--lenient"],
            2,
            "the recording's `new_3` at line 1 was skipped (new_3 width 20000 is too large",
        ),
        replay(
            "replay lenient skip is warned",
            b"new_3 \"a\" width 20 height 10\nstroke_start\npnt x 1 y abc\npnt x 2 y 2\nstroke_end\n",
            &["--lenient"],
            0,
            "warning: rec.txt: line 3, column 11: skipped",
        ),
        replay(
            "replay without a variant",
            b"new_3 \"a\" width 20 height 10\nstroke_start\npnt x 1 y 1\nstroke_end\n",
            &["--verbose"],
            0,
            "variant (none: the recording has no `variant` command)",
        ),
        Case {
            code: 0,
            writes: true,
            ..option("stats into a missing folder", &["--stats", "out/deep/stats.json"], "")
        },
        Case {
            files: vec![("bad.png", b"\x89PNG\r\n\x1a\nGARBAGE\xff\xfe".to_vec())],
            command: vec!["compare", "bad.png", "bad.png", "--diff", "out/d/diff.png"],
            ..refuse("corrupt PNG message is printable", String::new(), "ChunkType { type: AGE\\u{ff}")
        },
        // OBJ files: tolerant where real files are messy...
        tolerated("CR-only line ends", vec![("mesh.obj", QUAD.replace('\n', "\r").into_bytes())], ""),
        tolerated("CRLF line ends", vec![("mesh.obj", QUAD.replace('\n', "\r\n").into_bytes())], ""),
        tolerated("Latin-1 comment", vec![("mesh.obj", [b"# caf\xe9 export\n".as_slice(), QUAD.as_bytes()].concat())], ""),
        tolerated("missing mtllib", vec![("mesh.obj", format!("mtllib gone.mtl\n{QUAD}").into_bytes())], "gone.mtl not found"),
        tolerated(
            "missing texture not needed",
            vec![
                ("mesh.obj", format!("mtllib m.mtl\nusemtl red\n{QUAD}").into_bytes()),
                ("m.mtl", b"newmtl red\nKd 1 0 0\nmap_Kd gone.png\n".to_vec()),
            ],
            "gone.png not found",
        ),
        tolerated("polyline skipped", vec![("mesh.obj", quad("l 1 2 3\n").into_bytes())], "line 7: `l` (polyline) element skipped"),
        tolerated("point skipped", vec![("mesh.obj", quad("p 1\n").into_bytes())], "line 7: `p` (point) element skipped"),
        tolerated("two-vertex face skipped", vec![("mesh.obj", quad("f 1 2\n").into_bytes())], "line 7: face with 2 vertices skipped"),
        // ...and strict where they are wrong.
        mesh("vertex at 1e30", b"v -1 -1 0\nv 1e30 -1 0\nv 1 1 0\nf 1 2 3\n", "line 2: vertex position component 1 is 1e30"),
        mesh("vertex NaN", b"v -1 -1 0\nv nan -1 0\nv 1 1 0\nf 1 2 3\n", "line 2"),
        mesh("face index out of range", b"v -1 -1 0\nv 1 -1 0\nv 1 1 0\nf 1 2 4\n", "line 4"),
        mesh("not UTF-8 outside comments", &[QUAD.as_bytes(), b"g caf\xe9\n"].concat(), "line 7: byte 6 is not UTF-8"),
        mesh("only lines", b"v 0 0 0\nv 1 0 0\nl 1 2\n", "contains no faces"),
        mesh("empty mesh", b"", "contains no faces"),
        // glTF objects: the same rules, end to end (tests/gltf.rs has the reader's own).
        gltf("glTF triangle renders", tri_gltf("", 4, TRI_URI), "Tri", 0, ""),
        gltf("glTF missing buffer", tri_gltf("", 4, "gone.bin"), "Tri", 2, "gone.bin"),
        gltf(
            "glTF required unsupported extension",
            tri_gltf(
                r#""extensionsUsed":["KHR_draco_mesh_compression"],"extensionsRequired":["KHR_draco_mesh_compression"],"#,
                4,
                TRI_URI,
            ),
            "Tri",
            2,
            "requires extension `KHR_draco_mesh_compression`",
        ),
        gltf("glTF lines primitive", tri_gltf("", 1, TRI_URI), "Tri", 2, "impasto paints triangles only"),
        gltf("glTF missing node", tri_gltf("", 4, TRI_URI), "Nope", 2, "Nope"),
        gltf("glTF not JSON", b"{\"asset\": ".to_vec(), "Tri", 2, "tri.gltf"),
    ]
}

/// Runs `case` in a fresh folder; returns a description of what went wrong, if anything.
fn run(case: &Case) -> Result<(), String> {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("mesh.obj"), QUAD).unwrap();
    for (name, bytes) in &case.files {
        std::fs::write(dir.path().join(name), bytes).unwrap();
    }
    std::fs::write(dir.path().join("scene.toml"), &case.scene).unwrap();
    let bound = if case.budget {
        BUDGET_MEMORY_BOUND
    } else {
        MEMORY_BOUND
    };
    let mut cmd = Command::new("prlimit");
    cmd.arg(format!("--as={bound}"))
        .arg("--")
        .arg(env!("CARGO_BIN_EXE_impasto"))
        .args(&case.command)
        .args(&case.args)
        .current_dir(dir.path())
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    let start = Instant::now();
    let mut child = cmd
        .spawn()
        .map_err(|e| format!("cannot run prlimit: {e}"))?;
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if start.elapsed() > TIME_BOUND {
            child.kill().ok();
            child.wait().ok();
            return Err(format!("still running after {TIME_BOUND:?}"));
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let elapsed = start.elapsed();
    let mut err = String::new();
    std::io::Read::read_to_string(child.stderr.as_mut().unwrap(), &mut err).ok();
    let mut why = Vec::new();
    if status.code() != Some(case.code) {
        why.push(format!("exit {:?}, expected {}", status.code(), case.code));
    }
    if !err.contains(case.phrase) {
        why.push(format!("message lacks `{}`", case.phrase));
    }
    if case.once && err.matches(case.phrase).count() != 1 {
        why.push(format!("`{}` appears more than once", case.phrase));
    }
    if err.contains("panicked") {
        why.push("panicked".into());
    }
    let written = files_under(&dir.path().join("out"));
    if case.writes && written.is_empty() {
        why.push("no frame was written".into());
    }
    if !case.writes && !written.is_empty() {
        why.push(format!("output left behind: {written:?}"));
    }
    if why.is_empty() {
        eprintln!("ok   {:<40} exit {} in {elapsed:.2?}", case.name, case.code);
        Ok(())
    } else {
        Err(format!("{}\n  stderr: {}", why.join("; "), err.trim_end()))
    }
}

fn files_under(dir: &Path) -> Vec<std::path::PathBuf> {
    std::fs::read_dir(dir)
        .map(|d| d.flatten().map(|e| e.path()).collect())
        .unwrap_or_default()
}

/// Out of memory never aborts: a 3000×3000 frame rendered with the budget out of the
/// way (`--max-memory 100G`) under address-space limits from far too small to enough
/// either renders or exits 2 with an out-of-memory message and writes nothing. Which
/// allocation fails first moves with the limit: a reserved field (its name and size),
/// or one the reservations do not guard (the allocator's own message); none may abort.
#[test]
fn out_of_memory_never_aborts() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("mesh.obj"), QUAD).unwrap();
    let text = scene(CAM, "", "")
        .replace("width = 64\n", "width = 3000\n")
        .replace("height = 48\n", "height = 3000\n");
    std::fs::write(dir.path().join("scene.toml"), text).unwrap();
    let mut seen = std::collections::BTreeSet::new();
    for mib in [150u64, 300, 450, 600, 750, 900, 1000, 1100, 1400] {
        let _ = std::fs::remove_dir_all(dir.path().join("out"));
        let out = Command::new("prlimit")
            .arg(format!("--as={}", mib << 20))
            .arg("--")
            .arg(env!("CARGO_BIN_EXE_impasto"))
            .args(["render", "scene.toml", "--max-memory", "100G", "-q"])
            .current_dir(dir.path())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        let written = files_under(&dir.path().join("out"));
        match out.status.code() {
            Some(0) => assert!(!written.is_empty(), "{mib} MiB: exit 0 but no frame"),
            Some(2) => {
                assert!(err.contains("out of memory"), "{mib} MiB: {err}");
                assert!(
                    written.is_empty(),
                    "{mib} MiB: output left behind: {written:?}"
                );
                seen.insert(if err.contains("cannot allocate the") {
                    "reserved"
                } else {
                    "allocator"
                });
            }
            c => panic!("{mib} MiB: exit {c:?} (a signal: an abort?): {err}"),
        }
    }
    assert!(
        seen.contains("reserved"),
        "no limit was low enough to refuse a field"
    );
}

#[test]
fn bad_input_catalogue() {
    if Command::new("prlimit").arg("--version").output().is_err() {
        panic!("prlimit (util-linux) is needed to bound the children's memory");
    }
    let cases = cases();
    assert!(cases.len() >= 60, "only {} cases", cases.len());
    let mut names = std::collections::BTreeSet::new();
    let failures: Vec<String> = cases
        .iter()
        .inspect(|c| assert!(names.insert(c.name), "duplicate case `{}`", c.name))
        .filter_map(|c| run(c).err().map(|e| format!("{}: {e}", c.name)))
        .collect();
    assert!(
        failures.is_empty(),
        "{} of {} cases failed:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}
