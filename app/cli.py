"""lightlab: the live lab (by default, or `open PRESET`); render | show | bench | soak | check |
report | sweep | animate | exercise | grade headless."""

from __future__ import annotations

import argparse
import contextlib
import os
import sys
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import TextIO

from app.cli_args import load_scene, parse_size, scene_options
from app.disk.file_kinds import BY_SUFFIX
from app.files import FileWriteError, printable, silence
from app.render.context import NoOpenGLError
from app.render.gl_limits import OptionError
from app.render.programs import ShaderCompileError
from app.scenefiles import presets
from app.scenefiles.presets import PresetError
from app.version import version

DEFAULT_PRESET = "phong-full"
EXIT_USER_ERROR = 2
EXIT_ENVIRONMENT = 1


def main(argv: Sequence[str] | None = None) -> int:
    argv_parser = parser()
    args = argv_parser.parse_args(argv)
    # A reader that went away (`| head -1`) ends the output, not the work:
    # what is left to print goes nowhere, as with cat or grep.
    out, err = sys.stdout, sys.stderr
    sys.stdout, sys.stderr = _ClosedPipeSafe(out), _ClosedPipeSafe(err)
    from app.geometry.mesh_files import one_line_warnings

    one_line_warnings()
    try:
        return int(args.func(args))
    except (PresetError, FileWriteError, OptionError) as e:
        print(f"lightlab: error: {printable(e)}", file=sys.stderr)
        return EXIT_USER_ERROR
    except (NoOpenGLError, ShaderCompileError) as e:
        print(f"lightlab: error: {printable(e)}", file=sys.stderr)
        return EXIT_ENVIRONMENT
    except KeyboardInterrupt as e:  # a batch (files.Interrupted) says what it wrote
        print(f"lightlab: interrupted{'; ' + printable(e) if str(e) else ''}", file=sys.stderr)
        return 130
    finally:
        with _suppress_pipe():
            sys.stdout.flush()
            sys.stderr.flush()
        sys.stdout, sys.stderr = out, err


class _ClosedPipeSafe:
    """A text stream whose writes after the reader closed the pipe are dropped:
    the file descriptor is pointed at /dev/null, so the interpreter's own
    flush at exit finds nothing to complain about either."""

    def __init__(self, stream: TextIO) -> None:
        self._stream = stream

    def write(self, text: str) -> int:
        with _suppress_pipe(self._stream):
            self._stream.write(text)
        return len(text)

    def flush(self) -> None:
        with _suppress_pipe(self._stream):
            self._stream.flush()

    def isatty(self) -> bool:
        return self._stream.isatty()

    def fileno(self) -> int:
        return self._stream.fileno()

    def __getattr__(self, name: str) -> object:
        return getattr(self._stream, name)


@contextlib.contextmanager
def _suppress_pipe(stream: TextIO | None = None) -> Iterator[None]:
    """Swallow BrokenPipeError and point `stream`'s descriptor at /dev/null."""
    try:
        yield
    except BrokenPipeError:
        try:
            fd = stream.fileno() if stream is not None else -1
        except (OSError, ValueError):
            fd = -1
        if fd >= 0:
            silence(fd)


