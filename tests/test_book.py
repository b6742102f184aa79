"""The web book (`raymarch book`): every section of the thesis, every figure placed once and live,
the corrections marked, every listing linked to the library, every link resolving; and in headless
Chromium (marked browser): every page draws its canvases, typesets its formulas, and logs nothing.

One book is built for the module at a small figure size (96x54) so the browser test stays short."""

from __future__ import annotations

import functools
import html
import json
import re
from pathlib import Path
from urllib.parse import urlparse

import pytest

from harness.chapters.figures import thesis_groups, write_index
from harness.cli import main
from harness.errors import HarnessError
from harness.manifest import load_manifest
from harness.outline import figure_places, load_outline
from harness.paths import REPO_ROOT
from harness.web.book import check_links, write_book, written_ids

# The thesis's table of contents: every numbered heading it has, in order.
THESIS_SECTIONS = (
    "1 1.1 1.2 1.3 2 2.1 2.2 2.3 2.4 3 3.1 3.1.1 3.1.2 3.2 3.3 3.3.1 3.3.2 3.3.3 3.3.4 4 4.1 4.2 4.3 5 5.1"
).split()
# Its algorithms and code listings.
LISTINGS = [f"Algorithm {i}" for i in range(1, 5)] + [f"Code {i}" for i in range(1, 8)]
# The errors of the thesis that the book must mark: (page stem, words in a correction's title).
CORRECTIONS = [
    ("02-ray-tracing-vs-ray-marching", "Algorithm 3"),
    ("03-signed-distance-functions", "Code 7"),
    ("03-signed-distance-functions", "Code 4"),
    ("03-signed-distance-functions", "Code 6"),
    ("04-clouds", "Algorithm 4"),
    ("04-clouds", "4.2 is empty"),
    ("04-clouds", "4.3 is empty"),
    ("01-introduction", "1.3 is unwritten"),
]
SIZE = (96, 54)  # tests/conftest.py's book


# The book itself (`book`, written at SIZE) and `served_book` come from tests/conftest.py: one
# build for this module and tests/test_browser_book.py.


def read(path: Path) -> str:
    return path.read_text(encoding="utf-8")


def test_the_book_has_every_section_of_the_thesis_in_order():
    numbers = [s.number for page in load_outline() for s in page.sections if s.number]
    assert numbers == THESIS_SECTIONS


def test_every_figure_is_placed_once_in_the_thesis_order(book):
    places = figure_places(load_outline())
    manifest = load_manifest()
    assert sorted(places) == sorted(f.name for f in manifest)
    numbered = [f.figure for f in sorted(manifest, key=lambda f: list(places).index(f.name)) if f.figure]
    assert numbered == list(range(1, 20))  # Figures 1-19, each once, where the thesis puts them
    for fig in manifest:
        page = read(book / places[fig.name][0].file)
        block = page.split(f' id="{fig.name}">', 1)[1].split("</figure>")[0]  # the figure's element
        assert re.search(rf'<canvas id="{fig.name}--canvas"[^>]* width="{SIZE[0]}" height="{SIZE[1]}"', block)
        if fig.multipass:  # its scrubber counts frames, up to the figure's own
            assert re.search(rf'id="{fig.name}--time" min="0" max="\d+" step="1" value="{fig.frame}"', block)
        assert f'src="golden/{fig.name}.png"' in page and (book / "golden" / f"{fig.name}.png").is_file()
        assert html.escape(fig.caption) in page


def corrections(page_html: str) -> list[str]:
    return re.findall(r'<aside class="correction"[^>]*><p class="aside-title">(.*?)</p>', page_html)


def test_the_thesis_errors_are_marked(book):
    for stem, words in CORRECTIONS:
        titles = corrections(read(book / f"{stem}.html"))
        assert any(words.lower() in t.lower() for t in titles), (stem, words, titles)
    index = read(book / "index.html")
    total = sum(len(corrections(read(p))) for p in book.glob("[0-9]*.html"))
    assert total >= 10 and index.count('<li><a href="0') >= total  # each listed on the index


def test_the_empty_sections_are_written_out(book):
    page = read(book / "04-clouds.html")
    for start, end in (('id="sec-4-2"', 'id="sec-4-3"'), ('id="sec-4-3"', 'class="pager"')):
        section = page[page.index(start) : page.index(end)]
        words = len(re.sub(r"<[^>]+>", " ", section).split())
        assert words > 600, (start, words)
        assert section.count('class="math') >= 2  # with its formulas


