"""`raymarch book`: the thesis as a web book, a static site that follows it chapter by chapter.

The text lives in `docs/book/NN-slug.md` (the project's own explanation of each section, with the
thesis's section, figure, algorithm and code numbers, and marked corrections where the thesis is
wrong); harness.web.book_text renders it. Each figure the text places (`@figure NAME`) runs live:
the figure's export (harness.export) drawn in WebGL2 by the gallery's page script, with its
knobs, the golden beside it as the fallback, and the manifest's caption. Every listing links to
the library function that implements it, on generated source pages (harness.web.book_library).
Formulas are typeset by KaTeX, copied from the pinned npm package (harness.web.katex). Under
each live figure a folded code panel edits and recompiles it (static/editor.js, with CodeMirror
from its pinned npm package, harness.web.codemirror, loaded when a panel first opens).

Every figure is numbered (harness.web.book_figure: the thesis's numbers, other views lettered),
shows only the controls its export reads, and has a fold saying how it is made. With the pages the
book writes a list of figures, back-links from each reference to its citations and a search index
(harness.web.book_pages).

The book is checked when it is written: a link to a page, a figure, a section, a reference or a
library name that does not exist is an error. Pages set `window.galleryReady` once every figure
has drawn and `window.mathReady` once the formulas are typeset.
"""

from __future__ import annotations

import functools
import html
import json
import re
import shutil
import sys
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import HarnessError
from ..figure_labels import figure_numbers
from ..files import ensure_folder, write_text_atomic
from ..manifest import Figure, load_manifest
from ..outline import Page, figure_places, load_outline
from ..paths import BOOK_SOURCE_DIR
from .assets import json_script, runner_script, static_text
from .book_extras import highlight_css, search_box
from .book_figure import FigureView, figure_html
from .book_layout import head, nav
from .book_library import SourceFile, library_sources, resolve_lib_link, write_library
from .book_pages import FIGURES_PAGE, figures_body, search_index, with_back_links
from .book_text import FIGURE_MARK, BookMarkdown, PageText
from .codemirror import FOLDER as CODEMIRROR_FOLDER
from .codemirror import copy_codemirror, editor_assets
from .gallery import FIGURE_SCRIPTS, SCRUB_SECONDS, gallery_entries, write_inspect_scripts
from .inspect_page import inspect_footer
from .katex import copy_katex

_LINK = re.compile(r'\s(?:href|src)="([^"]*)"')
_ID = re.compile(r'\sid="([^"]+)"')


def written_ids(html_text: str) -> list[str]:
    """The ids a page's HTML declares, in order (a data-id or similar attribute is not one)."""
    return _ID.findall(html_text)


@dataclass
class Book:
    pages: list[Page]
    figures: dict[str, Figure]
    sources: dict[str, SourceFile]
    views: dict[str, FigureView] = field(default_factory=dict)  # the placed figures, by name

    def page_of(self, figure: str) -> Page:
        for page in self.pages:
            if any(name == figure for name, _ in page.figures):
                return page
        raise KeyError(f"figure {figure} is not placed in the book")

    def resolve(self, scheme: str, target: str) -> tuple[str, str]:
        if scheme == "lib":
            return resolve_lib_link(target, self.sources)
        if scheme == "fig":
            page = self.page_of(target)
            view = self.views.get(target)
            return f"{page.file}#{target}", f"Figure {view.label}" if view else target
        if scheme == "knob":  # a knob of a figure: only one that the figure's export reads
            name, _, knob = target.partition("#")
            page, view = self.page_of(name), self.views.get(name)
            offered = [k.name for k in view.knobs] if view else []
            if knob not in offered:
                raise KeyError(f"knob:{target}: figure {name} offers no knob {knob!r} "
                               f"(it offers: {', '.join(offered) or 'none'})")  # fmt: skip
            return f"{page.file}#{name}--{knob}", knob
        if scheme == "sec":
            for page in self.pages:
                for s in page.sections:
                    if s.number == target:
                        return f"{page.file}#{s.anchor}", target
            raise KeyError(f"no section {target}")
        refs = next((p for p in self.pages if p.source.stem.endswith("references")), None)
        if refs is None:
            raise KeyError("no references page")
        return f"{refs.file}#{target}", target


