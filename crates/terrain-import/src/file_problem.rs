//! What is wrong with a path that does not name a terrain file to read.
//!
//! [`crate::import`] examines the path ([`FileProblem::of`]) before it looks at the
//! extension or opens the file: following symbolic links, the path must end at a
//! regular file. What else it can be, each with its own message: nothing at all, a
//! directory, a symbolic link whose target is missing, a symbolic link that cannot be
//! resolved (links that lead back to themselves: the system gives up after a fixed
//! number of levels), or something that is not a regular file — a device such as
//! `/dev/zero`, which would be read until memory runs out, or a named pipe, which would
//! block until another program writes to it. Any other failure carries the system's
//! own reason.

use std::fmt;
use std::io;
use std::path::{Path, PathBuf};

/// Why a path does not name a terrain file that can be read.
#[derive(Debug)]
pub enum FileProblem {
    /// Nothing exists at the path.
    Missing,
    /// The path is a directory.
    Directory,
    /// The path is a symbolic link to a target that does not exist.
    DanglingLink {
        /// Where the link points, as stored in it.
        target: PathBuf,
    },
    /// The path is a symbolic link the system cannot resolve: a loop of links, or a
    /// chain longer than it follows.
    UnresolvableLink {
        /// The system's error.
        source: io::Error,
    },
    /// The path is a device, a named pipe or a socket: reading one could take all the
    /// memory or never end.
    NotRegular,
    /// Opening or reading failed for another reason (permissions, the disk).
    Io {
        /// The system's error.
        source: io::Error,
    },
}

impl fmt::Display for FileProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FileProblem::Missing => f.write_str("no such file; check the path and its spelling"),
            FileProblem::Directory => f.write_str(
                "is a directory, not a terrain file; name the .stl, .obj, .ply or .asc file in it",
            ),
            FileProblem::DanglingLink { target } => write!(
                f,
                "is a symbolic link to {}, which does not exist; point the link at the terrain file",
                target.display()
            ),
            FileProblem::UnresolvableLink { source } => write!(
                f,
                "is a symbolic link that cannot be resolved ({source}): the links lead back to \
                 themselves; point the link at the terrain file"
            ),
            FileProblem::NotRegular => f.write_str(
                "is not a regular file (a device, a named pipe or a socket); save the terrain \
                 to a file and name that",
            ),
            FileProblem::Io { source } => write!(
                f,
                "cannot read the file: {source}; check that it is readable"
            ),
        }
    }
}

impl FileProblem {
    /// What is wrong with `path` as a file to read, looked up on disk; `None` when it is
    /// a regular file (reading it can still fail, as [`FileProblem::Io`]).
    pub fn of(path: &Path) -> Option<FileProblem> {
        let error = match std::fs::metadata(path) {
            Ok(m) if m.is_file() => return None,
            Ok(m) if m.is_dir() => return Some(FileProblem::Directory),
            Ok(_) => return Some(FileProblem::NotRegular),
            Err(e) => e,
        };
        let is_link = std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink());
        Some(match (error.kind(), is_link) {
            (io::ErrorKind::NotFound, false) => FileProblem::Missing,
            (io::ErrorKind::NotFound, true) => FileProblem::DanglingLink {
                target: std::fs::read_link(path).unwrap_or_default(),
            },
            (_, true) => FileProblem::UnresolvableLink { source: error },
            (_, false) => FileProblem::Io { source: error },
        })
    }
}
