#!/usr/bin/env python3
"""np_bench.py - the numpy baselines of tests/bench/bench_readers.sh.

  np_bench.py csv LOG.csv MAX_ROWS   np.loadtxt of the first MAX_ROWS data rows (loadtxt
                                     is slow: a subset, extrapolated), then per-column
                                     min/max as `ambkit info` does
  np_bench.py amb LOG.amb            np.fromfile of the whole .amb, then each block's
                                     float32 frames as an array (np.frombuffer, reshape)
                                     and per-channel min/max; no CRC check (ambkit does one)

Prints "<bytes> <seconds> <cpu seconds>": the bytes of the file that were parsed, the
time the parsing took (perf_counter) and the CPU time it took (process_time: on a shared,
loaded machine the fairer figure), numpy's import not counted.
"""
import struct
import sys
import time

import numpy as np


def csv(path, max_rows):
    skip = 0
    with open(path, 'rb') as f:
        for line in f:
            skip += 1
            if not line.startswith(b'#'):
                break          # the header row
        nbytes = 0
        for i, line in enumerate(f):
            if i >= max_rows:
                break
            nbytes += len(line)
    t, c = time.perf_counter(), time.process_time()
    a = np.loadtxt(path, delimiter=',', skiprows=skip, max_rows=max_rows)
    lo, hi = a.min(axis=0), a.max(axis=0)
    dt, dc = time.perf_counter() - t, time.process_time() - c
    assert a.shape[0] == max_rows and np.all(lo <= hi)
    return nbytes, dt, dc


def amb(path):
    t, c = time.perf_counter(), time.process_time()
    b = np.fromfile(path, dtype=np.uint8)
    (hlen, nchan, tch) = struct.unpack_from('<IIi', b, 12)
    ns = nchan - (1 if tch >= 0 else 0)
    off, lo, hi = hlen, None, None
    while b[off:off + 4].tobytes() == b'ABLK':
        n = struct.unpack_from('<I', b, off + 16)[0]
        fr = np.frombuffer(b, dtype='<f4', count=n * ns, offset=off + 32).reshape(n, ns)
        l, h = fr.min(axis=0), fr.max(axis=0)
        lo = l if lo is None else np.minimum(lo, l)
        hi = h if hi is None else np.maximum(hi, h)
        off += 32 + 4 * n * ns + 4
    dt, dc = time.perf_counter() - t, time.process_time() - c
    assert b[off:off + 4].tobytes() == b'AEND'
    return b.size, dt, dc


if __name__ == '__main__':
    if sys.argv[1] == 'csv':
        n, dt, dc = csv(sys.argv[2], int(sys.argv[3]))
    else:
        n, dt, dc = amb(sys.argv[2])
    print(n, dt, dc)
