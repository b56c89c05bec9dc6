//! `raindem init`: the example is written, and is not overwritten by accident.

use crate::*;

#[test]
fn init_writes_the_example_and_refuses_to_overwrite_it() {
    let dir = scratch("init");
    let (out, _) = assert_code(&raindem([Path::new("init"), &dir]), 0);
    for f in ["scenario.ron", "bed.obj", "ground.asc", "lab.csv"] {
        assert!(dir.join(f).is_file(), "{f} missing");
        assert!(out.contains(f), "{out}");
    }
    assert!(out.contains("raindem check"), "{out}");
    let text = std::fs::read_to_string(dir.join("scenario.ron")).unwrap();
    assert!(text.starts_with("//"), "the example is commented");

    let (_, err) = assert_code(&raindem([Path::new("init"), &dir]), 2);
    assert!(err.contains("scenario.ron"), "{err}");
    assert!(err.contains("--force"), "{err}");
    assert_code(&raindem([Path::new("init"), &dir, Path::new("--force")]), 0);
}
