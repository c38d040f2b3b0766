"""The extension in a real desktop Blender window: Debian 13's `blender` package under Xvfb with
Mesa's software OpenGL (llvmpipe), in the Debian 13 chroot (scripts/setup_chroot; scripts/test runs
this file there).

The zip (ROTKIT_EXTENSION_ZIP) is installed with Blender's own command line
(`blender --command extension install-file --enable`), the scene of make_scene.py is opened from
the command line (so no splash screen), and driver.py reports where the known triads, box edges and
screw axis project. The screen is grabbed with xwd (bpy's screenshot operator writes black images
under Xvfb) and the assertions read its pixels: the sidebar shows the Rotation tab's panels, the
overlay's colours are at the projected points (and gone with the overlay off), and Blender's console
has no Python traceback. The screenshot is saved as out/window/window.png.
"""

import json
import os
import shutil
import struct
import subprocess
import time
import zlib
from pathlib import Path

import numpy as np
import pytest

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
OUT = ROOT / "out" / "window"
SIZE = (1600, 1500)


def read_xwd(path):
    """An xwd dump (ZPixmap, 24/32 bits per pixel, TrueColor) as an (h, w, 3) uint8 RGB array."""
    data = Path(path).read_bytes()
    header = struct.unpack(">25I", data[:100])
    (header_size, _version, fmt, depth, width, height, _xoff, byte_order, _unit, _bit_order, _pad, bpp,
     bytes_per_line, _visual, red_mask, green_mask, blue_mask, _bits_rgb, _cmap_entries, ncolors) = header[:20]
    assert fmt == 2 and bpp == 32 and depth >= 24, f"unexpected xwd format {fmt}, {bpp} bits, depth {depth}"
    start = header_size + 12 * ncolors
    raw = np.frombuffer(data, dtype=np.uint8, count=height * bytes_per_line, offset=start)
    words = raw.reshape(height, bytes_per_line)[:, : 4 * width].copy().view(">u4" if byte_order else "<u4")
    words = words.reshape(height, width).astype(np.uint32)

    def channel(mask):
        shift = (mask & -mask).bit_length() - 1
        return ((words & mask) >> shift).astype(np.uint8)

    return np.dstack([channel(red_mask), channel(green_mask), channel(blue_mask)])


def write_png(path, rgb):
    """An (h, w, 3) uint8 array as an 8-bit RGB PNG."""
    h, w, _ = rgb.shape
    rows = b"".join(b"\x00" + rgb[y].tobytes() for y in range(h))

    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(rows, 6)) + chunk(b"IEND", b"")
    Path(path).write_bytes(png)


def matches(pixels, rgba):
    """Which pixels show a line of colour rgba: each channel within 60 of the colour as given (overlay
    colours reach the screen as they are, not colour-managed) or of its sRGB encoding."""
    target = np.array(rgba[:3], dtype=np.float64)
    srgb = np.where(target <= 0.0031308, 12.92 * target, 1.055 * target ** (1 / 2.4) - 0.055)
    px = pixels.astype(np.float64)
    near = [np.abs(px - 255.0 * t).max(axis=-1) <= 60 for t in (target, srgb)]
    return near[0] | near[1]


def found_near(img, x, y, rgba, radius=4):
    x, y = int(round(x)), int(round(y))
    patch = img[max(y - radius, 0) : y + radius + 1, max(x - radius, 0) : x + radius + 1]
    return bool(matches(patch, rgba).any())


def wait_for(path, proc, log, timeout):
    t0 = time.monotonic()
    while not path.exists():
        if proc.poll() is not None:
            pytest.fail(f"Blender exited ({proc.returncode}) before writing {path.name}:\n{log.read_text()[-3000:]}")
        if time.monotonic() - t0 > timeout:
            pytest.fail(f"no {path.name} after {timeout} s:\n{log.read_text()[-3000:]}")
        time.sleep(0.5)
    return json.loads(path.read_text())


def grab(display, path):
    subprocess.run(["xwd", "-root", "-silent", "-display", display, "-out", str(path)], check=True, timeout=60)
    return read_xwd(path)


