//! Where results go, the same way for every command that writes and for the viewer's
//! saves (not on the web, where outputs are downloads).
//!
//! An output name (`--out NAME`, a file saved) is resolved once, by [`OutputFile::create`]:
//! - `-`, or no `--out` where a command allows it: standard output.
//! - a regular file, or a name that does not exist yet: the result is written to a
//!   temporary file in the same folder and renamed over the name only when it is complete,
//!   so a failed or interrupted run leaves no half-written file. A file that is replaced
//!   keeps its permissions; a new one gets `0666` less the umask, like any file a program
//!   creates.
//! - a symbolic link: the link is followed (through every link in a chain) and its target
//!   is written as above; the link itself stays.
//! - anything that is not a regular file (a FIFO, a character or block device, a socket, a
//!   terminal): it is opened and written into directly; nothing is created, renamed or
//!   removed beside it.
//!
//! Writing over one of the run's input files is refused ([`OutputError::Usage`]: exit
//! status 2 on the command line). A write error names the file and the cause in one line
//! (`out.csv: cannot write: No space left on device`). A reader that closes standard output early (`| head`) is not an error.
//!
//! Results stream: an [`OutputFile`] is a buffered [`Write`], so a command writes rows as it
//! computes them and memory does not grow with the size of the output.

use std::fs::{File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Why an output could not be written: one line that names the file and the cause.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The name given cannot be an output (a folder, an input of the same run): a usage
    /// error.
    #[error("{0}")]
    Usage(String),
    /// The file could not be created, written or renamed into place.
    #[error("{0}")]
    Failed(String),
}

/// The result of an output's operations.
pub type Result<T, E = OutputError> = std::result::Result<T, E>;

/// The name that stands for standard input (`--path -`, `--model -`) or output (`--out -`).
pub const STANDARD_STREAM: &str = "-";

/// Whether `name` is `-`, standard input or output.
#[must_use]
pub fn is_standard_stream(name: &Path) -> bool {
    name.as_os_str() == STANDARD_STREAM
}

/// Size of the write buffer.
const BUFFER_BYTES: usize = 256 * 1024;

/// Symbolic links followed at most before giving up (as the kernel's `ELOOP` limit).
const MAX_LINKS: usize = 40;

/// One output, open for writing. Write to it, then call [`OutputFile::finish`]; dropping it
/// unfinished discards what a temporary file received.
pub struct OutputFile {
    /// How to name the output to the user.
    name: String,
    /// `None` only once `finish` took it.
    sink: Option<Sink>,
}

enum Sink {
    /// Standard output; `closed` once the reader went away.
    Stdout { out: io::Stdout, closed: bool },
    /// A temporary file renamed over `target` by `finish`.
    Replace {
        out: BufWriter<EarlyWriteback>,
        target: PathBuf,
        /// The permissions of the file being replaced, which the result keeps.
        keep: Option<std::fs::Permissions>,
    },
    /// A FIFO, a device or anything else that is written into.
    Direct(BufWriter<File>),
}

impl OutputFile {
    /// Opens `out` (standard output for `None` or `-`) by the rules of this module. `inputs`
    /// are the files this run reads: writing over one of them is refused.
    pub fn create(out: Option<&Path>, inputs: &[&Path]) -> Result<OutputFile> {
        let Some(out) = out.filter(|o| !is_standard_stream(o)) else {
            return Ok(OutputFile {
                name: "standard output".to_owned(),
                sink: Some(Sink::Stdout {
                    out: io::stdout(),
                    closed: false,
                }),
            });
        };
        let name = out.display().to_string();
        refuse_overwriting_inputs(out, inputs)?;
        // the kernel follows the links, /proc's magic ones (/dev/stdout) included
        let sink = match std::fs::metadata(out) {
            Ok(m) if m.is_dir() => {
                return Err(OutputError::Usage(format!(
                    "{name}: is a folder, not a file"
                )));
            }
            Ok(m) if !m.is_file() => {
                let file = OpenOptions::new()
                    .write(true)
                    .open(out)
                    .map_err(|e| cannot(&name, "open", &e))?;
                Sink::Direct(BufWriter::with_capacity(BUFFER_BYTES, file))
            }
            Ok(m) => {
                // replace the file the links end at, in its own folder
                let target = out.canonicalize().map_err(|e| cannot(&name, "open", &e))?;
                Sink::Replace {
                    out: BufWriter::with_capacity(
                        BUFFER_BYTES,
                        EarlyWriteback::new(temporary_beside(&target, &name)?),
                    ),
                    target,
                    keep: Some(m.permissions()),
                }
            }
            Err(e) if e.kind() == io::ErrorKind::NotFound => {
                // a new file, or the missing end of a chain of links, which is created
                let target = follow_links(out).map_err(|e| cannot(&name, "follow the link", &e))?;
                Sink::Replace {
                    out: BufWriter::with_capacity(
                        BUFFER_BYTES,
                        EarlyWriteback::new(temporary_beside(&target, &name)?),
                    ),
                    target,
                    keep: None,
                }
            }
            Err(e) => return Err(cannot(&name, "open", &e)),
        };
        Ok(OutputFile {
            name,
            sink: Some(sink),
        })
    }

