#!/usr/bin/python3
"""html_report.py REPORT_DIR [-o FILE]: one self-contained HTML page for an experiment's folder.

REPORT_DIR is what `vfsd experiment SPEC -o REPORT_DIR` or `vfsd compare ... -o REPORT_DIR` wrote
(cells.csv, cells/*.json, summary.md and the spec's reports table1.md / scaling.md). The page
(REPORT_DIR/index.html by default, written atomically: a temporary file renamed over it) holds
  - the Markdown reports (summary.md first, then table1.md, scaling.md and any other *.md) as HTML,
  - the plots of paper_figures/plots.py, drawn by its own figure functions from cells.csv and
    embedded as base64 PNG data URIs: |volume change| versus amount per method for each scenario
    with at least two amounts, and vertices per second versus mesh size (the largest amount of each
    scenario x method) when the cells have at least two vertex counts,
  - every row of cells.csv in one table (a row per cell, `data-cell` = the cell id).
No JavaScript, no external stylesheet, image or font: the file opens anywhere, offline.
Needs /usr/bin/python3 with matplotlib (python3-matplotlib). docs/design.md "Experiment reports".
Exit status: 0 written, 2 bad input (a one-line message naming the file).
"""
import argparse
import base64
import csv
import html
import io
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "paper_figures"))
import plots  # noqa: E402  (paper_figures/plots.py: the figure functions)

REPORT_ORDER = ("summary.md", "table1.md", "scaling.md")

STYLE = """
body { font-family: sans-serif; margin: 1.5em auto; max-width: 80em; padding: 0 1em; color: #222; }
table { border-collapse: collapse; margin: 0.8em 0; font-size: 0.85em; }
th, td { border: 1px solid #bbb; padding: 0.2em 0.5em; text-align: left; vertical-align: top; }
th { background: #eee; }
tr.failed td { background: #fde8e8; }
div.scroll { overflow-x: auto; }
figure { display: inline-block; margin: 0.5em; }
img { max-width: 100%; }
code { background: #f3f3f3; padding: 0 0.2em; }
"""


def inline(text):
    """Markdown inline markup of the reports (`code`, **bold**) on escaped text."""
    out = html.escape(text, quote=False)
    out = re.sub(r"`([^`]+)`", r"<code>\1</code>", out)
    return re.sub(r"\*\*([^*]+)\*\*", r"<strong>\1</strong>", out)


def table_cells(line):
    s = line.strip()
    if s.startswith("|"):
        s = s[1:]
    if s.endswith("|") and not s.endswith("\\|"):
        s = s[:-1]
    # "\|" is a literal pipe inside a cell (summary titles such as "max \|ΔV/V\| %").
    return [c.strip().replace("\\|", "|") for c in re.split(r"(?<!\\)\|", s)]


def markdown_to_html(text):
    """The Markdown the runner writes: headings, paragraphs, pipe tables (reports.cpp), HTML comments."""
    out, para, lines = [], [], text.splitlines()

    def flush():
        if para:
            out.append("<p>" + inline(" ".join(para)) + "</p>")
            para.clear()

    i = 0
    while i < len(lines):
        line = lines[i]
        s = line.strip()
        if not s or (s.startswith("<!--") and s.endswith("-->")):
            flush()
        elif s.startswith("#"):
            flush()
            level = min(len(s) - len(s.lstrip("#")) + 1, 6)  # the page title is the only <h1>
            out.append(f"<h{level}>{inline(s.lstrip('#').strip())}</h{level}>")
        elif s.startswith("|"):
            flush()
            block = []
            while i < len(lines) and lines[i].strip().startswith("|"):
                block.append(lines[i])
                i += 1
            i -= 1
            rows = [table_cells(b) for b in block]
            separator = len(rows) > 1 and all(re.fullmatch(r":?-+:?", c) for c in rows[1] if c)
            head, body = (rows[0], rows[2:]) if separator else (None, rows)
            t = ['<div class="scroll"><table>']
            if head:
                t.append("<tr>" + "".join(f"<th>{inline(c)}</th>" for c in head) + "</tr>")
            for r in body:
                t.append("<tr>" + "".join(f"<td>{inline(c)}</td>" for c in r) + "</tr>")
            t.append("</table></div>")
            out.append("\n".join(t))
        else:
            para.append(s)
        i += 1
    flush()
    return "\n".join(out)


def number(text):
    try:
        v = float(text)
    except (TypeError, ValueError):
        return None
    return v if v == v and abs(v) != float("inf") else None


def png_data_uri(fig):
    buf = io.BytesIO()
    fig.tight_layout()
    fig.savefig(buf, format="png")
    plots.plt.close(fig)
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode("ascii")


