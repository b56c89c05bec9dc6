//! Lab CSV fixtures: a good table and each kind of bad line with its exact message.

use soil_calib::LabTable;
use std::path::Path;

fn read(name: &str) -> Result<LabTable, String> {
    LabTable::read(Path::new(&format!("tests/fixtures/lab/{name}"))).map_err(|e| e.to_string())
}

#[test]
fn good_table_parses_in_pa_and_groups_by_water_content() {
    let table = read("good.csv").unwrap();
    assert_eq!(table.tests.len(), 6);
    assert_eq!(table.tests[0].line, 3);
    assert_eq!(table.tests[3].line, 7);
    let groups = table.groups();
    assert_eq!(groups.len(), 2);
    assert_eq!(groups[0].water_content_pct, 10.0);
    assert_eq!(groups[1].water_content_pct, 30.0);
    assert!((groups[1].theta() - 0.3).abs() < 1e-15);
    assert_eq!(groups[1].normal_stresses_pa(), vec![50e3, 100e3, 200e3]);
    assert_eq!(groups[1].tests[0].line, 8);
    // Rows follow τ = 1 kPa + σ·μ with μ(10 %) = 0.5456 and μ(30 %) = 0.5856 (eq. 10).
    for (g, mu) in groups.iter().zip([0.5456, 0.5856]) {
        let env = g.mohr_coulomb().unwrap();
        assert!((env.c_pa - 1e3).abs() < 1e-8, "c = {}", env.c_pa);
        assert!((env.tan_phi - mu).abs() < 1e-13, "tan φ = {}", env.tan_phi);
    }
}

#[test]
fn bad_tables_name_the_file_line_column_and_fix() {
    let header = "water_content_pct,normal_stress_kpa,shear_strength_kpa";
    let cases = [
        (
            "bad_header.csv",
            format!(
                "tests/fixtures/lab/bad_header.csv:1: the header is `w,sigma,tau`; the first line \
                 that is not a comment must be `{header}`"
            ),
        ),
        (
            "bad_field_count.csv",
            format!(
                "tests/fixtures/lab/bad_field_count.csv:3: 2 field(s), expected 3; write one test \
                 per line as three comma-separated numbers: {header}"
            ),
        ),
        (
            "bad_decimal_comma.csv",
            format!(
                "tests/fixtures/lab/bad_decimal_comma.csv:3: 4 field(s), expected 3; write one \
                 test per line as three comma-separated numbers: {header}"
            ),
        ),
        (
            "bad_negative_stress.csv",
            "tests/fixtures/lab/bad_negative_stress.csv:3: column 2 (normal_stress_kpa): -100 kPa \
             is not positive; a direct shear test needs a compressive normal stress > 0 kPa"
                .to_string(),
        ),
        (
            "bad_water_content.csv",
            "tests/fixtures/lab/bad_water_content.csv:3: column 1 (water_content_pct): 150 % is \
             outside 0–100 %; give the water content in percent (w = 100·θ)"
                .to_string(),
        ),
        (
            "bad_nan.csv",
            "tests/fixtures/lab/bad_nan.csv:2: column 3 (shear_strength_kpa): `NaN` is not \
             finite; write a finite number in kPa"
                .to_string(),
        ),
        (
            "bad_unit_suffix.csv",
            "tests/fixtures/lab/bad_unit_suffix.csv:2: column 3 (shear_strength_kpa): `28.28 kPa` \
             is not a number; write a plain decimal number in kPa"
                .to_string(),
        ),
        (
            "bad_no_tests.csv",
            "tests/fixtures/lab/bad_no_tests.csv:2: no tests after the header; add one line per \
             direct shear test"
                .to_string(),
        ),
    ];
    for (file, expected) in cases {
        assert_eq!(read(file).unwrap_err(), expected, "{file}");
    }
}

#[test]
fn a_missing_file_names_its_path() {
    let e = read("does_not_exist.csv").unwrap_err();
    assert!(
        e.starts_with("tests/fixtures/lab/does_not_exist.csv: cannot read the lab table: "),
        "{e}"
    );
}

#[test]
fn empty_text_has_no_header() {
    let e = LabTable::parse_str("", "empty.csv")
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "empty.csv:1: no header; the first line that is not a comment must be \
         `water_content_pct,normal_stress_kpa,shear_strength_kpa`"
    );
}
