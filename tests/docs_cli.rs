//! Docs and command line in step (issues 26 and 38), per subcommand. Every page (README.md and
//! every docs/ page) is read for flags: a flag after `vkray SUB` (in a command of a code block,
//! which its indented lines continue, or in a code span; `cargo run ... -- SUB` counts) must be a
//! flag of SUB; a flag in prose must be one of some subcommand's, and on a page about one
//! subcommand (`PAGE_SUBJECT`) one of that subcommand's. Every flag a subcommand has is in
//! docs/usage.md under that subcommand, and no help text a user reads names a Rust path. A
//! renamed, added, removed or misplaced flag fails here until the docs follow.

mod common;

use std::collections::{BTreeMap, BTreeSet};

const COMMANDS: [&str; 9] = ["render", "animate", "view", "probe", "compare", "bench", "info", "completions", "man"];

/// Flags of other programs the docs name in prose (cargo's, a test harness's, GNU parallel's,
/// Slurm's): not vkray's. Code-block lines that run no vkray command are not read at all.
const NOT_VKRAY: [&str; 13] = [
    "--release",
    "--test",
    "--nocapture",
    "--example",
    "--path",
    "--lib",
    "--no-run",
    "--skip",
    "--no-fail-fast",
    "--bench",
    "--features",
    "--sshlogin",
    "--return",
];

/// Pages about one subcommand: their prose flags are that subcommand's.
const PAGE_SUBJECT: [(&str, &str); 3] =
    [("docs/export.md", "animate"), ("docs/viewer.md", "view"), ("docs/render-farm.md", "animate")];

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

/// A subcommand's flags: `--long` names, and `-s` names as the long ones they stand for.
#[derive(Debug)]
struct Flags {
    longs: BTreeSet<String>,
    shorts: BTreeMap<String, String>,
}

impl Flags {
    fn has(&self, flag: &str) -> bool {
        self.longs.contains(flag) || self.shorts.contains_key(flag)
    }

    /// The long name of `flag` (itself if it is one).
    fn long<'a>(&'a self, flag: &'a str) -> &'a str {
        self.shorts.get(flag).map(String::as_str).unwrap_or(flag)
    }
}

/// Each subcommand's flags, from the definition `--help` and the man pages are
/// rendered from.
fn definition() -> BTreeMap<String, Flags> {
    let mut cmd = vkray::cli::command();
    cmd.build();
    let subs: BTreeMap<String, Flags> = cmd
        .get_subcommands()
        // clap's own `help` subcommand is no vkray command.
        .filter(|s| !s.is_hide_set() && s.get_name() != "help")
        .map(|s| {
            let args: Vec<&clap::Arg> = s.get_arguments().filter(|a| !a.is_hide_set()).collect();
            let longs = args.iter().filter_map(|a| a.get_long()).map(|l| format!("--{l}")).collect();
            let shorts = args
                .iter()
                .filter_map(|a| Some((format!("-{}", a.get_short()?), format!("--{}", a.get_long()?))))
                .collect();
            (s.get_name().to_string(), Flags { longs, shorts })
        })
        .collect();
    assert_eq!(subs.keys().map(String::as_str).collect::<Vec<_>>(), {
        let mut c = COMMANDS.to_vec();
        c.sort();
        c
    });
    subs
}

/// Every `-x` (one letter) word in `text`: a short flag, in a command's arguments.
fn shorts(text: &str) -> BTreeSet<String> {
    text.split(|c: char| c.is_whitespace() || "[]()`,|".contains(c))
        .filter(|w| w.len() == 2 && w.starts_with('-') && w.as_bytes()[1].is_ascii_alphabetic())
        .map(String::from)
        .collect()
}

/// A flag a page names: at which line, and under which subcommand (None: in prose).
#[derive(Debug)]
struct Mention {
    line: usize,
    sub: Option<String>,
    flag: String,
}

