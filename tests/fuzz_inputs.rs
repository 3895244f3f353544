//! Fuzzing of every reader of user input (issue 7, item 3): the TOML case reader, the
//! Particle-X input and timeline readers, `oracle eval` lines and checkpoint files.
//!
//! Two kinds of input per reader:
//! - **arbitrary bytes** (not even UTF-8): the reader never panics, and an error names the
//!   file (every case-reader message starts with the file name given);
//! - **structured but wrong**: a valid input with one key's value replaced by a value of
//!   another type, a negative or non-finite number, or the key removed, or an unknown key
//!   added. The reader never panics; when it refuses, the message names the file and the
//!   key (or the line, for the line-oriented Particle-X files).
//!
//! Cases per property: `MAGBED_FUZZ_CASES` (default 256), from a fixed seed, so a run is
//! reproducible. The long run recorded in the README is
//! `MAGBED_FUZZ_CASES=200000 cargo test --release --test fuzz_inputs -- --nocapture`.

use std::cell::Cell;

use magbed::case::particlex::read_input;
use magbed::case::{Case, Timeline};
use magbed::oracle::eval_line;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestRunner};

const SAMPLE_INPUT: &str = include_str!("../fixtures/particlex/sample_input.txt");
const SAMPLE_TIMELINE: &str = include_str!("../fixtures/particlex/sample_timeline.txt");

fn runner(seed: u64) -> TestRunner {
    let cases = std::env::var("MAGBED_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(256);
    TestRunner::new(Config {
        cases,
        rng_seed: RngSeed::Fixed(seed),
        failure_persistence: None,
        ..Config::default()
    })
}

/// Bytes as the CLI reads a file: UTF-8 or refused (as `read_to_string` does).
fn as_text(bytes: &[u8]) -> Option<&str> {
    std::str::from_utf8(bytes).ok()
}

/// A value of the wrong kind for most keys, as TOML source text.
fn wrong_toml_value() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("\"text\"".to_string()),
        Just("-1.0".to_string()),
        Just("0".to_string()),
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("1e308".to_string()),
        Just("true".to_string()),
        Just("[]".to_string()),
        Just("[1.0, \"a\"]".to_string()),
        Just("{ a = 1 }".to_string()),
        Just("-9223372036854775808".to_string()),
        (-1e6..1e6f64).prop_map(|x| format!("{x:e}")),
    ]
}

/// The `key = value` lines of a TOML text (outside arrays of tables' headers).
fn key_lines(text: &str) -> Vec<usize> {
    text.lines()
        .enumerate()
        .filter(|(_, l)| {
            let t = l.trim_start();
            !t.starts_with('#') && !t.starts_with('[') && t.contains(" = ")
        })
        .map(|(i, _)| i)
        .collect()
}

fn key_of(line: &str) -> &str {
    line.split(" = ").next().unwrap_or("").trim()
}

#[test]
fn toml_case_reader_on_arbitrary_bytes() {
    let tried = Cell::new(0usize);
    runner(101)
        .run(&proptest::collection::vec(any::<u8>(), 0..600), |bytes| {
            tried.set(tried.get() + 1);
            if let Some(text) = as_text(&bytes)
                && let Err(e) = Case::from_toml(text, "fuzz.toml")
            {
                prop_assert!(e.to_string().starts_with("fuzz.toml"), "{e}");
            }
            Ok(())
        })
        .unwrap();
    eprintln!(
        "toml_case_reader_on_arbitrary_bytes: {} cases, no panic",
        tried.get()
    );
}

#[test]
fn toml_case_reader_on_one_wrong_key() {
    let valid = toml::to_string(&Case::default_case()).unwrap();
    let lines: Vec<&str> = valid.lines().collect();
    let keys = key_lines(&valid);
    let (tried, refused) = (Cell::new(0usize), Cell::new(0usize));
    let mutation = (0..keys.len(), 0usize..3, wrong_toml_value());
    runner(102)
        .run(&mutation, |(which, how, value)| {
            tried.set(tried.get() + 1);
            let at = keys[which];
            let key = key_of(lines[at]).to_string();
            let mut text: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
            match how {
                0 => text[at] = format!("{key} = {value}"),
                1 => {
                    text.remove(at);
                }
                _ => text.insert(at, format!("not_a_key_{which} = {value}")),
            }
            let text = text.join("\n");
            if let Err(e) = Case::from_toml(&text, "fuzz.toml") {
                refused.set(refused.get() + 1);
                let msg = e.to_string();
                prop_assert!(msg.starts_with("fuzz.toml"), "{msg}");
                let named = match how {
                    // A replaced key: the message names it (toml quotes the line, the
                    // validation says section.key) — or, for a value that breaks the
                    // line's syntax, gives the line number.
                    0 => msg.contains(&key) || msg.contains(&format!("line {}", at + 1)),
                    // A removed key is named as missing, or (a key with a default) the
                    // case is valid; here it was refused, so it is named.
                    1 => msg.contains(&key),
                    _ => msg.contains(&format!("not_a_key_{which}")),
                };
                prop_assert!(named, "key {key}, mutation {how}: {msg}");
            }
            Ok(())
        })
        .unwrap();
    eprintln!(
        "toml_case_reader_on_one_wrong_key: {} cases, {} refused, no panic",
        tried.get(),
        refused.get()
    );
}

