//! Every example command of the documentation runs: the fenced shell blocks of README.md and
//! docs/*.md, and the `Examples:` of every `--help` text, executed against the built binary.
//!
//! The rules (a new example falls under them without touching this file):
//! - A ```` ```sh ```` or ```` ```bash ```` block that mentions `sarasim` is a script: it runs
//!   whole with `sh -e` (so a failing command fails it) in a scratch directory holding a copy
//!   of `scenarios/`, with the built `sarasim` first on `PATH`. The blocks of one document run
//!   in document order in the same directory (a later block may use an earlier one's output).
//!   A block that calls a program the test does not provide (cargo, a batch scheduler, GNU
//!   parallel, duckdb, python3 and pip: [`FOREIGN`]) is a recipe for that program and is left
//!   out.
//! - A ```` ```console ```` block is a transcript: each `$ command` line runs the same way and
//!   the lines under it, up to the next `$`, must appear, in order and contiguous, in its
//!   standard output or its standard error; `$ echo $?` is followed by the exit code the
//!   command before it must return. A command of a transcript without `$ echo $?` must exit 0.
//! - In `--help`, each line of the `Examples:` paragraph that starts with `sarasim` runs, in
//!   order, in one scratch directory per help page, and must exit 0.
//! - Shrinking (the one change made to a command): `--runs N` above [`RUNS_CAP`] runs
//!   [`RUNS_CAP`] runs, so that the 10 000- and 1 000 000-run campaigns of the docs take
//!   seconds. Shards and merges of one campaign are all capped alike, so they still fit.
//! - A command gets [`TIMEOUT`] before it counts as hung.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The largest `--runs` a documented campaign runs with here.
const RUNS_CAP: u64 = 12;

/// How long one script or command may run.
const TIMEOUT: Duration = Duration::from_secs(600);

/// Programs whose blocks are recipes for a tool this test does not run.
const FOREIGN: &[&str] = &[
    "cargo",
    "sbatch",
    "srun",
    "squeue",
    "condor_submit",
    "condor_wait",
    "parallel",
    "duckdb",
    // The Python package's set-up and one-liners: crates/sarasim-py/tests (pytest, run by
    // .ci/run in a virtual environment) runs them.
    "python3",
    "pip",
    ".venv/bin/python",
    ".venv/bin/pip",
];

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// What a documentation example expects.
#[derive(Debug)]
enum Example {
    /// A shell block, run whole; must exit 0.
    Script { line: usize, text: String },
    /// One transcript command, its shown output lines and the exit code it must return.
    Transcript {
        line: usize,
        command: String,
        output: Vec<String>,
        exit: i32,
    },
}

/// The first word of each command of a shell block (after `VAR=value` prefixes and keywords
/// such as `for`/`do`), to find the programs it calls.
fn programs(script: &str) -> Vec<String> {
    let mut out = Vec::new();
    for raw in script.lines() {
        let line = raw.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        for part in line.split(['|', ';', '&']) {
            let mut words = part.split_whitespace().skip_while(|w| {
                w.contains('=') && !w.starts_with('-')
                    || matches!(*w, "do" | "then" | "done" | "fi" | "else" | "!")
            });
            if let Some(w) = words.next() {
                let w = w.trim_start_matches("$(");
                out.push(w.to_owned());
            }
        }
    }
    out
}

/// The examples of one Markdown document.
fn markdown_examples(text: &str) -> (Vec<Example>, Vec<(usize, String)>) {
    let mut examples = Vec::new();
    let mut skipped = Vec::new();
    let mut lines = text.lines().enumerate();
    while let Some((i, line)) = lines.next() {
        let Some(info) = line.trim_start().strip_prefix("```") else {
            continue;
        };
        let info = info.trim().to_owned();
        let mut body: Vec<&str> = Vec::new();
        for (_, l) in lines.by_ref() {
            if l.trim_start().starts_with("```") {
                break;
            }
            body.push(l);
        }
        let line_no = i + 1;
        match info.as_str() {
            "sh" | "bash" | "shell" => {
                let script = body.join("\n");
                if !script.contains("sarasim") {
                    continue;
                }
                let foreign: Vec<String> = programs(&script)
                    .into_iter()
                    .filter(|p| FOREIGN.contains(&p.as_str()))
                    .collect();
                if foreign.is_empty() {
                    examples.push(Example::Script {
                        line: line_no,
                        text: script,
                    });
                } else {
                    skipped.push((line_no, foreign.join(", ")));
                }
            }
            "console" => {
                let mut current: Option<(usize, String, Vec<String>)> = None;
                let mut pending: Vec<(usize, String, Vec<String>)> = Vec::new();
                for (k, l) in body.iter().enumerate() {
                    if let Some(cmd) = l.strip_prefix("$ ") {
                        if let Some(c) = current.take() {
                            pending.push(c);
                        }
                        current = Some((line_no + 1 + k, cmd.trim().to_owned(), Vec::new()));
                    } else if let Some(c) = current.as_mut() {
                        c.2.push(l.trim_end().to_owned());
                    }
                }
                pending.extend(current);
                let mut it = pending.into_iter().peekable();
                while let Some((line, command, output)) = it.next() {
                    if command == "echo $?" {
                        continue;
                    }
                    let exit = match it.peek() {
                        Some((_, c, out)) if c == "echo $?" => out
                            .first()
                            .and_then(|s| s.trim().parse().ok())
                            .expect("`$ echo $?` is followed by an exit code"),
                        _ => 0,
                    };
                    examples.push(Example::Transcript {
                        line,
                        command,
                        output,
                        exit,
                    });
                }
            }
            _ => {}
        }
    }
    (examples, skipped)
}