def test_every_listing_links_to_the_library(book):
    pages = "".join(read(p) for p in book.glob("[0-9]*.html"))
    for name in LISTINGS:
        m = re.search(rf'<figure class="listing" id="[^"]+"><figcaption><b>{name}:.*?</figcaption>', pages)
        assert m, name
        assert re.search(r'href="lib/[^"]+\.glsl\.html#\w+"', m.group(0)), name


def test_library_pages_anchor_every_definition(book):
    page = read(book / "lib" / "common-march.glsl.html")
    source = (REPO_ROOT / "common" / "march.glsl").read_text().splitlines()
    n = next(i for i, x in enumerate(source, 1) if x.startswith("MarchResult sphereTraceImpl("))
    assert f'<span class="ln" id="L{n}"><a href="#L{n}">{n}</a></span><span id="sphereTraceImpl"' in page
    # an overload by its parameter types
    sdf3d = read(book / "lib" / "common-sdf3d.glsl.html")
    assert re.search(r'id="sdBox--vec4-vec4"( class="src")?>(</a>)?float sdBox\(vec4 p', sdf3d)
    # and names the listing it implements, linked back into the book
    assert re.search(
        r'href="#sphereTraceImpl".*? implements <a href="\.\./02-[^"]+#algorithm-3">Algorithm 3', page
    )


def test_links_resolve_and_broken_ones_fail(book, tmp_path):
    check_links(book)  # the build checked it too; this keeps the check honest
    (tmp_path / "a.html").write_text('<p id="x"><a href="b.html">b</a> <a href="#x">x</a></p>')
    (tmp_path / "b.html").write_text('<a href="a.html#x">a</a> <a href="https://example.org/">out</a>')
    check_links(tmp_path)
    (tmp_path / "c.html").write_text('<a href="a.html#missing">gone</a>')
    with pytest.raises(HarnessError, match=r"c\.html: a\.html#missing"):
        check_links(tmp_path)
    (tmp_path / "c.html").write_text('<p id="twice"></p><p id="twice"></p>')
    with pytest.raises(HarnessError, match=r"c\.html: id twice used twice"):
        check_links(tmp_path)


@pytest.mark.parametrize(
    "text, message",
    [
        ("# 1 A\n\n[x](lib:common/march.glsl#noSuchMarcher)\n", r"01-a\.md: common/march\.glsl defines no"),
        ("# 1 A\n\n@figure fig-99-missing\n", r"01-a\.md: @figure fig-99-missing"),
        ("# 1 A\n\n[x](sec:9.9)\n", r"01-a\.md: no section 9\.9"),
        ('# 1 A\n\n```glsl title="Code 9: x"\nx\n```\n', r"names no impl"),
    ],
)
def test_a_bad_reference_in_the_text_is_an_error(tmp_path, text, message):
    (tmp_path / "src").mkdir()
    (tmp_path / "src" / "01-a.md").write_text(text)
    with pytest.raises(HarnessError, match=message):
        write_book(tmp_path / "out", source_dir=tmp_path / "src")


def test_the_figures_index_follows_the_thesis_and_links_into_the_book(book, tmp_path):
    groups = thesis_groups(load_manifest())
    assert [g[0] for g in groups][:3] == ["1 Introduction", "2.2 Tracing the ray", "2.3 Marching the ray"]
    assert all(g[1] for g in groups)  # every figure has its section in the book
    page = read(write_index(tmp_path / "figures", load_manifest()))
    links = re.findall(r'href="\.\./book/([^"#]+)#?([^"]*)"', page)
    assert len(links) >= len(load_manifest()) + len(groups)
    for file, anchor in links:
        assert (book / file).is_file() and (not anchor or f'id="{anchor}"' in read(book / file)), file


def test_the_figures_index_labels_every_figure_as_the_book_does_and_styles_from_a_file(book, tmp_path):
    index = write_index(tmp_path / "figures", load_manifest())
    page = read(index)
    captions = dict(re.findall(r'<figure id="([^"]+)">.*?<figcaption><b>([^<]+)\.</b>', page, re.S))
    in_book = {name: "Figure " + re.search(r'data-figure="(\w+)"', f'<figure class="live" {block}').group(1)
               for name, (_, block) in figure_blocks_with_attributes(book).items()}  # fmt: skip
    assert captions == in_book and captions["ch02-step-cap-detail"] == "Figure 4a"
    assert "Further view" not in page and "<style" not in page
    sheet = re.search(r"<link rel='stylesheet' href='([^']+)'>", page).group(1)
    assert "figure {" in read(index.parent / sheet)


