#!/usr/bin/env python3
"""bench_startup.py [--runs N] BIN [BIN ...]: ambkit's start-up, per binary (e.g. a build
of the revision before the modules, then this tree's build/src/ambkit).

For each binary and command - `/bin/true` (the floor), `--version`, `info` on the
2000 rpm balance log (.amb, 1 s), `rig` on the thesis rig, `plot modes` (loads the
numerics and canvas modules), `info` on a .mat copy of a run-up (loads the mat module)
and `identify` on the three shipped run-ups (loads the numerics module; the model's
work, not the start, is most of its time) - it runs the command N times (default 21),
alternating the binaries, and prints the median wall time, the median CPU time (user +
system: on a loaded machine steadier than the wall), the peak RSS and how many shared
objects the process loaded (the dynamic loader's count, LD_DEBUG=libs). Run from the
repository root. docs/performance.md, "Start-up", has the figures."""
import os
import statistics
import subprocess
import sys
import tempfile
import time


NULL = [(os.POSIX_SPAWN_OPEN, 1, os.devnull, os.O_WRONLY, 0),
        (os.POSIX_SPAWN_OPEN, 2, os.devnull, os.O_WRONLY, 0)]


def run_once(argv):
    """wall s, CPU s of one run (posix_spawn: vfork + exec, no copy of this process)."""
    t0 = time.perf_counter()
    pid = os.posix_spawn(argv[0], argv, os.environ, file_actions=NULL)
    _, status, ru = os.wait4(pid, 0)
    wall = time.perf_counter() - t0
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit("%s exited %d" % (" ".join(argv), os.waitstatus_to_exitcode(status)))
    return wall, ru.ru_utime + ru.ru_stime


def peak_rss_mb(argv):
    """the peak RSS in MB (GNU time's %M, KiB)."""
    r = subprocess.run(["/usr/bin/time", "-f", "%M"] + argv, stdout=subprocess.DEVNULL,
                       stderr=subprocess.PIPE, text=True, check=True)
    return int(r.stderr.strip().splitlines()[-1]) / 1024


def objects_loaded(argv):
    env = dict(os.environ, LD_DEBUG="libs")
    r = subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env, text=True)
    return sum(1 for line in r.stderr.splitlines() if "calling init:" in line)


def main(args):
    runs = 21
    if len(args) >= 2 and args[0] == "--runs":
        runs, args = int(args[1]), args[2:]
    if not args or any(a.startswith("-") for a in args):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    tmp = tempfile.mkdtemp()
    mat = os.path.join(tmp, "run.mat")
    subprocess.run([args[-1], "convert", "samples/runup-kp15900.amb", "-o", mat], check=True,
                   stdout=subprocess.DEVNULL)
    png = os.path.join(tmp, "modes.png")
    cmds = [("--version", ["--version"]),
            ("info .amb (1 s)", ["info", "samples/balance-ref-2000rpm.amb"]),
            ("rig", ["rig", "samples/bath-rig.yaml"]),
            ("plot modes", ["plot", "modes", "samples/bath-rig.yaml", "-o", png, "-f"]),
            ("info .mat", ["info", mat]),
            ("identify (3 run-ups)", ["identify", "samples/bath-rig.yaml", "samples/runup-kp12400.amb",
                                      "samples/runup-kp15900.amb", "samples/runup-kp18400.amb"])]
    print("%-22s %-34s %9s %9s %8s %7s" % ("command", "binary", "wall ms", "cpu ms", "RSS MB", "objects"))
    floor = [run_once(["/bin/true"]) for _ in range(runs)]
    print("%-22s %-34s %9.1f %9.1f %8.1f %7s" % ("/bin/true", "", 1e3 * statistics.median(f[0] for f in floor),
          1e3 * statistics.median(f[1] for f in floor), peak_rss_mb(["/bin/true"]), "-"))
    for name, cmd in cmds:
        res = {b: [] for b in args}
        for _ in range(runs):
            for b in args:
                res[b].append(run_once([b] + cmd))
        for b in args:
            r = res[b]
            print("%-22s %-34s %9.1f %9.1f %8.1f %7d" % (name, b[-34:], 1e3 * statistics.median(x[0] for x in r),
                  1e3 * statistics.median(x[1] for x in r), peak_rss_mb([b] + cmd),
                  objects_loaded([b] + cmd)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
