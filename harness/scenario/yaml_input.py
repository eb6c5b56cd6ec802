"""Reading YAML that a user hands the harness, as data and within limits.

A scenario or campaign file is data: it is read with a safe loader that also rejects duplicate keys
(the last one would silently win), bounds the number of aliases (a "billion laughs" file of a few
hundred bytes expands to gigabytes), the nesting depth and the file size, and requires UTF-8. Errors
are one line with pyyaml's line and column.
"""
from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import yaml

MAX_BYTES = 2_000_000
MAX_ALIASES = 100
MAX_DEPTH = 50


class YamlError(ValueError):
    """One line naming the file, the place and the problem."""


# libyaml's parser when pyyaml was built with it (the usual wheel): about 4x faster on large files
_BaseLoader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


class _Loader(_BaseLoader):  # type: ignore[misc,valid-type]
    """The safe loader, refusing a key given twice in one mapping (the second would win silently)."""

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


def _at(ev: yaml.Event) -> str:
    m = ev.start_mark
    return f"line {m.line + 1}, column {m.column + 1}: "


def _scan(text: str, max_items: Mapping[str, int]) -> None:
    """Check the limits on the parser's events, before anything is built: aliases, nesting, and the item count
    of top-level sequences named in max_items (key -> most items). Raises YamlError (one line)."""
    aliases = 0
    stack: list[list[Any]] = []  # per open collection: [is_mapping, items, next is a key, last key, item limit]
    for ev in yaml.parse(text, Loader=_BaseLoader):
        if isinstance(ev, yaml.AliasEvent):
            aliases += 1
            if aliases > MAX_ALIASES:
                raise YamlError(f"{_at(ev)}more than {MAX_ALIASES} aliases (anchors expanded again and again); "
                                "write the values out")
        if isinstance(ev, (yaml.ScalarEvent, yaml.AliasEvent, yaml.CollectionStartEvent)) and stack:
            top = stack[-1]
            if top[0]:
                if top[2]:
                    top[3] = ev.value if isinstance(ev, yaml.ScalarEvent) else None
                top[2] = not top[2]
            else:
                top[1] += 1
                if top[4] is not None and top[1] > top[4]:
                    raise YamlError(f"{_at(ev)}{top[3]}: more than {top[4]} items")
        if isinstance(ev, yaml.CollectionStartEvent):
            if len(stack) >= MAX_DEPTH:
                raise YamlError(f"{_at(ev)}nested deeper than {MAX_DEPTH} levels")
            key = stack[0][3] if len(stack) == 1 and stack[0][0] else None
            limit = max_items.get(key) if isinstance(ev, yaml.SequenceStartEvent) and key is not None else None
            stack.append([isinstance(ev, yaml.MappingStartEvent), 0, True, key, limit])
        elif isinstance(ev, yaml.CollectionEndEvent):
            stack.pop()


def loads(text: str, max_items: Mapping[str, int] | None = None) -> Any:
    """Parse YAML text with the limits above (max_items: top-level key -> most items of its sequence);
    raises YamlError (one line)."""
    try:
        _scan(text, max_items or {})
        return yaml.load(text, Loader=_Loader)  # noqa: S506 - _Loader is a SafeLoader
    except YamlError:
        raise
    except yaml.MarkedYAMLError as exc:
        m = exc.problem_mark
        where = f"line {m.line + 1}, column {m.column + 1}: " if m is not None else ""
        problem = exc.problem or exc.context or "not valid YAML"
        if "nesting depth" in problem:  # libyaml's own limit, met while it scans ahead of the events
            problem = f"nested deeper than {MAX_DEPTH} levels"
        raise YamlError(f"{where}{problem}") from None
    except yaml.YAMLError as exc:
        raise YamlError(str(exc).splitlines()[0]) from None
    except RecursionError:
        raise YamlError(f"nested deeper than {MAX_DEPTH} levels") from None


def load_file(path: Path, max_items: Mapping[str, int] | None = None) -> Any:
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
    return loads(text, max_items)


def read(path: str | Path, what: str, error: type[Exception], max_items: Mapping[str, int] | None = None) -> Any:
    """A user's YAML file (``what``: 'scenario', 'campaign') as data; ``error`` (one line naming the file)
    when it is missing, unreadable or not valid YAML within the limits."""
    p = Path(path)
    if not p.is_file():
        raise error(f"{p}: no such {what} file")
    try:
        return load_file(p, max_items)
    except YamlError as exc:
        raise error(f"{p}: not valid YAML: {exc}") from None
    except OSError as exc:
        raise error(f"{p}: cannot read ({exc.strerror or exc})") from None
