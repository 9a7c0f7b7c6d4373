#!/usr/bin/env python3
"""layers.py [ROOT]: check the layering by the #include "..." lines (docs/develop.md,
"Layering"). From the top:

    src/                              the program (may include every stage)
    ident/                            the model and identification
    acquisition/  balance/  plots/    the signal, balancing and picture stages
    acquisition/base/                 status codes, diagnostics, checked allocation

A file may include headers of its own folder and of folders in lower layers; never of
its own layer's other folders, nor of a higher one (so no stage includes src/).
A stage's internal headers (STAGE/internal/*.h, on the PRIVATE include path of its
target) are for the stage's own files: no file of another folder includes them, and no
public header of the stage includes one (a user of the public header would need it).
The unit tests and fuzz targets (tests/) test stages from the inside and are not read.
A quoted include must name a header of the tree. Exit 0 if so, 1 with every breach
listed, 2 on a usage error."""
import os
import re
import sys

LAYER = {"acquisition/base": 0, "acquisition": 1, "balance": 1, "plots": 1, "ident": 2,
         "src": 3}
# internal headers: folder -> the stage they belong to
INTERNAL = {"acquisition/internal": "acquisition", "ident/internal": "ident",
            "balance/internal": "balance", "plots/internal": "plots"}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def folder_of(rel):
    d = os.path.dirname(rel)
    d = INTERNAL.get(d, d)
    return d if d in LAYER else None


# headers CMake generates into the build tree, with the folder whose .in file makes them
GENERATED = {"ambkit_version.h": "src", "acq_num_pow5.h": "acquisition"}


def main(argv):
    if len(argv) > 1:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    root = argv[0] if argv else "."
    header, files = {}, []
    internal = set()
    for d in list(LAYER) + list(INTERNAL):
        if not os.path.isdir(os.path.join(root, d)):
            continue
        for nm in sorted(os.listdir(os.path.join(root, d))):
            rel = d + "/" + nm
            if nm.endswith(".h"):
                if nm in header:
                    print("breach: %s and %s share a name" % (header[nm], rel))
                header[nm] = INTERNAL.get(d, d)
                if d in INTERNAL:
                    internal.add(nm)
            if nm.endswith((".c", ".h", ".cpp")):
                files.append(rel)
    bad, n = 0, 0
    for rel in files:
        here = folder_of(rel)
        with open(os.path.join(root, rel), encoding="utf-8", errors="replace") as f:
            for lineno, line in enumerate(f, 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                n += 1
                inc = os.path.basename(m.group(1))
                there = header.get(inc)
                if there is None and inc in GENERATED:
                    continue
                if there is None:
                    print("breach: %s:%d includes \"%s\", not a header of the tree"
                          % (rel, lineno, m.group(1)))
                    bad += 1
                elif inc in internal and there != here:
                    print("breach: %s:%d includes %s's internal header %s"
                          % (rel, lineno, there, inc))
                    bad += 1
                elif (inc in internal and rel.endswith(".h") and
                      os.path.dirname(rel) not in INTERNAL):
                    print("breach: %s:%d, a public header, includes the internal %s"
                          % (rel, lineno, inc))
                    bad += 1
                elif there != here and LAYER[there] >= LAYER[here]:
                    print("breach: %s:%d (%s, layer %d) includes %s/%s (layer %d)"
                          % (rel, lineno, here, LAYER[here], there, inc, LAYER[there]))
                    bad += 1
    print("%d files, %d includes checked; %d breaches" % (len(files), n, bad))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
