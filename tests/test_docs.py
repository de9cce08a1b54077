"""The README documents what the code does: the generated spec reference is current."""

from conftest import ROOT
from vdyn.spec.reference import END, START, markdown


def test_readme_spec_reference_is_current():
    text = (ROOT / "README.md").read_text()
    block = text.split(START, 1)[1].split(END, 1)[0].strip()
    assert block == markdown(), "run `make docs`"


def test_every_spec_key_has_a_meaning():
    from vdyn.spec.reference import rows

    assert all(meaning for _, _, meaning in rows()), [k for k, _, m in rows() if not m]
