//! The repository stands alone: no tracked document, source file or scenario cites a file the
//! repository lacks. Every `name.md` mentioned in a `.md`, `.rs`, `.toml`, `.sh` or `.csv`
//! file, and every relative Markdown link, must resolve inside the repository (from the
//! citing file's folder or a folder above it, or from `docs/`), and nothing may point outside
//! it (the development notes the project was written from are not part of it).

use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .expect("repository root")
}

/// Files to check: every file with a checked extension, skipping build output (`target`) and
/// hidden folders (`.git`), plus the CI scripts.
fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        let name = e.file_name().to_string_lossy().into_owned();
        if p.is_dir() {
            if name != "target" && (!name.starts_with('.') || name == ".ci") {
                files(&p, out);
            }
        } else if ["md", "rs", "toml", "sh", "csv"]
            .iter()
            .any(|x| p.extension().is_some_and(|e| e == *x))
            || p.parent().and_then(Path::file_name) == Some(".ci".as_ref())
        {
            out.push(p);
        }
    }
}

/// The `*.md` names a text mentions (a path of `[A-Za-z0-9_./-]` characters ending in `.md`).
fn md_mentions(text: &str) -> Vec<&str> {
    let b = text.as_bytes();
    let is_path = |c: u8| c.is_ascii_alphanumeric() || b"_-./".contains(&c);
    let mut out = Vec::new();
    let mut i = 0;
    while let Some(k) = text[i..].find(".md") {
        let end = i + k + 3;
        let mut start = i + k;
        while start > 0 && is_path(b[start - 1]) {
            start -= 1;
        }
        let followed = b
            .get(end)
            .is_some_and(|&c| c.is_ascii_alphanumeric() || c == b'_');
        if !followed && start < i + k {
            out.push(text[start..end].trim_start_matches("./"));
        }
        i = end;
    }
    out
}

/// Relative link targets of Markdown links `[text](target)`, without `#anchors`.
fn md_links(text: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(k) = rest.find("](") {
        rest = &rest[k + 2..];
        let Some(close) = rest.find(')') else { break };
        let target = rest[..close].split('#').next().unwrap_or("").trim();
        if !target.is_empty()
            && !target.contains("://")
            && !target.starts_with("mailto:")
            && !target.contains(' ')
        {
            out.push(target);
        }
        rest = &rest[close..];
    }
    out
}

#[test]
fn no_document_or_source_cites_a_file_the_repository_lacks() {
    let root = root();
    let mut all = Vec::new();
    files(&root, &mut all);
    assert!(
        all.len() > 50,
        "found only {} files under {}",
        all.len(),
        root.display()
    );
    let this_file = Path::new(file!()).file_name().expect("file name");
    // Names of the development notes, built so that this file does not cite them itself.
    let outside = [
        format!("{}.md", "physics"),
        format!("{}/shared", ".."),
        format!("{}/shared", "/work"),
        format!("{}-platform-dynamics", "sara"),
        format!("{}-body-and-earth", "rigid"),
    ];
    let mut problems = Vec::new();
    for path in &all {
        if path.file_name() == Some(this_file) {
            continue;
        }
        let Ok(text) = std::fs::read_to_string(path) else {
            continue;
        };
        let rel = path
            .strip_prefix(&root)
            .unwrap_or(path)
            .display()
            .to_string();
        let dir = path.parent().unwrap_or(&root);
        for (n, line) in text.lines().enumerate() {
            for o in &outside {
                if line.contains(o.as_str()) {
                    problems.push(format!(
                        "{rel}:{}: cites `{o}`, outside the repository",
                        n + 1
                    ));
                }
            }
            let is_md = path.extension().is_some_and(|e| e == "md");
            let links = if is_md { md_links(line) } else { Vec::new() };
            for m in md_mentions(line).into_iter().chain(links) {
                // From the file's folder or any folder above it (a crate's manifest directory
                // in `concat!(env!("CARGO_MANIFEST_DIR"), "/../../README.md")`), or docs/.
                let m = m.trim_start_matches('/');
                let found = dir
                    .ancestors()
                    .take_while(|a| a.starts_with(&root))
                    .map(|a| a.join(m))
                    .chain([root.join("docs").join(m)])
                    .any(|p| p.exists());
                if !found {
                    problems.push(format!("{rel}:{}: `{m}` is not in the repository", n + 1));
                }
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn mentions_and_links_are_found() {
    assert_eq!(
        md_mentions("see docs/models.md §2, `README.md`; the .md files; x.mdx"),
        ["docs/models.md", "README.md"]
    );
    assert_eq!(
        md_links("[a](models.md#eq-1), [b](https://x.org/a.md), [c](figures/f.png)"),
        ["models.md", "figures/f.png"]
    );
}
