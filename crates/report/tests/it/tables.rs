//! Text and markdown tables.

use report::{build_summary, tables, terminal_tables};

use crate::fixtures::{april, may_runs, paper};

#[test]
fn table2_rows_carry_simulated_and_paper_values() {
    let s = build_summary(&april(), &may_runs(), &paper(), 1.0).unwrap();
    let t = tables::table2(&s);
    assert_eq!(t.rows.len(), 7);
    // Point 1: simulated 25.00 %, error +4.17 %, paper 25.00 %, printed 4.17.
    assert_eq!(
        t.rows[0],
        ["No. 1", "24.04", "24.00", "25.00", "+4.17", "25.00", "+4.17", "4.17"]
    );
    // Point 2: paper's error recomputed with its sign.
    assert_eq!(t.rows[1][6], "-8.32");
    let md = t.to_markdown();
    assert_eq!(md.lines().count(), 9);
    assert!(md.lines().nth(1).unwrap().starts_with("| :--- | ---: |"));
    let text = t.to_text();
    assert_eq!(text.lines().count(), 9);
    let widths: Vec<usize> = text.lines().map(|l| l.chars().count()).collect();
    assert!(widths.iter().skip(2).all(|&w| w == widths[1]), "{text}");
}

#[test]
fn table3_has_field_run_and_paper_rows() {
    let s = build_summary(&april(), &may_runs(), &paper(), 1.0).unwrap();
    let t = tables::table3(&s);
    // field + 3 × (this run, paper)
    assert_eq!(t.rows.len(), 7);
    assert_eq!(t.rows[0][1], "3.99667");
    assert_eq!(t.rows[0][4], "0.6373");
    assert_eq!(t.rows[1][0], "proposed: this run (kPa)");
    assert_eq!(t.rows[1][1], "1.000000");
    assert_eq!(t.rows[1][3], "0.010000");
    assert_eq!(t.rows[1][4], "1.0000");
    assert_eq!(t.rows[1][5], "+56.92");
    assert_eq!(t.rows[2][0], "proposed: paper");
    assert_eq!(t.rows[2][6], "-11.58");
    assert_eq!(t.rows[2][7], "11.50");
    assert_eq!(t.rows[6][7], "38.99");
    let all = terminal_tables(&s);
    assert!(all.contains("Table 2"));
    assert!(all.contains("Table 3"));
    assert!(all.contains("reached in every run"));
}
