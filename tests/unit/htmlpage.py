"""What every podsim HTML page must hold, for the report tests: one self-contained file."""

from __future__ import annotations

from collections.abc import Sequence


def assert_self_contained(page: str, tags: Sequence[tuple[str, dict[str, str | None]]]) -> None:
    """No outside reference (no URL, script, stylesheet link, import or url()); images inline
    as PNG data; links only to anchors of the page, each id given once."""
    assert "http://" not in page and "https://" not in page
    assert "<script" not in page.lower() and "<link" not in page.lower()
    assert "@import" not in page and "url(" not in page
    for tag, attrs in tags:
        if "src" in attrs:
            assert tag == "img" and str(attrs["src"]).startswith("data:image/png;base64,")
        if "href" in attrs:
            assert str(attrs["href"]).startswith("#"), attrs["href"]
    ids = [a["id"] for _, a in tags if a.get("id")]
    assert len(ids) == len(set(ids)), "an id given twice"
    assert {str(a["href"])[1:] for _, a in tags if a.get("href")} <= set(ids)  # anchors resolve
