"""index.html: one card per variant, viewable with no server."""

import html
from pathlib import Path

from .. import tol
from .names import MADE


def index_html(manifest):
    """A self-contained page with one card per variant (thumbnail, size, checks, files)."""
    unit = manifest.get("unit") or ""
    cards = []
    for v in manifest["variants"]:
        esc = html.escape
        if v["status"] in MADE:
            picture = (f'<img src="{esc(v["thumbnail"])}" alt="{esc(v["name"])}" width="320" height="240">'
                       if v.get("thumbnail") else '<div class="none">no picture</div>')
            size = " &times; ".join(f"{x:.6g}" for x in v["size"]) + (f" {esc(unit)}" if unit else "")
            checks = [f'<span class="{"ok" if v["watertight"] else "bad"}">'
                      f'{"watertight" if v["watertight"] else "not watertight"}</span>']
            if v.get("deviation_mm") is not None:
                good = v["deviation_mm"] <= tol.TRUTH_TOLERANCE_MM
                checks.append(f'<span class="{"ok" if good else "bad"}">deviation from the rebuilt '
                              f'truth {v["deviation_mm"]:.4f} mm</span>')
            if v.get("step_deviation_mm") is not None:
                good = v["step_deviation_mm"] <= tol.TRUTH_TOLERANCE_MM
                checks.append(f'<span class="{"ok" if good else "bad"}">STEP: deviation '
                              f'{v["step_deviation_mm"]:.4f} mm</span>')
            if v.get("note"):
                checks.append(f'<span class="bad">{esc(v["note"])}</span>')
            if v.get("approximate"):
                checks.append(f'<span class="bad">approximate: {esc(v["approximate"])}</span>')
            links = " ".join(f'<a href="{esc(path)}">{esc(fmt.upper())}</a>' for fmt, path in v["files"].items())
            if v.get("cutlist"):
                links += f' <a href="{esc(v["cutlist"])}">cut list</a>'
            if v.get("part_sheet"):
                links += f' <a href="{esc(v["part_sheet"])}">part sheet</a>'

            body = (f"{picture}<p class='size'>{size}</p><p>{'<br>'.join(checks)}</p><p>{links}</p>")
        else:
            body = f'<div class="none">failed</div><p class="bad">{esc(v.get("error") or "")}</p>'
        params = ", ".join(f"{esc(k)} {_num(val)}" for k, val in v["parameters"].items()) or "base size"
        cards.append(f'<div class="card"><h2>{esc(v["name"])}</h2><p class="params">{params}</p>{body}</div>')
    failed, refused = manifest["num_failed"], manifest.get("rejected") or []
    summary = (f"{manifest['num_variants']} variant(s) of {html.escape(str(manifest['source']))}"
               + (f", {failed} failed" if failed else "") + (f", {len(refused)} set(s) refused" if refused else ""))
    refusals = "".join(f"<li>{html.escape(r['error'])}</li>" for r in refused)
    refusals = f'<ul class="bad">{refusals}</ul>' if refusals else ""
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<title>Catalogue: {html.escape(Path(str(manifest['source'])).name)}</title>
<style>
body {{ font-family: sans-serif; margin: 1.5em; background: #f4f4f2; color: #222; }}
.grid {{ display: flex; flex-wrap: wrap; gap: 1em; }}
.card {{ background: #fff; border-radius: 6px; padding: 0.8em; width: 330px; box-shadow: 0 1px 3px #0002; }}
.card h2 {{ font-size: 1.05em; margin: 0 0 0.3em; }}
.card img {{ display: block; background: #fff; }}
.params {{ color: #555; font-size: 0.85em; }}
.size {{ font-weight: bold; }}
.ok {{ color: #17692d; }} .bad {{ color: #a3201b; }}
.none {{ width: 320px; height: 240px; display: flex; align-items: center; justify-content: center;
  background: #eee; color: #888; }}
</style></head><body>
<h1>{summary}</h1>
{refusals}<p>Formats: {html.escape(", ".join(manifest["formats"]))}. Every variant is the base model resized
by structure-aware resizing; see manifest.json for the numbers.</p>
<div class="grid">
{chr(10).join(cards)}
</div></body></html>
"""


def _num(value):
    return f"{value:g}" if isinstance(value, float) else str(value)
