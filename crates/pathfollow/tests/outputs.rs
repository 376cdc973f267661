//! Outputs go into what the user named and never replace it: regular files atomically,
//! symlinks written through, FIFOs and devices written into, `-` as standard input and
//! output, the umask respected, and an interrupted run leaving nothing behind. Everything
//! happens inside a temporary folder; device nodes are made there, never the system's.

mod common;

use std::path::Path;

use common::{
    assert_bad_input, command, names_in, pathfollow, pathfollow_with_stdin, stderr, stdout, write,
};

const SPIRAL: &[u8] = b"0 0 0\n0 10 5\n10 10 10\n10 0 15\n0 0 20\n";

/// What `sample` prints on standard output for the same arguments.
fn sample_stdout(extra: &[&str]) -> Vec<u8> {
    let mut args = vec!["sample"];
    args.extend_from_slice(extra);
    let o = pathfollow(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    o.stdout
}

/// What `p` itself is (a link is not followed).
fn kind(p: &Path) -> std::fs::FileType {
    std::fs::symlink_metadata(p).unwrap().file_type()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[cfg(unix)]
#[test]
fn a_symlink_is_written_through() {
    let dir = tempfile::tempdir().unwrap();
    let target = write(dir.path(), "target.csv", b"old content\n");
    let link = dir.path().join("link.csv");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let o = pathfollow(&["sample", "--out", s(&link)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(kind(&link).is_symlink());
    assert_eq!(std::fs::read(&target).unwrap(), sample_stdout(&[]));
    assert_eq!(names_in(dir.path()), ["link.csv", "target.csv"]);
}

#[cfg(unix)]
#[test]
fn a_fifo_is_written_into_with_a_reader_waiting() {
    use std::io::Read;
    use std::os::unix::fs::FileTypeExt;
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("pipe");
    assert!(
        std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || {
            let mut got = Vec::new();
            std::fs::File::open(&fifo)
                .unwrap()
                .read_to_end(&mut got)
                .unwrap();
            got
        })
    };
    let o = pathfollow(&["compare", "--format", "csv", "--out", s(&fifo)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let got = reader.join().unwrap();
    let expected = pathfollow(&["compare", "--format", "csv"]).stdout;
    assert_eq!(got, expected);
    assert!(kind(&fifo).is_fifo());
    assert_eq!(names_in(dir.path()), ["pipe"]);
}

/// Makes a character device `major:minor` in `dir`; `None` (with a visible note) where this
/// user may not (not root, or no mknod capability).
#[cfg(unix)]
fn char_device(dir: &Path, name: &str, major: u32, minor: u32) -> Option<std::path::PathBuf> {
    let p = dir.join(name);
    let made = std::process::Command::new("mknod")
        .arg(&p)
        .arg("c")
        .arg(major.to_string())
        .arg(minor.to_string())
        .output()
        .is_ok_and(|o| o.status.success());
    if made {
        Some(p)
    } else {
        eprintln!(
            "SKIPPED: cannot make a character device here (needs root): the device cases did not run"
        );
        None
    }
}

#[cfg(unix)]
#[test]
fn devices_are_written_into_never_replaced() {
    use std::os::unix::fs::FileTypeExt;
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // 1:7 is what /dev/full is, 1:3 what /dev/null is: made here, in the test's folder
    let (Some(full), Some(null), Some(full_glb)) = (
        char_device(d, "full", 1, 7),
        char_device(d, "null", 1, 3),
        char_device(d, "full.glb", 1, 7),
    ) else {
        return;
    };
    let is_device = |p: &Path| kind(p).is_char_device();

    let o = pathfollow(&["sample", "--out", s(&null)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(o.stdout.is_empty());

    for args in [
        vec!["sample", "--out", s(&full)],
        // more than the write buffer holds: the device is full while the rows stream
        vec![
            "sample",
            "--format",
            "json",
            "--per-segment",
            "200",
            "--out",
            s(&full),
        ],
        vec!["compare", "--out", s(&full)],
        vec!["info", "--out", s(&full)],
        // an hour of keys: the animation's keys stream when the device is already full
        vec!["export", "--duration", "3600", "--out", s(&full_glb)],
    ] {
        let o = pathfollow(&args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        assert_eq!(
            err.trim_end(),
            format!(
                "pathfollow: {}: cannot write: No space left on device",
                args[args.len() - 1]
            ),
            "{args:?}"
        );
        assert!(!err.contains("panicked"));
    }
    // a link to a device is followed to the device
    let link = d.join("link");
    std::os::unix::fs::symlink(&null, &link).unwrap();
    let o = pathfollow(&["export", "--out", s(&d.join("a.glb"))]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = pathfollow(&["sample", "--format", "json", "--out", s(&link)]);
    assert!(o.status.success(), "{}", stderr(&o));

    assert!(is_device(&full) && is_device(&null) && is_device(&full_glb));
    assert_eq!(names_in(d), ["a.glb", "full", "full.glb", "link", "null"]);
}

#[test]
fn dash_is_standard_output_for_text() {
    let dir = tempfile::tempdir().unwrap();
    for (args, plain) in [
        (vec!["sample", "--out", "-"], vec!["sample"]),
        (
            vec!["compare", "--format", "json", "--out", "-"],
            vec!["compare", "--format", "json"],
        ),
        (vec!["info", "--out", "-"], vec!["info"]),
    ] {
        let o = command(&args).current_dir(dir.path()).output().unwrap();
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(!o.stdout.is_empty());
        assert_eq!(o.stdout, pathfollow(&plain).stdout, "{args:?}");
    }
    assert!(names_in(dir.path()).is_empty(), "no file named -");

    // formats that come from the name cannot go to standard output
    for command_name in ["export", "render"] {
        let o = command(&[command_name, "--out", "-"])
            .current_dir(dir.path())
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        let err = stderr(&o);
        assert!(
            err.starts_with(&format!(
                "pathfollow: --out -: {command_name} cannot write to standard output"
            )),
            "{err}"
        );
        assert_eq!(err.lines().count(), 1);
    }
    assert!(names_in(dir.path()).is_empty());
}

#[test]
fn dash_is_standard_input_for_paths_and_models() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "spiral.txt", SPIRAL);
    let from_file = sample_stdout(&["--path", s(&file)]);
    let o = pathfollow_with_stdin(&["sample", "--path", "-"], SPIRAL);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(o.stdout, from_file);

    // errors name standard input and the line
    let o = pathfollow_with_stdin(&["sample", "--path", "-"], b"0 0 0\n1 2\n");
    assert_bad_input(&o, "<stdin>:2: expected 3 numbers, found 2: \"1 2\"");

    let obj = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    let o = pathfollow_with_stdin(&["info", "--model", "-"], obj);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.starts_with("model:        <stdin>\n"), "{text}");
    assert!(text.contains("triangles:    1\n"), "{text}");

    let o = pathfollow_with_stdin(
        &[
            "export",
            "--path",
            "-",
            "--model",
            "-",
            "--out",
            s(&dir.path().join("x.glb")),
        ],
        SPIRAL,
    );
    assert_bad_input(
        &o,
        "only one of --path and --model can read standard input (-)",
    );
}

#[cfg(unix)]
#[test]
fn new_files_follow_the_umask_and_replaced_files_keep_their_mode() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
    let bin = env!("CARGO_BIN_EXE_pathfollow");
    let under_umask = |umask: &str, args: &str| {
        let o = std::process::Command::new("sh")
            .arg("-c")
            .arg(format!("umask {umask} && exec \"$0\" {args}"))
            .arg(bin)
            .current_dir(dir.path())
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", stderr(&o));
    };
    under_umask("077", "sample --out private.csv");
    assert_eq!(mode(&dir.path().join("private.csv")), 0o600);
    under_umask("077", "export --out private.glb");
    assert_eq!(mode(&dir.path().join("private.glb")), 0o600);
    under_umask("022", "sample --out shared.csv");
    assert_eq!(mode(&dir.path().join("shared.csv")), 0o644);
    under_umask("002", "compare --out group.txt");
    assert_eq!(mode(&dir.path().join("group.txt")), 0o664);

    // an existing file keeps its mode whatever the umask
    let kept = write(dir.path(), "kept.csv", b"old");
    std::fs::set_permissions(&kept, std::fs::Permissions::from_mode(0o640)).unwrap();
    under_umask("077", "sample --out kept.csv");
    assert_eq!(mode(&kept), 0o640);
    assert_ne!(std::fs::read(&kept).unwrap(), b"old");
}

#[cfg(unix)]
#[test]
fn an_interrupted_write_leaves_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("big.csv");
    let old = write(dir.path(), "old.csv", b"keep me\n");
    for (target, signal, format) in [(&out, "-INT", "csv"), (&old, "-TERM", "json")] {
        // millions of rows: the run is still writing when the signal comes
        let args = ["sample", "--per-segment", "1000000", "--format", format];
        let mut child = command(&[&args[..], &["--out", s(target)]].concat())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        let started = std::time::Instant::now();
        // wait until the temporary file is there and growing
        loop {
            let tmp_len: u64 = std::fs::read_dir(dir.path())
                .unwrap()
                .map(|e| e.unwrap())
                .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
                .map(|e| e.metadata().map_or(0, |m| m.len()))
                .sum();
            if tmp_len > 0 {
                break;
            }
            assert!(
                child.try_wait().unwrap().is_none(),
                "the run ended before it was interrupted"
            );
            assert!(
                started.elapsed().as_secs() < 60,
                "no temporary file appeared"
            );
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        let sent = std::process::Command::new("kill")
            .arg(signal)
            .arg(child.id().to_string())
            .status()
            .unwrap();
        assert!(sent.success());
        let o = child.wait_with_output().unwrap();
        assert!(!o.status.success());
        assert!(
            stderr(&o).contains("interrupted; no output was written"),
            "{}",
            stderr(&o)
        );
    }
    assert_eq!(
        names_in(dir.path()),
        ["old.csv"],
        "no partial or temporary file"
    );
    assert_eq!(std::fs::read(&old).unwrap(), b"keep me\n");
}

/// `--out /dev/stdout` is a chain of links ending at /proc's magic link to the run's own
/// standard output (here a pipe): written into, never replaced. The link is made in the
/// test's folder, so a mistake could only replace that link.
#[cfg(target_os = "linux")]
#[test]
fn a_link_to_the_runs_own_standard_output_is_written_into() {
    let dir = tempfile::tempdir().unwrap();
    let link = dir.path().join("stdout");
    std::os::unix::fs::symlink("/proc/self/fd/1", &link).unwrap();
    let o = pathfollow(&["sample", "--out", s(&link)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(o.stdout, sample_stdout(&[]));
    assert!(kind(&link).is_symlink());
    assert_eq!(names_in(dir.path()), ["stdout"]);
}

/// Pictures follow the same rules: a PNG through a symlink, a GIF into a device, a sequence
/// whose frames are links.
#[cfg(unix)]
#[test]
fn render_outputs_follow_the_same_rules() {
    use std::os::unix::fs::FileTypeExt;
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let target = write(d, "target.png", b"old");
    let link = d.join("link.png");
    std::os::unix::fs::symlink("target.png", &link).unwrap();
    let Some(o) = common::with_renderer(&["render", "--size", "64x48", "--out", s(&link)]) else {
        return;
    };
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::read(&target).unwrap().starts_with(b"\x89PNG"));
    assert!(kind(&link).is_symlink());

    let frame_target = write(d, "first.png", b"old");
    std::os::unix::fs::symlink(&frame_target, d.join("f0.png")).unwrap();
    let o = pathfollow(&[
        "render",
        "--size",
        "64x48",
        "--frames",
        "2",
        "--out",
        s(&d.join("f%d.png")),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        std::fs::read(&frame_target)
            .unwrap()
            .starts_with(b"\x89PNG")
    );
    assert!(
        std::fs::read(d.join("f1.png"))
            .unwrap()
            .starts_with(b"\x89PNG")
    );

    if let Some(null) = char_device(d, "null.gif", 1, 3) {
        let o = pathfollow(&[
            "render",
            "--size",
            "64x48",
            "--frames",
            "2",
            "--out",
            s(&null),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(kind(&null).is_char_device());
    }
    let mut names = names_in(d);
    names.retain(|n| n != "null.gif");
    assert_eq!(
        names,
        ["f0.png", "f1.png", "first.png", "link.png", "target.png"]
    );
}
