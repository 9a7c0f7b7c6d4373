#!/usr/bin/env python3
"""sizes.py [ROOT] [--top N] [--known FILE]: the largest source files (code lines) and
functions (lines) of the stages and src/, and a failure above the house limits: 800 code
lines per file, 150 lines per function (docs/develop.md, "Style").

--known FILE names offenders being split (one "path" or "path function" a line, # for
comments): they are listed as known and do not fail the check; any other offender does.
Delete a line when its split lands; an empty list makes every offender fail.

A code line is a line with something besides blanks and comments. A function is counted
from its opening line (the one with its name) to its closing brace at column 0, blank
and comment lines included. tests/ is not counted. Exit status 0 within the limits,
1 above them (each offender listed), 2 on a usage error."""
import os
import re
import sys

FILE_LIMIT = 800
FUNC_LIMIT = 150
DIRS = ("src", "acquisition", "ident", "balance", "plots")
EXTS = (".c", ".h", ".cpp")


def strip_comments(text):
    """text with comments and string/char literals blanked, newlines kept."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            j = min(j + 1, n)
            out.append(c + " " * (j - i - 2) + c if j - i >= 2 else text[i:j])
            i = j
        else:
            out.append(c)
            i += 1
    return "".join(out)


FUNC_START = re.compile(r"^[A-Za-z_][\w \*\(\),\[\]]*?\b(\w+)\s*\([^;]*$")


def functions(lines):
    """(name, first line, length) of each function definition: a line at column 0 that
    names it, then '{' at column 0 (possibly after more parameter lines), then '}' at
    column 0. One-line definitions ('... ) { ... }') count as one line."""
    res, i, n = [], 0, len(lines)
    while i < n:
        m = FUNC_START.match(lines[i])
        if m and not lines[i].startswith(("typedef", "struct", "enum", "union", "#")):
            j = i
            while j < n and j - i < 20 and not lines[j].startswith("{") and ";" not in lines[j]:
                if lines[j].rstrip().endswith("}") and "{" in lines[j]:
                    break
                j += 1
            if j < n and lines[j].startswith("{"):
                k = j + 1
                while k < n and not lines[k].startswith("}"):
                    k += 1
                res.append((m.group(1), i + 1, k - i + 1))
                i = k + 1
                continue
        i += 1
    return res


def main(argv):
    root, top, known = ".", 10, set()
    args = list(argv)
    while args:
        a = args.pop(0)
        if a == "--top" and args:
            top = int(args.pop(0))
        elif a == "--known" and args:
            with open(args.pop(0), encoding="utf-8") as f:
                known = {ln.split("#")[0].strip() for ln in f} - {""}
        elif a.startswith("-"):
            print(__doc__.strip(), file=sys.stderr)
            return 2
        else:
            root = a
    files, funcs = [], []
    for d in DIRS:
        for dirpath, _, names in os.walk(os.path.join(root, d)):
            for nm in sorted(names):
                if not nm.endswith(EXTS):
                    continue
                path = os.path.join(dirpath, nm)
                rel = os.path.relpath(path, root)
                with open(path, encoding="utf-8", errors="replace") as f:
                    text = f.read()
                code = strip_comments(text).split("\n")
                files.append((sum(1 for ln in code if ln.strip()), rel))
                for name, line, length in functions(code):
                    funcs.append((length, "%s:%d %s" % (rel, line, name), rel + " " + name))
    files.sort(key=lambda t: (-t[0], t[1]))
    funcs.sort(key=lambda t: (-t[0], t[1]))
    print("largest files (code lines; limit %d)" % FILE_LIMIT)
    for n, rel in files[:top]:
        print("  %5d  %s" % (n, rel))
    print("largest functions (lines; limit %d)" % FUNC_LIMIT)
    for n, where, _ in funcs[:top]:
        print("  %5d  %s" % (n, where))
    over = [("file", n, rel, rel) for n, rel in files if n > FILE_LIMIT]
    over += [("function", n, w, key) for n, w, key in funcs if n > FUNC_LIMIT]
    bad = 0
    for kind, n, what, key in over:
        tag = "known, being split" if key in known else "over the limit"
        bad += key not in known
        print("%s: %s %s (%d)" % (tag, kind, what, n))
    print("%d files, %d functions; %d over the limits, %d of them not known"
          % (len(files), len(funcs), len(over), bad))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
