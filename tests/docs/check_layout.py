#!/usr/bin/env python3
"""Checks that a Layout section of a document names every file of a source tree, and only files that exist.

The section runs from its heading (e.g. "## Layout (server/)") to the next heading of the same level. Its
table rows name files in their first column, in backticks, relative to the tree's root directory
(`src/store/store.{h,cpp}`: braces list alternatives). Each folder of the source directory must have a
sub-heading naming it in backticks (### `src/store/`: ...). Exit 1, listing every difference, otherwise 0.
"""
import argparse
import pathlib
import re
import sys


def section(text, heading):
    level = len(heading) - len(heading.lstrip("#"))
    lines = text.splitlines()
    try:
        start = next(i for i, line in enumerate(lines) if line.strip() == heading)
    except StopIteration:
        sys.exit(f"check_layout: no heading {heading!r}")
    end = next((i for i in range(start + 1, len(lines))
                if re.match(r"#{1,%d} " % level, lines[i])), len(lines))
    return lines[start + 1:end]


def expand(name):
    """`a/b.{h,cpp}` -> [a/b.h, a/b.cpp]; a name without braces is itself."""
    m = re.fullmatch(r"(.*)\{([^{}]*)\}(.*)", name)
    if not m:
        return [name]
    return [n for alt in m.group(2).split(",") for n in expand(m.group(1) + alt + m.group(3))]


def named_files(lines):
    names = []
    for line in lines:
        cells = line.split("|")
        if len(cells) < 3 or set(cells[1].strip()) <= set("- "):
            continue
        for token in re.findall(r"`([^`]+)`", cells[1]):
            names.extend(expand(token))
    return names


def named_folders(lines):
    return {token.rstrip("/") for line in lines if line.startswith("### ")
            for token in re.findall(r"`([^`]+/)`", line)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--doc", required=True, type=pathlib.Path)
    ap.add_argument("--heading", required=True, help='the section\'s heading line, e.g. "## Layout (server/)"')
    ap.add_argument("--root", required=True, type=pathlib.Path, help="the directory the names are relative to")
    ap.add_argument("--sources", required=True, help="the directory under root every file of which is named")
    args = ap.parse_args()

    lines = section(args.doc.read_text(encoding="utf-8"), args.heading)
    names = named_files(lines)
    problems = []
    seen = set()
    for name in names:
        if name in seen:
            problems.append(f"named twice: {name}")
        seen.add(name)
        if not (args.root / name).is_file():
            problems.append(f"named but not a file: {name}")
    sources = args.root / args.sources
    for path in sorted(p for p in sources.rglob("*") if p.is_file()):
        rel = path.relative_to(args.root).as_posix()
        if rel not in seen:
            problems.append(f"not named: {rel}")
    folders = {f for f in named_folders(lines) if f.startswith(args.sources.rstrip("/") + "/")}
    for path in sorted(p for p in sources.rglob("*") if p.is_dir()):
        rel = path.relative_to(args.root).as_posix()
        if rel not in folders:
            problems.append(f"folder without its heading: {rel}/")
    for folder in sorted(folders - {p.relative_to(args.root).as_posix() for p in sources.rglob("*") if p.is_dir()}):
        problems.append(f"heading of a folder that does not exist: {folder}/")

    for p in problems:
        print(f"{args.doc}, {args.heading}: {p}", file=sys.stderr)
    if not problems:
        print(f"{args.doc}, {args.heading}: {len(seen)} files in {len(folders)} folders, each named once")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