/// A Particle-X value that is wrong for most keys.
fn wrong_ini_value() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("abc".to_string()),
        Just("-1".to_string()),
        Just("0".to_string()),
        Just("NaN".to_string()),
        Just("1E999".to_string()),
        Just(".MAYBE.".to_string()),
        Just("".to_string()),
        Just("1 2 3".to_string()),
        "[ -~]{0,12}",
    ]
}

#[test]
fn particlex_readers_on_arbitrary_bytes() {
    let tried = Cell::new(0usize);
    runner(103)
        .run(&proptest::collection::vec(any::<u8>(), 0..600), |bytes| {
            tried.set(tried.get() + 1);
            if let Some(text) = as_text(&bytes) {
                if let Err(e) = read_input(text, "fuzz.txt") {
                    prop_assert!(e.to_string().starts_with("fuzz.txt"), "{e}");
                }
                if let Err(e) = Timeline::from_particlex(text, "fuzz-timeline.txt") {
                    prop_assert!(e.to_string().starts_with("fuzz-timeline.txt"), "{e}");
                }
            }
            Ok(())
        })
        .unwrap();
    eprintln!(
        "particlex_readers_on_arbitrary_bytes: {} cases, no panic",
        tried.get()
    );
}

#[test]
fn particlex_input_on_one_wrong_line() {
    let lines: Vec<&str> = SAMPLE_INPUT.lines().collect();
    let keys: Vec<usize> = (0..lines.len())
        .filter(|&i| lines[i].contains(" = ") && !lines[i].starts_with('!'))
        .collect();
    let (tried, refused) = (Cell::new(0usize), Cell::new(0usize));
    runner(104)
        .run(
            &(0..keys.len(), 0usize..3, wrong_ini_value()),
            |(which, how, value)| {
                tried.set(tried.get() + 1);
                let at = keys[which];
                let key = key_of(lines[at]).to_string();
                let mut text: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
                match how {
                    0 => text[at] = format!("{key} = {value}"),
                    1 => {
                        text.remove(at);
                    }
                    _ => text.insert(at, format!("NOTAKEY{which} = {value}")),
                }
                if let Err(e) = read_input(&text.join("\n"), "fuzz.txt") {
                    refused.set(refused.get() + 1);
                    let msg = e.to_string();
                    prop_assert!(msg.starts_with("fuzz.txt"), "{msg}");
                    let named = match how {
                        0 => msg.contains(&key) || msg.contains(&format!("fuzz.txt:{}", at + 1)),
                        1 => msg.contains(&key),
                        _ => msg.contains(&format!("NOTAKEY{which}")),
                    };
                    prop_assert!(named, "key {key}, mutation {how}: {msg}");
                }
                Ok(())
            },
        )
        .unwrap();
    eprintln!(
        "particlex_input_on_one_wrong_line: {} cases, {} refused, no panic",
        tried.get(),
        refused.get()
    );
}

#[test]
fn particlex_timeline_on_one_wrong_field() {
    let lines: Vec<&str> = SAMPLE_TIMELINE.lines().collect();
    let content: Vec<usize> = (0..lines.len())
        .filter(|&i| !lines[i].trim().is_empty() && !lines[i].starts_with('!'))
        .collect();
    let (tried, refused) = (Cell::new(0usize), Cell::new(0usize));
    runner(105)
        .run(
            &(0..content.len(), 0usize..4, wrong_ini_value()),
            |(which, field, value)| {
                tried.set(tried.get() + 1);
                let at = content[which];
                let mut text: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
                let mut parts: Vec<String> =
                    lines[at].split_whitespace().map(str::to_string).collect();
                if parts.is_empty() {
                    return Ok(());
                }
                let k = field % parts.len();
                parts[k] = value;
                text[at] = parts.join(" ");
                if let Err(e) = Timeline::from_particlex(&text.join("\n"), "fuzz-timeline.txt") {
                    refused.set(refused.get() + 1);
                    let msg = e.to_string();
                    prop_assert!(
                        msg.starts_with("fuzz-timeline.txt"),
                        "line {}: {msg}",
                        at + 1
                    );
                }
                Ok(())
            },
        )
        .unwrap();
    eprintln!(
        "particlex_timeline_on_one_wrong_field: {} cases, {} refused, no panic",
        tried.get(),
        refused.get()
    );
}

