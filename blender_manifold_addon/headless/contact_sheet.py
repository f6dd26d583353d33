"""A sweep's contact sheet: each variant's render in a grid, with its label
and key numbers under it, printable variants framed in green, failed ones
grey with their error."""

import math
import textwrap
from pathlib import Path

from ..core.outputs import atomic_write

TILE = 256
CAPTION = 74
COLUMNS = 6
PRINTABLE, NOT_PRINTABLE, FAILED = (46, 160, 67), (200, 60, 50), (150, 150, 150)


def caption(row):
    """The lines under a variant's picture (ASCII: the built-in font has no χ or ³)."""
    if row.get("error"):
        return [row["label"][:40], *textwrap.wrap(f"failed: {row['error']}", 40)[:3]]
    lines = [row["label"][:40],
             f"genus {row['genus']}, b {row['borders']}, s {row['sides']}, chi {row['euler']}"]
    volume, support = row.get("volume_mm3"), row.get("support_mm2")
    lines.append(", ".join(([f"{volume / 1000:.1f} cm3"] if volume is not None else [])
                           + ([f"support {support:.0f} mm2"] if support is not None else [])))
    problems = row.get("problems") or []
    lines.append("printable" if row.get("printable") else
                 textwrap.shorten(f"not printable: {problems[0]}" if problems
                                  else "not printable", 40, placeholder="..."))
    return lines


def contact_sheet(out: Path, rows: list, path: Path) -> None:
    """Write the sheet of ``rows`` (their renders under ``out``/variant) to ``path``."""
    from PIL import Image, ImageDraw, ImageFont

    font = ImageFont.load_default(size=13)
    columns = min(COLUMNS, max(len(rows), 1))
    sheet = Image.new("RGB", (columns * TILE, math.ceil(len(rows) / columns) * (TILE + CAPTION)),
                      "white")
    draw = ImageDraw.Draw(sheet)
    for k, row in enumerate(rows):
        x, y = (k % columns) * TILE, (k // columns) * (TILE + CAPTION)
        render = Path(out) / row["variant"] / "render.png"
        if not row.get("error") and render.is_file():
            with Image.open(render) as picture:
                picture = picture.convert("RGB")
                picture.thumbnail((TILE - 8, TILE - 8))
                sheet.paste(picture, (x + (TILE - picture.width) // 2,
                                      y + (TILE - picture.height) // 2))
        colour = FAILED if row.get("error") else PRINTABLE if row.get("printable") \
            else NOT_PRINTABLE
        draw.rectangle([x + 1, y + 1, x + TILE - 2, y + TILE + CAPTION - 2], outline=colour,
                       width=3 if row.get("printable") else 1)
        for line, text in enumerate(caption(row)):
            draw.text((x + 6, y + TILE + 2 + 17 * line), text, fill=(30, 30, 30), font=font)
    atomic_write(path, lambda f: sheet.save(f, format="PNG"))
