//! Reading the crate's source for `architecture_layers.rs`: files, their
//! code without comments and strings, and the module paths they reference.

use std::fs;
use std::path::Path;
/// A source file: its path below `src/` (with `/`) and its text.
pub struct Source {
    pub path: String,
    pub text: String,
}

/// The module path of a file: `solve/auto/seeds.rs` is `[solve, auto,
/// seeds]`, `solve/auto/mod.rs` is `[solve, auto]`, `lib.rs` is `[]`.
pub fn module_path(path: &str) -> Vec<String> {
    let stem = path.trim_end_matches(".rs");
    let mut parts: Vec<String> = stem.split('/').map(String::from).collect();
    if parts.last().is_some_and(|p| p == "mod" || p == "lib") {
        parts.pop();
    }
    parts
}

/// The code of a file without comments (line, doc and block comments) and
/// without the contents of string literals.
pub fn code_only(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let b: Vec<char> = text.chars().collect();
    let (mut i, mut depth) = (0, 0usize);
    while i < b.len() {
        if depth > 0 {
            if b[i] == '*' && b.get(i + 1) == Some(&'/') {
                depth -= 1;
                i += 2;
            } else if b[i] == '/' && b.get(i + 1) == Some(&'*') {
                depth += 1;
                i += 2;
            } else {
                i += 1;
            }
            continue;
        }
        match (b[i], b.get(i + 1)) {
            ('/', Some('/')) => {
                while i < b.len() && b[i] != '\n' {
                    i += 1;
                }
            }
            ('/', Some('*')) => {
                depth = 1;
                i += 2;
            }
            ('"', _) => {
                out.push('"');
                i += 1;
                while i < b.len() && b[i] != '"' {
                    i += if b[i] == '\\' { 2 } else { 1 };
                }
                out.push('"');
                i += 1;
            }
            (c, _) => {
                out.push(c);
                i += 1;
            }
        }
    }
    out
}

/// Every path the code references, resolved to absolute module paths
/// (`crate::a::b::C` gives `[a, b, C]`); `use crate::{a::b, c}` gives both.
pub fn references(source: &Source) -> Vec<Vec<String>> {
    let code = code_only(&source.text);
    let here = module_path(&source.path);
    let chars: Vec<char> = code.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let starts_word = i == 0 || !(chars[i - 1].is_alphanumeric() || chars[i - 1] == '_');
        let rest: String = chars[i..chars.len().min(i + 7)].iter().collect();
        let (base, skip) = if starts_word && rest.starts_with("crate::") {
            (Vec::new(), 7)
        } else if starts_word && rest.starts_with("super::") {
            let mut base = here.clone();
            let mut j = i;
            while chars[j..].iter().collect::<String>().starts_with("super::") {
                base.pop();
                j += 7;
            }
            (base, j - i)
        } else {
            i += 1;
            continue;
        };
        i += skip;
        for tail in path_tails(&chars, &mut i) {
            let mut full = base.clone();
            full.extend(tail);
            out.push(full);
        }
    }
    out
}

/// Reads `a::b::C`, `a::{b, c::D}` or `{a, b}` at `i`; the paths it names.
pub fn path_tails(chars: &[char], i: &mut usize) -> Vec<Vec<String>> {
    let mut prefix = Vec::new();
    loop {
        if chars.get(*i) == Some(&'{') {
            *i += 1;
            let mut all = Vec::new();
            loop {
                while chars
                    .get(*i)
                    .is_some_and(|c| c.is_whitespace() || *c == ',')
                {
                    *i += 1;
                }
                match chars.get(*i) {
                    None => return all,
                    Some('}') => {
                        *i += 1;
                        return all;
                    }
                    _ => {}
                }
                let before = *i;
                for tail in path_tails(chars, i) {
                    let mut full = prefix.clone();
                    full.extend(tail);
                    all.push(full);
                }
                // Skip anything else up to the next item (`as x`, `self`).
                while chars.get(*i).is_some_and(|c| *c != ',' && *c != '}') {
                    *i += 1;
                }
                if *i == before {
                    *i += 1;
                }
            }
        }
        let start = *i;
        while chars
            .get(*i)
            .is_some_and(|c| c.is_alphanumeric() || *c == '_')
        {
            *i += 1;
        }
        if *i == start {
            return vec![prefix];
        }
        prefix.push(chars[start..*i].iter().collect());
        if chars.get(*i) == Some(&':') && chars.get(*i + 1) == Some(&':') {
            *i += 2;
        } else {
            return vec![prefix];
        }
    }
}

/// Every `.rs` file below `dir`, paths relative to `root` (with `/`),
/// sorted.
pub fn read_sources(dir: &Path, root: &Path, out: &mut Vec<Source>) {
    let mut entries: Vec<_> = fs::read_dir(dir).expect("readable src").flatten().collect();
    entries.sort_by_key(|e| e.path());
    for e in entries {
        let p = e.path();
        if p.is_dir() {
            read_sources(&p, root, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            let rel = p
                .strip_prefix(root)
                .expect("below src")
                .to_string_lossy()
                .replace('\\', "/");
            out.push(Source {
                path: rel,
                text: fs::read_to_string(&p).expect("utf-8 source"),
            });
        }
    }
}
