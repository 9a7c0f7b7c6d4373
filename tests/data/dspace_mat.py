#!/usr/bin/env python3
"""dspace_mat.py - write a rig log as a dSPACE ControlDesk recording in a compressed MAT v5
file (what MATLAB's default `save` writes), by hand with struct and zlib: a tool other
than ambkit and matio, to test ambkit's .mat reader against.

    dspace_mat.py IN.csv OUT.mat [--plain]

IN.csv is an ambkit CSV log (`# key: value` lines, a header `name[unit]`, rows). OUT.mat
holds one struct `rec` with rec.X.Name = 'Time', rec.X.Data (s), and per channel
rec.Y(k).Name a ControlDesk block path and rec.Y(k).Data; the unit goes where
ControlDesk puts it: in Y(k).Unit for lengths and voltages ("Model Root/Sensors/xA" with
Unit 'mm'), and in brackets at the end of the (quoted) name for speeds
('"Model Root/Sensors/speed[rad/s]"'). Metadata lines become a char variable `meta`.
Format: MathWorks, "MAT-File Format" (R2023b), level 5: a 128-byte header, then
miCOMPRESSED elements each holding one zlib-deflated miMATRIX.
--plain writes every channel as its own compressed vector and a `units` struct instead.
"""
import struct
import sys
import zlib

MI_INT8, MI_UINT16, MI_INT32, MI_UINT32, MI_DOUBLE, MI_MATRIX, MI_COMPRESSED = 1, 4, 5, 6, 9, 14, 15
MX_STRUCT, MX_CHAR, MX_DOUBLE = 2, 4, 6


def element(mtype, payload):
    """A data element: tag (type, bytes) and the payload padded to 8 bytes."""
    pad = (-len(payload)) % 8
    return struct.pack('<II', mtype, len(payload)) + payload + b'\0' * pad


def matrix(cls, dims, name, body):
    flags = element(MI_UINT32, struct.pack('<II', cls, 0))
    d = element(MI_INT32, struct.pack('<%di' % len(dims), *dims))
    n = element(MI_INT8, name.encode())
    return element(MI_MATRIX, flags + d + n + body)


def double_vec(name, xs):
    return matrix(MX_DOUBLE, [len(xs), 1], name,
                  element(MI_DOUBLE, struct.pack('<%dd' % len(xs), *xs)))


def char_row(name, s):
    u = s.encode('utf-16-le')
    return matrix(MX_CHAR, [1, len(s)], name, element(MI_UINT16, u))


def struct_arr(name, fields, rows):
    """A 1 x len(rows) struct array; rows[k][f] is a field's miMATRIX (name '')."""
    flen = 32
    names = b''.join(f.encode().ljust(flen, b'\0') for f in fields)
    # the field name length in the small data element format (type, bytes in one word),
    # as MATLAB writes it and matio requires
    body = struct.pack('<HHi', MI_INT32, 4, flen) + element(MI_INT8, names)
    for r in rows:
        for f in fields:
            body += r[f]
    return matrix(MX_STRUCT, [1, len(rows)], name, body)


def compressed(m):
    z = zlib.compress(m, 6)
    return struct.pack('<II', MI_COMPRESSED, len(z)) + z


def read_csv(path):
    meta, rows, header = [], [], None
    with open(path) as f:
        for line in f:
            line = line.rstrip('\r\n')
            if not line:
                continue
            if header is None and line.startswith('#'):
                if ':' in line:
                    meta.append(line[1:].strip())
                continue
            if header is None:
                header = line.split(',')
                continue
            rows.append([float(v) for v in line.split(',')])
    cols = list(zip(*rows))
    chans = []
    for h, c in zip(header, cols):
        name, unit = (h[:-1].split('[', 1) if h.endswith(']') else (h, ''))
        chans.append((name.strip(), unit.strip(), list(c)))
    return meta, chans


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__)
    meta, chans = read_csv(argv[1])
    fs = next((m.split(':', 1)[1].strip() for m in meta if m.startswith('fs_hz')), None)
    n = len(chans[0][2])
    tch = next((c for c in chans if c[1] == 's'), None)
    t = tch[2] if tch else [i / float(fs) for i in range(n)]
    sig = [c for c in chans if c is not tch]
    out = bytearray(b'MATLAB 5.0 MAT-file, written by tests/data/dspace_mat.py'.ljust(116))
    out += b'\0' * 8 + struct.pack('<H', 0x0100) + b'IM'
    if '--plain' in argv:
        units = {}
        for name, unit, xs in chans:
            out += compressed(double_vec(name, xs))
            units[name] = char_row('', unit)
        out += compressed(struct_arr('units', [c[0] for c in chans], [units]))
    else:
        empty = element(MI_MATRIX, b'')
        fields = ['Name', 'Type', 'Data', 'Unit', 'XIndex']
        x = {'Name': char_row('', 'Time'), 'Type': empty, 'Data': double_vec('', t),
             'Unit': char_row('', 's'), 'XIndex': empty}
        ys = []
        for name, unit, xs in sig:
            if unit in ('rad/s', 'rpm', 'Hz'):   # the unit in the name, with its '/'
                nm, un = '"Model Root/Sensors/%s[%s]"' % (name, unit), ''
            else:
                nm, un = 'Model Root/Sensors/%s' % name, unit
            ys.append({'Name': char_row('', nm), 'Type': char_row('', 'Continuous'),
                       'Data': double_vec('', xs), 'Unit': char_row('', un),
                       'XIndex': double_vec('', [1.0])})
        top = {'X': struct_arr('', fields, [x]), 'Y': struct_arr('', fields, ys),
               'Description': char_row('', 'run-up, ControlDesk layout')}
        out += compressed(struct_arr('rec', ['X', 'Y', 'Description'], [top]))
    out += compressed(char_row('meta', '\n'.join(m for m in meta if not m.startswith('fs_hz'))))
    with open(argv[2], 'wb') as f:
        f.write(out)


if __name__ == '__main__':
    main(sys.argv)
