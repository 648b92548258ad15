#!/usr/bin/env python3
"""Structure figures of a Rust tree: lines and `pub` items per crate, the
longest functions, lines over 100 columns.

    python scripts/code_stats.py [ROOT] [--top N]

A crate is a folder holding Cargo.toml with a [package]; its lines are those
of the .rs files below it that belong to no deeper crate (src/, tests/,
examples/, benches/). `pub` items: lines declaring `pub fn|struct|enum|trait|
const|static|type|mod|use` (not `pub(crate)`/`pub(super)`). Function length:
from the `fn` line to its closing brace, found by brace matching that skips
strings, chars and comments.
"""
import argparse
import os
import re

PUB = re.compile(r"^\s*pub\s+(unsafe\s+|async\s+|const\s+|extern\s+\"C\"\s+)*(fn|struct|enum|trait|const|static|type|mod|use|union)\b")
PUB_CRATE = re.compile(r"^\s*pub\((crate|super|in [^)]*)\)")
FN = re.compile(r"^\s*(pub(\([^)]*\))?\s+)?(const\s+)?(async\s+)?(unsafe\s+)?(extern\s+\"C\"\s+)?fn\s+(\w+)")


def crates(root):
    out = []
    for d, dirs, files in os.walk(root):
        dirs[:] = [x for x in dirs if x not in ("target", ".git", ".venv", "node_modules")]
        if "Cargo.toml" in files:
            text = open(os.path.join(d, "Cargo.toml"), encoding="utf-8").read()
            if "[package]" in text:
                name = re.search(r'^name\s*=\s*"([^"]+)"', text, re.M)
                out.append((os.path.normpath(d), name.group(1) if name else d))
    return sorted(out, key=lambda c: -len(c[0]))


def strip_code(line, state):
    """The line without strings, chars and comments; `state` carries block comments."""
    out = []
    i = 0
    while i < len(line):
        if state["block"]:
            j = line.find("*/", i)
            if j < 0:
                return "".join(out)
            state["block"] = False
            i = j + 2
            continue
        c = line[i]
        if line.startswith("//", i):
            break
        if line.startswith("/*", i):
            state["block"] = True
            i += 2
            continue
        if c == '"':
            i += 1
            while i < len(line) and line[i] != '"':
                i += 2 if line[i] == "\\" else 1
            i += 1
            continue
        if c == "'" and re.match(r"'(\\.|[^\\'])'", line[i:i + 4]):
            i += len(re.match(r"'(\\.|[^\\'])'", line[i:i + 4]).group(0))
            continue
        out.append(c)
        i += 1
    return "".join(out)


def functions(path):
    lines = open(path, encoding="utf-8").read().split("\n")
    state = {"block": False}
    code = [strip_code(l, state) for l in lines]
    result = []
    for k, l in enumerate(code):
        m = FN.match(l)
        if not m:
            continue
        depth = 0
        opened = False
        for e in range(k, len(code)):
            for ch in code[e]:
                if ch == "{":
                    depth += 1
                    opened = True
                elif ch == "}":
                    depth -= 1
                elif ch == ";" and not opened and depth == 0:
                    break
            else:
                if opened and depth == 0:
                    result.append((e - k + 1, m.group(7), path, k + 1))
                    break
                continue
            break
    return result


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("root", nargs="?", default=".")
    ap.add_argument("--top", type=int, default=10)
    args = ap.parse_args()
    cs = crates(args.root)
    stats = {}
    fns = []
    wide = 0
    for d, files_ in [(d, f) for d, _, f in os.walk(args.root)]:
        parts = d.split(os.sep)
        if any(p in ("target", ".git", ".venv") for p in parts):
            continue
        for f in files_:
            if not f.endswith(".rs"):
                continue
            p = os.path.normpath(os.path.join(d, f))
            owner = next((c for c in cs if p.startswith(c[0] + os.sep) or c[0] == "."), None)
            name = owner[1] if owner else "(none)"
            text = open(p, encoding="utf-8").read().split("\n")
            s = stats.setdefault(name, [0, 0, 0])
            s[0] += len(text)
            s[1] += sum(1 for l in text if PUB.match(l) and not PUB_CRATE.match(l))
            s[2] += sum(1 for l in text if PUB_CRATE.match(l))
            wide += sum(1 for l in text if len(l) > 100)
            fns.extend(functions(p))
    print("| crate | lines | pub items | pub(crate)/pub(super) items |")
    print("|---|---|---|---|")
    for name, (n, p, pc) in sorted(stats.items(), key=lambda kv: -kv[1][0]):
        print(f"| {name} | {n} | {p} | {pc} |")
    tot = [sum(v[i] for v in stats.values()) for i in range(3)]
    print(f"| all | {tot[0]} | {tot[1]} | {tot[2]} |")
    print(f"\nlines over 100 columns: {wide}")
    print(f"\nlongest functions (lines):")
    for n, name, p, line in sorted(fns, reverse=True)[: args.top]:
        print(f"  {n:4d}  {name}  {os.path.relpath(p, args.root)}:{line}")


if __name__ == "__main__":
    main()
