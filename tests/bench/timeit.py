#!/usr/bin/env python3
"""timeit.py [-n RUNS] [--cold FILE]... [--no-rss] CMD [ARG...]: time a command precisely.

Runs CMD RUNS times (default 3), its standard output to /dev/null and its standard error
kept (shown, and exit status 1, if it fails), and prints one line

    wall_s cpu_s maxrss_kb

the median wall time (time.perf_counter around posix_spawn and os.wait4: no shell, no
`date`, no /usr/bin/time in the timed path), the median CPU time (user + system, from
the rusage os.wait4 returns) and the peak resident memory. --cold FILE evicts FILE from
the page cache (posix_fadvise DONTNEED) before each run; give it once per file.

The peak RSS is not taken from the timed runs: a child spawned by this Python process
inherits Python's resident size as its own ru_maxrss (the kernel records the memory the
process had when it called exec: 13 MB for /bin/true here), so it comes from one more
run under /usr/bin/time, whose own size is about 1 MB (--no-rss: leave it out, print 0).
Used by tests/bench/bench_readers.sh for every row."""
import os
import statistics
import subprocess
import sys
import tempfile
import time


def evict(paths):
    for p in paths:
        fd = os.open(p, os.O_RDONLY)
        try:
            os.posix_fadvise(fd, 0, 0, os.POSIX_FADV_DONTNEED)
        finally:
            os.close(fd)


def run_once(argv, err_path):
    """(wall s, cpu s) of one run; exits with its standard error if it fails."""
    actions = [(os.POSIX_SPAWN_OPEN, 1, os.devnull, os.O_WRONLY, 0),
               (os.POSIX_SPAWN_OPEN, 2, err_path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)]
    t0 = time.perf_counter()
    pid = os.posix_spawnp(argv[0], argv, os.environ, file_actions=actions)
    _, status, ru = os.wait4(pid, 0)
    wall = time.perf_counter() - t0
    code = os.waitstatus_to_exitcode(status)
    if code != 0:
        with open(err_path, errors="replace") as f:
            sys.stderr.write("failed (exit status %d): %s\n%s" % (code, " ".join(argv), f.read()))
        sys.exit(1)
    return wall, ru.ru_utime + ru.ru_stime


def peak_rss_kb(argv, out_path):
    """peak RSS in KiB of one run under /usr/bin/time (GNU time's %M)."""
    r = subprocess.run(["/usr/bin/time", "-f", "%M", "-o", out_path] + argv,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    if r.returncode != 0:
        sys.exit("failed under /usr/bin/time: %s" % " ".join(argv))
    with open(out_path) as f:
        return int(f.read().split()[-1])


def main(args):
    runs, cold, rss = 3, [], True
    while args and args[0].startswith("-"):
        if args[0] == "-n" and len(args) > 1:
            runs, args = int(args[1]), args[2:]
        elif args[0] == "--cold" and len(args) > 1:
            cold.append(args[1])
            args = args[2:]
        elif args[0] == "--no-rss":
            rss, args = False, args[1:]
        elif args[0] == "--":
            args = args[1:]
            break
        else:
            print(__doc__.strip(), file=sys.stderr)
            return 2
    if not args or runs < 1:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory() as tmp:
        err = os.path.join(tmp, "err")
        res = []
        for _ in range(runs):
            evict(cold)
            res.append(run_once(args, err))
        kb = 0
        if rss:
            evict(cold)
            kb = peak_rss_kb(args, os.path.join(tmp, "rss"))
    print("%.4f %.3f %d" % (statistics.median(r[0] for r in res),
                            statistics.median(r[1] for r in res), kb))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
