//! Scene loading errors: each names the file, and the JSON path or line/column of the problem.

use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    #[error("{file}: cannot read scene: {source}")]
    Io { file: PathBuf, source: std::io::Error },
    #[error("{file}:{line}:{column}: invalid JSON: {message}")]
    Syntax { file: PathBuf, line: usize, column: usize, message: String },
    #[error("{file}: {path}: {message}")]
    Invalid { file: PathBuf, path: String, message: String },
}
