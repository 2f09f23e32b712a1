//! Docs and command line in step (issue 26): every flag README.md and docs/usage.md name exists
//! in some `vkray <command> --help`, and every flag a `--help` shows is documented in
//! docs/usage.md. A renamed, added or removed flag fails here until the docs follow.

mod common;

use std::collections::{BTreeMap, BTreeSet};

const COMMANDS: [&str; 9] = ["render", "animate", "view", "probe", "compare", "bench", "info", "completions", "man"];

/// Flags of other programs the docs mention (cargo's, a test harness's): not vkray's.
const NOT_VKRAY: [&str; 9] =
    ["--release", "--test", "--nocapture", "--example", "--path", "--lib", "--no-run", "--skip", "--no-fail-fast"];

/// Every `--flag` in `text`.
fn flags(text: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let bytes = text.as_bytes();
    let mut i = 0;
    while let Some(at) = text[i..].find("--") {
        let start = i + at;
        let before = start.checked_sub(1).map(|b| bytes[b]);
        let mut end = start + 2;
        while end < bytes.len()
            && (bytes[end].is_ascii_lowercase() || bytes[end].is_ascii_digit() || bytes[end] == b'-')
        {
            end += 1;
        }
        let flag = text[start..end].trim_end_matches('-');
        // A flag starts a word (not the middle of `a--b` or a `---` rule) and has a letter.
        let starts_word = before.is_none_or(|b| !(b.is_ascii_alphanumeric() || b == b'-'));
        if starts_word && flag.len() > 2 && bytes[start + 2].is_ascii_lowercase() {
            out.insert(flag.to_string());
        }
        i = end.max(start + 2);
    }
    out
}

fn help_flags() -> BTreeMap<String, Vec<&'static str>> {
    let mut all: BTreeMap<String, Vec<&str>> = BTreeMap::new();
    for cmd in COMMANDS {
        let o = common::vkray(&[cmd, "--help"], &[]);
        assert!(o.status.success(), "vkray {cmd} --help: {}", common::text(&o));
        let help = String::from_utf8_lossy(&o.stdout).into_owned();
        // Only the options list: the examples after it are documented usage, not definitions.
        let options = help.split("Example").next().unwrap();
        for f in flags(options) {
            all.entry(f).or_default().push(cmd);
        }
    }
    all
}

