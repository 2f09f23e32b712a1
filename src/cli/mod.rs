//! The `vkray` command line.

mod animate;
mod bench;
mod choices;
mod compare;
mod info;
mod probe;
mod render;
mod render_flags;
mod stdout;
mod view;
use anyhow::Result;
use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "vkray",
    version,
    about = "Whitted-style ray tracer for COS 426 scenes: Vulkan compute kernel with a scalar Rust reference"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render one frame of a scene to an image: .png, .jpg/.jpeg, .exr (linear colour) or - (PNG to stdout).
    #[command(after_help = "Examples:
  vkray render scenes/default.json -o default.png
  vkray render scenes/bunny.json -o bunny.jpg --quality 85 --spp 4
  vkray render scenes/bunny.json -o bunny.exr --aov depth,normal
  vkray render scenes/default.json -o - --width 320 --height 240 | display")]
    Render(render::RenderArgs),
    /// Closest hits of rays (RAYS.json: [{"origin": [..], "direction": [..]}]) as JSON on stdout.
    #[command(after_help = "Examples:
  vkray probe scenes/default.json --rays rays.json
  vkray probe scenes/bunny.json --rays rays.json --backend gpu --t-min 0")]
    Probe(probe::ProbeArgs),
    /// Compare two PNG images: RMSE, PSNR, max error, share of pixels off by > 1/255 and > 2/255.
    #[command(after_help = "Examples:
  vkray compare gpu.png cpu.png
  vkray compare gpu.png cpu.png --diff diff.png")]
    Compare(compare::CompareArgs),
    /// Open a window on the scene: drag to orbit, wheel to zoom, right-drag to pan, space to play,
    /// s to save the frame, c to print the camera; the scene file is watched and reloaded.
    #[command(after_help = "Examples:
  vkray view scenes/default.json
  vkray view scenes/bounce.json --save-dir shots --spp 4")]
    View(view::ViewArgs),
    /// Render a frame range to a video (ffmpeg), GIF, APNG or PNG files; or mux finished frames.
    #[command(after_help = "Examples:
  vkray animate scenes/bounce.json -o bounce.mp4
  vkray animate scenes/bounce.json -o bounce.gif --frames 0..30 --width 320 --height 240
  vkray animate scenes/bounce.json -o frames/ --shard 0/4 --resume
  vkray animate --from-frames frames/ -o bounce.webm --fps 24")]
    Animate(animate::AnimateArgs),
    /// Speed against error: time per frame per backend, and every setting's time and error
    /// against a converged CPU f64 reference; writes bench.md, bench.csv and bench.png.
    #[command(after_help = "Examples:
  vkray bench --quick
  vkray bench scenes/bunny.json --out bench-bunny --width 1280 --height 720
  vkray bench --backends-only")]
    Bench(bench::BenchArgs),
    /// List Vulkan devices and their limits; with --kernels SCENE, what a device's compiler makes
    /// of the render kernels (registers, spills, scratch, occupancy).
    #[command(after_help = "Examples:
  vkray info
  vkray info --kernels scenes/bunny.json --device 0
  vkray info --kernels scenes/default.json --soft-shadows 4 --json")]
    Info(info::InfoArgs),
    /// Print a shell completion script for vkray (from its command-line definition).
    #[command(after_help = "Examples:
  vkray completions bash > ~/.local/share/bash-completion/completions/vkray
  vkray completions zsh > \"${fpath[1]}/_vkray\"
  vkray completions fish > ~/.config/fish/completions/vkray.fish")]
    Completions {
        /// The shell to write the script for.
        #[arg(value_enum)]
        shell: clap_complete::Shell,
    },
    /// Print vkray's man page or a subcommand's (roff, from the command-line definition), or write
    /// every page into a folder.
    #[command(after_help = "Examples:
  vkray man > vkray.1 && man ./vkray.1
  vkray man render | man -l -
  vkray man --dir ~/.local/share/man/man1    # vkray.1, vkray-render.1, ...")]
    Man {
        /// The subcommand whose page to print (render, animate, ...); vkray's own page without it.
        #[arg(value_hint = clap::ValueHint::Other)]
        subcommand: Option<String>,
        /// Write every page (vkray.1 and one per subcommand) into this folder instead.
        #[arg(long, value_name = "DIR", conflicts_with = "subcommand", value_hint = clap::ValueHint::DirPath)]
        dir: Option<std::path::PathBuf>,
    },
}

/// The man pages: vkray's own (`vkray`) and one per subcommand (`vkray-render`, ...), each with
/// the file name it is installed under.
fn man_pages() -> Vec<(String, clap_mangen::Man)> {
    let mut cmd = command().disable_help_subcommand(true);
    // Building names each subcommand for its page (vkray-render) and fills in what it inherits.
    cmd.build();
    let mut pages: Vec<(String, clap_mangen::Man)> = vec![];
    for sub in cmd.get_subcommands().filter(|s| !s.is_hide_set()) {
        let man = clap_mangen::Man::new(sub.clone());
        pages.push((sub.get_name().to_string(), man));
    }
    pages.insert(0, (String::new(), clap_mangen::Man::new(cmd)));
    pages
}

