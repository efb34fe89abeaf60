"""`lightlab sweep` and `lightlab animate`: the command lines over app.content.sweep
and app.content.animate."""

from __future__ import annotations

import argparse
from pathlib import Path

from app.files import printable
from app.scenefiles.presets import PresetError


def add_commands(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    from app.cli_args import parse_size, scene_options

    w = sub.add_parser("sweep", help="render a scene across a range of values as a "
                       "labelled contact sheet")
    w.add_argument("preset", metavar="PRESET",
                   help="a preset name, a .toml file or a lab PNG")
    w.add_argument("--vary", action="append", default=[], required=True,
                   metavar="KEY=START:STOP[:N][:log]",
                   help="a value to sweep, e.g. material.shininess=1:1000:7:log; "
                   "once for a row, twice for a grid")
    w.add_argument("-o", "--output", required=True, type=Path, help="the sheet (.png)")
    w.add_argument("--tiles", type=Path, default=None, metavar="DIR",
                   help="also write every tile as a lab PNG into DIR")
    w.add_argument("--size", default="256x256", type=parse_size, metavar="WxH",
                   help="one tile's size")
    w.add_argument("--samples", default=0, type=int, choices=(0, 2, 4, 8), help="MSAA samples")
    w.add_argument("--force", action="store_true",
                   help="replace existing files that the lab did not write")
    scene_options(w)
    w.set_defaults(func=cmd_sweep)

    a = sub.add_parser("animate", help="render a scene in motion to .mp4, .webm or .gif")
    a.add_argument("preset", metavar="PRESET",
                   help="a preset name, a .toml file or a lab PNG")
    a.add_argument("-o", "--output", required=True, type=Path, help="clip.mp4|.webm|.gif")
    a.add_argument("--seconds", type=float, default=4.0, help="duration (default 4)")
    a.add_argument("--fps", type=float, default=25.0, help="frames per second (default 25)")
    a.add_argument("--orbit-light", type=int, action="append", default=[], metavar="N",
                   help="light N circles the scene once (repeatable)")
    a.add_argument("--orbit-camera", action="store_true",
                   help="the camera circles its target once")
    a.add_argument("--vary", action="append", default=[], metavar="KEY=START:STOP[:log]",
                   help="a value that runs from START to STOP over the clip")
    a.add_argument("--size", default="1280x720", type=parse_size, metavar="WxH")
    a.add_argument("--samples", default=4, type=int, choices=(0, 2, 4, 8),
                   help="MSAA samples (default 4)")
    a.add_argument("--force", action="store_true", help="replace an existing file")
    scene_options(a)
    a.set_defaults(func=cmd_animate)


def cmd_sweep(args: argparse.Namespace) -> int:
    from app.cli_args import load_scene
    from app.content import sweep
    from app.render.context import headless_context
    from app.render.gl_limits import check_render
    from app.render.renderer import Renderer

    if args.output.suffix.lower() != ".png":
        raise PresetError(str(args.output), "", "the sheet is a .png file")
    scene = load_scene(args.preset, args.overrides)
    varies = [sweep.parse_vary(v) for v in args.vary]
    # Every output checked before the first tile is drawn.
    batch = sweep.plan(args.output, sweep.tiles(scene, varies), args.tiles, force=args.force)
    ctx = headless_context()
    check_render(ctx, args.size[0], args.size[1], args.samples)  # against the machine
    renderer = Renderer(ctx)
    sheet, layout, images = sweep.run_sweep(
        scene, varies, args.size,
        lambda s, w, h: renderer.render_image(s, w, h, samples=args.samples))
    sweep.write(args.output, sheet, scene, layout, images, args.tiles, force=args.force,
                checked=batch)
    print(printable(args.output))
    return 0


def cmd_animate(args: argparse.Namespace) -> int:
    from app.cli_args import load_scene
    from app.content import animate, sweep
    from app.progress import progress
    from app.render.context import headless_context
    from app.render.gl_limits import check_render
    from app.render.renderer import Renderer

    scene = load_scene(args.preset, args.overrides)
    motions: list[animate.Motion] = [animate.OrbitLight(n) for n in args.orbit_light]
    if args.orbit_camera:
        motions.append(animate.OrbitCamera())
    motions += [sweep.parse_vary(v, default_steps=2) for v in args.vary]
    animate.check_motions(scene, motions)
    frames = animate.frame_count(args.seconds, args.fps)
    animate.check_output(args.output, args.size, frames, args.fps)
    if args.output.exists() and not args.force:
        raise PresetError(str(args.output), "", "exists; not replacing it (choose another "
                          "name, or pass --force)")
    # Every frame's scene is valid before the first is drawn.
    for index in {0, frames // 2, frames - 1}:
        animate.frame_scene(scene, motions, index, frames)
    ctx = headless_context()
    check_render(ctx, args.size[0], args.size[1], args.samples)
    renderer = Renderer(ctx)
    width, height = args.size
    pixels = animate.render_frames(
        scene, motions, frames,
        lambda s, _: renderer.render_image(s, width, height, samples=args.samples))
    written = animate.encode(args.output, progress(pixels, frames, "animate"), args.size,
                             args.fps)
    print(f"{printable(args.output)}: {written} frames, {width}x{height}, {args.fps:g} fps")
    return 0