def figure_blocks_with_attributes(book: Path) -> dict[str, tuple[str, str]]:
    """Every live figure's opening tag's attributes, by name."""
    out = {}
    for p in sorted(book.glob("*.html")):
        for m in re.finditer(r'<figure class="live" ([^>]*?) id="([^"]+)">', read(p)):
            out[m.group(2)] = (p.name, m.group(1))
    return out


def test_a_knob_with_a_range_is_a_labelled_slider_a_toggle_a_checkbox_others_a_number(book):
    blocks = figure_blocks(book)
    _, fig4 = blocks["fig-04-unlit-sphere"]
    slider = re.search(r'<label class="knob slider">(.*?)</label>', fig4, re.S).group(1)
    assert "MAX_MARCH_STEPS" in slider and "the thesis&#x27;s step cap" in slider
    assert re.search(r'<input type="range" id="fig-04-unlit-sphere--MAX_MARCH_STEPS" min="10" max="1000" '
                     r'step="10" value="150">', slider)  # fmt: skip
    assert '<span class="knob-min">10</span>' in slider and '<span class="knob-max">1000</span>' in slider
    assert 'id="fig-04-unlit-sphere--MAX_MARCH_STEPS--shown">150</output>' in slider
    _, chick = blocks["fig-05-chick"]
    assert re.search(r'<label class="knob number"><span class="knob-name">NORMAL_EPSILON</span>.*?'
                     r'<input type="number" id="fig-05-chick--NORMAL_EPSILON"', chick)  # fmt: skip
    toggles = [
        m.group(0)
        for _, b in blocks.values()
        for m in re.finditer(r'<label class="knob toggle">.*?</label>', b)
    ]
    assert toggles and all('type="checkbox"' in t for t in toggles)
    _, multipass = blocks["ch04-temporal-clouds"]  # a multipass figure's knobs: the same controls
    assert re.search(
        r'<input type="range" id="ch04-temporal-clouds--SEGMENTS" min="1" max="16" step="1"', multipass
    )


def test_only_figures_that_read_imouse_offer_a_drag_and_only_marched_ones_a_click(book):
    blocks = figure_blocks(book)
    data = {}
    for p in sorted(book.glob("*.html")):
        m = re.search(r'<script type="application/json" id="figure-data">(.*?)</script>', read(p), re.S)
        data |= {f["name"]: f for f in json.loads(m.group(1))["figures"]} if m else {}

    def hint(name: str) -> str:
        m = re.search(rf'<span class="drag-hint" id="{name}--hint">([^<]*)</span>', blocks[name][1])
        return m.group(1) if m else ""

    assert hint("fig-04-unlit-sphere") == "drag to orbit; click a pixel to see its ray"
    assert hint("fig-02-fixed-step-and-sphere-tracing") == "drag to move the ray"  # 2D: nothing marches
    # the temporal clouds (multipass) turn their view, and their Buffer A's volume march is inspected
    assert hint("ch04-temporal-clouds") == "drag to look around; click a pixel to see its ray"
    assert hint("ch07-noise-octaves") == ""  # a plot of chapter 07: no march, no drag
    assert hint("ch01-traced-spheres") == "drag to orbit"  # Code 1 orbits inline; it marches nothing
    assert hint("fig-06-plain-colored-circle") == "" and "mouse" not in data["fig-06-plain-colored-circle"]
    for name, fig in data.items():
        assert fig.get("mouse", False) == ("drag" in hint(name)), name
        assert ("inspect" in fig) == ("click" in hint(name)), name
        if "inspect" in fig:
            script = read(book / fig["inspect"])
            assert script.startswith(f'stInspectLoaded("{name}", ')
            assert ("volumeInspectSample" in script) == name.startswith(
                ("ch04-temporal", "fig-01", "ch07")
            ), name
            assert "rayInspectSample" in script or "volumeInspectSample" in script


def test_the_book_command(tmp_path, capsys):
    assert main(["book", "-o", str(tmp_path / "b"), "--size", "32", "18"]) == 0
    assert (tmp_path / "b" / "index.html").is_file() and "index.html" in capsys.readouterr().out


