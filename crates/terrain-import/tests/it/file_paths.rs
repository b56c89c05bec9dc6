//! A terrain path that is not a readable file is refused with what it is: missing, a
//! directory, a symbolic link that leads nowhere or back to itself, a device.

use std::path::Path;

use terrain_import::{import, ImportOptions};

use crate::scratch;

fn message(path: &Path) -> String {
    import(path, &ImportOptions::default())
        .unwrap_err()
        .to_string()
}

#[test]
fn a_missing_file_and_a_directory_are_told_apart() {
    let dir = scratch("missing-and-directory");
    let missing = dir.join("nope.stl");
    assert_eq!(
        message(&missing),
        format!(
            "{}: no such file; check the path and its spelling",
            missing.display()
        )
    );
    let folder = dir.join("bed.stl");
    std::fs::create_dir(&folder).unwrap();
    assert_eq!(
        message(&folder),
        format!(
            "{}: is a directory, not a terrain file; name the .stl, .obj, .ply or .asc file in it",
            folder.display()
        )
    );
}

#[cfg(unix)]
#[test]
fn symbolic_links_that_loop_or_lead_nowhere_and_devices_are_named_as_such() {
    use std::os::unix::fs::symlink;
    let dir = scratch("links");
    let (a, b) = (dir.join("a.stl"), dir.join("b.stl"));
    symlink(&b, &a).unwrap();
    symlink(&a, &b).unwrap();
    let e = message(&a);
    assert!(
        e.starts_with(&format!(
            "{}: is a symbolic link that cannot be resolved (",
            a.display()
        )) && e
            .ends_with("): the links lead back to themselves; point the link at the terrain file"),
        "{e}"
    );

    let dangling = dir.join("dangling.obj");
    let target = dir.join("moved-away.obj");
    symlink(&target, &dangling).unwrap();
    assert_eq!(
        message(&dangling),
        format!(
            "{}: is a symbolic link to {}, which does not exist; point the link at the terrain file",
            dangling.display(),
            target.display()
        )
    );

    // Reading /dev/zero would never end: it is refused before it is opened.
    let device = dir.join("zero.asc");
    symlink("/dev/zero", &device).unwrap();
    assert_eq!(
        message(&device),
        format!(
            "{}: is not a regular file (a device, a named pipe or a socket); save the terrain \
             to a file and name that",
            device.display()
        )
    );
}