/// `--runs N` with N above the cap becomes `--runs RUNS_CAP`.
fn shrink(script: &str) -> String {
    let mut out = String::with_capacity(script.len());
    let mut rest = script;
    while let Some(i) = rest.find("--runs ") {
        let (head, tail) = rest.split_at(i + "--runs ".len());
        out.push_str(head);
        let digits: String = tail.chars().take_while(|c| c.is_ascii_digit()).collect();
        match digits.parse::<u64>() {
            Ok(n) if n > RUNS_CAP => out.push_str(&RUNS_CAP.to_string()),
            _ => out.push_str(&digits),
        }
        rest = &tail[digits.len()..];
    }
    out.push_str(rest);
    out
}

/// A scratch directory with a copy of `scenarios/`.
fn workdir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sarasim-examples-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    copy_dir(&repo().join("scenarios"), &dir.join("scenarios"));
    dir
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), target).unwrap();
        }
    }
}

/// Exit code, standard output and standard error of `sh -e -c script` in `dir`.
fn sh(dir: &Path, script: &str) -> (Option<i32>, String, String) {
    let bin = PathBuf::from(env!("CARGO_BIN_EXE_sarasim"));
    let path = format!(
        "{}:{}",
        bin.parent().unwrap().display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let out_file = dir.join(".example-stdout");
    let err_file = dir.join(".example-stderr");
    let mut child = Command::new("sh")
        .arg("-e")
        .arg("-c")
        .arg(script)
        .current_dir(dir)
        .env("PATH", path)
        .stdin(Stdio::null())
        .stdout(std::fs::File::create(&out_file).unwrap())
        .stderr(std::fs::File::create(&err_file).unwrap())
        .spawn()
        .expect("run sh");
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if start.elapsed() > TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            panic!("hung for {TIMEOUT:?}: {script}");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let read = |p: &Path| String::from_utf8_lossy(&std::fs::read(p).unwrap()).into_owned();
    (status.code(), read(&out_file), read(&err_file))
}

/// True when `expected` appears as contiguous lines of `text` (trailing spaces ignored).
fn shows(text: &str, expected: &[String]) -> bool {
    let lines: Vec<&str> = text.lines().map(str::trim_end).collect();
    let expected: Vec<&str> = expected.iter().map(|s| s.trim_end()).collect();
    let expected = match expected.iter().rposition(|l| !l.is_empty()) {
        Some(last) => &expected[..=last],
        None => return true,
    };
    lines.windows(expected.len()).any(|w| w == expected)
}

/// Runs the examples of `doc` (a path relative to the repository) and returns how many ran.
fn run_markdown(doc: &str) -> usize {
    let text = std::fs::read_to_string(repo().join(doc)).unwrap();
    let (examples, skipped) = markdown_examples(&text);
    for (line, programs) in &skipped {
        eprintln!("{doc}:{line}: a recipe for {programs}, not run here");
    }
    let dir = workdir(&doc.replace('/', "_"));
    for e in &examples {
        match e {
            Example::Script { line, text } => {
                let (code, out, err) = sh(&dir, &shrink(text));
                assert_eq!(
                    code,
                    Some(0),
                    "{doc}:{line}: the block failed:\n{text}\nstdout:\n{out}\nstderr:\n{err}"
                );
            }
            Example::Transcript {
                line,
                command,
                output,
                exit,
            } => {
                let (code, out, err) = sh(&dir, &shrink(command));
                assert_eq!(
                    code,
                    Some(*exit),
                    "{doc}:{line}: `{command}` exit code\nstdout:\n{out}\nstderr:\n{err}"
                );
                assert!(
                    shows(&out, output) || shows(&err, output),
                    "{doc}:{line}: `{command}` does not print what {doc} shows:\n{}\n\
                     stdout:\n{out}\nstderr:\n{err}",
                    output.join("\n")
                );
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    examples.len()
}

#[test]
fn readme_examples_run_and_print_what_they_show() {
    let n = run_markdown("README.md");
    // the tour, the located error, the whole flight: the extraction found them
    assert!(n >= 3, "README.md: only {n} examples found");
}

#[test]
fn docs_examples_run() {
    let mut docs: Vec<String> = std::fs::read_dir(repo().join("docs"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".md"))
        .map(|n| format!("docs/{n}"))
        .collect();
    docs.sort();
    let n: usize = docs.iter().map(|d| run_markdown(d)).sum();
    assert!(n >= 2, "docs/*.md: only {n} examples found");
}

/// The `Examples:` lines of a help text.
fn help_examples(help: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut inside = false;
    for line in help.lines() {
        if line.trim().starts_with("Examples") && line.trim_end().ends_with(':') {
            inside = true;
            continue;
        }
        if inside {
            let l = line.trim();
            if l.is_empty() {
                inside = false;
            } else if l.starts_with("sarasim ") {
                out.push(l.to_owned());
            }
        }
    }
    out
}

#[test]
fn help_examples_run() {
    let bin = env!("CARGO_BIN_EXE_sarasim");
    let pages: [&[&str]; 10] = [
        &[],
        &["run"],
        &["sweep"],
        &["montecarlo"],
        &["merge"],
        &["figures"],
        &["validate"],
        &["check"],
        &["init"],
        &["aero"],
    ];
    // Every subcommand `sarasim --help` lists has its page here.
    let top = Command::new(bin).arg("--help").output().unwrap();
    let top = String::from_utf8_lossy(&top.stdout).into_owned();
    let listed: Vec<&str> = top
        .lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|name| *name != "help")
        .collect();
    assert!(listed.len() >= 9, "{top}");
    for name in &listed {
        assert!(
            pages.iter().any(|p| p.first() == Some(name)),
            "`sarasim {name} --help` examples are not run"
        );
    }
    let mut total = 0;
    for page in pages {
        let o = Command::new(bin).args(page).arg("--help").output().unwrap();
        assert_eq!(o.status.code(), Some(0), "sarasim {page:?} --help");
        let help = String::from_utf8_lossy(&o.stdout).into_owned();
        let examples = help_examples(&help);
        let dir = workdir(&format!("help-{}", page.join("-")));
        for cmd in &examples {
            let (code, out, err) = sh(&dir, &shrink(cmd));
            assert_eq!(
                code,
                Some(0),
                "`sarasim {} --help` example `{cmd}` failed\nstdout:\n{out}\nstderr:\n{err}",
                page.join(" ")
            );
        }
        let _ = std::fs::remove_dir_all(&dir);
        total += examples.len();
    }
    assert!(total >= 10, "only {total} --help examples found");
}

#[test]
fn extraction_finds_scripts_transcripts_and_recipes() {
    let doc = "\
text\n\
```sh\n\
# a comment\n\
sarasim run scenarios/sara.toml --phase coast \\\n  --out out\n\
```\n\
```console\n\
$ sarasim run x.toml\n\
error: no\n\
$ echo $?\n\
2\n\
$ sarasim validate\n\
```\n\
```sh\n\
sbatch --wrap 'sarasim merge a b --out c'\n\
```\n\
```sh\n\
cargo test\n\
```\n";
    let (examples, skipped) = markdown_examples(doc);
    assert_eq!(examples.len(), 3, "{examples:?}");
    assert!(
        matches!(&examples[0], Example::Script { line: 2, text } if text.contains("--out out"))
    );
    assert!(matches!(
        &examples[1],
        Example::Transcript { command, output, exit: 2, .. }
            if command == "sarasim run x.toml" && output == &["error: no".to_owned()]
    ));
    assert!(matches!(&examples[2], Example::Transcript { exit: 0, .. }));
    assert_eq!(skipped, vec![(14, "sbatch".to_owned())]);
    assert_eq!(
        shrink("sarasim montecarlo a --runs 1000000 --seed 2 --runs 5"),
        format!("sarasim montecarlo a --runs {RUNS_CAP} --seed 2 --runs 5")
    );
}
