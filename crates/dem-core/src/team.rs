//! A team of rayon workers that stays awake for the length of a run, handing out
//! the chunks of each stage by an atomic counter.
//!
//! **Why not one rayon parallel iterator per stage.** A step has four or five
//! parallel regions (neighbour rows, wall contacts, forces, deferred reactions,
//! integration) of 50–300 µs each. Between regions rayon's idle workers spin
//! briefly, then sleep, and waking a sleeping worker on this project's virtual
//! machines costs tens of microseconds per region. Measured on the 2-core machine
//! (20 equal chunks of 4 µs): rayon's `par_iter_mut` took 14.7 µs per region on two
//! threads against 22.4 µs on one (1.52×); this team took 11.4 µs against 22.0 µs
//! (1.94×). No crate we could use does "keep the pool's workers spinning between the
//! regions of one run, then let them go"; rayon supplies the threads.
//!
//! **How.** [`with_team`] spawns `T − 1` helpers into the current rayon pool (T its
//! thread count, capped by the most members the caller's jobs can use) and runs the
//! caller's closure as the *leader*. For each stage the
//! leader posts a job (a closure over chunk indices) and opens a new epoch; every
//! member claims indices by a compare-and-swap on each index's tag (the epoch in which
//! it was last claimed), its own contiguous share first and then from the ends of the
//! others' shares, checks that the epoch is still open, runs the job on the index it
//! won and counts it done. The leader returns from
//! [`Team::for_each_mut`] when all indices are done. Helpers wait between stages and
//! leave when the leader's closure returns. Waiting (a helper for the next stage, the
//! leader for the last chunks) spins for a bounded time and then yields its core at
//! every check ([`SPINS_BEFORE_YIELD`]), so on a machine where another process wants
//! a core the team gives it up instead of spinning through its time slices. The leader
//! never waits for a helper that has not joined, so two teams sharing one pool (tests
//! run in parallel, or a pool busy elsewhere) cannot deadlock: a leader alone does all
//! the work.
//!
//! **Rule: a job must not block in rayon** (`join`, a parallel iterator, a nested
//! team): while it waits, its worker may pick up this team's not-yet-started helper,
//! which then spins inside that worker's stack on top of the unfinished job, and the
//! leader waits for that job forever. The pipeline's jobs are plain loops. A [`Team`]
//! cannot be shared between threads (it is `!Sync`), so only the leader posts jobs.
//!
//! **Determinism.** Which member computes a chunk varies from run to run; what a chunk
//! computes and the order in which chunk results are combined do not, so results stay
//! bitwise identical on any thread count (`pipeline.rs`).
//!
//! **Safety.** This is the one module of dem-core with `unsafe` code:
//! (1) the job is a pointer to a closure on the leader's stack; a member dereferences
//! it only after winning an index of the job's epoch, and the leader does not return
//! (the closure stays alive) until every index has been run, so no member touches the
//! closure after the leader has left; (2) `for_each_mut` makes `&mut items[c]` from a
//! raw pointer, and each index of an epoch is won by exactly one member, so no two
//! mutable references to one item exist. A panic in a job is caught, the remaining
//! indices are claimed but not run, and the leader re-raises it after every member is
//! out of the job.

#![allow(unsafe_code)]

use std::any::Any;
use std::cell::Cell;
use std::marker::PhantomData;
use std::panic::{self, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicPtr, AtomicU64, AtomicUsize, Ordering};
use std::sync::Mutex;

/// The state word after the leader has finished: helpers leave.
const FINISHED: u64 = u64::MAX;
/// Set in the state word while the epoch's job may be claimed.
const OPEN: u64 = 1;
/// Most indices one epoch hands out; longer jobs run as several epochs.
const MAX_LEN: usize = 1024;

type Call = unsafe fn(*const (), usize);

struct Shared {
    /// (epoch << 1) | OPEN while a job may be claimed; [`FINISHED`] when the session
    /// is over.
    state: AtomicU64,
    /// The current job's closure, trampoline and number of indices.
    job_data: AtomicPtr<()>,
    job_call: AtomicPtr<()>,
    job_len: AtomicUsize,
    /// The epoch in which each index was last claimed.
    tags: Box<[AtomicU64]>,
    /// Indices of the current job run (or skipped after a panic).
    done: AtomicUsize,
    /// Members so far (the leader is member 0).
    joined: AtomicUsize,
    members: usize,
    panicked: AtomicBool,
    payload: Mutex<Option<Box<dyn Any + Send>>>,
}

