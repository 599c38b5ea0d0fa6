#!/usr/bin/python3
"""Reads an auvgrav recording as a rosbag2 reader would, with Python's sqlite3 only (issue 14).

Usage: rosbag2_check.py BAG_FOLDER
Checks the rosbag2 storage schema 4 (schema, metadata, topics with type_description_hash,
message_definitions, messages), that every topic's type has its ros2msg definition in the bag, and decodes
every message's CDR payload from that stored definition alone (no auvgrav code, no .msg files from
elsewhere): each must be consumed exactly. Prints "ok: N messages decoded" or the failures; exit 1 on one.
"""
import glob
import os
import sqlite3
import struct
import sys

bag = sys.argv[1]
dbs = glob.glob(os.path.join(bag, "*.db3"))
fails = []


def check(cond, what):
    if not cond:
        fails.append(what)
        print("FAIL:", what)


check(len(dbs) == 1, f"one .db3 in {bag}: {dbs}")
con = sqlite3.connect(dbs[0])
tables = {r[0] for r in con.execute("SELECT name FROM sqlite_master WHERE type='table'")}
check(tables == {"schema", "metadata", "topics", "message_definitions", "messages"}, f"tables {sorted(tables)}")
ver = con.execute("SELECT schema_version, ros_distro FROM schema").fetchall()
check(len(ver) == 1 and ver[0][0] == 4, f"schema {ver}")
cols = [r[1] for r in con.execute("PRAGMA table_info(topics)")]
check(cols == ["id", "name", "type", "serialization_format", "offered_qos_profiles", "type_description_hash"],
      f"topics columns {cols}")
cols = [r[1] for r in con.execute("PRAGMA table_info(message_definitions)")]
check(cols == ["id", "topic_type", "encoding", "encoded_message_definition", "type_description_hash"],
      f"message_definitions columns {cols}")
meta = con.execute("SELECT metadata_version, metadata FROM metadata").fetchall()
check(len(meta) == 1 and meta[0][0] == 8, f"metadata rows {[(m[0], len(m[1])) for m in meta]}")
yaml_path = os.path.join(bag, "metadata.yaml")
if meta and os.path.exists(yaml_path):
    with open(yaml_path) as f:
        check(f.read() == meta[0][1], "the metadata table holds metadata.yaml")
    check("version: 8" in meta[0][1] and "type_description_hash" in meta[0][1], "metadata version 8")

defs = {t: (enc, text) for t, enc, text in
        con.execute("SELECT topic_type, encoding, encoded_message_definition FROM message_definitions")}

SIZES = {"bool": (1, "?"), "byte": (1, "B"), "char": (1, "b"), "uint8": (1, "B"), "int8": (1, "b"),
         "int16": (2, "h"), "uint16": (2, "H"), "int32": (4, "i"), "uint32": (4, "I"), "float32": (4, "f"),
         "int64": (8, "q"), "uint64": (8, "Q"), "float64": (8, "d")}


def parse(text):
    fields = []
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        typ, name = line.split()[:2]
        count = None
        if "[" in typ:
            typ, rest = typ.split("[", 1)
            count = int(rest.rstrip("]")) if rest.rstrip("]") else -1
        if typ.startswith("string"):
            typ = "string"
        fields.append((typ, name, count))
    return fields


def decode(fields, data):
    check_hdr = data[:4] == b"\x00\x01\x00\x00"
    body, pos, out = data[4:], 0, {}

    def align(n):
        nonlocal pos
        pos = (pos + n - 1) // n * n

    def one(typ):
        nonlocal pos
        if typ == "string":
            align(4)
            (n,) = struct.unpack_from("<I", body, pos)
            pos += 4
            s = body[pos:pos + n - 1].decode()
            pos += n
            return s
        size, code = SIZES[typ]
        align(size)
        (v,) = struct.unpack_from("<" + code, body, pos)
        pos += size
        return v

    for typ, name, count in fields:
        if count is None:
            out[name] = one(typ)
        else:
            if count == -1:
                align(4)
                (count,) = struct.unpack_from("<I", body, pos)
                pos += 4
            out[name] = [one(typ) for _ in range(count)]
    return check_hdr, pos == len(body), out


n = 0
for tid, name, typ, fmt in con.execute("SELECT id, name, type, serialization_format FROM topics"):
    check(fmt == "cdr", f"{name}: serialization {fmt}")
    check(typ in defs, f"{name}: no message definition for {typ}")
    if typ not in defs:
        continue
    enc, text = defs[typ]
    check(enc == "ros2msg", f"{typ}: encoding {enc}")
    fields = parse(text)
    check(fields and fields[0][1] == "t_ns", f"{typ}: first field {fields[:1]}")
    for (data,) in con.execute("SELECT data FROM messages WHERE topic_id = ?", (tid,)):
        hdr, whole, msg = decode(fields, data)
        n += 1
        if not (hdr and whole):
            check(False, f"{name}: a message of {len(data)} bytes is not one {typ} (header {hdr}, exact {whole})")
            break
        if not (1.0e18 < msg["t_ns"] < 4.1e18):
            check(False, f"{name}: t_ns {msg['t_ns']} is not a time of this century")
            break
check(n > 0, "no message decoded")
if fails:
    sys.exit(1)
print(f"ok: {n} messages decoded from the stored definitions")