    /// How to name the output in messages: the name the user gave, or "standard output".
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Flushes everything and, for a regular file, renames the temporary file over the
    /// name. Errors name the file and the cause.
    pub fn finish(mut self) -> Result<()> {
        let name = std::mem::take(&mut self.name);
        let Some(sink) = self.sink.take() else {
            return Ok(());
        };
        match sink {
            Sink::Stdout { mut out, closed } => {
                if closed {
                    return Ok(());
                }
                match out.flush() {
                    Err(e) if e.kind() == io::ErrorKind::BrokenPipe => Ok(()),
                    other => other.map_err(|e| cannot(&name, "write", &e)),
                }
            }
            Sink::Direct(mut out) => out.flush().map_err(|e| cannot(&name, "write", &e)),
            Sink::Replace { out, target, keep } => {
                let tmp = out
                    .into_inner()
                    .map_err(|e| cannot(&name, "write", e.error()))?
                    .file;
                tmp.as_file()
                    .sync_all()
                    .map_err(|e| cannot(&name, "write", &e))?;
                if let Some(permissions) = keep {
                    tmp.as_file()
                        .set_permissions(permissions)
                        .map_err(|e| cannot(&name, "set the permissions of", &e))?;
                }
                // hold the registry while renaming, so that an interrupt either sees the
                // temporary file (and removes it) or the finished output
                let mut pending = lock_pending();
                let tmp_path = tmp.path().to_path_buf();
                let result = tmp
                    .persist(&target)
                    .map_err(|e| cannot(&name, "write", &e.error));
                pending.retain(|p| p != &tmp_path);
                result.map(|_| ())
            }
        }
    }
}

impl Write for OutputFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let Some(sink) = &mut self.sink else {
            return Err(io::Error::other("the output is finished"));
        };
        match sink {
            Sink::Stdout { closed: true, .. } => Ok(buf.len()),
            Sink::Stdout { out, closed } => match out.write(buf) {
                // a closed pipe (`| head`) is the reader's choice: drop the rest quietly
                Err(e) if e.kind() == io::ErrorKind::BrokenPipe => {
                    *closed = true;
                    Ok(buf.len())
                }
                other => other,
            },
            Sink::Replace { out, .. } => out.write(buf),
            Sink::Direct(out) => out.write(buf),
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        let Some(sink) = &mut self.sink else {
            return Ok(());
        };
        match sink {
            Sink::Stdout { closed: true, .. } => Ok(()),
            Sink::Stdout { out, closed } => match out.flush() {
                Err(e) if e.kind() == io::ErrorKind::BrokenPipe => {
                    *closed = true;
                    Ok(())
                }
                other => other,
            },
            Sink::Replace { out, .. } => out.flush(),
            Sink::Direct(out) => out.flush(),
        }
    }
}

impl Drop for OutputFile {
    fn drop(&mut self) {
        // an unfinished temporary file is removed by tempfile; forget it here
        if let Some(Sink::Replace { out, .. }) = &self.sink {
            let path = out.get_ref().file.path().to_path_buf();
            lock_pending().retain(|p| p != &path);
        }
    }
}

/// Bytes written between two requests to start writing the temporary file to disk.
const WRITEBACK_BYTES: u64 = 8 * 1024 * 1024;

/// The temporary file of a [`Sink::Replace`], which asks the kernel to start writing each
/// stretch of [`WRITEBACK_BYTES`] to disk as soon as it is written (`sync_file_range` with
/// `SYNC_FILE_RANGE_WRITE`, Linux only; it does not wait). The disk then works while the
/// rest is computed, and the `fsync` before the rename waits for the last stretch only,
/// not for the whole file (about 0.1 s for 290 MB here). A hint: its errors are ignored,
/// since the `fsync` reports any.
struct EarlyWriteback {
    file: tempfile::NamedTempFile,
    /// Bytes written so far.
    written: u64,
    /// Bytes before this were handed to the kernel's writeback.
    started: u64,
}

impl EarlyWriteback {
    fn new(file: tempfile::NamedTempFile) -> Self {
        EarlyWriteback {
            file,
            written: 0,
            started: 0,
        }
    }