def _figure_views(book: Book, size: tuple[int, int] | None) -> dict[str, FigureView]:
    """Every placed figure with its export (a multipass one runs every pass) and its label."""
    labels = figure_numbers(book.pages, book.figures)
    views = {}
    for page in book.pages:
        for name, _ in page.figures:
            fig = book.figures.get(name)
            if fig is None:
                raise HarnessError(
                    f"{page.source.name}: @figure {name}: no such figure in shaders/manifest.toml"
                )
            entry = gallery_entries([fig], size or fig.size)[0]
            # the shader's page: a multipass folder's Image pass (a .json shader: the library index)
            src = book.sources.get(f"{fig.shader}/image.glsl" if fig.multipass else fig.shader)
            views[name] = FigureView(fig, entry, labels[name], src.page if src else "lib/index.html")
    return views


def _figure_data(views: list[FigureView]) -> str:
    """The figures as the page script (static/figures.js) reads them, with what the book decided
    to show: the knobs the figure reads, whether it moves, its label."""
    figures = []
    for v in views:
        offered = {k.name for k in v.knobs}
        data = v.entry.as_json("assets/inspect/")
        data["knobs"] = [k for k in data["knobs"] if k["name"] in offered]
        figures.append(data | {"animated": v.animated, "label": v.label})
    data = {"scrubSeconds": SCRUB_SECONDS, "inspectFooter": inspect_footer(), "figures": figures}
    return json_script("figure-data", data)


# The book's assets/: name -> its text (the runner with its configuration in front; the
# highlighting colours from Pygments after the book's own additions).
def _assets() -> dict[str, str]:
    files = ("book.css", "no-webgl.js", "math.js", *FIGURE_SCRIPTS, "editor.js", "search.js")
    extra = {"book-extra.css": static_text("book-extra.css") + static_text("editor.css") + highlight_css()}
    return {"runner.js": runner_script()} | {name: static_text(name) for name in files} | extra


def _page_html(book: Book, page: Page, text: PageText, size: tuple[int, int] | None, body_extra: str) -> str:
    views = [book.views[name] for name, _ in page.figures]

    def figure(m: re.Match[str]) -> str:
        view = book.views[m.group(1)]
        view.made_notes = m.group(2) or ""
        return figure_html(view)

    body = FIGURE_MARK.sub(figure, text.html)
    if "<!--@made-->" in body:
        raise HarnessError(f"{page.source.name}: a `::: made` note that does not follow an @figure line")
    i = book.pages.index(page)
    prev = (
        f'<a href="{book.pages[i - 1].file}">&larr; {html.escape(book.pages[i - 1].title)}</a>'
        if i
        else "<span></span>"
    )
    nxt = (f'<a href="{book.pages[i + 1].file}">{html.escape(book.pages[i + 1].title)} &rarr;</a>'
           if i + 1 < len(book.pages) else "<span></span>")  # fmt: skip
    scripts = '<script src="assets/no-webgl.js"></script>'
    if views:
        scripts += _figure_data(views)
        scripts += '<script src="assets/runner.js"></script>' + "".join(
            f'<script src="assets/{name}"></script>' for name in FIGURE_SCRIPTS
        )
        scripts += json_script("editor-data", editor_assets()) + '<script src="assets/editor.js"></script>'
    else:
        scripts += "<script>window.galleryReady = true;</script>"
    scripts += '<script src="katex/katex.min.js"></script><script src="assets/math.js"></script>'
    return _frame(
        book, page.title, page.file, body + body_extra + f'<div class="pager">{prev}{nxt}</div>', scripts
    )


def _head(title: str, prefix: str = "") -> str:
    """The layout's head, with the stylesheet of the book's own parts (listings, folds, search)."""
    return head(title, prefix).replace(
        "</head>", f"<link rel='stylesheet' href='{prefix}assets/book-extra.css'></head>"
    )


def _frame(book: Book, title: str, file: str | None, main: str, scripts: str) -> str:
    search = '<script src="assets/search-index.js"></script><script src="assets/search.js"></script>'
    return (
        f"{_head(title + ' - Ray marching')}<body>{nav(book.pages, file)}<main>{search_box()}{main}</main>"
        f"{scripts}{search}</body></html>\n"
    )


