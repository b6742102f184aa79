"""`raymarch serve SHADER`: a local page that runs the shader live in WebGL2 and reloads it when
the shader or any file it includes changes on disk.

The server exports the shader (harness.export: one self-contained Image tab, as the gallery and
the browser check use) and serves it with its knobs and a line map back to the original files.
A multipass folder is served as its Shadertoy JSON export (harness.export.multipass), which the
page runs pass by pass (harness/web/static/serve.js, graph.js), one frame per redraw from frame 0.
A watcher thread polls the modification times of every file the last build read (the shader, its
includes, and the shader again if the build failed before reading them) and rebuilds on a change.
The page polls `/version` and, when it moves, fetches `/shader.json` and recompiles. An error
(from the export: a missing include, a bad `#if`; or from the browser's compiler) is shown with
the original `file:line`, and the last good program keeps drawing.

    with ShaderServer("scene.glsl") as server:
        print(server.url)          # http://127.0.0.1:PORT/
        server.serve_forever()
"""

from __future__ import annotations

import json
import threading
import time
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

from ..defines import NO_DEFINES, Defines
from ..errors import HarnessError, ShaderError
from ..export import export_folder_json, export_source
from ..files import file_stamps
from ..graph.shader_folder import is_shader_folder, load_folder
from ..inspect.strip import recorded_kind
from ..preprocess import preprocess_file
from ..shadertoy import PROLOGUE
from .inspect_page import inspect_footer, inspect_source, multipass_inspect
from .multipass_page import MultipassPage, multipass_page
from .serve_page import page_html

POLL_SECONDS = 0.25


@dataclass
class Build:
    """What the page gets: the export of one version of the files, or the error that stopped it."""

    version: int
    code: str = ""
    knobs: list[dict] = field(default_factory=list)
    origins: list[str | None] = field(default_factory=list)  # per line of `code`: "file:line"
    error: str = ""
    multipass: MultipassPage | None = None
    inspect: str = ""  # the shader preprocessed with RAY_INSPECT, for the ray panel ("" if it does not march)
    inspect_kind: str = "surface"  # what it records: "surface" or "volume" (recorded_kind)
    inspect_pass: str = ""  # a multipass build: the pass `inspect` is the code of (after Common)
    # glslangValidator's word on the export, for the terminal (the page shows WebGL's own): so a
    # compile error is seen where the command runs too; "" when it compiles or glslang is absent.
    compile_log: str = ""

    def as_json(self) -> dict:
        out = {
            "version": self.version,
            "code": self.code,
            "knobs": self.knobs,
            "origins": self.origins,
            "prologueLines": PROLOGUE.count("\n"),
            "error": self.error,
            "inspect": self.inspect,
            "inspectFooter": inspect_footer(self.inspect_kind) if self.inspect else "",
            "inspectKind": self.inspect_kind if self.inspect else "",
            "inspectPass": self.inspect_pass,
        }
        if self.multipass:
            out |= {"shader": self.multipass.shader, "header": self.multipass.header}
        return out


def build_folder(
    folder: Path, defines: Defines, include_dirs: list[str | Path], version: int
) -> tuple[Build, list[Path]]:
    """The JSON export of a multipass folder; watched: the folder's files and every include."""
    files = sorted(p for p in folder.iterdir() if p.suffix in (".glsl", ".toml"))
    try:
        graph = load_folder(folder, defines, include_dirs)
        page = multipass_page(export_folder_json(folder, defines, include_dirs), defines)
    except HarnessError as exc:
        return Build(version, error=str(exc)), files
    read = [Path(f) for p in graph.passes for f in p.program.source.paths]
    knobs = [{"name": k.name, "value": k.value, "isInt": k.is_int, "guard": page.guards[k.name]}
             for k in page.knobs]  # fmt: skip
    build = Build(version, knobs=knobs, multipass=page)
    try:
        found = multipass_inspect(folder, defines, page.shader["Shader"]["renderpass"], include_dirs)
    except HarnessError:  # the pass's code is no patch away from its page code: no ray panel
        found = None
    if found:  # the ray panel: the pass that marches, its code with the inspector's hooks
        _, build.inspect_kind, build.inspect_pass, build.inspect = found
    return build, list(dict.fromkeys(files + read))


def build(
    shader: Path, defines: Defines, include_dirs: list[str | Path], version: int
) -> tuple[Build, list[Path]]:
    """Export `shader`; return the build and the files it read (the shader alone on an early error)."""
    if shader.is_dir():
        return build_folder(shader, defines, include_dirs, version)
    try:
        source = preprocess_file(shader, include_dirs, defines)
    except HarnessError as exc:
        return Build(version, error=str(exc)), [shader]
    try:
        export = export_source(source, defines)
    except HarnessError as exc:
        return Build(version, error=str(exc)), source.paths
    knobs = [{"name": k.name, "value": k.value, "isInt": k.is_int} for k in export.knobs if k.numeric]
    origins = [str(o) if o else None for o in export.image_origins]
    try:
        inspect = inspect_source(shader, defines, include_dirs)
    except ShaderError:  # nothing the library's marchers record: no ray panel
        inspect = ""
    kind = recorded_kind(inspect)
    build = Build(version, export.image, knobs, origins, inspect=inspect, inspect_kind=kind or "surface",
                  compile_log=_compile_log(export))  # fmt: skip
    return build, source.paths


