"""Reading YAML that a user hands the harness, as data and within limits.

A scenario or campaign file is data: it is read with a safe loader that also rejects duplicate keys
(the last one would silently win), bounds the number of aliases (a "billion laughs" file of a few
hundred bytes expands to gigabytes), the nesting depth and the file size, and requires UTF-8. Errors
are one line with pyyaml's line and column.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

MAX_BYTES = 2_000_000
MAX_ALIASES = 100
MAX_DEPTH = 50


class YamlError(ValueError):
    """One line naming the file, the place and the problem."""


class _Loader(yaml.SafeLoader):
    def __init__(self, stream) -> None:
        super().__init__(stream)
        self._aliases = 0

    def compose_node(self, parent, index):  # noqa: D401 - pyyaml hook
        if self.check_event(yaml.AliasEvent):
            self._aliases += 1
            if self._aliases > MAX_ALIASES:
                mark = self.peek_event().start_mark
                raise YamlError(f"line {mark.line + 1}, column {mark.column + 1}: more than {MAX_ALIASES} aliases "
                                "(anchors expanded again and again); write the values out")
        depth = getattr(self, "_depth", 0)
        if depth > MAX_DEPTH:
            mark = self.peek_event().start_mark
            raise YamlError(f"line {mark.line + 1}, column {mark.column + 1}: nested deeper than {MAX_DEPTH} levels")
        self._depth = depth + 1
        try:
            return super().compose_node(parent, index)
        finally:
            self._depth = depth

    def construct_mapping(self, node, deep=False):
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)
            try:
                dup = key in seen
            except TypeError:
                raise YamlError(f"line {key_node.start_mark.line + 1}: a mapping key must be a plain value") from None
            if dup:
                m = key_node.start_mark
                raise YamlError(f"line {m.line + 1}, column {m.column + 1}: duplicate key {key!r} (the first would be ignored)")
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


def loads(text: str) -> Any:
    """Parse YAML text with the limits above; raises YamlError (one line)."""
    try:
        return yaml.load(text, Loader=_Loader)  # noqa: S506 - _Loader is a SafeLoader
    except YamlError:
        raise
    except yaml.MarkedYAMLError as exc:
        m = exc.problem_mark
        where = f"line {m.line + 1}, column {m.column + 1}: " if m is not None else ""
        raise YamlError(f"{where}{exc.problem or exc.context or 'not valid YAML'}") from None
    except yaml.YAMLError as exc:
        raise YamlError(str(exc).splitlines()[0]) from None
    except RecursionError:
        raise YamlError(f"nested deeper than {MAX_DEPTH} levels") from None


def load_file(path: Path) -> Any:
    """Read and parse a YAML file (UTF-8, at most MAX_BYTES); raises YamlError (one line, no path)."""
    p = Path(path)
    size = p.stat().st_size
    if size > MAX_BYTES:
        raise YamlError(f"{size} bytes: larger than the {MAX_BYTES}-byte limit for a scenario or campaign file")
    raw = p.read_bytes()
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise YamlError(f"not UTF-8 text (byte {exc.start})") from None
    return loads(text)


def read(path, what: str, error: type[Exception]) -> Any:
    """A user's YAML file (``what``: 'scenario', 'campaign') as data; ``error`` (one line naming the file)
    when it is missing, unreadable or not valid YAML within the limits."""
    p = Path(path)
    if not p.is_file():
        raise error(f"{p}: no such {what} file")
    try:
        return load_file(p)
    except YamlError as exc:
        raise error(f"{p}: not valid YAML: {exc}") from None
    except OSError as exc:
        raise error(f"{p}: cannot read ({exc.strerror or exc})") from None