PAGE_STATE = """() => ({
  canvases: [...document.querySelectorAll('figure.live canvas')].map((c) => {
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let opaque = 0; const colours = new Set();
    for (let i = 0; i < d.length; i += 4) {
      if (d[i + 3] === 255) opaque++;
      colours.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
    }
    return {id: c.id, opaque: opaque / (d.length / 4), colours: colours.size};
  }),
  math: document.querySelectorAll('.math').length,
  typeset: [...document.querySelectorAll('.math')].filter((e) => e.querySelector('.katex')).length,
  mathErrors: document.querySelectorAll('.math-error, .katex-error').length,
  links: [...document.querySelectorAll('a[href], img[src], script[src], link[href]')]
           .map((e) => e.href || e.src),
  ids: [...document.querySelectorAll('[id]')].map((e) => e.id),
  galleryErrors: window.galleryErrors || [],
})"""
# Book pages say when every figure has drawn and every formula is typeset; library pages are static.
READY = "!document.querySelector('script') || (window.galleryReady === true && window.mathReady === true)"
DRAW_ALL = "() => window.stFigures ? window.stFigures.drawAll() : null"
# Chromium's own note on SwiftShader, where copying the shared WebGL canvas into each figure's 2D
# canvas is a read-back: a driver performance message, not the page's.
DRIVER_NOTE = re.compile(r"GL Driver Message \(OpenGL, Performance, .*\): GPU stall due to ReadPixels")


# The book's chapter pages, each a test of its own (xdist spreads them over its workers); the
# other pages (the library's, the figures list, ...) are one more.
CHAPTER_PAGES = [page.file for page in load_outline()]


def _page_in_chromium(browser, served_book: str, file: str) -> dict:
    page, messages = browser.open(served_book + file)
    try:
        return _loaded_page_state(page, messages, file)
    finally:
        page.close()


def _loaded_page_state(page, messages: list[str], file: str, first_message: int = 0) -> dict:
    """The state of the page just opened at `file`, once ready; its messages from `first_message` on."""
    try:
        page.wait_for_function(READY, timeout=120_000)
    except Exception as exc:
        raise AssertionError(f"{file} never became ready: {messages[first_message:][:5]}") from exc
    page.evaluate(DRAW_ALL)  # the figures out of view too (they compile when scrolled to)
    state = page.evaluate(PAGE_STATE)
    noise = [m for m in messages[first_message:] if not DRIVER_NOTE.search(m)]
    assert noise == [] and state["galleryErrors"] == [], (file, noise, state["galleryErrors"])
    for c in state["canvases"]:
        assert c["opaque"] == 1.0 and c["colours"] > 1, (file, c)  # drawn, not one flat colour
    assert state["typeset"] == state["math"] and state["mathErrors"] == 0, file
    return state


@functools.cache  # a page's links point into a few other pages, hundreds of times
def _written_ids(path: Path) -> frozenset[str]:
    return frozenset(written_ids(read(path)))


def _check_links(book: Path, served_book: str, file: str, state: dict) -> int:
    """Every local link of the page (as Chromium resolved it) names a file of the book, and an
    anchor that the target has (its own ids as Chromium saw them, another page's as written)."""
    origin = urlparse(served_book)
    checked = 0
    for link in state["links"]:
        url = urlparse(link)
        if url.scheme in ("data", "https", "http") and url.netloc != origin.netloc:
            continue  # data: icons and the references' outside links
        target = url.path.lstrip("/")
        assert (book / target).is_file(), (file, link)
        if url.fragment:
            ids = set(state["ids"]) if target == file else _written_ids(book / target)
            assert url.fragment in ids, (file, link)
        checked += 1
    return checked


@pytest.mark.browser
@pytest.mark.parametrize("file", CHAPTER_PAGES)
def test_each_chapter_page_draws_typesets_and_links_in_chromium(book, served_book, browser, file):
    state = _page_in_chromium(browser, served_book, file)
    placed = next(page for page in load_outline() if page.file == file).figures
    drawn = [c["id"].removesuffix("--canvas") for c in state["canvases"]]
    assert sorted(drawn) == sorted(name for name, _ in placed), file  # each placed figure, live
    assert _check_links(book, served_book, file, state) > 20


OTHER_PAGE_SHARES = 3  # the other pages (some 30 library pages) in three tests, for xdist to spread