    #[cfg(target_os = "linux")]
    fn start_writeback(&mut self) {
        use std::os::fd::AsRawFd;
        let (Ok(offset), Ok(len)) = (
            i64::try_from(self.started),
            i64::try_from(self.written - self.started),
        ) else {
            return;
        };
        // SAFETY: the descriptor is the open temporary file's, owned by `self.file` for the
        // whole call; the call reads no memory of this process.
        unsafe {
            libc::sync_file_range(
                self.file.as_file().as_raw_fd(),
                offset,
                len,
                libc::SYNC_FILE_RANGE_WRITE,
            );
        }
        self.started = self.written;
    }

    #[cfg(not(target_os = "linux"))]
    fn start_writeback(&mut self) {}
}

impl Write for EarlyWriteback {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let n = self.file.write(buf)?;
        self.written += n as u64;
        if self.written - self.started >= WRITEBACK_BYTES {
            self.start_writeback();
        }
        Ok(n)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.file.flush()
    }
}

/// Writes `contents` to `out` (standard output for `None` or `-`) by the rules of this
/// module: the whole of a small result at once.
pub fn write_output(out: Option<&Path>, inputs: &[&Path], contents: &[u8]) -> Result<()> {
    let mut file = OutputFile::create(out, inputs)?;
    file.write_all(contents)
        .map_err(|e| cannot(file.name(), "write", &e))?;
    file.finish()
}

/// The error of a failed write to `file`, in the module's one-line form.
#[must_use]
pub fn write_error(file: &OutputFile, e: &io::Error) -> OutputError {
    cannot(file.name(), "write", e)
}

/// `NAME: cannot VERB: CAUSE`, the cause without the "(os error N)" tail.
fn cannot(name: &str, verb: &str, e: &io::Error) -> OutputError {
    OutputError::Failed(format!(
        "{name}: cannot {verb}: {}",
        pathfollow_io::plain_cause(e)
    ))
}

/// Where a chain of symbolic links ends (the name itself when it is no link). The end may
/// not exist yet: a dangling link creates its target.
fn follow_links(name: &Path) -> io::Result<PathBuf> {
    let mut at = name.to_path_buf();
    for _ in 0..MAX_LINKS {
        match std::fs::symlink_metadata(&at) {
            Ok(m) if m.file_type().is_symlink() => {
                let to = std::fs::read_link(&at)?;
                at = match at.parent() {
                    Some(folder) if to.is_relative() => folder.join(to),
                    _ => to,
                };
            }
            _ => return Ok(at),
        }
    }
    Err(io::Error::other("too many levels of symbolic links"))
}

/// A temporary file in the folder of `target`, created `0666` less the umask and
/// registered so that an interrupt removes it.
fn temporary_beside(target: &Path, name: &str) -> Result<tempfile::NamedTempFile> {
    let folder = match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let mut builder = tempfile::Builder::new();
    builder.prefix(".pathfollow-").suffix(".tmp");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        // the kernel takes the umask off, as for any new file
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    install_interrupt_handler();
    let mut pending = lock_pending();
    let tmp = builder.tempfile_in(&folder).map_err(|e| {
        OutputError::Failed(format!(
            "{name}: cannot create a file in {}: {}",
            folder.display(),
            pathfollow_io::plain_cause(&e)
        ))
    })?;
    pending.push(tmp.path().to_path_buf());
    Ok(tmp)
}

fn refuse_overwriting_inputs(out: &Path, inputs: &[&Path]) -> Result<()> {
    let Ok(target) = out.canonicalize() else {
        return Ok(()); // does not exist yet, so it is no input
    };
    for input in inputs.iter().filter(|i| !is_standard_stream(i)) {
        if input.canonicalize().is_ok_and(|i| i == target) {
            return Err(OutputError::Usage(format!(
                "{}: refusing to write the output over an input file",
                out.display()
            )));
        }
    }
    Ok(())
}

/// Temporary files not yet renamed: an interrupt (Ctrl-C, SIGTERM) removes them before the
/// process ends, so that it leaves nothing behind.
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn lock_pending() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    PENDING
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// Exit status of a run ended by an interrupt (128 + SIGINT, as shells report it).
const INTERRUPTED: i32 = 130;