#[test]
fn oracle_lines_on_arbitrary_bytes() {
    let tried = Cell::new(0usize);
    runner(106)
        .run(&proptest::collection::vec(any::<u8>(), 0..300), |bytes| {
            tried.set(tried.get() + 1);
            let line = String::from_utf8_lossy(&bytes);
            let answer = eval_line(&line);
            let ok = answer.get("ok").is_some_and(|v| v.is_object());
            let err = answer.get("error").is_some_and(|v| v.is_string());
            prop_assert!(ok != err, "{line:?} → {answer}");
            Ok(())
        })
        .unwrap();
    eprintln!(
        "oracle_lines_on_arbitrary_bytes: {} cases, no panic",
        tried.get()
    );
}

#[test]
fn oracle_lines_with_one_wrong_argument() {
    // Every served function, one argument removed, mistyped, or an unknown one added: the
    // error names the function and the argument.
    let fns = magbed::oracle::registry();
    let tried = Cell::new(0usize);
    runner(107)
        .run(
            &(0..fns.len(), 0usize..8, 0usize..3, wrong_toml_value()),
            |(which, arg, how, value)| {
                tried.set(tried.get() + 1);
                let f = fns[which];
                if f.inputs.is_empty() {
                    return Ok(());
                }
                let target = f.inputs[arg % f.inputs.len()].name;
                let mut args = serde_json::Map::new();
                for inp in f.inputs {
                    if inp.name == target && how == 1 {
                        continue;
                    }
                    let v = if inp.name == target && how == 0 {
                        serde_json::json!(value)
                    } else {
                        serde_json::json!(1.0)
                    };
                    args.insert(inp.name.to_string(), v);
                }
                if how == 2 {
                    args.insert("not_an_argument".into(), serde_json::json!(1.0));
                }
                let line = serde_json::json!({"fn": f.name, "args": args}).to_string();
                let answer = eval_line(&line);
                if let Some(e) = answer.get("error").and_then(|v| v.as_str()) {
                    prop_assert!(e.starts_with(f.name), "{line} → {e}");
                    if how == 2 {
                        prop_assert!(e.contains("not_an_argument"), "{line} → {e}");
                    }
                    if how < 2 {
                        // The wrong argument is named, unless an earlier argument (all 1.0,
                        // possibly out of its model's range) was refused first.
                        prop_assert!(
                            e.contains(target) || e.contains("range") || e.contains("must"),
                            "{line} → {e}"
                        );
                    }
                } else {
                    prop_assert!(answer.get("ok").is_some(), "{line} → {answer}");
                    // A missing argument or an unknown one is never accepted.
                    prop_assert!(how == 0, "{line} → {answer}");
                }
                Ok(())
            },
        )
        .unwrap();
    eprintln!(
        "oracle_lines_with_one_wrong_argument: {} cases, no panic",
        tried.get()
    );
}

#[test]
fn checkpoint_reader_on_arbitrary_bytes() {
    use magbed::run::Checkpoint;
    let path = std::path::Path::new("fuzz.mbck");
    let tried = Cell::new(0usize);
    let bytes = prop_oneof![
        proptest::collection::vec(any::<u8>(), 0..200),
        // Past the magic and version, so the checksum and the payload are exercised.
        proptest::collection::vec(any::<u8>(), 0..200).prop_map(|tail| {
            let mut b = b"MAGBEDCK".to_vec();
            b.extend_from_slice(&magbed::run::checkpoint::FORMAT_VERSION.to_le_bytes());
            b.extend(tail);
            b
        }),
    ];
    runner(108)
        .run(&bytes, |bytes| {
            tried.set(tried.get() + 1);
            match Checkpoint::from_bytes(&bytes, path) {
                Ok(_) => prop_assert!(false, "random bytes accepted as a checkpoint"),
                Err(e) => prop_assert!(e.to_string().starts_with("fuzz.mbck"), "{e}"),
            }
            Ok(())
        })
        .unwrap();
    eprintln!(
        "checkpoint_reader_on_arbitrary_bytes: {} cases, no panic",
        tried.get()
    );
}