@pytest.mark.browser
@pytest.mark.parametrize("share", range(OTHER_PAGE_SHARES))
def test_every_other_page_loads_and_links_in_chromium(book, served_book, browser, share):
    files = sorted(p.relative_to(book).as_posix() for p in book.rglob("*.html"))
    others = [f for f in files if f not in CHAPTER_PAGES]
    assert len(others) > 10 and set(CHAPTER_PAGES) <= set(files)
    checked = 0
    mine = others[share::OTHER_PAGE_SHARES]
    # One tab that goes from page to page, as a reader's does (a page of its own each, a browser
    # context and renderer each, cost more than twice the CPU); each page's messages are its own.
    page, messages = browser.open(served_book + mine[0])
    try:
        for i, file in enumerate(mine):
            first_message = len(messages)
            if i:
                page.goto(served_book + file)
            state = _loaded_page_state(page, messages, file, 0 if i == 0 else first_message)
            assert state["canvases"] == [], file  # the figures live on the chapter pages only
            checked += _check_links(book, served_book, file, state)
    finally:
        page.close()
    assert checked > 100


NO_WEBGL2 = """(() => {
  const get = HTMLCanvasElement.prototype.getContext;
  HTMLCanvasElement.prototype.getContext = function (kind, ...rest) {
    return kind === 'webgl2' ? null : get.call(this, kind, ...rest);
  };
})();"""


@pytest.mark.browser
def test_without_webgl2_the_goldens_stand_in(book, served_book, browser):
    page, messages = browser.open(served_book + "02-ray-tracing-vs-ray-marching.html", NO_WEBGL2)
    try:
        page.wait_for_function(READY, timeout=60_000)
        state = page.evaluate("""() => ({
          noWebgl: document.body.classList.contains('no-webgl'),
          canvases: [...document.querySelectorAll('figure.live canvas')].map((c) => c.offsetWidth),
          goldens: [...document.querySelectorAll('figure.live .golden img')]
                     .map((i) => i.complete && i.naturalWidth > 0 && i.offsetWidth > 0),
        })""")
    finally:
        page.close()
    assert state["noWebgl"] and messages == []
    assert state["canvases"] and set(state["canvases"]) == {0}  # hidden
    assert state["goldens"] and all(state["goldens"])  # shown, and loaded


# --- A book that reads as one: numbers, captions true to their pictures, folds, references, search


def figure_blocks(book: Path) -> dict[str, tuple[str, str]]:
    """Every live figure's element, by name: (page file, the element's HTML)."""
    out = {}
    for p in sorted(book.glob("*.html")):
        for m in re.finditer(r'<figure class="live"[^>]*? id="([^"]+)">(.*?)</figure>', read(p), re.S):
            out[m.group(1)] = (p.name, m.group(2))
    return out


def test_every_figure_has_its_own_number_and_extra_views_are_lettered(book):
    blocks = figure_blocks(book)
    manifest = {f.name: f for f in load_manifest()}
    assert sorted(blocks) == sorted(manifest)
    labels = {}
    for name, (_, block) in blocks.items():
        m = re.search(r"<figcaption><b>Figure (\w+)\.</b>", block)
        assert m, (name, "no numbered caption")
        labels[name] = m.group(1)
    assert len(set(labels.values())) == len(labels)  # unique
    for name, label in labels.items():
        fig = manifest[name]
        assert label == str(fig.figure) if fig.figure else re.fullmatch(r"\d+[a-z]+", label), (name, label)
    # lettered after the figure they vary: Figure 4's close-up is 4a, the chick's views 5a-5c
    assert labels["ch02-step-cap-detail"] == "4a" and labels["ch08-chick-no-effects"] == "5a"
    assert labels["ch07-noise-octaves"].startswith("1")  # chapter 4's views vary Figure 1
    pages = "".join(read(p) for p in book.glob("*.html"))
    assert "Further view" not in pages


def test_a_fig_link_written_figure_gets_the_label(book):
    # [Figure](fig:NAME) in the text becomes the figure's own label
    page = read(book / "02-ray-tracing-vs-ray-marching.html")
    assert re.search(
        r'<a href="02-ray-tracing-vs-ray-marching\.html#ch01-traced-spheres">Figure 1a</a>', page
    )


def _zoom_values(code: str) -> set[float]:
    """Every *_ZOOM the export defines: `#define X_ZOOM 5.0` or `const float X_ZOOM = 3.0;`."""
    found = re.findall(r"#define\s+\w*ZOOM\s+([-\d.]+)|const\s+float\s+\w*ZOOM\s*=\s*([-\d.]+)", code)
    return {float(a or b) for a, b in found}


