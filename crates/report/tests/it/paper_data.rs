//! The paper's tables: the committed CSVs and the parser's errors.

use std::path::Path;

use report::paper_data::{parse_table2, parse_table3};
use report::ReportError;
use scenario::schema::ModelVariant;

use crate::fixtures::paper;

#[test]
fn committed_tables_have_the_papers_numbers() {
    let p = paper();
    assert_eq!(p.table2.len(), 7);
    let r2 = p.table2_point(2).unwrap();
    assert_eq!(
        (r2.initial_pct, r2.field_pct, r2.paper_pct),
        (34.99, 36.40, 33.37)
    );
    assert_eq!(p.table3.field.start, 3.99667);
    assert_eq!(p.table3.field.peak, 4.02214);
    assert_eq!(p.table3.models.len(), 3);
    assert_eq!(
        p.table3.model(ModelVariant::SeepageForce).unwrap().rise,
        0.01554
    );
}

fn parse_message(r: Result<impl std::fmt::Debug, ReportError>) -> String {
    r.expect_err("the input is bad").to_string()
}

#[test]
fn table2_errors_name_file_and_line() {
    let path = Path::new("t2.csv");
    let bad_number =
        "point,initial_pct,field_pct,paper_pct\n1,24.04,24.00,25.00\n\n2,34.99,x,33.37\n";
    assert_eq!(
        parse_message(parse_table2(bad_number, path)),
        "t2.csv:4: field_pct `x` is not a finite number"
    );
    let bad_header = "point,initial,field,paper\n";
    assert_eq!(
        parse_message(parse_table2(bad_header, path)),
        "t2.csv:1: header is `point,initial,field,paper`, expected `point,initial_pct,field_pct,paper_pct`"
    );
    let short = "point,initial_pct,field_pct,paper_pct\n1,2,3\n";
    assert_eq!(
        parse_message(parse_table2(short, path)),
        "t2.csv:2: 3 fields, expected 4 (point,initial_pct,field_pct,paper_pct)"
    );
    let twice = "# comment\npoint,initial_pct,field_pct,paper_pct\n1,1,1,1\n1,2,2,2\n";
    assert_eq!(
        parse_message(parse_table2(twice, path)),
        "t2.csv:4: point 1 appears twice: keep one row per point"
    );
    assert_eq!(
        parse_message(parse_table2("", path)),
        "t2.csv:0: no header line: the file must start with `point,initial_pct,field_pct,paper_pct`"
    );
    let nan = "point,initial_pct,field_pct,paper_pct\r\n0,1,NaN,1\r\n";
    assert_eq!(
        parse_message(parse_table2(nan, path)),
        "t2.csv:2: point `0` is not a whole number ≥ 1"
    );
}

#[test]
fn table3_checks_rise_and_field_row() {
    let path = Path::new("t3.csv");
    let wrong_rise = "series,start,peak,rise\nfield,1.0,1.5,0.4\n";
    assert_eq!(
        parse_message(parse_table3(wrong_rise, path)),
        "t3.csv:2: rise 0.4 is not peak − start = 0.50000: correct the row"
    );
    let no_field = "series,start,peak,rise\nproposed,1.0,1.5,0.5\n";
    assert_eq!(
        parse_message(parse_table3(no_field, path)),
        "t3.csv:0: no `field` row: add the monitored start,peak,rise"
    );
    let unknown = "series,start,peak,rise\nfield,1.0,1.5,0.5\nx,2,3,1\n";
    assert_eq!(
        parse_message(parse_table3(unknown, path)),
        "t3.csv:3: series `x` is neither `field` nor a model: write one of field, proposed, \
         saturated_water_content, seepage_force"
    );
    let twice = "series,start,peak,rise\nfield,1.0,1.5,0.5\nproposed,2,3,1\nproposed,2,3,1\n";
    assert_eq!(
        parse_message(parse_table3(twice, path)),
        "t3.csv:4: series `proposed` appears twice: keep one row per series"
    );
    let ok = "series,start,peak,rise\nfield,1.0,1.5,0.5\nseepage_force,2,3,1\n";
    let t = parse_table3(ok, path).unwrap();
    assert_eq!(t.field.rise, 0.5);
    assert_eq!(t.model(ModelVariant::SeepageForce).unwrap().peak, 3.0);
    assert_eq!(t.model(ModelVariant::Proposed), None);
}

#[test]
fn missing_directory_names_the_file() {
    let e = report::PaperData::load(Path::new("/nonexistent-dir")).unwrap_err();
    assert!(
        e.to_string().starts_with("/nonexistent-dir/table2.csv: "),
        "{e}"
    );
}
