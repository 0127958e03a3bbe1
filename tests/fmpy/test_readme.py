"""Every fenced shell command and Python snippet of README.md runs as written and prints
what the README says it prints (docs/testing.md, "The README's snippets").

The rules, which the README follows:
- a block fenced ```sh or ```python is a snippet; it runs from a scratch directory in which
  `target/` is the build's target directory (the packaged FMUs under target/fmu/, the
  built examples) and `examples/` and `scripts/` are copies of the repository's (so that
  nothing is written to the source tree), with the test environment's Python and fmpy
  first on the PATH;
- the ```text block right after a snippet is what it prints: each of its lines must appear
  in the snippet's output, in order (a line `...` stands for any lines, a line ending in
  `...` for a line that starts so); a number in it matches to its last printed digit (one
  unit of it; an integer exactly);
- `cargo run --release --example NAME [-- ARGS]` runs the example that `cargo test
  --release` has built, as cargo would after building it; any other cargo command fails
  the snippet, so a snippet that builds must say why it is skipped;
- a snippet that cannot run here (a browser plot, this very test command) is preceded by
  `<!-- readme: skip (the reason) -->` and is skipped by that mark alone.
"""

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
README = REPO / "README.md"
SKIP = re.compile(r"^<!-- readme: skip \((.+)\) -->$")
FENCE = re.compile(r"^```(\S*)\s*$")
NUMBER = re.compile(r"[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?")
RUNNABLE = {"sh", "python"}


def blocks(text):
    """(language, code, line number, skip reason or None, expected output or None) of
    every fenced block of the README."""
    lines = text.split("\n")
    found = []
    i = 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        lang, start = m.group(1), i
        j = i + 1
        while not FENCE.match(lines[j]) or FENCE.match(lines[j]).group(1):
            j += 1
        before = next((lines[k] for k in range(start - 1, -1, -1) if lines[k].strip()), "")
        skip = SKIP.match(before.strip())
        found.append([lang, "\n".join(lines[start + 1 : j]) + "\n", start + 1,
                      skip.group(1) if skip else None, None])
        i = j + 1
    # A text block right after a snippet (blank lines between at most) is its output.
    for a, b in zip(found, found[1:]):
        if a[0] in RUNNABLE and b[0] == "text":
            between = lines[a[2] + a[1].count("\n") : b[2] - 1]
            if all(not line.strip() for line in between[1:]):
                a[4] = b[1]
    return [tuple(b) for b in found]


SNIPPETS = [b for b in blocks(README.read_text()) if b[0] in RUNNABLE]


def test_the_readme_has_runnable_snippets_each_with_its_output_or_a_mark():
    assert len(SNIPPETS) >= 10
    for lang, code, line, skip, expected in SNIPPETS:
        assert skip or expected, f"README.md line {line}: a {lang} snippet without its printed output or a skip mark"
    # Indented code is not run: every command of the README is fenced.
    indented = [n + 1 for n, l in enumerate(README.read_text().split("\n")) if re.match(r"^    (cargo|python|pip|fmpy|DHG_) ", l)]
    assert indented == [], f"README.md lines {indented}: an indented command (fence it)"


def numbers_match(expected, actual):
    e_tokens, a_tokens = NUMBER.split(expected), NUMBER.split(actual)
    e_nums, a_nums = NUMBER.findall(expected), NUMBER.findall(actual)
    if len(e_nums) != len(a_nums) or [t.split() for t in e_tokens] != [t.split() for t in a_tokens]:
        return False
    for e, a in zip(e_nums, a_nums):
        mantissa = re.split(r"[eE]", e)[0]
        if "." not in mantissa and not re.search(r"[eE]", e):
            if int(e) != int(float(a)):
                return False
            continue
        decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
        exponent = int(re.split(r"[eE]", e)[1]) if re.search(r"[eE]", e) else 0
        unit = 10.0 ** (exponent - decimals)
        if abs(float(a) - float(e)) > unit * (1 + 1e-9):
            return False
    return True


def line_matches(want, line):
    """A line that ends in `...` matches the start of a line, as many words as it has."""
    if want.endswith("..."):
        head = want[:-3].split()
        return numbers_match(" ".join(head), " ".join(line.split()[: len(head)]))
    return numbers_match(want, line)


def output_matches(expected, output):
    """Each expected line in order among the output's lines; `...` skips any."""
    lines = [l.rstrip() for l in output.split("\n")]
    k = 0
    for want in (l.rstrip() for l in expected.strip("\n").split("\n")):
        if want.strip() == "...":
            continue
        while k < len(lines) and not line_matches(want.strip(), lines[k].strip()):
            k += 1
        if k == len(lines):
            return want
        k += 1
    return None


CARGO_SHIM = """#!/usr/bin/env python3
# The README test's cargo: runs an example that `cargo test --release` built.
import os, sys
args = sys.argv[1:]
args = [a for a in args if a not in ("--quiet", "-q")]
if args[:3] != ["run", "--release", "--example"] or len(args) < 4:
    sys.exit("README test: only `cargo run --release --example NAME` runs here; mark the snippet skipped: " + " ".join(args))
rest = args[4:]
if rest and rest[0] == "--":
    rest = rest[1:]
binary = os.path.join(os.environ["DHG_README_TARGET"], "release", "examples", args[3])
os.execv(binary, [binary] + rest)
"""


@pytest.fixture(scope="module")
def scratch(fmu_path, work_dir):
    root = work_dir / "readme"
    shutil.rmtree(root, ignore_errors=True)
    (root / "bin").mkdir(parents=True)
    target = Path(fmu_path).parents[1]
    (root / "target").symlink_to(target)
    # Copies, so that what the examples write next to themselves (results/ beside
    # examples/) lands in the scratch directory, never in the source tree.
    for name in ("examples", "scripts"):
        shutil.copytree(REPO / name, root / name, ignore=shutil.ignore_patterns("__pycache__"))
    shim = root / "bin" / "cargo"
    shim.write_text(CARGO_SHIM)
    shim.chmod(0o755)
    return root, target


@pytest.mark.parametrize("snippet", SNIPPETS, ids=[f"line{s[2]}-{s[0]}" for s in SNIPPETS])
def test_readme_snippet(snippet, scratch):
    lang, code, line, skip, expected = snippet
    if skip:
        pytest.skip(f"README.md line {line}: {skip}")
    root, target = scratch
    env = dict(os.environ)
    env["PATH"] = os.pathsep.join([str(root / "bin"), str(Path(sys.executable).parent), env.get("PATH", "")])
    env["DHG_README_TARGET"] = str(target)
    env["MPLBACKEND"] = "Agg"
    if lang == "python":
        command = [sys.executable, "-c", code]
    else:
        command = ["bash", "-e", "-o", "pipefail", "-c", code]
    run = subprocess.run(command, cwd=root, env=env, capture_output=True, text=True, timeout=900)
    shown = f"README.md line {line}:\n{code}\n--- stdout ---\n{run.stdout[-4000:]}\n--- stderr ---\n{run.stderr[-4000:]}"
    assert run.returncode == 0, shown
    missing = output_matches(expected, run.stdout + run.stderr)
    assert missing is None, f"the README says it prints {missing!r}, which is not in the output\n{shown}"