def test_a_caption_s_magnification_is_the_one_its_shader_draws():
    from harness.web.gallery import gallery_entries

    checked = 0
    for fig in load_manifest():
        factors = {float(x) for x in re.findall(r"\b(\d+(?:\.\d+)?)x\b", fig.caption)}
        if not factors or fig.multipass:
            continue
        zooms = _zoom_values(gallery_entries([fig])[0].code)
        assert factors <= zooms, (fig.name, factors, zooms)
        checked += 1
    assert checked >= 4  # Figure 2's inset, Figure 4's insets, its close-up, Figure 19's inset


def test_figures_show_only_the_controls_they_read(book):
    from harness.glsl.lines import strip_comments
    from harness.web.book_figure import only_sets_unread_fields, reads_time
    from harness.web.gallery import gallery_entries

    blocks = figure_blocks(book)
    static = 0
    for fig in load_manifest():
        _, block = blocks[fig.name]
        entry = gallery_entries([fig], SIZE)[0]
        controls = re.search(r'<div class="controls"( hidden)?>', block)
        assert controls, fig.name
        assert (controls.group(1) is None) == reads_time(entry), fig.name  # time only where read
        static += controls.group(1) is not None
        code = "" if fig.multipass else strip_comments(entry.code)
        offered = [
            k for k in entry.knobs if k.numeric and not (code and only_sets_unread_fields(code, k.name))
        ]
        assert ('<details class="knobs">' in block) == bool(offered), fig.name  # no empty knob panel
        for k in offered:
            assert f'id="{fig.name}--{k.name}"' in block
    # the diagrams and the still scenes of chapter 2 do not move; the chick and the clouds do
    for name in (
        "fig-02-fixed-step-and-sphere-tracing",
        "ch01-traced-spheres",
        "fig-06-plain-colored-circle",
        "ch07-noise-octaves",
        "ch07-phase-functions",
    ):
        assert '<div class="controls" hidden>' in blocks[name][1], name
    for name in ("fig-05-chick", "fig-01-raymarched-clouds", "ch04-temporal-clouds"):
        assert '<div class="controls">' in blocks[name][1], name
    assert static >= 16
    assert '<details class="knobs">' not in blocks["ch07-noise-octaves"][1]  # the plot has no knob
    assert 'id="ch07-phase-functions--PHASE_G"' in blocks["ch07-phase-functions"][1]  # one: the lobe


def _prose(page_html: str) -> str:
    """A page without its listings, figures and folds: the running text."""
    text = page_html.split("<main>", 1)[-1].split("</main>", 1)[0]
    text = re.sub(r"<pre.*?</pre>", " ", text, flags=re.S)
    text = re.sub(r"<figure.*?</figure>", " ", text, flags=re.S)
    return re.sub(r"<details.*?</details>", " ", text, flags=re.S)


def test_the_prose_names_only_knobs_its_figures_read(book):
    from harness.glsl.views import read_declarations
    from harness.preprocess import preprocess_file

    knobs = set()
    for shader in (REPO_ROOT / "shaders").glob("*.glsl"):
        knobs |= set(read_declarations(preprocess_file(shader)).knobs)
    assert {"ENERGY_CONSERVING", "CLOUD_STEPS", "PHASE_G"} <= knobs
    named = 0
    for p in sorted(book.glob("[0-9]*.html")):
        # (a correction quotes the thesis, whose pseudocode has names such as SURFACE_DISTANCE)
        prose = re.sub(r'<aside class="correction".*?</aside>', " ", _prose(read(p)), flags=re.S)
        for m in re.finditer(r"<code>([A-Z][A-Z0-9_]+)</code>", prose):
            if m.group(1) not in knobs:
                continue
            before = prose[: m.start()]
            link = re.search(r'<a href="[^"]*#([^"]+)--([A-Z0-9_]+)"[^>]*>$', before)
            assert link and link.group(2) == m.group(1), (p.name, m.group(1))  # a link to its input
            named += 1
    assert named >= 10


def test_cli_flags_and_harness_numbers_are_in_the_folds(book):
    for p in sorted(book.glob("[0-9]*.html")):
        prose = _prose(read(p))
        assert not re.search(r"-D [A-Z]", prose), p.name
        assert not re.search(r"\d+x\d+", re.sub(r"<[^>]+>", " ", prose)), p.name  # no render sizes
    blocks = figure_blocks(book)
    for name, (_, block) in blocks.items():
        caption = re.search(r"<figcaption>(.*?)</figcaption>", block, re.S).group(1)
        assert "-D " not in caption, name
        fold = re.search(r'<details class="made"><summary>How this figure is made</summary>(.*?)</details>',
                         block, re.S)  # fmt: skip
        assert fold and "raymarch" in fold.group(1), name
    fig = next(f for f in load_manifest() if f.name == "ch03-transformations")
    assert "-D VIEW=6" in blocks[fig.name][1]  # the defines moved into the fold
    # the prose's harness numbers go into the figure's fold
    assert "rows 108-126" in blocks["ch02-lit-marched"][1]


