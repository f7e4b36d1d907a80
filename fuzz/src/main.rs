//! A seeded mutation campaign over scenario files: each case takes a shipped scenario, applies
//! a few random mutations to its text (a number replaced by an extreme one, a token deleted or
//! duplicated, brackets and bytes inserted, the text cut short), and feeds it to
//! `Scenario::parse` (the RON parser and the validator); a scenario it accepts is run for 200
//! steps. A panic, a run that takes longer than the time limit, or an accepted scenario whose
//! run ends with an error other than `Unstable` or a non-finite state is a finding: its text
//! is written to `findings/` and the campaign goes on.
//!
//! `cargo run --release -- [--minutes M] [--seed S] [--max-particles N]`
//! (stable toolchain only: libFuzzer's `cargo fuzz` needs nightly, and this campaign needs no
//! instrumentation).

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use shoal_env::{EnvError, Scenario};
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Values a mutated number takes: zero, signs, extremes, non-finite words, near-defaults.
const NUMBERS: &[&str] = &[
    "0", "0.0", "-0.0", "-1.0", "1", "-1", "1e30", "-1e30", "1e-30", "1e-45", "3.4e38",
    "1e300", "NaN", "inf", "-inf", "4000000000", "18446744073709551615", "-9223372036854775808",
    "0.0004", "50.0", "1e9", "2", "0.5", "1000000",
];

/// Fragments inserted at random places.
const FRAGMENTS: &[&str] = &[
    "(", ")", "[", "]", ",", ":", "\"", "//", "/*", "water: (mode: LiquidfunOrder)",
    "groups: 1000000", "Some(", "None", "body: (side: 0.0)", "limits: (max_particles: 1)",
    "radius: 0.0004", "side: ", "()", "Tank()", "\u{0}", "é", "r#\"",
];

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let arg = |name: &str| {
        args.iter()
            .position(|a| a == name)
            .and_then(|i| args.get(i + 1))
            .cloned()
    };
    let minutes: f64 = arg("--minutes").map_or(10.0, |m| m.parse().expect("--minutes M"));
    let seed: u64 = arg("--seed").map_or(1, |s| s.parse().expect("--seed S"));
    let max_particles: u64 = arg("--max-particles").map_or(3_000, |s| s.parse().expect("N"));
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut corpus: Vec<(String, String)> = std::fs::read_dir(root.join("../scenarios"))
        .expect("the shipped scenarios beside fuzz/")
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, std::fs::read_to_string(&p).unwrap())
        })
        .collect();
    corpus.sort();
    let findings = root.join("findings");
    // Silence the default panic message: panics are caught, counted and saved.
    std::panic::set_hook(Box::new(|_| {}));

    let deadline = Instant::now() + Duration::from_secs_f64(60.0 * minutes);
    let mut rng = Pcg64::seed_from_u64(seed);
    let (mut cases, mut parsed, mut ran, mut unstable, mut found) = (0u64, 0u64, 0u64, 0u64, 0u64);
    let mut refused_by_field = std::collections::BTreeMap::<String, u64>::new();
    // The watchdog: a case running longer than this is a hang.
    let started = Arc::new(AtomicU64::new(u64::MAX));
    let clock = Instant::now();
    {
        let started = started.clone();
        std::thread::spawn(move || loop {
            std::thread::sleep(Duration::from_secs(1));
            let s = started.load(Ordering::Relaxed);
            if s != u64::MAX && clock.elapsed().as_secs() > s + 120 {
                eprintln!("HANG: a case has run for 120 s; its text is in fuzz/findings/current.ron");
                std::process::exit(2);
            }
        });
    }
    std::fs::create_dir_all(&findings).unwrap();
    while Instant::now() < deadline {
        let (name, base) = &corpus[rng.gen_range(0..corpus.len())];
        let text = mutate(base, &mut rng);
        cases += 1;
        std::fs::write(findings.join("current.ron"), &text).unwrap();
        started.store(clock.elapsed().as_secs(), Ordering::Relaxed);
        let outcome = std::panic::catch_unwind(|| run_case(&text, max_particles));
        started.store(u64::MAX, Ordering::Relaxed);
        let problem = match outcome {
            Err(p) => Some(format!("panic: {}", panic_text(&p))),
            Ok(Outcome::Refused(field)) => {
                *refused_by_field.entry(field).or_default() += 1;
                None
            }
            Ok(Outcome::TooLarge) => {
                parsed += 1;
                None
            }
            Ok(Outcome::Ran) => {
                parsed += 1;
                ran += 1;
                None
            }
            Ok(Outcome::Unstable) => {
                parsed += 1;
                ran += 1;
                unstable += 1;
                None
            }
            Ok(Outcome::Problem(p)) => Some(p),
        };
        if let Some(p) = problem {
            found += 1;
            let file = findings.join(format!("finding_{found:03}.ron"));
            std::fs::write(&file, format!("// from {name}: {p}\n{text}")).unwrap();
            println!("FINDING {found}: {p} ({})", file.display());
        }
        if cases % 500 == 0 {
            println!("{cases} cases, {parsed} accepted, {ran} run, {unstable} unstable, {found} findings");
        }
    }
    let _ = std::fs::remove_file(findings.join("current.ron"));
    println!(
        "done: seed {seed}, {:.1} min, {cases} cases, {parsed} accepted, {ran} run 200 steps \
         ({unstable} stopped Unstable), {found} findings",
        clock.elapsed().as_secs_f64() / 60.0
    );
    let unnamed = refused_by_field.get("").copied().unwrap_or(0);
    println!(
        "refusals: {} with a field, {unnamed} without (syntax errors outside any field)",
        refused_by_field.values().sum::<u64>() - unnamed
    );
    if found > 0 {
        std::process::exit(1);
    }
}

