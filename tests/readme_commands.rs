//! The shell commands the documentation shows work as written.
//!
//! Every command of a ```sh block of `README.md`, `validation/README.md` and
//! `docs/VALIDATION_EARLIER.md`, and the usage
//! lines of `validation/vtk_readers.py`, is run by bash, line by line, exactly as written, in a
//! temporary folder laid out like the project (its files linked, `runs/` and
//! `validation/results/` fresh, so nothing in the checkout is overwritten). `cargo`, `magbed`,
//! `python3` and `pip` are `tests/readme_shim.sh` on a PATH of its own: `cargo run` runs the
//! binary cargo would pick (the package's `default-run`, read from `Cargo.toml`, or `--bin`)
//! from this test build instead of a nested cargo (which would wait on this build's lock), and
//! what would run long is shortened (the shim's header says how; the first run command of each
//! file runs one fluid step, the others stop at their first frame). A command must exit 0; a
//! whole-line comment `# …` right after a command is its expected output (`...` stands for
//! anything), which must appear in what it printed.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The project's root.
fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The `default-run` key of `Cargo.toml`'s `[package]`, if any.
fn default_run() -> Option<String> {
    let text = std::fs::read_to_string(root().join("Cargo.toml")).unwrap();
    let doc: toml::Table = toml::from_str(&text).unwrap();
    doc["package"]
        .get("default-run")
        .and_then(|v| v.as_str())
        .map(String::from)
}

/// The package's binary targets as cargo discovers them: `src/main.rs` (named after the
/// package) and every `src/bin/NAME.rs` or `src/bin/NAME/main.rs`.
fn binaries() -> Vec<String> {
    let mut names = Vec::new();
    if root().join("src/main.rs").is_file() {
        names.push(env!("CARGO_PKG_NAME").to_string());
    }
    for entry in std::fs::read_dir(root().join("src/bin")).unwrap().flatten() {
        let path = entry.path();
        if path.extension().is_some_and(|e| e == "rs") {
            names.push(path.file_stem().unwrap().to_string_lossy().to_string());
        } else if path.join("main.rs").is_file() {
            names.push(entry.file_name().to_string_lossy().to_string());
        }
    }
    names.sort();
    names
}

#[test]
fn cargo_run_without_bin_runs_magbed() {
    // With more than one binary, `cargo run` without `--bin` needs `default-run`, or it exits
    // with "could not determine which binary to run".
    let bins = binaries();
    assert!(
        bins.len() > 1,
        "this package has several binaries: {bins:?}"
    );
    assert_eq!(
        default_run().as_deref(),
        Some("magbed"),
        "Cargo.toml default-run"
    );
    assert!(bins.iter().any(|b| b == "magbed"));
}

/// One documented command: where it is written and the line itself, with the output it shows.
struct Documented {
    place: String,
    line: String,
    expected: Vec<String>,
}

/// The commands of every ```sh (or bash, shell) block of a Markdown file, a trailing `\`
/// joining lines.
fn markdown_commands(file: &str) -> Vec<Documented> {
    let text = std::fs::read_to_string(root().join(file)).unwrap();
    let mut out: Vec<Documented> = Vec::new();
    let mut in_block = false;
    let mut pending = String::new();
    let mut start = 0;
    // The previous line was a command or its output: a comment now is output.
    let mut after_command = false;
    for (n, line) in text.lines().enumerate() {
        let trimmed = line.trim();
        if !in_block {
            in_block = ["```sh", "```bash", "```shell"].contains(&trimmed);
            continue;
        }
        if trimmed == "```" {
            in_block = false;
            after_command = false;
            continue;
        }
        if let Some(comment) = trimmed.strip_prefix("# ") {
            if after_command && let Some(last) = out.last_mut() {
                last.expected.push(comment.to_string());
            }
            continue;
        }
        after_command = false;
        if trimmed.is_empty() {
            continue;
        }
        if pending.is_empty() {
            start = n + 1;
        }
        match trimmed.strip_suffix('\\') {
            Some(head) => {
                pending.push_str(head);
                pending.push(' ');
            }
            None => {
                pending.push_str(trimmed);
                out.push(Documented {
                    place: format!("{file}:{start}"),
                    line: std::mem::take(&mut pending),
                    expected: Vec::new(),
                });
                after_command = true;
            }
        }
    }
    assert!(!in_block, "{file}: a code block is not closed");
    out
}

/// The usage lines of `validation/vtk_readers.py`'s docstring (indented by four spaces).
fn vtk_readers_usage() -> Vec<Documented> {
    let file = "validation/vtk_readers.py";
    let text = std::fs::read_to_string(root().join(file)).unwrap();
    text.lines()
        .enumerate()
        .filter(|(_, l)| {
            l.strip_prefix("    ").is_some_and(|c| {
                ["pip ", "cargo ", "python3 "]
                    .iter()
                    .any(|p| c.starts_with(p))
            })
        })
        .map(|(n, l)| Documented {
            place: format!("{file}:{}", n + 1),
            line: l.trim().to_string(),
            expected: Vec::new(),
        })
        .collect()
}