def test_references_link_to_their_entries_and_back(book):
    refs = read(book / "90-references.html")
    cites = []
    for p in sorted(book.glob("[0-9]*.html")):
        for m in re.finditer(r'<a href="90-references\.html#([\w-]+)" id="(cite-[\w-]+)"', read(p)):
            cites.append((p.name, m.group(1), m.group(2)))
    assert len(cites) > 40
    for page, key, anchor in cites:
        assert f'<span id="{key}"></span>' in refs, key  # the entry exists
        assert f'href="{page}#{anchor}"' in refs, (page, anchor)  # and links back to the citation
    entries = re.findall(r'<li><span id="([^"]+)"></span>', refs)
    assert all(f'<li><span id="{k}"></span>' in refs for k in entries)
    cited = {k for _, k, _ in cites}
    uncited = [k for k in entries if k not in cited]
    assert not uncited, uncited  # every entry is cited somewhere, and says where
    assert refs.count('href="https://') >= 10  # links out to the works themselves


def test_the_search_index_holds_every_section_figure_and_reference(book):
    import json

    entries = json.loads(read(book / "assets" / "search-index.json"))
    hrefs = {e["href"] for e in entries}
    for page in load_outline():
        for s in page.sections:
            assert f"{page.file}#{s.anchor}" in hrefs, (page.file, s.anchor)
    for name, (page, _) in figure_blocks(book).items():
        assert f"{page}#{name}" in hrefs, name
    assert sum(e["kind"] == "reference" for e in entries) >= 20
    section_4_3 = next(e for e in entries if e["href"] == "04-clouds.html#sec-4-3")
    assert "Henyey-Greenstein" in section_4_3["text"]
    js = read(book / "assets" / "search-index.js")
    assert js.startswith("window.bookIndex = ") and json.loads(js[len("window.bookIndex = ") : -2]) == entries


def test_listings_are_highlighted_and_numbered(book):
    page = read(book / "03-signed-distance-functions.html")
    listing = re.search(r'<figure class="listing" id="code-4">(.*?)</figure>', page, re.S).group(1)
    assert '<span class="kt">float</span>' in listing and '<span class="kt">vec2</span>' in listing
    lines = re.findall(r'<span class="ln">(\d+)</span>', listing)
    assert lines == [str(i) for i in range(1, 9)]  # Code 4 has 8 lines
    assert (book / "assets" / "book-extra.css").is_file() and ".hl .kt" in read(
        book / "assets" / "book-extra.css"
    )


def test_the_list_of_figures_links_every_figure(book):
    page = read(book / "figures.html")
    blocks = figure_blocks(book)
    for name, (file, _) in blocks.items():
        assert f'href="{file}#{name}"' in page, name
    assert page.index("#fig-01-raymarched-clouds") < page.index("#ch07-noise-octaves")


def test_the_empty_sections_have_their_figures(book):
    page = read(book / "04-clouds.html")
    s42 = page[page.index('id="sec-4-2"') : page.index('id="sec-4-3"')]
    s43 = page[page.index('id="sec-4-3"') :]
    assert 'id="ch07-noise-octaves"' in s42
    for name in ("ch07-phase-functions", "ch07-naive-integration", "ch07-energy-conserving-integration"):
        assert f'id="{name}"' in s43, name


@pytest.mark.browser
def test_the_search_box_finds_a_section_in_chromium(book, served_book, browser):
    page, messages = browser.open(served_book + "figures.html")
    try:
        page.wait_for_function(READY, timeout=60_000)
        page.fill("#book-search", "henyey greenstein")
        page.wait_for_function("!document.getElementById('book-search-results').hidden")
        hits = page.eval_on_selector_all("#book-search-results a", "(as) => as.map((a) => a.href)")
    finally:
        page.close()
    assert messages == []
    assert any(h.endswith("04-clouds.html#sec-4-3") for h in hits), hits
    assert any(h.endswith("90-references.html#henyey1941") for h in hits), hits


