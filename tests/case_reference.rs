//! `docs/CASE.md`, the case reference, is the one `magbed case reference` generates from the
//! schema (`src/case/reference.rs`), and it lists every key a case has.

use magbed::case::{Case, reference};

#[test]
fn docs_case_md_is_up_to_date() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/CASE.md");
    let written = std::fs::read_to_string(path).unwrap_or_default();
    let generated = reference::markdown();
    assert!(
        written.trim_end() == generated.trim_end(),
        "docs/CASE.md is out of date with the case schema: regenerate it with\n  cargo run -q -- case reference > docs/CASE.md"
    );
}

/// The keys of a TOML table, dotted; an array of tables as `key[]` with its entries' keys.
fn keys(prefix: &str, table: &toml::Table, out: &mut Vec<String>) {
    for (k, v) in table {
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            toml::Value::Table(t) if k != "initial_positions" => keys(&key, t, out),
            toml::Value::Array(items) if items.first().is_some_and(|i| i.is_table()) => {
                keys(&format!("{key}[]"), items[0].as_table().unwrap(), out)
            }
            _ => out.push(key),
        }
    }
}

#[test]
fn the_reference_lists_every_key_of_a_case() {
    // Every key the thesis's sample case writes (serialised, so every field of the schema
    // but an absent optional one) has its row; the reference is read independently of how
    // it was generated, by its table rows.
    let case = Case::thesis_sample();
    let table = toml::Table::try_from(&case).unwrap();
    let mut all = Vec::new();
    keys("", &table, &mut all);
    assert!(all.len() > 50, "{all:?}");
    let text = reference::markdown();
    for key in all {
        assert!(
            text.contains(&format!("\n| `{key}` |")),
            "docs/CASE.md lacks the key {key}"
        );
    }
}
