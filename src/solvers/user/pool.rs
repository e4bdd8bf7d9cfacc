//! A user solver's workers: started when a case first needs one (never by
//! `check`), at most `workers` of them, each taken by one case at a time;
//! a worker that fails is killed with its process group and a new one is
//! started for the next case. Every live worker is known process-wide, so
//! that the end of a run, an error path or a second Ctrl-C ends them all.

use super::lock;
use super::log::Log;
use super::protocol;
use super::worker::{Failure, Worker};
use std::path::PathBuf;
use std::sync::{Arc, Condvar, Mutex, Weak};
use std::time::Duration;

/// Consecutive failed starts after which the solver gives up: its
/// remaining cases fail at once with the first start's reason.
pub const MAX_FAILED_STARTS: usize = 3;
/// How long a worker may take to exit after its stdin closes.
pub const GRACE: Duration = Duration::from_millis(500);

/// What starts a worker.
#[derive(Debug, Clone)]
pub struct Launch {
    pub program: PathBuf,
    pub args: Vec<String>,
    pub dir: PathBuf,
    pub timeout: Duration,
}

#[derive(Default)]
struct State {
    idle: Vec<Worker>,
    /// Workers taken by a case, or being started.
    busy: usize,
    failed_starts: usize,
    /// Set once starting has failed [`MAX_FAILED_STARTS`] times in a row.
    given_up: Option<String>,
}

pub struct Pool {
    launch: Launch,
    max: usize,
    state: Mutex<State>,
    freed: Condvar,
    pub log: Arc<Mutex<Log>>,
}

impl Pool {
    pub fn new(launch: Launch, max: usize) -> Arc<Pool> {
        let pool = Arc::new(Pool {
            launch,
            max: max.max(1),
            state: Mutex::new(State::default()),
            freed: Condvar::new(),
            log: Arc::default(),
        });
        lock(pools()).push(Arc::downgrade(&pool));
        pool
    }

    /// A worker for one case: an idle one, a new one while fewer than
    /// `max` run, or the next one freed.
    pub fn take(&self) -> Result<Worker, String> {
        let mut st = lock(&self.state);
        loop {
            if let Some(why) = &st.given_up {
                return Err(why.clone());
            }
            if let Some(w) = st.idle.pop() {
                st.busy += 1;
                return Ok(w);
            }
            if st.busy < self.max {
                st.busy += 1;
                drop(st);
                let started = self.start();
                let mut st = lock(&self.state);
                return match started {
                    Ok(w) => {
                        st.failed_starts = 0;
                        Ok(w)
                    }
                    Err(why) => {
                        st.busy -= 1;
                        st.failed_starts += 1;
                        if st.failed_starts >= MAX_FAILED_STARTS {
                            st.given_up = Some(format!(
                                "{why} (after {MAX_FAILED_STARTS} failed starts the remaining cases are not tried)"
                            ));
                        }
                        self.freed.notify_all();
                        Err(why)
                    }
                };
            }
            st = self.freed.wait(st).unwrap_or_else(|e| e.into_inner());
        }
    }

    /// How long a case may take.
    pub fn timeout(&self) -> Duration {
        self.launch.timeout
    }

    /// A worker that answered well goes back for the next case.
    pub fn give_back(&self, w: Worker) {
        let mut st = lock(&self.state);
        st.busy -= 1;
        st.idle.push(w);
        self.freed.notify_one();
    }

    /// A worker that failed: killed; the next case starts a new one.
    pub fn discard(&self, w: Worker) {
        w.kill();
        let mut st = lock(&self.state);
        st.busy -= 1;
        self.freed.notify_one();
    }

    /// Start a worker and read its announcement.
    fn start(&self) -> Result<Worker, String> {
        let l = &self.launch;
        let mut w =
            Worker::start(&l.program, &l.args, &l.dir, Arc::clone(&self.log)).map_err(|e| {
                format!(
                    "cannot start the worker `{}` in {}: {e}",
                    l.program.display(),
                    l.dir.display()
                )
            })?;
        let first = match w.receive(l.timeout) {
            Ok(line) => line,
            Err(f) => {
                let why = describe(&f, l.timeout);
                w.kill();
                return Err(format!("the worker did not start: {why}"));
            }
        };
        if let Err(why) = protocol::handshake(&first) {
            w.kill();
            return Err(format!("the worker did not start: {why}"));
        }
        Ok(w)
    }

    /// End every idle worker (closing its stdin first).
    pub fn shutdown(&self) {
        let idle = std::mem::take(&mut lock(&self.state).idle);
        std::thread::scope(|s| {
            for w in idle {
                s.spawn(move || w.stop(GRACE));
            }
        });
    }
}

/// A failure in words, for a case's message.
pub fn describe(f: &Failure, timeout: Duration) -> String {
    match f {
        Failure::Exited { status, stderr } if stderr.is_empty() => {
            format!("the worker exited ({status}); it wrote nothing to stderr")
        }
        Failure::Exited { status, stderr } => {
            format!("the worker exited ({status}); its last stderr lines: {stderr}")
        }
        Failure::TimedOut => format!("timed out after {} s", fmt_seconds(timeout)),
        Failure::Garbled(what) => format!("the worker answered with {what}"),
        Failure::Write(e) => format!("the worker stopped reading its input ({e})"),
        Failure::Interrupted => "interrupted".into(),
    }
}

fn fmt_seconds(d: Duration) -> String {
    crate::format::number::fmt_num(d.as_secs_f64())
}

fn pools() -> &'static Mutex<Vec<Weak<Pool>>> {
    static POOLS: Mutex<Vec<Weak<Pool>>> = Mutex::new(Vec::new());
    &POOLS
}

fn live() -> &'static Mutex<Vec<u32>> {
    static LIVE: Mutex<Vec<u32>> = Mutex::new(Vec::new());
    &LIVE
}

/// A worker process started (its pid leads its process group).
pub(super) fn register(pid: u32) {
    lock(live()).push(pid);
}

/// A worker process reaped.
pub(super) fn unregister(pid: u32) {
    lock(live()).retain(|&p| p != pid);
}

/// End every user solver's idle workers gracefully (the end of a run).
pub fn shutdown_all() {
    let pools: Vec<Arc<Pool>> = lock(pools()).iter().filter_map(Weak::upgrade).collect();
    for p in pools {
        p.shutdown();
    }
    kill_all();
}

/// SIGKILL the process group of every live worker (a second Ctrl-C, or what
/// [`shutdown_all`] left).
pub fn kill_all() {
    let pids = std::mem::take(&mut *lock(live()));
    for pid in pids {
        #[cfg(unix)]
        // SAFETY: killpg with a group id casebook created for a worker.
        unsafe {
            libc::killpg(pid as libc::pid_t, libc::SIGKILL);
        }
    }
}

/// How many worker processes are live (for tests).
pub fn live_count() -> usize {
    lock(live()).len()
}
