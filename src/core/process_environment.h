#pragma once
/// \file process_environment.h
/// The environment a timing-sensitive process of the testbed starts with, set by one re-exec because the
/// libraries read it only when they are loaded:
/// - **Huge pages for large arrays.** A deformation allocates and first touches its output arrays
///   (positions, normals, per-vertex statistics) on every call; with 4 KiB pages the dragon stand-in's
///   deformation alternated between about 30 and 39 ms (normals 1.3 and 5.8 ms) on the development VM, and
///   with glibc's malloc asked to madvise its mappings for huge pages (tunable glibc.malloc.hugetlb=1) it
///   took 30–33 ms after two warm-up repetitions (issue 8). glibc reads its tunables only at process start.
/// - **OpenBLAS without worker threads.** OpenBLAS (libopenblas0-pthread, the system BLAS under CHOLMOD)
///   starts its worker threads when it is loaded, and they spin (sched_yield) for about 2^28 cycles before
///   they sleep. On a 2-core machine that took the second core from the deformer's TBB worker for the
///   first tens of milliseconds of every run: the Table 1 box's first 3–4 deformations ran at one core's
///   speed (median of 5 repetitions 12.0 ms, against 6.4 ms with OPENBLAS_NUM_THREADS=1;
///   docs/method.md §6.16). The baselines call BLAS single-threaded anyway (sparse_cholesky.cpp), so
///   OPENBLAS_NUM_THREADS=1 changes no result; a value the user sets is kept.

namespace vfsd {

/// Re-executes this program (/proc/self/exe with the same argv) once when the environment lacks either
/// setting: glibc.malloc.hugetlb=1 added to GLIBC_TUNABLES (unless VFSD_HUGE_PAGES=0, the build is not
/// Linux glibc, or it runs under AddressSanitizer) and OPENBLAS_NUM_THREADS=1 (unless it is set). Call it
/// first in main(), before any output. Returns when nothing was missing or the exec failed (the program
/// then runs on with the environment as it was); THP "never" makes the huge-page part a no-op.
void start_with_process_environment(char** argv);

/// Whether this process runs with glibc.malloc.hugetlb set to a non-zero value in GLIBC_TUNABLES (for
/// reports: timings depend on it).
bool huge_page_malloc_requested();

}  // namespace vfsd
