"""The committed dialect module is what mavgen makes of the committed XML with the installed pymavlink:
its stamp names both, and regenerating it gives every message id and CRC_EXTRA it has."""
from __future__ import annotations

import importlib.util
import subprocess
from pathlib import Path

from harness.link import gen_dialect
from harness.link import mavlink_dialect as committed

ROOT = Path(__file__).resolve().parents[2]


def _load(path: Path):
    spec = importlib.util.spec_from_file_location("regenerated_harness_link", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _wire(mod) -> dict[int, tuple[str, int, int]]:
    """What the wire format depends on, per message id: name, CRC_EXTRA, payload length."""
    return {i: (c.msgname, c.crc_extra, struct_size(c)) for i, c in mod.mavlink_map.items()}


def struct_size(cls) -> int:
    return cls.unpacker.size


def test_regenerating_gives_every_message_id_and_crc_extra(tmp_path):
    regen = _load(gen_dialect.generate(out=tmp_path / "harness_link.py"))
    want, got = _wire(committed), _wire(regen)
    missing = sorted(set(want) - set(got))
    extra = sorted(set(got) - set(want))
    changed = sorted(i for i in set(want) & set(got) if want[i] != got[i])
    assert (missing, extra, changed) == ([], [], []), (
        "mavlink_dialect.py is stale: run python -m harness.link.gen_dialect "
        f"(missing {missing[:10]}, extra {extra[:10]}, changed {[(i, want[i], got[i]) for i in changed[:5]]})")
    assert 42950 in want and len(want) > 200  # the plan chunk, and common.xml's messages
    assert regen.PYMAVLINK_VERSION == committed.PYMAVLINK_VERSION


def test_the_stamp_names_the_pymavlink_version_and_the_xml_hashes():
    xml = Path(gen_dialect.XML)
    assert committed.DIALECT_XML_SHA256 == gen_dialect.sha256(xml), "harness_link.xml changed: regenerate"
    assert committed.PYMAVLINK_VERSION == gen_dialect.pymavlink_version()
    defs = gen_dialect.pymavlink_definitions()
    assert committed.COMMON_XML_SHA256 == gen_dialect.sha256(defs / "common.xml")
    head = Path(committed.__file__).read_text()[:2000]
    assert f"pymavlink {committed.PYMAVLINK_VERSION}" in head and committed.DIALECT_XML_SHA256 in head
    assert committed.DIALECT == "harness_link"  # the name pymavlink's tools load it by


def test_the_module_is_marked_generated_for_git():
    out = subprocess.run(["git", "check-attr", "linguist-generated", "--", "harness/link/mavlink_dialect.py"],
                         cwd=ROOT, capture_output=True, text=True, check=True).stdout
    assert out.strip().endswith("linguist-generated: true"), out
