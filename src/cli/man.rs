//! `imucheck man [COMMAND]`: the manual page, in roff, generated from the
//! same clap definitions the command line is parsed with (as ripgrep ships
//! its own): name, synopsis, description, every option, the commands, the
//! units an option's value may be given in, the exit statuses, version
//! and where to read more.

use crate::error::{Error, Result};

/// Escaped for roff text: backslashes, minus signs (a '-' is a hyphen to
/// roff, not what a reader types), and a line that would start with a
/// control character.
fn roff_text(line: &str) -> String {
    let l = line.replace('\\', "\\e").replace('-', "\\-");
    if l.starts_with('.') || l.starts_with('\'') {
        format!("\\&{l}")
    } else {
        l
    }
}

/// The page of `command` (None: imucheck itself) of the command line
/// `root` (`cli::command()`, the one the binary parses with).
pub fn page(root: &clap::Command, command: Option<&str>) -> Result<String> {
    let names: Vec<String> = root.get_subcommands().map(|c| c.get_name().to_owned()).collect();
    let cmd = match command {
        None => root.clone(),
        Some(name) => root
            .find_subcommand(name)
            .cloned()
            .ok_or_else(|| {
                Error::flag(
                    "COMMAND",
                    format!("`{name}` is not a command; allowed: {}", names.join(", ")),
                )
            })?
            .name(format!("imucheck-{name}"))
            .bin_name(format!("imucheck {name}"))
            .version(env!("CARGO_PKG_VERSION")),
    };
    // The exit statuses follow the rest of the help's closing text
    // (`cli::command`): said in a section of their own.
    let after = cmd.get_after_help().map(|h| h.to_string()).unwrap_or_default();
    let (extra, exits) = match after.find("Exit status:") {
        Some(at) => (after[..at].trim().to_owned(), after[at..].to_owned()),
        None => (after.trim().to_owned(), String::new()),
    };
    let title = cmd.get_name().to_uppercase();
    let man = clap_mangen::Man::new(cmd.clone().after_help(""))
        .title(title)
        .source(format!("imucheck {}", env!("CARGO_PKG_VERSION")));
    let mut out = Vec::new();
    let io = |e: std::io::Error| Error::new("<stdout>", e.to_string());
    man.render_title(&mut out).map_err(io)?;
    man.render_name_section(&mut out).map_err(io)?;
    man.render_synopsis_section(&mut out).map_err(io)?;
    man.render_description_section(&mut out).map_err(io)?;
    man.render_options_section(&mut out).map_err(io)?;
    if cmd.has_subcommands() {
        man.render_subcommands_section(&mut out).map_err(io)?;
    }
    let rendered = String::from_utf8(out).map_err(|e| Error::new("<stdout>", e.to_string()))?;
    // Each part clap_mangen renders opens with the same two-line preamble
    // (the apostrophe string): said once, at the top.
    let mut text = String::new();
    let mut preamble = 0;
    for l in rendered.lines() {
        if l.starts_with(".ie \\n(.g .ds Aq") || l.starts_with(".el .ds Aq") {
            preamble += 1;
            if preamble > 2 {
                continue;
            }
        }
        text.push_str(l);
        text.push('\n');
    }
    if !extra.is_empty() {
        text.push_str(".SH UNITS\n.nf\n");
        for l in extra.lines() {
            text.push_str(&roff_text(l));
            text.push('\n');
        }
        text.push_str(".fi\n");
    }
    if !exits.is_empty() {
        text.push_str(".SH \"EXIT STATUS\"\n");
        for l in exits.lines().skip(1) {
            let l = l.trim();
            if let Some((code, what)) = l.split_once(char::is_whitespace) {
                text.push_str(&format!(".TP\n\\fB{code}\\fR\n{}\n", roff_text(what.trim())));
            }
        }
    }
    text.push_str(&format!(".SH VERSION\nv{}\n", env!("CARGO_PKG_VERSION")));
    text.push_str(".SH \"SEE ALSO\"\n");
    let others: Vec<String> = names
        .iter()
        .filter(|n| command != Some(n.as_str()))
        .map(|n| format!("\\fBimucheck\\-{n}\\fR(1)"))
        .chain(command.map(|_| "\\fBimucheck\\fR(1)".to_string()))
        .collect();
    text.push_str(&others.join(", "));
    text.push_str(
        "\n.PP\ndocs/interface.md (the contracts) and docs/method.md (the method) in the imucheck repository.\n",
    );
    Ok(text)
}