impl Shared {
    fn new(members: usize) -> Self {
        Self {
            state: AtomicU64::new(0),
            job_data: AtomicPtr::new(std::ptr::null_mut()),
            job_call: AtomicPtr::new(std::ptr::null_mut()),
            job_len: AtomicUsize::new(0),
            tags: (0..MAX_LEN).map(|_| AtomicU64::new(0)).collect(),
            done: AtomicUsize::new(0),
            joined: AtomicUsize::new(1),
            members,
            panicked: AtomicBool::new(false),
            payload: Mutex::new(None),
        }
    }

    /// Works on the open epoch `s`: first the member's own share of the indices, in
    /// order, then, from their ends, the shares of the others.
    fn work_epoch(&self, member: usize, s: u64) {
        let epoch = s >> 1;
        let data = self.job_data.load(Ordering::Acquire) as *const ();
        let call = self.job_call.load(Ordering::Acquire);
        let len = self.job_len.load(Ordering::Acquire).min(MAX_LEN);
        let t = self.members;
        let share = |m: usize| (m * len / t)..((m + 1) * len / t);
        for k in 0..t {
            let m = (member + k) % t;
            let r = share(m);
            let own = k == 0;
            for q in 0..r.len() {
                let c = if own { r.start + q } else { r.end - 1 - q };
                if !self.claim(c, epoch) {
                    continue;
                }
                // The claim counts only if the epoch it was made in is still open:
                // then `data`, `call` and `len` (read after seeing it open, and
                // changed by the leader only after closing it) are this epoch's.
                if self.state.load(Ordering::Acquire) != s {
                    return;
                }
                self.run(call, data, c);
            }
        }
    }

    /// Claims index `c` in `epoch`; false if it was already claimed in it. A failed
    /// compare-and-swap is retried: the tag may have been moved by a member still
    /// in an older epoch, which is no claim in this one.
    fn claim(&self, c: usize, epoch: u64) -> bool {
        let tag = &self.tags[c];
        let mut seen = tag.load(Ordering::Acquire);
        loop {
            if seen >= epoch {
                return false;
            }
            match tag.compare_exchange(seen, epoch, Ordering::AcqRel, Ordering::Acquire) {
                Ok(_) => return true,
                Err(now) => seen = now,
            }
        }
    }

    fn run(&self, call: *mut (), data: *const (), idx: usize) {
        if !self.panicked.load(Ordering::Acquire) {
            // SAFETY: `call` is the `Call` and `data` the closure stored together by
            // `epoch` for this epoch; the closure lives until `done` reaches the
            // job's length.
            let call: Call = unsafe { std::mem::transmute::<*mut (), Call>(call) };
            let r = panic::catch_unwind(AssertUnwindSafe(|| unsafe { call(data, idx) }));
            if let Err(p) = r {
                self.panicked.store(true, Ordering::Release);
                let mut slot = self.payload.lock().unwrap_or_else(|e| e.into_inner());
                if slot.is_none() {
                    *slot = Some(p);
                } else {
                    drop(slot);
                    // A second payload is dropped here; its drop may panic too.
                    let _ = panic::catch_unwind(AssertUnwindSafe(move || drop(p)));
                }
            }
        }
        self.done.fetch_add(1, Ordering::AcqRel);
    }
}

/// A handle to the running team, given to the leader's closure.
pub(crate) struct Team<'a> {
    shared: Option<&'a Shared>,
    /// `!Sync`: only the leader posts jobs (two posting at once would race).
    _not_sync: PhantomData<Cell<()>>,
}

