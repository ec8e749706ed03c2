//! The PDF layout: long tables over pages, wide tables in parts, wrapped lines.

use super::*;

/// The text items of a page, in drawing order.
fn texts(page: &[Item]) -> Vec<&str> {
    page.iter()
        .filter_map(|i| match i {
            Item::Text { text, .. } => Some(text.as_str()),
            _ => None,
        })
        .collect()
}

fn long_table(rows: usize, columns: usize) -> Block {
    let mut t = vec![
        std::iter::once(Cell::th("row"))
            .chain((0..columns).map(|c| Cell::th(format!("col{c}"))))
            .collect::<Vec<_>>(),
    ];
    for r in 0..rows {
        t.push(
            std::iter::once(Cell::th(format!("r{r}")))
                .chain((0..columns).map(|c| Cell::n(format!("{r}.{c}"))))
                .collect(),
        );
    }
    Block::Table(Table {
        header_rows: 1,
        key_columns: 1,
        rows: t,
        ..Table::default()
    })
}

#[test]
fn a_long_table_goes_on_over_pages_with_its_heading_row_on_each() {
    // Rows of 7 pt text are 11.95 pt high: 59 fit under the title, 62 on a page after.
    let laid = layout(&[Block::Title("t".into()), long_table(200, 3)]).unwrap();
    assert_eq!(laid.pages.len(), 4, "{} pages", laid.pages.len());
    for page in &laid.pages {
        let t = texts(page);
        assert!(t.contains(&"col0"), "a page without the heading row: {t:?}");
        // Nothing drawn below the bottom margin.
        for i in page {
            if let Item::Stroke { rect, .. } = i {
                assert!(rect[1] + rect[3] <= BOTTOM + 0.01, "{rect:?}");
            }
        }
    }
    // Every row once, in order.
    let all: Vec<&str> = laid.pages.iter().flat_map(|p| texts(p)).collect();
    let rows: Vec<&str> = all
        .iter()
        .copied()
        .filter(|t| t.starts_with('r') && *t != "row")
        .collect();
    let want: Vec<String> = (0..200).map(|r| format!("r{r}")).collect();
    assert_eq!(rows, want.iter().map(String::as_str).collect::<Vec<_>>());
}

#[test]
fn a_wide_table_splits_into_parts_each_with_its_key_column() {
    // 40 columns of "199.39" (about 27 pt each at 7 pt) need three parts of 511 pt.
    let laid = layout(&[long_table(3, 40)]).unwrap();
    let all: Vec<&str> = laid.pages.iter().flat_map(|p| texts(p)).collect();
    let parts = all.iter().filter(|t| **t == "row").count();
    assert!((2..=4).contains(&parts), "{parts} parts");
    assert_eq!(all.iter().filter(|t| **t == "r2").count(), parts);
    for c in 0..40 {
        let cell = format!("2.{c}");
        assert_eq!(all.iter().filter(|t| **t == cell).count(), 1, "{cell}");
    }
    // Each part fits across the page.
    for page in &laid.pages {
        for i in page {
            if let Item::Stroke { rect, .. } = i {
                assert!(rect[0] + rect[2] <= MARGIN + WIDTH + 0.01, "{rect:?}");
            }
        }
    }
}

#[test]
fn wrapped_lines_fit_and_keep_every_word() {
    let m = Measure::new().unwrap();
    let text =
        "The lighting power density is the installed watts of the lights over the grid's area";
    let lines = m.wrap(text, 9.0, 120.0);
    assert!(lines.len() > 2);
    for l in &lines {
        assert!(m.width(l, 9.0) <= 120.0, "{l}");
    }
    assert_eq!(lines.join(" "), text);
    // DejaVu Sans' digits are 1303 of 2048 units wide: ten at 10 pt are 63.6 pt.
    assert!((m.width("0123456789", 10.0) - 63.62).abs() < 0.05);
}
