"""scripts/check_protocol.py fails on planted cases and passes on the real tree.

Each test writes a small README.md, docs/*.md and docs/protocol.md into a temporary
directory (a git repository with one commit of a known date, where the case needs git) and
runs the script on it with --root.
"""
import os
import pathlib
import shutil
import subprocess
import sys

import pytest

SCRIPT = pathlib.Path(__file__).resolve().parent.parent / "check_protocol.py"
REPO = SCRIPT.parent.parent
DATE = "2026-01-02"
HAS_GIT = shutil.which("git") is not None

PROTOCOL = """# Seed protocol

## Ranges

| range | class | status |
|---|---|---|
| 1-3 | tuning | tuning |
| 1001-1010 | validation | spent |
| 20001-20020 | test | not run yet |

## Log of looks at validation and test sets

| range | class | date | commit | what was run | what was decided |
|---|---|---|---|---|---|
{rows}
"""
GOOD_ROW = "| 1001-1010 | validation | {date} | {commit} | a run | nothing |"
README = """# planted

The agent wins on validation seeds 1001-1010 (held out before the last change).
The final numbers come from the test set 20001-20020.
The defaults were chosen on tuning seeds 1-3.
"""


def run(root, env=None):
    return subprocess.run([sys.executable, str(SCRIPT), "--root", str(root)],
                          capture_output=True, text=True, env=env)


def git(root, *args):
    env = dict(os.environ, GIT_AUTHOR_NAME="t", GIT_AUTHOR_EMAIL="t@t", GIT_COMMITTER_NAME="t",
               GIT_COMMITTER_EMAIL="t@t", GIT_AUTHOR_DATE=f"{DATE}T12:00:00+0000",
               GIT_COMMITTER_DATE=f"{DATE}T12:00:00+0000")
    return subprocess.run(["git", "-C", str(root), *args], check=True, capture_output=True,
                          text=True, env=env).stdout.strip()


def planted(root, rows=None, readme=README, docs=None, with_git=True):
    """A planted tree; returns the hash of its one commit ('' without git)."""
    (root / "docs").mkdir(parents=True, exist_ok=True)
    (root / "README.md").write_text(readme, encoding="utf-8")
    for name, text in (docs or {}).items():
        (root / "docs" / name).write_text(text, encoding="utf-8")
    commit = ""
    if with_git:
        git(root, "init", "-q")
        git(root, "add", "README.md")
        git(root, "commit", "-q", "-m", "planted")
        commit = git(root, "rev-parse", "--short", "HEAD")
    if rows is None:
        rows = [GOOD_ROW]
    text = PROTOCOL.format(rows="\n".join(r.format(date=DATE, commit=commit) for r in rows))
    (root / "docs" / "protocol.md").write_text(text, encoding="utf-8")
    return commit


def line_of(path, needle):
    lines = path.read_text(encoding="utf-8").splitlines()
    return next(i for i, l in enumerate(lines, 1) if needle in l)


needs_git = pytest.mark.skipif(not HAS_GIT, reason="git is not installed")


@needs_git
def test_planted_tree_that_follows_the_protocol_passes(tmp_path):
    planted(tmp_path, docs={"code.md": "```sh\n# held-out seeds 1001-1010\n```\n"})
    r = run(tmp_path)
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("check_protocol: ok:") and "1 commits found" in r.stdout
    assert len(r.stdout.splitlines()) == 1


@needs_git
def test_validation_seeds_cited_as_held_out_fail(tmp_path):
    readme = README + "\nHeld-out seeds 1001-1005 show the agent ahead.\n"
    planted(tmp_path, readme=readme)
    r = run(tmp_path)
    assert r.returncode == 1
    line = line_of(tmp_path / "README.md", "Held-out seeds 1001-1005")
    assert f"README.md:{line}: 'Held-out' beside seeds 1001-1005" in r.stderr
    assert "classes as validation" in r.stderr


@needs_git
def test_tuning_seeds_cited_as_the_test_set_fail(tmp_path):
    doc = "# x\n\nSome text.\nThe agent is ahead on the test set\n(seeds 1-3, 100 episodes).\n"
    planted(tmp_path, docs={"agents.md": doc})
    r = run(tmp_path)
    assert r.returncode == 1
    assert "docs/agents.md:4: 'test set' beside seeds 1-3" in r.stderr
    assert "classes as tuning" in r.stderr


@needs_git
def test_a_range_of_big_seeds_without_the_word_seed_is_seen(tmp_path):
    planted(tmp_path, readme="# x\n\nUntuned (1001-1010) results.\n")
    r = run(tmp_path)
    assert r.returncode == 1 and "README.md:3: 'Untuned' beside seeds 1001-1010" in r.stderr


@needs_git
def test_a_commit_that_does_not_exist_fails(tmp_path):
    planted(tmp_path, rows=[GOOD_ROW, "| 1001-1005 | validation | 2026-01-03 | deadbee1 | a "
                                      "second run | nothing |"])
    r = run(tmp_path)
    assert r.returncode == 1
    line = line_of(tmp_path / "docs" / "protocol.md", "deadbee1")
    assert f"docs/protocol.md:{line}: commit deadbee1 does not exist" in r.stderr


@needs_git
def test_a_commit_named_in_the_decision_column_is_checked_too(tmp_path):
    planted(tmp_path, rows=["| 1001-1010 | validation | {date} | {commit} | a run | the "
                            "default changed in abc1234 |"])
    r = run(tmp_path)
    assert r.returncode == 1 and "commit abc1234 does not exist" in r.stderr


@needs_git
def test_a_date_that_is_not_the_commits_fails(tmp_path):
    planted(tmp_path, rows=["| 1001-1010 | validation | 2025-12-31 | {commit} | a run | "
                            "nothing |"])
    r = run(tmp_path)
    assert r.returncode == 1 and f"is of {DATE}, the row says 2025-12-31" in r.stderr


@needs_git
def test_a_test_set_looked_at_twice_fails(tmp_path):
    row = "| 20001-20020 | test | {date} | {commit} | the final run | nothing |"
    planted(tmp_path, rows=[GOOD_ROW, row, row])
    r = run(tmp_path)
    assert r.returncode == 1 and "test range 20001-20020 looked at 2 times" in r.stderr


@needs_git
def test_a_log_class_that_is_not_the_ranges_fails(tmp_path):
    planted(tmp_path, rows=["| 1001-1010 | test | {date} | {commit} | a run | nothing |"])
    r = run(tmp_path)
    assert r.returncode == 1 and "log class 'test' but 1001-1010 is declared validation" in r.stderr


def test_overlapping_ranges_fail(tmp_path):
    planted(tmp_path, with_git=False, rows=["| 1001-1010 | validation | — | — | a run | x |"])
    p = tmp_path / "docs" / "protocol.md"
    p.write_text(p.read_text().replace("| 1-3 | tuning |", "| 1-1005 | tuning |"))
    r = run(tmp_path)
    assert r.returncode == 1 and "overlaps 1-1005" in r.stderr


def test_without_git_the_commits_are_skipped_with_a_message(tmp_path):
    planted(tmp_path, with_git=False, rows=["| 1001-1010 | validation | 2026-01-02 | "
                                            "deadbee1 | a run | nothing |"])
    env = dict(os.environ, GIT_CEILING_DIRECTORIES=str(tmp_path.parent))
    r = run(tmp_path, env=env)
    assert r.returncode == 0, r.stderr
    assert "commits not checked (not a git work tree)" in r.stdout


def test_the_real_tree_follows_its_protocol():
    r = run(REPO)
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("check_protocol: ok:")