/// Runs `f` as the leader of a team of the current rayon pool's threads, at most
/// `max_members` of them: a job of fewer chunks than threads leaves the rest with
/// nothing to claim, and a helper spinning beside a one-chunk job only takes a core
/// from whatever else runs on the machine.
pub(crate) fn with_team<R: Send>(max_members: usize, f: impl FnOnce(&Team<'_>) -> R + Send) -> R {
    let threads = rayon::current_num_threads().min(max_members);
    if threads <= 1 {
        return f(&Team {
            shared: None,
            _not_sync: PhantomData,
        });
    }
    let shared = Shared::new(threads);
    rayon::scope(|s| {
        for _ in 1..threads {
            s.spawn(|_| helper(&shared));
        }
        // Helpers leave when the leader is done, whether it returns or panics.
        struct Finish<'a>(&'a Shared);
        impl Drop for Finish<'_> {
            fn drop(&mut self) {
                self.0.state.store(FINISHED, Ordering::Release);
            }
        }
        let _finish = Finish(&shared);
        f(&Team {
            shared: Some(&shared),
            _not_sync: PhantomData,
        })
    })
}

fn helper(shared: &Shared) {
    let member = shared.joined.fetch_add(1, Ordering::AcqRel);
    if member >= shared.members {
        return;
    }
    let mut last = 0;
    let mut idle = Idle::new();
    loop {
        let s = shared.state.load(Ordering::Acquire);
        if s == FINISHED {
            return;
        }
        if s != last && s & OPEN != 0 {
            shared.work_epoch(member, s);
            last = s;
            idle.reset();
            continue;
        }
        idle.wait();
    }
}

/// How many times a waiting member spins before it yields its core, per wait: enough
/// to cover the gap between two stages of a step on a quiet machine (the quiet
/// settle-20k figures did not change when it was introduced), far fewer than a
/// scheduler's time slice holds.
pub(crate) const SPINS_BEFORE_YIELD: u32 = 1 << 12;

/// A bounded spin: `wait` spins [`SPINS_BEFORE_YIELD`] times, then yields the core at
/// every call, so a member waiting on a core that another process wants gives it up
/// instead of burning the time slice that process (or a member descheduled with a
/// chunk in hand) needs.
struct Idle(u32);

impl Idle {
    fn new() -> Self {
        Idle(0)
    }

    fn reset(&mut self) {
        self.0 = 0;
    }

    fn wait(&mut self) {
        if self.0 < SPINS_BEFORE_YIELD {
            self.0 += 1;
            std::hint::spin_loop();
        } else {
            std::thread::yield_now();
        }
    }
}

/// A pointer that may cross threads; see the module's safety note.
struct SendPtr<T>(*mut T);
// SAFETY: the pointee is `T: Send` and each index is handed to one member only.
unsafe impl<T: Send> Sync for SendPtr<T> {}
unsafe impl<T: Send> Send for SendPtr<T> {}

impl Team<'_> {
    /// Calls `f(c, &mut items[c])` once for every `c`, spread over the team.
    pub fn for_each_mut<T: Send>(&self, items: &mut [T], f: impl Fn(usize, &mut T) + Sync) {
        let base = SendPtr(items.as_mut_ptr());
        let base = &base;
        self.for_each_index(items.len(), move |c| {
            // SAFETY: c < items.len(), and index c is run by exactly one member.
            let item = unsafe { &mut *base.0.add(c) };
            f(c, item)
        });
    }

    /// Calls `f(c)` once for every `c` in `0..len`, spread over the team. Member m
    /// of T first takes indices `m·len/T..(m+1)·len/T`, so a chunk of particles is
    /// worked on by the same core in every stage while the team is whole.
    pub fn for_each_index<F: Fn(usize) + Sync>(&self, len: usize, f: F) {
        let shared = match self.shared {
            Some(s) if len > 1 => s,
            _ => {
                (0..len).for_each(f);
                return;
            }
        };
        for base in (0..len).step_by(MAX_LEN) {
            let n = MAX_LEN.min(len - base);
            epoch(shared, n, |c| f(base + c));
        }
    }
}