def parser() -> argparse.ArgumentParser:
    """The command line's argument parser (tests read the commands from it)."""
    p = argparse.ArgumentParser(
        prog="lightlab", description="Lighting Lab: the Phong illumination model, live."
    )
    p.add_argument("-V", "--version", action="version", version=f"lightlab {version()}")
    p.set_defaults(func=_cmd_default, preset=None)
    sub = p.add_subparsers(title="commands", metavar="COMMAND")

    ls = sub.add_parser("presets", help="the lab's presets with their titles, then the user's own")
    ls.set_defaults(func=_cmd_presets)

    r = sub.add_parser("render", help="render presets to PNG files, headless")
    r.add_argument("presets", nargs="+", metavar="PRESET",
                   help="a preset name, a .toml file, a lab PNG, or a folder of presets")
    r.add_argument("-o", "--output", required=True, type=Path,
                   help="a .png file for one preset, or a folder")
    scene_options(r)
    r.add_argument("--size", default="512x512", type=parse_size, metavar="WxH")
    r.add_argument("--samples", default=0, type=int,
                   help="MSAA samples (0 = off; at most what the OpenGL context supports)")
    r.add_argument("--force", action="store_true",
                   help="replace existing files that the lab did not write")
    r.set_defaults(func=_cmd_render)

    o = sub.add_parser("open", help="open the live lab on a preset, a .toml file or a lab PNG")
    o.add_argument("preset", metavar="PRESET")
    o.set_defaults(func=_cmd_default)

    s = sub.add_parser("show", help="print the effective scene as TOML, defaults filled in")
    s.add_argument("preset", metavar="PRESET")
    scene_options(s)
    s.set_defaults(func=_cmd_show)

    b = sub.add_parser("bench", help="measure frame times and print ratios from one run")
    b.add_argument("--json", action="store_true", help="machine-readable output")
    b.add_argument("--rounds", type=int, default=15, help="interleaved rounds per figure")
    b.add_argument("--quick", action="store_true",
                   help="fewer rounds and frames: a rough figure in a fraction of the time")
    b.set_defaults(func=_cmd_bench)

    k = sub.add_parser("soak", help="a long scripted session, headless: GL errors, NaN, "
                       "memory, replay (docs/robustness.md)")
    k.add_argument("--frames", type=int, default=10_000, help="frames to play (default 10000)")
    k.add_argument("--seed", type=int, default=0, help="the script's random seed")
    k.add_argument("--json", action="store_true", help="machine-readable output")
    k.set_defaults(func=_cmd_soak)

    c = sub.add_parser("check", help="run the stability catalogue against the float64 reference")
    c.set_defaults(func=_cmd_check)

    rep = sub.add_parser("report", help="error against run time of the shading choices: "
                         "CSV, Markdown table and plot")
    rep.add_argument("--quick", action="store_true",
                     help="a small sweep, under a minute (default folder build/report-quick)")
    rep.add_argument("-o", "--output", type=Path, default=None,
                     help="output folder (default docs/report)")
    rep.add_argument("--clock", choices=("auto", "gpu", "wall"), default="auto",
                     help="time the plot uses; auto: timer queries, wall clock on llvmpipe")
    rep.add_argument("--force", action="store_true",
                     help="replace existing files that the lab did not write")
    rep.set_defaults(func=_cmd_report)

    from app.content_cli import add_commands as add_content  # sweep, animate
    from app.grading.commands import add_commands  # exercise, grade (docs/exercises.md)
    from app.lecture_cli import add_commands as add_lecture  # lecture (docs/lectures.md)

    add_content(sub)
    add_commands(sub)
    add_lecture(sub)
    return p


# Suffixes that name a file, never a folder of renders (app.disk.file_kinds, and the lab's own).
_FILE_SUFFIXES = {**BY_SUFFIX, ".toml": "a preset", ".md": "a Markdown file",
                  ".csv": "a CSV file", ".mp4": "a video", ".webm": "a video"}


def _cmd_render(args: argparse.Namespace) -> int:
    from app.files import Plan
    from app.progress import progress
    from app.render.context import headless_context
    from app.render.gl_limits import check_render
    from app.render.renderer import Renderer
    from app.scenefiles.images import png_data

    paths = presets.expand(args.presets)
    if not paths:
        raise PresetError(" ".join(args.presets), "", "no presets found there")
    # The same file named twice is rendered once.
    paths = list({os.path.abspath(p): p for p in paths}.values())
    # Validate everything before writing anything: a bad preset leaves no file.
    scenes = [(p, load_scene(p, args.overrides)) for p in paths]
    out: Path = args.output
    if out.suffix.lower() in _FILE_SUFFIXES and not out.is_dir():
        # `-o picture.jpg` would otherwise make a folder called picture.jpg.
        raise PresetError(str(out), "", f"-o is a .png file or a folder, not "
                          f"{_FILE_SUFFIXES[out.suffix.lower()]}")
    if len(scenes) == 1 and out.suffix.lower() == ".png":
        targets = [out]
    elif out.suffix.lower() == ".png":
        raise PresetError(str(out), "", f"is one file, but {len(scenes)} presets were given")
    else:
        targets = [out / f"{p.stem}.png" for p, _ in scenes]
    # Every target checked before the first render: two presets with one
    # name, a file the lab did not write, a folder that cannot be written.
    plan = Plan(force=args.force)
    for (source, _), target in zip(scenes, targets, strict=True):
        plan.add(target, source=str(source))
    plan.check()
    ctx = headless_context()
    width, height = args.size
    check_render(ctx, width, height, args.samples)
    renderer = Renderer(ctx)
    batch = zip(scenes, targets, strict=True)
    with plan:
        for (_, scene), target in (progress(batch, len(scenes), "render") if len(scenes) > 1
                                   else batch):
            pixels = renderer.render_image(scene, width, height, samples=args.samples)
            plan.write_file(target, png_data(pixels, scene))
    if len(scenes) == 1:
        print(printable(targets[0]))  # a name with a newline stays one line
    else:
        print(f"{len(scenes)} images in {printable(out)}")
    return 0


