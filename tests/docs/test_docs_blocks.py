"""Every code block of the docs and the README works as written.

Conventions (CONTRIBUTING.md): the pages run in the order of mkdocs.yml's nav, README.md first, in one
temporary directory that holds this checkout's scenarios/ and campaigns/; a ```python block runs (the blocks
of one page share one namespace); a block after ``<!-- file: NAME -->`` is written to NAME (and validated
when it is a scenario); a ```bash block after ``<!-- run -->`` (or ``<!-- run exit=N -->``) runs in bash and
must exit 0 (or N); ``<!-- norun: why -->`` keeps a python block from running (it must still compile).

The fast tier parses, compiles and validates; the slow tier runs.
"""
from __future__ import annotations

import contextlib
import os
import re
import signal
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
BLOCK_TIMEOUT_S = 600  # a block that waits for something that never comes fails instead of hanging the suite
FENCE = re.compile(r"^(?P<marker><!--\s*(?P<what>[^>]*?)\s*-->\s*\n)?```(?P<lang>[\w-]*)[^\n]*\n(?P<body>.*?)^```\s*$",
                   re.M | re.S)


@dataclass(frozen=True)
class Block:
    page: str
    line: int
    lang: str
    body: str
    marker: str  # '' | 'run' | 'run exit=N' | 'file: NAME' | 'norun: why'

    @property
    def where(self) -> str:
        return f"{self.page}:{self.line}"

    @property
    def file_name(self) -> str | None:
        return self.marker.split(":", 1)[1].strip() if self.marker.startswith("file:") else None

    @property
    def expected_status(self) -> int | None:
        m = re.fullmatch(r"run(?:\s+exit=(\d+))?", self.marker)
        return None if m is None else int(m.group(1) or 0)


def pages() -> list[str]:
    """README.md, then the docs pages in the nav's order (and any page the nav does not list, last)."""
    nav = yaml.safe_load((ROOT / "mkdocs.yml").read_text())["nav"]
    order: list[str] = []

    def walk(node):
        if isinstance(node, str):
            order.append(node)
        elif isinstance(node, list):
            for n in node:
                walk(n)
        elif isinstance(node, dict):
            for v in node.values():
                walk(v)

    walk(nav)
    listed = [f"docs/{p}" for p in order if (ROOT / "docs" / p).is_file()]
    rest = sorted(str(p.relative_to(ROOT)) for p in (ROOT / "docs").rglob("*.md") if str(p.relative_to(ROOT)) not in listed)
    return ["README.md", *listed, *rest]


def blocks(page: str) -> list[Block]:
    text = (ROOT / page).read_text()
    out = []
    for m in FENCE.finditer(text):
        line = text.count("\n", 0, m.start("body"))
        out.append(Block(page, line, m.group("lang"), m.group("body"), (m.group("what") or "").strip()))
    return out


ALL = [b for p in pages() for b in blocks(p)]
PYTHON = [b for b in ALL if b.lang == "python"]
FILES = [b for b in ALL if b.file_name]
RUNS = [b for b in ALL if b.lang == "bash" and b.expected_status is not None]


def test_the_conventions_are_in_use():
    """The docs run code: if these lists were empty, the test would check nothing."""
    assert len(PYTHON) >= 4 and len(RUNS) >= 4 and len(FILES) >= 3
    assert {b.page for b in RUNS} >= {"docs/tutorial/first-run.md", "docs/tutorial/planner.md"}


def test_every_marker_is_known():
    bad = [f"{b.where}: <!-- {b.marker} -->" for b in ALL if b.marker and not (
        b.file_name or b.expected_status is not None or b.marker.startswith("norun:"))]
    assert not bad, bad
    misplaced = [b.where for b in ALL if b.expected_status is not None and b.lang != "bash"]
    assert not misplaced, f"<!-- run --> marks bash blocks only: {misplaced}"


@pytest.mark.parametrize("block", PYTHON, ids=lambda b: b.where)
def test_python_blocks_compile(block):
    compile(block.body, block.where, "exec")


@pytest.mark.parametrize("block", [b for b in FILES if b.lang == "yaml"], ids=lambda b: b.where)
def test_scenario_blocks_validate(block):
    from harness.scenario.model import parse

    data = yaml.safe_load(block.body)
    if "aircraft" in data:  # a scenario (a campaign file is validated when it runs)
        parse(data, block.file_name)


@contextlib.contextmanager
def _time_limit(seconds: int, where: str):
    def expired(signum, frame):
        raise TimeoutError(f"{where}: still running after {seconds} s")

    old = signal.signal(signal.SIGALRM, expired)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    d = tmp_path_factory.mktemp("docs")
    for name in ("scenarios", "campaigns"):
        (d / name).symlink_to(ROOT / name)
    return d


@pytest.mark.slow
@pytest.mark.parametrize("page", [p for p in pages() if any(b.page == p for b in ALL)])
def test_page_runs_as_written(page, workdir, monkeypatch):
    monkeypatch.chdir(workdir)
    monkeypatch.syspath_prepend(str(workdir))
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]),
           "MPLBACKEND": "Agg"}
    namespace: dict = {"__name__": "__docs__"}
    for b in blocks(page):
        if b.file_name:
            (workdir / b.file_name).write_text(b.body)
        elif b.lang == "python" and not b.marker.startswith("norun:"):
            with _time_limit(BLOCK_TIMEOUT_S, b.where):
                exec(compile(b.body, b.where, "exec"), namespace)  # noqa: S102 - the docs' own code
        elif b.expected_status is not None:
            p = subprocess.run(["bash", "-e", "-c", b.body], cwd=workdir, env=env, capture_output=True, text=True,
                               timeout=BLOCK_TIMEOUT_S)
            assert p.returncode == b.expected_status, f"{b.where}: exit {p.returncode}\n{p.stdout[-2000:]}\n{p.stderr[-2000:]}"
    for mod in [m for m, v in sys.modules.items() if getattr(v, "__file__", None) and str(workdir) in str(v.__file__)]:
        del sys.modules[mod]  # a module the docs wrote (straight.py) belongs to this directory only


def test_the_readme_keeps_the_two_set_up_commands():
    """The README's promise: these two lines, exactly, are what a fresh clone types (and what .ci/run does)."""
    text = (ROOT / "README.md").read_text()
    assert "\npip install -e . && harness run scenarios/cross5.yaml\n" in text
    assert "\npip install -e '.[test]' && pip install --no-deps 'MAVProxy>=1.8.70' && python -m pytest -q\n" in text
    ci = (ROOT / ".ci" / "run").read_text()
    assert "-e '.[test]'" in ci and "--no-deps 'MAVProxy>=1.8.70'" in ci and "python -m pytest -q" in ci


def test_every_page_is_in_the_nav():
    """mkdocs build --strict fails on a page the nav omits (CI runs it); this says which, in a second."""
    nav = yaml.safe_dump(yaml.safe_load((ROOT / "mkdocs.yml").read_text())["nav"])
    in_nav = set(re.findall(r"[\w./-]+\.md", nav))
    missing = sorted(p for p in pages() if p.startswith("docs/") and p.removeprefix("docs/") not in in_nav)
    assert not missing, f"add these pages to the nav of mkdocs.yml: {', '.join(missing)}"
