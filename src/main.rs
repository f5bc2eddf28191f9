//! The `imucheck` binary: parse, run, map the outcome to an exit status
//! (0 pass/ok, 1 fail, 2 bad input or usage).

use clap::FromArgMatches;

fn main() {
    let parsed = imucheck::cli::command()
        .try_get_matches()
        .and_then(|m| imucheck::cli::Cli::from_arg_matches(&m));
    let cli = match parsed {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            std::process::exit(code);
        }
    };
    match imucheck::cli::run(cli) {
        Ok(status) => std::process::exit(status),
        Err(e) => {
            for each in e.each() {
                eprintln!("imucheck: {}", each.headline());
            }
            std::process::exit(2);
        }
    }
}