#[test]
fn every_documented_flag_exists_and_every_flag_is_documented() {
    let help = help_flags();
    assert!(help.contains_key("--soft-shadows") && help.contains_key("--quality"), "{help:?}");
    let read = |p: &str| std::fs::read_to_string(common::project().join(p)).unwrap();
    let usage = read("docs/usage.md");
    let mut problems = vec![];
    for (doc, text) in [("README.md", read("README.md")), ("docs/usage.md", usage.clone())] {
        for f in flags(&text) {
            if !help.contains_key(&f) && !NOT_VKRAY.contains(&f.as_str()) {
                problems.push(format!("{doc} names {f}, which no `vkray <command> --help` has"));
            }
        }
    }
    let documented = flags(&usage);
    for (f, cmds) in &help {
        if f != "--help" && f != "--version" && !documented.contains(f) {
            problems.push(format!("{f} ({}) is not in docs/usage.md", cmds.join(", ")));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn flags_are_read_as_words() {
    let got = flags("use --soft-shadows 5, `--aov depth` and --x; not a--b, ---, or -- alone");
    assert_eq!(got.into_iter().collect::<Vec<_>>(), ["--aov", "--soft-shadows", "--x"]);
}

/// `vkray completions SHELL` writes a script that names the subcommands and flags, and `vkray
/// man` a roff page; both come from the same definition as `--help`.
#[test]
fn completions_and_the_man_page_come_from_the_definition() {
    for shell in ["bash", "zsh", "fish"] {
        let o = common::vkray(&["completions", shell], &[]);
        assert!(o.status.success(), "{shell}: {}", common::text(&o));
        let script = String::from_utf8_lossy(&o.stdout);
        assert!(script.contains("soft-shadows") && script.contains("animate"), "{shell}: {script}");
    }
    // Values that are not paths complete as nothing, paths as file names (issue 36 item 8: bash
    // offered file names for --soft-shadows).
    let bash = String::from_utf8_lossy(&common::vkray(&["completions", "bash"], &[]).stdout).into_owned();
    let completes = |flag: &str| -> String {
        let at = bash.find(&format!("{flag})")).unwrap_or_else(|| panic!("no {flag} in the bash script"));
        bash[at..].lines().nth(1).unwrap_or_default().to_string()
    };
    for flag in ["--soft-shadows", "--device", "--width", "--frames", "--spp"] {
        assert!(!completes(flag).contains("compgen -f"), "bash completes file names for {flag}: {}", completes(flag));
    }
    for flag in ["--output", "--rays"] {
        assert!(completes(flag).contains("compgen -f"), "bash should complete file names for {flag}");
    }
    let o = common::vkray(&["man"], &[]);
    assert!(o.status.success(), "{}", common::text(&o));
    let page = String::from_utf8_lossy(&o.stdout);
    assert!(page.starts_with(".ie") || page.contains(".TH"), "not roff: {page}");
    assert!(page.contains("render") && page.contains("vkray"), "{page}");
    let bad = common::vkray(&["completions", "tcsh"], &[]);
    assert!(!bad.status.success() && common::text(&bad).contains("tcsh"), "{}", common::text(&bad));
}

/// Issue 36 item 7: a man page per subcommand that documents its flags (every flag its `--help`
/// shows), the top page's SEE ALSO names only pages that `vkray man --dir` writes, and an unknown
/// subcommand is refused with the list.
#[test]
fn every_subcommand_has_a_man_page_with_its_flags() {
    let dir = tempfile::tempdir().unwrap();
    let o = common::vkray(&["man", "--dir", dir.path().to_str().unwrap()], &[]);
    assert!(o.status.success(), "{}", common::text(&o));
    let written: Vec<String> =
        std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    assert!(!written.iter().any(|n| n.contains(".tmp") || n.starts_with('.')), "{written:?}");
    let top = std::fs::read_to_string(dir.path().join("vkray.1")).unwrap();
    for sub in COMMANDS {
        let file = format!("vkray-{sub}.1");
        assert!(written.contains(&file), "no {file} among {written:?}");
        let page = std::fs::read_to_string(dir.path().join(&file)).unwrap();
        let printed = common::vkray(&["man", sub], &[]);
        assert!(printed.status.success(), "{}", common::text(&printed));
        assert_eq!(String::from_utf8_lossy(&printed.stdout), page, "`vkray man {sub}` and {file} differ");
        let help = String::from_utf8_lossy(&common::vkray(&[sub, "--help"], &[]).stdout).into_owned();
        let options = help.split("Examples:").next().unwrap_or_default();
        for flag in flags(options) {
            // roff escapes a hyphen as \-.
            let roff = flag.replace('-', "\\-");
            assert!(page.contains(&roff), "{file} does not document {flag}");
        }
        assert!(top.contains(&format!("vkray\\-{sub}(1)")), "vkray.1 does not point to vkray-{sub}(1)");
    }
    let bad = common::vkray(&["man", "rendr"], &[]);
    assert!(!bad.status.success() && common::text(&bad).contains("render"), "{}", common::text(&bad));
}

/// Every relative link in README.md and docs/*.md points at a file that exists (pages moved
/// out of the README keep their links working).
#[test]
fn every_relative_link_resolves() {
    let root = common::project();
    let mut pages = vec![root.join("README.md")];
    pages.extend(
        std::fs::read_dir(root.join("docs"))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "md")),
    );
    let mut broken = vec![];
    for page in &pages {
        let text = std::fs::read_to_string(page).unwrap();
        for part in text.split("](").skip(1) {
            let target = part.split(')').next().unwrap().split('#').next().unwrap();
            if target.is_empty() || target.contains("://") || target.starts_with("mailto:") {
                continue;
            }
            if !page.parent().unwrap().join(target).exists() {
                broken.push(format!("{}: {target}", page.strip_prefix(&root).unwrap().display()));
            }
        }
    }
    assert!(broken.is_empty(), "links to nothing: {broken:?}");
}
