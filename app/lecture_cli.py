"""`lightlab lecture list | open | render | export`: the command line over
app.content.lectures and app.content.slides (docs/lectures.md)."""

from __future__ import annotations

import argparse
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING

from app.files import printable
from app.scenefiles.presets import PresetError

if TYPE_CHECKING:
    from PIL import Image

    from app.render.renderer import Renderer


def add_commands(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    from app.cli_args import parse_size

    lecture = sub.add_parser("lecture", help="a lecture: steps with captions, for the "
                             "projector and as slides (docs/lectures.md)")
    verbs = lecture.add_subparsers(title="lecture commands", metavar="VERB", required=True)

    ls = verbs.add_parser("list", help="the lab's lectures and the user's own")
    ls.set_defaults(func=cmd_list)

    o = verbs.add_parser("open", help="open the lab on a lecture (Tab presents it)")
    o.add_argument("lecture", metavar="NAME", help="a lecture's name or its .toml file")
    o.add_argument("--step", type=int, default=1, help="the step to start at (from 1)")
    o.set_defaults(func=cmd_open)

    r = verbs.add_parser("render", help="a lab PNG per step, each reopening at its step")
    r.add_argument("lecture", metavar="NAME")
    r.add_argument("-o", "--output", required=True, type=Path, help="a folder")
    r.add_argument("--size", default="1280x720", type=parse_size, metavar="WxH")
    r.add_argument("--samples", default=4, type=int, choices=(0, 2, 4, 8), help="MSAA samples")
    r.add_argument("--force", action="store_true",
                   help="replace existing files that the lab did not write")
    r.set_defaults(func=cmd_render)

    e = verbs.add_parser("export", help="slides as a PDF: each step's picture, heading "
                         "and caption")
    e.add_argument("lecture", metavar="NAME")
    e.add_argument("-o", "--output", required=True, type=Path, help="the .pdf file")
    e.add_argument("--notes", action="store_true", help="add the speaker notes (a handout)")
    e.add_argument("--size", default="1280x720", type=parse_size, metavar="WxH",
                   help="each picture's size (default 1280x720)")
    e.add_argument("--samples", default=4, type=int, choices=(0, 2, 4, 8), help="MSAA samples")
    e.add_argument("--force", action="store_true", help="replace an existing file")
    e.set_defaults(func=cmd_export)


def cmd_list(args: argparse.Namespace) -> int:
    from app.content import lectures

    for path in lectures.listing():
        try:
            lecture = lectures.load(path)
        except PresetError as e:
            print(f"{printable(path.stem)}: (cannot be read: {printable(e)})")
            continue
        own = "" if path.parent.resolve() == lectures.lectures_dir().resolve() else \
            f"  [{printable(path)}]"
        print(f"{printable(path.stem)}: {printable(lecture.title)}, "
              f"{len(lecture.steps)} steps{own}")
    return 0


def cmd_open(args: argparse.Namespace) -> int:
    from app.content import lectures

    lecture = lectures.load(lectures.find(args.lecture))
    if not 1 <= args.step <= len(lecture.steps):
        raise PresetError(args.lecture, "--step", f"expected 1 ... {len(lecture.steps)}, "
                          f"got {args.step}")
    try:
        from app.gui.runner import run_lecture
    except ImportError as e:
        from app.render.context import NoOpenGLError

        raise NoOpenGLError(f"the lab's window cannot start ({str(e).splitlines()[0]})"
                            ) from None
    run_lecture(lecture, args.step)
    return 0


def _renderer_for(size: tuple[int, int], samples: int) -> Renderer:
    from app.render.context import headless_context
    from app.render.gl_limits import check_render
    from app.render.renderer import Renderer

    ctx = headless_context()
    check_render(ctx, size[0], size[1], samples)
    return Renderer(ctx)


def cmd_render(args: argparse.Namespace) -> int:
    from app.content import lectures, slides
    from app.files import Plan
    from app.geometry.mesh_files import check_files
    from app.progress import progress

    lecture = lectures.load(lectures.find(args.lecture))
    slides.check_output_folder(args.output)
    for step in lecture.steps:
        check_files(step.scene)
    plan = Plan(force=args.force)
    targets = [args.output / slides.step_file_name(s) for s in lecture.steps]
    for step, target in zip(lecture.steps, targets, strict=True):
        plan.add(target, source=f"step {step.number}")
    plan.check()
    renderer = _renderer_for(args.size, args.samples)
    with plan:
        for step, target in progress(zip(lecture.steps, targets, strict=True),
                                     len(targets), "lecture"):
            pixels = slides.step_picture(
                step, lambda s, w, h: renderer.render_image(s, w, h, samples=args.samples),
                args.size)
            plan.write_file(target, slides.step_png(lecture, step, pixels))
    print(f"{len(targets)} steps in {printable(args.output)}")
    return 0


def cmd_export(args: argparse.Namespace) -> int:
    from app import files
    from app.content import lectures, slides
    from app.geometry.mesh_files import check_files
    from app.progress import progress

    out: Path = args.output
    if out.suffix.lower() != ".pdf":
        raise PresetError(str(out), "", "the slides are a .pdf file")
    lecture = lectures.load(lectures.find(args.lecture))
    for step in lecture.steps:
        check_files(step.scene)
    files.check_target(out, force=args.force)
    renderer = _renderer_for(args.size, args.samples)

    def pages() -> Iterator[Image.Image]:
        for step in progress(lecture.steps, len(lecture.steps), "export"):
            picture = slides.step_picture(
                step, lambda s, w, h: renderer.render_image(s, w, h, samples=args.samples),
                args.size)
            yield slides.slide(step, picture, notes=args.notes)

    files.write_file(out, slides.pdf_bytes(pages()), force=True)  # checked above
    print(f"{printable(out)}: {len(lecture.steps)} pages")
    return 0