def _compile_log(export) -> str:
    from ..export import check_export
    from ..export.glslang import GlslangMissing

    try:
        check_export(export)
    except GlslangMissing:
        return ""
    except HarnessError as exc:
        return str(exc)
    return ""


class ShaderServer:
    """The page, the current build and the watcher that replaces it. A context manager."""

    def __init__(
        self,
        shader: str | Path,
        defines: Defines = NO_DEFINES,
        include_dirs: list[str | Path] | None = None,
        size: tuple[int, int] = (640, 360),
        port: int = 0,
        poll: float = POLL_SECONDS,
    ):
        self.shader = Path(shader).resolve()
        if not self.shader.is_file() and not is_shader_folder(self.shader):
            raise HarnessError(f"{shader}: shader file not found (nor a folder with image.glsl)")
        self.defines = defines
        self.include_dirs: list[str | Path] = [Path(d) for d in include_dirs or []]
        self.size, self.poll = size, poll
        self.lock = threading.Lock()
        self.current, self.watched = build(self.shader, self.defines, self.include_dirs, 1)
        self._stamps = file_stamps(self.watched)
        self._pending: tuple = ()
        self._stop = threading.Event()
        self._serving = False
        self.httpd = ThreadingHTTPServer(("127.0.0.1", port), _handler(self))
        self.httpd.daemon_threads = True
        self._watcher = threading.Thread(target=self._watch, daemon=True)
        self._watcher.start()

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.httpd.server_address[1]}/"

    def page(self) -> str:
        title = f"raymarch serve {self.shader.name}"
        return page_html(title, self.size, self.poll)

    def refresh(self) -> bool:
        """Rebuild if a watched file changed since the last build and has stayed as it is for one
        poll (an editor may write a file in several steps); True if it rebuilt."""
        stamps = file_stamps(self.watched)
        if stamps == self._stamps:
            return False
        if stamps != self._pending:
            self._pending = stamps
            return False
        # The stamps the build starts from, not ones taken after it: a save during or just after
        # the build then differs from them and is seen at the next poll. Set before the build too,
        # so a build that raises is not retried at every poll for the same files.
        self._stamps = stamps
        with self.lock:
            new, watched = build(self.shader, self.defines, self.include_dirs, self.current.version + 1)
            self.current = new
        # A failed build may not have reached every file: keep watching the last good set too.
        kept = self.watched if new.error else []
        itself = [] if self.shader.is_dir() else [self.shader]
        self.watched = list(dict.fromkeys([*watched, *itself, *kept]))
        before = {entry[0]: entry for entry in stamps}
        self._stamps = tuple(before.get(str(p)) or file_stamps([p])[0] for p in self.watched)
        return True

    def _watch(self) -> None:
        while not self._stop.wait(self.poll):
            try:
                self.refresh()
            except Exception as exc:  # the watcher must outlive any one bad build
                with self.lock:
                    self.current = Build(self.current.version + 1, error=f"{self.shader.name}: {exc!r}")

    def serve_forever(self) -> None:
        self._serving = True
        self.httpd.serve_forever(poll_interval=0.2)

    def start(self) -> ShaderServer:
        """Serve from a background thread (tests, notebooks)."""
        threading.Thread(target=self.serve_forever, daemon=True).start()
        return self

    def close(self) -> None:
        self._stop.set()
        if self._serving:  # shutdown() waits for serve_forever() to return: only if it runs
            self.httpd.shutdown()
        self.httpd.server_close()

    def __enter__(self) -> ShaderServer:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _handler(server: ShaderServer) -> type[BaseHTTPRequestHandler]:
    class Handler(BaseHTTPRequestHandler):
        def do_GET(self) -> None:  # noqa: N802 (the standard library's name)
            path = self.path.split("?", 1)[0]
            if path == "/":
                self._send(server.page().encode(), "text/html; charset=utf-8")
            elif path == "/version":
                self._send(str(server.current.version).encode(), "text/plain")
            elif path == "/shader.json":
                with server.lock:
                    body = json.dumps(server.current.as_json())
                self._send(body.encode(), "application/json")
            else:
                self.send_error(404)

        def _send(self, body: bytes, kind: str) -> None:
            self.send_response(200)
            self.send_header("Content-Type", kind)
            self.send_header("Content-Length", str(len(body)))
            self.send_header("Cache-Control", "no-store")
            self.end_headers()
            self.wfile.write(body)

        def log_message(self, *args) -> None:  # the page polls several times a second
            pass

    return Handler


def serve(
    shader: Path, defines: Defines, include_dirs, size: tuple[int, int], port: int, quiet: bool = False
) -> None:
    """The command: serve until Ctrl-C, printing each rebuild's outcome unless `quiet`."""
    with ShaderServer(shader, defines, include_dirs, size, port) as server:
        print(f"serving {shader} at {server.url}  (Ctrl-C to stop)", flush=True)
        server.start()
        seen = 0
        while True:
            time.sleep(server.poll)
            current = server.current
            if current.version != seen and not quiet:
                status = f"error:\n{current.error}" if current.error else "exported; the page reloads it"
                print(f"[{time.strftime('%H:%M:%S')}] version {current.version}: {status}", flush=True)
            if current.version != seen and current.compile_log:  # also under -q: it needs acting on
                print(f"[{time.strftime('%H:%M:%S')}] raymarch: {current.compile_log}", flush=True)
            seen = current.version
