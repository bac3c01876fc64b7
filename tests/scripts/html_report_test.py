#!/usr/bin/python3
"""html_report_test.py VFSD SOURCE_DIR: experiments/analysis/html_report.py on a tiny experiment.

Runs `vfsd experiment` (two small cylinders x vfsd, membrane x two amounts), writes index.html with
the script and checks that it is well-formed (every element closed in order, html.parser), that it is
self-contained (no script, no link, every src/href a data: URI or an in-page anchor: nothing from
http(s)://), that it holds every row of cells.csv with the same fields, the summary table and the
plots as base64 PNGs. Exit 77 (skipped) without matplotlib.
"""
import base64
import copy
import csv
import json
import os
import subprocess
import sys
import tempfile
from html.parser import HTMLParser

VOID = {"area", "base", "br", "col", "embed", "hr", "img", "input", "link", "meta", "source", "track", "wbr"}


class Checker(HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.stack, self.errors, self.urls, self.tags = [], [], [], set()
        self.rows, self.row, self.cell, self.ths = {}, None, None, []
        self.doctype = False
        self.tables = []  # per open <table>: the cell count of each row
        self.ragged = []

    def handle_decl(self, decl):
        self.doctype |= decl.lower() == "doctype html"

    def handle_starttag(self, tag, attrs):
        self.tags.add(tag)
        a = dict(attrs)
        for k in ("src", "href"):
            if k in a:
                self.urls.append(a[k])
        if tag == "table":
            self.tables.append([])
        if tag == "tr":
            self.row = (a.get("data-cell"), [])
        if tag in ("td", "th"):
            self.cell = []
        if tag not in VOID:
            self.stack.append((tag, self.getpos()))

    def handle_startendtag(self, tag, attrs):
        self.handle_starttag(tag, attrs)
        if tag not in VOID:
            self.stack.pop()

    def handle_endtag(self, tag):
        if tag in VOID:
            self.errors.append(f"end tag of void element <{tag}> at {self.getpos()}")
            return
        if not self.stack or self.stack[-1][0] != tag:
            self.errors.append(f"</{tag}> at {self.getpos()} closes {self.stack[-1] if self.stack else 'nothing'}")
            return
        self.stack.pop()
        if tag in ("td", "th") and self.cell is not None and self.row is not None:
            text = "".join(self.cell)
            self.row[1].append(text)
            if tag == "th":
                self.ths.append(text)
            self.cell = None
        if tag == "table" and self.tables:
            counts = self.tables.pop()
            if len(set(counts)) > 1:
                self.ragged.append(f"table ending at {self.getpos()} has rows of {sorted(set(counts))} cells")
        if tag == "tr" and self.row is not None:
            if self.tables:
                self.tables[-1].append(len(self.row[1]))
            if self.row[0] is not None:
                self.rows[self.row[0]] = self.row[1]
            self.row = None

    def handle_data(self, data):
        if self.cell is not None:
            self.cell.append(data)


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def main(vfsd, source):
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        print("skipped: no matplotlib for", sys.executable)
        sys.exit(77)
    work = tempfile.mkdtemp(prefix="vfsd_html_report_")
    template = json.load(open(os.path.join(source, "experiments", "scenarios", "cylinder_bend90.json")))
    for name, (seg, rings) in {"small": (16, 20), "medium": (24, 30)}.items():
        s = copy.deepcopy(template)
        s["name"] = f"cylinder_{name}"
        s["mesh"] = f"builtin:cylinder?radius=1&height=4&segments={seg}&rings={rings}"
        json.dump(s, open(os.path.join(work, f"{name}.json"), "w"))
    spec = {"name": "tiny_html", "description": "Two cylinders, a <b>tag</b> & an ampersand in the text.",
            "scenarios": ["small.json", "medium.json"], "methods": ["vfsd", "membrane"], "amounts": [0.5, 1],
            "repetitions": 1, "metrics": ["volume"]}
    json.dump(spec, open(os.path.join(work, "tiny.json"), "w"))
    out = os.path.join(work, "out")
    os.mkdir(out)
    subprocess.run([vfsd, "experiment", os.path.join(work, "tiny.json"), "-o", out, "-q", "-j", "2"], check=True)
    script = os.path.join(source, "experiments", "analysis", "html_report.py")
    r = subprocess.run([sys.executable, script, out], capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"html_report.py exited {r.returncode}: {r.stderr}")
    page = open(os.path.join(out, "index.html"), encoding="utf-8").read()

    c = Checker()
    c.feed(page)
    c.close()
    if not c.doctype:
        fail("no <!DOCTYPE html>")
    if c.errors:
        fail("not well-formed: " + "; ".join(c.errors[:5]))
    if c.stack:
        fail(f"unclosed elements: {c.stack[:5]}")
    if c.ragged:
        fail("; ".join(c.ragged))
    if {"script", "link", "iframe", "object"} & c.tags:
        fail(f"external-capable elements: {sorted({'script', 'link', 'iframe', 'object'} & c.tags)}")
    if "http://" in page or "https://" in page:
        fail("the page names an http(s):// address")
    for u in c.urls:
        if not (u.startswith("data:") or u.startswith("#")):
            fail(f"src/href not self-contained: {u[:80]}")

    with open(os.path.join(out, "cells.csv"), newline="") as f:
        reader = csv.DictReader(f)
        header = reader.fieldnames
        rows = list(reader)
    if len(rows) != 8:
        fail(f"expected 8 cells, cells.csv has {len(rows)}")
    for row in rows:
        got = c.rows.get(row["id"])
        if got is None:
            fail(f"cell {row['id']} has no row in the page")
        if got != [row[k] or "" for k in header]:
            fail(f"cell {row['id']}: the page's row differs from cells.csv")
    if "cells ok / failed" not in c.ths:
        fail("the summary table (summary.md) is missing")
    if any("\\|" in t for t in c.ths):
        fail("an escaped Markdown pipe reached the page")
    if "b" in c.tags or "Two cylinders, a &lt;b&gt;tag&lt;/b&gt; &amp; an ampersand" not in page:
        fail("the spec's description (summary.md) is not on the page as escaped text")
    images = [u for u in c.urls if u.startswith("data:image/png;base64,")]
    if len(images) != 3:  # volume vs amount for each scenario, throughput vs mesh size
        fail(f"expected 3 embedded plots, found {len(images)}")
    for u in images:
        if not base64.b64decode(u.split(",", 1)[1]).startswith(b"\x89PNG\r\n\x1a\n"):
            fail("an embedded image is not a PNG")
    print(f"ok: {len(rows)} cell rows, {len(images)} plots, {len(page)} bytes")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
