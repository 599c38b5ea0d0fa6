#!/usr/bin/python3
"""Reads an auvgrav recording as a rosbag2 reader would, with Python's sqlite3 only (issue 14).

Usage: rosbag2_check.py BAG_FOLDER
Checks the rosbag2 storage schema 4 (schema, metadata, topics with type_description_hash,
message_definitions, messages), that every topic's type has its ros2msg definition in the bag, and decodes
every message's CDR payload from that stored definition alone (no auvgrav code, no .msg files from
elsewhere): each must be consumed exactly. The RIHS01 type hash stored with each topic, each definition and
in metadata.yaml must equal the one computed here from the stored definition, the way ROS 2's
rosidl_generator_type_description computes it (json.dumps with ", " / ": " separators, SHA-256; REP 2011).
Prints "ok: N messages decoded" or the failures; exit 1 on one.
"""
import glob
import hashlib
import json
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


FIELD_TYPE_IDS = {"int8": 2, "uint8": 3, "char": 3, "int16": 4, "uint16": 5, "int32": 6, "uint32": 7,
                  "int64": 8, "uint64": 9, "float32": 10, "float64": 11, "bool": 15, "byte": 16,
                  "string": 17, "wstring": 18}


def rihs01(type_name, text):
    """REP 2011 hash of a definition with primitive fields only (ours): no nested types."""
    fields = []
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        typ, rest = line.split(None, 1)
        name = rest.split("=", 1)[0].split()[0]
        if rest[len(name):].lstrip().startswith("="):
            continue  # a constant: not part of the type description
        capacity, string_capacity, suffix = 0, 0, 0
        if "[" in typ:
            typ, rest = typ.split("[", 1)
            rest = rest.rstrip("]")
            if rest == "":
                suffix = 144
            elif rest.startswith("<="):
                suffix, capacity = 96, int(rest[2:])
            else:
                suffix, capacity = 48, int(rest)
        if "<=" in typ:
            typ, bound = typ.split("<=")
            string_capacity = int(bound)
            base = {"string": 21, "wstring": 22}[typ]
        else:
            base = FIELD_TYPE_IDS[typ]
        fields.append({"name": name, "type": {"type_id": base + suffix, "capacity": capacity,
                                              "string_capacity": string_capacity, "nested_type_name": ""}})
    desc = {"type_description": {"type_name": type_name, "fields": fields}, "referenced_type_descriptions": []}
    text = json.dumps(desc, skipkeys=False, ensure_ascii=True, check_circular=True, allow_nan=False,
                      indent=None, separators=(", ", ": "), sort_keys=False)
    return "RIHS01_" + hashlib.sha256(text.encode("utf-8")).hexdigest()


hashes = {t: rihs01(t, text) for t, (enc, text) in defs.items()}
for t, h in con.execute("SELECT topic_type, type_description_hash FROM message_definitions"):
    check(h == hashes[t], f"message_definitions: {t} hash {h!r}, computed {hashes[t]}")
for name, t, h in con.execute("SELECT name, type, type_description_hash FROM topics"):
    check(h == hashes.get(t), f"topics: {name} hash {h!r}, computed {hashes.get(t)}")
    if meta:
        check(f"        type: {t}\n" in meta[0][1] and f"type_description_hash: {hashes.get(t)}\n" in meta[0][1],
              f"metadata.yaml: {name} without its hash {hashes.get(t)}")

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
print("type hashes:", ", ".join(f"{t} {h}" for t, h in sorted(hashes.items())))