enum Outcome {
    /// Refused; the field named (empty: none).
    Refused(String),
    /// Accepted, but more particles than this campaign runs.
    TooLarge,
    Ran,
    Unstable,
    Problem(String),
}

fn run_case(text: &str, max_particles: u64) -> Outcome {
    let mut s = match Scenario::parse(text, "case.ron") {
        Ok(s) => s,
        Err(e) => {
            if e.position().is_none() {
                return Outcome::Problem(format!("refused without a position: {e}"));
            }
            return Outcome::Refused(e.field().unwrap_or("").to_string());
        }
    };
    // Runs bounded in work: the accepted scenario is run only if it fits a small fluid.
    s.limits.max_particles = s.limits.max_particles.min(max_particles);
    if s.validate().is_err() {
        return Outcome::TooLarge;
    }
    let mut sim = match s.simulation(0) {
        Ok(sim) => sim,
        Err(e) => return Outcome::Problem(format!("accepted, but does not build: {e}")),
    };
    match sim.run(s.steps().min(200)) {
        Ok(()) => {
            let pose = sim.pose();
            if pose.center.is_finite() && pose.heading.is_finite() {
                Outcome::Ran
            } else {
                Outcome::Problem(format!("finished with a non-finite pose {pose:?}"))
            }
        }
        Err(EnvError::Unstable { .. }) => Outcome::Unstable,
        Err(e) => Outcome::Problem(format!("accepted, but the run failed: {e}")),
    }
}

fn panic_text(p: &Box<dyn std::any::Any + Send>) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".into())
}

/// One to four mutations of `text`.
fn mutate(text: &str, rng: &mut Pcg64) -> String {
    let mut t = text.to_string();
    for _ in 0..rng.gen_range(1..=4) {
        t = match rng.gen_range(0..10) {
            0..=4 => replace_number(&t, rng),
            5 => insert(&t, FRAGMENTS[rng.gen_range(0..FRAGMENTS.len())], rng),
            6 => delete_span(&t, rng),
            7 => duplicate_span(&t, rng),
            8 => {
                let b = rng.gen_range(0x20u8..0x7f) as char;
                insert(&t, &b.to_string(), rng)
            }
            _ => {
                let cut = char_boundary(&t, rng.gen_range(0..=t.len()));
                t[..cut].to_string()
            }
        };
    }
    t
}

fn char_boundary(t: &str, mut i: usize) -> usize {
    while !t.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// Byte ranges of the number literals in `t`.
fn numbers(t: &str) -> Vec<(usize, usize)> {
    let b = t.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts = b[i].is_ascii_digit() && (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_'));
        if starts {
            let s = if i > 0 && b[i - 1] == b'-' { i - 1 } else { i };
            let mut j = i;
            while j < b.len() && (b[j].is_ascii_alphanumeric() || matches!(b[j], b'.' | b'_' | b'-' | b'+') && (b[j] != b'-' && b[j] != b'+' || matches!(b[j - 1], b'e' | b'E'))) {
                j += 1;
            }
            out.push((s, j));
            i = j;
        } else {
            i += 1;
        }
    }
    out
}

fn replace_number(t: &str, rng: &mut Pcg64) -> String {
    let spans = numbers(t);
    if spans.is_empty() {
        return t.to_string();
    }
    let (s, e) = spans[rng.gen_range(0..spans.len())];
    let new = if rng.gen_bool(0.7) {
        NUMBERS[rng.gen_range(0..NUMBERS.len())].to_string()
    } else {
        // A random value of random magnitude, either sign.
        let v = 10f64.powf(rng.gen_range(-40.0..40.0)) * if rng.gen() { 1.0 } else { -1.0 };
        format!("{v:e}")
    };
    format!("{}{}{}", &t[..s], new, &t[e..])
}

fn insert(t: &str, what: &str, rng: &mut Pcg64) -> String {
    let at = char_boundary(t, rng.gen_range(0..=t.len()));
    format!("{}{}{}", &t[..at], what, &t[at..])
}

fn span(t: &str, rng: &mut Pcg64) -> (usize, usize) {
    let a = char_boundary(t, rng.gen_range(0..=t.len()));
    let len = rng.gen_range(0..=40.min(t.len() - a));
    (a, char_boundary(t, a + len))
}

fn delete_span(t: &str, rng: &mut Pcg64) -> String {
    let (a, b) = span(t, rng);
    format!("{}{}", &t[..a], &t[b..])
}

fn duplicate_span(t: &str, rng: &mut Pcg64) -> String {
    let (a, b) = span(t, rng);
    format!("{}{}{}", &t[..b], &t[a..b], &t[b..])
}
