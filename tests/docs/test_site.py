"""The documentation site builds with warnings as errors, so it cannot rot."""

from pathlib import Path

DOCS = Path(__file__).resolve().parents[2] / "docs"


def test_sphinx_builds_the_site_without_a_warning(tmp_path):
    from sphinx.cmd.build import build_main

    status = build_main(["-W", "--keep-going", "-q", "-b", "html", str(DOCS), str(tmp_path / "html")])
    assert status == 0
    html = tmp_path / "html"
    for page in (
        "index.html",
        "getting-started.html",
        "method.html",
        "api/index.html",
        "gallery.html",
        "mutation.html",
    ):
        assert (html / page).is_file(), page
    # Every notebook has its page, rendered from the executed copy: its figures are in it.
    notebooks = sorted((DOCS.parent / "notebooks").glob("*.ipynb"))
    for nb in notebooks:
        assert (html / "notebooks" / f"{nb.stem}.html").is_file(), nb.name
    page = (html / "notebooks" / "01_block_diagram.html").read_text()
    assert "data:image/png" in page or "<img" in page