/// The commands in `segment` (`vkray SUB`, or `cargo run ... -- SUB`): each subcommand and its
/// arguments, up to the next command or, where the command is quoted (`--wrap 'vkray ...'`), to
/// the closing quote.
fn commands_in(segment: &str) -> Vec<(String, &str)> {
    // Where each subcommand's name starts.
    let mut starts = vec![];
    let mut from = 0;
    while let Some(i) = segment[from..].find("vkray ") {
        let at = from + i;
        let starts_word = segment[..at].chars().next_back().is_none_or(|c| !(c.is_ascii_alphanumeric() || c == '-'));
        if starts_word {
            starts.push(at + "vkray ".len());
        }
        from = at + 1;
    }
    if let Some(cargo) = segment.find("cargo run") {
        if let Some(i) = segment[cargo..].find(" -- ") {
            starts.push(cargo + i + " -- ".len());
        }
    }
    starts.sort();
    let mut out = vec![];
    for (k, &at) in starts.iter().enumerate() {
        let rest = &segment[at..];
        let word = rest.split(|c: char| !c.is_ascii_alphanumeric()).next().unwrap_or_default();
        if !COMMANDS.contains(&word) {
            continue;
        }
        let end = starts.get(k + 1).map_or(segment.len(), |&next| next.saturating_sub("vkray ".len()));
        let args = &segment[at + word.len()..end.max(at + word.len())];
        let quote = segment[..at].trim_end_matches(|c: char| c.is_ascii_alphanumeric() || c == ' ').chars().next_back();
        let args = match quote {
            Some(q @ ('\'' | '"')) => args.split(q).next().unwrap_or_default(),
            _ => args,
        };
        out.push((word.to_string(), args));
    }
    out
}

/// What a page names, and the subcommands whose synopsis says `[every render flag]`.
fn mentions(text: &str) -> (Vec<Mention>, BTreeSet<String>) {
    let mut out = vec![];
    let mut inherit = BTreeSet::new();
    let mut fenced = false;
    // The command a fenced line's indented continuation belongs to.
    let mut carried: Option<String> = None;
    let add = |line: usize, sub: Option<&String>, text: &str, out: &mut Vec<Mention>| {
        let short = if sub.is_some() { shorts(text) } else { BTreeSet::new() };
        for flag in flags(text).into_iter().chain(short) {
            out.push(Mention { line, sub: sub.cloned(), flag });
        }
    };
    for (n, line) in text.lines().enumerate() {
        let n = n + 1;
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            carried = None;
            continue;
        }
        if fenced {
            let continues = line.starts_with(char::is_whitespace) && carried.is_some();
            let mut now = if continues { carried.clone() } else { None };
            for (i, segment) in segments(line).into_iter().enumerate() {
                let commands = commands_in(segment);
                for (sub, args) in &commands {
                    add(n, Some(sub), args, &mut out);
                    if args.contains("every render flag") {
                        inherit.insert(sub.clone());
                    }
                    now = Some(sub.clone());
                }
                // A line that goes on with the command above; else another program's arguments
                // (after a pipe, or a line of its own), not read.
                if commands.is_empty() && i == 0 && continues {
                    let sub = carried.clone().unwrap();
                    if segment.contains("every render flag") {
                        inherit.insert(sub.clone());
                    }
                    add(n, Some(&sub), segment, &mut out);
                }
            }
            carried = now;
            continue;
        }
        // Prose: code spans are the odd parts between backticks.
        for (i, part) in line.split('`').enumerate() {
            if i % 2 == 0 {
                add(n, None, part, &mut out);
                continue;
            }
            let first = part.split_whitespace().next().unwrap_or_default();
            let commands = commands_in(part);
            if !commands.is_empty() {
                for (sub, args) in &commands {
                    add(n, Some(sub), args, &mut out);
                }
            } else if COMMANDS.contains(&first) && part.contains(" --") {
                // `render --frame N`: a subcommand and its flags.
                add(n, Some(&first.to_string()), &part[first.len()..], &mut out)
            } else {
                add(n, None, part, &mut out)
            }
        }
    }
    (out, inherit)
}

