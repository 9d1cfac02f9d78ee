//! The `grasp` binary's own behaviour: exit codes, messages, that options reach the
//! planner, warnings, and a reader that leaves early.

use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};

fn grasp() -> Command {
    Command::new(env!("CARGO_BIN_EXE_grasp"))
}

/// The workspace root.
fn root() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn example() -> String {
    root().join("objects/sphere_r50mm.grasps.json").display().to_string()
}

/// Options that cannot apply (they would change nothing) end the run with exit code 2
/// and a message naming them.
#[test]
fn options_that_cannot_apply_exit_with_a_message() {
    for (args, words) in [
        (vec!["--edges", "16"], "--edges and --convention apply to --method l1 and linf"),
        (vec!["--convention", "unit-normal"], "--edges and --convention apply to --method l1 and linf"),
        (vec!["--rel-tol", "2"], "--rel-tol must lie in (0, 1), got 2"),
        (vec!["--threads", "100000"], "--threads 100000: at most 1024"),
    ] {
        let out = grasp().args(["quality", "--input", &example()]).args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(words), "{args:?}: {err}");
        assert!(out.stdout.is_empty(), "{args:?}");
    }
    let root = root();
    let cube = root.join("objects/cube.obj").display().to_string();
    let cube_grasps = root.join("objects/cube.grasps.json").display().to_string();
    for (args, words) in [
        (vec!["quality", "--input", &example(), "--samples", "100"], "--samples set, but there is no --object"),
        (
            vec!["quality", "--input", &cube_grasps, "--object", &cube, "--density", "500"],
            "--density set, but only --tws ows+gravity uses the gravity options",
        ),
        (vec!["object", "info", &cube, "--gravity-weight", "2"], "--gravity-weight set, but object info"),
        (vec!["plan", "--object", &cube, "--table", "x"], r#"--table takes a height in m or nothing, got "x""#),
        (vec!["plan", "--object", &cube, "--table", "inf"], "table height must be finite, got inf m"),
    ] {
        let out = grasp().args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(words), "{args:?}: {err}");
    }
    let out = grasp().args(["quality", "--input", &example(), "--method", "l1", "--edges", "16"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

/// A reader that takes one line and closes the pipe (`grasp quality … | head -1`) ends the
/// run quietly: exit code 0 and nothing on stderr. The output is larger than a pipe's
/// buffer, so the writer does meet the closed pipe.
#[test]
fn a_reader_that_leaves_early_ends_the_run_quietly() {
    let contact = r#"{"point":[0,0,0.05],"normal":[0,0,1]},{"point":[0,0,-0.05],"normal":[0,0,-1]}"#;
    let grasps = vec![format!(r#"{{"contacts":[{contact}]}}"#); 5000].join(",");
    let path = std::env::temp_dir().join(format!("grasp-pipe-{}.json", std::process::id()));
    std::fs::write(&path, format!(r#"{{"mu":0.5,"grasps":[{grasps}]}}"#)).unwrap();
    let mut child = grasp()
        .args(["quality", "--input", path.to_str().unwrap(), "--threads", "1"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap()).read_line(&mut first).unwrap();
    assert!(first.contains(r#""index":0"#), "{first}");
    // The reader is dropped here: the pipe is closed with most lines unread.
    let out = child.wait_with_output().unwrap();
    std::fs::remove_file(&path).ok();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success() && err.is_empty(), "{:?}: {err}", out.status);
}

/// A file name of this test process in the temporary folder.
fn temp(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("grasp-binary-{}-{name}", std::process::id()))
}

/// Runs `grasp plan` on the bottle with `args` (300 candidates unless they say): its
/// stdout, and the plan file it wrote.
fn plan(name: &str, args: &[&str]) -> (String, serde_json::Value) {
    let bottle = root().join("objects/bottle.obj");
    let json = temp(&format!("{name}.json"));
    let out = grasp()
        .args(["plan", "--object", bottle.to_str().unwrap(), "--grasps", "1"])
        .args(["--output", json.to_str().unwrap()])
        .args(if args.contains(&"--max-candidates") { &[][..] } else { &["--max-candidates", "300"][..] })
        .args(args)
        .output()
        .unwrap();
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    let file = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    std::fs::remove_file(&json).unwrap();
    (String::from_utf8(out.stdout).unwrap(), file)
}

/// The summary table's stage rows: name, tried, CPU time in ms and µs per try.
fn stage_rows(summary: &str) -> Vec<(String, f64, f64, f64)> {
    let rows: Vec<(String, f64, f64, f64)> = summary
        .lines()
        .skip_while(|l| !l.starts_with("stage"))
        .skip(1)
        .take_while(|l| !l.trim().is_empty())
        .map(|l| {
            let f: Vec<&str> = l.split_whitespace().collect();
            assert_eq!((f.len(), f[5], f[7]), (8, "ms", "µs"), "{l}");
            (f[0].to_string(), f[1].parse().unwrap(), f[4].parse().unwrap(), f[6].parse().unwrap())
        })
        .collect();
    assert_eq!(rows.len(), 8, "{summary}");
    rows
}

/// Every `grasp plan` option reaches the planner: a bad value of each number is refused
/// naming it; the plan file records μ, γ, the threshold and the task space; `--render`
/// and `--gltf` each write their file alone; a table above the object stops every
/// candidate unless collisions are off; the uniform generator places other contacts;
/// `--better-than-human` takes the object's human grasp or the file given. The summary's
/// µs per try is its CPU time over its tries.
#[test]
fn every_plan_option_reaches_the_planner() {
    let bottle = root().join("objects/bottle.obj");
    for (arg, words) in [
        ("--mu=-1", "mu is -1"),
        ("--scale=0", "scale is 0"),
        ("--edge-distance=-1", "edge distance is -1"),
        ("--torsion=-1", "got -1 m"),
        ("--min-quality=-1", "min quality is -1"),
    ] {
        let out = grasp().args(["plan", "--object", bottle.to_str().unwrap(), arg]).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{arg}: {err}");
        assert!(err.contains(words), "{arg}: {err}");
    }
    let png = temp("plan.png");
    let args = ["--mu", "0.7", "--torsion", "0.001", "--tws", "sphere", "--min-quality", "0.001"];
    let (summary, file) = plan("options", &[&args[..], &["--render", png.to_str().unwrap()]].concat());
    assert_eq!((file["mu"].as_f64(), file["torsion"].as_f64()), (Some(0.7), Some(0.001)));
    assert_eq!(file["min_quality"].as_f64(), Some(0.001));
    let quality = &file["grasps"][0]["quality"];
    assert_eq!(quality["tws"], "sphere");
    assert!(quality["lower"].as_f64().unwrap() > 0.001, "{quality}");
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
    std::fs::remove_file(&png).unwrap();
    let gltf = temp("plan.gltf");
    plan("gltf", &["--gltf", gltf.to_str().unwrap()]);
    let doc: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&gltf).unwrap()).unwrap();
    assert_eq!(doc["asset"]["version"], "2.0");
    std::fs::remove_file(&gltf).unwrap();
    // The bottle stands on z = 0 and is 0.25 m tall: a table at 0.5 m is above it all.
    let (summary_above, above) = plan("table", &["--table", "0.5"]);
    assert_eq!((above["grasps"].as_array().unwrap().len(), above["candidates"].as_u64()), (0, Some(300)));
    let (_, off) = plan("no-collision", &["--table", "0.5", "--no-collision"]);
    assert_eq!(off["grasps"].as_array().unwrap().len(), 1);
    for text in [&summary, &summary_above] {
        for (name, tried, ms, per) in stage_rows(text) {
            let expected = if tried > 0.0 { ms * 1e3 / tried } else { 0.0 };
            // CPU time is printed to 0.1 ms, the time per try to 1 µs.
            let slack = if tried > 0.0 { 50.0 / tried + 0.5 } else { 0.0 };
            assert!((per - expected).abs() <= slack, "{name}: {per} µs per try, {ms} ms over {tried}");
        }
    }
    // The first candidate's contacts, from each generator with the same seed.
    let first = |generator: &str| {
        let rejected = temp(&format!("{generator}.jsonl"));
        plan(generator, &["--generator", generator, "--max-candidates", "3", "--rejected", rejected.to_str().unwrap()]);
        let text = std::fs::read_to_string(&rejected).unwrap();
        std::fs::remove_file(&rejected).unwrap();
        let line: serde_json::Value = serde_json::from_str(text.lines().next().unwrap()).unwrap();
        assert_eq!(line["candidate"], 0);
        line["contacts"].clone()
    };
    assert_ne!(first("hand"), first("uniform"));
    // The bottle's own human grasp, and another with the thumb moved down.
    let human = root().join("objects/bottle.human.json");
    let (_, own) = plan("human", &["--better-than-human"]);
    let (_, named) = plan("human-named", &["--better-than-human", human.to_str().unwrap()]);
    let mut moved: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&human).unwrap()).unwrap();
    moved["grasps"][0]["contacts"][0]["point"][2] = serde_json::json!(0.06);
    let moved_path = temp("moved.human.json");
    std::fs::write(&moved_path, moved.to_string()).unwrap();
    let (_, other) = plan("human-moved", &["--better-than-human", moved_path.to_str().unwrap()]);
    std::fs::remove_file(&moved_path).unwrap();
    let threshold = |f: &serde_json::Value| f["min_quality"].as_f64().unwrap();
    assert!(threshold(&own) > 0.0 && threshold(&own) == threshold(&named), "{own} {named}");
    assert!((threshold(&other) - threshold(&own)).abs() > 1e-3 * threshold(&own), "{}", threshold(&other));
}

/// A reader that closes the pipe before `grasp plan` or `grasp hand info` prints
/// anything ends their printing quietly, and a plan still writes its file; another write
/// error ends the run with a message. A closed standard error loses only the warnings
/// and the error message.
#[test]
fn a_closed_pipe_is_quiet_and_a_full_disk_is_an_error() {
    let bottle = root().join("objects/bottle.obj");
    let json = temp("piped.json");
    let hand = root().join("hands/dlr_hand_ii");
    for args in [
        vec!["plan", "--object", bottle.to_str().unwrap(), "--grasps", "1", "--output", json.to_str().unwrap()],
        vec!["hand", "info", hand.to_str().unwrap()],
    ] {
        let mut child = grasp().args(&args).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
        // The pipe is closed before the command writes anything.
        drop(child.stdout.take());
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success() && err.is_empty(), "{args:?}: {:?}: {err}", out.status);
    }
    assert!(std::fs::read_to_string(&json).unwrap().contains("\"grasps\""));
    std::fs::remove_file(&json).unwrap();
    // A closed standard error drops the warning, keeps the output and the exit code, and
    // an error's exit code too.
    for (joints, code, lines) in [("index_flexion=3", 0, 4), ("no_such_joint=1", 2, 0)] {
        let args = ["hand", "fk", hand.to_str().unwrap(), "--joints", joints];
        let mut child = grasp().args(args).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
        drop(child.stderr.take());
        let out = child.wait_with_output().unwrap();
        let text = String::from_utf8_lossy(&out.stdout);
        assert_eq!(out.status.code(), Some(code), "{joints}: {text}");
        assert_eq!(text.lines().count(), lines, "{joints}: {text}");
    }
    // Any other write error is an error: Linux's /dev/full refuses every write.
    match std::fs::File::create("/dev/full") {
        Ok(full) => {
            let out = grasp().args(["hand", "info", hand.to_str().unwrap()]).stdout(full).output().unwrap();
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{err}");
            assert!(err.contains("cannot write to standard output: No space left"), "{err}");
        }
        Err(e) => println!("skipped the /dev/full check: {e}"),
    }
}

/// `grasp hand fk` warns about joint values outside their limits, and only then; `grasp
/// quality --object` warns about an open mesh, and only then; `--threads` takes up to
/// `MAX_THREADS`.
#[test]
fn warnings_are_given_when_they_apply() {
    let hand = root().join("hands/dlr_hand_ii");
    for (joints, warned) in [("index_flexion=3", true), ("index_flexion=0.3", false)] {
        let out = grasp().args(["hand", "fk", hand.to_str().unwrap(), "--joints", joints]).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{joints}: {err}");
        assert_eq!(err.contains("warning: the joint values are outside the limits"), warned, "{joints}: {err}");
    }
    // The bundled 60 mm cube, and the same without its top.
    let corners = "v -0.03 -0.03 0\nv 0.03 -0.03 0\nv 0.03 0.03 0\nv -0.03 0.03 0\n\
                   v -0.03 -0.03 0.06\nv 0.03 -0.03 0.06\nv 0.03 0.03 0.06\nv -0.03 0.03 0.06\n";
    let faces = "f 1 3 2\nf 1 4 3\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";
    let open = temp("open.obj");
    std::fs::write(&open, format!("{corners}{faces}")).unwrap();
    let grasps = root().join("objects/cube.grasps.json");
    for (object, warned) in [(open.clone(), true), (root().join("objects/cube.obj"), false)] {
        let args = ["quality", "--input", grasps.to_str().unwrap(), "--object", object.to_str().unwrap()];
        let out = grasp().args(args).args(["--tws", "sphere"]).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{object:?}: {err}");
        assert_eq!(err.contains("is not a closed solid"), warned, "{object:?}: {err}");
    }
    std::fs::remove_file(&open).unwrap();
    let most = grasp::MAX_THREADS.to_string();
    let out = grasp().args(["quality", "--input", &example(), "--threads", &most]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}
