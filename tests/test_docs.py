"""The words that point into docs/method.md point at something there."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
# `docs/method.md, "Section"` (or `method.md`, "Section"), as docstrings, comments, configs and
# the report's words name a part of the method's description
REFERENCE = re.compile(r"method\.md`?, \\?\"([^\"\\]+)\\?\"")


def sections(text: str) -> set[str]:
    """Headings and the bold words that open a paragraph: the places a reader can find."""
    heads = re.findall(r"^#+ (.+?)\s*$", text, re.M)
    leads = re.findall(r"^\*\*([^*]+)\*\*", text, re.M)
    return {*heads, *leads}


def test_every_section_of_method_md_that_the_code_and_docs_name_exists():
    known = sections((ROOT / "docs" / "method.md").read_text())
    files = [*ROOT.glob("tba/**/*.py"), *ROOT.glob("conf/**/*.yaml"), *ROOT.glob("tests/*.py"),
             *ROOT.glob("docs/*.md"), ROOT / "README.md"]
    named = {(f.relative_to(ROOT).as_posix(), " ".join(s.replace("#", " ").split()))
             for f in files if f.name != Path(__file__).name for s in REFERENCE.findall(f.read_text())}
    assert len(named) > 30  # the pattern still finds the references
    missing = sorted((f, s) for f, s in named if s not in known)
    assert not missing, f"docs/method.md has no section of these names: {missing}"
