//! The crate-boundary error type.
//!
//! Every variant names the file (or the in-memory source name given to
//! [`crate::import_bytes`]), the record or line where the problem is, what is wrong and
//! what to do about it. Readers never panic on malformed input: anything they cannot
//! make sense of ends up here. What a message quotes from the file (a bad token, a
//! reader's own complaint) is cut to a few dozen characters, so one garbled line of a
//! megabyte does not come back as a megabyte of message.

use std::path::PathBuf;

use crate::file_problem::FileProblem;

/// Why a terrain file could not be imported, or why an operation on terrain geometry
/// was refused.
#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    /// The path does not name a file that can be read: missing, a directory, a symbolic
    /// link that leads nowhere, a device or pipe, or unreadable.
    #[error("{path}: {problem}")]
    File {
        /// The path as given.
        path: PathBuf,
        /// What is wrong with it.
        problem: FileProblem,
    },

    /// Writing the binary STL failed.
    #[error("cannot write the binary STL: {source}")]
    Write {
        /// The error of the writer.
        source: std::io::Error,
    },

    /// The file extension is none of the supported formats.
    #[error(
        "{path}: unknown terrain format {extension:?}; use .stl, .obj, .ply or .asc (ESRI ASCII grid)"
    )]
    UnknownFormat {
        /// The file.
        path: PathBuf,
        /// The extension found (empty if none).
        extension: String,
    },

    /// The file does not follow its format: truncated, garbled, a bad number, an index
    /// out of range.
    #[error("{path}: {location}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// Where: `line 12`, `facet 3 (byte 234)`, `header`, ...
        location: String,
        /// What is wrong and what to do.
        message: String,
    },

    /// A coordinate or grid value is NaN or infinite.
    #[error(
        "{path}: {location}: coordinate {value} is not a finite number; \
         re-export the geometry without invalid points (a NaN cannot be repaired safely)"
    )]
    NonFinite {
        /// The file.
        path: PathBuf,
        /// Where: the record or line holding the value.
        location: String,
        /// The offending value as read.
        value: f64,
    },

    /// A coordinate, once scaled to metres, lies beyond ±[`crate::mesh::MAX_COORDINATE_M`].
    #[error(
        "{path}: {location}: {file_value:?} file units × {unit_scale_m:?} m per unit = {metres:?} m, \
         beyond the ±{max:e} m any terrain lies within; check the unit scale and the file's numbers",
        max = crate::mesh::MAX_COORDINATE_M
    )]
    OutOfRange {
        /// The file.
        path: PathBuf,
        /// Which vertex and which of the file's axes.
        location: String,
        /// The coordinate as read, in file units.
        file_value: f64,
        /// The unit scale applied.
        unit_scale_m: f64,
        /// The scaled coordinate (may be infinite).
        metres: f64,
    },

    /// Binary STL's `f32` coordinates cannot hold the mesh, with the offset tried.
    #[error(
        "binary STL stores coordinates as f32, about 7 significant digits: with the offset \
         {offset_m:?} m subtracted, {loss}; {}",
        if *no_offset_fits {
            "no offset fits: a mesh up to about 7 km across keeps 1 mm in f32 once offset, cut a \
             larger one into pieces"
        } else {
            "subtract an offset near the mesh's minimum corner"
        }
    )]
    SinglePrecision {
        /// The offset subtracted, metres.
        offset_m: [f64; 3],
        /// What would be lost.
        loss: crate::stl::F32Loss,
        /// True when the offset was [`crate::stl::f32_offset`]'s, so no other would do.
        no_offset_fits: bool,
    },

    /// After removing degenerate and duplicate triangles nothing is left.
    #[error("{path}: the file holds no usable triangle ({detail}); export the surface as a triangle mesh")]
    Empty {
        /// The file.
        path: PathBuf,
        /// What was found instead.
        detail: String,
    },

    /// An edge is shared by more than two triangles: the surface branches and cannot be
    /// used as a wall without deciding which sheet is meant.
    #[error(
        "{path}: non-manifold edge between vertices {a} and {b} ({a_xyz_m:?} -> {b_xyz_m:?} m) \
         is shared by {count} triangles (records {records}); remove the extra sheet in the mesh editor"
    )]
    NonManifoldEdge {
        /// The file.
        path: PathBuf,
        /// First vertex index of the edge (0-based, after welding).
        a: u32,
        /// Second vertex index of the edge.
        b: u32,
        /// Position of `a` in metres.
        a_xyz_m: [f64; 3],
        /// Position of `b` in metres.
        b_xyz_m: [f64; 3],
        /// How many triangles share the edge.
        count: usize,
        /// The triangle records (0-based, in file order) sharing the edge, comma separated:
        /// the first few and the count, as [`crate::mesh_check::list_records`] gives them.
        records: String,
    },

    /// A connected piece of the surface cannot be oriented consistently (a Möbius-like
    /// patch), so no safe flip exists.
    #[error(
        "{path}: triangle record {record} cannot be oriented consistently with its neighbours \
         (the surface is non-orientable); rebuild that part of the mesh"
    )]
    NonOrientable {
        /// The file.
        path: PathBuf,
        /// A triangle record (0-based) on the conflicting loop.
        record: usize,
    },

    /// An option or parameter is out of its valid range.
    #[error("invalid parameter {name} = {value}: {message}")]
    InvalidParameter {
        /// The parameter's name.
        name: &'static str,
        /// Its value as given.
        value: String,
        /// The valid range and what to do.
        message: String,
    },
}

impl ImportError {
    /// Builds a [`ImportError::Parse`].
    pub(crate) fn parse(
        path: &std::path::Path,
        location: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        ImportError::Parse {
            path: path.to_path_buf(),
            location: location.into(),
            message: message.into(),
        }
    }

    /// Builds a [`ImportError::InvalidParameter`].
    pub(crate) fn param(
        name: &'static str,
        value: impl std::fmt::Display,
        message: impl Into<String>,
    ) -> Self {
        ImportError::InvalidParameter {
            name,
            value: value.to_string(),
            message: message.into(),
        }
    }
}

/// How many characters of a token from the file a message quotes.
const QUOTED_CHARS: usize = 40;

/// How many characters of a third-party reader's message are passed on.
const PASSED_ON_CHARS: usize = 200;

/// The first `max` characters of `s`, with `…` when it was longer.
fn clip(s: &str, max: usize) -> String {
    match s.char_indices().nth(max) {
        Some((end, _)) => format!("{}…", &s[..end]),
        None => s.to_string(),
    }
}

/// A token from the file, quoted for a message (at most [`QUOTED_CHARS`] characters).
pub(crate) fn quoted(token: &str) -> String {
    format!("{:?}", clip(token, QUOTED_CHARS))
}

/// A third-party reader's message, cut to [`PASSED_ON_CHARS`] characters.
pub(crate) fn passed_on(message: &dyn std::fmt::Display) -> String {
    clip(&message.to_string(), PASSED_ON_CHARS)
}