/// A shell line's commands: split at pipes, `&&`, `||` and `;` (spaced: `auto|gpu|cpu` lists
/// values).
fn segments(line: &str) -> Vec<&str> {
    let mut parts = vec![line];
    for sep in [" | ", " && ", " || ", "; "] {
        parts = parts.into_iter().flat_map(|p| p.split(sep)).collect();
    }
    parts
}

/// The files under `dir`, subfolders included, whose extension is `ext`.
fn files_under(dir: &std::path::Path, ext: &str, out: &mut Vec<std::path::PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            files_under(&p, ext, out);
        } else if p.extension().is_some_and(|e| e == ext) {
            out.push(p);
        }
    }
}

/// README.md and every page under docs/, as (path from the project, text).
fn pages() -> Vec<(String, String)> {
    let root = common::project();
    let mut paths = vec![root.join("README.md")];
    files_under(&root.join("docs"), "md", &mut paths);
    paths.sort();
    paths
        .into_iter()
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (p.strip_prefix(&root).unwrap().to_string_lossy().into_owned(), text)
        })
        .collect()
}

/// Every `--flag` the project's scripts (scripts/, the GPU bundle's run.sh included) spell out:
/// a page that documents a script names its flags, and those must at least exist there.
/// Read once: every page's check asks.
fn script_flags() -> &'static BTreeSet<String> {
    static FLAGS: std::sync::OnceLock<BTreeSet<String>> = std::sync::OnceLock::new();
    FLAGS.get_or_init(|| {
        let mut scripts = vec![];
        files_under(&common::project().join("scripts"), "sh", &mut scripts);
        scripts.iter().flat_map(|p| flags(&std::fs::read_to_string(p).unwrap())).collect()
    })
}

/// What is wrong with the flags `page` names, given the definition.
fn misplaced(page: &str, text: &str, def: &BTreeMap<String, Flags>) -> Vec<String> {
    let subject = PAGE_SUBJECT.iter().find(|(p, _)| *p == page).map(|(_, s)| *s);
    let scripts = script_flags();
    let mut problems = vec![];
    for Mention { line, sub, flag } in mentions(text).0 {
        // Another program's flag, in prose, or one of our scripts'; under a vkray command every
        // flag is vkray's.
        let other = sub.is_none() && (NOT_VKRAY.contains(&flag.as_str()) || scripts.contains(&flag));
        match sub.as_deref().or(subject) {
            Some(sub) if !other && !def[sub].has(&flag) => {
                problems.push(format!("{page}:{line}: {flag} is given to `vkray {sub}`, which has no {flag}"))
            }
            None if !other && !def.values().any(|f| f.has(&flag)) => {
                problems.push(format!("{page}:{line}: {flag} is no flag of any `vkray <command>`"))
            }
            _ => {}
        }
    }
    problems
}