def _index_extra(book: Book, texts: dict[str, PageText]) -> str:
    """The contents, every correction and every listing, for the index page."""
    rows = []
    for page in book.pages[1:]:
        for anchor, title in texts[page.file].corrections:
            where = html.escape(page.title)
            rows.append(f'<li><a href="{page.file}#{anchor}">{html.escape(title)}</a> ({where})</li>')
    listings = [
        f'<li><a href="{page.file}#{lst.anchor}">{html.escape(lst.title)}</a>: '
        + ", ".join(f'<a href="{h}"><code>{html.escape(label)}</code></a>' for h, label in lst.impls)
        + "</li>"
        for page in book.pages
        for lst in texts[page.file].listings
    ]
    return (
        f'<h2 id="corrections">Corrections to the thesis</h2><ol>{"".join(rows)}</ol>'
        f'<h2 id="listings">Algorithms and code listings</h2><ul>{"".join(listings)}</ul>'
    )


def check_links(out_dir: Path) -> None:
    """Every local href/src of every page names a file that exists, and an anchor that it has; no
    page uses an id twice."""
    root = out_dir.resolve()
    pages = {p: p.read_text(encoding="utf-8") for p in sorted(root.rglob("*.html"))}
    ids: dict[Path, set[str]] = {}
    broken = []
    for p, text in pages.items():
        found = written_ids(text)
        ids[p] = set(found)
        broken += [
            f"{p.relative_to(root)}: id {i} used twice" for i in sorted(set(found)) if found.count(i) > 1
        ]

    @functools.cache  # pages share most links: each target is resolved and looked for once
    def existing(folder: Path, path: str) -> Path | None:
        target = (folder / path).resolve()
        return target if target.is_file() else None

    for p, text in pages.items():
        for link in _LINK.findall(text):
            if not link or re.match(r"^[a-z]+:", link):
                continue  # data:, https:, mailto:
            path, _, anchor = html.unescape(link).partition("#")
            target = existing(p.parent, path) if path else p
            if target is None or (anchor and target.suffix == ".html" and anchor not in ids.get(target, ())):
                broken.append(f"{p.relative_to(root)}: {link}")
    if broken:
        raise HarnessError(f"the book has {len(broken)} broken links or ids, first: {'; '.join(broken[:5])}")


def write_book(
    out_dir: Path, size: tuple[int, int] | None = None, source_dir: Path = BOOK_SOURCE_DIR
) -> Path:
    """Write the book into `out_dir` (figures at `size`, default each figure's own); return its
    index page."""
    out_dir = ensure_folder(out_dir)
    book = Book(load_outline(source_dir), {f.name: f for f in load_manifest()}, library_sources())
    figure_places(book.pages)  # a figure placed twice is an error
    book.views = _figure_views(book, size)
    unplaced = [n for n in book.figures if n not in figure_places(book.pages)]
    if unplaced:
        print(f"raymarch book: figures not placed in the book: {', '.join(unplaced)}", file=sys.stderr)
    md = BookMarkdown(book.resolve)
    texts = {p.file: md.render(p.source.read_text(encoding="utf-8"), p.source.name) for p in book.pages}
    for fig in book.figures.values():
        if fig.golden_path.is_file():
            (out_dir / "golden").mkdir(parents=True, exist_ok=True)
            shutil.copyfile(fig.golden_path, out_dir / "golden" / f"{fig.name}.png")
    for name, text in _assets().items():
        write_text_atomic(out_dir / "assets" / name, text)
    write_inspect_scripts(out_dir / "assets" / "inspect", [v.entry for v in book.views.values()])
    texts = with_back_links(book, texts)
    index_js, index_entries = search_index(book, texts)
    write_text_atomic(out_dir / "assets" / "search-index.js", index_js)
    write_text_atomic(out_dir / "assets" / "search-index.json", json.dumps(index_entries, indent=1) + "\n")
    ready = "<script>window.galleryReady = true; window.mathReady = true;</script>"
    write_text_atomic(
        out_dir / FIGURES_PAGE, _frame(book, "List of figures", None, figures_body(book), ready)
    )
    copy_katex(out_dir / "katex")
    copy_codemirror(out_dir / CODEMIRROR_FOLDER)
    for page in book.pages:
        extra = _index_extra(book, texts) if page.file == "index.html" else ""
        write_text_atomic(out_dir / page.file, _page_html(book, page, texts[page.file], size, extra))
    citations = [
        (href, lst.title, f"{page.file}#{lst.anchor}")
        for page in book.pages
        for lst in texts[page.file].listings
        for href, _ in lst.impls
    ]
    lib_head, lib_nav = _head("The library - Ray marching", "../"), nav(book.pages, None, "../")
    write_library(out_dir, book.sources, lib_head, lib_nav, citations)
    check_links(out_dir)
    return out_dir / "index.html"
