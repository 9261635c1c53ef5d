//! The `waterlight` program: parse arguments, call the library, map errors to exit codes
//! (0 success, 1 failure, 2 bad usage: clap's own and `Error::Usage`).
use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    keep_freed_memory();
    remove_temporaries_on_signals();
    let cli = waterlight::cli::Cli::parse();
    // Quiet by default: warnings and errors; the render's one summary line is printed apart.
    let filter = match cli.verbose {
        0 => "warn",
        1 => "waterlight=info,warn",
        _ => "waterlight=debug,info",
    };
    let logger = env_logger::Builder::from_env(env_logger::Env::default().default_filter_or(filter)).build();
    log::set_max_level(logger.filter());
    // A second logger cannot have been set: this is the only one, set once.
    let _ = log::set_boxed_logger(Box::new(AboveTheBar(logger)));
    match waterlight::cli::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // Bad usage exits 2 wherever it is found (clap's own errors do too), a failure 1.
            let code = match e {
                waterlight::Error::Usage(_) => 2,
                _ => 1,
            };
            eprintln!("error: {}", message(&e));
            ExitCode::from(code)
        }
    }
}

/// env_logger's lines printed above the progress bar, not through it.
struct AboveTheBar(env_logger::Logger);

impl log::Log for AboveTheBar {
    fn enabled(&self, metadata: &log::Metadata) -> bool {
        self.0.enabled(metadata)
    }
    fn log(&self, record: &log::Record) {
        if self.0.matches(record) {
            waterlight::kit::progress::suspend(|| self.0.log(record));
        }
    }
    fn flush(&self) {
        self.0.flush();
    }
}

/// The error and its causes in one line, each cause once: a cause whose text the message
/// already holds (an I/O error the message quotes) is not repeated.
fn message(e: &waterlight::Error) -> String {
    let mut text = e.to_string();
    let mut cause = std::error::Error::source(e);
    while let Some(c) = cause {
        let c_text = c.to_string();
        if !text.contains(&c_text) {
            text = format!("{text}: {c_text}");
        }
        cause = c.source();
    }
    text
}

/// On SIGINT, SIGTERM or SIGHUP the temporaries of unfinished writes are removed, and the
/// process then ends by the signal as it would have without a handler (a shell sees 130 for
/// an interrupt, 143 for a termination). Outputs already renamed into place stay.
fn remove_temporaries_on_signals() {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    let mut signals = match signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP]) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("warning: no signal handler ({e}): an interrupted write leaves its temporary file");
            return;
        }
    };
    std::thread::spawn(move || {
        if let Some(signal) = signals.forever().next() {
            waterlight::output::remove_temporaries();
            let _ = signal_hook::low_level::emulate_default_handler(signal);
            std::process::exit(128 + signal);
        }
    });
}

/// glibc returns freed blocks over 128 KiB (and a heap top over 128 KiB) to the kernel, and the
/// next frame's buffers of the same sizes (vertex arrays, read-backs, llvmpipe's copies of
/// them) fault their pages in again, zeroed. Blocks up to 32 MiB (glibc's largest threshold)
/// come from the heap instead and freed memory stays for reuse (up to 1 GiB at the heap's top).
#[cfg(all(target_os = "linux", target_env = "gnu"))]
#[allow(unsafe_code)]
fn keep_freed_memory() {
    // SAFETY: mallopt only sets the allocator's parameters; it is called first thing in main,
    // before any other thread exists. A refused value (return 0) leaves glibc's default.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 32 << 20);
        libc::mallopt(libc::M_TRIM_THRESHOLD, 1 << 30);
    }
}

#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
fn keep_freed_memory() {}
