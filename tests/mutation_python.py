"""Hand-written mutants of the lab's Python side (issue 27), for
`python -m tests.mutation --target python`.

The GLSL and reference targets make their mutants mechanically (every
operator of the lighting equation); the Python side's bugs that matter are
not single operators but plausible mistakes of a person: an fsync before the
flush, a check dropped because it is never reached as root, a redo stack kept
after a new edit. Each mutant here is one such mistake: a file, an exact
snippet of it (which must occur exactly once), its replacement, and the fast
test files that should notice. They run on the same machinery as the other
targets (a copy of the tree per job, -x, the first failure named).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Hand:
    path: str  # relative to the tree
    old: str  # an exact snippet of the file, found exactly once
    new: str  # what it becomes
    tests: tuple[str, ...]  # pytest arguments, fastest and sharpest first
    what: str  # the bug, one line


FILES = "app/files.py"
DURABLE = "tests/test_files_durability.py"
WRITE = "tests/test_files_write.py"
PLAN = "tests/test_files_plan.py"
READ = "tests/test_files_read.py"
MESSAGES = "tests/test_files_messages.py"
PRESETS = ("tests/test_presets.py", "tests/test_preset_values.py", "tests/test_budgets.py")
HISTORY = ("tests/test_history.py", "tests/gui/test_journeys_units.py")
# tests/test_submissions.py takes minutes whole: the tests of a submission's text.
SUBMISSION_TEXT = ("tests/test_submission_text.py",
                   "tests/test_submissions.py::test_windows_line_ends_are_one_reading_not_a_refusal",
                   "tests/test_submissions.py::test_a_line_break_after_a_comment_smuggles_nothing",
                   "tests/test_exercises.py::test_a_compile_error_names_the_students_file_and_line")
MESHES = ("tests/test_mesh_files.py", "tests/test_meshes.py")
PLACEMENT = ("tests/test_light_placement.py",)

MUTANTS: tuple[Hand, ...] = (
    # ------------------------------------------------------------ app/files.py
    Hand(FILES, "            write(f)\n            f.flush()\n            os.fsync(f.fileno())\n",
         "            write(f)\n            os.fsync(f.fileno())\n            f.flush()\n",
         (DURABLE, WRITE), "fsync before flush: the buffered tail is not on disk when synced"),
    Hand(FILES, "            f.flush()\n            os.fsync(f.fileno())\n",
         "            f.flush()\n", (DURABLE, WRITE), "no fsync in the one write path"),
    Hand(FILES, '        write(tmp)\n        with tmp.open("rb") as f:\n'
                '            os.fsync(f.fileno())\n',
         "        write(tmp)\n", (DURABLE, WRITE), "no fsync in write_via_temp_path"),
    Hand(FILES, '        with tmp.open("rb") as f:\n            os.fsync(f.fileno())\n'
                "        os.replace(tmp, path)\n",
         '        os.replace(tmp, path)\n        with path.open("rb") as f:\n'
         "            os.fsync(f.fileno())\n",
         (DURABLE, WRITE), "write_via_temp_path renames first and syncs after"),
    Hand(FILES, "        if not os.access(probe, os.W_OK | os.X_OK):\n",
         "        if False:\n", (DURABLE, WRITE, PLAN),
         "check_folder's os.access test removed (never reached as root)"),
    Hand(FILES, "        if not stat.S_ISDIR(st.st_mode):\n"
                '            raise FileWriteError(f"{_where(path)}: cannot write here "',
         "        if False:\n"
         '            raise FileWriteError(f"{_where(path)}: cannot write here "',
         (WRITE, PLAN, DURABLE), "check_folder takes a file on the way for a folder"),
    Hand(FILES, "    if not force and not written_by_lab(path, first_line):\n",
         "    if not force and not written_by_lab(path):\n", (WRITE, PLAN),
         "check_target ignores the first line the lab is about to write (its CSV header)"),
    Hand(FILES, "    if MARK.encode() in line:\n", "    if MARK.encode() in head:\n",
         (WRITE, PLAN),
         "the lab's mark looked for anywhere in the first 4 KiB, not the first line"),
    Hand(FILES, "        os.replace(tmp, _through_link(path))\n", "        os.replace(tmp, path)\n",
         (WRITE,), "a write through a symbolic link replaces the link with a file"),
    Hand(FILES, "        # mkstemp makes the file private (0600); the lab's files are ordinary "
                "files.\n        os.chmod(tmp, 0o666 & ~_umask())\n", "",
         (WRITE,), "the one write path leaves mkstemp's private 0600"),
    Hand(FILES, "            self._commit(lambda existed: error is None or not existed)\n",
         "            self._commit(lambda existed: True)\n", (PLAN,),
         "a batch that failed midway still replaces the files that existed"),
    Hand(FILES, "    if stat.S_ISDIR(st.st_mode):\n        raise FileWriteError(f\"{_where(path)}: "
                "is a folder\")\n", "", (WRITE, PLAN),
         "check_target lets a folder in the way through"),
    # ------------------------------------------------------------ app/disk
    Hand("app/disk/reading.py", "        if size > max_bytes:\n", "        if size >= max_bytes:\n",
         (READ, "tests/test_disk.py"), "read_limited refuses a file of exactly the limit"),
    Hand("app/disk/reading.py", "    if not stat.S_ISREG(st.st_mode):\n        os.close(fd)\n",
         "    if False:\n        os.close(fd)\n", (READ,),
         "open_regular reads a FIFO or a device (its O_NONBLOCK read gives nothing)"),
    Hand("app/disk/reading.py", "    if n >= 1 << 20 and n % (1 << 20) == 0:\n",
         "    if n >= 1 << 20:\n", (READ, "tests/test_disk.py"),
         "byte_count rounds 1.5 MiB down to '1 MiB'"),
    Hand("app/disk/pngfile.py", "        end = position + 8 + length + 4\n",
         "        end = position + 8 + length\n", (READ, "tests/test_disk.py"),
         "a chunk's CRC left out of its length: a file cut in its last CRC passes"),
    Hand("app/disk/pngfile.py", "    if length > MAX_TEXT_BYTES + 200:\n", "    if False:\n",
         (READ, "tests/test_disk.py"), "a huge scene text chunk read whole before any check"),
    Hand("app/disk/pngfile.py", "            marked = marked or name.startswith(KEY_PREFIX)\n",
         "            marked = name.startswith(KEY_PREFIX)\n", (WRITE, READ, "tests/test_disk.py"),
         "the lab's mark forgotten when another text chunk follows it"),
    Hand("app/disk/messages.py", '    return unicodedata.category(ch) in ("Cc", "Cs", "Zl", "Zp") '
                                 "or ord(ch) in _BIDI\n",
         '    return unicodedata.category(ch) in ("Cc", "Zl", "Zp") or ord(ch) in _BIDI\n',
         (MESSAGES, "tests/test_robustness.py"), "lone surrogates (undecodable names) not escaped"),
    Hand("app/disk/messages.py", "_BIDI = frozenset(range(0x202A, 0x202F))",
         "_BIDI = frozenset(range(0x202A, 0x202E))", (MESSAGES, "tests/test_robustness.py"),
         "U+202E (right-to-left override) not escaped"),
    Hand("app/disk/temporaries.py", "            if _guard_depth == 1:\n",
         "            if _guard_depth >= 1:\n", (WRITE, "tests/test_disk.py"),
         "a nested guard saves the lab's own handler and puts it back for good"),
    Hand("app/disk/file_kinds.py", "if head.startswith(magic)), None)",
         "if magic in head), None)", ("tests/test_disk.py", "tests/gui/test_journeys_units.py"),
         "a file's kind guessed from magic bytes anywhere in its head"),
    # ------------------------------------------------------------ app/scenefiles
    Hand("app/scenefiles/presets.py", "            if limit is not None and len(value) > limit:\n",
         "            if False:\n", (READ, *PRESETS),
         "presets' list-length pre-check removed: every light is converted first"),
    Hand("app/scenefiles/presets.py", "and sum(light.attenuation) <= 0.0:",
         "and sum(light.attenuation) < 0.0:", PRESETS,
         "attenuation [0, 0, 0] accepted for a point light"),
    Hand("app/scenefiles/presets.py", "    if cam.far <= cam.near:\n",
         "    if cam.far < cam.near:\n", PRESETS, "far equal to near accepted"),
    Hand("app/scenefiles/presets.py",
         "    if name in COLOUR_FIELDS and isinstance(value, int | float)",
         "    if isinstance(value, int | float)", PRESETS,
         "a single number taken as [x, x, x] for any vector, not just a colour"),
    Hand("app/scenefiles/presets.py",
         "        if not isinstance(node, list) or last >= len(node):\n",
         "        if not isinstance(node, list) or last > len(node):\n", PRESETS,
         "--set on a list's element one past its end (scale[3]): an IndexError traceback"),
    Hand("app/scenefiles/presets.py", '    text = text.removeprefix("\\ufeff")', "    text = text",
         PRESETS, "a preset saved with a byte-order mark is not TOML"),
    Hand("app/scenefiles/presets.py", '    if parts[-1] == "path" and len(parts) > 1:',
         "    if False:", (*PRESETS, "tests/test_mesh_files.py"),
         "--set objects[0].path=... leaves the mesh kind as it was"),
    # ------------------------------------------------------------ app/geometry
    Hand("app/geometry/light_placement.py", "MARGIN_RADII = 0.25\n", "MARGIN_RADII = 0.1\n",
         PLACEMENT, "light_placement's margin changed"),
    Hand("app/geometry/light_placement.py",
         "    nearest = max(nearest, (1.0 + MARGIN_RADII) * radius)\n", "", PLACEMENT,
         "a placed light may sit inside the target's bounding sphere (a flat object's box)"),
    Hand("app/geometry/light_placement.py", "            t_out = max(t_out, leave)\n",
         "            t_out = leave\n", PLACEMENT,
         "exit_distance: the last box along the ray wins, not the farthest exit"),
    Hand("app/geometry/mesh_normals.py", "    inside_out = (volume < 0.0) & closed\n",
         "    inside_out = volume < 0.0\n", MESHES, "open mesh pieces turned inside out"),
    Hand("app/geometry/mesh_files.py",
         "        triangles, flipped = agree_with_normals(positions, normals, triangles)\n",
         "        flipped = 0\n", MESHES, "winding not matched to the file's normals"),
    Hand("app/geometry/mesh_normals.py", "    face = np.cross(b - a, c - a)\n    corner_mean",
         "    face = np.cross(c - a, b - a)\n    corner_mean", MESHES,
         "agree_with_normals' face normal the wrong way round"),
    Hand("app/geometry/mesh_data.py", "    keep = area > 2.0 * DEGENERATE_AREA * extent**2\n",
         "    keep = area > 0.0\n",
         ("tests/test_stability.py::test_degenerate_triangles_are_dropped", *MESHES),
         "near-degenerate triangles kept (1e-300 area)"),
    Hand("app/geometry/mesh_data.py", "        normals[off_unit] /= length[off_unit, None]\n", "",
         ("tests/test_stability.py::test_broken_normals_are_repaired_with_notes", *MESHES),
         "non-unit normals reported as rescaled but left as they were"),
    # ------------------------------------------------------------ app/grading
    Hand("app/grading/submission.py", '.replace("\\r\\n", "\\n").replace("\\r", "\\n")',
         '.replace("\\r", "\\n")', SUBMISSION_TEXT,
         "CRLF read as two line ends: every error's line number doubled"),
    Hand("app/grading/submission.py", r'r"/\*.*?(\*/|\Z)|//[^\n]*"', r'r"/\*.*?\*/|//[^\n]*"',
         SUBMISSION_TEXT,
         "an unterminated /* comment is not a comment"),
    Hand("app/grading/runner.py", "    if path.is_symlink():\n", "    if False:\n",
         ("tests/test_submissions.py::test_a_symbolic_link_is_refused_and_never_read",),
         "the grader follows a student's symbolic link"),
    # ------------------------------------------------------------ app/model
    Hand("app/model/budgets.py",
         "        if isinstance(side, bool) or not isinstance(side, int):\n",
         "        if not isinstance(side, int):\n", ("tests/test_budgets.py",),
         "True taken as a side of 1 pixel"),
    Hand("app/model/budgets.py", "    need = w * h * REFERENCE_BYTES_PER_PIXEL\n",
         "    need = w * h\n", ("tests/test_budgets.py",),
         "the reference's budget counts pixels, not bytes"),
    Hand("app/model/budgets.py", "    if not (text.isascii() and text.isdigit()):\n",
         "    if not text.isdigit():\n", ("tests/test_budgets.py",),
         "whole_number takes '²' (str.isdigit) and int() then raises"),
    Hand("app/model/limits.py", "    if slices == 0 or stacks == 0:\n", "    if False:\n",
         ("tests/test_limits.py", "tests/test_preset_values.py"),
         "slices without stacks: the range message instead of 'together'"),
    Hand("app/model/transforms.py", "    return np.linalg.inv(model[:3, :3]).T\n",
         "    return np.linalg.inv(model[:3, :3])\n", ("tests/test_transforms.py",),
         "normal matrix: the inverse without the transpose"),
    Hand("app/model/transforms.py", "    m[:3, :3] = rotation @ np.diag(t.scale)\n",
         "    m[:3, :3] = np.diag(t.scale) @ rotation\n", ("tests/test_transforms.py",),
         "model matrix: scale after the rotation"),
    Hand("app/model/variants.py",
         "        local_viewer=scene.shading.local_viewer and specular_used,\n",
         "        local_viewer=scene.shading.local_viewer,\n", ("tests/test_variants.py",),
         "a local viewer compiles its own variant with no specular term to use it"),
    # ------------------------------------------------------------ app/render/gl_limits.py
    Hand("app/render/gl_limits.py", "    buffers = 1 + (samples if samples > 1 else 0)\n",
         "    buffers = samples if samples > 1 else 1\n", ("tests/test_files_options.py",),
         "gl_limits forgets the resolve buffer of an MSAA render"),
    Hand("app/render/gl_limits.py", "    if samples < 0 or samples > max(max_samples, 1):\n",
         "    if samples < 0 or samples > max_samples:\n", ("tests/test_files_options.py",),
         "--samples 1 refused where GL_MAX_SAMPLES is 0"),
    Hand("app/render/gl_limits.py",
         "    if width > min(largest, int(vw)) or height > min(largest, int(vh)):\n",
         "    if width > largest or height > largest:\n", ("tests/test_files_options.py",),
         "the viewport's limit forgotten"),
    # ------------------------------------------------------------ app/content
    Hand("app/content/sweep.py", "    return np.linspace(start, stop, steps)\n",
         "    return np.linspace(start, stop, steps, endpoint=False)\n", ("tests/test_sweep.py",),
         "a sweep stops one step short of STOP"),
    Hand("app/content/animate.py", "    turn = 2.0 * math.pi * frame / frames\n",
         "    turn = 2.0 * math.pi * frame / max(frames - 1, 1)\n", ("tests/test_animate.py",),
         "an orbit's last frame repeats its first (the loop stutters)"),
    Hand("app/content/animate.py", "    if frames < 1:\n", "    if frames < 0:\n",
         ("tests/test_animate.py",), "a duration that rounds to 0 frames is accepted"),
    Hand("app/content/animate.py", "            if not 0 <= m.index < len(scene.lights):\n",
         "            if not 0 <= m.index <= len(scene.lights):\n", ("tests/test_animate.py",),
         "--orbit-light N with N the number of lights: an IndexError traceback"),
    Hand("app/content/lecture_edits.py", '    diff.pop("title", None)\n', "",
         ("tests/test_lectures.py",), "a rewritten step sets the scene's title too"),
    # ------------------------------------------------------------ app/state/history.py
    Hand("app/state/history.py", "        self.redo_stack.clear()\n", "", HISTORY,
         "redo kept after a new edit"),
    Hand("app/state/history.py", "        del self.undo_stack[:-MAX_STEPS]\n", "", HISTORY,
         "the undo history grows without bound"),
    Hand("app/state/history.py", "            self.burst_at = now\n            return\n",
         "            return\n", HISTORY,
         "a burst timed from its first notch: a long burst splits in two"),
    Hand("app/state/history.py", "    def undo(self, current: Scene) -> Scene | None:\n"
                               "        self.open_key = self.burst_key = None\n",
         "    def undo(self, current: Scene) -> Scene | None:\n", HISTORY,
         "after an undo, the same widget's next edit joins the undone step"),
    Hand("app/state/history.py", "        self.undo_stack.append(current)\n        return "
                               "self.redo_stack.pop()\n",
         "        return self.redo_stack.pop()\n", HISTORY,
         "a redo cannot be undone again"),
)


def apply(text: str, hand: Hand) -> str:
    """The file's text with the mutant's snippet replaced; the snippet must
    occur exactly once (a moved line makes the mutant fail loudly, not vanish)."""
    count = text.count(hand.old)
    if count != 1:
        raise ValueError(f"{hand.path}: the snippet for {hand.what!r} occurs {count} times")
    return text.replace(hand.old, hand.new)
