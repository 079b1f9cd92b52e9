"""A shortened soak (src/orac/bench/soak.py): eight minutes of a single through the gateway's per-frame path,
the recorder and the publisher to a real shore process. Nothing per SYNC may grow with the session, so the
last chunks must cost no more than 1.2x the first, in CPU per SYNC and in memory, and shore ends with
everything. The full two-hour single and one-hour eight are ``orac bench soak``.

The comparison uses the cheapest of five chunks at each end (each chunk 30 s of stream, about half a
second of CPU): CPU time is the process's own, but another process on the same core still slows it
through caches; the cheapest chunk is the one least disturbed, and a cost that grows with the session
raises every chunk, the cheapest included."""

from __future__ import annotations

import statistics

from orac.bench import soak as bench_soak


def test_cost_and_memory_stay_flat_over_a_session() -> None:
    r = bench_soak.run("single", samples=48_000, chunk=3000, log=False)
    assert r.records_complete == 48_000
    assert r.shore.get("missing") == 0 and r.shore.get("ended"), r.shore
    cost = [c.cpu_s / c.syncs for c in r.chunks]
    # the least of five chunks at each end: CPU time per SYNC is inflated by other work on the machine (a helper's
    # build doubled one chunk's figure), growth with the session is not; it shows in every late chunk
    first, last = min(cost[1:6]), min(cost[-5:])
    # memory: the median of the first and the last six chunks after two of start-up (caches filling);
    # the median, because a moment of backlog (Zenoh's queues, shore behind) is not growth
    rss = [c.rss_mb for c in r.chunks]
    shore = [c.shore_rss_mb for c in r.chunks]
    m0, m1 = statistics.median(rss[2:8]), statistics.median(rss[-6:])
    s0, s1 = statistics.median(shore[2:8]), statistics.median(shore[-6:])
    print(f"\nsoak: gateway {1e6 * first:.0f} -> {1e6 * last:.0f} us/SYNC (x{last / first:.2f}); RSS "
          f"{m0:.0f} -> {m1:.0f} MB; shore RSS {s0:.0f} -> {s1:.0f} MB")
    assert last <= 1.2 * first, f"the cost per SYNC grew from {1e6 * first:.0f} to {1e6 * last:.0f} us"
    assert m1 <= 1.2 * m0, "the gateway's memory grew with the session"
    # shore's RSS is printed, not judged here: it follows how far shore fell behind at its busiest moment
    # (Zenoh's queue, and CPython keeps freed memory), which depends on the machine's load more than on the
    # session; what shore keeps per stream is held flat by test_outing's NodeProgress test
