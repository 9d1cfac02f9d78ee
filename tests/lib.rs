//! Helpers for the workspace tests in `tests.rs`.

use std::path::PathBuf;

/// The workspace root, where `hands/` and `objects/` are.
pub fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).parent().expect("tests/ has a parent").to_path_buf()
}

/// `../shared/data/<sub>` when it exists; otherwise prints why the suite skips.
pub fn shared_data(sub: &str) -> Option<PathBuf> {
    let dir = workspace_root().join("../shared/data").join(sub);
    if dir.is_dir() {
        Some(dir)
    } else {
        println!("skipped: {} is absent", dir.display());
        None
    }
}

/// The `.obj` meshes directly in `dir`, sorted by path.
pub fn obj_files(dir: &std::path::Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "obj"))
        .collect();
    files.sort();
    files
}
