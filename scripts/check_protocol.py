#!/usr/bin/env python3
"""Checks README.md and docs/*.md against the seed protocol (docs/protocol.md).

docs/protocol.md declares disjoint seed ranges, each of class tuning, validation or test
(its table under "## Ranges"), and logs every look at a validation or test set (its table
under "## Log of looks"). This script fails (exit 1, one message per problem naming
file:line) when:

1. a sentence or table row of README.md or docs/*.md (not docs/protocol.md itself, nor the
   generated docs/results/) calls seeds a test set, test seeds, held-out, held out,
   untuned, untouched, fresh, never run or no tuning, and cites seeds of a validation range
   without saying "validation" or of a tuning range without saying "tuning". Seeds are the
   numbers after "seed"/"seeds" (a number, a range A-B, a list) and any range A-B from 1000 up
   that starts inside a declared range; numbers outside every declared range are ignored;
2. the ranges overlap, a log row's range is not inside one declared range or its class is not
   that range's, or a test range has more than one look;
3. the log names a commit that does not exist (`git cat-file -e HASH^{commit}`), or a row's
   date is not its commit's author date. Without git or outside a git work tree this part is
   skipped with a message; in a shallow clone a commit that is missing is reported, not failed.

Otherwise it prints one summary line and exits 0. Python standard library only.
"""
import argparse
import pathlib
import re
import subprocess
import sys

CLASSES = ("tuning", "validation", "test")
CLAIM = re.compile(r"test[- ]set|test seeds|held[- ]out|untuned|untouched|no tuning|"
                   r"never (?:been )?(?:run|used|looked)|"
                   r"fresh (?:held[- ]out |validation |test )?(?:seeds|sets?)\b", re.I)
SEED_LIST = re.compile(r"\bseeds?\s+((?:\d+(?:\s*[-–]\s*\d+)?(?:\s*(?:,|and|or|\.\.\.|…|to)\s*"
                       r"(?=\d))?)+)", re.I)
NUMBER_OR_RANGE = re.compile(r"(\d+)(?:\s*[-–]\s*(\d+))?")
BIG_RANGE = re.compile(r"(?<![\d.])(\d{4,5})\s*[-–]\s*(\d{4,5})(?![\d.])")
HASH = re.compile(r"\b(?=[0-9a-f]*[a-f])(?=[0-9a-f]*[0-9])[0-9a-f]{7,40}\b")
DATE = re.compile(r"^\d{4}-\d{2}-\d{2}$")


def parse_range(text):
    m = re.fullmatch(r"\s*(\d+)\s*(?:[-–]\s*(\d+))?\s*", text)
    if not m:
        return None
    lo = int(m.group(1))
    hi = int(m.group(2)) if m.group(2) else lo
    return (lo, hi) if lo <= hi else None


def cells(line):
    return [c.strip() for c in line.strip().strip("|").split("|")]


def table_after(lines, heading):
    """(line number, cells) of the rows of the first table after the heading, header first."""
    start = next((i for i, l in enumerate(lines) if l.startswith("## ") and
                  l[3:].strip().lower().startswith(heading.lower())), None)
    if start is None:
        return None
    rows = []
    for i in range(start + 1, len(lines)):
        line = lines[i]
        if line.startswith("## "):
            break
        if line.lstrip().startswith("|"):
            if re.fullmatch(r"\s*\|(\s*:?-+:?\s*\|)+\s*", line):
                continue
            rows.append((i + 1, cells(line.replace("\\|", "\u0000"))))
        elif rows:
            break
    return [(n, [c.replace("\u0000", "|") for c in row]) for n, row in rows]


