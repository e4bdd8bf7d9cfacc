//! One worker process of a user solver: started in its own process group,
//! spoken to in JSON lines (see [`super::protocol`]), and killed with its
//! whole group when it fails, hangs or the run ends.
//!
//! Two threads per worker read its pipes, so that a worker that writes a
//! lot to stderr never blocks on a full pipe, and so that a reply can be
//! waited for with a deadline: stdout lines arrive on a channel, stderr
//! lines go to the solver's log and to the worker's own tail (the last
//! lines, quoted when it exits).

use super::lock;
use super::log::{Log, Tail};
use std::io::{BufRead, BufReader, Read, Write};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// Longest line read from a worker: a longer one is garbage.
pub const MAX_LINE_BYTES: usize = 16 << 20;

/// What the stdout reader hands over.
enum Line {
    Text(String),
    TooLong,
    NotUtf8,
    Closed,
}

/// How waiting for a worker's line ended, when it did not give one.
#[derive(Debug)]
pub enum Failure {
    /// It closed stdout (it exited): the exit status and its last stderr lines.
    Exited { status: String, stderr: String },
    /// No line within the deadline.
    TimedOut,
    /// A line over [`MAX_LINE_BYTES`], or not UTF-8.
    Garbled(&'static str),
    /// Writing the request failed (the worker is gone).
    Write(String),
    /// Ctrl-C.
    Interrupted,
}

/// A live worker.
pub struct Worker {
    child: Child,
    stdin: ChildStdin,
    lines: Receiver<Line>,
    tail: Arc<Mutex<Tail>>,
    stderr_done: Receiver<()>,
}

impl Worker {
    /// Start `program args…` in `dir`, in a new process group, with piped
    /// stdio; its stderr lines go to `log`.
    pub fn start(
        program: &std::path::Path,
        args: &[String],
        dir: &std::path::Path,
        log: Arc<Mutex<Log>>,
    ) -> std::io::Result<Worker> {
        let mut command = Command::new(program);
        command
            .args(args)
            .current_dir(dir)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped());
        #[cfg(unix)]
        {
            use std::os::unix::process::CommandExt;
            // Its own group, so that a timeout or the end of the run kills
            // whatever it started too, and a terminal's Ctrl-C reaches
            // casebook alone (which then ends the group).
            command.process_group(0);
            #[cfg(target_os = "linux")]
            // SAFETY: the closure runs in the forked child before exec and
            // calls only async-signal-safe functions (prctl, getppid,
            // _exit); it allocates nothing and takes no lock.
            unsafe {
                let parent = libc::getpid();
                command.pre_exec(move || {
                    // Killed if casebook dies without ending it (SIGKILL,
                    // a crash): no orphan outlives the run.
                    libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL);
                    if libc::getppid() != parent {
                        libc::_exit(1);
                    }
                    Ok(())
                });
            }
        }
        let mut child = command.spawn()?;
        super::pool::register(child.id());
        let (Some(stdin), Some(stdout), Some(stderr)) =
            (child.stdin.take(), child.stdout.take(), child.stderr.take())
        else {
            kill_group(&mut child);
            return Err(std::io::Error::other("the worker's pipes were not opened"));
        };
        let (line_tx, lines) = mpsc::channel();
        std::thread::spawn(move || {
            let mut reader = BufReader::new(stdout);
            loop {
                let mut buf = Vec::new();
                let read = (&mut reader)
                    .take(MAX_LINE_BYTES as u64 + 1)
                    .read_until(b'\n', &mut buf);
                let line = match read {
                    Ok(0) | Err(_) => Line::Closed,
                    Ok(_) if buf.len() > MAX_LINE_BYTES => Line::TooLong,
                    Ok(_) => match String::from_utf8(buf) {
                        Ok(s) => Line::Text(s),
                        Err(_) => Line::NotUtf8,
                    },
                };
                let last = !matches!(line, Line::Text(_));
                if line_tx.send(line).is_err() || last {
                    return;
                }
            }
        });
        let tail = Arc::new(Mutex::new(Tail::default()));
        let (done_tx, stderr_done) = mpsc::channel();
        {
            let tail = Arc::clone(&tail);
            std::thread::spawn(move || {
                let mut reader = BufReader::new(stderr);
                let mut buf = Vec::new();
                loop {
                    buf.clear();
                    match (&mut reader).take(64 << 10).read_until(b'\n', &mut buf) {
                        Ok(0) | Err(_) => break,
                        Ok(_) => {
                            let text = String::from_utf8_lossy(&buf);
                            let text = text.trim_end_matches(['\n', '\r']);
                            lock(&tail).push(text);
                            lock(&log).push(text);
                        }
                    }
                }
                let _ = done_tx.send(());
            });
        }
        Ok(Worker {
            child,
            stdin,
            lines,
            tail,
            stderr_done,
        })
    }

    /// Send one line (a newline is added).
    pub fn send(&mut self, line: &str) -> Result<(), Failure> {
        let write = self
            .stdin
            .write_all(line.as_bytes())
            .and_then(|()| self.stdin.write_all(b"\n"))
            .and_then(|()| self.stdin.flush());
        write.map_err(|e| Failure::Write(e.to_string()))
    }

    /// The next line, waiting at most `timeout` (and never past Ctrl-C).
    pub fn receive(&mut self, timeout: Duration) -> Result<String, Failure> {
        let deadline = Instant::now() + timeout;
        loop {
            let now = Instant::now();
            if now >= deadline {
                return Err(Failure::TimedOut);
            }
            if crate::interrupt::requested() {
                return Err(Failure::Interrupted);
            }
            // Wake now and then to notice Ctrl-C.
            let slice = (deadline - now).min(Duration::from_millis(100));
            match self.lines.recv_timeout(slice) {
                Ok(Line::Text(s)) => return Ok(s),
                Ok(Line::TooLong) => return Err(Failure::Garbled("a line over 16 MiB")),
                Ok(Line::NotUtf8) => return Err(Failure::Garbled("a line that is not UTF-8")),
                Ok(Line::Closed) | Err(RecvTimeoutError::Disconnected) => {
                    return Err(self.exited());
                }
                Err(RecvTimeoutError::Timeout) => {}
            }
        }
    }

    /// The worker closed stdout: wait (briefly) for it to exit and for the
    /// rest of its stderr.
    fn exited(&mut self) -> Failure {
        let until = Instant::now() + Duration::from_secs(2);
        let status = loop {
            match self.child.try_wait() {
                Ok(Some(s)) => break describe(s),
                Ok(None) if Instant::now() < until => std::thread::sleep(Duration::from_millis(5)),
                Ok(None) => break "still running with its stdout closed".to_string(),
                Err(e) => break format!("unknown ({e})"),
            }
        };
        let _ = self.stderr_done.recv_timeout(Duration::from_millis(500));
        Failure::Exited {
            status,
            stderr: lock(&self.tail).text(),
        }
    }

    /// End the worker: close its stdin (a well-behaved worker exits at end
    /// of input), give it `grace`, then kill its whole group.
    pub fn stop(mut self, grace: Duration) {
        drop(self.stdin);
        let until = Instant::now() + grace;
        while Instant::now() < until {
            if let Ok(Some(_)) = self.child.try_wait() {
                break;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        kill_group(&mut self.child);
    }

    /// Kill the worker and its group now.
    pub fn kill(mut self) {
        kill_group(&mut self.child);
    }
}

/// SIGKILL the child's process group (it leads it), then reap the child.
fn kill_group(child: &mut Child) {
    let pid = child.id();
    #[cfg(unix)]
    // SAFETY: killpg with a group id casebook created for this child.
    unsafe {
        libc::killpg(pid as libc::pid_t, libc::SIGKILL);
    }
    let _ = child.kill();
    let _ = child.wait();
    super::pool::unregister(pid);
}

/// "exit status 3", "killed by signal 9".
fn describe(s: std::process::ExitStatus) -> String {
    if let Some(code) = s.code() {
        return format!("exit status {code}");
    }
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        if let Some(sig) = s.signal() {
            return format!("killed by signal {sig}");
        }
    }
    s.to_string()
}