fn install_interrupt_handler() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // where a handler cannot be installed, an interrupt leaves the temporary file (but
        // never a half-written output)
        let _ = ctrlc::set_handler(|| {
            for p in lock_pending().drain(..) {
                let _ = std::fs::remove_file(p);
            }
            eprintln!("pathfollow: interrupted; no output was written");
            std::process::exit(INTERRUPTED);
        });
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names_in(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn a_new_file_is_written_whole_and_nothing_else_stays() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("a.csv");
        write_output(Some(&out), &[], b"hello\n").unwrap();
        assert_eq!(std::fs::read(&out).unwrap(), b"hello\n");
        assert_eq!(names_in(dir.path()), ["a.csv"]);
    }

    #[test]
    fn a_file_of_many_writeback_stretches_is_written_whole() {
        // 2.5 stretches of early writeback, in writes of uneven sizes, over an old file
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("big.bin");
        std::fs::write(&out, b"old").unwrap();
        let len = (WRITEBACK_BYTES * 5 / 2) as usize;
        let bytes: Vec<u8> = (0..len).map(|i| (i % 251) as u8).collect();
        let mut file = OutputFile::create(Some(&out), &[]).unwrap();
        let mut rest = &bytes[..];
        let mut size = 1;
        while !rest.is_empty() {
            let (now, later) = rest.split_at(size.min(rest.len()));
            file.write_all(now).unwrap();
            rest = later;
            size = size * 7 % 1_000_003 + 1;
        }
        file.finish().unwrap();
        assert!(std::fs::read(&out).unwrap() == bytes);
        assert_eq!(names_in(dir.path()), ["big.bin"]);
    }

    #[test]
    fn an_unfinished_output_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("a.csv");
        std::fs::write(&out, b"old").unwrap();
        let mut f = OutputFile::create(Some(&out), &[]).unwrap();
        f.write_all(b"half of it").unwrap();
        let names = names_in(dir.path());
        assert_eq!(names.len(), 2, "the temporary file beside it");
        let tmp = dir
            .path()
            .join(names.iter().find(|n| *n != "a.csv").unwrap());
        assert!(lock_pending().contains(&tmp), "registered for interrupts");
        drop(f);
        assert_eq!(names_in(dir.path()), ["a.csv"]);
        assert_eq!(std::fs::read(&out).unwrap(), b"old");
        assert!(!lock_pending().contains(&tmp));
    }

    #[cfg(unix)]
    #[test]
    fn a_symlink_is_written_through_and_stays_a_link() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("target.csv");
        std::fs::write(&target, b"old").unwrap();
        // a chain of two links, one of them relative
        let link1 = dir.path().join("link1.csv");
        std::os::unix::fs::symlink("target.csv", &link1).unwrap();
        let link2 = dir.path().join("link2.csv");
        std::os::unix::fs::symlink(&link1, &link2).unwrap();
        write_output(Some(&link2), &[], b"new").unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), b"new");
        for l in [&link1, &link2] {
            assert!(
                std::fs::symlink_metadata(l)
                    .unwrap()
                    .file_type()
                    .is_symlink()
            );
        }
        // a dangling link creates its target
        let dangling = dir.path().join("dangling.csv");
        std::os::unix::fs::symlink("made.csv", &dangling).unwrap();
        write_output(Some(&dangling), &[], b"made").unwrap();
        assert_eq!(std::fs::read(dir.path().join("made.csv")).unwrap(), b"made");
        assert!(
            std::fs::symlink_metadata(&dangling)
                .unwrap()
                .file_type()
                .is_symlink()
        );
    }

    #[cfg(unix)]
    #[test]
    fn a_replaced_file_keeps_its_mode() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("a.csv");
        std::fs::write(&out, b"old").unwrap();
        std::fs::set_permissions(&out, std::fs::Permissions::from_mode(0o640)).unwrap();
        write_output(Some(&out), &[], b"new").unwrap();
        let mode = std::fs::metadata(&out).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o640);
    }

    #[cfg(unix)]
    #[test]
    fn a_fifo_is_written_into_and_stays_a_fifo() {
        use std::io::Read;
        use std::os::unix::fs::FileTypeExt;
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("pipe");
        let status = std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap();
        assert!(status.success());
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || {
                let mut s = String::new();
                File::open(&fifo).unwrap().read_to_string(&mut s).unwrap();
                s
            })
        };
        write_output(Some(&fifo), &[], b"through the pipe\n").unwrap();
        assert_eq!(reader.join().unwrap(), "through the pipe\n");
        let kind = std::fs::symlink_metadata(&fifo).unwrap().file_type();
        assert!(kind.is_fifo());
        assert_eq!(names_in(dir.path()), ["pipe"]);
    }

    #[test]
    fn a_folder_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let e = write_output(Some(dir.path()), &[], b"x").unwrap_err();
        assert!(matches!(e, OutputError::Usage(_)), "{e}");
        assert!(e.to_string().ends_with(": is a folder, not a file"), "{e}");
    }

    #[test]
    fn os_error_tails_are_left_out() {
        let e = io::Error::from_raw_os_error(28);
        assert_eq!(
            cannot("x.csv", "write", &e).to_string(),
            "x.csv: cannot write: No space left on device"
        );
    }
}
