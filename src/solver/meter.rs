//! Work meter: the ball-steps the engine does (balls × cycles), counted per account, so that a run
//! can record what each pipeline stage cost on this machine and predict what a study still needs.
//! An account is a small integer set for the current thread while a stage runs ([`charged`]);
//! rayon runs a stolen task on the stack of the thread that waits for it, so setting and restoring
//! around a stage attributes nested work correctly, and code that hands work to other threads
//! (rayon::join, par_iter over tests) passes its account on with [`charged`] explicitly.
//! Counting never touches a result.

use std::cell::Cell;
use std::sync::atomic::{AtomicU64, Ordering};

/// Number of accounts (account 0: work done outside any charged scope).
pub const ACCOUNTS: usize = 32;

static BALL_STEPS: [AtomicU64; ACCOUNTS] = [const { AtomicU64::new(0) }; ACCOUNTS];

thread_local! {
    static ACCOUNT: Cell<usize> = const { Cell::new(0) };
}

/// Count `ball_steps` to the current thread's account.
#[inline]
pub fn add(ball_steps: u64) {
    BALL_STEPS[ACCOUNT.get()].fetch_add(ball_steps, Ordering::Relaxed);
}

/// The current thread's account.
pub fn current() -> usize {
    ACCOUNT.get()
}

/// Run `f` with its engine work counted to `account` (< [`ACCOUNTS`]), then restore the previous
/// account (also when `f` panics).
pub fn charged<R>(account: usize, f: impl FnOnce() -> R) -> R {
    struct Restore(usize);
    impl Drop for Restore {
        fn drop(&mut self) {
            ACCOUNT.set(self.0);
        }
    }
    let _restore = Restore(ACCOUNT.replace(account.min(ACCOUNTS - 1)));
    f()
}

/// Ball-steps counted so far to each account.
pub fn totals() -> [u64; ACCOUNTS] {
    std::array::from_fn(|a| BALL_STEPS[a].load(Ordering::Relaxed))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn work_goes_to_the_account_in_force_and_the_previous_one_comes_back() {
        let before = totals();
        charged(7, || {
            add(5);
            charged(9, || add(3));
            add(2);
        });
        let after = totals();
        // Other tests may count to account 0 meanwhile; 7 and 9 are this test's alone.
        assert_eq!(after[7] - before[7], 7);
        assert_eq!(after[9] - before[9], 3);
        assert_eq!(current(), 0);
    }
}
