//! The firmware example (`examples/firmware`) on a Cortex-M4F: built in release for
//! thumbv7em-none-eabihf, run under QEMU's `mps2-an386` board, its printed torques checked bit
//! for bit against the same scenario run here on the host, its flash size read from the ELF
//! section headers, and its link-time no-panic proof built for every crate of `generated/`.
//!
//! Prerequisites (README): the target (`rustup target add thumbv7em-none-eabihf`) and QEMU
//! (`qemu-system-arm`, Debian package `qemu-system-arm`). A machine with only cargo has neither,
//! so these tests are opt-in: `cargo test --workspace` lists them as ignored, with the reason,
//! and `cargo test --test firmware -- --ignored` runs them (`.ci/run` installs both and does).
//! Once asked for, they fail when a prerequisite is missing; they never skip.

use object::{Object, ObjectSection, SectionFlags, SectionKind};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// The scenario itself, compiled here for the host: the same source the firmware runs.
#[path = "../examples/firmware/src/closed_loop.rs"]
mod closed_loop;

use closed_loop::Sample;

const TARGET: &str = "thumbv7em-none-eabihf";

/// The firmware prints 2 × 12 samples and exits in about a second; a minute means it hangs.
const QEMU_TIMEOUT: Duration = Duration::from_secs(60);

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn firmware_dir() -> PathBuf {
    root().join("examples/firmware")
}

/// The release binaries of `examples/firmware`.
fn binary(name: &str) -> PathBuf {
    firmware_dir()
        .join("target")
        .join(TARGET)
        .join("release")
        .join(name)
}

/// Builds every binary of the firmware package in release, once per test process (the tests
/// share it). A surviving panic path in any of them fails this build at link time.
fn build() -> &'static Result<(), String> {
    static BUILT: OnceLock<Result<(), String>> = OnceLock::new();
    BUILT.get_or_init(|| {
        let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
        // The link flags live in the firmware's .cargo/config.toml: RUSTFLAGS would replace them.
        let output = Command::new(cargo)
            .current_dir(firmware_dir())
            .args(["build", "--release", "--locked", "--bins", "--target", TARGET])
            .arg("--target-dir")
            .arg(firmware_dir().join("target"))
            .env_remove("RUSTFLAGS")
            .env_remove("CARGO_ENCODED_RUSTFLAGS")
            .output()
            .map_err(|e| format!("cannot run cargo: {e}"))?;
        if output.status.success() {
            Ok(())
        } else {
            Err(format!(
                "building examples/firmware for {TARGET} failed (prerequisite: `rustup target add {TARGET}`):\n{}",
                String::from_utf8_lossy(&output.stderr)
            ))
        }
    })
}

fn built() {
    if let Err(e) = build() {
        panic!("{e}");
    }
}

