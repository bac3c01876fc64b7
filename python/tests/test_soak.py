"""Soak: thousands of deform calls from two Python threads (the GIL is released in deform), resident
memory flat."""
import threading

import vfsd
from conftest import cylinder_problem

CALLS_PER_THREAD = 1500


def rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4096


def test_two_threads_thousands_of_deforms_keep_rss_flat():
    problem = cylinder_problem(segments=16, rings=40)
    n = problem.V.shape[0]
    errors = []

    def work(deformer, calls):
        try:
            for i in range(calls):
                r = deformer.deform(0.25 + 0.5 * (i % 3) / 2)
                assert r.positions.shape == (n, 3)
        except Exception as e:  # reported in the main thread
            errors.append(e)

    deformers = []
    for _ in range(2):
        d = vfsd.Deformer("vfsd", threads=1)
        d.prepare(problem)
        deformers.append(d)

    def run(calls):
        threads = [threading.Thread(target=work, args=(d, calls)) for d in deformers]
        for t in threads:
            t.start()
        for t in threads:
            t.join()

    run(200)  # warm-up: allocator pools, TBB, lazily built tables
    before = rss_bytes()
    run(CALLS_PER_THREAD)
    after = rss_bytes()
    assert not errors, errors
    # A leak of one result per call would be 2 × CALLS_PER_THREAD × n × 48 bytes (positions + normals).
    leak_per_call = n * 48
    assert after - before < 0.25 * 2 * CALLS_PER_THREAD * leak_per_call + 4 * 2**20, (before, after)
