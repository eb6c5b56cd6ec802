"""Regenerate ``mavlink_dialect.py`` (the harness's MAVLink 2 dialect) from ``harness_link.xml``.

Run ``python -m harness.link.gen_dialect`` after editing the XML. The generated module is committed so a
run never depends on code generation; it includes common.xml from the installed pymavlink.
"""
from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
XML = HERE / "harness_link.xml"
OUT = HERE / "mavlink_dialect.py"


def generate(out: Path = OUT) -> Path:
    """Run pymavlink's mavgen on harness_link.xml (+ common.xml and its includes) into ``out``."""
    import pymavlink

    defs = Path(pymavlink.__file__).resolve().parent / "dialects" / "v20"
    with tempfile.TemporaryDirectory() as tmp:
        # mavgen resolves <include> next to the XML, so the includes are copied beside it.
        for name in ("common.xml", "standard.xml", "minimal.xml"):
            shutil.copy(defs / name, Path(tmp) / name)
        shutil.copy(XML, Path(tmp) / XML.name)
        gen = Path(tmp) / "gen.py"
        subprocess.run(
            [sys.executable, "-m", "pymavlink.tools.mavgen", "--lang=Python3", "--wire-protocol=2.0",
             f"--output={gen}", str(Path(tmp) / XML.name)],
            check=True, capture_output=True,
        )
        shutil.copy(gen, out)
    return out


if __name__ == "__main__":
    print(generate())
