//! What every command hands back: its standard output (a closed pipe
//! ends it quietly) and its exit status.

/// Exit status of a command that ran: 0 ok / pass, 1 fail.
pub type Status = i32;

/// Write `text` to standard output. A closed pipe (`imucheck ... | head`)
/// ends the output quietly: the command still exits with its verdict's
/// status, never a panic.
pub fn out(text: &str) {
    use std::io::Write;
    let mut o = std::io::stdout().lock();
    if let Err(e) = o.write_all(text.as_bytes()).and_then(|()| o.flush())
        && e.kind() != std::io::ErrorKind::BrokenPipe
    {
        eprintln!("imucheck: <stdout>: {e}");
    }
}

/// `print!` through [`out`].
#[macro_export]
macro_rules! out {
    ($($arg:tt)*) => { $crate::cli::output::out(&format!($($arg)*)) };
}

/// `println!` through [`out`].
#[macro_export]
macro_rules! outln {
    ($($arg:tt)*) => { $crate::cli::output::out(&format!("{}\n", format!($($arg)*))) };
}