/// A folder laid out like the project: every top-level entry linked but `target`, `runs` and
/// `validation`, which is a folder of its own with every entry linked but `results`.
fn project_copy(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("magbed-readme-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("validation/results")).unwrap();
    let link = |from: &Path, to: &Path| std::os::unix::fs::symlink(from, to).unwrap();
    for entry in std::fs::read_dir(root()).unwrap().flatten() {
        let name = entry.file_name();
        if ![".git", "target", "runs", "validation"].contains(&name.to_str().unwrap_or("")) {
            link(&entry.path(), &dir.join(&name));
        }
    }
    for entry in std::fs::read_dir(root().join("validation"))
        .unwrap()
        .flatten()
    {
        if entry.file_name() != "results" {
            link(
                &entry.path(),
                &dir.join("validation").join(entry.file_name()),
            );
        }
    }
    // The shim under each name it stands for.
    let shims = dir.join(".shims");
    std::fs::create_dir_all(&shims).unwrap();
    for name in ["cargo", "magbed", "python3", "pip"] {
        link(&root().join("tests/readme_shim.sh"), &shims.join(name));
    }
    dir
}

/// `text` contains the parts of `pattern` between its `...`, in order.
fn shows(text: &str, pattern: &str) -> bool {
    let mut rest = text;
    for part in pattern.split("...") {
        match rest.find(part) {
            Some(at) => rest = &rest[at + part.len()..],
            None => return false,
        }
    }
    true
}

/// Runs every command in `dir` ([`project_copy`]), each line by bash as written.
fn run_all(dir: &Path, commands: &[Documented]) {
    assert!(!commands.is_empty(), "no commands found");
    let first_run = commands
        .iter()
        .find(|d| d.line.contains("-- run") || d.line.contains("magbed run"))
        .map(|d| d.place.clone());
    let magbed = PathBuf::from(env!("CARGO_BIN_EXE_magbed"));
    let examples = magbed.parent().unwrap().join("examples");
    let path = format!(
        "{}:{}",
        dir.join(".shims").display(),
        std::env::var("PATH").unwrap_or_default()
    );
    for doc in commands {
        // The first run command (the README's main run) for one fluid step (0.01 s), every
        // other run only to its first frame (an end time short of one step: the case is read,
        // the bed built, the first frame, the summary and the plots written), which keeps
        // this test cheap in an unoptimised build.
        let end_time = if Some(doc.place.as_str()) == first_run.as_deref() {
            "0.01"
        } else {
            "1e-9"
        };
        let out = Command::new("bash")
            .args(["-c", &format!("set -euo pipefail\n{}", doc.line)])
            .current_dir(dir)
            .env("PATH", &path)
            .env("README_DEFAULT_RUN", default_run().unwrap_or_default())
            .env("README_END_TIME", end_time)
            .env("README_EXAMPLES", &examples)
            .env("README_BIN_magbed", env!("CARGO_BIN_EXE_magbed"))
            .env(
                "README_BIN_validate_table_5_1",
                env!("CARGO_BIN_EXE_validate_table_5_1"),
            )
            .env("README_BIN_bench_dem", env!("CARGO_BIN_EXE_bench_dem"))
            .env(
                "README_BIN_bench_coupled",
                env!("CARGO_BIN_EXE_bench_coupled"),
            )
            .output()
            .expect("run bash");
        let stdout = String::from_utf8_lossy(&out.stdout);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            out.status.success(),
            "{}: `{}` failed ({}):\n{stderr}",
            doc.place,
            doc.line,
            out.status
        );
        for e in &doc.expected {
            assert!(
                shows(&stdout, e),
                "{}: `{}` should print {e}, printed:\n{stdout}",
                doc.place,
                doc.line
            );
        }
    }
}

#[test]
fn readme_commands_work_as_written() {
    let dir = project_copy("readme");
    run_all(&dir, &markdown_commands("README.md"));
    // The first command writes the run where the README says.
    let summary = std::fs::read_to_string(dir.join("runs/default/summary.json")).unwrap();
    let summary: serde_json::Value = serde_json::from_str(&summary).unwrap();
    assert_eq!(summary["status"], "completed");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn validation_commands_work_as_written() {
    let dir = project_copy("validation");
    let mut commands = markdown_commands("validation/README.md");
    commands.extend(markdown_commands("docs/VALIDATION_EARLIER.md"));
    commands.extend(vtk_readers_usage());
    run_all(&dir, &commands);
    assert!(dir.join("validation/results/table_5_1_3d.csv").is_file());
    let _ = std::fs::remove_dir_all(&dir);
}
