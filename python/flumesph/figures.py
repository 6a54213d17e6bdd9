"""What every figure and page of a report shares: matplotlib on the Agg backend, an atomic
PNG write, and a self-contained HTML page. matplotlib is imported where a figure is drawn,
so that reading a run needs no plotting stack."""
from __future__ import annotations

import html
from pathlib import Path


def matplotlib_pyplot():
    """matplotlib.pyplot on the Agg backend (files only, no display needed)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_figure(fig, path: Path) -> Path:
    """Lay out `fig`, write it to `path` as a PNG (through a temporary file, so a reader
    never sees half an image), close it, and return the path."""
    fig.tight_layout()
    tmp = path.parent / f".{path.name}.tmp.png"
    fig.savefig(tmp, dpi=110)
    matplotlib_pyplot().close(fig)
    tmp.replace(path)
    return path


def html_page(title: str, body: str, width: int = 1100, image_width: int = 520) -> str:
    """A self-contained report page (no network): the title as heading, then `body`."""
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{html.escape(title)}</title>
<style>body{{font-family:sans-serif;max-width:{width}px;margin:2em auto}}table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:3px 8px}}figure{{display:inline-block;margin:8px}}img{{max-width:{image_width}px}}</style>
</head><body>
<h1>{html.escape(title)}</h1>
{body}
</body></html>
"""
