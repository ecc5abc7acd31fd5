"""The documentation site builds with warnings as errors, so it cannot rot."""

from pathlib import Path

DOCS = Path(__file__).resolve().parents[2] / "docs"


def test_sphinx_builds_the_site_without_a_warning(tmp_path):
    from sphinx.cmd.build import build_main

    status = build_main(["-W", "--keep-going", "-q", "-b", "html", str(DOCS), str(tmp_path / "html")])
    assert status == 0
    for page in ("index.html", "getting-started.html", "method.html", "api/index.html", "gallery.html"):
        assert (tmp_path / "html" / page).is_file(), page