#[test]
fn every_flag_a_page_names_is_a_flag_of_the_subcommand_it_is_named_under() {
    let def = definition();
    assert!(def["render"].has("--soft-shadows") && def["animate"].has("--fps") && def["render"].has("-o"), "{def:?}");
    let mut problems = vec![];
    let mut read = 0;
    for (page, text) in pages() {
        read += !mentions(&text).0.is_empty() as usize;
        problems.extend(misplaced(&page, &text, &def));
    }
    assert!(read >= 10, "only {read} pages name flags: the pages were not found or not read");
    // The examples each --help ends with are documentation too.
    let mut cmd = vkray::cli::command();
    cmd.build();
    for sub in cmd.get_subcommands() {
        let examples = sub.get_after_help().map(|h| format!("```\n{h}\n```")).unwrap_or_default();
        problems.extend(misplaced(&format!("vkray {} --help", sub.get_name()), &examples, &def));
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn every_flag_of_a_subcommand_is_in_docs_usage_under_it() {
    let def = definition();
    let usage = std::fs::read_to_string(common::project().join("docs/usage.md")).unwrap();
    let (said, inherit) = mentions(&usage);
    let under = |sub: &str| -> BTreeSet<&str> {
        said.iter().filter(|m| m.sub.as_deref() == Some(sub)).map(|m| def[sub].long(&m.flag)).collect()
    };
    assert!(inherit.contains("animate") && inherit.contains("view"), "the synopsis's [every render flag]: {inherit:?}");
    let mut problems = vec![];
    for (sub, flags) in &def {
        let mut documented = under(sub);
        if inherit.contains(sub) {
            // `[every render flag]`: what the synopsis shows under render that render has.
            documented.extend(under("render").into_iter().filter(|f| def["render"].has(f)));
        }
        for f in &flags.longs {
            if f != "--help" && f != "--version" && !documented.contains(f.as_str()) {
                problems.push(format!("`vkray {sub}` has {f}, which docs/usage.md does not show under `vkray {sub}`"));
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// Mentions are read per subcommand: a flag under the wrong subcommand, in a code block's
/// continued command, a code span or a subject page's prose, is caught; another program's flags
/// are not read as vkray's.
#[test]
fn mentions_are_read_under_their_subcommand() {
    let def = definition();
    let text =
        "```sh\nvkray probe s.json --rays r.json\n            [--fps F]\ncargo run --release -- compare a b --diff d\n\
                sbatch --wrap 'vkray info --kernels s' --parsable\nvkray render s -o - | display --resume\n```\n\
                Use `vkray compare --spp 4` or `bench --aov depth`; `--shard` and `--sshlogin` in prose.\n";
    let got: Vec<String> = mentions(text).0.iter().map(|m| format!("{}:{:?}:{}", m.line, m.sub, m.flag)).collect();
    assert_eq!(
        got,
        [
            "2:Some(\"probe\"):--rays",
            "3:Some(\"probe\"):--fps",
            "4:Some(\"compare\"):--diff",
            "5:Some(\"info\"):--kernels",
            "6:Some(\"render\"):-o",
            "8:Some(\"compare\"):--spp",
            "8:Some(\"bench\"):--aov",
            "8:None:--shard",
            "8:None:--sshlogin",
        ]
    );
    let problems = misplaced("docs/x.md", text, &def);
    assert_eq!(problems.len(), 3, "{problems:#?}");
    for (flag, sub) in [("--fps", "probe"), ("--spp", "compare"), ("--aov", "bench")] {
        assert!(problems.iter().any(|p| p.contains(&format!("{flag} is given to `vkray {sub}`"))), "{problems:#?}");
    }
    assert!(misplaced("docs/viewer.md", "Prose names `--resume`.", &def)[0].contains("`vkray view`"));
}

/// No help text names a Rust path (issue 36 item 8): every subcommand's short and long help,
/// with its flags' help and examples, and vkray's own.
#[test]
fn no_help_text_names_a_rust_path() {
    let mut cmd = vkray::cli::command();
    cmd.build();
    let mut texts = vec![
        ("vkray".to_string(), cmd.render_long_help().to_string()),
        ("vkray -h".into(), cmd.render_help().to_string()),
    ];
    for sub in cmd.get_subcommands_mut() {
        let name = sub.get_name().to_string();
        texts.push((format!("vkray {name} --help"), sub.render_long_help().to_string()));
        texts.push((format!("vkray {name} -h"), sub.render_help().to_string()));
    }
    assert!(texts.len() > 2 * COMMANDS.len(), "{} help texts", texts.len());
    let mut problems = vec![];
    for (what, text) in &texts {
        for rust in ["crate::", "::", "src/", ".rs)", ".rs "] {
            if let Some(at) = text.find(rust) {
                let before = text[..at].rsplit('\n').next().unwrap_or_default();
                let line = format!("{before}{}", text[at..].lines().next().unwrap_or_default());
                problems.push(format!("{what} names a Rust path ({rust}): {line}"));
            }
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
