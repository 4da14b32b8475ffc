//! OpenBLAS, which Clarabel's semidefinite cones use, on one thread. Its default is a thread
//! per core, which for the tube's 2 × 2 LMIs buys nothing and costs twice: its threads spin
//! (sched_yield) beside the simulation long after the design is done, and its parallel
//! reductions round differently on machines with different core counts, so the same scenario
//! gave results differing in their last bits from one machine to another. One thread makes every
//! design, hence every run, the same for any core count. The last bits still follow the kernel
//! OpenBLAS picks for the CPU (`OPENBLAS_CORETYPE` chooses one; the paper's margin under each is
//! in docs/benchmarks.md): a run and its rerun on one machine are bit-identical, two machines
//! agree to about 1e-11.

/// Sets OpenBLAS to one thread, once per process, before the first BLAS call of the library.
pub(crate) fn single_threaded() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        extern "C" {
            // OpenBLAS's documented thread-count setter (cblas.h)
            fn openblas_set_num_threads(num_threads: std::os::raw::c_int);
        }
        // SAFETY: a plain setter of the linked OpenBLAS (openblas-src, feature `system`),
        // taking an int by value and touching only OpenBLAS's own state; called before this
        // library makes any BLAS call
        unsafe { openblas_set_num_threads(1) }
    });
}
