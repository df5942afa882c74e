//! Installation honesty (issue 15 item 14): the package is not on PyPI, so
//! no document, docstring or error message may tell a user to
//! `pip install monorail-vbi` (with or without extras); the README says
//! how to install from a clone. Reference: the repository's own text.

use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn text_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        if p.is_dir() {
            if !name.starts_with('.') && name != "target" && name != "node_modules" {
                text_files(&p, out);
            }
        } else if [".md", ".py", ".pyi", ".rs", ".toml"]
            .iter()
            .any(|x| name.ends_with(x))
        {
            out.push(p);
        }
    }
}

#[test]
fn nothing_says_pip_install_monorail_vbi_and_the_readme_says_how() {
    let mut files = vec![root().join("README.md")];
    for d in ["docs", "python", "crates", "examples", "scripts"] {
        text_files(&root().join(d), &mut files);
    }
    assert!(files.len() > 50, "{} files", files.len());
    // Spelled in two pieces, so that this file does not match itself.
    let bad = [
        format!("pip install {}", "monorail-vbi"),
        format!("{}[", "monorail-vbi"),
    ];
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        for b in &bad {
            assert!(!text.contains(b.as_str()), "{} says `{b}`", f.display());
        }
    }
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    for needle in [
        "not on PyPI",
        "cargo install --path crates/cli",
        "pip wheel . --no-deps",
        "maturin build --release",
        "monorail-vbi completions",
        "Rust** 1.89",
    ] {
        assert!(readme.contains(needle), "README lacks `{needle}`");
    }
}