def _cmd_presets(args: argparse.Namespace) -> int:
    from app.scenefiles import user_presets

    teaching = [(name, presets.find(name)) for name in presets.names()]
    mine = [(p.stem, p) for p in user_presets.listing()]
    width = max((len(printable(name)) for name, _ in teaching + mine), default=0)
    for group, own in ((teaching, False), (mine, True)):
        for name, path in group:
            try:
                title = presets.load(path).title or "(no title)"
            except PresetError as e:  # one bad file does not hide the others
                title = f"(cannot be read: {printable(e)})"
            where = f"  [{printable(path)}]" if own else ""
            print(f"{printable(name):<{width}}  {printable(title)}{where}")
    return 0


def _cmd_show(args: argparse.Namespace) -> int:
    scene = load_scene(args.preset, args.overrides)
    text = presets.dumps(scene)
    # What is printed must load back to the same scene: a user pipes it to a file.
    if presets.loads(text, "the printed scene") != scene:
        raise PresetError(args.preset, "", "cannot be printed as TOML that loads back the same")
    sys.stdout.write(text)
    return 0


def _cmd_bench(args: argparse.Namespace) -> int:
    from app.measure.bench import GuiBench, run_bench

    gui: GuiBench | None = None
    try:  # the GUI's figures need imgui-bundle; without it the headless ones stand
        from app.gui import bench as gui_bench
    except ImportError:
        pass
    else:
        gui = GuiBench(gui_bench.measure, gui_bench.format_clicks)
    from app.state.soak_driver import ScriptedSession

    return run_bench(rounds=args.rounds, as_json=args.json, quick=args.quick, gui=gui,
                     soak_session=ScriptedSession)


def _cmd_soak(args: argparse.Namespace) -> int:
    from app.measure.soak import run_command
    from app.state.soak_driver import ScriptedSession

    return run_command(ScriptedSession(), frames=max(args.frames, 1), seed=args.seed,
                       as_json=args.json)


def _cmd_check(args: argparse.Namespace) -> int:
    from app.measure.check import run_check

    return run_check()


def _cmd_report(args: argparse.Namespace) -> int:
    from app.measure.report import run_command

    return run_command(quick=args.quick, output=args.output, clock=args.clock, force=args.force)


def _cmd_default(args: argparse.Namespace) -> int:
    # The live lab on the default preset. Imported here: the headless commands
    # must not need imgui-bundle or a display.
    try:
        from app.gui.runner import run
    except ImportError as e:
        # A missing piece, said in one line like the others: the Python
        # package, or the system's libGL that imgui-bundle's glfw loads.
        lib = "libGL" in str(e) or "libEGL" in str(e)
        fix = "apt-get install libgl1 libegl1" if lib else "pip install imgui-bundle"
        raise NoOpenGLError(f"the lab's window cannot start ({str(e).splitlines()[0]}); "
                            f"{fix}; `lightlab render` works without it") from None

    name = args.preset or DEFAULT_PRESET
    scene = load_scene(name)
    path = presets.find(name)
    is_preset = path.parent.resolve() == presets.preset_dir().resolve()
    run(scene, preset_name=path.stem if is_preset else None,
        path=None if is_preset else path)
    return 0
