"""Every figure renders (coarse grids), as PNG and PDF, and is written atomically."""

import pytest

pytest.importorskip("matplotlib")

from pdtk.errors import PdtkError  # noqa: E402
from pdtk.figures import FIGURES, make_figure  # noqa: E402


@pytest.mark.parametrize("name", list(FIGURES))
def test_figure_renders_png(name, tmp_path):
    path = make_figure(name, out=str(tmp_path / f"{name}.png"), quick=True)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert [p.name for p in tmp_path.iterdir()] == [f"{name}.png"]  # no temporary left behind


def test_pdf_and_name_forms(tmp_path):
    path = make_figure("2_26", fmt="pdf", out=str(tmp_path / "energy.pdf"), quick=True)
    assert path.read_bytes()[:4] == b"%PDF"


def test_unknown_figure_lists_the_known_ones():
    with pytest.raises(PdtkError, match="known figures: fig2.10"):
        make_figure("9.99")


def test_out_may_be_a_folder(tmp_path):
    path = make_figure("2.26", out=str(tmp_path), quick=True)
    assert path == tmp_path / "fig2.26.png" and path.stat().st_size > 0
    assert [p.name for p in tmp_path.iterdir()] == ["fig2.26.png"]  # no temporary file left behind