def figures(rows):
    """(title, data URI) for each plot the cells allow (module docstring)."""
    ok = [r for r in rows if r.get("status") == "ok"]
    out = []
    by_scenario = {}
    for r in ok:
        a, dv = number(r.get("amount")), number(r.get("volume_change_pct"))
        if a is not None and dv is not None:
            by_scenario.setdefault(r["scenario"], {}).setdefault(r["method"], []).append((a, abs(dv)))
    for scenario, series in sorted(by_scenario.items()):
        if len({a for pts in series.values() for a, _ in pts}) < 2:
            continue
        title = f"Volume change vs amount: {scenario}"
        out.append((title, png_data_uri(plots.volume_figure(series, title + " (measured here)", "amount λ"))))
    largest = {}
    for r in ok:
        a = number(r.get("amount"))
        key = (r["scenario"], r["method"])
        if a is not None and (key not in largest or a > largest[key][0]):
            largest[key] = (a, r)
    series = {}
    for (_, method), (_, r) in largest.items():
        v, ms = number(r.get("vertices")), number(r.get("deform_ms_median"))
        if v and ms and ms > 0:
            name = method + ("-glsl" if r.get("backend") == "glsl" and method == "vfsd" else "")
            series.setdefault(name, []).append((v, v / (ms / 1000.0)))
    if len({v for pts in series.values() for v, _ in pts}) >= 2:
        title = "Throughput vs mesh size"
        out.append((title, png_data_uri(plots.throughput_figure(series, title + " (measured here)"))))
    return out


def page(report_dir, header, rows, reports, figs):
    name = os.path.basename(os.path.normpath(os.path.abspath(report_dir)))
    for text in reports.values():  # the summary's "# NAME: summary" names the experiment
        m = re.match(r"#\s*(.+?):\s*summary", text)
        if m:
            name = m.group(1)
            break
    h = ["<!DOCTYPE html>", '<html lang="en">', "<head>", '<meta charset="utf-8">',
         f"<title>{html.escape(name)}: experiment report</title>", f"<style>{STYLE}</style>", "</head>", "<body>",
         f"<h1>{html.escape(name)}: experiment report</h1>",
         f"<p>{len(rows)} cells ({sum(r.get('status') == 'ok' for r in rows)} ok) from "
         f"<code>{html.escape(os.path.join(report_dir, 'cells.csv'))}</code>.</p>"]
    for fname, text in reports.items():
        h.append(f'<section id="{html.escape(fname)}">')
        h.append(markdown_to_html(text))
        h.append("</section>")
    if figs:
        h.append('<section id="plots"><h2>Plots</h2>')
        for title, uri in figs:
            h.append(f'<figure><img src="{uri}" alt="{html.escape(title)}"><figcaption>{html.escape(title)}'
                     "</figcaption></figure>")
        h.append("</section>")
    h.append('<section id="cells"><h2>Cells</h2><p>Every row of <code>cells.csv</code>, in cell order.</p>')
    h.append('<div class="scroll"><table>')
    h.append("<tr>" + "".join(f"<th>{html.escape(c)}</th>" for c in header) + "</tr>")
    for r in rows:
        cls = "" if r.get("status") == "ok" else ' class="failed"'
        h.append(f'<tr data-cell="{html.escape(r.get("id", ""))}"{cls}>' +
                 "".join(f"<td>{html.escape(r.get(c) or '')}</td>" for c in header) + "</tr>")
    h += ["</table></div></section>", "</body>", "</html>"]
    return "\n".join(h) + "\n"


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("report_dir")
    ap.add_argument("-o", "--output", help="the page (default REPORT_DIR/index.html)")
    args = ap.parse_args(argv)
    csv_path = os.path.join(args.report_dir, "cells.csv")
    if not os.path.isfile(csv_path):
        print(f"html_report.py: {csv_path}: not found (is {args.report_dir} an experiment's folder?)", file=sys.stderr)
        return 2
    with open(csv_path, newline="") as f:
        reader = csv.DictReader(f)
        header = reader.fieldnames or []
        rows = list(reader)
    if "id" not in header or "status" not in header:
        print(f"html_report.py: {csv_path}: no 'id'/'status' columns (not a vfsd cells.csv)", file=sys.stderr)
        return 2
    md = sorted(f for f in os.listdir(args.report_dir) if f.endswith(".md"))
    ordered = [f for f in REPORT_ORDER if f in md] + [f for f in md if f not in REPORT_ORDER]
    reports = {}
    for f in ordered:
        with open(os.path.join(args.report_dir, f), encoding="utf-8") as fh:
            reports[f] = fh.read()
    text = page(args.report_dir, header, rows, reports, figures(rows))
    out = args.output or os.path.join(args.report_dir, "index.html")
    tmp = out + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, out)
    print(f"{out}: {len(rows)} cells, {len(reports)} reports, {text.count('<img ')} plots")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
