//! The progress bar of a set of runs: indicatif's with the `cli` feature, otherwise none (log
//! lines still go to stderr).

/// A count of steps done out of a total, shown on stderr when asked for.
pub(crate) struct Progress {
    #[cfg(feature = "cli")]
    bar: indicatif::ProgressBar,
}

impl Progress {
    /// A bar of `total` steps labelled `message`, drawn only if `visible`.
    #[cfg_attr(not(feature = "cli"), allow(unused_variables))]
    pub fn new(total: u64, visible: bool, message: String) -> Progress {
        #[cfg(feature = "cli")]
        {
            use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
            let target = if visible {
                ProgressDrawTarget::stderr()
            } else {
                ProgressDrawTarget::hidden()
            };
            let bar = ProgressBar::with_draw_target(Some(total), target);
            bar.set_style(
                ProgressStyle::with_template(
                    "{bar:40} {percent:>3}% of {msg}  {elapsed_precise} elapsed, eta {eta}",
                )
                .expect("template is valid"),
            );
            bar.set_message(message);
            Progress { bar }
        }
        #[cfg(not(feature = "cli"))]
        Progress {}
    }

    /// `n` more steps done.
    #[cfg_attr(not(feature = "cli"), allow(unused_variables))]
    pub fn inc(&self, n: u64) {
        #[cfg(feature = "cli")]
        self.bar.inc(n);
    }

    /// Prints `line` on stderr without tearing the bar.
    pub fn log(&self, line: String) {
        #[cfg(feature = "cli")]
        self.bar.suspend(|| eprintln!("{line}"));
        #[cfg(not(feature = "cli"))]
        eprintln!("{line}");
    }

    /// Removes the bar.
    pub fn finish(&self) {
        #[cfg(feature = "cli")]
        self.bar.finish_and_clear();
    }
}