@pytest.fixture(scope="module")
def session(tmp_path_factory):
    for tool in ("blender", "Xvfb", "xwd"):
        assert shutil.which(tool), f"{tool} is not installed: run scripts/setup_chroot (the window test needs it)"
    zip_path = os.environ.get("ROTKIT_EXTENSION_ZIP") or str(max(ROOT.glob("dist/rotation_toolkit-*.zip")))
    tmp = tmp_path_factory.mktemp("window")
    env = dict(os.environ, BLENDER_USER_RESOURCES=str(tmp / "user"), LIBGL_ALWAYS_SOFTWARE="1",
               GALLIUM_DRIVER="llvmpipe", HOME=str(tmp))
    env.pop("DISPLAY", None)
    log = tmp / "blender.log"
    scene = tmp / "scene.blend"
    steps = (
        ("install", ["blender", "--command", "extension", "install-file", "-r", "user_default", "-e", zip_path]),
        ("scene", ["blender", "-b", "--python-exit-code", "1", "--python", str(HERE / "make_scene.py"), "--",
                   str(scene)]),
    )
    for step, cmd in steps:
        with open(log, "a") as f:
            f.write(f"== {step}\n")
            f.flush()
            rc = subprocess.run(cmd, env=env, stdout=f, stderr=subprocess.STDOUT, timeout=300).returncode
        text = log.read_text()
        if rc != 0 or "Traceback" in text.split(f"== {step}")[-1]:
            pytest.fail(f"{step} failed ({' '.join(cmd)}: exit {rc}):\n{text[-3000:]}")
    display = f":{100 + os.getpid() % 800}"
    xvfb = subprocess.Popen(["Xvfb", display, "-screen", "0", f"{SIZE[0]}x{SIZE[1]}x24", "-nolisten", "tcp"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    blender = None
    try:
        time.sleep(2.0)
        assert xvfb.poll() is None, "Xvfb did not start"
        with open(log, "a") as f:
            f.write("== window\n")
            f.flush()
            blender = subprocess.Popen(
                ["blender", "-p", "0", "0", str(SIZE[0]), str(SIZE[1]), str(scene),
                 "--python", str(HERE / "driver.py"), "--", str(tmp)],
                env=dict(env, DISPLAY=display), stdout=f, stderr=subprocess.STDOUT)
        on = wait_for(tmp / "state.json", blender, log, 300)
        time.sleep(1.0)
        shot_on = grab(display, tmp / "on.xwd")
        (tmp / "overlay-off").touch()
        off = wait_for(tmp / "state-off.json", blender, log, 120)
        time.sleep(1.0)
        shot_off = grab(display, tmp / "off.xwd")
        (tmp / "undo").touch()
        undo = wait_for(tmp / "undo.json", blender, log, 180)
        (tmp / "quit").touch()
        try:
            blender.wait(timeout=60)
        except subprocess.TimeoutExpired:
            blender.kill()
            blender.wait()
        OUT.mkdir(parents=True, exist_ok=True)
        write_png(OUT / "window.png", shot_on)
        write_png(OUT / "window-overlay-off.png", shot_off)
        shutil.copy(log, OUT / "blender.log")
        (OUT / "undo.json").write_text(json.dumps(undo, indent=1))
        yield {"on": on, "off": off, "shot_on": shot_on, "shot_off": shot_off, "log": log.read_text(), "undo": undo}
    finally:
        if blender is not None and blender.poll() is None:
            blender.kill()
            blender.wait()
        xvfb.terminate()
        xvfb.wait(timeout=30)


def test_window_is_the_screen_and_the_scene_opened_as_saved(session):
    on = session["on"]
    assert session["shot_on"].shape[:2] == (SIZE[1], SIZE[0])
    assert on["window"] == list(SIZE), "Blender's window does not cover the screen, so pixels would be misplaced"
    assert on["sidebar_shown"] and on["category"] == "Rotation"
    assert on["overlay_enabled"] and not session["off"]["overlay_enabled"]
    assert on["frame"] == 11


def test_the_rotation_tab_panels_are_drawn(session):
    """The sidebar shows the Overlay panel's colour swatches (X, Y, Z, screw): pixels of exactly those
    colours inside the sidebar, which Blender's own sidebar tabs never show."""
    sb = session["on"]["sidebar"]
    assert sb["w"] > 100 and sb["h"] > 300, sb
    img = session["shot_on"][sb["y"] : sb["y"] + sb["h"], sb["x"] : sb["x"] + sb["w"]]
    s = {p["name"].split()[0] + " " + p["name"].split()[-1]: p["rgba"] for p in session["on"]["points"]}
    for name, rgba in (("X", s["triad x"]), ("Y", s["triad y"]), ("Z", s["triad z"])):
        count = int(matches(img, rgba).sum())
        assert count > 30, f"no {name} colour swatch in the sidebar ({count} pixels)"
    # Text and widgets: the panels fill the sidebar with more than its background colour.
    values, counts = np.unique(img.reshape(-1, 3), axis=0, return_counts=True)
    assert len(values) > 50 and counts.max() < 0.9 * img.shape[0] * img.shape[1]


def test_overlay_colours_at_the_projected_points(session):
    view = session["on"]["view"]
    points = session["on"]["points"]
    names = {p["name"].rsplit(" ", 1)[0] if p["name"].startswith("box") else p["name"] for p in points}
    for want in ("triad x", "triad y", "triad z", "bone triad x", "bone triad z", "screw path middle"):
        assert want in names, f"{want} does not project into the view"
    missing, still_there = [], []
    for p in points:
        inside = view["x"] <= p["x"] < view["x"] + view["w"] and view["y"] <= p["y"] < view["y"] + view["h"]
        assert inside, f"{p['name']} projects outside the 3D view: {p}"
        if not found_near(session["shot_on"], p["x"], p["y"], p["rgba"]):
            missing.append(p["name"])
        if found_near(session["shot_off"], p["x"], p["y"], p["rgba"]):
            still_there.append(p["name"])
    assert not missing, f"overlay colour not drawn at: {missing}"
    # The control: with the overlay off the same places show none of those colours.
    assert not still_there, f"the colour is there with the overlay off too: {still_there}"


def test_undo_of_every_operator_restores_the_scene_exactly(session):
    """Each of the add-on's operators (every bl_idname under addon/), run with an undo push in the
    window's Blender; Edit > Undo gives back exactly the scene of before it, Edit > Redo exactly the
    scene of after it (undo_checks.py compares Blender's own data: transforms, rotation modes,
    F-curve keys and handles, custom and add-on properties, mesh vertices, data-block counts)."""
    undo = session["undo"]
    assert "crashed" not in undo, undo.get("crashed")
    ran = {s["operator"] for s in undo["steps"]}
    ids = set()
    for path in (ROOT / "addon").rglob("*.py"):
        for line in path.read_text().splitlines():
            if line.strip().startswith('bl_idname = "') and "." in line:
                ids.add(line.split('"')[1])
    assert ids and ids <= ran, f"operators the undo test does not run: {sorted(ids - ran)}"
    for s in undo["steps"]:
        assert "error" not in s, s
        if s["operator"] == "object.rotkit_spin_report" and not undo["matplotlib"]:
            # Debian's Blender has no matplotlib: the report says so, writes nothing, changes nothing
            assert s["result"] == ["CANCELLED"] and "matplotlib" in s["reported"] and s["unchanged"] == [], s
            continue
        assert s["result"] == ["FINISHED"], s
        if s["operator"].startswith("export_scene.") or s["operator"] == "object.rotkit_spin_report":
            assert s["unchanged"] == [], s  # a file written changes nothing in the scene (and pushes no undo step)
            continue
        assert s["changed"] > 0, f"{s['step']}: the operator changed nothing, so its undo proves nothing"
        assert s["undo"] == [], f"{s['step']}: undo did not restore the scene: {s['undo']}"
        assert s["redo"] == [], f"{s['step']}: redo did not give the operator's result back: {s['redo']}"


def test_no_python_traceback_in_the_console(session):
    log = session["log"]
    assert "Traceback" not in log, log[-4000:]
    assert "Error" not in "\n".join(line for line in log.splitlines() if "rotkit" in line.lower()), log[-4000:]