class Protocol:
    def __init__(self, path, errors):
        self.path = path
        self.ranges = []  # (lo, hi, class, line)
        self.log = []     # dict per row
        text = path.read_text(encoding="utf-8")
        lines = text.splitlines()
        name = path.as_posix()
        ranges = table_after(lines, "Ranges")
        if not ranges:
            errors.append(f"{name}: no table under '## Ranges'")
            return
        for n, row in ranges[1:]:
            r = parse_range(row[0]) if row else None
            cls = row[1].lower() if len(row) > 1 else ""
            if r is None or cls not in CLASSES:
                errors.append(f"{name}:{n}: a range row needs 'A-B | tuning|validation|test'")
                continue
            self.ranges.append((r[0], r[1], cls, n))
        for a, b in ((a, b) for k, a in enumerate(self.ranges) for b in self.ranges[k + 1:]):
            if a[0] <= b[1] and b[0] <= a[1]:
                errors.append(f"{name}:{b[3]}: range {b[0]}-{b[1]} overlaps "
                              f"{a[0]}-{a[1]} (line {a[3]}); the ranges must be disjoint")
        log = table_after(lines, "Log of looks")
        if not log:
            errors.append(f"{name}: no table under '## Log of looks'")
            return
        header = [h.lower() for h in log[0][1]]
        try:
            col = {k: header.index(k) for k in ("range", "class", "date", "commit")}
        except ValueError:
            errors.append(f"{name}:{log[0][0]}: the log's columns must include range, class, "
                          "date and commit")
            return
        for n, row in log[1:]:
            if len(row) < len(header):
                errors.append(f"{name}:{n}: {len(row)} cells, the header has {len(header)}")
                continue
            entry = {k: row[i] for k, i in col.items()}
            entry["line"] = n
            entry["text"] = " ".join(row)
            r = parse_range(entry["range"])
            home = self.home(r) if r else None
            if home is None:
                errors.append(f"{name}:{n}: log range '{entry['range']}' is not inside one "
                              "declared range")
            elif entry["class"].lower() != home[2]:
                errors.append(f"{name}:{n}: log class '{entry['class']}' but {home[0]}-"
                              f"{home[1]} is declared {home[2]}")
            entry["home"] = home
            self.log.append(entry)
        for lo, hi, cls, n in self.ranges:
            looks = [e for e in self.log if e["home"] and e["home"][:2] == (lo, hi)]
            if cls == "test" and len(looks) > 1:
                errors.append(f"{name}:{looks[1]['line']}: test range {lo}-{hi} looked at "
                              f"{len(looks)} times; a test set is looked at once per release "
                              "(class it validation and declare a new test set)")

    def home(self, r):
        return next((x for x in self.ranges if x[0] <= r[0] and r[1] <= x[1]), None)

    def classes_of(self, lo, hi):
        return {x[2] for x in self.ranges if x[0] <= hi and lo <= x[1]}


def units(text):
    """(first line number, text) of each table row and each sentence outside code fences."""
    out, para, fence = [], [], False

    def flush():
        if not para:
            return
        joined, starts = "", []
        for n, line in para:
            starts.append((len(joined), n))
            joined += line.strip() + " "
        for m in re.finditer(r"\S.*?(?:[.!?](?=\s+[A-Z*(`\"])|$)", joined, re.S):
            first = max(n for off, n in starts if off <= m.start())
            out.append((first, m.group(0)))
        para.clear()

    for n, line in enumerate(text.splitlines(), 1):
        if line.lstrip().startswith("```"):
            flush()
            fence = not fence
            continue
        if fence:
            continue
        stripped = line.strip()
        if not stripped or stripped.startswith("#"):
            flush()
        elif stripped.startswith("|"):
            flush()
            out.append((n, stripped))
        else:
            if re.match(r"(?:[-*+]|\d+\.)\s", stripped):
                flush()
            para.append((n, line))
    flush()
    return out


def cited(unit, protocol):
    """The (lo, hi) seed spans a unit cites that start inside a declared range."""
    spans = []
    for m in SEED_LIST.finditer(unit):
        for a, b in NUMBER_OR_RANGE.findall(m.group(1)):
            lo, hi = int(a), int(b or a)
            spans.append((lo, hi))
    for a, b in BIG_RANGE.findall(unit):
        spans.append((int(a), int(b)))
    keep = []
    for lo, hi in spans:
        if lo <= hi and any(x[0] <= lo <= x[1] for x in protocol.ranges):
            if (lo, hi) not in keep:
                keep.append((lo, hi))
    return keep


