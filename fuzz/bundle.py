#!/usr/bin/env python3
"""Packs files into one fuzz input in the bundle layout of fuzz/fuzz_input.h (how the committed
seeds of multi-file readers and of the value codecs were made from the project's writers).

    fuzz/bundle.py [--lines N] DIR              the files under DIR, named relative to it
    fuzz/bundle.py [--lines N] --value PAYLOAD  a value as `pipe run` wrote it (payload and its
                                                .meta.json sidecar), for fuzz_value_codecs

--lines keeps the first N rows of each .npy and the first N lines of each text file but JSON
(whose tail a cut would lose), so a seed stays a few KB.
"""
import argparse
import ast
import json
import os
import struct
import sys


def npy_rows(data, rows):
    """The first `rows` rows of a version 1.0 .npy, its shape changed to match."""
    (header_len,) = struct.unpack("<H", data[8:10])
    header = ast.literal_eval(data[10:10 + header_len].decode("latin1"))
    shape = tuple(header["shape"])
    if not shape or shape[0] <= rows:
        return data
    row_bytes = int(header["descr"][2:]) * (1 if len(shape) == 1 else shape[1])
    header["shape"] = (rows,) + shape[1:]
    text = repr(header)
    text += " " * ((64 - (10 + len(text) + 1) % 64) % 64) + "\n"
    body = data[10 + header_len:10 + header_len + rows * row_bytes]
    return data[:8] + struct.pack("<H", len(text)) + text.encode("latin1") + body


def content(path, lines):
    with open(path, "rb") as f:
        data = f.read()
    if lines and data.startswith(b"\x93NUMPY\x01"):
        data = npy_rows(data, lines)
    elif lines and b"\0" not in data and not path.endswith(".json"):
        data = b"".join(data.splitlines(keepends=True)[:lines])
    return data


def files_under(root, prefix):
    if os.path.isfile(root):
        return [(prefix, root)]
    out = []
    for dirpath, _, names in sorted(os.walk(root)):
        for name in sorted(names):
            path = os.path.join(dirpath, name)
            relative = os.path.relpath(path, root)
            out.append((os.path.join(prefix, relative) if prefix else relative, path))
    return out


parser = argparse.ArgumentParser()
parser.add_argument("--lines", type=int, default=0)
parser.add_argument("--value", action="store_true")
parser.add_argument("path")
args = parser.parse_args()
out = sys.stdout.buffer
if args.value:
    payload = args.path.rstrip("/")
    sidecar = payload + ".meta.json"
    with open(sidecar) as f:
        out.write(json.load(f)["type"].encode() + b"\n")
    name = "value" + os.path.splitext(payload)[1] if os.path.isfile(payload) else "value"
    files = files_under(payload, name) + [(name + ".meta.json", sidecar)]
else:
    files = files_under(args.path, "")
for i, (name, path) in enumerate(files):
    if i:
        out.write(b"\n")
    out.write(b"=== " + name.encode() + b"\n" + content(path, args.lines))