/// Runs one epoch: `f(c)` for every `c` in `0..len`, `len <= MAX_LEN`.
fn epoch<F: Fn(usize) + Sync>(shared: &Shared, len: usize, f: F) {
    unsafe fn trampoline<F: Fn(usize)>(data: *const (), idx: usize) {
        // SAFETY: `data` is the `&F` stored by `for_each_index` below.
        let f = unsafe { &*(data as *const F) };
        f(idx)
    }
    let call: Call = trampoline::<F>;
    let epoch = (shared.state.load(Ordering::Acquire) >> 1) + 1;
    // Close the old epoch (a member still in it finds its claims void), post the
    // job, then open the new epoch.
    shared.state.store(epoch << 1, Ordering::Release);
    shared
        .job_data
        .store(&f as *const F as *const () as *mut (), Ordering::Release);
    shared.job_call.store(call as *mut (), Ordering::Release);
    shared.job_len.store(len, Ordering::Release);
    shared.done.store(0, Ordering::Release);
    // A panic of an earlier epoch was raised on the leader; if the leader caught it
    // and carries on, this epoch starts clean (no member is in a job now).
    shared.panicked.store(false, Ordering::Release);
    let open = (epoch << 1) | OPEN;
    shared.state.store(open, Ordering::Release);
    shared.work_epoch(0, open);
    let mut idle = Idle::new();
    while shared.done.load(Ordering::Acquire) < len {
        idle.wait();
    }
    if shared.panicked.load(Ordering::Acquire) {
        let p = shared
            .payload
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .take();
        panic::resume_unwind(p.unwrap_or_else(|| Box::new("a team job panicked")));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pool(n: usize) -> rayon::ThreadPool {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
    }

    #[test]
    fn every_item_is_visited_once_in_many_stages() {
        for threads in [1, 2, 3] {
            let mut items = vec![0u64; 37];
            pool(threads).install(|| {
                with_team(usize::MAX, |team| {
                    for stage in 0..2000u64 {
                        team.for_each_mut(&mut items, |c, x| *x += stage * c as u64 + 1);
                    }
                })
            });
            for (c, x) in items.iter().enumerate() {
                let want: u64 = (0..2000u64).map(|s| s * c as u64 + 1).sum();
                assert_eq!(*x, want, "item {c}, {threads} threads");
            }
        }
    }

    #[test]
    fn a_team_capped_at_one_member_runs_every_job_on_the_leader() {
        let (leader, ran_on) = pool(2).install(|| {
            with_team(1, |team| {
                let mut items = vec![None; 64];
                for _ in 0..50 {
                    team.for_each_mut(&mut items, |_, x| *x = Some(std::thread::current().id()));
                }
                (std::thread::current().id(), items)
            })
        });
        assert!(ran_on.iter().all(|&t| t == Some(leader)));
    }

    #[test]
    fn a_panicking_job_is_raised_on_the_leader_and_the_team_ends() {
        let r = std::panic::catch_unwind(|| {
            pool(2).install(|| {
                with_team(usize::MAX, |team| {
                    let mut items = vec![0u8; 64];
                    team.for_each_mut(&mut items, |c, _| assert!(c != 40, "job 40 fails"));
                })
            })
        });
        let msg = r.unwrap_err();
        let text = msg
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| msg.downcast_ref::<&str>().copied())
            .unwrap_or("");
        assert!(text.contains("job 40 fails"), "{text}");
    }

    #[test]
    fn a_caught_panic_does_not_poison_the_next_stages() {
        let visited = pool(2).install(|| {
            with_team(usize::MAX, |team| {
                let mut items = vec![0u8; 16];
                let r = std::panic::catch_unwind(AssertUnwindSafe(|| {
                    team.for_each_mut(&mut items, |c, _| assert!(c != 3, "job 3 fails"));
                }));
                assert!(r.is_err());
                team.for_each_mut(&mut items, |_, x| *x += 1);
                items
            })
        });
        assert!(visited.iter().all(|&x| x == 1), "{visited:?}");
    }

    #[test]
    fn two_teams_in_one_pool_do_not_wait_for_each_other() {
        let p = pool(2);
        let sums: Vec<u64> = p.install(|| {
            use rayon::prelude::*;
            (0..4u64)
                .into_par_iter()
                .map(|k| {
                    with_team(usize::MAX, |team| {
                        let mut items = vec![k; 100];
                        for _ in 0..200 {
                            team.for_each_mut(&mut items, |c, x| *x = (*x + c as u64) % 1000);
                        }
                        items.iter().sum::<u64>()
                    })
                })
                .collect()
        });
        let reference: Vec<u64> = (0..4u64)
            .map(|k| {
                let mut items = vec![k; 100];
                for _ in 0..200 {
                    for (c, x) in items.iter_mut().enumerate() {
                        *x = (*x + c as u64) % 1000;
                    }
                }
                items.iter().sum()
            })
            .collect();
        assert_eq!(sums, reference);
    }
}