def check_claims(root, protocol, errors):
    files = [root / "README.md"] + sorted((root / "docs").glob("*.md"))
    checked = 0
    for path in files:
        if not path.is_file() or path.resolve() == protocol.path.resolve():
            continue
        checked += 1
        rel = path.relative_to(root).as_posix()
        for n, unit in units(path.read_text(encoding="utf-8")):
            claim = CLAIM.search(unit)
            if not claim:
                continue
            unlabelled = {}
            for lo, hi in cited(unit, protocol):
                for cls in sorted(protocol.classes_of(lo, hi) - {"test"}):
                    if not re.search(rf"\b{cls}\b", unit, re.I):
                        unlabelled.setdefault(cls, []).append(f"{lo}-{hi}" if lo != hi
                                                              else str(lo))
            for cls, spans in unlabelled.items():
                errors.append(f"{rel}:{n}: '{claim.group(0)}' beside seeds "
                              f"{', '.join(spans)}, which docs/protocol.md classes as {cls}: "
                              f"say '{cls}' there (or cite the test set)")
    return checked


def git(root, *args):
    return subprocess.run(["git", "-C", str(root), *args], capture_output=True, text=True)


def check_commits(root, protocol, errors):
    """Checks the log's commits; returns a note for the summary."""
    try:
        inside = git(root, "rev-parse", "--is-inside-work-tree")
    except OSError:
        return "commits not checked (no git)"
    if inside.returncode != 0 or inside.stdout.strip() != "true":
        return "commits not checked (not a git work tree)"
    shallow = git(root, "rev-parse", "--is-shallow-repository").stdout.strip() == "true"
    name = protocol.path.relative_to(root).as_posix()
    found, missing_shallow = set(), []
    for e in protocol.log:
        own = HASH.findall(e["commit"])
        if not own and e["commit"] not in ("—", "-", ""):
            errors.append(f"{name}:{e['line']}: commit '{e['commit']}' is neither a hash "
                          "nor '—'")
        for h in dict.fromkeys(own + HASH.findall(e["text"])):
            if git(root, "cat-file", "-e", f"{h}^{{commit}}").returncode != 0:
                if shallow:
                    if h not in missing_shallow:
                        missing_shallow.append(h)
                else:
                    errors.append(f"{name}:{e['line']}: commit {h} does not exist")
                continue
            found.add(h)
            if h in own and DATE.match(e["date"]):
                date = git(root, "show", "-s", "--format=%ad", "--date=short", h).stdout.strip()
                if date != e["date"]:
                    errors.append(f"{name}:{e['line']}: commit {h} is of {date}, the row says "
                                  f"{e['date']}")
    note = f"{len(found)} commits found"
    if missing_shallow:
        note += (f"; {len(missing_shallow)} not in this shallow clone, not checked: "
                 + " ".join(missing_shallow))
    return note


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--root", type=pathlib.Path,
                    default=pathlib.Path(__file__).resolve().parent.parent,
                    help="the repository (default: this script's)")
    args = ap.parse_args()
    root = args.root.resolve()
    errors = []
    path = root / "docs" / "protocol.md"
    if not path.is_file():
        print(f"check_protocol: {path} is missing", file=sys.stderr)
        return 1
    protocol = Protocol(path, errors)
    checked = check_claims(root, protocol, errors)
    note = check_commits(root, protocol, errors)
    for e in errors:
        print(e, file=sys.stderr)
    if errors:
        print(f"check_protocol: {len(errors)} problem(s)", file=sys.stderr)
        return 1
    counts = {c: sum(1 for r in protocol.ranges if r[2] == c) for c in CLASSES}
    print(f"check_protocol: ok: {len(protocol.ranges)} ranges ({counts['tuning']} tuning, "
          f"{counts['validation']} validation, {counts['test']} test), {len(protocol.log)} "
          f"logged looks, {checked} files' seed claims, {note}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
