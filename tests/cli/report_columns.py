#!/usr/bin/env python3
"""report_columns.py PAGE.html: every table of an ambkit report page prints each column's
numbers in one format: no exponent (1.17e+06), and the same number of decimals in every
numeric cell of a column (a cell may hold an interval "[a, b]" or a range "a to b": each
number in it counts). Exit 1 with the offending table and column. For tests/cli/report.sh;
not a test itself."""
import re
import sys

NUM = re.compile(r'[-+\u2212]?\d+(?:\.(\d+))?(?:e[-+]?\d+)?', re.I)
page = open(sys.argv[1], encoding='utf-8').read()
bad = []
for tid, body in re.findall(r'<table id="(\w+)">(.*?)</table>', page, re.S):
    if tid == 'inputs':          # sizes and checksums, not measurements
        continue
    rows = [re.findall(r'<t[dh][^>]*>(.*?)</t[dh]>', r, re.S)
            for r in re.findall(r'<tr>(.*?)</tr>', body, re.S)]
    head, rows = rows[0], rows[1:]
    for c, name in enumerate(head):
        decs = set()
        for r in rows:
            cell = re.sub(r'<[^>]+>', '', r[c]).strip() if c < len(r) else ''
            if re.search(r'\de[-+]?\d', cell):
                bad.append(f'{tid}: column "{name}": exponent in "{cell}"')
            if not re.fullmatch(r'[\[\]\d.,\s+\-\u2212to]+', cell) or not re.search(r'\d', cell):
                continue          # words, names, files
            for m in NUM.finditer(cell):
                decs.add(len(m.group(1) or ''))
        if len(decs) > 1:
            bad.append(f'{tid}: column "{name}": {sorted(decs)} decimals')
print('\n'.join(bad) if bad else 'one format per column')
sys.exit(1 if bad else 0)
