//! Helpers for the workspace tests in `tests.rs`.

use std::path::PathBuf;

/// The workspace root, where `hands/` and `objects/` are.
pub fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).parent().expect("tests/ has a parent").to_path_buf()
}