fn man(subcommand: Option<String>, dir: Option<std::path::PathBuf>) -> Result<()> {
    let pages = man_pages();
    if let Some(dir) = dir {
        anyhow::ensure!(dir.is_dir(), "--dir {}: not a folder; create it first", dir.display());
        let mut files = vec![];
        for (_, page) in &pages {
            let path = dir.join(page.get_filename());
            let mut file = crate::output::image_out::AtomicFile::new(&path, ".1")?;
            page.render(file.file())?;
            files.push(file);
        }
        let n = files.len();
        crate::output::image_out::commit_all(files)?;
        return Ok(stdout::say(format_args!("{n} man pages -> {}", dir.display()))?);
    }
    let name = subcommand.unwrap_or_default();
    let Some((_, page)) = pages.iter().find(|(n, _)| *n == name) else {
        let names: Vec<&str> = pages.iter().map(|(n, _)| n.as_str()).filter(|n| !n.is_empty()).collect();
        anyhow::bail!("vkray has no subcommand {name:?} for a man page; subcommands: {}", names.join(", "));
    };
    let mut roff = vec![];
    page.render(&mut roff)?;
    Ok(stdout::write(&roff)?)
}

/// The command-line definition (completions, the man page and tests read it).
pub fn command() -> clap::Command {
    values_are_not_files(<Cli as clap::CommandFactory>::command())
}

/// A value that is not a path (`--soft-shadows 4:grid`, `--device 0`) is completed as nothing
/// rather than as a file name, which is what shells do for a value they know nothing of.
fn values_are_not_files(cmd: clap::Command) -> clap::Command {
    cmd.mut_args(|a| {
        let path = a.get_value_parser().type_id() == std::any::TypeId::of::<std::path::PathBuf>();
        if !path && a.get_action().takes_values() && a.get_value_hint() == clap::ValueHint::Unknown {
            a.value_hint(clap::ValueHint::Other)
        } else {
            a
        }
    })
    .mut_subcommands(values_are_not_files)
}

pub fn main() -> ExitCode {
    // MoltenVK compiles Metal with fast math (no inf, no NaN) unless told otherwise, and reads its
    // settings from the environment when it loads: told here, before any thread or loader, unless
    // the user has set it (docs/real-gpus.md).
    #[cfg(target_os = "macos")]
    if std::env::var_os("MVK_CONFIG_FAST_MATH_ENABLED").is_none() {
        std::env::set_var("MVK_CONFIG_FAST_MATH_ENABLED", "0");
    }
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if e.downcast_ref::<animate::Interrupted>().is_some() => {
            eprintln!("vkray: {e:#}");
            ExitCode::from(130)
        }
        // The reader of standard output went away (`vkray man | head`): stop as Unix tools do on
        // SIGPIPE, quietly and not successfully.
        Err(e)
            if e.chain().any(|c| {
                c.downcast_ref::<std::io::Error>().is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
            }) =>
        {
            ExitCode::from(141)
        }
        Err(e) => {
            eprintln!("vkray: error: {}", describe_error(&e));
            ExitCode::FAILURE
        }
    }
}

/// An error and its causes, "what: why: why", each cause only where the text before does not
/// already say it (a cause a message quotes, such as an OS error, is not said twice).
pub fn describe_error(e: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in e.chain() {
        let part = cause.to_string();
        if text.is_empty() {
            text = part;
        } else if !text.contains(&part) {
            text = format!("{text}: {part}");
        }
    }
    text
}

fn run(cli: Cli) -> Result<()> {
    // The environment's settings, read once here and passed down (src/settings.rs).
    let env = crate::settings::EnvSettings::from_env();
    match cli.command {
        Command::Info(a) => info::run(a, &env),
        Command::Completions { shell } => {
            // Into memory first: clap_complete panics on a failed write (a closed pipe).
            let mut script = vec![];
            clap_complete::generate(shell, &mut command(), "vkray", &mut script);
            Ok(stdout::write(&script)?)
        }
        Command::Man { subcommand, dir } => man(subcommand, dir),
        Command::Animate(a) => animate::run(a, &env),
        Command::View(a) => view::run(a, &env),
        Command::Bench(a) => bench::run(a, &env),
        Command::Probe(a) => probe::run(a, &env),
        Command::Compare(a) => compare::run(a),
        Command::Render(a) => render::run(a, &env),
    }
}

#[cfg(test)]
mod tests {
    /// Every flag and argument of every subcommand says what it is in `--help`, and every
    /// subcommand ends its help with examples.
    #[test]
    fn every_argument_has_help_and_every_subcommand_examples() {
        let mut missing = vec![];
        for sub in super::command().get_subcommands() {
            if sub.get_after_help().is_none_or(|h| !h.to_string().contains("vkray ")) {
                missing.push(format!("{}: no examples", sub.get_name()));
            }
            for arg in sub.get_arguments() {
                let id = arg.get_id().as_str();
                if id != "help" && id != "version" && arg.get_help().is_none() {
                    missing.push(format!("{} {id}: no help", sub.get_name()));
                }
            }
        }
        assert!(missing.is_empty(), "{missing:?}");
    }

    #[test]
    fn a_cause_the_message_already_quotes_is_not_said_twice() {
        let os = std::io::Error::new(std::io::ErrorKind::NotFound, "No such file or directory (os error 2)");
        let quoted = anyhow::Error::new(crate::scene::SceneError::Io { file: "a.json".into(), source: os });
        assert_eq!(super::describe_error(&quoted), "a.json: cannot read scene: No such file or directory (os error 2)");
        let chained = anyhow::anyhow!("disk full").context("writing a.png");
        assert_eq!(super::describe_error(&chained), "writing a.png: disk full");
    }
}