/// Runs `elf` on QEMU's Cortex-M4F board with semihosting; its standard output, and whether it
/// exited with success.
fn run_on_qemu(elf: &Path) -> (String, bool) {
    let mut child = Command::new("qemu-system-arm")
        .args(["-machine", "mps2-an386", "-nographic"])
        .args(["-semihosting-config", "enable=on,target=native"])
        .arg("-kernel")
        .arg(elf)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| {
            panic!("cannot run qemu-system-arm ({e}): install it (Debian: apt-get install qemu-system-arm)")
        });
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("qemu's status") {
            break status;
        }
        if start.elapsed() > QEMU_TIMEOUT {
            child.kill().expect("qemu stops");
            panic!("the firmware did not exit within {QEMU_TIMEOUT:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let mut out = String::new();
    child
        .stdout
        .take()
        .expect("piped")
        .read_to_string(&mut out)
        .expect("utf-8 output");
    (out, status.success())
}

/// A sample as printed: the IEEE-754 bits of τ and τ̂d.
#[derive(Debug, PartialEq)]
struct Printed {
    precision: String,
    step: u32,
    tau: Vec<u64>,
    estimate: Vec<u64>,
}

/// What the firmware reported.
#[derive(Debug)]
struct Report {
    samples: Vec<Printed>,
    /// (precision, faults).
    faults: Vec<(String, u32)>,
    stack_used: u32,
    stack_size: u32,
}

fn hex(word: &str) -> u64 {
    u64::from_str_radix(word, 16).unwrap_or_else(|_| panic!("not hexadecimal bits: {word:?}"))
}

fn number(word: &str) -> u32 {
    word.parse()
        .unwrap_or_else(|_| panic!("not a decimal number: {word:?}"))
}

/// Parses the report documented in `examples/firmware/src/main.rs`.
fn parse(out: &str) -> Report {
    let dof = dob_scara::DOF;
    let mut report = Report {
        samples: Vec::new(),
        faults: Vec::new(),
        stack_used: 0,
        stack_size: 0,
    };
    let mut lines = out.lines();
    assert!(
        lines
            .next()
            .is_some_and(|l| l.starts_with("dob-firmware dob-scara")),
        "no header in:\n{out}"
    );
    for line in lines {
        let words: Vec<&str> = line.split(' ').collect();
        match words.as_slice() {
            ["sample", precision, step, "tau", rest @ ..] => {
                assert_eq!(rest.len(), 2 * dof + 1, "a truncated line: {line}");
                assert_eq!(rest[dof], "estimate", "a malformed line: {line}");
                report.samples.push(Printed {
                    precision: precision.to_string(),
                    step: number(step),
                    tau: rest[..dof].iter().map(|w| hex(w)).collect(),
                    estimate: rest[dof + 1..].iter().map(|w| hex(w)).collect(),
                });
            }
            ["faults", precision, count] => {
                report.faults.push((precision.to_string(), number(count)));
            }
            ["stack", "used", used, "of", size] => {
                report.stack_used = number(used);
                report.stack_size = number(size);
            }
            _ => panic!("an unexpected line from the firmware: {line:?}"),
        }
    }
    report
}

/// The scenario run on the host in precision T, printed the way the firmware prints it.
fn host<T: dob_scara::Real>(precision: &str, bits: impl Fn(T) -> u64) -> Vec<Printed> {
    let mut samples = Vec::new();
    let faults = closed_loop::run::<T>(|s: Sample<T>| {
        samples.push(Printed {
            precision: precision.to_string(),
            step: s.step,
            tau: s.tau.iter().map(|&x| bits(x)).collect(),
            estimate: s.estimate.iter().map(|&x| bits(x)).collect(),
        })
    });
    assert_eq!(faults, 0, "the host run of {precision} faulted");
    samples
}

/// The firmware computes in IEEE-754 single (the M4F's FPU) and double (compiler-builtins'
/// soft float, correctly rounded), the host in SSE single and double; both evaluate the same
/// Rust source in the same order, Rust never contracts a·b + c into a fused multiply–add, and
/// sin, cos and sqrt are libm's portable code (sqrt correctly rounded on either side). So every
/// operation rounds identically and the torques must agree bit for bit: any difference is a
/// real divergence (a different compiler transformation, a different libm), not round-off.
#[test]
#[ignore = "needs the thumbv7em-none-eabihf target and qemu-system-arm: cargo test --test firmware -- --ignored"]
fn the_firmware_prints_the_torques_the_host_computes_bit_for_bit() {
    built();
    let (out, success) = run_on_qemu(&binary("dob-firmware-example"));
    assert!(success, "the firmware reported a failure:\n{out}");
    let report = parse(&out);
    let mut expected = host::<f64>("f64", f64::to_bits);
    expected.extend(host::<f32>("f32", |x: f32| u64::from(x.to_bits())));
    assert_eq!(
        report.samples.len(),
        2 * (closed_loop::STEPS / closed_loop::EVERY) as usize
    );
    for (firmware, host) in report.samples.iter().zip(&expected) {
        assert_eq!(firmware, host, "the Cortex-M4F and the host disagree");
    }
    assert_eq!(
        report.faults,
        vec![("f64".to_string(), 0), ("f32".to_string(), 0)]
    );
    assert!(
        report.stack_used > 0 && report.stack_used < report.stack_size,
        "stack: {} of {} bytes",
        report.stack_used,
        report.stack_size
    );
    eprintln!(
        "firmware stack high-water mark: {} bytes",
        report.stack_used
    );
}

/// The scenario means something: for the ramp τd = d0 + d1·t (τ̈d = 0), the two-stage
/// observer's estimate converges (controller.md §4). A ramp sampled with a zero-order hold is
/// known only up to its change over one period, so after 3 s (many observer time constants)
/// the estimate of step k must be within |d1|·h of τd(t_k).
#[test]
#[ignore = "needs the thumbv7em-none-eabihf target and qemu-system-arm: cargo test --test firmware -- --ignored"]
fn the_scenario_estimates_the_ramp_disturbance() {
    let samples = host::<f64>("f64", f64::to_bits);
    let last = samples.last().expect("samples");
    let t = f64::from(last.step - 1) * closed_loop::PERIOD;
    let truth: [f64; dob_scara::DOF] = closed_loop::disturbance(t);
    let (d0, d1): ([f64; dob_scara::DOF], [f64; dob_scara::DOF]) =
        (closed_loop::disturbance(0.0), closed_loop::disturbance(1.0));
    for i in 0..dob_scara::DOF {
        let estimate = f64::from_bits(last.estimate[i]);
        let slope = d1[i] - d0[i];
        assert!(
            (estimate - truth[i]).abs() <= slope.abs() * closed_loop::PERIOD,
            "joint {i}: estimate {estimate}, disturbance {}",
            truth[i]
        );
    }
}

/// The firmware's period is the design's: the certificate holds at that rate only (§7).
#[test]
#[ignore = "needs the thumbv7em-none-eabihf target and qemu-system-arm: cargo test --test firmware -- --ignored"]
fn the_firmware_runs_at_the_designed_rate() {
    let text = std::fs::read_to_string(root().join("generated/scara/DESIGN.json"))
        .expect("the SCARA's design record");
    let record: dob_design::design::DesignRecord =
        serde_json::from_str(&text).expect("a design record");
    assert_eq!(closed_loop::PERIOD, 1.0 / record.rate_hz);
}

/// Flash bytes: every allocated section with contents in the file (the vector table, code,
/// read-only data and the initial values of .data, which the start-up code copies to RAM).
#[test]
#[ignore = "needs the thumbv7em-none-eabihf target and qemu-system-arm: cargo test --test firmware -- --ignored"]
fn the_firmware_reports_its_flash_size() {
    built();
    let bytes = std::fs::read(binary("dob-firmware-example")).expect("the firmware's ELF");
    let elf = object::File::parse(&*bytes).expect("an ELF file");
    let mut flash = 0;
    for section in elf.sections() {
        let allocated = matches!(section.flags(), SectionFlags::Elf { sh_flags } if sh_flags & u64::from(object::elf::SHF_ALLOC) != 0);
        if allocated && section.kind() != SectionKind::UninitializedData {
            eprintln!(
                "{:<16} {:>8} bytes",
                section.name().unwrap_or("?"),
                section.size()
            );
            flash += section.size();
        }
    }
    eprintln!("firmware flash: {flash} bytes");
    assert!(flash > 0 && flash <= 4 << 20, "flash {flash} bytes");
}

/// Every crate of `generated/` has its no-panic binary, and it linked (the shared build).
#[test]
#[ignore = "needs the thumbv7em-none-eabihf target and qemu-system-arm: cargo test --test firmware -- --ignored"]
fn every_emitted_crate_has_a_no_panic_proof() {
    built();
    for entry in std::fs::read_dir(root().join("generated")).expect("generated/") {
        let dir = entry.expect("an entry").path();
        if !dir.join("Cargo.toml").is_file() {
            continue;
        }
        let name = dir.file_name().expect("a name").to_string_lossy();
        let bin = format!("no_panic_{name}");
        assert!(
            firmware_dir().join(format!("src/bin/{bin}.rs")).is_file(),
            "generated/{name} has no examples/firmware/src/bin/{bin}.rs"
        );
        assert!(binary(&bin).is_file(), "{bin} was not linked");
    }
}
