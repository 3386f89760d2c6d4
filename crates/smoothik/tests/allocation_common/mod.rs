//! Counting heap allocations in a test binary (`mod allocation_common;`):
//! the binary's global allocator, instrumented, and the counts of a closure.
//!
//! The counter is global to the process, so another thread (the test
//! harness's own, or another test of the same binary) can add to one
//! measurement: once, on a loaded machine, a WAM solve counted 5. The work
//! measured is deterministic, so work that allocates does so on every run and
//! the fewest of three runs still catches it; tests of one binary that
//! measure take turns ([`take_turn`]).
#![allow(dead_code)]

use std::alloc::System;
use std::sync::{Mutex, MutexGuard};

use stats_alloc::{Region, StatsAlloc, INSTRUMENTED_SYSTEM};

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

/// Allocations and reallocations during one run of `f`.
pub fn allocations_of(f: impl FnOnce()) -> usize {
    let region = Region::new(GLOBAL);
    f();
    let change = region.change();
    change.allocations + change.reallocations
}

/// The fewest allocations over three runs of `f`.
pub fn fewest_allocations_of(mut f: impl FnMut()) -> usize {
    (0..3).map(|_| allocations_of(&mut f)).min().unwrap()
}

/// Held while a test measures, so that the tests of one binary do not count
/// each other's set-up.
pub fn take_turn() -> MutexGuard<'static, ()> {
    static SERIAL: Mutex<()> = Mutex::new(());
    SERIAL.lock().unwrap_or_else(|e| e.into_inner())
}
