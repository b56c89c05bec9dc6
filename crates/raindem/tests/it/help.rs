//! `--help` on every subcommand shows examples and the exit codes; a wrong command line
//! exits 2.

use crate::*;

#[test]
fn every_subcommand_has_help_with_examples() {
    let (top, _) = assert_code(&raindem(["--help"]), 0);
    for sub in ["run", "check", "import", "calibrate", "init"] {
        assert!(top.contains(sub), "{sub} not listed in\n{top}");
        let (out, _) = assert_code(&raindem([sub, "--help"]), 0);
        assert!(out.contains("Examples:"), "{sub} --help:\n{out}");
        assert!(
            out.contains(&format!("raindem {sub} ")),
            "{sub} --help:\n{out}"
        );
        assert!(out.contains("Exit codes:"), "{sub} --help:\n{out}");
    }
}

#[test]
fn a_wrong_command_line_exits_2() {
    assert_code(&raindem(["frobnicate"]), 2);
    assert_code(&raindem(["run"]), 2);
    assert_code(&raindem(["import", "x.stl", "--unit-scale", "big"]), 2);
}
