//! The `imucheck` binary: parse, run, map the outcome to an exit status
//! (0 pass/ok, 1 fail, 2 bad input or usage).

use clap::Parser;

fn main() {
    let cli = match imucheck::cli::Cli::try_parse() {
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