@pytest.mark.parametrize(
    "text, message",
    [
        # the export of Figure 1 resolves ENERGY_CONSERVING: the live figure has no such knob
        ("# 1 A\n\n@figure fig-01-raymarched-clouds\n\n"
         "[x](knob:fig-01-raymarched-clouds#ENERGY_CONSERVING)\n",
         r"figure fig-01-raymarched-clouds offers no knob 'ENERGY_CONSERVING'"),
        ("# 1 A\n\n::: made\nx\n:::\n", r"a `::: made` note that does not follow an @figure line"),
    ],
)  # fmt: skip
def test_a_knob_the_figure_does_not_read_is_an_error(tmp_path, text, message):
    (tmp_path / "src").mkdir()
    (tmp_path / "src" / "01-a.md").write_text(text)
    with pytest.raises(HarnessError, match=message):
        write_book(tmp_path / "out", source_dir=tmp_path / "src")


# What a caption says about its picture, and the knob (in force in the figure's export) that makes it so.
CAPTION_KNOBS = [
    ("fig-01-raymarched-clouds", r"up to (\d+) steps growing with distance", "CLOUD_STEPS"),
    ("fig-01-raymarched-clouds", r"under ([\d.]+) km", "CLOUD_STEP_SPAN"),
    ("fig-01-raymarched-clouds", r"(\d+) cheap density-only samples", "CLOUD_COARSE_STEPS"),
    ("fig-01-raymarched-clouds", r"with (\d+) light taps", "LIGHT_STEPS"),
    ("fig-04-unlit-sphere", r"^Unlit Raymarched Sphere: (\d+) steps", "MAX_MARCH_STEPS"),
    ("fig-04-unlit-sphere", r"epsilon ([\de.-]+);", "SURFACE_DISTANCE"),
    ("fig-04-unlit-sphere", r"and (\d+) steps \(right\)", "LARGE_MARCH_STEPS"),
    ("ch02-larger-step-cap", r"with a (\d+)-step cap", "LARGE_MARCH_STEPS"),
    ("ch02-step-count", r"0 to (\d+);", "MAX_MARCH_STEPS"),
    ("ch06-displacement-step-cap", r"with a (\d+)-step cap", "STEP_CAP_DEMO_STEPS"),
    ("fig-12-smooth-union", r"\(k = ([\d.]+)\)", "SMOOTH_K"),
    ("fig-15-smooth-minimum", r"k = ([\d.]+)$", "PLOT_K"),
    ("fig-16-smooth-operations", r"\(k = ([\d.]+), below\)", "SMOOTH_K_3D"),
    ("fig-18-repeated-spheres", r"\((\d) x \d samples per pixel\)", "AA"),
    ("fig-19-distortion-on-sphere", r"\((\d) x \d samples per pixel\)", "AA"),
    ("ch04-temporal-clouds", r"in only (\d+) steps per frame", "CLOUD_STEPS"),
    ("ch07-naive-integration", r"in only (\d+) steps", "CLOUD_STEPS"),
]


@pytest.mark.parametrize("name, pattern, knob", CAPTION_KNOBS, ids=[f"{n}-{k}" for n, _, k in CAPTION_KNOBS])
def test_a_caption_s_numbers_are_the_knobs_its_figure_uses(name, pattern, knob):
    from harness.web.gallery import gallery_entries

    fig = next(f for f in load_manifest() if f.name == name)
    m = re.search(pattern, fig.caption)
    assert m, (name, pattern)
    values = {k.name: k.value for k in gallery_entries([fig])[0].knobs}
    assert float(m.group(1)) == float(values[knob]), (name, knob, m.group(1), values[knob])


def test_a_knob_that_only_sets_a_field_nothing_reads_is_not_offered(book):
    from harness.web.book_figure import only_sets_unread_fields

    code = "struct S { float a; float b; };\nfloat f(S s) {\n    s.a = A;\n    s.b = float(B);\n"
    code += "    return s.b;\n}"
    assert only_sets_unread_fields(code, "A") and not only_sets_unread_fields(code, "B")
    assert not only_sets_unread_fields("float x = A;", "A")
    # Figure 4 is sphere traced: the fixed-step marcher's step size is set but never read
    block = figure_blocks(book)["fig-04-unlit-sphere"][1]
    assert 'id="fig-04-unlit-sphere--MAX_MARCH_STEPS"' in block
    assert "FIXED_STEP_SIZE" not in block.split('<details class="made">')[0]
