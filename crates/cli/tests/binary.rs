//! The `grasp` binary's own behaviour: exit codes, messages, and a reader that leaves
//! early.

use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};

fn grasp() -> Command {
    Command::new(env!("CARGO_BIN_EXE_grasp"))
}

fn example() -> String {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    root.join("objects/sphere_r50mm.grasps.json").display().to_string()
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
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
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
